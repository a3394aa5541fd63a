/*
 * ptlf_internal.h - helpers shared by the runtime's files. Not installed.
 */
#ifndef PTLF_INTERNAL_H
#define PTLF_INTERNAL_H

#include <string.h>
#include "ptlf.h"

#define PTLF_STATE_OPEN 0x4f50454eu /* "OPEN": set by a successful open */

/* Unaligned little-endian loads; compilers turn them into single loads. */
static inline uint16_t ptlf_le16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (uint16_t)(p[1] << 8));
}
static inline uint32_t ptlf_le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
           (uint32_t)p[3] << 24;
}
static inline uint64_t ptlf_le64(const uint8_t *p)
{
    return (uint64_t)ptlf_le32(p) | (uint64_t)ptlf_le32(p + 4) << 32;
}
static inline int32_t ptlf_lei32(const uint8_t *p)
{
    uint32_t u = ptlf_le32(p);
    /* Two's complement without implementation-defined conversion. */
    return u < 0x80000000u ? (int32_t)u : -(int32_t)(~u) - 1;
}
static inline int16_t ptlf_lei16(const uint8_t *p)
{
    uint16_t u = ptlf_le16(p);
    return u < 0x8000u ? (int16_t)u : (int16_t)(-(int32_t)(uint16_t)~u - 1);
}

/* The same values as ptlf_le32/ptlf_lei32/ptlf_le64, for the container
 * code: builds for size keep the byte-wise helpers out of line and call
 * them, so where the target loads unaligned little-endian words these are
 * one load each instead. */
#if defined(__OPTIMIZE_SIZE__) && defined(__ARM_FEATURE_UNALIGNED) && \
    defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
static inline uint32_t ptlf_load32(const uint8_t *p)
{
    uint32_t v;
    memcpy(&v, p, 4);
    return v;
}
static inline uint64_t ptlf_load64(const uint8_t *p)
{
    uint64_t v;
    memcpy(&v, p, 8);
    return v;
}
#else
#define ptlf_load32 ptlf_le32
#define ptlf_load64 ptlf_le64
#endif
static inline int32_t ptlf_loadi32(const uint8_t *p)
{
    uint32_t u = ptlf_load32(p);
    return u < 0x80000000u ? (int32_t)u : -(int32_t)(~u) - 1;
}

/* floor(x / 2^n) for any sign: C99 leaves >> of negatives to the
 * implementation, so negative values go through ~x, which is >= 0. */
static inline int64_t ptlf_asr64(int64_t x, unsigned n)
{
    return x >= 0 ? x >> n : ~((~x) >> n);
}
static inline int32_t ptlf_asr32(int32_t x, unsigned n)
{
    return x >= 0 ? x >> n : ~((~x) >> n);
}
/* rshr of spec §2: floor((x + 2^(n-1)) / 2^n). */
static inline int64_t ptlf_rshr64(int64_t x, unsigned n)
{
    return ptlf_asr64(x + ((int64_t)1 << (n - 1)), n);
}

/* memcmp(a, b, n) sign: the runtime needs only memcpy and memset from the
 * C library, so that a freestanding build links against nothing else. */
static inline int ptlf_bytecmp(const uint8_t *a, const uint8_t *b, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (a[i] != b[i])
            return a[i] < b[i] ? -1 : 1;
    return 0;
}

/* Largest r with r*r <= v (spec §9.1), bit by bit: exact for any v. */
static inline uint64_t ptlf_isqrt64(uint64_t v)
{
    uint64_t r = 0, bit = (uint64_t)1 << 62;
    while (bit > v)
        bit >>= 2;
    while (bit) {
        if (v >= r + bit) {
            v -= r + bit;
            r = (r >> 1) + bit;
        } else {
            r >>= 1;
        }
        bit >>= 2;
    }
    return r;
}

/* n / d truncated toward zero, as C's "/": d != 0 and |d| <= 2^63; the
 * signed quotient must fit in int64_t (n != INT64_MIN). Builds for size
 * on 32-bit cores call arith.c's short loop in place of libgcc's 64-bit
 * division (about 900 bytes of Cortex-M4 code); every other build uses
 * the compiler's division inline (the renderer divides per probe). */
#if !defined(PTLF_SMALL_DIV) && defined(__OPTIMIZE_SIZE__) && \
    UINTPTR_MAX <= 0xffffffffu
#define PTLF_SMALL_DIV 1
#endif
#ifdef PTLF_SMALL_DIV
uint64_t ptlf_udiv64(uint64_t n, uint64_t d);
int64_t ptlf_sdiv64(int64_t n, int64_t d);
#else
static inline uint64_t ptlf_udiv64(uint64_t n, uint64_t d) { return n / d; }
static inline int64_t ptlf_sdiv64(int64_t n, int64_t d) { return n / d; }
#endif

static inline uint64_t ptlf_align64(uint64_t x)
{
    return (x + 63u) & ~(uint64_t)63u;
}

/* Record a file error (sticky) and return it. */
static inline ptlf_status ptlf_fail(ptlf_decoder *d, ptlf_status s,
                                    uint32_t chunk)
{
    d->sticky = s;
    d->err_chunk = chunk;
    return s;
}

/* Bytes [offset, offset+len) of the file into dst. The range must lie in
 * the file (callers check against file_size first). */
ptlf_status ptlf_read(ptlf_decoder *d, uint64_t offset, void *dst, size_t len);

/* CRC-32C of a file range, through the workspace staging block when the
 * file is read through a callback. */
ptlf_status ptlf_crc_range(ptlf_decoder *d, uint64_t offset, uint64_t len,
                           uint32_t *crc);

/* Decode a 40-byte index entry. */
void ptlf_parse_entry(const uint8_t *e, uint32_t index, ptlf_chunk *c);

/* Known types per group (spec §5): CAMS LGHT TOPO META, LUMF LUMB CHRM
 * DPTH, and with profile 3 or 4 compiled in MODL QUAN VDIR, LUMQ HNRM
 * VISB, with profile 4 also QLIN BTAB (global). Without them those are
 * unknown critical types, refused by R12 with the status a profile 1 or 2
 * file gets for them anyway (CHUNK_UNKNOWN). PTLF_GROUP_TYPES is the
 * global group's count (and the rank of an unknown type),
 * PTLF_CAMERA_TYPES the camera group's. */
#define PTLF_MODL_TYPES (PTLF_MODEL || PTLF_IMAGE_MODEL)
#if PTLF_IMAGE_MODEL
#define PTLF_GROUP_TYPES 9u
#define PTLF_CAMERA_TYPES 7u
#elif PTLF_MODEL
#define PTLF_GROUP_TYPES 7u
#define PTLF_CAMERA_TYPES 7u
#else
#define PTLF_GROUP_TYPES 4u
#define PTLF_CAMERA_TYPES 4u
#endif
#define RANK_MODL 4u /* global group */
#define RANK_QUAN 5u
#define RANK_VDIR 6u
#define RANK_QLIN 7u
#define RANK_BTAB 8u
#define RANK_LUMQ 4u /* camera group */
#define RANK_HNRM 5u
#define RANK_VISB 6u

/* Rank 0 .. PTLF_GROUP_TYPES-1 of a known type in its group's list,
 * PTLF_GROUP_TYPES for any other type. */
unsigned ptlf_known_rank(uint32_t type, int global);

/* Sort rank of a type within its group (spec §5). */
uint64_t ptlf_type_rank(uint32_t type, int global);

/* Profile 3's checks of phase C (model_check.c): R31, the presence of
 * VDIR, HNRM and VISB as MODL names them, R32, R33, R34. */
ptlf_status ptlf_check_model(ptlf_decoder *d);

#if PTLF_IMAGE_MODEL
/* Profile 4's checks of phase C (image_check.c): R35 and the presence of
 * BTAB and CHRM (ptlf_check_image_modl, before R26, which needs P), then
 * R36 and R37 (ptlf_check_image, after R26). */
ptlf_status ptlf_check_image_modl(ptlf_decoder *d);
ptlf_status ptlf_check_image(ptlf_decoder *d);
/* §16.5-§16.8 for profile 4 (relight_image.c). */
ptlf_status ptlf_image_prepare(ptlf_decoder *d, const int32_t light[3],
                               ptlf_relight_setup *s);
/* §16.8's per-pixel part for rows row0.. of p (relight_image.c). */
ptlf_status ptlf_image_rows(const ptlf_relight_setup *s, const ptlf_planes *p,
                            uint32_t row0, uint32_t rows,
                            ptlf_pixel_format fmt, void *dst, size_t stride);
#endif

#if PTLF_MODEL
/* The exact triple product (p x q) . r of vectors with components of at
 * most 2^15 in magnitude: below 2^47, 64-bit (V4, §15.5's d0..d2). */
static inline int64_t ptlf_det3(const int32_t p[3], const int32_t q[3],
                                const int32_t r[3])
{
    return ((int64_t)p[1] * q[2] - (int64_t)p[2] * q[1]) * r[0] +
           ((int64_t)p[2] * q[0] - (int64_t)p[0] * q[2]) * r[1] +
           ((int64_t)p[0] * q[1] - (int64_t)p[1] * q[0]) * r[2];
}
/* VDIR triangle t of an open (or opening) profile 3 file: its direction
 * numbers e[0..2] and their dir_q14 vectors v[0..2]. The numbers are
 * used unchecked only after V3 passed. */
ptlf_status ptlf_vdir_triangle(ptlf_decoder *d, uint32_t t, uint16_t e[3],
                               int32_t v[3][3]);
/* §15.5 for camera `camera`: the nine weights, the light, the visibility
 * triangle (relight_model.c). */
ptlf_status ptlf_model_prepare(ptlf_decoder *d, uint32_t camera,
                               const int32_t light[3], ptlf_relight_setup *s);
#endif

/* Bytes of a ptlf_relight_setup that profiles 1-3 use: the renderer's
 * slots hold only these (profile 4, whose weights fill the rest, is never
 * rendered), so its workspace does not grow with PTLF_IMAGE_MODEL. The
 * prepares of profiles 1-3 write no byte beyond them. */
#if PTLF_IMAGE_MODEL
#define PTLF_SETUP_CORE_SIZE                                                   \
    ((offsetof(ptlf_relight_setup, layout) + 3u) & ~(size_t)3u)
#else
#define PTLF_SETUP_CORE_SIZE sizeof(ptlf_relight_setup)
#endif

/* Check the decoder is open and not failed. */
ptlf_status ptlf_check_open(const ptlf_decoder *d);

/* Parse a 144-byte camera record (no validation). */
void ptlf_parse_camera(const uint8_t *r, ptlf_camera *cam);

#if PTLF_MODEL || PTLF_IMAGE_MODEL
/* §9.1: the caller's light (|component| <= 2^24, not all 0) as the unit
 * vector l[0..2] in q14; PTLF_E_ARGUMENT otherwise. Both relights (§9,
 * §15.5) start from it (relight.c). */
ptlf_status ptlf_normalise_light(const int32_t light[3], int32_t l[3]);
#endif

/* §9.4's and §15.5's last step, the same in both: the luminance y (q14)
 * times each chromaticity code, out[0..2] = min(255, rshr(y c, 14)). */
static inline void ptlf_shade(uint32_t y, const uint8_t *chroma, size_t plane,
                              size_t q, uint32_t out[3])
{
    int k;
    for (k = 0; k < 3; k++) {
        uint32_t v = (y * chroma[(size_t)k * plane + q] + 8192u) >> 14;
        out[k] = v > 255u ? 255u : v;
    }
}

/* Spec §9.4 for one pixel q of a camera's planes: out[0..2] = R, G, B.
 * The block loop of relight.c computes the same arithmetic for many
 * pixels at once; the renderer samples single pixels. */
static inline void ptlf_relight_pixel(const ptlf_relight_setup *s,
                                      const ptlf_planes *p, size_t q,
                                      uint32_t out[3])
{
    size_t plane = (size_t)p->width * p->height;
    int32_t l = s->k, t;
    uint32_t y;
    int k;
    if (s->use_front)
        for (k = 0; k < 6; k++)
            l += s->wf[k] * (int32_t)p->lum_front[(size_t)k * plane + q];
    if (s->use_back)
        for (k = 0; k < 6; k++)
            l += s->wb[k] * (int32_t)p->lum_back[(size_t)k * plane + q];
    t = l + 512;
    y = t < 0 ? 0u : (uint32_t)t >> 10;
    ptlf_shade(y, p->chroma, plane, q, out);
}

/* Builds for size keep one out-of-line copy of it (relight.c), which
 * relight.c and render_rows.c share; other builds inline it. */
#ifdef __OPTIMIZE_SIZE__
void ptlf_relight_pixel_small(const ptlf_relight_setup *s,
                              const ptlf_planes *p, size_t q, uint32_t out[3]);
#define PTLF_RELIGHT_PIXEL ptlf_relight_pixel_small
#else
#define PTLF_RELIGHT_PIXEL ptlf_relight_pixel
#endif

#if PTLF_MODEL
/* §15.5 after the dot product: acc = K + sum W_j c_j modulo 2^32 (the
 * true L is below 2^31 in magnitude, Q1), to Y' of pixel q (column col,
 * row row): Y clamped to [0, 8], cut at the pixel's horizon, times its
 * visibility V. */
static inline uint32_t ptlf_model_y_at(const ptlf_relight_setup *s,
                                       const ptlf_planes *p, size_t q,
                                       size_t col, size_t row, uint32_t acc)
{
    int32_t L = acc < 0x80000000u ? (int32_t)acc : -(int32_t)(~acc) - 1;
    uint32_t y, v = 16384;
    L = ptlf_asr32(L + 512, 10);
    y = L < 0 ? 0u : (uint32_t)L;
    if (y > (1u << 17))
        y = 1u << 17;
    if (s->horizon) {
        size_t plane = (size_t)p->width * p->height;
        /* the octahedral code's cell centre: odd U, V' (never 0) */
        int32_t U = 2 * (int32_t)p->horizon[q] - 255,
                V = 2 * (int32_t)p->horizon[plane + q] - 255;
        int32_t au = U < 0 ? -U : U, av = V < 0 ? -V : V;
        int32_t nz = 255 - au - av, nx = U, ny = V;
        if (nz < 0) {
            nx = U < 0 ? av - 255 : 255 - av;
            ny = V < 0 ? au - 255 : 255 - au;
        }
        /* |n| components <= 255, |l| <= 2^14: below 2^24 */
        if (nx * s->lx_q14 + ny * s->ly_q14 + nz * s->lz_q14 <= 0)
            return 0;
    }
    if (s->visibility && !s->vis_all) {
        size_t r = ((size_t)p->width + 7) / 8, base = row * r + col / 8;
        size_t bits = r * p->height;
        int k;
        v = 0;
        for (k = 0; k < 3; k++)
            v += ((uint32_t)p->visibility[(size_t)s->dir[k] * bits + base] >>
                      (col % 8) & 1u) *
                 s->omega[k];
    }
    return (y * v + 8192u) >> 14; /* y v <= 2^31 */
}

/* The same for pixel q = row * width + col. */
static inline uint32_t ptlf_model_y(const ptlf_relight_setup *s,
                                    const ptlf_planes *p, size_t q,
                                    uint32_t acc)
{
    return ptlf_model_y_at(s, p, q, q % p->width, q / p->width, acc);
}

/* §15.5 for one pixel q: out[0..2] = R, G, B. */
static inline void ptlf_model_pixel(const ptlf_relight_setup *s,
                                    const ptlf_planes *p, size_t q,
                                    uint32_t out[3])
{
    size_t plane = (size_t)p->width * p->height;
    uint32_t acc = (uint32_t)s->k;
    int j;
    for (j = 0; j < PTLF_MODEL_K_MAX; j++)
        acc += (uint32_t)s->w[j] * p->lum_model[(size_t)j * plane + q];
    ptlf_shade(ptlf_model_y(s, p, q, acc), p->chroma, plane, q, out);
}

#ifdef __OPTIMIZE_SIZE__
void ptlf_model_pixel_small(const ptlf_relight_setup *s, const ptlf_planes *p,
                            size_t q, uint32_t out[3]);
#define PTLF_MODEL_PIXEL ptlf_model_pixel_small
#else
#define PTLF_MODEL_PIXEL ptlf_model_pixel
#endif
/* One camera pixel by whichever relight its setup is for. */
#define PTLF_PIXEL(s, p, q, out)                                               \
    do {                                                                       \
        if ((s)->model)                                                        \
            PTLF_MODEL_PIXEL(s, p, q, out);                                    \
        else                                                                   \
            PTLF_RELIGHT_PIXEL(s, p, q, out);                                  \
    } while (0)
#else
#define PTLF_PIXEL(s, p, q, out) PTLF_RELIGHT_PIXEL(s, p, q, out)
#endif

/* A zstd frame as its header describes it (zstd_frame.c, spec §7). */
typedef struct {
    uint32_t header_size; /* bytes of the frame header, 6..18 */
    uint32_t block_max;   /* Block_Maximum_Size: min(Window_Size, 128 KiB) */
    uint8_t checksum;     /* Content_Checksum_Flag */
} ptlf_zstd_frame;

/* The header rules of §7 step 1 (R28) from the frame's first bytes. */
ptlf_status ptlf_zstd_parse_header(const uint8_t *head, size_t head_len,
                                   uint64_t stored_length, uint64_t raw_length,
                                   ptlf_zstd_frame *f);
/* §7 step 1 for a chunk: the header and the block walk W1-W5; returns
 * PTLF_E_ZSTD_FRAME (or a read error) when they fail. *block_fault gets
 * step 2's block-header faults (reserved type, Block_Size over
 * Block_Maximum_Size: PTLF_E_ZSTD_DATA), which are reported only after the
 * whole walk has passed. */
ptlf_status ptlf_zstd_walk(ptlf_decoder *d, const ptlf_chunk *c,
                           ptlf_zstd_frame *f, ptlf_status *block_fault);

/* Zstd glue (zstd_glue.c): workspace bytes for zstd, 0 when compiled out. */
size_t ptlf_zstd_workspace_size(void);
/* Decompress a chunk whose walk passed into dst (raw_length bytes): the
 * rest of §7 step 2 (R29). */
ptlf_status ptlf_zstd_decode(ptlf_decoder *d, const ptlf_chunk *c,
                             const ptlf_zstd_frame *f, uint8_t *dst);

/* The caller's zstd decompressor (ptlf_set_zstd_hook, zstd_hook.c): on by
 * default, off by default without zstd (the device builds). */
#ifndef PTLF_ZSTD_HOOK
#ifdef PTLF_NO_ZSTD
#define PTLF_ZSTD_HOOK 0
#else
#define PTLF_ZSTD_HOOK 1
#endif
#endif
#if PTLF_ZSTD_HOOK
/* Decompress a chunk whose walk passed through d->zstd_fn into dst
 * (raw_length bytes); the frame is staged after the plane in dst for files
 * read through a callback. */
ptlf_status ptlf_zstd_hook_decode(ptlf_decoder *d, const ptlf_chunk *c,
                                  uint8_t *dst, size_t dst_size);
#endif

/* Where the zstd context lives in the workspace: after the staging block. */
static inline size_t ptlf_ws_zstd_offset(const ptlf_limits *lim)
{
    return ((size_t)lim->io_block + 63u) & ~(size_t)63u;
}

#endif
