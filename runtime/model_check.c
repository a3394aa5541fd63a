/*
 * model_check.c - profile 3's part of phase C (spec 1.1 §10, §15): after
 * R17-R26, MODL (R31), then the presence of VDIR, HNRM and VISB as that
 * MODL names them, QUAN (R32), VDIR (R33) and the lengths of the LUMQ,
 * HNRM and VISB planes (R34), in that order. Every structure is read
 * through the decoder a record at a time, so the same code serves both
 * open modes with the workspace's fixed staging block.
 */
#include "ptlf_internal.h"

#if PTLF_MODEL

/* The global entries of MODL, QUAN, VDIR (index numbers; PTLF_GLOBAL when
 * absent) and their raw lengths. */
typedef struct model_chunks {
    uint32_t at[3];
    uint64_t len[3];
    uint64_t off_modl;
} model_chunks;

static ptlf_status find_globals(ptlf_decoder *d, model_chunks *m)
{
    uint32_t i;
    m->at[0] = m->at[1] = m->at[2] = PTLF_GLOBAL;
    m->len[0] = m->len[1] = m->len[2] = 0;
    m->off_modl = 0;
    for (i = 0; i < d->chunk_count; i++) {
        ptlf_chunk c;
        unsigned r;
        ptlf_status s = ptlf_get_chunk(d, i, &c);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        if (c.camera != PTLF_GLOBAL)
            break; /* the global group comes first (R13) */
        r = ptlf_known_rank(c.type, 1);
        if (r >= RANK_MODL && r <= RANK_VDIR) {
            m->at[r - RANK_MODL] = i;
            m->len[r - RANK_MODL] = c.raw_length;
            if (r == RANK_MODL)
                m->off_modl = c.offset;
        }
    }
    return PTLF_OK;
}

/* R31: MODL is 16 bytes, P1-P4, then its reserved bytes. */
static ptlf_status check_modl(ptlf_decoder *d, const model_chunks *m)
{
    uint8_t b[16];
    ptlf_status s;
    int j;
    if (m->len[0] != 16)
        return PTLF_E_MODEL;
    s = ptlf_read(d, m->off_modl, b, 16);
    if (s != PTLF_OK)
        return s;
    if (b[0] != 1 || b[1] != 9 || b[2] > 1 || b[3] > 1)
        return PTLF_E_MODEL; /* P1 QUAD9, P2 its 9 coefficients, P3, P4 */
    for (j = 4; j < 16; j++)
        if (b[j] != 0)
            return PTLF_E_RESERVED;
    memcpy(d->model, b, 4);
    return PTLF_OK;
}

/* §4 for profile 3: VDIR iff MODL names a visibility, per camera HNRM iff
 * it names a horizon and VISB iff a visibility. In index order: a
 * forbidden chunk is R12's status at its entry, a missing one R17's when
 * its group ends. */
static ptlf_status check_presence(ptlf_decoder *d)
{
    uint32_t i, group = PTLF_GLOBAL;
    unsigned want_g = d->model[3] ? 1u << RANK_VDIR : 0u;
    unsigned want_c = (d->model[2] ? 1u << RANK_HNRM : 0u) |
                      (d->model[3] ? 1u << RANK_VISB : 0u);
    unsigned seen = 0;
    for (i = 0; i <= d->chunk_count; i++) {
        ptlf_chunk c;
        unsigned r, want;
        ptlf_status s;
        c.camera = 0xFFFFFFFEu; /* past the last entry: the end of a group */
        if (i < d->chunk_count) {
            s = ptlf_get_chunk(d, i, &c);
            if (s != PTLF_OK)
                return ptlf_fail(d, s, i);
        }
        want = group == PTLF_GLOBAL ? want_g : want_c;
        if (c.camera != group) {
            if ((seen & want) != want)
                return ptlf_fail(d, PTLF_E_CHUNK_MISSING, PTLF_GLOBAL);
            group = c.camera;
            seen = 0;
            want = group == PTLF_GLOBAL ? want_g : want_c;
        }
        if (i == d->chunk_count)
            break;
        r = ptlf_known_rank(c.type, c.camera == PTLF_GLOBAL);
        /* the optional ones: VDIR (global), HNRM and VISB (camera) */
        if (r >= (c.camera == PTLF_GLOBAL ? RANK_VDIR : RANK_HNRM) &&
            r <= (c.camera == PTLF_GLOBAL ? RANK_VDIR : RANK_VISB)) {
            if (!(want >> r & 1u))
                return ptlf_fail(d, PTLF_E_CHUNK_UNKNOWN, i);
            seen |= 1u << r;
        }
    }
    return PTLF_OK;
}

/* R32: QUAN's length, then per record Q1 and its reserved field. */
static ptlf_status check_quan(ptlf_decoder *d, const model_chunks *m)
{
    uint64_t n = (uint64_t)d->model[1] * d->camera_count, i;
    if (m->len[1] != 8 * n)
        return PTLF_E_CHUNK_LENGTH;
    for (i = 0; i < n; i++) {
        uint8_t q[8];
        uint32_t sc, mag;
        int32_t b;
        ptlf_status s = ptlf_read(d, d->quan_offset + 8 * i, q, 8);
        if (s != PTLF_OK)
            return s;
        sc = ptlf_load32(q);
        b = ptlf_lei16(q + 4);
        mag = 255u + (uint32_t)(b < 0 ? -b : b);
        if (sc < 1 || (uint64_t)sc * mag > ((uint64_t)1 << 27))
            return PTLF_E_CAMERA; /* Q1 */
        if (ptlf_le16(q + 6) != 0)
            return PTLF_E_RESERVED;
    }
    return PTLF_OK;
}

static ptlf_status vdir_dir(ptlf_decoder *d, uint32_t i, uint8_t r[8],
                            int32_t v[3])
{
    ptlf_status s = ptlf_read(d, d->vdir_offset + 8 + 8 * (uint64_t)i, r, 8);
    v[0] = ptlf_lei16(r);
    v[1] = ptlf_lei16(r + 2);
    v[2] = ptlf_lei16(r + 4);
    return s;
}

ptlf_status ptlf_vdir_triangle(ptlf_decoder *d, uint32_t t, uint16_t e[3],
                               int32_t v[3][3])
{
    uint8_t tb[6], r[8];
    int k;
    ptlf_status s = ptlf_read(
        d, d->vdir_offset + 8 + 8 * (uint64_t)d->vdir_count + 6 * (uint64_t)t,
        tb, 6);
    for (k = 0; k < 3; k++) {
        e[k] = ptlf_le16(tb + 2 * k);
        v[k][0] = v[k][1] = v[k][2] = 0;
        if (s == PTLF_OK && e[k] < d->vdir_count)
            s = vdir_dir(d, e[k], r, v[k]);
    }
    return s;
}

/* R33: V1 (counts, then the length), V2 and the reserved field of each
 * direction, V3 and V4 of each triangle. */
static ptlf_status check_vdir(ptlf_decoder *d, const model_chunks *m)
{
    uint8_t h[8];
    uint32_t D, T, i;
    ptlf_status s;
    if (m->len[2] < 8)
        return PTLF_E_LIGHTS;
    s = ptlf_read(d, d->vdir_offset, h, 8);
    if (s != PTLF_OK)
        return s;
    D = ptlf_load32(h);
    T = ptlf_load32(h + 4);
    if (D < 4 || D > 2562 || T < 1 || T > 2 * D ||
        m->len[2] != 8 + 8 * (uint64_t)D + 6 * (uint64_t)T)
        return PTLF_E_LIGHTS; /* V1 */
    d->vdir_count = D;
    d->vdir_triangles = T;
    for (i = 0; i < D; i++) {
        int32_t v[3];
        uint32_t n2;
        s = vdir_dir(d, i, h, v);
        if (s != PTLF_OK)
            return s;
        /* each square is at most 2^30: the sum fits in 32 bits */
        n2 = (uint32_t)(v[0] * v[0]) + (uint32_t)(v[1] * v[1]) +
             (uint32_t)(v[2] * v[2]);
        if (n2 - (((uint32_t)1 << 28) - ((uint32_t)1 << 18)) >
            ((uint32_t)1 << 19))
            return PTLF_E_LIGHTS; /* V2: |n2 - 2^28| <= 2^18 */
        if (ptlf_le16(h + 6) != 0)
            return PTLF_E_RESERVED;
    }
    for (i = 0; i < T; i++) {
        uint16_t e[3];
        int32_t v[3][3];
        s = ptlf_vdir_triangle(d, i, e, v);
        if (s != PTLF_OK)
            return s;
        if (e[0] >= D || e[1] >= D || e[2] >= D || e[0] == e[1] ||
            e[1] == e[2] || e[0] == e[2])
            return PTLF_E_LIGHTS; /* V3 */
        if (ptlf_det3(v[0], v[1], v[2]) <= 0)
            return PTLF_E_LIGHTS; /* V4: counter-clockwise from outside */
    }
    return PTLF_OK;
}

/* R34: LUMQ k, HNRM 2 bytes a pixel, VISB D bit planes of ceil(w/8) bytes
 * a row (C1: at most 8192 x 8192, D <= 2562: below 2^43, 64-bit). */
static ptlf_status check_lengths(ptlf_decoder *d)
{
    uint32_t i, cam = PTLF_GLOBAL, w = 0, h = 0;
    for (i = 0; i < d->chunk_count; i++) {
        ptlf_chunk c;
        uint64_t want;
        unsigned r;
        ptlf_status s = ptlf_get_chunk(d, i, &c);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        if (c.camera == PTLF_GLOBAL)
            continue;
        r = ptlf_known_rank(c.type, 0);
        if (r < RANK_LUMQ || r > RANK_VISB)
            continue;
        if (c.camera != cam) {
            uint8_t wh[8];
            s = ptlf_read(d, d->cams_offset + (uint64_t)c.camera *
                                                  PTLF_CAMERA_RECORD_SIZE,
                          wh, 8);
            if (s != PTLF_OK)
                return ptlf_fail(d, s, i);
            w = ptlf_load32(wh);
            h = ptlf_load32(wh + 4);
            cam = c.camera;
        }
        want = r == RANK_LUMQ   ? (uint64_t)d->model[1] * w * h
               : r == RANK_HNRM ? 2 * (uint64_t)w * h
                                : (uint64_t)d->vdir_count * ((w + 7u) / 8u) * h;
        if (c.raw_length != want)
            return ptlf_fail(d, PTLF_E_CHUNK_LENGTH, i);
    }
    return PTLF_OK;
}

ptlf_status ptlf_check_model(ptlf_decoder *d)
{
    model_chunks m;
    ptlf_status s = find_globals(d, &m);
    if (s != PTLF_OK)
        return s;
    /* R17 passed: MODL and QUAN are there */
    s = check_modl(d, &m);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, m.at[0]);
    s = check_presence(d);
    if (s != PTLF_OK)
        return s;
    s = check_quan(d, &m);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, m.at[1]);
    if (d->model[3]) {
        s = check_vdir(d, &m);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, m.at[2]);
    }
    return check_lengths(d);
}

#else
typedef int ptlf_model_check_empty; /* ISO C: no empty translation unit */
#endif
