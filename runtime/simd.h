/*
 * simd.h - the one place the runtime uses SIMD (with its sibling
 * simd_image.h): kernels for the row loop of relight.c, the §9 relight
 * and profile 3's §15.5 (ptlf_simd_model_row*, below the §9 ones): SSE2
 * on x86 targets that have it (every x86-64 one: the distribution
 * baseline), with an AVX2 twin chosen at run time by cpuid on x86-64 with
 * gcc or clang (-DPTLF_NO_AVX2: SSE2 only); NEON on ARM targets that have
 * it (aarch64; arm32 -mfpu=neon). Builds for size (__OPTIMIZE_SIZE__),
 * targets without SSE2 and builds with -DPTLF_NO_SIMD use the scalar block
 * loop of relight.c, the reference; the kernels compute the same integers
 * (bit for bit, tests/unit's test_relight_simd.c, against
 * ptlf_relight_pixel and ptlf_model_pixel). Profile 4's kernels (§16.8)
 * are simd_image.h's, included at the end for relight_image.c
 * (PTLF_SIMD_IMAGE defined), which then sees only them and the helpers
 * they share.
 *
 * The arithmetic, 16 pixels at a time, for SSE2's 16-bit multiplies:
 *  - each weight w = wh 2^16 + wl modulo 2^32, wl and wh in int16; pairs of
 *    planes' bytes, interleaved as int16, times (wl, wl') and (wh, wh')
 *    with pmaddwd give exact 32-bit sums (|wl p| < 2^23); acc = k + 512 +
 *    sum lo + (sum hi << 16), which is L + 512 modulo 2^32, and exact as
 *    int32 (|L| < 2^31 - 512, C5);
 *  - Y = acc >> 10 (arithmetic; negative Y give negative products below,
 *    saturated to 0 as max(0, .) would) = yh 2^14 + yl with yh = acc >> 24
 *    in [-128, 127] and yl in [0, 2^14);
 *  - rshr(Y c, 14) = yh c + ((yl c + 8192) >> 14), in 16 bits: yh c by
 *    pmullw, the second term as (floor(yl c / 2^13) + 1) >> 1, the floor
 *    by pmulhuw of 4 yl and 2 c, the rest by pavgw with 0; |result| <=
 *    32640; packuswb clamps to [0, 255].
 */
#ifndef PTLF_SIMD_H
#define PTLF_SIMD_H

#if defined(__OPTIMIZE_SIZE__) || defined(PTLF_NO_SIMD)
#define PTLF_SIMD_SSE2 0
#define PTLF_SIMD_NEON 0
#elif defined(__SSE2__)
#define PTLF_SIMD_SSE2 1
#define PTLF_SIMD_NEON 0
#include <emmintrin.h>
/* and on x86-64 with gcc or clang, AVX2 at run time (cpuid; a function
 * built for AVX2 by the target attribute: the build itself stays SSE2) */
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) &&      \
    !defined(PTLF_NO_AVX2)
#define PTLF_SIMD_AVX2 1
#include <cpuid.h>
#include <immintrin.h>
#endif
#elif defined(__ARM_NEON)
#define PTLF_SIMD_SSE2 0
#define PTLF_SIMD_NEON 1
#include <arm_neon.h>
#else
#define PTLF_SIMD_SSE2 0
#define PTLF_SIMD_NEON 0
#endif
#ifndef PTLF_SIMD_AVX2
#define PTLF_SIMD_AVX2 0
#endif
/* One of the kernels below: ptlf_simd_prepare, ptlf_simd_row. */
#define PTLF_SIMD (PTLF_SIMD_SSE2 || PTLF_SIMD_NEON)

#if PTLF_SIMD_SSE2
/* Pixels per step of the kernels. */
#define PTLF_SIMD_N 16

#ifndef PTLF_SIMD_IMAGE
/* Two planes and their weights split: (wl_a, wl_b) and (wh_a, wh_b) in
 * each int32 lane. */
typedef struct {
    const uint8_t *a, *b;
    __m128i wlo, whi;
} ptlf_simd_pl2;

/* Up to 12 planes (front and back) in pairs: hl[] those with a wh other
 * than 0, lo[] the others (wh = 0: their high halves are skipped). */
typedef struct {
    ptlf_simd_pl2 hl[6], lo[6];
    int nhl, nlo;
    __m128i k512; /* k + 512 */
} ptlf_simd_w;

static __m128i ptlf_simd_pair(int32_t a, int32_t b, int hi)
{
    /* wl: the low 16 bits, sign-extended (modulo 2^32); wh: (w - wl) >> 16 */
    uint32_t ua = (uint32_t)a, ub = (uint32_t)b;
    uint32_t sa = ((ua & 0xffffu) ^ 0x8000u) - 0x8000u,
             sb = ((ub & 0xffffu) ^ 0x8000u) - 0x8000u;
    uint32_t la = hi ? (ua - sa) >> 16 : sa, lb = hi ? (ub - sb) >> 16 : sb;
    return _mm_set1_epi32((int32_t)((la & 0xffffu) | (lb & 0xffffu) << 16));
}

/* wh of w is 0: |w| < 2^15. */
static int ptlf_simd_small(int32_t w)
{
    return w >= -32768 && w < 32768;
}

/* The setup's planes and weights for rows of p (front, back or both), those
 * whose wh is not 0 first (the sum does not depend on the order, and pairs
 * of planes with wh = 0 skip the high halves). */
static void ptlf_simd_prepare(const ptlf_relight_setup *s,
                              const ptlf_planes *p, size_t plane,
                              ptlf_simd_w *v)
{
    const uint8_t *pl[12], *po[12];
    int32_t w[12], wo[12];
    int n = 0, k, i, o = 0, m;
#if PTLF_MODEL
    if (s->model) { /* §15.5's nine planes, and the ninth again, weight 0 */
        for (k = 0; k < PTLF_MODEL_K_MAX; k++) {
            pl[n] = p->lum_model + (size_t)k * plane;
            w[n++] = s->w[k];
        }
        pl[n] = pl[n - 1];
        w[n++] = 0;
    } else
#endif
    {
    if (s->use_front)
        for (k = 0; k < 6; k++) {
            pl[n] = p->lum_front + (size_t)k * plane;
            w[n++] = s->wf[k];
        }
    if (s->use_back)
        for (k = 0; k < 6; k++) {
            pl[n] = p->lum_back + (size_t)k * plane;
            w[n++] = s->wb[k];
        }
    }
    for (m = 0; m < 2; m++) /* the large ones, then the small */
        for (k = 0; k < n; k++)
            if (ptlf_simd_small(w[k]) == m) {
                po[o] = pl[k];
                wo[o++] = w[k];
            }
    v->nhl = v->nlo = 0;
    for (i = 0; i < n; i += 2) {
        int big = !ptlf_simd_small(wo[i]) || !ptlf_simd_small(wo[i + 1]);
        ptlf_simd_pl2 *d = big ? &v->hl[v->nhl++] : &v->lo[v->nlo++];
        d->a = po[i];
        d->b = po[i + 1];
        d->wlo = ptlf_simd_pair(wo[i], wo[i + 1], 0);
        d->whi = ptlf_simd_pair(wo[i], wo[i + 1], 1);
    }
    v->k512 = _mm_set1_epi32((int32_t)((uint32_t)s->k + 512u));
}

/* rshr(Y c, 14) clamped to [0, 255] for 16 pixels: Y as (yl4, yh) words
 * of pixels 0-7 and 8-15, c the 16 chroma bytes at ch. */
static __m128i ptlf_simd_shade(const __m128i yl4[2], const __m128i yh[2],
                               const uint8_t *ch)
{
    const __m128i z = _mm_setzero_si128();
    __m128i c = _mm_loadu_si128((const __m128i *)(const void *)ch), v[2];
    int h;
    for (h = 0; h < 2; h++) {
        __m128i cw = h ? _mm_unpackhi_epi8(c, z) : _mm_unpacklo_epi8(c, z);
        /* floor(yl c / 2^13) = (4 yl) (2 c) >> 16; + 1, >> 1 by pavgw */
        __m128i f = _mm_mulhi_epu16(yl4[h], _mm_add_epi16(cw, cw));
        v[h] = _mm_add_epi16(_mm_mullo_epi16(yh[h], cw), _mm_avg_epu16(f, z));
    }
    return _mm_packus_epi16(v[0], v[1]);
}

#endif /* !PTLF_SIMD_IMAGE */

/* 4 pixels (R, G, B, 0) as int32 lanes to two 6-byte halves: pixels 0-1
 * in bytes 0-5, pixels 2-3 in bytes 8-13. */
static __inline__ __m128i ptlf_simd_pack3(__m128i x)
{
    const __m128i m0 = _mm_set_epi32(0, 0x00ffffff, 0, 0x00ffffff),
                  m1 = _mm_set_epi32(0x0000ffff, (int32_t)0xff000000u,
                                     0x0000ffff, (int32_t)0xff000000u);
    return _mm_or_si128(_mm_and_si128(x, m0),
                        _mm_and_si128(_mm_srli_epi64(x, 8), m1));
}

#ifndef PTLF_SIMD_IMAGE
/* 16 bytes of two planes as (a, b) int16 pairs: pixels 0-3, 4-7, 8-11,
 * 12-15. */
static void ptlf_simd_load2(const uint8_t *pa, const uint8_t *pb, __m128i x[4])
{
    const __m128i z = _mm_setzero_si128();
    __m128i a = _mm_loadu_si128((const __m128i *)(const void *)pa),
            b = _mm_loadu_si128((const __m128i *)(const void *)pb);
    __m128i l = _mm_unpacklo_epi8(a, b), h = _mm_unpackhi_epi8(a, b);
    x[0] = _mm_unpacklo_epi8(l, z);
    x[1] = _mm_unpackhi_epi8(l, z);
    x[2] = _mm_unpacklo_epi8(h, z);
    x[3] = _mm_unpackhi_epi8(h, z);
}
#endif

/* 16 pixels' R, G, B bytes to d as RGB888 or RGB565; last: write no byte
 * past the 16 pixels (else RGB888 writes 2 more, which the next group
 * overwrites). */
static __inline__ __attribute__((always_inline)) void
ptlf_simd_store16(const __m128i rgb[3], uint8_t *d, int rgb565,
                              int last)
{
    const __m128i z = _mm_setzero_si128();
    int h;
    if (rgb565) {
        for (h = 0; h < 2; h++) {
            __m128i r = h ? _mm_unpackhi_epi8(z, rgb[0])
                          : _mm_unpacklo_epi8(z, rgb[0]),
                    g = h ? _mm_unpackhi_epi8(rgb[1], z)
                          : _mm_unpacklo_epi8(rgb[1], z),
                    b = h ? _mm_unpackhi_epi8(rgb[2], z)
                          : _mm_unpacklo_epi8(rgb[2], z);
            __m128i px = _mm_or_si128(
                _mm_and_si128(r, _mm_set1_epi16((int16_t)0xf800)),
                _mm_or_si128(
                    _mm_and_si128(_mm_slli_epi16(g, 3),
                                  _mm_set1_epi16(0x07e0)),
                    _mm_srli_epi16(b, 3)));
            _mm_storeu_si128((__m128i *)(void *)(d + 16 * h), px);
        }
    } else {
        __m128i rg[2], b0[2], x;
        rg[0] = _mm_unpacklo_epi8(rgb[0], rgb[1]);
        rg[1] = _mm_unpackhi_epi8(rgb[0], rgb[1]);
        b0[0] = _mm_unpacklo_epi8(rgb[2], z);
        b0[1] = _mm_unpackhi_epi8(rgb[2], z);
        for (h = 0; h < 4; h++) {
            x = ptlf_simd_pack3(h & 1 ? _mm_unpackhi_epi16(rg[h / 2], b0[h / 2])
                                      : _mm_unpacklo_epi16(rg[h / 2], b0[h / 2]));
            /* 8-byte stores 6 bytes apart, each next one overwriting
             * the 2 extra; the group's last 6 bytes as 4 + 2 bytes */
            _mm_storel_epi64((__m128i *)(void *)(d + 12 * h), x);
            if (h < 3 || !last)
                _mm_storel_epi64((__m128i *)(void *)(d + 12 * h + 6),
                                 _mm_unpackhi_epi64(x, x));
            else {
                uint32_t t = (uint32_t)_mm_cvtsi128_si32(_mm_srli_si128(x, 8));
                uint16_t u = (uint16_t)_mm_extract_epi16(x, 6);
                memcpy(d + 42, &t, 4);
                memcpy(d + 46, &u, 2);
            }
        }
    }
}

#ifndef PTLF_SIMD_IMAGE
/* acc = L + 512 of the 16 pixels at at, pixels 0-3, 4-7, 8-11, 12-15. */
static __inline__ __attribute__((always_inline)) void
ptlf_simd_dot16(const ptlf_simd_w *v, size_t at, __m128i lo[4])
{
    const __m128i z = _mm_setzero_si128();
    __m128i hi[4];
    int i, h;
    for (h = 0; h < 4; h++) {
        lo[h] = v->k512;
        hi[h] = z;
    }
    for (i = 0; i < v->nhl; i++) {
        __m128i x[4];
        ptlf_simd_load2(v->hl[i].a + at, v->hl[i].b + at, x);
        for (h = 0; h < 4; h++) {
            lo[h] = _mm_add_epi32(lo[h], _mm_madd_epi16(x[h], v->hl[i].wlo));
            hi[h] = _mm_add_epi32(hi[h], _mm_madd_epi16(x[h], v->hl[i].whi));
        }
    }
    for (i = 0; i < v->nlo; i++) {
        __m128i x[4];
        ptlf_simd_load2(v->lo[i].a + at, v->lo[i].b + at, x);
        for (h = 0; h < 4; h++)
            lo[h] = _mm_add_epi32(lo[h], _mm_madd_epi16(x[h], v->lo[i].wlo));
    }
    for (h = 0; h < 4; h++) /* acc = L + 512 */
        lo[h] = _mm_add_epi32(lo[h], _mm_slli_epi32(hi[h], 16));
}

/* n pixels (a multiple of PTLF_SIMD_N) of one row from q on, to o in fmt
 * (RGB888 or RGB565). */
static void ptlf_simd_row(const ptlf_simd_w *v, const uint8_t *chroma,
                          size_t plane, size_t q, uint32_t n, int rgb565,
                          uint8_t *o)
{
    const __m128i m4 = _mm_set1_epi16((int16_t)0xfffc);
    uint32_t j;
    int h, c;
    for (j = 0; j < n; j += PTLF_SIMD_N) {
        __m128i lo[4], yl4[2], yh[2], rgb[3];
        size_t at = q + j;
        ptlf_simd_dot16(v, at, lo);
        for (h = 0; h < 2; h++) {
            yh[h] = _mm_packs_epi32(_mm_srai_epi32(lo[2 * h], 24),
                                    _mm_srai_epi32(lo[2 * h + 1], 24));
            yl4[h] = _mm_and_si128(
                _mm_packs_epi32(
                    _mm_srai_epi32(_mm_slli_epi32(lo[2 * h], 8), 16),
                    _mm_srai_epi32(_mm_slli_epi32(lo[2 * h + 1], 8), 16)),
                m4);
        }
        for (c = 0; c < 3; c++)
            rgb[c] = ptlf_simd_shade(yl4, yh, chroma + (size_t)c * plane + at);
        ptlf_simd_store16(rgb, o + (rgb565 ? 2u : 3u) * (size_t)j, rgb565,
                          j + PTLF_SIMD_N >= n);
    }
}

#if PTLF_MODEL
/* §15.5 (profile 3, s->model 1; the planes paired by ptlf_simd_prepare)
 * for columns j0 .. n - 1 (multiples of 16) of row `row`, q and o at its
 * column 0:
 *  - Y = min(max(0, acc >> 10), 2^17) of dot16's acc = L + 512;
 *  - the horizon in int16 lanes: U = 2 cu - 255 (odd, |U| <= 255), |U| =
 *    max(U, -U), sgn(U) x = (x ^ m) - m with m = U >> 15, the select by
 *    nz's sign; h = (nx, ny) . (lx, ly) + (nz, 0) . (lz, 0) by pmaddwd
 *    (|h| < 2^24); Y = 0 where h <= 0;
 *  - V = sum of omega_e over the set bits (<= 16384: int16 lanes), each
 *    bit of a row's 2 bytes as a word mask (and, cmpeq with 1, 2, .. 128);
 *    Y' = (Y V + 8192) >> 14 in 64-bit lanes (pmuludq; Y V <= 2^31);
 *  - then shade's rshr(Y' c, 14) with Y' = yh 2^14 + yl, yh <= 8. */
static void ptlf_simd_model_row(const ptlf_simd_w *v,
                                const ptlf_relight_setup *s,
                                const ptlf_planes *p, size_t plane, size_t q,
                                uint32_t row, uint32_t n, uint32_t j0,
                                int rgb565, uint8_t *o)
{
    const __m128i z = _mm_setzero_si128(), top = _mm_set1_epi32(1 << 17),
                  c255 = _mm_set1_epi16(255),
                  lxy = _mm_set1_epi32((int32_t)((uint32_t)(uint16_t)s->lx_q14 |
                                                 (uint32_t)(uint16_t)s->ly_q14 << 16)),
                  nlz0 = _mm_set1_epi32((int32_t)(uint16_t)(-s->lz_q14)), /* |lz| <= 2^14 */
                  bitm = _mm_setr_epi16(1, 2, 4, 8, 16, 32, 64, 128),
                  r13 = _mm_set1_epi64x(8192);
    const uint8_t *bits[3] = {NULL, NULL, NULL};
    uint32_t j;
    int h, c, e, vis = s->visibility && !s->vis_all;
    if (vis) {
        size_t r = ((size_t)p->width + 7) / 8, b = r * p->height;
        for (e = 0; e < 3; e++)
            bits[e] = p->visibility + (size_t)s->dir[e] * b + row * r;
    }
    for (j = j0; j < n; j += PTLF_SIMD_N) {
        __m128i y[4], yl4[2], yh[2], rgb[3];
        size_t at = q + j;
        ptlf_simd_dot16(v, at, y);
        for (h = 0; h < 4; h++) {
            __m128i t = _mm_srai_epi32(y[h], 10), m;
            t = _mm_andnot_si128(_mm_srai_epi32(t, 31), t);
            m = _mm_cmpgt_epi32(t, top);
            y[h] = _mm_or_si128(_mm_andnot_si128(m, t), _mm_and_si128(m, top));
        }
        if (s->horizon) {
            __m128i cu = _mm_loadu_si128((const __m128i *)(const void *)(p->horizon + at)),
                    cv = _mm_loadu_si128((const __m128i *)(const void *)(p->horizon + plane + at));
            for (h = 0; h < 2; h++) {
                __m128i U = h ? _mm_unpackhi_epi8(cu, z) : _mm_unpacklo_epi8(cu, z),
                        V = h ? _mm_unpackhi_epi8(cv, z) : _mm_unpacklo_epi8(cv, z);
                __m128i au, av, tu, tv, nz, su, sv, nx, ny;
                U = _mm_sub_epi16(_mm_add_epi16(U, U), c255);
                V = _mm_sub_epi16(_mm_add_epi16(V, V), c255);
                au = _mm_max_epi16(U, _mm_sub_epi16(z, U));
                av = _mm_max_epi16(V, _mm_sub_epi16(z, V));
                tu = _mm_sub_epi16(c255, au);
                tv = _mm_sub_epi16(c255, av);
                nz = _mm_sub_epi16(tu, av);
                su = _mm_srai_epi16(U, 15);
                sv = _mm_srai_epi16(V, 15);
                /* |nx| = min(|U|, 255 - |V'|): |U| where nz >= 0, else
                 * 255 - |V'|; the sign U's (x ^ m) - m; ny alike */
                nx = _mm_sub_epi16(_mm_xor_si128(_mm_min_epi16(au, tv), su), su);
                ny = _mm_sub_epi16(_mm_xor_si128(_mm_min_epi16(av, tu), sv), sv);
                for (c = 0; c < 2; c++) { /* h > 0: nx lx + ny ly > nz (-lz) */
                    __m128i xy = c ? _mm_unpackhi_epi16(nx, ny) : _mm_unpacklo_epi16(nx, ny),
                            zz = c ? _mm_unpackhi_epi16(nz, z) : _mm_unpacklo_epi16(nz, z);
                    y[2 * h + c] = _mm_and_si128(
                        y[2 * h + c], _mm_cmpgt_epi32(_mm_madd_epi16(xy, lxy),
                                                      _mm_madd_epi16(zz, nlz0)));
                }
            }
        }
        if (vis) {
            __m128i V16[2] = {z, z};
            for (e = 0; e < 3; e++) {
                const uint8_t *b = bits[e] + j / 8;
                __m128i w = _mm_set1_epi16((int16_t)s->omega[e]);
                for (h = 0; h < 2; h++) {
                    __m128i t = _mm_and_si128(_mm_set1_epi16((int16_t)b[h]), bitm);
                    V16[h] = _mm_add_epi16(V16[h], _mm_and_si128(_mm_cmpeq_epi16(t, bitm), w));
                }
            }
            for (h = 0; h < 4; h++) {
                __m128i V = h & 1 ? _mm_unpackhi_epi16(V16[h / 2], z)
                                  : _mm_unpacklo_epi16(V16[h / 2], z);
                __m128i ev = _mm_mul_epu32(y[h], V),
                        od = _mm_mul_epu32(_mm_srli_epi64(y[h], 32), _mm_srli_epi64(V, 32));
                ev = _mm_srli_epi64(_mm_add_epi64(ev, r13), 14);
                od = _mm_srli_epi64(_mm_add_epi64(od, r13), 14);
                y[h] = _mm_or_si128(ev, _mm_slli_epi64(od, 32));
            }
        }
        for (h = 0; h < 2; h++) { /* Y' = yh 2^14 + yl: yh and 4 yl as words */
            yh[h] = _mm_packs_epi32(_mm_srli_epi32(y[2 * h], 14),
                                    _mm_srli_epi32(y[2 * h + 1], 14));
            yl4[h] = _mm_packs_epi32(_mm_srai_epi32(_mm_slli_epi32(y[2 * h], 18), 16),
                                     _mm_srai_epi32(_mm_slli_epi32(y[2 * h + 1], 18), 16));
        }
        for (c = 0; c < 3; c++)
            rgb[c] = ptlf_simd_shade(yl4, yh, p->chroma + (size_t)c * plane + at);
        ptlf_simd_store16(rgb, o + (rgb565 ? 2u : 3u) * (size_t)j, rgb565,
                          j + PTLF_SIMD_N >= n);
    }
}
#endif
#endif /* !PTLF_SIMD_IMAGE */
#endif

#if PTLF_SIMD_AVX2
/* The CPU and the OS (XSAVE of the YMM state) have AVX2. */
static int ptlf_simd_has_avx2(void)
{
#ifdef __AVX2__
    return 1;
#else
    unsigned a, b, c, d, lo, hi;
    if (!__get_cpuid(1, &a, &b, &c, &d) || !(c & bit_OSXSAVE) || !(c & bit_AVX))
        return 0;
    __asm__("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    (void)hi;
    if ((lo & 6u) != 6u || __get_cpuid_max(0, NULL) < 7)
        return 0;
    __cpuid_count(7, 0, a, b, c, d);
    return (b & bit_AVX2) != 0;
#endif
}

/* ptlf_simd_store32_avx2's byte shuffles: out[k] (bytes 16 k .. 16 k + 15
 * of 16 pixels' RGB888) = OR over c of pshufb(channel c, m[k][c]), both
 * 128-bit lanes alike (-1: a zero byte). */
static const int8_t ptlf_simd_rgb3[3][3][32] = {
    {{0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1, -1, 5, 0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1, -1, 5},
     {-1, 0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1, -1, -1, 0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1, -1},
     {-1, -1, 0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1, -1, -1, 0, -1, -1, 1, -1, -1, 2, -1, -1, 3, -1, -1, 4, -1}},
    {{-1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1, 10, -1, -1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1, 10, -1},
     {5, -1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1, 10, 5, -1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1, 10},
     {-1, 5, -1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1, -1, 5, -1, -1, 6, -1, -1, 7, -1, -1, 8, -1, -1, 9, -1, -1}},
    {{-1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15, -1, -1, -1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15, -1, -1},
     {-1, -1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15, -1, -1, -1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15, -1},
     {10, -1, -1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15, 10, -1, -1, 11, -1, -1, 12, -1, -1, 13, -1, -1, 14, -1, -1, 15}}};

/* 32 pixels' R, G, B bytes (pixels 0-15 in the low lane, 16-31 in the
 * high one) to d as RGB888 (9 byte shuffles, 6 16-byte stores: no byte
 * past the 32 pixels) or RGB565 (ptlf_simd_store16 twice; last as
 * there). */
static __inline__ __attribute__((always_inline, target("avx2"))) void
ptlf_simd_store32_avx2(const __m256i rgb[3], uint8_t *d, int rgb565, int last)
{
    int h, k;
    if (rgb565) {
        for (h = 0; h < 2; h++) {
            __m128i r3[3];
            for (k = 0; k < 3; k++)
                r3[k] = h ? _mm256_extracti128_si256(rgb[k], 1)
                          : _mm256_castsi256_si128(rgb[k]);
            ptlf_simd_store16(r3, d + 32 * h, 1, h == 1 && last);
        }
        return;
    }
    for (k = 0; k < 3; k++) {
        __m256i x = _mm256_setzero_si256();
        for (h = 0; h < 3; h++)
            x = _mm256_or_si256(x, _mm256_shuffle_epi8(rgb[h], _mm256_loadu_si256(
                                       (const __m256i *)(const void *)ptlf_simd_rgb3[k][h])));
        _mm_storeu_si128((__m128i *)(void *)(d + 16 * k), _mm256_castsi256_si128(x));
        _mm_storeu_si128((__m128i *)(void *)(d + 48 + 16 * k), _mm256_extracti128_si256(x, 1));
    }
}

#ifndef PTLF_SIMD_IMAGE
/* ptlf_simd_load2 for 32 bytes of two planes, per 128-bit lane. */
static __inline__ __attribute__((always_inline, target("avx2"))) void
ptlf_simd_load2_avx2(const uint8_t *pa, const uint8_t *pb, __m256i x[4])
{
    const __m256i z = _mm256_setzero_si256();
    __m256i a = _mm256_loadu_si256((const __m256i *)(const void *)pa),
            b = _mm256_loadu_si256((const __m256i *)(const void *)pb);
    __m256i l = _mm256_unpacklo_epi8(a, b), u = _mm256_unpackhi_epi8(a, b);
    x[0] = _mm256_unpacklo_epi8(l, z);
    x[1] = _mm256_unpackhi_epi8(l, z);
    x[2] = _mm256_unpacklo_epi8(u, z);
    x[3] = _mm256_unpackhi_epi8(u, z);
}

/* ptlf_simd_dot16 for 32 pixels in the two 128-bit lanes (the unpacks
 * are per lane: pixels 0-3 and 16-19 in lo[0], and so on): acc = L + 512
 * for both AVX2 kernels. */
static __inline__ __attribute__((always_inline, target("avx2"))) void
ptlf_simd_dot32(const ptlf_simd_w *v, size_t at, __m256i lo[4])
{
    const __m256i z = _mm256_setzero_si256(),
                  k = _mm256_broadcastsi128_si256(v->k512);
    __m256i hi[4];
    int i, h;
    for (h = 0; h < 4; h++) {
        lo[h] = k;
        hi[h] = z;
    }
    for (i = 0; i < v->nhl; i++) { /* pairs with a wh other than 0 */
        const ptlf_simd_pl2 *e = &v->hl[i];
        __m256i x[4], wl = _mm256_broadcastsi128_si256(e->wlo),
                      wh = _mm256_broadcastsi128_si256(e->whi);
        ptlf_simd_load2_avx2(e->a + at, e->b + at, x);
        for (h = 0; h < 4; h++) {
            lo[h] = _mm256_add_epi32(lo[h], _mm256_madd_epi16(x[h], wl));
            hi[h] = _mm256_add_epi32(hi[h], _mm256_madd_epi16(x[h], wh));
        }
    }
    for (i = 0; i < v->nlo; i++) {
        const ptlf_simd_pl2 *e = &v->lo[i];
        __m256i x[4], wl = _mm256_broadcastsi128_si256(e->wlo);
        ptlf_simd_load2_avx2(e->a + at, e->b + at, x);
        for (h = 0; h < 4; h++)
            lo[h] = _mm256_add_epi32(lo[h], _mm256_madd_epi16(x[h], wl));
    }
    for (h = 0; h < 4; h++)
        lo[h] = _mm256_add_epi32(lo[h], _mm256_slli_epi32(hi[h], 16));
}

/* ptlf_simd_row for n a multiple of 32, 32 pixels a step in the two
 * 128-bit lanes (the unpacks and packs are per lane: they compose to the
 * pixels' order again), stored 16 at a time. */
__attribute__((target("avx2"))) static void
ptlf_simd_row_avx2(const ptlf_simd_w *v, const uint8_t *chroma, size_t plane,
                   size_t q, uint32_t n, int rgb565, uint8_t *o)
{
    const __m256i z = _mm256_setzero_si256(),
                  m4 = _mm256_set1_epi16((int16_t)0xfffc);
    uint32_t j;
    int h, c;
    for (j = 0; j < n; j += 32) {
        __m256i lo[4], yl4[2], yh[2], rgb[3];
        size_t at = q + j;
        ptlf_simd_dot32(v, at, lo);
        for (h = 0; h < 2; h++) {
            yh[h] = _mm256_packs_epi32(_mm256_srai_epi32(lo[2 * h], 24),
                                       _mm256_srai_epi32(lo[2 * h + 1], 24));
            yl4[h] = _mm256_and_si256(
                _mm256_packs_epi32(
                    _mm256_srai_epi32(_mm256_slli_epi32(lo[2 * h], 8), 16),
                    _mm256_srai_epi32(_mm256_slli_epi32(lo[2 * h + 1], 8), 16)),
                m4);
        }
        for (c = 0; c < 3; c++) {
            __m256i ch = _mm256_loadu_si256(
                (const __m256i *)(const void *)(chroma + (size_t)c * plane + at));
            __m256i t[2];
            for (h = 0; h < 2; h++) {
                __m256i cw = h ? _mm256_unpackhi_epi8(ch, z) : _mm256_unpacklo_epi8(ch, z);
                __m256i f = _mm256_mulhi_epu16(yl4[h], _mm256_add_epi16(cw, cw));
                t[h] = _mm256_add_epi16(_mm256_mullo_epi16(yh[h], cw),
                                        _mm256_avg_epu16(f, z));
            }
            rgb[c] = _mm256_packus_epi16(t[0], t[1]);
        }
        ptlf_simd_store32_avx2(rgb, o + (rgb565 ? 2u : 3u) * (size_t)j, rgb565,
                               j + 32 >= n);
    }
}

#if PTLF_MODEL
/* ptlf_simd_model_row for n a multiple of 32, 32 pixels a step in the two
 * 128-bit lanes as ptlf_simd_row_avx2: every vector of a step holds the
 * pixels of dot's order (pixels 0-3 and 16-19, ...; as words 0-7 and
 * 16-23, then 8-15 and 24-31), the visibility masks too (lane 0 from the
 * step's bytes 0 and 1, lane 1 from bytes 2 and 3). */
__attribute__((target("avx2"))) static void
ptlf_simd_model_row_avx2(const ptlf_simd_w *v, const ptlf_relight_setup *s,
                         const ptlf_planes *p, size_t plane, size_t q,
                         uint32_t row, uint32_t n, int rgb565, uint8_t *o)
{
    const __m256i z = _mm256_setzero_si256(), top = _mm256_set1_epi32(1 << 17),
                  c255 = _mm256_set1_epi16(255),
                  lxy = _mm256_set1_epi32((int32_t)((uint32_t)(uint16_t)s->lx_q14 |
                                                    (uint32_t)(uint16_t)s->ly_q14 << 16)),
                  nlz0 = _mm256_set1_epi32((int32_t)(uint16_t)(-s->lz_q14)), /* |lz| <= 2^14 */
                  bitm = _mm256_setr_epi16(1, 2, 4, 8, 16, 32, 64, 128, 1, 2, 4, 8,
                                           16, 32, 64, 128),
                  r13 = _mm256_set1_epi32(8192);
    /* V16[h]'s words from byte h of the step's 4 (low lane) and h + 2 */
    const __m256i bsel[2] = {
        _mm256_setr_epi8(0, -1, 0, -1, 0, -1, 0, -1, 0, -1, 0, -1, 0, -1, 0, -1,
                         2, -1, 2, -1, 2, -1, 2, -1, 2, -1, 2, -1, 2, -1, 2, -1),
        _mm256_setr_epi8(1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1,
                         3, -1, 3, -1, 3, -1, 3, -1, 3, -1, 3, -1, 3, -1, 3, -1)};
    const __m256i w[3] = {_mm256_set1_epi16((int16_t)s->omega[0]),
                          _mm256_set1_epi16((int16_t)s->omega[1]),
                          _mm256_set1_epi16((int16_t)s->omega[2])};
    const uint8_t *bits[3] = {NULL, NULL, NULL};
    uint32_t j;
    int h, c, e, vis = s->visibility && !s->vis_all;
    if (vis) {
        size_t r = ((size_t)p->width + 7) / 8, b = r * p->height;
        for (e = 0; e < 3; e++)
            bits[e] = p->visibility + (size_t)s->dir[e] * b + row * r;
    }
    for (j = 0; j < n; j += 32) {
        __m256i y[4], yl4[2], yh[2], rgb[3];
        size_t at = q + j;
        ptlf_simd_dot32(v, at, y);
        for (h = 0; h < 4; h++) { /* Y = min(max(0, (L + 512) >> 10), 2^17) */
            __m256i t = _mm256_srai_epi32(y[h], 10);
            y[h] = _mm256_min_epi32(_mm256_max_epi32(t, z), top);
        }
        if (s->horizon) {
            __m256i cu = _mm256_loadu_si256((const __m256i *)(const void *)(p->horizon + at)),
                    cv = _mm256_loadu_si256((const __m256i *)(const void *)(p->horizon + plane + at));
            for (h = 0; h < 2; h++) {
                __m256i U = h ? _mm256_unpackhi_epi8(cu, z) : _mm256_unpacklo_epi8(cu, z),
                        V = h ? _mm256_unpackhi_epi8(cv, z) : _mm256_unpacklo_epi8(cv, z);
                __m256i au, av, tu, tv, nz, nx, ny;
                U = _mm256_sub_epi16(_mm256_add_epi16(U, U), c255);
                V = _mm256_sub_epi16(_mm256_add_epi16(V, V), c255);
                au = _mm256_abs_epi16(U);
                av = _mm256_abs_epi16(V);
                tu = _mm256_sub_epi16(c255, au);
                tv = _mm256_sub_epi16(c255, av);
                nz = _mm256_sub_epi16(tu, av);
                /* |nx| = |U| where nz >= 0 (|U| <= 255 - |V'|), else 255 -
                 * |V'| (< |U|): min(|U|, 255 - |V'|) either way, its sign
                 * U's by psignw (U is never 0); ny alike */
                nx = _mm256_sign_epi16(_mm256_min_epi16(au, tv), U);
                ny = _mm256_sign_epi16(_mm256_min_epi16(av, tu), V);
                for (c = 0; c < 2; c++) { /* h > 0: nx lx + ny ly > nz (-lz) */
                    __m256i xy = c ? _mm256_unpackhi_epi16(nx, ny) : _mm256_unpacklo_epi16(nx, ny),
                            zz = c ? _mm256_unpackhi_epi16(nz, z) : _mm256_unpacklo_epi16(nz, z);
                    y[2 * h + c] = _mm256_and_si256(
                        y[2 * h + c], _mm256_cmpgt_epi32(_mm256_madd_epi16(xy, lxy),
                                                         _mm256_madd_epi16(zz, nlz0)));
                }
            }
        }
        if (vis) {
            __m256i V16[2] = {z, z};
            for (e = 0; e < 3; e++) {
                uint32_t b4; /* the step's 4 bytes of direction e */
                __m256i b;
                memcpy(&b4, bits[e] + j / 8, 4);
                b = _mm256_set1_epi32((int32_t)b4);
                for (h = 0; h < 2; h++) {
                    __m256i t = _mm256_and_si256(_mm256_shuffle_epi8(b, bsel[h]), bitm);
                    V16[h] = _mm256_add_epi16(V16[h], _mm256_and_si256(_mm256_cmpeq_epi16(t, bitm), w[e]));
                }
            }
            for (h = 0; h < 4; h++) { /* Y V <= 2^31: vpmulld, + 2^13 < 2^32 */
                __m256i V = h & 1 ? _mm256_unpackhi_epi16(V16[h / 2], z)
                                  : _mm256_unpacklo_epi16(V16[h / 2], z);
                y[h] = _mm256_srli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(y[h], V), r13), 14);
            }
        }
        for (h = 0; h < 2; h++) {
            yh[h] = _mm256_packs_epi32(_mm256_srli_epi32(y[2 * h], 14),
                                       _mm256_srli_epi32(y[2 * h + 1], 14));
            yl4[h] = _mm256_packs_epi32(
                _mm256_srai_epi32(_mm256_slli_epi32(y[2 * h], 18), 16),
                _mm256_srai_epi32(_mm256_slli_epi32(y[2 * h + 1], 18), 16));
        }
        for (c = 0; c < 3; c++) {
            __m256i ch = _mm256_loadu_si256(
                (const __m256i *)(const void *)(p->chroma + (size_t)c * plane + at));
            __m256i t[2];
            for (h = 0; h < 2; h++) {
                __m256i cw = h ? _mm256_unpackhi_epi8(ch, z) : _mm256_unpacklo_epi8(ch, z);
                __m256i f = _mm256_mulhi_epu16(yl4[h], _mm256_add_epi16(cw, cw));
                t[h] = _mm256_add_epi16(_mm256_mullo_epi16(yh[h], cw),
                                        _mm256_avg_epu16(f, z));
            }
            rgb[c] = _mm256_packus_epi16(t[0], t[1]);
        }
        ptlf_simd_store32_avx2(rgb, o + (rgb565 ? 2u : 3u) * (size_t)j, rgb565,
                               j + 32 >= n);
    }
}
#endif
#endif /* !PTLF_SIMD_IMAGE */
#endif

#if PTLF_SIMD_NEON
/* NEON: the same split weights, one plane at a time (vmlal_s16 for the
 * low halves, the high halves' low 16 bits by vmla_s16, shifted in by
 * vshll); then Y = max(0, acc >> 10) and rshr(Y c, 14) in 32 bits
 * (vrshr: + 2^13, >> 14), narrowed with saturation (min 255); RGB888 by
 * vst3. */
#define PTLF_SIMD_N 16

/* One plane's 16 codes (x0: pixels 0-7, x1: 8-15, as int16) into a dot
 * product's four 32-bit accumulators, times wl; fold16 adds the high
 * halves' 16-bit sums, shifted by 16 (profile 4's rows in simd_image.h
 * too). */
static __inline__ __attribute__((always_inline)) void
ptlf_simd_mla16(int32x4_t acc[4], int16x8_t x0, int16x8_t x1, int16_t wl)
{
    acc[0] = vmlal_n_s16(acc[0], vget_low_s16(x0), wl);
    acc[1] = vmlal_n_s16(acc[1], vget_high_s16(x0), wl);
    acc[2] = vmlal_n_s16(acc[2], vget_low_s16(x1), wl);
    acc[3] = vmlal_n_s16(acc[3], vget_high_s16(x1), wl);
}

static __inline__ __attribute__((always_inline)) void
ptlf_simd_fold16(int32x4_t acc[4], int16x8_t hi0, int16x8_t hi1)
{
    acc[0] = vaddq_s32(acc[0], vshll_n_s16(vget_low_s16(hi0), 16));
    acc[1] = vaddq_s32(acc[1], vshll_n_s16(vget_high_s16(hi0), 16));
    acc[2] = vaddq_s32(acc[2], vshll_n_s16(vget_low_s16(hi1), 16));
    acc[3] = vaddq_s32(acc[3], vshll_n_s16(vget_high_s16(hi1), 16));
}

#ifndef PTLF_SIMD_IMAGE
typedef struct {
    const uint8_t *a;
    int16_t wl, wh;
} ptlf_simd_pl1;

typedef struct {
    ptlf_simd_pl1 hl[12], lo[12]; /* wh other than 0; wh = 0 */
    int nhl, nlo;
    int32_t k512; /* k + 512 */
} ptlf_simd_w;

/* Plane a with weight w, split, into v's lists. */
static void ptlf_simd_add1(ptlf_simd_w *v, const uint8_t *a, int32_t w)
{
    uint32_t u = (uint32_t)w;
    uint32_t sl = ((u & 0xffffu) ^ 0x8000u) - 0x8000u, sh = (u - sl) >> 16;
    ptlf_simd_pl1 *d = sh & 0xffffu ? &v->hl[v->nhl++] : &v->lo[v->nlo++];
    d->a = a;
    /* the low 16 bits of each as int16 */
    d->wl = (int16_t)((int32_t)(sl & 0xffffu) - (int32_t)((sl & 0x8000u) << 1));
    d->wh = (int16_t)((int32_t)(sh & 0xffffu) - (int32_t)((sh & 0x8000u) << 1));
}

static void ptlf_simd_prepare(const ptlf_relight_setup *s,
                              const ptlf_planes *p, size_t plane,
                              ptlf_simd_w *v)
{
    int k, h;
    v->nhl = v->nlo = 0;
#if PTLF_MODEL
    if (s->model) /* §15.5's nine planes */
        for (k = 0; k < PTLF_MODEL_K_MAX; k++)
            ptlf_simd_add1(v, p->lum_model + (size_t)k * plane, s->w[k]);
    else
#endif
    for (h = 0; h < 2; h++) {
        const uint8_t *base = h ? p->lum_back : p->lum_front;
        const int32_t *w = h ? s->wb : s->wf;
        if (!(h ? s->use_back : s->use_front))
            continue;
        for (k = 0; k < 6; k++)
            ptlf_simd_add1(v, base + (size_t)k * plane, w[k]);
    }
    v->k512 = (int32_t)((uint32_t)s->k + 512u);
}

/* rshr(Y c, 14), min 255, for 16 pixels. */
static uint8x16_t ptlf_simd_shade(const uint32x4_t y[4], const uint8_t *ch)
{
    uint8x16_t c = vld1q_u8(ch);
    uint16x8_t c0 = vmovl_u8(vget_low_u8(c)), c1 = vmovl_u8(vget_high_u8(c));
    uint32x4_t t0 = vrshrq_n_u32(vmulq_u32(y[0], vmovl_u16(vget_low_u16(c0))), 14),
               t1 = vrshrq_n_u32(vmulq_u32(y[1], vmovl_u16(vget_high_u16(c0))), 14),
               t2 = vrshrq_n_u32(vmulq_u32(y[2], vmovl_u16(vget_low_u16(c1))), 14),
               t3 = vrshrq_n_u32(vmulq_u32(y[3], vmovl_u16(vget_high_u16(c1))), 14);
    return vcombine_u8(vqmovn_u16(vcombine_u16(vqmovn_u32(t0), vqmovn_u32(t1))),
                       vqmovn_u16(vcombine_u16(vqmovn_u32(t2), vqmovn_u32(t3))));
}

/* acc = L + 512 of the 16 pixels at at. */
static __inline__ __attribute__((always_inline)) void
ptlf_simd_dot16(const ptlf_simd_w *v, size_t at, int32x4_t acc[4])
{
    int16x8_t hi0 = vdupq_n_s16(0), hi1 = vdupq_n_s16(0);
    int i, h;
    for (h = 0; h < 4; h++)
        acc[h] = vdupq_n_s32(v->k512);
    for (i = 0; i < v->nhl; i++) {
        uint8x16_t b = vld1q_u8(v->hl[i].a + at);
        int16x8_t x0 = vreinterpretq_s16_u16(vmovl_u8(vget_low_u8(b))),
                  x1 = vreinterpretq_s16_u16(vmovl_u8(vget_high_u8(b)));
        ptlf_simd_mla16(acc, x0, x1, v->hl[i].wl);
        hi0 = vmlaq_n_s16(hi0, x0, v->hl[i].wh);
        hi1 = vmlaq_n_s16(hi1, x1, v->hl[i].wh);
    }
    for (i = 0; i < v->nlo; i++) {
        uint8x16_t b = vld1q_u8(v->lo[i].a + at);
        int16x8_t x0 = vreinterpretq_s16_u16(vmovl_u8(vget_low_u8(b))),
                  x1 = vreinterpretq_s16_u16(vmovl_u8(vget_high_u8(b)));
        ptlf_simd_mla16(acc, x0, x1, v->lo[i].wl);
    }
    ptlf_simd_fold16(acc, hi0, hi1);
}

/* 16 pixels' R, G, B to o as RGB565 or RGB888. */
static __inline__ __attribute__((always_inline)) void
ptlf_simd_store16(uint8x16x3_t rgb, uint8_t *o, int rgb565)
{
    int h;
    if (rgb565) {
        uint16_t *d = (uint16_t *)(void *)o;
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
        vst3q_u8(o, rgb);
}

static void ptlf_simd_row(const ptlf_simd_w *v, const uint8_t *chroma,
                          size_t plane, size_t q, uint32_t n, int rgb565,
                          uint8_t *o)
{
    uint32_t j;
    int h;
    for (j = 0; j < n; j += PTLF_SIMD_N) {
        int32x4_t acc[4];
        uint32x4_t y[4];
        uint8x16x3_t rgb;
        size_t at = q + j;
        ptlf_simd_dot16(v, at, acc);
        for (h = 0; h < 4; h++) /* acc = L + 512: Y = max(0, acc >> 10) */
            y[h] = vreinterpretq_u32_s32(
                vmaxq_s32(vshrq_n_s32(acc[h], 10), vdupq_n_s32(0)));
        rgb.val[0] = ptlf_simd_shade(y, chroma + at);
        rgb.val[1] = ptlf_simd_shade(y, chroma + plane + at);
        rgb.val[2] = ptlf_simd_shade(y, chroma + 2 * plane + at);
        ptlf_simd_store16(rgb, o + (rgb565 ? 2u : 3u) * (size_t)j, rgb565);
    }
}

#if PTLF_MODEL
/* §15.5 as the SSE2 ptlf_simd_model_row: Y clamped; the horizon in int16
 * lanes (vabs), h by vmull/vmlal_s16 (|h| < 2^24); V in int16 lanes from
 * vtst of each bit; Y' = rshr(Y V, 14) by vmul (Y V <= 2^31) and vrshr;
 * then shade's rshr(Y' c, 14). */
static void ptlf_simd_model_row(const ptlf_simd_w *v,
                                const ptlf_relight_setup *s,
                                const ptlf_planes *p, size_t plane, size_t q,
                                uint32_t row, uint32_t n, uint32_t j0,
                                int rgb565, uint8_t *o)
{
    static const uint16_t bm[8] = {1, 2, 4, 8, 16, 32, 64, 128};
    const uint16x8_t bitm = vld1q_u16(bm);
    const int16x8_t c255 = vdupq_n_s16(255);
    const uint8_t *bits[3] = {NULL, NULL, NULL};
    uint32_t j;
    int h, c, e, vis = s->visibility && !s->vis_all;
    if (vis) {
        size_t r = ((size_t)p->width + 7) / 8, b = r * p->height;
        for (e = 0; e < 3; e++)
            bits[e] = p->visibility + (size_t)s->dir[e] * b + row * r;
    }
    for (j = j0; j < n; j += PTLF_SIMD_N) {
        int32x4_t acc[4];
        uint32x4_t y[4];
        uint8x16x3_t rgb;
        size_t at = q + j;
        ptlf_simd_dot16(v, at, acc);
        for (h = 0; h < 4; h++)
            y[h] = vminq_u32(vreinterpretq_u32_s32(vmaxq_s32(vshrq_n_s32(acc[h], 10),
                                                             vdupq_n_s32(0))),
                             vdupq_n_u32(1u << 17));
        if (s->horizon) {
            uint8x16_t cu = vld1q_u8(p->horizon + at), cv = vld1q_u8(p->horizon + plane + at);
            for (h = 0; h < 2; h++) {
                int16x8_t U = vreinterpretq_s16_u16(vmovl_u8(h ? vget_high_u8(cu) : vget_low_u8(cu))),
                          V = vreinterpretq_s16_u16(vmovl_u8(h ? vget_high_u8(cv) : vget_low_u8(cv)));
                int16x8_t au, av, nz, nx, ny;
                uint16x8_t mz;
                U = vsubq_s16(vaddq_s16(U, U), c255);
                V = vsubq_s16(vaddq_s16(V, V), c255);
                au = vabsq_s16(U);
                av = vabsq_s16(V);
                nz = vsubq_s16(vsubq_s16(c255, au), av);
                mz = vcltq_s16(nz, vdupq_n_s16(0));
                /* nz < 0: sgn(U) (255 - |V'|), sgn(V') (255 - |U|) */
                nx = vbslq_s16(mz, vbslq_s16(vcltq_s16(U, vdupq_n_s16(0)),
                                             vsubq_s16(av, c255), vsubq_s16(c255, av)), U);
                ny = vbslq_s16(mz, vbslq_s16(vcltq_s16(V, vdupq_n_s16(0)),
                                             vsubq_s16(au, c255), vsubq_s16(c255, au)), V);
                for (c = 0; c < 2; c++) {
                    int16x4_t x4 = c ? vget_high_s16(nx) : vget_low_s16(nx),
                              y4 = c ? vget_high_s16(ny) : vget_low_s16(ny),
                              z4 = c ? vget_high_s16(nz) : vget_low_s16(nz);
                    int32x4_t hv = vmull_n_s16(x4, s->lx_q14);
                    hv = vmlal_n_s16(hv, y4, s->ly_q14);
                    hv = vmlal_n_s16(hv, z4, s->lz_q14);
                    y[2 * h + c] = vandq_u32(y[2 * h + c], vcgtq_s32(hv, vdupq_n_s32(0)));
                }
            }
        }
        if (vis) {
            uint16x8_t V16[2] = {vdupq_n_u16(0), vdupq_n_u16(0)};
            for (e = 0; e < 3; e++) {
                const uint8_t *b = bits[e] + j / 8;
                for (h = 0; h < 2; h++)
                    V16[h] = vaddq_u16(V16[h], vandq_u16(vtstq_u16(vdupq_n_u16(b[h]), bitm),
                                                         vdupq_n_u16(s->omega[e])));
            }
            for (h = 0; h < 4; h++) {
                uint32x4_t V = vmovl_u16(h & 1 ? vget_high_u16(V16[h / 2])
                                               : vget_low_u16(V16[h / 2]));
                y[h] = vrshrq_n_u32(vmulq_u32(y[h], V), 14);
            }
        }
        for (c = 0; c < 3; c++)
            rgb.val[c] = ptlf_simd_shade(y, p->chroma + (size_t)c * plane + at);
        ptlf_simd_store16(rgb, o + (rgb565 ? 2u : 3u) * (size_t)j, rgb565);
    }
}
#endif
#endif /* !PTLF_SIMD_IMAGE */
#endif

/* Profile 4's kernels (relight_image.c defines PTLF_SIMD_IMAGE). */
#if defined(PTLF_SIMD_IMAGE) && PTLF_SIMD
#include "simd_image.h"
#endif

#endif
