/*
 * relight_simd_cases.h - ptlf_relight_rows (its SIMD kernel where the
 * build has one, runtime/simd.h, and the scalar block loop for the rest of
 * each row) against the scalar pixel-by-pixel relight of ptlf_internal.h
 * (what builds for size run), bit for bit: random planes, random setups
 * (front, back, both; weights across the whole range C5 allows, the 16-bit
 * halves' edges among them; lights through ptlf_relight_prepare), both
 * pixel formats, widths 1..80 (kernel steps and scalar tails), strips of
 * any row0 and height, strides with padding left untouched.
 *
 * Included by tests/unit/test_relight_simd.c (cmocka) and by
 * cross/relight_simd_check.c (plain C, run under qemu for the NEON
 * kernel); the includer defines SIMD_FAIL((fmt, ...)) and includes
 * <stdio.h>, <stdlib.h>, <string.h> and ptlf_internal.h first.
 */
#include "simd_rows_check.h"

static uint32_t rng = 2463534242u;

static uint32_t next(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return rng;
}

/* A weight with |w| <= lim, often at the edges of its 16-bit halves. */
static int32_t weight(int32_t lim)
{
    static const int32_t edge[] = {0, 1, -1, 32767, 32768, -32768, -32769,
                                   65535, 65536, -65536, 98304, -98305};
    int32_t w;
    if (next() % 4 == 0)
        w = edge[next() % (sizeof edge / sizeof edge[0])];
    else
        w = (int32_t)(next() % (2u * (uint32_t)lim + 1)) - lim;
    return w > lim ? lim : w < -lim ? -lim : w;
}

/* One setup on one random image, every strip shape and both formats. */
static void check(const ptlf_relight_setup *s, uint32_t w, uint32_t h,
                  uint8_t *planes, uint8_t dark)
{
    size_t plane = (size_t)w * h, i;
    ptlf_planes p;
    uint8_t *out = malloc(plane * 3 + 64 * h + 64);
    for (i = 0; i < 15 * plane; i++)
        planes[i] = (uint8_t)next();
    if (dark) /* chroma near 255 and 0: clamps on both sides */
        for (i = 12 * plane; i < 15 * plane; i++)
            planes[i] = (uint8_t)(next() & 1 ? 255 - (next() & 3) : next() & 3);
    memset(&p, 0, sizeof p);
    p.width = w;
    p.height = h;
    p.lum_front = planes;
    p.lum_back = planes + 6 * plane;
    p.chroma = planes + 12 * plane;
    simd_check_rows(s, &p, out, next, ptlf_relight_pixel, "profile 1");
    free(out);
}

/* Weights set directly: the sums stay below 2^31 - 512 in magnitude (C5)
 * with 12 planes of bytes up to 255. */
static void simd_random_weights(void)
{
    uint8_t *planes = malloc(15 * 80 * 6);
    int t, k;
    for (t = 0; t < 1500; t++) {
        ptlf_relight_setup s;
        uint32_t w = 1 + next() % 80, h = 1 + next() % 6;
        int32_t lim = t % 3 == 0 ? 700000 : t % 3 == 1 ? 40000 : 3000;
        int64_t sum = 0;
        memset(&s, 0, sizeof s);
        s.use_front = (uint8_t)(t % 4 != 3);
        s.use_back = (uint8_t)(t % 4 >= 2);
        for (k = 0; k < 6; k++) {
            s.wf[k] = s.use_front ? weight(lim) : 0;
            s.wb[k] = s.use_back ? weight(lim) : 0;
            sum += 255 * ((int64_t)llabs(s.wf[k]) + llabs(s.wb[k]));
        }
        s.k = (int32_t)((int64_t)(next() % (2u * (uint32_t)(2147483000 - sum) + 1)) -
                        (2147483000 - sum));
        check(&s, w, h, planes, (uint8_t)(t & 1));
    }
    free(planes);
}

/* Setups of ptlf_relight_prepare: random lights on a random camera, front
 * only, back only and the blend band. */
static void simd_random_lights(void)
{
    uint8_t *planes = malloc(15 * 80 * 6);
    int t, k, h;
    for (t = 0; t < 600; t++) {
        ptlf_camera cam;
        ptlf_relight_setup s;
        int32_t l[3];
        memset(&cam, 0, sizeof cam);
        for (h = 0; h < 2; h++)
            for (k = 0; k < 6; k++) {
                cam.scale_q24[h][k] = (int32_t)(next() % 200000);
                cam.bias[h][k] = (int16_t)(next() % 256);
            }
        for (k = 0; k < 3; k++)
            l[k] = (int32_t)(next() % 2000001) - 1000000;
        if (ptlf_relight_prepare(&cam, 1, (uint16_t)(t % 2 ? 3000 : 0), l, &s) !=
            PTLF_OK)
            continue;
        check(&s, 1 + next() % 80, 1 + next() % 6, planes, 0);
    }
    free(planes);
}


#if PTLF_MODEL
/* Profile 3 setups (§15.5, s->model 1) against ptlf_model_pixel: QUAN-like
 * scales and biases at Q1's bound (|L| < 9 2^27), every horizon and
 * visibility case (none, no triangle, a random triangle's weights), lights
 * on the axes and anywhere, random HNRM codes and VISB bits (set bits past
 * the width among them), on the strips and formats of check(); a third
 * of the setups on the build's own kernel (simd = 1: SSE2 on x86-64). */
static void check_model(const ptlf_relight_setup *s, uint32_t w, uint32_t h,
                        uint32_t D)
{
    size_t plane = (size_t)w * h, r8 = (w + 7) / 8, i;
    ptlf_planes p;
    uint8_t *out = malloc(plane * 3 + 64 * h + 64);
    /* planes of their exact size: a read past them is the sanitizers' */
    uint8_t *planes = malloc(14 * plane + D * r8 * h);
    for (i = 0; i < 14 * plane + D * r8 * h; i++)
        planes[i] = (uint8_t)next();
    memset(&p, 0, sizeof p);
    p.width = w;
    p.height = h;
    p.lum_model = planes;
    p.chroma = planes + 9 * plane;
    p.horizon = s->horizon ? planes + 12 * plane : NULL;
    p.visibility = s->visibility ? planes + 14 * plane : NULL;
    {
        char desc[64];
        snprintf(desc, sizeof desc, "model hz %u vis %u/%u", s->horizon,
                 s->visibility, s->vis_all);
        simd_check_rows(s, &p, out, next, ptlf_model_pixel, desc);
    }
    free(out);
    free(planes);
}

static void simd_random_models(void)
{
    int t, k;
    for (t = 0; t < 1500; t++) {
        ptlf_relight_setup s;
        uint32_t kk = 0, D = 3 + next() % 6, m = next() % 4;
        int32_t l[3];
        memset(&s, 0, sizeof s);
        s.model = 1;
        s.simd = (uint8_t)(t % 3 == 0); /* 1: the build's own kernel (SSE2,
                                         * NEON); 0: the CPU's (AVX2) */
        s.horizon = (uint8_t)(t % 2);
        s.visibility = (uint8_t)(t / 2 % 2);
        s.vis_all = (uint8_t)(s.visibility && next() % 5 == 0);
        for (k = 0; k < PTLF_MODEL_K_MAX; k++) {
            /* Q1: s (255 + |b|) <= 2^27, |W| <= s */
            int32_t b = m == 0 ? (int32_t)(next() % 65536) - 32768
                               : (int32_t)(next() % 256),
                    sc = (int32_t)((1u << 27) / (255u + (uint32_t)(b < 0 ? -b : b)));
            if (next() % 2)
                sc = 1 + (int32_t)(next() % (uint32_t)sc);
            s.w[k] = next() % 3 == 0 ? (next() % 2 ? sc : -sc)
                                     : (int32_t)(next() % (2u * (uint32_t)sc + 1)) - sc;
            kk -= (uint32_t)s.w[k] * (uint32_t)b;
        }
        s.k = (int32_t)(kk < 0x80000000u ? (int32_t)kk : -(int32_t)(~kk) - 1);
        if (next() % 4 == 0) { /* an axis */
            l[0] = l[1] = l[2] = 0;
            l[next() % 3] = next() % 2 ? 16384 : -16384;
        } else
            for (k = 0; k < 3; k++)
                l[k] = (int32_t)(next() % 32769) - 16384;
        s.lx_q14 = (int16_t)l[0];
        s.ly_q14 = (int16_t)l[1];
        s.lz_q14 = (int16_t)l[2];
        s.omega[0] = (uint16_t)(next() % 16385);
        s.omega[1] = (uint16_t)(next() % (16385u - s.omega[0]));
        s.omega[2] = (uint16_t)(16384 - s.omega[0] - s.omega[1]);
        if (next() % 4 == 0) { /* one direction holds it all */
            s.omega[0] = s.omega[1] = 0;
            s.omega[2] = 16384;
        }
        for (k = 0; k < 3; k++)
            s.dir[k] = (uint16_t)(next() % D);
        check_model(&s, 1 + next() % 80, 1 + next() % 6, D);
    }
}
#endif
