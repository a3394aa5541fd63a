/*
 * globals.c - the global chunks CAMS, LGHT, TOPO, META (spec §6.1-6.4):
 * their validation at open (rules R20-R26) and their accessors.
 */
#include <stddef.h>

#include "ptlf_internal.h"

/* Bytes 16-143 of a record (position, frame, depth range, scales, biases,
 * all little-endian) are the fields of ptlf_camera from position_q16 on,
 * in the same order with no padding: on little-endian targets one copy. */
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#define CAMERA_COPY                                                        \
    (offsetof(ptlf_camera, position_q16) == 16 &&                          \
     offsetof(ptlf_camera, axis_q30) == 28 &&                              \
     offsetof(ptlf_camera, depth_near_q16) == 64 &&                        \
     offsetof(ptlf_camera, depth_far_q16) == 68 &&                         \
     offsetof(ptlf_camera, scale_q24) == 72 &&                             \
     offsetof(ptlf_camera, bias) == 120 && sizeof(ptlf_camera) == 144)
#else
#define CAMERA_COPY 0
#endif

void ptlf_parse_camera(const uint8_t *r, ptlf_camera *cam)
{
    int i, j;
    cam->width = ptlf_load32(r);
    cam->height = ptlf_load32(r + 4);
    cam->projection = r[8];
    cam->extent_q16 = ptlf_load32(r + 12);
    if (CAMERA_COPY) {
        memcpy((uint8_t *)cam + 16, r + 16, 128);
        return;
    }
    for (i = 0; i < 3; i++)
        cam->position_q16[i] = ptlf_loadi32(r + 16 + 4 * i);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            cam->axis_q30[i][j] = ptlf_loadi32(r + 28 + 12 * i + 4 * j);
    cam->depth_near_q16 = ptlf_loadi32(r + 64);
    cam->depth_far_q16 = ptlf_loadi32(r + 68);
    for (i = 0; i < 6; i++) {
        cam->scale_q24[0][i] = ptlf_load32(r + 72 + 4 * i);
        cam->scale_q24[1][i] = ptlf_load32(r + 96 + 4 * i);
        cam->bias[0][i] = ptlf_lei16(r + 120 + 2 * i);
        cam->bias[1][i] = ptlf_lei16(r + 132 + 2 * i);
    }
}

/* a.b modulo 2^64: each product of int32 fits in int64, and every use
 * below reads the sum where its true value is representable. */
static uint64_t dot3(const int32_t *a, const int32_t *b)
{
    return (uint64_t)((int64_t)a[0] * b[0]) + (uint64_t)((int64_t)a[1] * b[1]) +
           (uint64_t)((int64_t)a[2] * b[2]);
}

/* Rule C3: |x.x - 1|, |x.y|, |y.y - 1|, |y.z|, |z.z - 1|, |z.x| at most
 * 2^-10, then a right-handed frame. A squared length is at most 3 * 2^62,
 * exact in 64 unsigned bits; once it is within tolerance every component
 * of that vector is below 2^30 + 2^20, so each dot product with a vector
 * already checked is below 2^63 in magnitude. (A component beyond
 * 2^30 + 2^21 fails its length test: no separate bound is needed.) */
static int frame_valid(const int32_t ax[3][3])
{
    const uint64_t one = (uint64_t)1 << 60, tol = (uint64_t)1 << 50;
    int32_t cx[3];
    int i, k;
    for (i = 0; i < 3; i++)
        for (k = 0; k < 2; k++)
            if (dot3(ax[i], ax[i + k < 3 ? i + k : 0]) - (k ? 0 : one) + tol >
                2 * tol)
                return 0; /* |dot - target| > tol */
    /* x cross y, each component shifted right by 30 (spec C3 allows it):
     * for frames that passed the tests above it is z within 2^-9 (so each
     * component is below 2^31), and the sign of its dot with z is that of
     * the exact determinant. */
    for (i = 0; i < 3; i++) {
        int a = i < 2 ? i + 1 : 0, b = i > 0 ? i - 1 : 2;
        cx[i] = (int32_t)ptlf_asr64((int64_t)ax[0][a] * ax[1][b] -
                                        (int64_t)ax[0][b] * ax[1][a],
                                    30);
    }
    /* > 0 as a signed value */
    return dot3(cx, ax[2]) - 1u < ((uint64_t)1 << 63) - 1u;
}

/* C1-C6 for one record. */
static ptlf_status check_camera(ptlf_decoder *d, const uint8_t *r)
{
    ptlf_camera cam;
    /* light fields: profile 1, and 3 (C1-C4 as profile 1; C5's scales are
     * reserved, the model's are in QUAN: C6) */
#if PTLF_IMAGE_MODEL
    int lf = d->profile == PTLF_PROFILE_LIGHT_FIELD ||
             d->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL;
#else
    int lf = d->profile != PTLF_PROFILE_PTM_2D;
#endif
    int back = (d->flags & PTLF_FLAG_HAS_BACK) != 0;
#if PTLF_IMAGE_MODEL
    /* profiles 3 and 4 quantise in QUAN and QLIN: the scales are C6's */
    int front = d->profile == PTLF_PROFILE_LIGHT_FIELD ||
                d->profile == PTLF_PROFILE_PTM_2D;
#elif PTLF_MODEL
    int front = d->profile != PTLF_PROFILE_LIGHT_FIELD_MODEL;
#else
    const int front = 1;
#endif
    int h, k;
    ptlf_parse_camera(r, &cam);
    if (r[9] || r[10] || r[11])
        return PTLF_E_RESERVED;
    if (cam.width < 1 || cam.width > PTLF_MAX_DIMENSION || cam.height < 1 ||
        cam.height > PTLF_MAX_DIMENSION)
        return PTLF_E_CAMERA; /* C1 */
    if (cam.projection != (lf ? PTLF_PROJ_PARABOLIC : PTLF_PROJ_PLANAR) ||
        cam.extent_q16 < 1 || cam.extent_q16 > 65536u ||
        (!lf && cam.extent_q16 != 65536u))
        return PTLF_E_CAMERA; /* projection, C2 */
    if (!frame_valid((const int32_t(*)[3])cam.axis_q30))
        return PTLF_E_CAMERA; /* C3 */
    if (lf) { /* C4 */
        if (cam.depth_near_q16 < 0 || cam.depth_near_q16 >= cam.depth_far_q16)
            return PTLF_E_CAMERA;
    } else {
        /* The 14 words from byte 16: position 0, the identity frame (1.0
         * at words 3, 7, 11), depth range 0. */
        for (k = 0; k < 14; k++)
            if (ptlf_load32(r + 16 + 4 * k) !=
                (k % 4 == 3 && k < 12 ? (uint32_t)1 << 30 : 0u))
                return PTLF_E_CAMERA;
    }
    for (h = 0; h < 2; h++) { /* C5, C6 */
        for (k = 0; k < 6; k++) {
            uint32_t sc = cam.scale_q24[h][k];
            int32_t b = cam.bias[h][k];
            uint32_t mag = 255u + (uint32_t)(b < 0 ? -b : b);
            if (h == 1 ? !back : !front) {
                if (sc != 0 || b != 0)
                    return PTLF_E_RESERVED;
            } else if (sc < 1 || (uint64_t)sc * mag > ((uint64_t)1 << 27)) {
                return PTLF_E_CAMERA;
            }
        }
    }
    if (cam.width > d->lim.max_width || cam.height > d->lim.max_height)
        return PTLF_E_LIMIT;
    return PTLF_OK;
}

/* L2, L3 for one light: direction of unit length within 2^-10, use flags
 * naming a hemisphere the file has. */
static ptlf_status check_light(const ptlf_decoder *d, const uint8_t *l)
{
    int32_t x = ptlf_lei16(l), y = ptlf_lei16(l + 2), z = ptlf_lei16(l + 4);
    /* Each square is at most 2^30, so the sum fits in 32 bits; the test is
     * |n2 - 2^28| <= 2^18. */
    uint32_t n2 = (uint32_t)(x * x) + (uint32_t)(y * y) + (uint32_t)(z * z);
    if (l[7] != 0 || (l[6] & 0xfcu) != 0)
        return PTLF_E_RESERVED;
    if (n2 - (((uint32_t)1 << 28) - ((uint32_t)1 << 18)) > ((uint32_t)1 << 19))
        return PTLF_E_LIGHTS; /* L2 */
    if (l[6] == 0 || ((l[6] & 2u) && !(d->flags & PTLF_FLAG_HAS_BACK)))
        return PTLF_E_LIGHTS; /* L3 */
    return PTLF_OK;
}

/* T2, T3 for one triangle: three distinct cameras. */
static ptlf_status check_triangle(const ptlf_decoder *d, const uint8_t *t)
{
    uint32_t a = ptlf_le16(t), b = ptlf_le16(t + 2), e = ptlf_le16(t + 4);
    if (a >= d->camera_count || b >= d->camera_count ||
        e >= d->camera_count || a == b || b == e || a == e)
        return PTLF_E_TOPOLOGY;
    return PTLF_OK;
}

/* CAMS, LGHT and TOPO: bytes before the records, bytes a record. */
static const uint8_t rec_heads[3] = {0, 8, 4}, rec_sizes[3] = {144, 8, 6};

/* CAMS, LGHT and TOPO (R20-R24), rank 0, 1, 2 of the global types: a head
 * of 0, 8 or 4 bytes that gives the record count, then that many records
 * of 144, 8 or 6 bytes, each checked. */
static ptlf_status check_table(ptlf_decoder *d, const ptlf_chunk *c,
                               unsigned rank)
{
    uint8_t r[PTLF_CAMERA_RECORD_SIZE];
    uint32_t head = rec_heads[rank], size = rec_sizes[rank], count, i;
    ptlf_status e = rank == 0   ? PTLF_E_CHUNK_LENGTH /* R20 */
                    : rank == 1 ? PTLF_E_LIGHTS        /* R23 */
                                : PTLF_E_TOPOLOGY;     /* R24 */
    ptlf_status s;
    if (c->raw_length < head)
        return e;
    s = ptlf_read(d, c->offset, r, head);
    if (s != PTLF_OK)
        return s;
    /* CAMS: camera_count (>= 1) records; LGHT: at most 65536 lights; TOPO:
     * 1 to 2 * camera_count triangles (T1) */
    count = rank == 0 ? d->camera_count : ptlf_load32(r + head - 4);
    if (rank == 1) {
        d->tau_q14 = ptlf_le16(r);
        d->light_count = count;
    } else if (rank == 2) {
        d->triangle_count = count;
    }
    if (count < (rank == 1 ? 0u : 1u) ||
        count > (rank == 1 ? 65536u : 2u * d->camera_count) ||
        c->raw_length != head + (uint64_t)size * count)
        return e;
    if (rank == 1) {
        if (ptlf_le16(r + 2) != 0)
            return PTLF_E_RESERVED;
        /* L1: 0 for PTM_2D and LIGHT_FIELD_MODEL */
        if (d->tau_q14 >= 16384u ||
            (d->profile != PTLF_PROFILE_LIGHT_FIELD && d->tau_q14 != 0))
            return PTLF_E_LIGHTS; /* L1 */
    }
    for (i = 0; i < count; i++) {
        s = ptlf_read(d, c->offset + head + (uint64_t)i * size, r, size);
        if (s == PTLF_OK)
            s = rank == 0   ? check_camera(d, r) /* R21, R22 */
                : rank == 1 ? check_light(d, r)
                            : check_triangle(d, r);
        if (s != PTLF_OK)
            return s;
    }
    return PTLF_OK;
}

static ptlf_status check_meta(ptlf_decoder *d, const ptlf_chunk *c)
{
    /* Keys are compared through two 256-byte halves of the staging block
     * (io_block >= 512), so this works the same for both open modes. */
    uint8_t *prev = d->ws, *cur = d->ws + 256, *t;
    uint32_t prev_len = 0, pos = 4, len, i, kl, vl, j;
    uint8_t h[4];
    ptlf_status s;
    if (c->raw_length < 4 || c->raw_length > 1048576u)
        return PTLF_E_METADATA;
    len = (uint32_t)c->raw_length; /* so positions fit in 32 bits */
    s = ptlf_read(d, c->offset, h, 4);
    if (s != PTLF_OK)
        return s;
    d->meta_count = ptlf_load32(h);
    if (d->meta_count < 1 || d->meta_count > 256u)
        return PTLF_E_METADATA;
    for (i = 0; i < d->meta_count; i++) {
        int cmp;
        if (len - pos < 4)
            return PTLF_E_METADATA;
        s = ptlf_read(d, c->offset + pos, h, 4);
        if (s != PTLF_OK)
            return s;
        kl = ptlf_le16(h);
        vl = ptlf_le16(h + 2);
        pos += 4;
        if (kl < 1 || kl > 255u || len - pos < kl + vl)
            return PTLF_E_METADATA; /* M1 */
        s = ptlf_read(d, c->offset + pos, cur, kl);
        if (s != PTLF_OK)
            return s;
        for (j = 0; j < kl; j++)
            if ((uint8_t)(cur[j] - 0x21u) > 0x7eu - 0x21u)
                return PTLF_E_METADATA; /* M2: 0x21 .. 0x7e */
        /* M3: strictly after the previous key (unsigned bytes, a prefix
         * first); the first key is after the empty one */
        cmp = ptlf_bytecmp(prev, cur, prev_len < kl ? prev_len : kl);
        if (cmp > 0 || (cmp == 0 && prev_len >= kl))
            return PTLF_E_METADATA;
        pos += kl + vl;
        t = prev;
        prev = cur;
        cur = t;
        prev_len = kl;
    }
    if (pos != len)
        return PTLF_E_METADATA; /* M1 */
    return PTLF_OK;
}

/* R26: a per-camera chunk's length against its camera's dimensions (at
 * most 8192 x 8192 by C1, so every plane length fits in 32 bits). *wh is
 * the camera record's width and height, read when the camera changes. */
static ptlf_status check_plane_length(ptlf_decoder *d, const ptlf_chunk *c,
                                      uint32_t *cam, uint8_t wh[8])
{
    uint32_t width, pixels, want = 0;
    unsigned rank;
    if (c->camera != *cam) {
        ptlf_status s = ptlf_read(
            d, d->cams_offset + (uint64_t)c->camera * PTLF_CAMERA_RECORD_SIZE,
            wh, 8);
        if (s != PTLF_OK)
            return s;
        *cam = c->camera;
    }
    width = ptlf_load32(wh);
    pixels = width * ptlf_load32(wh + 4);
    rank = ptlf_known_rank(c->type, 0);
    if (rank < 4) /* LUMF, LUMB: 6 bytes a pixel; CHRM 3; DPTH 2 */
        want = (rank < 2 ? 6u : 5u - rank) * pixels;
#if PTLF_IMAGE_MODEL
    else if (rank == RANK_LUMQ && d->profile == PTLF_PROFILE_IMAGE_MODEL)
        want = d->planes * pixels; /* §16.4: P planes (P <= 48, C1) */
#endif
    else if (rank < PTLF_CAMERA_TYPES)
        return PTLF_OK; /* LUMQ, HNRM, VISB: R34, after MODL and VDIR */
    else if (c->filter == PTLF_FILTER_ROW_DELTA &&
             c->raw_length != ptlf_udiv64(c->raw_length, width) * width)
        return PTLF_E_CHUNK_LENGTH; /* §7 ancillary */
    if (want && c->raw_length != want)
        return PTLF_E_CHUNK_LENGTH;
    return PTLF_OK;
}

/* R19 for every global chunk (they are the first entries), then R20-R26
 * chunk by chunk in index order: the global chunks (CAMS first), then the
 * per-camera ones. */
ptlf_status ptlf_check_globals(ptlf_decoder *d)
{
    uint32_t i, cam = PTLF_GLOBAL, crc;
    uint8_t wh[8];
    int pass;
#if PTLF_IMAGE_MODEL
    int p4 = d->profile == PTLF_PROFILE_IMAGE_MODEL;
#endif
    for (pass = 0; pass < 2; pass++) {
        for (i = 0; i < d->chunk_count; i++) {
            ptlf_chunk c;
            ptlf_status s = ptlf_get_chunk(d, i, &c);
            if (s == PTLF_OK) {
                if (pass == 0) {
                    if (c.camera != PTLF_GLOBAL)
                        break;
                    s = ptlf_crc_range(d, c.offset, c.stored_length, &crc);
                    if (s == PTLF_OK && crc != c.crc)
                        s = PTLF_E_CHUNK_CRC;
                } else if (c.camera != PTLF_GLOBAL) {
#if PTLF_IMAGE_MODEL
                    /* R35 and BTAB/CHRM presence after R25, before R26 */
                    if (p4 && cam == PTLF_GLOBAL) {
                        s = ptlf_check_image_modl(d);
                        if (s != PTLF_OK)
                            return s;
                    }
#endif
                    s = check_plane_length(d, &c, &cam, wh);
                } else if (ptlf_known_rank(c.type, 1) == 3) {
                    s = check_meta(d, &c);
                } else if (ptlf_known_rank(c.type, 1) < 3) {
                    s = check_table(d, &c, ptlf_known_rank(c.type, 1));
                }
            }
            if (s != PTLF_OK)
                return ptlf_fail(d, s, i);
        }
    }
#if PTLF_MODEL
    if (d->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL)
        return ptlf_check_model(d); /* R31-R34 */
#endif
#if PTLF_IMAGE_MODEL
    if (p4)
        return ptlf_check_image(d); /* R36, R37 */
#endif
    return PTLF_OK;
}

/* ---- accessors ---- */

/* The decoder starts with ptlf_info's fields in its order: get_info is
 * one copy. */
#define INFO_AT(f) offsetof(ptlf_decoder, f)
typedef char ptlf_info_layout[
    INFO_AT(profile) == offsetof(ptlf_info, profile) &&
            INFO_AT(camera_count) == offsetof(ptlf_info, camera_count) &&
            INFO_AT(file_size) == offsetof(ptlf_info, file_size) &&
            INFO_AT(tau_q14) == offsetof(ptlf_info, tau_q14) &&
            INFO_AT(light_count) == offsetof(ptlf_info, light_count) &&
            INFO_AT(meta_count) == offsetof(ptlf_info, meta_count) &&
            INFO_AT(meta_count) + 4 == sizeof(ptlf_info)
        ? 1
        : -1];

ptlf_status ptlf_get_info(ptlf_decoder *d, ptlf_info *info)
{
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!info)
        return PTLF_E_ARGUMENT;
    memcpy(info, d, sizeof *info);
    return PTLF_OK;
}

ptlf_status ptlf_get_model(ptlf_decoder *d, ptlf_model_info *m)
{
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!m)
        return PTLF_E_ARGUMENT;
    /* all 0 unless a profile 3 file was opened (the decoder starts zeroed) */
    m->basis = d->model[0];
    m->coef_count = d->model[1];
    m->horizon = d->model[2];
    m->visibility = d->model[3];
    m->direction_count = d->vdir_count;
    m->vdir_triangle_count = d->vdir_triangles;
    /* profile 4's fields: all 0 unless a profile 4 file was opened */
#if PTLF_IMAGE_MODEL
    m->layout = d->layout;
    m->min_lz_q14 = d->min_lz_q14;
    m->plane_count = d->planes;
    m->sample_count = d->btab_count;
    m->grid = d->btab_grid;
    m->rbf_k_q16 = d->btab_k_q16;
#else
    m->layout = m->min_lz_q14 = m->plane_count = 0;
    m->sample_count = m->grid = m->rbf_k_q16 = 0;
#endif
    return PTLF_OK;
}

ptlf_status ptlf_get_qlin(ptlf_decoder *d, uint32_t i, int32_t *scale_q24,
                          int32_t *offset_q24)
{
    uint8_t r[8];
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
#if !PTLF_IMAGE_MODEL
    (void)r;
    (void)i;
    (void)scale_q24;
    (void)offset_q24;
    return PTLF_E_ARGUMENT; /* no profile 4 file opens */
#else
    if (!scale_q24 || !offset_q24 || d->profile != 4u ||
        i >= d->planes + (d->layout == 0 ? 3u : 0u))
        return PTLF_E_ARGUMENT;
    s = ptlf_read(d, d->qlin_offset + 8 * (uint64_t)i, r, 8);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, PTLF_GLOBAL);
    *scale_q24 = ptlf_lei32(r);
    *offset_q24 = ptlf_lei32(r + 4);
    return PTLF_OK;
#endif
}

ptlf_status ptlf_get_camera(ptlf_decoder *d, uint32_t camera, ptlf_camera *cam)
{
    uint8_t r[PTLF_CAMERA_RECORD_SIZE];
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!cam || camera >= d->camera_count)
        return PTLF_E_ARGUMENT;
    s = ptlf_read(d, d->cams_offset + (uint64_t)camera * PTLF_CAMERA_RECORD_SIZE,
                  r, sizeof r);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, 0);
    ptlf_parse_camera(r, cam);
    return PTLF_OK;
}

ptlf_status ptlf_get_light(ptlf_decoder *d, uint32_t i, int16_t dir_q14[3],
                           uint8_t *use)
{
    uint8_t l[8];
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!dir_q14 || i >= d->light_count)
        return PTLF_E_ARGUMENT;
    s = ptlf_read(d, d->lght_offset + 8u + 8u * (uint64_t)i, l, 8);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, PTLF_GLOBAL);
    dir_q14[0] = ptlf_lei16(l);
    dir_q14[1] = ptlf_lei16(l + 2);
    dir_q14[2] = ptlf_lei16(l + 4);
    if (use)
        *use = l[6];
    return PTLF_OK;
}

ptlf_status ptlf_get_triangle(ptlf_decoder *d, uint32_t i, uint16_t cams[3])
{
    uint8_t t[6];
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!cams || i >= d->triangle_count)
        return PTLF_E_ARGUMENT;
    s = ptlf_read(d, d->topo_offset + 4u + 6u * (uint64_t)i, t, 6);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, PTLF_GLOBAL);
    cams[0] = ptlf_le16(t);
    cams[1] = ptlf_le16(t + 2);
    cams[2] = ptlf_le16(t + 4);
    return PTLF_OK;
}

ptlf_status ptlf_get_meta(ptlf_decoder *d, uint32_t i, char *key,
                          size_t key_cap, uint8_t *value, size_t value_cap,
                          uint32_t *key_len, uint32_t *value_len)
{
    uint64_t pos = 4;
    uint32_t j, kl = 0, vl = 0;
    uint8_t h[4];
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (i >= d->meta_count)
        return PTLF_E_ARGUMENT;
    /* Entries are variable-length: walk from the first (at most 256). */
    for (j = 0; j <= i; j++) {
        s = ptlf_read(d, d->meta_offset + pos, h, 4);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, PTLF_GLOBAL);
        kl = ptlf_le16(h);
        vl = ptlf_le16(h + 2);
        if (j < i)
            pos += 4u + (uint64_t)kl + vl;
    }
    pos += 4;
    if (key_len)
        *key_len = kl;
    if (value_len)
        *value_len = vl;
    if ((key && key_cap < (size_t)kl + 1u) || (value && value_cap < vl))
        return PTLF_E_BUFFER;
    if (key) {
        s = ptlf_read(d, d->meta_offset + pos, key, kl);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, PTLF_GLOBAL);
        key[kl] = '\0';
    }
    if (value) {
        s = ptlf_read(d, d->meta_offset + pos + kl, value, vl);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, PTLF_GLOBAL);
    }
    return PTLF_OK;
}
