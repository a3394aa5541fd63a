/*
 * image_simd_cases.h - profile 4's relight rows (ptlf_relight_rows on a
 * model 2 setup: the SIMD kernels of runtime/simd_image.h where the build
 * has them, the scalar block loop of relight_image.c for each row's tail
 * and for the rest) against an independent pixel-by-pixel reference of
 * spec 1.2 §16.8 in 64-bit arithmetic, bit for bit: the three layouts,
 * 1..48 planes, random weights with |K| + 255 sum |W| <= 2^31 - 1 up to
 * the bound itself (all at the limit with the same sign, one weight
 * taking the whole budget, the 16-bit halves' edges), every shift e in
 * 0..39, CHRM records inside and outside the kernels' 32-bit range, codes
 * at 0 and 255, widths 1..100, strips of any row0 and height, odd strides
 * (padding left untouched), both pixel formats; on x86-64 each setup with
 * the SSE2 kernel (simd = 1) and, where the CPU has it, the AVX2 one.
 *
 * Included by tests/unit/test_image_simd.c (cmocka) and by
 * cross/relight_simd_check.c (plain C, under qemu for NEON); the includer
 * defines SIMD_FAIL((fmt, ...)) and includes <stdio.h>, <stdlib.h>,
 * <string.h> and ptlf_internal.h first.
 */
#include "simd_rows_check.h"

static uint32_t img_rng = 88172645u;

static uint32_t img_next(void)
{
    img_rng ^= img_rng << 13;
    img_rng ^= img_rng >> 17;
    img_rng ^= img_rng << 5;
    return img_rng;
}

/* floor((a + 2^(n-1)) / 2^n), n >= 1, without relying on >> of negatives */
static int64_t img_rshr(int64_t a, unsigned n)
{
    int64_t d = (int64_t)1 << n, t = a + d / 2;
    return t >= 0 ? t / d : -((-t + d - 1) / d);
}

/* §16.8 for pixel q, straight from the spec (64-bit). */
static void img_ref_pixel(const ptlf_relight_setup *s, const ptlf_planes *p,
                          size_t q, uint32_t out[3])
{
    size_t plane = (size_t)p->width * p->height;
    uint32_t P = s->planes, k = s->coef_count, F = 40u - s->shift_e, ch, i;
    uint32_t nch = s->layout == PTLF_LAYOUT_LUM ? 1u : 3u;
    int64_t A[3];
    for (ch = 0; ch < nch; ch++) {
        uint32_t p0 = s->layout == PTLF_LAYOUT_RGB ? ch * k : 0,
                 pn = s->layout == PTLF_LAYOUT_RGB ? k : P,
                 wb = s->layout == PTLF_LAYOUT_MRGB ? ch * P : 0;
        A[ch] = s->ik[ch];
        for (i = p0; i < p0 + pn; i++)
            A[ch] += (int64_t)s->iw[wb + i] * p->lum_model[(size_t)i * plane + q];
    }
    if (s->layout != PTLF_LAYOUT_LUM) {
        for (ch = 0; ch < 3; ch++) {
            int64_t v = img_rshr(A[ch], F);
            out[ch] = v < 0 ? 0u : v > 255 ? 255u : (uint32_t)v;
        }
        return;
    }
    {
        int64_t Y = F > 14 ? img_rshr(A[0], F - 14)
                           : F == 14 ? A[0] : A[0] * ((int64_t)1 << (14 - F));
        Y = Y < 0 ? 0 : Y > ((int64_t)1 << 25) ? (int64_t)1 << 25 : Y;
        for (ch = 0; ch < 3; ch++) {
            int64_t C = (int64_t)s->cs[ch] * p->chroma[ch * plane + q] + s->co[ch];
            int64_t v;
            C = C < 0 ? 0 : C > ((int64_t)1 << 27) ? (int64_t)1 << 27 : C;
            v = (Y * C + ((int64_t)1 << 37)) >> 38;
            out[ch] = v > 255 ? 255u : (uint32_t)v;
        }
    }
}

/* A weight with |w| <= lim, in one of the setup's modes. */
static int32_t img_weight(int32_t lim, int mode, int32_t sign)
{
    static const int32_t edge[] = {0,     1,      -1,     32767,  32768, -32768,
                                   -32769, 65535, 65536, -65536, 98304, -98305};
    int32_t w;
    if (mode == 1)
        return sign * lim;
    if (img_next() % 4 == 0)
        w = edge[img_next() % (sizeof edge / sizeof edge[0])];
    else
        w = (int32_t)(img_next() % (2u * (uint32_t)lim + 1)) - lim;
    return w > lim ? lim : w < -lim ? -lim : w;
}

/* A random model 2 setup. */
static void img_setup(ptlf_relight_setup *s, uint32_t t)
{
    uint32_t P, k, ch, nch, i;
    memset(s, 0, sizeof *s);
    s->model = 2;
    s->layout = (uint8_t)(t % 3);
    if (s->layout == PTLF_LAYOUT_RGB) {
        k = 1 + img_next() % 16;
        P = 3 * k;
    } else {
        P = 1 + img_next() % 48;
        k = P;
    }
    s->planes = (uint8_t)P;
    s->coef_count = (uint8_t)k;
    /* F = 40 - e: half the setups where the output is neither 0 nor 255 */
    s->shift_e = (uint8_t)(img_next() % 2 ? img_next() % 40 : 14 + img_next() % 8);
    if (s->layout == PTLF_LAYOUT_LUM && img_next() % 2)
        s->shift_e = (uint8_t)(20 + img_next() % 12);
    nch = s->layout == PTLF_LAYOUT_LUM ? 1u : 3u;
    for (ch = 0; ch < nch; ch++) {
        uint32_t pn = s->layout == PTLF_LAYOUT_RGB ? k : P,
                 p0 = s->layout == PTLF_LAYOUT_RGB ? ch * k : 0,
                 wb = s->layout == PTLF_LAYOUT_MRGB ? ch * P : 0;
        int mode = (int)(img_next() % 4); /* 0 random, 1 all at the limit, 2 one */
        int32_t sign = img_next() % 2 ? 1 : -1, K, lim;
        int64_t budget = 0x7fffffff;
        K = img_next() % 3 == 0 ? 0
                                : (int32_t)(img_next() % 0x7fffffffu) - 0x3fffffff;
        if (img_next() % 4 == 0)
            K = (int32_t)(img_next() % 2 ? 0x7fffffff : -0x7fffffff);
        if (mode == 1 || mode == 2)
            K = K / 4;
        budget -= K < 0 ? -(int64_t)K : K;
        if (s->layout == PTLF_LAYOUT_MRGB && t % 7 == 1)
            mode = 3; /* the three channels without high halves (simd_image.h's dot3) */
        lim = (int32_t)(budget / (255 * (int64_t)(mode == 2 ? 1 : pn)));
        if (mode == 3) /* small weights: no high halves */
            lim = lim < 32767 ? lim : 32767;
        s->ik[ch] = K;
        for (i = 0; i < pn; i++)
            s->iw[wb + p0 + i] = mode == 2 ? 0 : img_weight(lim, mode, sign);
        if (mode == 2)
            s->iw[wb + p0 + img_next() % pn] = sign * lim;
    }
    for (ch = 0; ch < 3; ch++) {
        uint32_t m = img_next() % 4;
        if (m == 0) { /* QLIN's whole range: often past the kernels' */
            s->cs[ch] = (int32_t)(img_next() % (2u << 27)) - (1 << 27);
            s->co[ch] = (int32_t)(img_next() % (2u << 28)) - (1 << 28);
        } else { /* an importer's: about 2^24 / 255 a code */
            s->cs[ch] = (int32_t)(img_next() % 300000) - (m == 1 ? 150000 : 0);
            s->co[ch] = (int32_t)(img_next() % (1u << 26)) - (1 << 25);
        }
    }
}

/* One setup on random planes, every strip shape and both formats. */
static void img_check(const ptlf_relight_setup *s, uint32_t w, uint32_t h,
                      uint8_t *planes, int extremes)
{
    size_t plane = (size_t)w * h, i;
    ptlf_planes p;
    uint8_t *out = malloc(plane * 3 + 64 * h + 64), *lum, *chroma;
    for (i = 0; i < 51 * plane; i++)
        planes[i] = (uint8_t)(extremes ? (img_next() & 1 ? 255 : 0) : img_next());
    /* the planes the setup reads, in buffers of their exact size (a read
     * past them is the sanitizers' to see) */
    lum = malloc(s->planes * plane);
    chroma = malloc(3 * plane);
    memcpy(lum, planes, s->planes * plane);
    memcpy(chroma, planes + 48 * plane, 3 * plane);
    memset(&p, 0, sizeof p);
    p.width = w;
    p.height = h;
    p.lum_model = lum;
    p.chroma = s->layout == PTLF_LAYOUT_LUM ? chroma : NULL;
    {
        char desc[64];
        snprintf(desc, sizeof desc, "image layout %u P %u e %u simd %u",
                 s->layout, s->planes, s->shift_e, s->simd);
        simd_check_rows(s, &p, out, img_next, img_ref_pixel, desc);
    }
    free(out);
    free(lum);
    free(chroma);
}

/* The x86-64 builds' AVX2 kernel is there to test. */
static int img_has_avx2(void)
{
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    return __builtin_cpu_supports("avx2");
#else
    return 0;
#endif
}

/* n random setups; returns how many (setup, kernel) runs were checked. */
static uint32_t simd_image_cases(uint32_t n)
{
    uint8_t *planes = malloc(51 * 100 * 5);
    uint32_t t, runs = 0, simd;
    for (t = 0; t < n; t++) {
        ptlf_relight_setup s;
        uint32_t w = t % 5 == 0 ? 16 * (1 + img_next() % 6) : 1 + img_next() % 100,
                 h = 1 + img_next() % 5;
        int extremes = img_next() % 5 == 0;
        img_setup(&s, t);
        for (simd = 1; simd <= (img_has_avx2() ? 2u : 1u); simd++) {
            uint32_t keep = img_rng;
            s.simd = (uint8_t)simd;
            img_check(&s, w, h, planes, extremes);
            if (simd == 1 && img_has_avx2())
                img_rng = keep; /* the same planes for both kernels */
            runs++;
        }
    }
    free(planes);
    return runs;
}
