/*
 * merge.h - `ptlf merge`: the part files of a sharded acquisition
 * (part_chunk.h, spec §6.6) into the container one `ptlf encode` run
 * makes, byte for byte.
 *
 * The parts are checked against each other first (encoder version, mesh
 * and texture hashes, options, image size, part count, the rig: every
 * camera's geometry, the lights, the triangles, the metadata), and every
 * camera must be in exactly one part. Then the writer (writer.h) writes
 * the global chunks the one-run encode writes, with each camera's record
 * taken from the part that holds it, and copies each camera's stored
 * chunks from its part in blocks, checking their CRC-32C on the way:
 * memory is flat in the file sizes and nothing is decompressed. The
 * output is atomic (atomic_file.h): on any error there is no file.
 */
#ifndef PTLF_MERGE_H
#define PTLF_MERGE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef struct merge_stats {
    uint32_t parts, cameras;
    uint64_t bytes;      /* of the output */
    uint64_t copied;     /* stored chunk bytes copied from parts */
    double seconds;
} merge_stats;

/* Merge paths[0..n-1] into out. 0, or -1 with a message naming the part
 * and, where it is about one, the camera. */
int ptlf_merge(const char *const *paths, uint32_t n, const char *out,
               merge_stats *st, char *err, size_t cap);

/* Which cameras the parts hold (structure checked, CRCs not read): one
 * line per part (missing, unreadable, foreign or its cameras), then the
 * cameras done and missing. 0 when the parts are complete and belong
 * together (a merge would start), 1 otherwise. */
int ptlf_merge_status(const char *const *paths, uint32_t n, FILE *f);

#endif
