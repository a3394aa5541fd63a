/*
 * simd_image.h - simd.h's kernels for profile 4's relight (spec 1.2 §16.8,
 * relight_image.c): SSE2, its AVX2 twin (the same C below, instantiated
 * twice on __m128i and __m256i) and NEON, 16 pixels a step (AVX2: 32).
 * Included by simd.h when the includer defines PTLF_SIMD_IMAGE; the
 * scalar block loop of relight_image.c stays the reference and does each
 * row's last w mod 16 pixels; the kernels compute the same bytes (bit for
 * bit, tests/unit's test_image_simd.c).
 *
 * Why the arithmetic is exact:
 *  - the dot product A = K + sum W c. Each weight W = wh 2^16 + wl modulo
 *    2^32, wl and wh in int16 (any W: wh is taken modulo 2^16). Two
 *    planes' codes, interleaved as int16, times (wl_a, wl_b) and (wh_a,
 *    wh_b) by pmaddwd: exact 32-bit sums (|c wl_a + c' wl_b| <= 2 255
 *    2^15 < 2^31). acc = K + sum lo + (sum hi << 16) is A modulo 2^32, and
 *    A itself: the light's shift e makes |A| <= 2^31 - 1 (§16.8);
 *  - RGB, MRGB: rshr(A, F) = floor((floor(A / 2^(F-1)) + 1) / 2). q =
 *    A >> (F - 1) (arithmetic; F - 1 > 31 taken as 31: then q is 0 or -1
 *    and so is every rshr(A, F), |A| < 2^31 <= 2^(F-1)), saturated to
 *    int16 by packssdw (a saturated q gives 0 or 255 as the true one
 *    does), max 0 (A < 0 gives out 0), then (q + 1) >> 1 by pavgw with 0,
 *    packuswb clamps to 255;
 *  - LUM: Y = min((max(A, 0) + rnd) >> sr, lim) << sl, per light: F > 14:
 *    sr = F - 14, rnd = 2^(sr-1), lim = 2^25, sl = 0 (max(A, 0) + rnd <
 *    2^32: a logical shift); F <= 14: sr = rnd = 0, sl = 14 - F, lim =
 *    2^25 >> sl, exact, so lim << sl = 2^25 and the clamp before the shift
 *    is §16.8's after it. Then C = s c + o in 32 bits (c s by pmullw and
 *    pmulhw on s's int16 halves, modulo 2^32), exact when |s| 255 + |o| <
 *    2^31, the only case the kernels take (else the scalar loop: QLIN
 *    allows |s| up to 2^27); clamped to [0, 2^27]; Y C <= 2^52 by pmuludq
 *    in 64-bit lanes, + 2^37, >> 38 (<= 2^14 + 1), packed with saturation
 *    to bytes (min 255).
 */

#ifndef PTLF_SIMD_IMAGE_BODY

/* The planes in pairs: pair i of channel ch is planes 2 i and 2 i + 1
 * from choff[ch] (bytes from plane 0; RGB: channel ch's first plane), an
 * odd last plane paired with itself (lastb = 0: its b at a, weight 0);
 * w[ch][i], pair i's split weights in channel ch as int16 pairs, (wl_a,
 * wl_b) then (wh_a, wh_b), a in the low half. */
typedef struct {
    size_t plane, lastb, choff[3];
    int32_t w[3][PTLF_IMAGE_PLANES_MAX / 2][2];
    uint32_t np, hi[3]; /* pairs a channel; channel ch has a wh other than 0 */
    uint32_t nch, lum, mrgb; /* mrgb: the channels share the planes */
    int32_t k[3];
    /* RGB, MRGB: q = A >> qs; LUM: Y as above; cs, co: CHRM's QLIN */
    int32_t qs, rnd, sr, lim, sl;
    int32_t cs[3], co[3];
    int16_t csl[3], csh[3]; /* cs split as the weights */
#if PTLF_SIMD_AVX2
    int32_t wf[3][PTLF_IMAGE_PLANES_MAX]; /* MRGB: the weights whole */
#endif
} ptlf_simd_iw;

/* w's (wl, wh) as int16 values, wh modulo 2^16. */
static void ptlf_simd_split(int32_t w, int16_t *wl, int16_t *wh)
{
    uint32_t u = (uint32_t)w, l = ((u & 0xffffu) ^ 0x8000u) - 0x8000u,
             h = ((u - l) >> 16) & 0xffffu;
    *wl = (int16_t)((int32_t)(l & 0xffffu) - (int32_t)((l & 0x8000u) << 1));
    *wh = (int16_t)((int32_t)h - (int32_t)((h & 0x8000u) << 1));
}

/* The kernels' view of a profile 4 setup; 0 where they do not apply (LUM
 * with a CHRM record outside |s| 255 + |o| < 2^31). */
static int ptlf_simd_image_prepare(const ptlf_relight_setup *s,
                                   size_t plane, ptlf_simd_iw *v)
{
    uint32_t P = s->planes, k = s->coef_count, F = 40u - s->shift_e, ch, q;
    uint32_t pn = s->layout == PTLF_LAYOUT_RGB ? k : P, i;
    v->lum = s->layout == PTLF_LAYOUT_LUM;
    v->mrgb = s->layout == PTLF_LAYOUT_MRGB;
    v->nch = v->lum ? 1u : 3u;
    v->np = (pn + 1) / 2;
    v->plane = plane;
    v->lastb = pn % 2 ? 0 : plane;
    for (ch = 0; ch < v->nch; ch++) {
        uint32_t p0 = s->layout == PTLF_LAYOUT_RGB ? ch * k : 0,
                 wb = s->layout == PTLF_LAYOUT_MRGB ? ch * P : 0;
        v->choff[ch] = (size_t)p0 * plane;
        v->hi[ch] = 0;
        for (i = 0; i < v->np; i++) {
            int16_t l[2], h[2];
            for (q = 0; q < 2; q++)
                ptlf_simd_split(2 * i + q < pn ? s->iw[wb + p0 + 2 * i + q] : 0,
                                &l[q], &h[q]);
            v->w[ch][i][0] = (int32_t)((uint32_t)(uint16_t)l[0] |
                                       (uint32_t)(uint16_t)l[1] << 16);
            v->w[ch][i][1] = (int32_t)((uint32_t)(uint16_t)h[0] |
                                       (uint32_t)(uint16_t)h[1] << 16);
            v->hi[ch] |= v->w[ch][i][1] != 0;
        }
        v->k[ch] = s->ik[ch];
#if PTLF_SIMD_AVX2
        if (v->mrgb)
            for (i = 0; i < P; i++)
                v->wf[ch][i] = s->iw[wb + i];
#endif
    }
    v->qs = F - 1 > 31 ? 31 : (int32_t)F - 1;
    if (F > 14) {
        v->sr = (int32_t)F - 14;
        v->rnd = 1 << (v->sr - 1);
        v->lim = 1 << 25;
        v->sl = 0;
    } else {
        v->sr = v->rnd = 0;
        v->sl = 14 - (int32_t)F;
        v->lim = (1 << 25) >> v->sl;
    }
    for (ch = 0; ch < 3; ch++) {
        int64_t cs = s->cs[ch], co = s->co[ch];
        if (v->lum && 255 * (cs < 0 ? -cs : cs) + (co < 0 ? -co : co) >
                          (int64_t)0x7fffffff)
            return 0;
        v->cs[ch] = s->cs[ch];
        v->co[ch] = s->co[ch];
        ptlf_simd_split(s->cs[ch], &v->csl[ch], &v->csh[ch]);
    }
    return 1;
}

#if PTLF_SIMD_SSE2
/* The x86 kernels: the body below on __m128i (SSE2), then on __m256i
 * (AVX2, 32 pixels in two 128-bit lanes: the unpacks and packs are per
 * lane, and every vector of a step went through the same ones, so they
 * compose to the pixels' order again). */
#define PTLF_SIMD_IMAGE_BODY 1
#define SI_V __m128i
#define SI_N 16
#define SI_ATTR
#define SI_INLINE __inline__ __attribute__((always_inline))
#define SI_NOINLINE __attribute__((noinline)) /* its frame off image_rows' */
#define SI_NAME(x) ptlf_simd_image_##x
#define SI_Z() _mm_setzero_si128()
#define SI_SET1(x) _mm_set1_epi32(x)
#define SI_SET1_64(x) _mm_set1_epi64x(x)
#define SI_LOAD(p) _mm_loadu_si128((const __m128i *)(const void *)(p))
#define SI_OP(op) _mm_##op
#define SI_AND _mm_and_si128
#define SI_ANDNOT _mm_andnot_si128
#define SI_OR _mm_or_si128
#include "simd_image.h" /* which undefines them again */

#if PTLF_SIMD_AVX2
#define PTLF_SIMD_IMAGE_BODY 2
#define SI_V __m256i
#define SI_N 32
#define SI_ATTR __attribute__((target("avx2")))
#define SI_INLINE __inline__ __attribute__((always_inline))
#define SI_NOINLINE
#define SI_NAME(x) ptlf_simd_image_##x##_avx2
#define SI_Z() _mm256_setzero_si256()
#define SI_SET1(x) _mm256_set1_epi32(x)
#define SI_SET1_64(x) _mm256_set1_epi64x(x)
#define SI_LOAD(p) _mm256_loadu_si256((const __m256i *)(const void *)(p))
#define SI_OP(op) _mm256_##op
#define SI_AND _mm256_and_si256
#define SI_ANDNOT _mm256_andnot_si256
#define SI_OR _mm256_or_si256
#include "simd_image.h" /* which undefines them again */
#endif
#endif /* PTLF_SIMD_SSE2 */

#if PTLF_SIMD_NEON
/* NEON: one plane at a time, the split weights as the x86 kernels'
 * (vmlal_s16 for the low halves; the high halves' sum only modulo 2^16
 * matters, so vmla_s16 in 16-bit lanes, shifted in by vshll); rshr(A, F)
 * by vrshl (computed without overflow, F taken as at most 32: |A| < 2^31
 * gives 0 from there on), saturating narrows for the clamps; LUM's Y C in
 * 64 bits by vmull_u32, vrshr 38. */
static void ptlf_simd_image_dot(const ptlf_simd_iw *v, uint32_t ch,
                                const uint8_t *lum, int32x4_t acc[4])
{
    int16x8_t hi0 = vdupq_n_s16(0), hi1 = vdupq_n_s16(0);
    uint32_t i, h, t;
    lum += v->choff[ch];
    for (h = 0; h < 4; h++)
        acc[h] = vdupq_n_s32(v->k[ch]);
    for (i = 0; i < v->np; i++, lum += 2 * v->plane)
        for (t = 0; t < 2; t++) {
            uint8x16_t b = vld1q_u8(t ? lum + (i + 1 < v->np ? v->plane : v->lastb) : lum);
            int16x8_t x0 = vreinterpretq_s16_u16(vmovl_u8(vget_low_u8(b))),
                      x1 = vreinterpretq_s16_u16(vmovl_u8(vget_high_u8(b)));
            int16_t wl = (int16_t)(uint16_t)((uint32_t)v->w[ch][i][0] >> 16 * t),
                    wh = (int16_t)(uint16_t)((uint32_t)v->w[ch][i][1] >> 16 * t);
            ptlf_simd_mla16(acc, x0, x1, wl);
            hi0 = vmlaq_n_s16(hi0, x0, wh);
            hi1 = vmlaq_n_s16(hi1, x1, wh);
        }
    ptlf_simd_fold16(acc, hi0, hi1);
}

#if defined(__aarch64__)
/* MRGB: the three channels' dot products in one pass over the planes
 * they share (each plane's 16 bytes loaded and widened once, not three
 * times): the same sums as ptlf_simd_image_dot's per channel. aarch64
 * only: its 32 vector registers hold the twelve accumulators and six
 * high-half sums; arm32's 16 would spill them. */
static void ptlf_simd_image_dot3(const ptlf_simd_iw *v, const uint8_t *lum,
                                 int32x4_t acc[3][4])
{
    int16x8_t hi[3][2];
    uint32_t i, h, t, ch;
    for (ch = 0; ch < 3; ch++) {
        for (h = 0; h < 4; h++)
            acc[ch][h] = vdupq_n_s32(v->k[ch]);
        hi[ch][0] = hi[ch][1] = vdupq_n_s16(0);
    }
    for (i = 0; i < v->np; i++, lum += 2 * v->plane)
        for (t = 0; t < 2; t++) {
            uint8x16_t b = vld1q_u8(t ? lum + (i + 1 < v->np ? v->plane : v->lastb) : lum);
            int16x8_t x0 = vreinterpretq_s16_u16(vmovl_u8(vget_low_u8(b))),
                      x1 = vreinterpretq_s16_u16(vmovl_u8(vget_high_u8(b)));
            for (ch = 0; ch < 3; ch++) {
                int16_t wl = (int16_t)(uint16_t)((uint32_t)v->w[ch][i][0] >> 16 * t),
                        wh = (int16_t)(uint16_t)((uint32_t)v->w[ch][i][1] >> 16 * t);
                ptlf_simd_mla16(acc[ch], x0, x1, wl);
                hi[ch][0] = vmlaq_n_s16(hi[ch][0], x0, wh);
                hi[ch][1] = vmlaq_n_s16(hi[ch][1], x1, wh);
            }
        }
    for (ch = 0; ch < 3; ch++)
        ptlf_simd_fold16(acc[ch], hi[ch][0], hi[ch][1]);
}
#endif

static uint8x16_t ptlf_simd_image_narrow(const uint32x4_t r[4])
{
    return vcombine_u8(vqmovn_u16(vcombine_u16(vqmovn_u32(r[0]), vqmovn_u32(r[1]))),
                       vqmovn_u16(vcombine_u16(vqmovn_u32(r[2]), vqmovn_u32(r[3]))));
}

static void ptlf_simd_image_row(const ptlf_simd_iw *v, const uint8_t *lum,
                                const uint8_t *chroma, size_t plane,
                                uint32_t n, int rgb565, uint8_t *o)
{
    uint32_t j, ch, h;
    int32x4_t nq = vdupq_n_s32(-(v->qs + 1 > 32 ? 32 : v->qs + 1)),
              nsr = vdupq_n_s32(-v->sr), sl = vdupq_n_s32(v->sl);
    for (j = 0; j < n; j += 16) {
        int32x4_t acc[4];
        uint8x16x3_t rgb;
        if (v->lum) {
            uint32x4_t y[4];
            ptlf_simd_image_dot(v, 0, lum + j, acc);
            for (h = 0; h < 4; h++) {
                uint32x4_t t = vreinterpretq_u32_s32(vmaxq_s32(acc[h], vdupq_n_s32(0)));
                t = vminq_u32(vrshlq_u32(t, nsr), vdupq_n_u32((uint32_t)v->lim));
                y[h] = vshlq_u32(t, sl);
            }
            for (ch = 0; ch < 3; ch++) {
                uint8x16_t c = vld1q_u8(chroma + (size_t)ch * plane + j);
                uint16x8_t c0 = vmovl_u8(vget_low_u8(c)), c1 = vmovl_u8(vget_high_u8(c));
                uint32x4_t r[4];
                for (h = 0; h < 4; h++) {
                    uint16x8_t cw = h < 2 ? c0 : c1;
                    int32x4_t c32 = vreinterpretq_s32_u32(
                        vmovl_u16(h & 1 ? vget_high_u16(cw) : vget_low_u16(cw)));
                    /* C = clamp(s c + o, 0, 2^27): exact in 32 bits here */
                    int32x4_t C = vmlaq_n_s32(vdupq_n_s32(v->co[ch]), c32, v->cs[ch]);
                    uint32x4_t Cu = vreinterpretq_u32_s32(
                        vminq_s32(vmaxq_s32(C, vdupq_n_s32(0)), vdupq_n_s32(1 << 27)));
                    uint64x2_t lo = vrshrq_n_u64(vmull_u32(vget_low_u32(y[h]), vget_low_u32(Cu)), 38),
                               hi = vrshrq_n_u64(vmull_u32(vget_high_u32(y[h]), vget_high_u32(Cu)), 38);
                    r[h] = vcombine_u32(vmovn_u64(lo), vmovn_u64(hi));
                }
                rgb.val[ch] = ptlf_simd_image_narrow(r);
            }
#if defined(__aarch64__)
        } else if (v->mrgb) {
            int32x4_t acc3[3][4];
            ptlf_simd_image_dot3(v, lum + j, acc3);
            for (ch = 0; ch < 3; ch++) {
                uint32x4_t r[4];
                for (h = 0; h < 4; h++) /* clamp(rshr(A, F), 0, 2^16 - 1) */
                    r[h] = vmovl_u16(vqmovun_s32(vrshlq_s32(acc3[ch][h], nq)));
                rgb.val[ch] = ptlf_simd_image_narrow(r);
            }
#endif
        } else
            for (ch = 0; ch < 3; ch++) {
                uint32x4_t r[4];
                ptlf_simd_image_dot(v, ch, lum + j, acc);
                for (h = 0; h < 4; h++) /* clamp(rshr(A, F), 0, 2^16 - 1) */
                    r[h] = vmovl_u16(vqmovun_s32(vrshlq_s32(acc[h], nq)));
                rgb.val[ch] = ptlf_simd_image_narrow(r);
            }
        if (rgb565) {
            uint16_t *d = (uint16_t *)(void *)(o + 2 * (size_t)j);
            for (h = 0; h < 2; h++) {
                uint8x8_t r = h ? vget_high_u8(rgb.val[0]) : vget_low_u8(rgb.val[0]),
                          g = h ? vget_high_u8(rgb.val[1]) : vget_low_u8(rgb.val[1]),
                          b = h ? vget_high_u8(rgb.val[2]) : vget_low_u8(rgb.val[2]);
                uint16x8_t px = vshll_n_u8(r, 8);
                px = vsriq_n_u16(px, vshll_n_u8(g, 8), 5);
                px = vsriq_n_u16(px, vshll_n_u8(b, 8), 11);
                vst1q_u16(d + 8 * h, px);
            }
        } else
            vst3q_u8(o + 3 * (size_t)j, rgb);
    }
}
#endif /* PTLF_SIMD_NEON */

#else /* PTLF_SIMD_IMAGE_BODY: the x86 body, once per vector type */

/* The pairs' codes at lum as int16 pairs (a, b) of x[0..3]. */
#define SI_PAIR(i)                                                             \
    SI_V a = SI_LOAD(lum), b = SI_LOAD(lum + (i + 1 < np ? plane : v->lastb)); \
    SI_V l = SI_OP(unpacklo_epi8)(a, b), u = SI_OP(unpackhi_epi8)(a, b), x[4]; \
    x[0] = SI_OP(unpacklo_epi8)(l, z);                                         \
    x[1] = SI_OP(unpackhi_epi8)(l, z);                                         \
    x[2] = SI_OP(unpacklo_epi8)(u, z);                                         \
    x[3] = SI_OP(unpackhi_epi8)(u, z)

/* acc = A of channel ch for SI_N pixels at lum (codes of plane 0): the
 * high halves' products shifted in pair by pair (no second set of
 * accumulators: 16 vector registers hold the loop). */
static SI_ATTR SI_INLINE void SI_NAME(dot)(const ptlf_simd_iw *v, uint32_t ch,
                                           const uint8_t *lum, SI_V out[4])
{
    const SI_V z = SI_Z();
    const int32_t (*w)[2] = v->w[ch];
    const size_t plane = v->plane;
    uint32_t i, h, np = v->np;
    SI_V acc[4]; /* local: stores through out would be kept in the loop */
    lum += v->choff[ch];
    for (h = 0; h < 4; h++)
        acc[h] = SI_SET1(v->k[ch]);
    if (v->hi[ch])
        for (i = 0; i < np; i++, lum += 2 * plane) {
            SI_PAIR(i);
            SI_V wl = SI_SET1(w[i][0]), wh = SI_SET1(w[i][1]);
            for (h = 0; h < 4; h++)
                acc[h] = SI_OP(add_epi32)(
                    acc[h], SI_OP(add_epi32)(SI_OP(madd_epi16)(x[h], wl),
                                             SI_OP(slli_epi32)(SI_OP(madd_epi16)(x[h], wh), 16)));
        }
    else
        for (i = 0; i < np; i++, lum += 2 * plane) {
            SI_PAIR(i);
            SI_V wl = SI_SET1(w[i][0]);
            for (h = 0; h < 4; h++)
                acc[h] = SI_OP(add_epi32)(acc[h], SI_OP(madd_epi16)(x[h], wl));
        }
    for (h = 0; h < 4; h++)
        out[h] = acc[h];
}
#undef SI_PAIR

/* dot's acc for MRGB's three channels at once (each pair's codes loaded
 * and unpacked once for the three), in two halves of the SI_N pixels
 * (acc[0..1], then acc[2..3]: 6 accumulators, the high halves' products
 * shifted in pair by pair as dot's). hi: some channel has a wh other than
 * 0 (a compile-time constant where inlined). */
static SI_ATTR SI_INLINE void SI_NAME(dot3h)(const ptlf_simd_iw *v, const uint8_t *lum,
                                             uint32_t half, int hi, SI_V out[3][4])
{
    const SI_V z = SI_Z();
    const size_t plane = v->plane;
    uint32_t i, ch, t, np = v->np;
    SI_V lo[3][2];
    for (ch = 0; ch < 3; ch++)
        for (t = 0; t < 2; t++)
            lo[ch][t] = SI_SET1(v->k[ch]);
    for (i = 0; i < np; i++, lum += 2 * plane) {
        SI_V a = SI_LOAD(lum), b = SI_LOAD(lum + (i + 1 < np ? plane : v->lastb));
        SI_V l = half ? SI_OP(unpackhi_epi8)(a, b) : SI_OP(unpacklo_epi8)(a, b), x[2];
        x[0] = SI_OP(unpacklo_epi8)(l, z);
        x[1] = SI_OP(unpackhi_epi8)(l, z);
        for (ch = 0; ch < 3; ch++) {
            SI_V wl = SI_SET1(v->w[ch][i][0]);
            if (hi) {
                SI_V wh = SI_SET1(v->w[ch][i][1]);
                for (t = 0; t < 2; t++)
                    lo[ch][t] = SI_OP(add_epi32)(
                        lo[ch][t], SI_OP(add_epi32)(SI_OP(madd_epi16)(x[t], wl),
                                                    SI_OP(slli_epi32)(SI_OP(madd_epi16)(x[t], wh), 16)));
            } else
                for (t = 0; t < 2; t++)
                    lo[ch][t] = SI_OP(add_epi32)(lo[ch][t], SI_OP(madd_epi16)(x[t], wl));
        }
    }
    for (ch = 0; ch < 3; ch++)
        for (t = 0; t < 2; t++)
            out[ch][2 * half + t] = lo[ch][t];
}

static SI_ATTR SI_INLINE void SI_NAME(dot3)(const ptlf_simd_iw *v, const uint8_t *lum,
                                            SI_V out[3][4])
{
    uint32_t half;
    if (v->hi[0] | v->hi[1] | v->hi[2])
        for (half = 0; half < 2; half++)
            SI_NAME(dot3h)(v, lum, half, 1, out);
    else
        for (half = 0; half < 2; half++)
            SI_NAME(dot3h)(v, lum, half, 0, out);
}

#if PTLF_SIMD_IMAGE_BODY == 2
/* AVX2, MRGB with a wh other than 0: A = K + sum W c modulo 2^32 plane by
 * plane by vpmulld of the whole weights (wf) and the codes zero-extended
 * to int32 straight from memory (fewer instructions than the split
 * weights' two pmaddwd, shift and adds, and faster measured), in two
 * halves of 16 pixels (6 accumulators); out[ch][t] holds pixels 8 t .. 8 t
 * + 7 in order (not dot's): rshr's bytes then have their dwords in the
 * order 0, 2, 4, 6, 1, 3, 5, 7 (vpermd puts them back). */
static SI_ATTR SI_INLINE void SI_NAME(dot3w)(const ptlf_simd_iw *v, const uint8_t *lum,
                                             SI_V out[3][4])
{
    const size_t plane = v->plane;
    uint32_t i, ch, t, half, P = 2 * v->np - (v->lastb ? 0u : 1u);
    for (half = 0; half < 2; half++) {
        const uint8_t *p = lum + 16 * half;
        SI_V acc[3][2];
        for (ch = 0; ch < 3; ch++)
            for (t = 0; t < 2; t++)
                acc[ch][t] = SI_SET1(v->k[ch]);
        for (i = 0; i < P; i++, p += plane) {
            SI_V c[2];
            for (t = 0; t < 2; t++)
                c[t] = _mm256_cvtepu8_epi32(_mm_loadl_epi64((const __m128i *)(const void *)(p + 8 * t)));
            for (ch = 0; ch < 3; ch++) {
                SI_V w = SI_SET1(v->wf[ch][i]);
                for (t = 0; t < 2; t++)
                    acc[ch][t] = SI_OP(add_epi32)(acc[ch][t], SI_OP(mullo_epi32)(c[t], w));
            }
        }
        for (ch = 0; ch < 3; ch++)
            for (t = 0; t < 2; t++)
                out[ch][2 * half + t] = acc[ch][t];
    }
}
#endif

/* Four int32 vectors (pixels in the order of dot's acc) to bytes, with
 * signed saturation to int16 and unsigned to bytes. */
static SI_ATTR SI_INLINE SI_V SI_NAME(narrow)(const SI_V r[4])
{
    return SI_OP(packus_epi16)(SI_OP(packs_epi32)(r[0], r[1]),
                               SI_OP(packs_epi32)(r[2], r[3]));
}

/* RGB, MRGB: clamp(rshr(A, F), 0, 255) of dot's acc, q = A >> qs as bytes. */
static SI_ATTR SI_INLINE SI_V SI_NAME(rshr)(const SI_V acc[4], __m128i qs)
{
    const SI_V z = SI_Z();
    SI_V q[2];
    uint32_t h;
    for (h = 0; h < 2; h++) {
        q[h] = SI_OP(packs_epi32)(SI_OP(sra_epi32)(acc[2 * h], qs),
                                  SI_OP(sra_epi32)(acc[2 * h + 1], qs));
        q[h] = SI_OP(avg_epu16)(SI_OP(max_epi16)(q[h], z), z);
    }
    return SI_OP(packus_epi16)(q[0], q[1]);
}

/* Channel ch of LUM: min(255, rshr(Y C, 38)) of SI_N pixels, Y from dot's
 * acc order, c the CHRM codes. */
static SI_ATTR SI_INLINE SI_V SI_NAME(shade)(const ptlf_simd_iw *v, uint32_t ch,
                                   const SI_V y[4], const uint8_t *c)
{
    const SI_V z = SI_Z(), top = SI_SET1(1 << 27), r37 = SI_SET1_64((int64_t)1 << 37);
    const SI_V sl = SI_OP(set1_epi16)(v->csl[ch]),
               sh = SI_OP(set1_epi16)(v->csh[ch]), o = SI_SET1(v->co[ch]);
    SI_V cb = SI_LOAD(c), r[4];
    uint32_t h;
    for (h = 0; h < 2; h++) {
        SI_V cw = h ? SI_OP(unpackhi_epi8)(cb, z) : SI_OP(unpacklo_epi8)(cb, z);
        /* c sl as int32 from its low and high halves, + (c sh) << 16 */
        SI_V ml = SI_OP(mullo_epi16)(cw, sl), mh = SI_OP(mulhi_epi16)(cw, sl),
             hs = SI_OP(mullo_epi16)(cw, sh);
        SI_V cc[2];
        uint32_t t;
        cc[0] = SI_OP(add_epi32)(SI_OP(unpacklo_epi16)(ml, mh),
                                 SI_OP(unpacklo_epi16)(z, hs));
        cc[1] = SI_OP(add_epi32)(SI_OP(unpackhi_epi16)(ml, mh),
                                 SI_OP(unpackhi_epi16)(z, hs));
        for (t = 0; t < 2; t++) {
            SI_V C = SI_OP(add_epi32)(cc[t], o), m, ev, od, Y = y[2 * h + t];
            C = SI_ANDNOT(SI_OP(srai_epi32)(C, 31), C); /* max 0 */
            m = SI_OP(cmpgt_epi32)(C, top);                      /* min 2^27 */
            C = SI_OR(SI_ANDNOT(m, C), SI_AND(m, top));
            /* Y C in 64-bit lanes: even pixels, then odd */
            ev = SI_OP(mul_epu32)(Y, C);
            od = SI_OP(mul_epu32)(SI_OP(srli_epi64)(Y, 32), SI_OP(srli_epi64)(C, 32));
            ev = SI_OP(srli_epi64)(SI_OP(add_epi64)(ev, r37), 38);
            od = SI_OP(srli_epi64)(SI_OP(add_epi64)(od, r37), 38);
            r[2 * h + t] = SI_OR(ev, SI_OP(slli_epi64)(od, 32));
        }
    }
    return SI_NAME(narrow)(r);
}

#if PTLF_SIMD_IMAGE_BODY == 2
/* shade with AVX2's 32-bit multiply and min/max: C = s c + o by vpmulld
 * (exact as above), Y C's odd pixels' 64-bit products shifted by 6 only
 * (their 32-bit result lands in the odd dword: vpblendd); yo: y's odd
 * pixels in the even dwords (shared by the three channels). */
static SI_ATTR SI_INLINE SI_V SI_NAME(shade32)(const ptlf_simd_iw *v, uint32_t ch,
                                               const SI_V y[4], const SI_V yo[4],
                                               const uint8_t *c)
{
    const SI_V z = SI_Z(), top = SI_SET1(1 << 27), r37 = SI_SET1_64((int64_t)1 << 37);
    const SI_V cs = SI_SET1(v->cs[ch]), o = SI_SET1(v->co[ch]);
    SI_V cb = SI_LOAD(c), r[4];
    uint32_t h, t;
    for (h = 0; h < 2; h++) {
        SI_V cw = h ? SI_OP(unpackhi_epi8)(cb, z) : SI_OP(unpacklo_epi8)(cb, z);
        for (t = 0; t < 2; t++) {
            SI_V C = t ? SI_OP(unpackhi_epi16)(cw, z) : SI_OP(unpacklo_epi16)(cw, z), ev, od;
            C = SI_OP(add_epi32)(SI_OP(mullo_epi32)(C, cs), o);
            C = SI_OP(min_epi32)(SI_OP(max_epi32)(C, z), top);
            ev = SI_OP(mul_epu32)(y[2 * h + t], C);
            od = SI_OP(mul_epu32)(yo[2 * h + t], SI_OP(srli_epi64)(C, 32));
            ev = SI_OP(srli_epi64)(SI_OP(add_epi64)(ev, r37), 38);
            od = SI_OP(srli_epi64)(SI_OP(add_epi64)(od, r37), 6);
            r[2 * h + t] = SI_OP(blend_epi32)(ev, od, 0xaa);
        }
    }
    return SI_NAME(narrow)(r);
}
#endif

/* The SI_N pixels from j of n to o. */
static SI_ATTR SI_INLINE void SI_NAME(store)(const SI_V rgb[3], uint8_t *o, uint32_t j,
                                             uint32_t n, int rgb565)
{
#if PTLF_SIMD_IMAGE_BODY == 1
    ptlf_simd_store16(rgb, o + (rgb565 ? 2u : 3u) * (size_t)j, rgb565, j + SI_N >= n);
#else
    ptlf_simd_store32_avx2(rgb, o + (rgb565 ? 2u : 3u) * (size_t)j, rgb565, j + SI_N >= n);
#endif
}

/* row for MRGB (its own function: the other layouts' loop keeps its
 * registers). */
static SI_ATTR SI_NOINLINE void SI_NAME(row_mrgb)(const ptlf_simd_iw *v, const uint8_t *lum,
                                                  uint32_t n, int rgb565, uint8_t *o)
{
    const __m128i qs = _mm_cvtsi32_si128(v->qs);
    uint32_t j, ch;
    for (j = 0; j < n; j += SI_N) {
        SI_V a3[3][4], rgb[3];
#if PTLF_SIMD_IMAGE_BODY == 2
        if (v->hi[0] | v->hi[1] | v->hi[2]) {
            const __m256i ord = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
            SI_NAME(dot3w)(v, lum + j, a3);
            for (ch = 0; ch < 3; ch++)
                rgb[ch] = _mm256_permutevar8x32_epi32(SI_NAME(rshr)(a3[ch], qs), ord);
        } else
#endif
        {
            SI_NAME(dot3)(v, lum + j, a3);
            for (ch = 0; ch < 3; ch++)
                rgb[ch] = SI_NAME(rshr)(a3[ch], qs);
        }
        SI_NAME(store)(rgb, o, j, n, rgb565);
    }
}

/* n pixels (a multiple of SI_N) of one row: lum and chroma at the row's
 * first pixel, to o in fmt. */
static SI_ATTR SI_NOINLINE void SI_NAME(row)(const ptlf_simd_iw *v, const uint8_t *lum,
                                 const uint8_t *chroma, size_t plane,
                                 uint32_t n, int rgb565, uint8_t *o)
{
    const SI_V rnd = SI_SET1(v->rnd), lim = SI_SET1(v->lim);
    const __m128i qs = _mm_cvtsi32_si128(v->qs), sr = _mm_cvtsi32_si128(v->sr),
                  sl = _mm_cvtsi32_si128(v->sl);
    uint32_t j, ch, h;
    if (v->mrgb) {
        SI_NAME(row_mrgb)(v, lum, n, rgb565, o);
        return;
    }
    for (j = 0; j < n; j += SI_N) {
        SI_V acc[4], rgb[3];
        if (v->lum) {
            SI_NAME(dot)(v, 0, lum + j, acc);
#if PTLF_SIMD_IMAGE_BODY == 2
            {
                SI_V yo[4];
                for (h = 0; h < 4; h++) {
                    SI_V t = SI_OP(max_epi32)(acc[h], SI_Z());
                    t = SI_OP(srl_epi32)(SI_OP(add_epi32)(t, rnd), sr);
                    acc[h] = SI_OP(sll_epi32)(SI_OP(min_epi32)(t, lim), sl);
                    yo[h] = SI_OP(srli_epi64)(acc[h], 32);
                }
                for (ch = 0; ch < 3; ch++)
                    rgb[ch] = SI_NAME(shade32)(v, ch, acc, yo, chroma + (size_t)ch * plane + j);
            }
#else
            for (h = 0; h < 4; h++) {
                SI_V t = SI_ANDNOT(SI_OP(srai_epi32)(acc[h], 31), acc[h]), m;
                t = SI_OP(srl_epi32)(SI_OP(add_epi32)(t, rnd), sr);
                m = SI_OP(cmpgt_epi32)(t, lim);
                t = SI_OR(SI_ANDNOT(m, t), SI_AND(m, lim));
                acc[h] = SI_OP(sll_epi32)(t, sl);
            }
            for (ch = 0; ch < 3; ch++)
                rgb[ch] = SI_NAME(shade)(v, ch, acc, chroma + (size_t)ch * plane + j);
#endif
        } else
            for (ch = 0; ch < 3; ch++) {
                SI_NAME(dot)(v, ch, lum + j, acc);
                rgb[ch] = SI_NAME(rshr)(acc, qs);
            }
        SI_NAME(store)(rgb, o, j, n, rgb565);
    }
}

/* the instantiation's macros, so that the next one can define its own */
#undef PTLF_SIMD_IMAGE_BODY
#undef SI_V
#undef SI_N
#undef SI_ATTR
#undef SI_INLINE
#undef SI_NOINLINE
#undef SI_NAME
#undef SI_Z
#undef SI_SET1
#undef SI_SET1_64
#undef SI_LOAD
#undef SI_OP
#undef SI_AND
#undef SI_ANDNOT
#undef SI_OR
#endif /* PTLF_SIMD_IMAGE_BODY */
