/*
 * image_check.c - profile 4's part of phase C (spec 1.2 §10, §16): after
 * R25, MODL (R35) and the presence of BTAB and CHRM as that MODL names
 * them; after R26 (which needs P from MODL), QLIN (R36) and BTAB (R37).
 * Everything is read through the decoder a record (or a small block) at
 * a time, so both open modes share the code and the stack stays small.
 *
 * Compiled in when PTLF_IMAGE_MODEL is 1 (default).
 */
#include "ptlf_internal.h"

#if PTLF_IMAGE_MODEL

/* Kept out of line where the compiler honours it, so that their frames do
 * not add up on open's deepest path (Cortex-M4 stack report). */
#if defined(__GNUC__)
#define CHK_NOINLINE __attribute__((noinline))
#else
#define CHK_NOINLINE
#endif

/* The global entry of a rank (index number, PTLF_GLOBAL when absent). */
static ptlf_status find_global(ptlf_decoder *d, unsigned rank, ptlf_chunk *out,
                               uint32_t *at)
{
    uint32_t i;
    *at = PTLF_GLOBAL;
    memset(out, 0, sizeof *out);
    for (i = 0; i < d->chunk_count; i++) {
        ptlf_chunk c;
        ptlf_status s = ptlf_get_chunk(d, i, &c);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        if (c.camera != PTLF_GLOBAL)
            break; /* the global group comes first (R13) */
        if (ptlf_known_rank(c.type, 1) == rank) {
            *out = c;
            *at = i;
            break;
        }
    }
    return PTLF_OK;
}

/* k allowed for a basis (P6), 0 for an unknown basis (P5). */
static int coef_ok(uint32_t basis, uint32_t k)
{
    switch (basis) {
    case PTLF_BASIS_QUAD9:
        return k == 9;
    case PTLF_BASIS_PTM6:
        return k == 6;
    case PTLF_BASIS_HSH:
        return k == 4 || k == 9 || k == 16;
    case PTLF_BASIS_SH:
        return k == 4 || k == 9;
    default: /* RBF, BILINEAR */
        return k >= 1 && k <= 48;
    }
}

/* R35: MODL is 16 bytes, P5-P9, then bytes 7-15. */
static CHK_NOINLINE ptlf_status check_modl(ptlf_decoder *d, const ptlf_chunk *c)
{
    uint8_t b[16];
    uint32_t basis, k, layout, minlz;
    int sampled, j;
    ptlf_status s;
    if (c->raw_length != 16)
        return PTLF_E_MODEL;
    s = ptlf_read(d, c->offset, b, 16);
    if (s != PTLF_OK)
        return s;
    basis = b[0];
    k = b[1];
    layout = b[4];
    minlz = ptlf_le16(b + 5);
    sampled = basis == PTLF_BASIS_RBF || basis == PTLF_BASIS_BILINEAR;
    if (!(basis >= 1 && basis <= 4) && !sampled)
        return PTLF_E_MODEL; /* P5 */
    if (!coef_ok(basis, k))
        return PTLF_E_MODEL; /* P6 */
    if (b[2] != 0 || b[3] != 0)
        return PTLF_E_MODEL; /* P7 */
    if (sampled ? layout != PTLF_LAYOUT_MRGB : layout > PTLF_LAYOUT_RGB)
        return PTLF_E_MODEL; /* P8 */
    if (basis == PTLF_BASIS_HSH ? minlz > 16384u : minlz != 0)
        return PTLF_E_MODEL; /* P9 */
    for (j = 7; j < 16; j++)
        if (b[j] != 0)
            return PTLF_E_RESERVED;
    d->model[0] = b[0];
    d->model[1] = b[1];
    d->layout = b[4];
    d->min_lz_q14 = (uint16_t)minlz;
    d->planes = (uint8_t)(layout == PTLF_LAYOUT_RGB ? 3u * k : k);
    return PTLF_OK;
}

/* §4 for profile 4: BTAB iff the basis is sampled, camera 0's CHRM iff the
 * layout is LUM. In index order: a forbidden chunk is R12's status at its
 * entry, a missing one R17's. */
static CHK_NOINLINE ptlf_status check_presence(ptlf_decoder *d)
{
    int want_btab = d->model[0] >= PTLF_BASIS_RBF;
    int want_chrm = d->layout == PTLF_LAYOUT_LUM;
    int seen_btab = 0, seen_chrm = 0;
    uint32_t i;
    for (i = 0; i < d->chunk_count; i++) {
        ptlf_chunk c;
        ptlf_status s = ptlf_get_chunk(d, i, &c);
        int global;
        unsigned r;
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        global = c.camera == PTLF_GLOBAL;
        r = ptlf_known_rank(c.type, global);
        if (!global && seen_btab != want_btab)
            return ptlf_fail(d, PTLF_E_CHUNK_MISSING, PTLF_GLOBAL);
        if (global && r == RANK_BTAB) {
            if (!want_btab)
                return ptlf_fail(d, PTLF_E_CHUNK_UNKNOWN, i);
            seen_btab = 1;
        } else if (!global && r == 2) {
            if (!want_chrm)
                return ptlf_fail(d, PTLF_E_CHUNK_UNKNOWN, i);
            seen_chrm = 1;
        }
    }
    if (seen_btab != want_btab || seen_chrm != want_chrm)
        return ptlf_fail(d, PTLF_E_CHUNK_MISSING, PTLF_GLOBAL);
    return PTLF_OK;
}

ptlf_status ptlf_check_image_modl(ptlf_decoder *d)
{
    ptlf_chunk c;
    uint32_t at;
    ptlf_status s = find_global(d, RANK_MODL, &c, &at);
    if (s != PTLF_OK)
        return s;
    /* R17 passed: MODL is there */
    s = check_modl(d, &c);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, at);
    return check_presence(d);
}

/* R36: Q2, then Q3 record by record. */
static CHK_NOINLINE ptlf_status check_qlin(ptlf_decoder *d, const ptlf_chunk *c)
{
    uint32_t n = d->planes + (d->layout == PTLF_LAYOUT_LUM ? 3u : 0u), i;
    if (c->raw_length != 8 * (uint64_t)n)
        return PTLF_E_CHUNK_LENGTH; /* Q2 */
    for (i = 0; i < n; i++) {
        uint8_t r[8];
        int32_t sc, of;
        ptlf_status s = ptlf_read(d, c->offset + 8 * (uint64_t)i, r, 8);
        if (s != PTLF_OK)
            return s;
        sc = ptlf_loadi32(r);
        of = ptlf_loadi32(r + 4);
        if (sc > (1 << 27) || sc < -(1 << 27) || of > (1 << 28) ||
            of < -(1 << 28))
            return PTLF_E_MODEL; /* Q3 */
    }
    return PTLF_OK;
}

/* R37: B0 (the header fits), the header's B1, B2, its reserved field,
 * then B3 and each sample's reserved field, then B4, in file order. */
static CHK_NOINLINE ptlf_status check_btab(ptlf_decoder *d, const ptlf_chunk *c)
{
    uint8_t b[24];
    uint32_t N, G, K, i;
    uint64_t pos, n, want;
    int rbf = d->model[0] == PTLF_BASIS_RBF;
    ptlf_status s;
    if (c->raw_length < 16)
        return PTLF_E_CHUNK_LENGTH; /* B0 */
    s = ptlf_read(d, c->offset, b, 16);
    if (s != PTLF_OK)
        return s;
    N = ptlf_load32(b);
    G = ptlf_load32(b + 4);
    K = ptlf_load32(b + 8);
    if (rbf ? N < 1 || N > PTLF_BTAB_RBF_MAX || G != 0 || K < 1 ||
                  K > (1u << 26)
            : G < 2 || G > PTLF_BTAB_GRID_MAX || N != G * G || K != 0)
        return PTLF_E_MODEL; /* B1 */
    want = 16 + (rbf ? 8 * (uint64_t)N : 0) +
           12 * ((uint64_t)d->model[1] + 1) * N;
    if (c->raw_length != want)
        return PTLF_E_CHUNK_LENGTH; /* B2 */
    if (ptlf_load32(b + 12) != 0)
        return PTLF_E_RESERVED;
    d->btab_count = N;
    d->btab_grid = G;
    d->btab_k_q16 = K;
    pos = c->offset + 16;
    for (i = 0; rbf && i < N; i++, pos += 8) {
        int32_t x, y, z;
        uint32_t n2;
        s = ptlf_read(d, pos, b, 8);
        if (s != PTLF_OK)
            return s;
        x = ptlf_lei16(b);
        y = ptlf_lei16(b + 2);
        z = ptlf_lei16(b + 4);
        n2 = (uint32_t)(x * x) + (uint32_t)(y * y) + (uint32_t)(z * z);
        if (n2 - (((uint32_t)1 << 28) - ((uint32_t)1 << 18)) >
            ((uint32_t)1 << 19))
            return PTLF_E_MODEL; /* B3 */
        if (ptlf_le16(b + 6) != 0)
            return PTLF_E_RESERVED;
    }
    /* B4: 3 (k + 1) N values, in blocks of 6 (a small stack) */
    n = 3 * ((uint64_t)d->model[1] + 1) * N;
    while (n > 0) {
        uint32_t m = n < 6 ? (uint32_t)n : 6u, j;
        s = ptlf_read(d, pos, b, 4 * (size_t)m);
        if (s != PTLF_OK)
            return s;
        for (j = 0; j < m; j++) {
            int32_t t = ptlf_loadi32(b + 4 * j);
            if (t > (1 << 24) || t < -(1 << 24))
                return PTLF_E_MODEL;
        }
        pos += 4 * (uint64_t)m;
        n -= m;
    }
    return PTLF_OK;
}

ptlf_status ptlf_check_image(ptlf_decoder *d)
{
    ptlf_chunk c;
    uint32_t at;
    ptlf_status s = find_global(d, RANK_QLIN, &c, &at);
    if (s != PTLF_OK)
        return s;
    s = check_qlin(d, &c);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, at);
    if (d->model[0] < PTLF_BASIS_RBF)
        return PTLF_OK;
    s = find_global(d, RANK_BTAB, &c, &at);
    if (s != PTLF_OK)
        return s;
    s = check_btab(d, &c);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, at);
    return PTLF_OK;
}

#else
typedef int ptlf_image_check_empty; /* ISO C: no empty translation unit */
#endif
