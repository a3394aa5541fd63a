/*
 * writer.h - building .ptlf containers (spec/ptlf-format.md).
 *
 * The writer streams: global chunks are written when the writer is
 * created, each camera's planes when the caller hands them over, and the
 * header, the index and the camera records (`CAMS`) last. `CAMS` has a
 * fixed size (144 bytes a camera), so its place is known from the start;
 * writing it last lets a camera's quantisation (its record's scales and
 * biases, ptlfw_set_camera) be decided as the camera is finished, with
 * no copy of the planes kept anywhere. Profile 3 (spec 1.1 §15) works the
 * same way: its `QUAN` chunk (8 bytes a camera and coefficient) is
 * written at finish too, after ptlfw_set_quan for each camera. Output goes to a temporary file beside the
 * destination that is renamed over it only when complete, so a destination
 * is either the whole new file or untouched. The same planes and options
 * always give the same bytes.
 */
#ifndef PTLF_WRITER_H
#define PTLF_WRITER_H

#include <stddef.h>
#include <stdint.h>
#include "ptlf.h"

typedef enum ptlfw_filter_mode {
    PTLFW_FILTER_AUTO = 0, /* per plane, keep whichever stores smaller */
    PTLFW_FILTER_OFF = 1,
    PTLFW_FILTER_ON = 2
} ptlfw_filter_mode;

typedef struct ptlfw_options {
    int zstd_level;                /* 0: store planes raw; 1..22: zstd */
    ptlfw_filter_mode filter;      /* ROW_DELTA use, with zstd only */
    uint16_t version_minor;        /* 0; profile 3 is written as 1.1 at least, 4 as 1.2 */
} ptlfw_options;

typedef struct ptlfw_meta {
    const char *key;
    const uint8_t *value;
    size_t value_len;
} ptlfw_meta;

typedef struct ptlfw_light {
    int16_t dir_q14[3];
    uint8_t use; /* bit 0 front fit, bit 1 back fit */
} ptlfw_light;

/* Profile 3's model (spec 1.1 §15.1, §15.3): MODL's fields and, with a
 * visibility, the VDIR directions and triangles. */
typedef struct ptlfw_model {
    uint8_t basis, coef_count, horizon, visibility;
    uint32_t dir_count, dir_triangle_count;
    const int16_t (*dirs)[3];            /* q14, camera frame */
    const uint16_t (*dir_triangles)[3];
} ptlfw_model;

/* One QUAN record (spec 1.1 §15.2). */
typedef struct ptlfw_quan {
    uint32_t scale_q24;
    int16_t bias;
} ptlfw_quan;

/* A profile 3 camera's planes (spec §6.5, §15.4): lumq coef_count*w*h
 * bytes, chroma 3*w*h, depth w*h native uint16, hnrm 2*w*h (with a
 * horizon), visb dir_count*ceil(w/8)*h (with a visibility). */
typedef struct ptlfw_model_planes {
    const uint8_t *lumq, *chroma, *hnrm, *visb;
    const uint16_t *depth;
} ptlfw_model_planes;

/* Profile 4 (spec 1.2 §16): MODL's fields, QLIN's records and, for the
 * sampled bases (RBF, BILINEAR), BTAB's. The arrays are read by
 * ptlfw_open only. */
typedef struct ptlfw_image {
    uint8_t basis, coef_count, layout; /* PTLF_BASIS_*, k, PTLF_LAYOUT_* */
    uint16_t min_lz_q14;               /* HSH only */
    const int32_t (*qlin)[2]; /* P records (P + 3 for LUM): scale, offset q24 */
    uint32_t sample_count, grid, rbf_k_q16; /* BTAB's N, G, K */
    const int16_t (*samples)[3]; /* RBF: N directions, q14, image frame */
    const int32_t *values;       /* 3 (k + 1) N q20, at (p N + n) 3 + c */
} ptlfw_image;

/* The plane count P of a profile 4 model (k, or 3 k for RGB). */
uint32_t ptlfw_image_planes(const ptlfw_image *m);
/* 1 for the sampled bases (RBF, BILINEAR), which carry a BTAB. */
int ptlfw_image_sampled(const ptlfw_image *m);

/* Everything global, known before the first camera is written. */
typedef struct ptlfw_desc {
    uint32_t profile; /* PTLF_PROFILE_* */
    uint32_t flags;   /* PTLF_FLAG_* */
    uint32_t camera_count;
    const ptlf_camera *cameras; /* camera_count records */
    uint16_t tau_q14;
    uint32_t light_count;
    const ptlfw_light *lights;
    uint32_t triangle_count;
    const uint16_t (*triangles)[3];
    uint32_t meta_count; /* entries are sorted by the writer */
    const ptlfw_meta *meta;
    /* Ancillary global chunks (spec §6: a lower-case first letter, RAW),
     * after META, in strictly increasing order of type. */
    uint32_t extra_count;
    const struct ptlfw_extra *extra;
    /* Profile 3 only: the model, and the QUAN records to start from
     * (camera_count * coef_count; NULL: scale 1, bias 0 until
     * ptlfw_set_quan). In profile 3 the records' scales and biases are
     * reserved and written 0 whatever the cameras say. */
    const ptlfw_model *model;
    const ptlfw_quan *quan;
    /* Profile 4 only (one PLANAR camera, flags 0, tau 0; the camera's
     * scales and biases are reserved and written 0). */
    const ptlfw_image *image;
} ptlfw_desc;

typedef struct ptlfw_extra {
    uint32_t type; /* PTLF_FOURCC('p', 'a', 'r', 't') */
    const uint8_t *data;
    size_t len;
} ptlfw_extra;

/* A chunk that is already stored (compressed, filtered) elsewhere: the
 * merge of part files (merge.h) copies these. */
typedef struct ptlfw_stored {
    uint32_t type, codec, filter, crc;
    uint64_t stored_length, raw_length;
    uint64_t src_offset; /* where read() finds its stored bytes */
} ptlfw_stored;

/* Reads len bytes at offset of the caller's source into dst: 0, or -1. */
typedef int (*ptlfw_read_fn)(void *user, uint64_t offset, void *dst,
                             size_t len);

typedef struct ptlfw_writer ptlfw_writer;

/* Rule Q1 of spec 1.1 §15.2 for one QUAN record (writer_check.c). */
int ptlfw_quan_ok(const ptlfw_quan *q);

/* Whether desc can be written (writer_check.c): 0, or -1 with the rule it
 * breaks in err. ptlfw_open runs it first. */
int ptlfw_check_desc(const ptlfw_desc *d, char *err, size_t cap);

/* Start writing path. On failure returns NULL and puts a message in err. */
ptlfw_writer *ptlfw_open(const char *path, const ptlfw_desc *desc,
                         const ptlfw_options *opt, char *err, size_t err_cap);

/* Planes of the next camera (cameras go in order 0, 1, ...), laid out as
 * spec §6.5: lum 6*w*h bytes, chroma 3*w*h, depth w*h native uint16 (the
 * writer stores little-endian). lum_back / depth NULL when the flags say
 * the file has none. Returns 0, or -1 with the message in err. */
int ptlfw_add_camera(ptlfw_writer *w, const uint8_t *lum_front,
                     const uint8_t *lum_back, const uint8_t *chroma,
                     const uint16_t *depth, char *err, size_t err_cap);

/* Profile 3: the next camera's planes (as ptlfw_add_camera). */
int ptlfw_add_camera_model(ptlfw_writer *w, const ptlfw_model_planes *p,
                           char *err, size_t err_cap);

/* Profile 4: camera 0's planes: lumq P*w*h bytes (spec 1.2 §16.4),
 * chroma 3*w*h for layout LUM (NULL otherwise). */
int ptlfw_add_camera_image(ptlfw_writer *w, const uint8_t *lumq,
                           const uint8_t *chroma, char *err, size_t err_cap);

/* Profile 3: camera c's coef_count QUAN records, before ptlfw_finish.
 * Returns 0, or -1 with the message in err (a record breaking rule Q1). */
int ptlfw_set_quan(ptlfw_writer *w, uint32_t c, const ptlfw_quan *rec,
                   char *err, size_t err_cap);

/* Replace camera c's record before ptlfw_finish (width, height and
 * projection must stay those declared: the layout depends on them).
 * Returns 0, or -1 with the message in err. */
int ptlfw_set_camera(ptlfw_writer *w, uint32_t c, const ptlf_camera *cam,
                     char *err, size_t err_cap);

/* The next camera's chunks as they are stored elsewhere, copied through
 * read(user, ...) in blocks (memory flat in the chunk sizes): types in
 * the order spec §5 requires for the file's flags, raw lengths those of
 * the camera's record. Each chunk's CRC-32C is checked as it is copied.
 * Returns 0; -1 with the message in err (a read failure or a CRC
 * mismatch: "chunk LUMF: ..."). */
int ptlfw_add_camera_stored(ptlfw_writer *w, const ptlfw_stored *chunks,
                            uint32_t n, ptlfw_read_fn read, void *user,
                            char *err, size_t err_cap);

/* Write camera records, header and index, flush to disk, rename into place, free w.
 * Returns 0, or -1 with the message in err (the destination is then
 * untouched and the temporary file removed). */
int ptlfw_finish(ptlfw_writer *w, char *err, size_t err_cap);

/* Give up: remove the temporary file, free w. */
void ptlfw_abort(ptlfw_writer *w);

/* Bytes stored so far (for statistics). */
uint64_t ptlfw_bytes_written(const ptlfw_writer *w);

#endif
