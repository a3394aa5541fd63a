/*
 * relight.c - the normative fixed-point relight of spec §9, and the parts
 * profile 3's (§15.5, relight_model.c) shares with it: the light
 * normalisation of §9.1 and the strip loop with its output formats.
 *
 * Everything that depends only on the light is folded into per-light
 * weights once (ptlf_relight_prepare), so the per-pixel work is 6 (12 in
 * the blend band; 9 for profile 3) byte x int32 multiply-adds over planar
 * streams, which compilers vectorise.
 */
#include "ptlf_internal.h"
#include "simd.h"


/* rdiv(a * 2^14, b) of spec §9.1: round half away from zero, b > 0. */
static int32_t rdiv14(int32_t a, uint32_t b)
{
    uint64_t m = (uint64_t)(a < 0 ? 0u - (uint32_t)a : (uint32_t)a) << 14;
    uint64_t q = ptlf_udiv64(2u * m + b, 2u * (uint64_t)b);
    return a < 0 ? -(int32_t)q : (int32_t)q;
}

/* Largest r with r*r <= v (spec §9.1) for v < 2^50, as ptlf_isqrt64, but
 * bit by bit from 2^24 down on r in 32 bits. */
static uint32_t isqrt50(uint64_t v)
{
    uint32_t r = 0, b;
    for (b = (uint32_t)1 << 24; b; b >>= 1)
        if ((uint64_t)(r + b) * (r + b) <= v)
            r += b;
    return r;
}

/* rshr(x, 14) of spec §2. */
static int64_t rshr14(int64_t x)
{
    return ptlf_rshr64(x, 14);
}

#ifdef __OPTIMIZE_SIZE__
void ptlf_relight_pixel_small(const ptlf_relight_setup *s,
                              const ptlf_planes *p, size_t q, uint32_t out[3])
{
    ptlf_relight_pixel(s, p, q, out);
}
#endif

/* Shared with relight_model.c; without it, local (and inlined: the
 * paper-only device build pays no call for the split). */
#if !PTLF_MODEL && !PTLF_IMAGE_MODEL
static
#endif
ptlf_status ptlf_normalise_light(const int32_t light[3], int32_t l[3])
{
    const int32_t lim = 1 << 24;
    int32_t mag = 0;
    uint32_t n;
    int i;
    for (i = 0; i < 3; i++) {
        if (light[i] > lim || light[i] < -lim)
            return PTLF_E_ARGUMENT;
        l[i] = light[i];
        if ((l[i] < 0 ? -l[i] : l[i]) > mag)
            mag = l[i] < 0 ? -l[i] : l[i];
    }
    if (mag == 0)
        return PTLF_E_ARGUMENT;
    /* Scale up until the largest component is in (2^23, 2^24]: the result
     * then does not depend on the caller's scale (spec §9.1). */
    while (mag * 2 <= lim) {
        mag *= 2;
        for (i = 0; i < 3; i++)
            l[i] *= 2;
    }
    /* |l[i]| <= 2^24: the sum is below 2^50 */
    n = isqrt50((uint64_t)((int64_t)l[0] * l[0] + (int64_t)l[1] * l[1] +
                           (int64_t)l[2] * l[2]));
    for (i = 0; i < 3; i++)
        l[i] = rdiv14(l[i], n);
    return PTLF_OK;
}

ptlf_status ptlf_relight_prepare(const ptlf_camera *cam, uint32_t has_back,
                                 uint16_t tau_q14, const int32_t light[3],
                                 ptlf_relight_setup *s)
{
    int64_t w[2][6];
    int32_t L[3], m[6], lx, ly, lz, tau = tau_q14;
    uint32_t k = 0;
    int i, h;
    ptlf_status st;
    if (!cam || !light || !s || tau_q14 >= 16384u)
        return PTLF_E_ARGUMENT;
    st = ptlf_normalise_light(light, L);
    if (st != PTLF_OK)
        return st;
    lx = L[0];
    ly = L[1];
    lz = L[2];
#if PTLF_MODEL
    s->model = 0;
#endif
#if PTLF_SIMD_AVX2
    s->simd = (uint8_t)(ptlf_simd_has_avx2() ? 2 : 1); /* once per light, not per strip */
#elif PTLF_SIMD
    s->simd = 1;
#endif
    /* |lx|, |ly| <= 2^14: the products fit in 32 bits */
    m[0] = ptlf_asr32(lx * lx + 8192, 14);
    m[1] = ptlf_asr32(ly * ly + 8192, 14);
    m[2] = ptlf_asr32(lx * ly + 8192, 14);
    m[3] = lx;
    m[4] = ly;
    m[5] = 16384;
    for (i = 0; i < 12; i++) { /* front then back: F_k, B_k before the blend */
        h = i >= 6;
        w[h][i % 6] = rshr14((int64_t)cam->scale_q24[h][i % 6] * m[i % 6]);
    }
    s->use_front = 1;
    s->use_back = 0;
    s->alpha_q14 = 0;
    if (has_back && ((tau > 0 && lz < tau) || (tau == 0 && lz < 0))) {
        s->use_back = 1;
        if ((tau > 0 && lz <= -tau) || tau == 0) {
            s->use_front = 0; /* back hemisphere alone */
            s->alpha_q14 = 16384;
        } else { /* blend band, spec Eq. 10: -tau < lz < tau, so the
                  * quotient's operands are positive and below 2^30 */
            int32_t alpha = (int32_t)(((uint32_t)(tau - lz) * 16384u +
                                       (uint32_t)tau) /
                                      (2u * (uint32_t)tau));
            s->alpha_q14 = (uint16_t)alpha;
            for (i = 0; i < 6; i++) {
                w[0][i] = rshr14(w[0][i] * (16384 - alpha));
                w[1][i] = rshr14(w[1][i] * alpha);
            }
        }
    }
    /* k = -sum F_k*bf_k - sum B_k*bb_k, kept to its low 32 bits (all that
     * s->k holds) in unsigned arithmetic. */
    for (i = 0; i < 12; i++) {
        int j = i % 6;
        int32_t *o = i >= 6 ? s->wb : s->wf;
        h = i >= 6;
        if (!(h ? s->use_back : s->use_front))
            w[h][j] = 0;
        o[j] = (int32_t)w[h][j];
        k -= (uint32_t)w[h][j] * (uint32_t)(int32_t)cam->bias[h][j];
    }
    s->k = (int32_t)k;
    s->lx_q14 = (int16_t)lx;
    s->ly_q14 = (int16_t)ly;
    s->lz_q14 = (int16_t)lz;
    return PTLF_OK;
}

#ifndef __OPTIMIZE_SIZE__
/* Pixels per block of the row loop: small enough for the stack (under
 * 512 bytes of locals), large enough for the compiler to vectorise the
 * fixed-length inner loops. */
#define BLOCK 64

/* acc[j] += w[k] * plane_k[j] for nw coefficient planes, modulo 2^32 (the
 * true sums are below 2^31 in magnitude: C5, Q1). */
static void accumulate(uint32_t *acc, const int32_t *w, int nw,
                       const uint8_t *c, size_t plane, uint32_t n)
{
    int k;
    uint32_t j;
    for (k = 0; k < nw; k++) {
        const uint8_t *p = c + (size_t)k * plane;
        uint32_t wk = (uint32_t)w[k];
        if (n == BLOCK)
            for (j = 0; j < BLOCK; j++)
                acc[j] += wk * p[j];
        else
            for (j = 0; j < n; j++)
                acc[j] += wk * p[j];
    }
}

/* §9.4 from L: Y = max(0, rshr(L, 10)), then out as to_bytes, fused (a
 * separate Y pass measured 9% more instructions per pixel). Unsigned: acc
 * is L modulo 2^32 and |L| < 2^31 - 512 (C5), so L + 512 < 0 exactly when
 * the top bit of acc + 512 is set. */
static void paper_bytes(const uint32_t *acc, const uint8_t *ch, uint8_t *out,
                        uint32_t n)
{
    uint32_t j;
    for (j = 0; j < n; j++) {
        uint32_t t = acc[j] + 512u;
        int32_t y = t >= 0x80000000u ? 0 : (int32_t)(t >> 10);
        int32_t v = (y * (int32_t)ch[j] + 8192) >> 14;
        out[j] = (uint8_t)(v > 255 ? 255 : v);
    }
}

#if PTLF_MODEL
/* §15.5's last step (§9.4's, from Y' instead of L): out = min(255,
 * rshr(Y' c, 14)). Y' c < 2^31 (Y' <= 2^17): signed arithmetic, which
 * SSE2 has compares for (y is the luminance array read as int32_t, its
 * signed twin type). */
static void to_bytes(const int32_t *y, const uint8_t *ch, uint8_t *out,
                     uint32_t n)
{
    uint32_t j;
    for (j = 0; j < n; j++) {
        int32_t v = (y[j] * (int32_t)ch[j] + 8192) >> 14;
        out[j] = (uint8_t)(v > 255 ? 255 : v);
    }
}
#endif

#if PTLF_MODEL
/* §15.5 after the dot products, for n pixels of one row from q (column
 * col) in passes the compiler can vectorise, as ptlf_model_y_at computes
 * it pixel by pixel: Y clamped; the horizon test; V from the three bit
 * planes' rows; Y'. */
static void model_block(const ptlf_relight_setup *s, const ptlf_planes *p,
                        size_t plane, size_t q, uint32_t row, uint32_t col,
                        uint32_t n, uint32_t *y)
{
    uint32_t j;
    for (j = 0; j < n; j++) { /* as paper_y (|L| < 9 2^27, Q1), then <= 8 */
        uint32_t t = y[j] + 512u;
        t = t >= 0x80000000u ? 0u : t >> 10;
        y[j] = t > (1u << 17) ? 1u << 17 : t;
    }
    if (s->horizon) {
        const uint8_t *hu = p->horizon + q, *hv = p->horizon + plane + q;
        int32_t lx = s->lx_q14, ly = s->ly_q14, lz = s->lz_q14;
        for (j = 0; j < n; j++) {
            int32_t U = 2 * (int32_t)hu[j] - 255, V = 2 * (int32_t)hv[j] - 255;
            int32_t au = U < 0 ? -U : U, av = V < 0 ? -V : V;
            int32_t nz = 255 - au - av;
            int32_t nx = nz < 0 ? (U < 0 ? av - 255 : 255 - av) : U;
            int32_t ny = nz < 0 ? (V < 0 ? au - 255 : 255 - au) : V;
            y[j] = nx * lx + ny * ly + nz * lz > 0 ? y[j] : 0u;
        }
    }
    if (s->visibility && !s->vis_all) {
        size_t r = ((size_t)p->width + 7) / 8, bits = r * p->height;
        const uint8_t *b0 = p->visibility + (size_t)s->dir[0] * bits + row * r,
                      *b1 = p->visibility + (size_t)s->dir[1] * bits + row * r,
                      *b2 = p->visibility + (size_t)s->dir[2] * bits + row * r;
        uint32_t w0 = s->omega[0], w1 = s->omega[1], w2 = s->omega[2];
        for (j = 0; j < n; j++) {
            uint32_t i = col + j, sh = i % 8;
            uint32_t v = ((uint32_t)b0[i / 8] >> sh & 1u) * w0 +
                         ((uint32_t)b1[i / 8] >> sh & 1u) * w1 +
                         ((uint32_t)b2[i / 8] >> sh & 1u) * w2;
            y[j] = (y[j] * v + 8192u) >> 14; /* y v <= 2^31 */
        }
    }
}
#endif

/* The luminance of n pixels from q on (one row): Y of §9.4, or Y' of
 * §15.5, into y. */
static void block_y(const ptlf_relight_setup *s, const ptlf_planes *p,
                    size_t plane, size_t q, uint32_t row, uint32_t col,
                    uint32_t n, uint32_t *y)
{
    uint32_t j;
    for (j = 0; j < n; j++)
        y[j] = (uint32_t)s->k;
#if PTLF_MODEL
    if (s->model) {
        accumulate(y, s->w, PTLF_MODEL_K_MAX, p->lum_model + q, plane, n);
        model_block(s, p, plane, q, row, col, n, y);
        return;
    }
#else
    (void)row;
    (void)col;
#endif
    if (s->use_front)
        accumulate(y, s->wf, 6, p->lum_front + q, plane, n);
    if (s->use_back)
        accumulate(y, s->wb, 6, p->lum_back + q, plane, n);
}

#endif

/* The planes a setup reads are there. */
static int planes_ok(const ptlf_relight_setup *s, const ptlf_planes *p)
{
#if PTLF_MODEL
    if (s->model)
        return p->lum_model && (!s->horizon || p->horizon) &&
               (!s->visibility || p->visibility);
#endif
    return p->lum_front && (!s->use_back || p->lum_back);
}

/* Builds with SIMD kernels: profiles 1-3 in camera_rows, out of line, so
 * that profile 4's rows (and their kernels' frames) do not stack on its
 * frame; the others (builds for size among them) as one function. */
#if PTLF_IMAGE_MODEL && PTLF_SIMD
#define CAMERA_ROWS 1
__attribute__((noinline)) static ptlf_status
camera_rows(const ptlf_relight_setup *s, const ptlf_planes *p, uint32_t row0,
            uint32_t rows, ptlf_pixel_format fmt, void *dst, size_t stride)
#else
#define CAMERA_ROWS 0
ptlf_status ptlf_relight_rows(const ptlf_relight_setup *s,
                              const ptlf_planes *p, uint32_t row0,
                              uint32_t rows, ptlf_pixel_format fmt, void *dst,
                              size_t stride)
#endif
{
    size_t bpp = fmt == PTLF_RGB565 ? 2u : 3u;
    uint32_t r, j, w;
#if PTLF_IMAGE_MODEL && !CAMERA_ROWS
    if (s && s->model == 2)
        return ptlf_image_rows(s, p, row0, rows, fmt, dst, stride);
#endif
    if (!s || !p || !dst || !p->chroma || !planes_ok(s, p) ||
        (fmt != PTLF_RGB888 && fmt != PTLF_RGB565))
        return PTLF_E_ARGUMENT;
    if (row0 > p->height || rows > p->height - row0)
        return PTLF_E_ARGUMENT;
    w = p->width;
    if (stride < (size_t)w * bpp)
        return PTLF_E_BUFFER;
#if PTLF_SIMD
    ptlf_simd_w sv;
    uint32_t wv = 0; /* pixels per row the SIMD kernels do */
#if PTLF_SIMD_AVX2
    uint32_t wa = 0; /* of them, the AVX2 one's */
#endif
    sv.nhl = sv.nlo = 0;
    ptlf_simd_prepare(s, p, (size_t)w * p->height, &sv);
    wv = w / PTLF_SIMD_N * PTLF_SIMD_N;
#if PTLF_SIMD_AVX2
    if (s->simd ? s->simd == 2 : ptlf_simd_has_avx2())
        wa = w / 32 * 32;
#endif
#endif
    for (r = 0; r < rows; r++) {
        uint8_t *o = (uint8_t *)dst + (size_t)r * stride;
        size_t base = (size_t)(row0 + r) * w;
#ifdef __OPTIMIZE_SIZE__
        /* Builds for size: pixel by pixel, the same arithmetic. */
        for (j = 0; j < w; j++) {
            uint32_t c[3];
            PTLF_PIXEL(s, p, base + j, c);
            if (fmt == PTLF_RGB888) {
                o[3 * (size_t)j] = (uint8_t)c[0];
                o[3 * (size_t)j + 1] = (uint8_t)c[1];
                o[3 * (size_t)j + 2] = (uint8_t)c[2];
            } else {
                uint16_t v = (uint16_t)((c[0] >> 3) << 11 | (c[1] >> 2) << 5 |
                                        (c[2] >> 3));
                memcpy(o + 2 * (size_t)j, &v, 2);
            }
        }
#else
        size_t plane = (size_t)w * p->height;
        uint32_t i0 = 0;
#if PTLF_SIMD
#if PTLF_MODEL
        if (wv && s->model) {
#if PTLF_SIMD_AVX2
            if (wa)
                ptlf_simd_model_row_avx2(&sv, s, p, plane, base, row0 + r, wa,
                                         fmt == PTLF_RGB565, o);
            i0 = wa;
            if (wv > wa) /* 16 columns from wa, its bit rows' byte wa / 8 */
#endif
            ptlf_simd_model_row(&sv, s, p, plane, base, row0 + r, wv, i0,
                                fmt == PTLF_RGB565, o);
            i0 = wv;
        }
#endif
        if (wv && !i0) {
#if PTLF_SIMD_AVX2
            if (wa) {
                ptlf_simd_row_avx2(&sv, p->chroma, plane, base, wa,
                                   fmt == PTLF_RGB565, o);
                i0 = wa;
            }
            if (wv > wa)
#endif
            ptlf_simd_row(&sv, p->chroma, plane, base + i0, wv - i0,
                          fmt == PTLF_RGB565, o + (fmt == PTLF_RGB565 ? 2u : 3u) * i0);
            i0 = wv;
        }
#endif
        for (; i0 < w; i0 += BLOCK) {
            uint32_t y[BLOCK];
            uint8_t rgb[3][BLOCK];
            uint32_t n = w - i0 < BLOCK ? w - i0 : BLOCK;
            size_t q = base + i0;
            int c;
            block_y(s, p, plane, q, row0 + r, i0, n, y);
#if PTLF_MODEL
            if (s->model)
                for (c = 0; c < 3; c++)
                    to_bytes((const int32_t *)y, p->chroma + (size_t)c * plane + q,
                             rgb[c], n);
            else
#endif
            for (c = 0; c < 3; c++)
                paper_bytes(y, p->chroma + (size_t)c * plane + q, rgb[c], n);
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
#endif
    }
    return PTLF_OK;
}

#if CAMERA_ROWS
ptlf_status ptlf_relight_rows(const ptlf_relight_setup *s,
                              const ptlf_planes *p, uint32_t row0,
                              uint32_t rows, ptlf_pixel_format fmt, void *dst,
                              size_t stride)
{
    if (s && s->model == 2)
        return ptlf_image_rows(s, p, row0, rows, fmt, dst, stride);
    return camera_rows(s, p, row0, rows, fmt, dst, stride);
}
#endif

void ptlf_world_to_camera(const ptlf_camera *cam, const int32_t world_q16[3],
                          int32_t cam_q16[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        int64_t acc = (int64_t)world_q16[0] * cam->axis_q30[i][0] +
                      (int64_t)world_q16[1] * cam->axis_q30[i][1] +
                      (int64_t)world_q16[2] * cam->axis_q30[i][2];
        cam_q16[i] = (int32_t)ptlf_rshr64(acc, 30);
    }
}
