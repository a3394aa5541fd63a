/*
 * part_chunk.h - the `part` chunk (spec §6.6): what makes a container a
 * part of a sharded acquisition (`ptlf encode --part K/N`), and what
 * `ptlf merge` checks parts against each other with.
 *
 * A part file is a LIGHT_FIELD container of the whole rig: every camera's
 * record (geometry as the rig has it), the lights, the triangles and the
 * metadata of the one-run encode; cameras first .. end-1 carry their real
 * planes and final records, every other camera a 1x1 placeholder
 * (PART_PLACEHOLDER_*) that ptlf merge never copies.
 */
#ifndef PTLF_PART_CHUNK_H
#define PTLF_PART_CHUNK_H

#include <stddef.h>
#include <stdint.h>

#include "ptlf.h"

#define PTLF_CHUNK_PART PTLF_FOURCC('p', 'a', 'r', 't')
#define PART_CHUNK_VERSION 1u
#define PART_NO_INDEX 0xFFFFFFFFu /* part_index of a --cameras-range part */
#define PART_FIXED_SIZE 52u       /* bytes before the two strings */
#define PART_TEXT_MAX 4096u       /* each string at most */

typedef struct part_info {
    uint32_t first, end;    /* cameras first .. end-1 are in this part */
    uint32_t index, count;  /* K of --part K/N (0-based) and N; or
                               PART_NO_INDEX and 0 */
    uint32_t width, height; /* of the part's real cameras */
    uint64_t mesh_hash;     /* part_hash64 of the prepared mesh */
    uint64_t texture_hash;  /* ... of the material */
    char encoder[PART_TEXT_MAX + 1]; /* encoder version and renderer */
    char options[PART_TEXT_MAX + 1]; /* "key=value ..." the bytes depend on */
} part_info;

/* The chunk's bytes into buf (cap at least PART_FIXED_SIZE + both string
 * lengths); returns the length, or 0 when it does not fit. */
size_t part_chunk_encode(const part_info *p, uint8_t *buf, size_t cap);

/* Parse and check a chunk: 0, or -1 with the field named in err. */
int part_chunk_decode(const uint8_t *buf, size_t len, part_info *p, char *err,
                      size_t cap);

/* FNV-1a, 64 bits, continued from h (start with PART_HASH_INIT). */
#define PART_HASH_INIT 0xcbf29ce484222325ull
uint64_t part_hash64(uint64_t h, const void *data, size_t len);

/* The first field in which a and b differ (same job: same rig, inputs,
 * options and encoder), described into what ("options: 'zstd=6' against
 * 'zstd=3'"), or 0 when they agree. Camera ranges and part numbers are
 * not compared: the merge checks that the ranges cover the rig. */
int part_info_differs(const part_info *a, const part_info *b, char *what,
                      size_t cap);

#endif
