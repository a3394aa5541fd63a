/*
 * part_file.h - a part of a sharded acquisition (part_chunk.h) opened for
 * reading: through pread and the runtime's reader (ptlf_open_reader), so
 * only the index and one staging block are in memory, whatever the size.
 */
#ifndef PTLF_PART_FILE_H
#define PTLF_PART_FILE_H

#include <stddef.h>
#include <stdint.h>

#include "part_chunk.h"
#include "ptlf.h"

typedef struct part_file {
    const char *path;
    int fd;
    uint64_t size;
    void *ws;
    ptlf_decoder dec;
    ptlf_info info;
    part_info part;
} part_file;

/* Open path, validate its header, index and global chunks (spec phases
 * A-C) and read its `part` chunk. 0; -1 with a message naming the file
 * and what is wrong ("not a part file", the runtime's status); then
 * nothing needs closing. */
int part_file_open(part_file *f, const char *path, char *err, size_t cap);
void part_file_close(part_file *f);

/* Every chunk's CRC and frame header and all padding (ptlf_verify): 0, or
 * -1 with the chunk named. */
int part_file_verify(part_file *f, char *err, size_t cap);

/* pread of f's bytes, for ptlfw_add_camera_stored: 0, or -1 when short. */
int part_file_read(void *f, uint64_t offset, void *dst, size_t len);

/* "LUMF of camera 3" / "CAMS" for index entry i, into buf. */
const char *part_file_chunk_label(part_file *f, uint32_t i, char *buf,
                                  size_t cap);

#endif
