/*
 * relight_image.c - profile 4's relight (spec 1.2 §16.5-§16.8). Once per
 * light, the basis becomes integer weights: the analytic bases (QUAD9,
 * PTM6, SH, HSH) from integer polynomials of the normalised light, the
 * sampled ones (RBF, BILINEAR) from BTAB's values, read in place or a
 * record at a time through the decoder, never copied whole. Folded with
 * QLIN's scales and offsets and shifted by the light's e, every pixel is
 * then a 32-bit dot product of its P codes (ptlf_image_rows).
 *
 * The weights live in the caller's ptlf_relight_setup (iw, ik); the stack
 * holds at most one block of 16 x 3 64-bit sums (RBF) or the QLIN records
 * of 48 planes, never both, and in the rows one block of 32 pixels' sums
 * and bytes; builds with SIMD kernels (simd.h, simd_image.h) add their
 * view of the weights (under 1 KB) and run them on each row's first
 * w - w mod 16 pixels, this file's block loop on the rest.
 *
 * Compiled in when PTLF_IMAGE_MODEL is 1 (default).
 */
#include "ptlf_internal.h"

#if PTLF_IMAGE_MODEL

#define PTLF_SIMD_IMAGE 1 /* simd.h: profile 4's kernels, simd_image.h */
#include "simd.h"

static int64_t rshr(int64_t x, unsigned n)
{
    return n == 0 ? x : ptlf_rshr64(x, n);
}

/* rdiv(a, b) of §9.1, b > 0: round half away from zero. */
static int64_t rdiv(int64_t a, int64_t b)
{
    uint64_t m = (uint64_t)(a < 0 ? -a : a);
    int64_t q = (int64_t)ptlf_udiv64(2u * m + (uint64_t)b, 2u * (uint64_t)b);
    return a < 0 ? -q : q;
}

/* ---- §16.5: the analytic bases ---- */

/* Out of line where the compiler honours it: the per-basis functions
 * below then show their own sizes (and a build for size keeps one copy). */
#if defined(__GNUC__)
#define IMG_NOINLINE __attribute__((noinline))
#else
#define IMG_NOINLINE
#endif

/* rshr(a b, 14) of two values whose product fits 64 bits. */
static IMG_NOINLINE int32_t m14(int32_t a, int32_t b)
{
    return (int32_t)ptlf_rshr64((int64_t)a * b, 14);
}

static const int32_t sh_k[9] = {18487, 32021, 32021, 32021, 71601,
                                71601, 41339, 71601, 35801};
static const int32_t hsh_k[16] = {26145,  90569,  45285,  90569,
                                  202519, 202519, 58462,  202519,
                                  202519, 437491, 535815, 338879,
                                  69173,  338879, 535815, 437491};

/* QUAD9 (§15.5's monomials) and PTM6 (§9.2's): beta_j = 4 m_j. */
static IMG_NOINLINE void betas_monomial(uint32_t basis, const int32_t l[3],
                                        int32_t beta[16])
{
    int32_t x = l[0], y = l[1], z = l[2], m[9];
    uint32_t j, k = 6;
    if (basis == PTLF_BASIS_QUAD9) {
        m[0] = 16384;
        m[1] = x;
        m[2] = y;
        m[3] = z;
        m[4] = m14(x, y);
        m[5] = m14(y, z);
        m[6] = m14(z, x);
        m[7] = m14(x - y, x + y); /* rshr(x x - y y, 14) */
        /* rshr(3 z z - 2^28, 15): 2^28 is a multiple of 2^15 */
        m[8] = (int32_t)ptlf_rshr64((int64_t)3 * z * z, 15) - 8192;
        k = 9;
    } else {
        m[0] = m14(x, x);
        m[1] = m14(y, y);
        m[2] = m14(x, y);
        m[3] = x;
        m[4] = y;
        m[5] = 16384;
    }
    for (j = 0; j < k; j++)
        beta[j] = 4 * m[j];
}

/* SH and HSH: the P_j of §16.5's tables, beta_j = rshr(K_j P_j, 14).
 * Every rshr(u v, 14) below is m14 (u v as a product: 5 c c - 81920 c
 * = c (5 c - 81920), y y - x x = (y - x)(y + x), and 2^28 a multiple of
 * 2^14 in 3 z z - 2^28). */
static IMG_NOINLINE void betas_sh(const int32_t l[3], uint32_t k,
                                  int32_t beta[16])
{
    int32_t x = l[0], y = l[1], z = l[2], P[9];
    uint32_t j;
    P[0] = 16384;
    P[1] = x;
    P[2] = z;
    P[3] = y;
    P[4] = m14(x, y);
    P[5] = m14(x, z);
    P[6] = m14(3 * z, z) - 16384;
    P[7] = m14(y, z);
    P[8] = m14(y - x, y + x);
    for (j = 0; j < k; j++)
        beta[j] = m14(sh_k[j], P[j]);
}

static IMG_NOINLINE void betas_hsh(const int32_t l[3], uint32_t k,
                                   int32_t minlz, int32_t beta[16])
{
    int32_t x = l[0], y = l[1], c = l[2] > minlz ? l[2] : minlz, s, p, d, ux,
            uy, c2, s2, c3, s3, t, g, cc, ccc, P[16];
    int64_t r2;
    uint32_t j;
    int32_t q = 16384 * c - c * c; /* 0 <= q <= 2^26 */
    s = (int32_t)ptlf_isqrt64((uint64_t)q);
    p = -(int32_t)ptlf_rshr64(q, 14);
    d = 2 * c - 16384;
    r2 = (int64_t)x * x + (int64_t)y * y;
    if (r2 == 0) {
        ux = 16384;
        uy = 0;
    } else {
        int64_t R = (int64_t)ptlf_isqrt64((uint64_t)r2 << 28);
        ux = (int32_t)rdiv((int64_t)x * ((int64_t)1 << 28), R);
        uy = (int32_t)rdiv((int64_t)y * ((int64_t)1 << 28), R);
    }
    c2 = m14(ux - uy, ux + uy);
    s2 = m14(2 * ux, uy); /* rshr(ux uy, 13) */
    c3 = (int32_t)ptlf_rshr64((int64_t)c2 * ux - (int64_t)s2 * uy, 14);
    s3 = (int32_t)ptlf_rshr64((int64_t)s2 * ux + (int64_t)c2 * uy, 14);
    t = m14(m14(s, s), s);
    g = m14(c, 5 * c - 81920) + 16384;
    cc = m14(c, c);
    ccc = m14(cc, c);
    P[0] = 16384;
    P[1] = m14(ux, s);
    P[2] = d;
    P[3] = m14(uy, s);
    P[4] = m14(c2, p);
    P[5] = m14(m14(ux, d), s);
    P[6] = m14(c, 6 * c - 98304) + 16384;
    P[7] = m14(m14(uy, d), s);
    P[8] = m14(s2, p);
    P[9] = m14(c3, t);
    P[10] = m14(m14(c2, d), p);
    P[11] = m14(P[1], g);
    P[12] = 20 * ccc - 30 * cc + 12 * c - 16384;
    P[13] = m14(P[3], g);
    P[14] = m14(m14(s2, d), p);
    P[15] = m14(s3, t);
    for (j = 0; j < k; j++)
        beta[j] = m14(hsh_k[j], P[j]);
}

/* ---- §16.6, §16.7: the sampled bases ---- */

/* BTAB bytes [off, off + len): in place for memory-opened files, else
 * read into buf. */
static const uint8_t *btab_at(ptlf_decoder *d, uint64_t off, uint8_t *buf,
                              size_t len, ptlf_status *st)
{
    if (d->mem)
        return d->mem + (size_t)off;
    *st = ptlf_read(d, off, buf, len);
    return buf;
}

/* T[h] = round(2^30 exp(-h/8)) */
static const uint32_t exp_t[64] = {
    1073741824, 947573834, 836230973, 737971244, 651257337, 574732583,
    507199724,  447602185, 395007542, 348592932, 307632183, 271484449,
    239584185,  211432301, 186588351, 164663642, 145315154, 128240173,
    113171556,  99873547,  88138096,  77781597,  68642018,  60576369,
    53458458,   47176923,  41633489,  36741425,  32424194,  28614250,
    25251987,   22284801,  19666268,  17355420,  15316105,  13516415,
    11928194,   10526594,  9289687,   8198120,   7234816,   6384702,
    5634480,    4972411,   4388137,   3872518,   3417485,   3015920,
    2661540,    2348801,   2072809,   1829248,   1614306,   1424620,
    1257222,    1109495,   979126,    864075,    762544,    672943,
    593870,     524088,    462506,    408160};

/* E(u) of §16.6, 0 <= u < 2^19: exp(-u / 2^16) in q30. */
static int64_t rbf_exp(uint32_t u)
{
    uint32_t h = u >> 13;
    uint64_t f = u - 8192u * h;
    int64_t A = ((int64_t)1 << 30) - (int64_t)(f << 14) +
                (int64_t)((f * f + 4u) >> 3) -
                (int64_t)ptlf_udiv64(f * f * f, 1572864u) +
                (int64_t)ptlf_udiv64(f * f * f * f, 412316860416u);
    return ptlf_rshr64((int64_t)exp_t[h] * A, 30);
}

/* x_n = rshr(d2_n K, 28) of sample n. */
static ptlf_status rbf_x(ptlf_decoder *d, const int32_t l[3], uint32_t n,
                         int64_t *x)
{
    uint8_t b[8];
    ptlf_status st = PTLF_OK;
    const uint8_t *r =
        btab_at(d, d->btab_offset + 16 + 8 * (uint64_t)n, b, 8, &st);
    int64_t dx = l[0] - ptlf_lei16(r), dy = l[1] - ptlf_lei16(r + 2),
            dz = l[2] - ptlf_lei16(r + 4);
    *x = ptlf_rshr64((dx * dx + dy * dy + dz * dz) * (int64_t)d->btab_k_q16,
                     28);
    return st;
}

/* w_n (q30) for sample n given x0. */
static ptlf_status rbf_w(ptlf_decoder *d, const int32_t l[3], uint32_t n,
                         int64_t x0, int64_t *w)
{
    int64_t x;
    ptlf_status st = rbf_x(d, l, n, &x);
    x -= x0;
    *w = x < ((int64_t)1 << 19) ? rbf_exp((uint32_t)x) : 0;
    return st;
}

#define RBF_BLOCK 16 /* values p per pass over the samples */

/* beta(p, ch) for p in [p0, p1), each pass over the kept samples summing
 * omega_n t(p, n, ch) in 64 bits. Written as MRGB's mu (p = 0, into ik)
 * and beta (p >= 1, into iw[ch P + p - 1]). */
static IMG_NOINLINE ptlf_status rbf_betas(ptlf_decoder *d, const int32_t l[3],
                             ptlf_relight_setup *s)
{
    uint32_t N = d->btab_count, n, P = d->planes, k1 = d->model[1] + 1u, p0;
    uint64_t vals = d->btab_offset + 16 + 8 * (uint64_t)N;
    int64_t x0 = INT64_MAX, S = 0, S2 = 0, w;
    ptlf_status st;
    for (n = 0; n < N; n++) {
        int64_t x;
        st = rbf_x(d, l, n, &x);
        if (st != PTLF_OK)
            return st;
        if (x < x0)
            x0 = x;
    }
    for (n = 0; n < N; n++) {
        st = rbf_w(d, l, n, x0, &w);
        if (st != PTLF_OK)
            return st;
        S += w;
    }
    for (n = 0; n < N; n++) {
        st = rbf_w(d, l, n, x0, &w);
        if (st != PTLF_OK)
            return st;
        if (1000 * w > S)
            S2 += w;
    }
    /* S2 >= 2^30: the nearest sample has w = 2^30 and is kept */
    for (p0 = 0; p0 < k1; p0 += RBF_BLOCK) {
        int64_t acc[RBF_BLOCK][3];
        uint32_t p1 = k1 - p0 < RBF_BLOCK ? k1 : p0 + RBF_BLOCK, p;
        int c;
        memset(acc, 0, sizeof acc);
        for (n = 0; n < N; n++) {
            int64_t om;
            st = rbf_w(d, l, n, x0, &w);
            if (st != PTLF_OK)
                return st;
            if (!(1000 * w > S))
                continue;
            om = (int64_t)ptlf_udiv64((uint64_t)w << 30, (uint64_t)S2);
            for (p = p0; p < p1; p++) {
                uint8_t b[12];
                const uint8_t *t = btab_at(
                    d, vals + 12 * ((uint64_t)p * N + n), b, 12, &st);
                if (st != PTLF_OK)
                    return st;
                for (c = 0; c < 3; c++)
                    acc[p - p0][c] += om * ptlf_loadi32(t + 4 * c);
            }
        }
        for (p = p0; p < p1; p++)
            for (c = 0; c < 3; c++) {
                int32_t b = (int32_t)ptlf_rshr64(acc[p - p0][c], 34);
                if (p == 0)
                    s->ik[c] = b;
                else
                    s->iw[(uint32_t)c * P + p - 1] = b;
            }
    }
    return PTLF_OK;
}

/* §16.7 into the same places as rbf_betas. */
static IMG_NOINLINE ptlf_status bilinear_betas(ptlf_decoder *d, const int32_t l[3],
                                  ptlf_relight_setup *s)
{
    uint32_t G = d->btab_grid, N = G * G, P = d->planes, k1 = d->model[1] + 1u,
             p, sx, sy, node[4];
    uint64_t vals = d->btab_offset + 16, a, gm = (uint64_t)(G - 1) << 16, X, Y,
             fx, fy, one = (uint64_t)1 << 16;
    int64_t wq[4];
    int c, i;
    a = (uint64_t)(l[0] < 0 ? -l[0] : l[0]) + (uint64_t)(l[1] < 0 ? -l[1] : l[1]) +
        (uint64_t)(l[2] < 0 ? -l[2] : l[2]);
    X = ptlf_udiv64((uint64_t)((int64_t)l[0] + l[1] + (int64_t)a) * gm, 2 * a);
    Y = ptlf_udiv64((uint64_t)((int64_t)l[1] - l[0] + (int64_t)a) * gm, 2 * a);
    sx = (uint32_t)(X >> 16) < G - 2 ? (uint32_t)(X >> 16) : G - 2;
    sy = (uint32_t)(Y >> 16) < G - 2 ? (uint32_t)(Y >> 16) : G - 2;
    fx = X - ((uint64_t)sx << 16);
    fy = Y - ((uint64_t)sy << 16);
    wq[0] = ptlf_rshr64((int64_t)((one - fx) * (one - fy)), 16);
    wq[1] = ptlf_rshr64((int64_t)(fx * (one - fy)), 16);
    wq[2] = ptlf_rshr64((int64_t)((one - fx) * fy), 16);
    wq[3] = ptlf_rshr64((int64_t)(fx * fy), 16);
    node[0] = sx + G * sy;
    node[1] = sx + 1 + G * sy;
    node[2] = sx + G * (sy + 1);
    node[3] = sx + 1 + G * (sy + 1);
    for (p = 0; p < k1; p++) {
        int64_t acc[3] = {0, 0, 0};
        for (i = 0; i < 4; i++) {
            uint8_t b[12];
            ptlf_status st = PTLF_OK;
            const uint8_t *t = btab_at(
                d, vals + 12 * ((uint64_t)p * N + node[i]), b, 12, &st);
            if (st != PTLF_OK)
                return st;
            for (c = 0; c < 3; c++)
                acc[c] += wq[i] * ptlf_loadi32(t + 4 * c);
        }
        for (c = 0; c < 3; c++) {
            int32_t bv = (int32_t)ptlf_rshr64(acc[c], 20);
            if (p == 0)
                s->ik[c] = bv;
            else
                s->iw[(uint32_t)c * P + p - 1] = bv;
        }
    }
    return PTLF_OK;
}

/* ---- §16.8: weights, the light's shift e ---- */

/* The channel count and, for channel ch, its planes [*p0, *p0 + *pn) and
 * the index of plane p's weight: iw[*base + p]. */
static void channel_planes(const ptlf_relight_setup *s, uint32_t ch,
                           uint32_t *p0, uint32_t *pn, uint32_t *base)
{
    uint32_t P = s->planes, k = s->coef_count;
    *p0 = s->layout == PTLF_LAYOUT_RGB ? ch * k : 0;
    *pn = s->layout == PTLF_LAYOUT_RGB ? k : P;
    *base = s->layout == PTLF_LAYOUT_MRGB ? ch * P : 0;
}

/* iw holds beta(ch, p), ik mu_ch: fold QLIN in, find e, shift. */
static IMG_NOINLINE ptlf_status fold(ptlf_decoder *d, ptlf_relight_setup *s)
{
    int32_t qs[PTLF_IMAGE_PLANES_MAX], qo[PTLF_IMAGE_PLANES_MAX];
    int64_t kk[3];
    uint32_t nch = s->layout == PTLF_LAYOUT_LUM ? 1u : 3u, ch, p, e;
    for (p = 0; p < s->planes; p++) {
        uint8_t r[8];
        ptlf_status st = ptlf_read(d, d->qlin_offset + 8 * (uint64_t)p, r, 8);
        if (st != PTLF_OK)
            return st;
        qs[p] = ptlf_lei32(r);
        qo[p] = ptlf_lei32(r + 4);
    }
    if (s->layout == PTLF_LAYOUT_LUM)
        for (ch = 0; ch < 3; ch++) {
            uint8_t r[8];
            ptlf_status st = ptlf_read(
                d, d->qlin_offset + 8 * ((uint64_t)s->planes + ch), r, 8);
            if (st != PTLF_OK)
                return st;
            s->cs[ch] = ptlf_lei32(r);
            s->co[ch] = ptlf_lei32(r + 4);
        }
    /* k(ch) = 255 (mu 2^24 + sum beta o_p): |k| < 2^63 by Q3 */
    for (ch = 0; ch < nch; ch++) {
        uint32_t p0, pn, base;
        int64_t sum = (int64_t)s->ik[ch] * ((int64_t)1 << 24);
        channel_planes(s, ch, &p0, &pn, &base);
        for (p = p0; p < p0 + pn; p++)
            sum += (int64_t)s->iw[base + p] * qo[p];
        kk[ch] = 255 * sum;
    }
    /* the smallest e with |K| + 255 sum |W| <= 2^31 - 1 in every channel
     * (e = 39 always passes); each term is below 2^64 - 2^31 */
    for (e = 0; e < 39; e++) {
        int ok = 1;
        for (ch = 0; ch < nch && ok; ch++) {
            uint32_t p0, pn, base;
            int64_t K = rshr(kk[ch], e);
            uint64_t t = (uint64_t)(K < 0 ? -K : K);
            channel_planes(s, ch, &p0, &pn, &base);
            for (p = p0; p < p0 + pn && t <= 0x7fffffffu; p++) {
                int64_t W = rshr(255 * (int64_t)s->iw[base + p] * qs[p], e);
                t += 255u * (uint64_t)(W < 0 ? -W : W);
            }
            ok = t <= 0x7fffffffu;
        }
        if (ok)
            break;
    }
    for (ch = 0; ch < nch; ch++) {
        uint32_t p0, pn, base;
        channel_planes(s, ch, &p0, &pn, &base);
        for (p = p0; p < p0 + pn; p++)
            s->iw[base + p] =
                (int32_t)rshr(255 * (int64_t)s->iw[base + p] * qs[p], e);
        s->ik[ch] = (int32_t)rshr(kk[ch], e);
    }
    s->shift_e = (uint8_t)e;
    return PTLF_OK;
}

ptlf_status ptlf_image_prepare(ptlf_decoder *d, const int32_t light[3],
                               ptlf_relight_setup *s)
{
    int32_t l[3];
    uint32_t basis = d->model[0], k = d->model[1], p;
    ptlf_status st = ptlf_normalise_light(light, l);
    if (st != PTLF_OK)
        return st;
    memset(s, 0, sizeof *s);
    s->model = 2;
#if PTLF_SIMD_AVX2
    s->simd = (uint8_t)(ptlf_simd_has_avx2() ? 2 : 1); /* once per light */
#elif PTLF_SIMD
    s->simd = 1;
#endif
    s->lx_q14 = (int16_t)l[0];
    s->ly_q14 = (int16_t)l[1];
    s->lz_q14 = (int16_t)l[2];
    s->layout = d->layout;
    s->planes = d->planes;
    s->coef_count = (uint8_t)k;
    if (basis < PTLF_BASIS_RBF) {
        int32_t beta[16];
        if (basis == PTLF_BASIS_SH)
            betas_sh(l, k, beta);
        else if (basis == PTLF_BASIS_HSH)
            betas_hsh(l, k, d->min_lz_q14, beta);
        else
            betas_monomial(basis, l, beta);
        for (p = 0; p < d->planes; p++)
            s->iw[p] = beta[p % k]; /* LUM: p < k; RGB: term p mod k */
    } else {
        st = basis == PTLF_BASIS_RBF ? rbf_betas(d, l, s)
                                     : bilinear_betas(d, l, s);
    }
    if (st == PTLF_OK)
        st = fold(d, s);
    if (st != PTLF_OK)
        return ptlf_fail(d, st, PTLF_GLOBAL);
    return PTLF_OK;
}

/* ---- §16.8: per pixel ---- */

#define IBLOCK 32 /* pixels a block */

/* The dot product of a block: A = K + sum W c in 32 bits (the e test
 * bounds every partial sum below 2^31 in magnitude, whatever the order),
 * kept as its bits. */
static void dot_block(const ptlf_relight_setup *s, const ptlf_planes *p,
                      size_t plane, size_t at, uint32_t n, uint32_t ch,
                      uint32_t *acc)
{
    int32_t a[IBLOCK];
    uint32_t p0, pn, wb, q, j;
    channel_planes(s, ch, &p0, &pn, &wb);
    for (j = 0; j < n; j++)
        a[j] = s->ik[ch];
    for (q = p0; q < p0 + pn; q++) {
        const uint8_t *c = p->lum_model + (size_t)q * plane + at;
        int32_t W = s->iw[wb + q];
        for (j = 0; j < n; j++)
            a[j] += W * (int32_t)c[j];
    }
    for (j = 0; j < n; j++)
        acc[j] = (uint32_t)a[j];
}

/* RGB, MRGB: clamp(rshr(A, F), 0, 255) of a block; the sums' bits are
 * read as the signed A. */
static void out_block(const uint32_t *acc, uint32_t n, uint32_t F,
                      uint8_t *o)
{
    uint32_t j;
    if (F >= 32) { /* |A| < 2^31 <= 2^(F-1): rshr(A, F) is 0 */
        for (j = 0; j < n; j++)
            o[j] = 0;
        return;
    }
    for (j = 0; j < n; j++) {
        uint32_t a = acc[j], v = (a + (1u << (F - 1))) >> F;
        /* A < 0: rshr(A, F) <= 0 */
        v = a >= 0x80000000u ? 0u : v;
        o[j] = (uint8_t)(v > 255u ? 255u : v);
    }
}

/* LUM: Y (255 x luminance, q14) from A, clamped to [0, 2^25], exactly as
 * §16.8's 64-bit Y: for F < 14 the clamp comes first, so the shift stays
 * in 32 bits. */
static uint32_t lum_y(uint32_t a, uint32_t F)
{
    uint32_t y;
    if (a >= 0x80000000u || a == 0)
        return 0; /* A <= 0 */
    if (F > 14) {
        y = (a + (1u << (F - 15))) >> (F - 14); /* a < 2^31: no wrap */
        return y > (1u << 25) ? 1u << 25 : y;
    }
    if (a >= (1u << 25) >> (14 - F))
        return 1u << 25;
    return a << (14 - F);
}

static uint32_t lum_out(uint32_t Y, int32_t cs, int32_t co, uint8_t code)
{
    int64_t C = (int64_t)cs * code + co;
    uint64_t v;
    if (C < 0)
        C = 0;
    if (C > ((int64_t)1 << 27))
        C = (int64_t)1 << 27;
    v = ((uint64_t)Y * (uint64_t)C + ((uint64_t)1 << 37)) >> 38;
    return v > 255u ? 255u : (uint32_t)v;
}

ptlf_status ptlf_image_rows(const ptlf_relight_setup *s, const ptlf_planes *p,
                            uint32_t row0, uint32_t rows,
                            ptlf_pixel_format fmt, void *dst, size_t stride)
{
    size_t bpp = fmt == PTLF_RGB888 ? 3u : 2u, plane;
    uint32_t w, r, F = 40u - s->shift_e, P = s->planes;
    if (!p || !dst || !p->lum_model ||
        (s->layout == PTLF_LAYOUT_LUM && !p->chroma) ||
        (fmt != PTLF_RGB888 && fmt != PTLF_RGB565) || P == 0 ||
        P > PTLF_IMAGE_PLANES_MAX || s->shift_e > 39 || s->layout > 2)
        return PTLF_E_ARGUMENT;
    if (row0 > p->height || rows > p->height - row0)
        return PTLF_E_ARGUMENT;
    w = p->width;
    if (stride < (size_t)w * bpp)
        return PTLF_E_BUFFER;
    plane = (size_t)w * p->height;
#if PTLF_SIMD
    ptlf_simd_iw sv;
    uint32_t wv = 0; /* pixels per row the SIMD kernels do */
#if PTLF_SIMD_AVX2
    uint32_t wa = 0; /* of them, the AVX2 one's */
#endif
    if (ptlf_simd_image_prepare(s, plane, &sv)) {
        wv = w / 16 * 16;
#if PTLF_SIMD_AVX2
        if (s->simd ? s->simd == 2 : ptlf_simd_has_avx2())
            wa = w / 32 * 32;
#endif
    }
#endif
    for (r = 0; r < rows; r++) {
        uint8_t *o = (uint8_t *)dst + (size_t)r * stride;
        size_t base = (size_t)(row0 + r) * w;
        uint32_t i0 = 0;
#if PTLF_SIMD
        if (wv) {
            const uint8_t *ch = s->layout == PTLF_LAYOUT_LUM ? p->chroma + base : NULL;
            int f565 = fmt == PTLF_RGB565;
#if PTLF_SIMD_AVX2
            if (wa)
                ptlf_simd_image_row_avx2(&sv, p->lum_model + base, ch, plane,
                                         wa, f565, o);
            i0 = wa;
#endif
            if (wv > i0)
                ptlf_simd_image_row(&sv, p->lum_model + base + i0,
                                    ch ? ch + i0 : NULL, plane, wv - i0, f565,
                                    o + bpp * i0);
            i0 = wv;
        }
#endif
        for (; i0 < w; i0 += IBLOCK) {
            uint32_t acc[IBLOCK], n = w - i0 < IBLOCK ? w - i0 : IBLOCK, j, ch;
            uint8_t rgb[3][IBLOCK];
            size_t at = base + i0;
            if (s->layout == PTLF_LAYOUT_LUM) {
                const uint8_t *cr = p->chroma + at, *cg = cr + plane,
                              *cb = cg + plane;
                dot_block(s, p, plane, at, n, 0, acc);
                for (j = 0; j < n; j++) {
                    uint32_t Y = lum_y(acc[j], F);
                    rgb[0][j] = (uint8_t)lum_out(Y, s->cs[0], s->co[0], cr[j]);
                    rgb[1][j] = (uint8_t)lum_out(Y, s->cs[1], s->co[1], cg[j]);
                    rgb[2][j] = (uint8_t)lum_out(Y, s->cs[2], s->co[2], cb[j]);
                }
            } else {
                for (ch = 0; ch < 3; ch++) {
                    dot_block(s, p, plane, at, n, ch, acc);
                    out_block(acc, n, F, rgb[ch]);
                }
            }
            if (fmt == PTLF_RGB888) {
                uint8_t *d = o + 3 * (size_t)i0;
                for (j = 0; j < n; j++) {
                    d[3 * j] = rgb[0][j];
                    d[3 * j + 1] = rgb[1][j];
                    d[3 * j + 2] = rgb[2][j];
                }
            } else {
                for (j = 0; j < n; j++) {
                    uint16_t v = (uint16_t)((rgb[0][j] >> 3) << 11 |
                                            (rgb[1][j] >> 2) << 5 |
                                            (rgb[2][j] >> 3));
                    memcpy(o + 2 * ((size_t)i0 + j), &v, 2);
                }
            }
        }
    }
    return PTLF_OK;
}

#else
typedef int ptlf_relight_image_empty; /* ISO C: no empty translation unit */
#endif
