/*
 * writer_internal.h - the writer's state, shared by writer.c (the file
 * and its chunks) and writer_stored.c (a camera's chunks copied as stored
 * from another file, for `ptlf merge`). Not part of writer.h's API.
 */
#ifndef PTLF_WRITER_INTERNAL_H
#define PTLF_WRITER_INTERNAL_H

#include <zstd.h>

#include "atomic_file.h"
#include "writer.h"

struct ptlfw_writer {
    atomic_file out;
    ptlfw_desc desc;
    ptlfw_options opt;
    ptlf_camera *cameras;
    uint8_t (*entries)[PTLF_INDEX_ENTRY_SIZE];
    uint32_t chunk_count, next_chunk, next_camera;
    uint64_t next_offset, end;
    ZSTD_CCtx *zc;
    uint8_t *scratch[2];
    size_t scratch_cap;
    ptlfw_extra *extra;
    /* profile 3: copies of the model's arrays, the QUAN records and where
     * their chunk goes (written at finish, like CAMS) */
    ptlfw_model model;
    int16_t (*dirs)[3];
    uint16_t (*dtri)[3];
    ptlfw_quan *quan;
    uint32_t quan_entry;
    uint64_t quan_offset;
    ptlfw_image image; /* profile 4: a copy (its arrays are used at open) */
};

static inline int is_model(const ptlfw_writer *w)
{
    return w->desc.profile == PTLF_PROFILE_LIGHT_FIELD_MODEL;
}

/* The next index entry (the caller has checked that one is left): a chunk
 * of type for camera, stored_len bytes at the next 64-byte aligned offset
 * with the given CRC-32C of those bytes; the file's end moves past them.
 * Returns their offset, where the caller writes them. */
uint64_t ptlfw_add_entry(ptlfw_writer *w, uint32_t type, uint32_t camera,
                         uint32_t codec, uint32_t filter, uint32_t crc,
                         uint64_t stored_len, uint64_t raw_len);

#endif
