/*
 * fuzz_container_image.c - the container fuzz target's profile 4 oracles
 * (spec 1.2 §16), from the spec and the file's bytes, not from the
 * runtime: on a file the runtime accepted, MODL (P5-P9), QLIN (Q2, Q3),
 * BTAB (B1-B4), the BTAB / CHRM presence MODL asks for and LUMQ's length
 * (R26 with P); camera 0's planes (memory and reader alike); its relight
 * for a set of lights and the trailer's: the same setup from both
 * decoders, its shift e within 0..39 and its W, K passing §16.8's test
 * (checked in 64 bits), every pixel of both decoders equal to
 * §16.8's per-pixel formula evaluated in 64 bits from that setup, RGB565
 * from RGB888, and a strip equal to its rows (fuzz_container.h).
 */
#include "fuzz_container.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>


static int has_camera_chunk(const ctx *c, uint32_t type, uint64_t *raw)
{
    uint32_t i;
    for (i = 0; i < c->info.chunk_count; i++) {
        const uint8_t *e = c->file + 64 + 40 * (size_t)i;
        if (fz_le32(e + 4) == 0 && fz_le32(e) == type) {
            *raw = fz_le64(e + 32);
            return 1;
        }
    }
    return 0;
}

static int32_t s32(const uint8_t *p) { return (int32_t)fz_le32(p); }
static int32_t s16(const uint8_t *p) { return (int16_t)(uint16_t)(p[0] | p[1] << 8); }

void oracle_image(const ctx *c)
{
    const uint8_t *modl, *qlin, *btab;
    uint64_t ml, ql, bl, raw, w, h, i;
    uint32_t basis, k, layout, minlz, P, nq;
    int sampled, ok;
    ptlf_model_info mi;
    if (c->info.profile != PTLF_PROFILE_IMAGE_MODEL)
        return;
    FZ_ASSERT(ptlf_get_model((ptlf_decoder *)&c->dm, &mi) == PTLF_OK,
              "get_model (profile 4)");
    modl = fz_global_chunk(c, PTLF_CHUNK_MODL, &ml);
    qlin = fz_global_chunk(c, PTLF_CHUNK_QLIN, &ql);
    btab = fz_global_chunk(c, PTLF_CHUNK_BTAB, &bl);
    FZ_ASSERT(modl && ml == 16 && qlin, "profile 4 without MODL or QLIN");
    basis = modl[0];
    k = modl[1];
    layout = modl[4];
    minlz = (uint32_t)(modl[5] | modl[6] << 8);
    sampled = basis == 16 || basis == 17;
    ok = basis == 1   ? k == 9
         : basis == 2 ? k == 6
         : basis == 3 ? k == 4 || k == 9 || k == 16
         : basis == 4 ? k == 4 || k == 9
         : sampled    ? k >= 1 && k <= 48
                      : 0;
    FZ_ASSERT(ok && modl[2] == 0 && modl[3] == 0 &&
                  (sampled ? layout == 2 : layout <= 1) &&
                  (basis == 3 ? minlz <= 16384 : minlz == 0),
              "MODL accepted against P5-P9");
    for (i = 7; i < 16; i++)
        FZ_ASSERT(modl[i] == 0, "MODL reserved byte %u", (unsigned)i);
    P = layout == 1 ? 3 * k : k;
    FZ_ASSERT(mi.basis == basis && mi.coef_count == k && mi.layout == layout &&
                  mi.min_lz_q14 == minlz && mi.plane_count == P,
              "get_model differs from MODL (profile 4)");
    /* R36 */
    nq = P + (layout == 0 ? 3u : 0u);
    FZ_ASSERT(ql == 8u * nq, "QLIN of %llu bytes", (unsigned long long)ql);
    for (i = 0; i < nq; i++) {
        int64_t sc = s32(qlin + 8 * i), of = s32(qlin + 8 * i + 4);
        FZ_ASSERT(sc <= (1 << 27) && sc >= -(1 << 27) && of <= (1 << 28) &&
                      of >= -(1 << 28),
                  "QLIN record %llu breaks Q3", (unsigned long long)i);
    }
    /* presence, R37 */
    FZ_ASSERT(!btab == !sampled, "BTAB present %d for basis %u", btab != NULL,
              basis);
    FZ_ASSERT(has_camera_chunk(c, PTLF_CHUNK_CHRM, &raw) == (layout == 0),
              "CHRM presence for layout %u", layout);
    file_dims(c, 0, &w, &h);
    if (layout == 0)
        FZ_ASSERT(raw == 3 * w * h, "CHRM length");
    FZ_ASSERT(has_camera_chunk(c, PTLF_CHUNK_LUMQ, &raw) && raw == P * w * h,
              "LUMQ length %llu, P %u", (unsigned long long)raw, P);
    if (btab) {
        uint64_t N, G, K, nv, want;
        FZ_ASSERT(bl >= 16, "BTAB of %llu bytes", (unsigned long long)bl);
        N = fz_le32(btab);
        G = fz_le32(btab + 4);
        K = fz_le32(btab + 8);
        FZ_ASSERT(basis == 16 ? N >= 1 && N <= 4096 && G == 0 && K >= 1 &&
                                    K <= (1u << 26)
                              : G >= 2 && G <= 64 && N == G * G && K == 0,
                  "BTAB header accepted against B1");
        want = 16 + (basis == 16 ? 8 * N : 0) + 12 * ((uint64_t)k + 1) * N;
        FZ_ASSERT(bl == want && fz_le32(btab + 12) == 0, "BTAB B2 / reserved");
        FZ_ASSERT(mi.sample_count == N && mi.grid == G && mi.rbf_k_q16 == K,
                  "get_model's BTAB fields");
        for (i = 0; basis == 16 && i < N; i++) {
            const uint8_t *r = btab + 16 + 8 * i;
            int64_t x = s16(r), y = s16(r + 2), z = s16(r + 4),
                    n2 = x * x + y * y + z * z - ((int64_t)1 << 28);
            FZ_ASSERT(n2 <= (1 << 18) && n2 >= -(1 << 18) && r[6] == 0 &&
                          r[7] == 0,
                      "BTAB sample %llu", (unsigned long long)i);
        }
        nv = 3 * ((uint64_t)k + 1) * N;
        for (i = 0; i < nv; i++) {
            int64_t t = s32(btab + 16 + (basis == 16 ? 8 * N : 0) + 4 * i);
            FZ_ASSERT(t <= (1 << 24) && t >= -(1 << 24), "BTAB value %llu",
                      (unsigned long long)i);
        }
    }
}


/* Channel ch's planes and weight index for a setup (§16.8). */
static void planes_of(const ptlf_relight_setup *s, uint32_t ch, uint32_t *p0,
                      uint32_t *pn, uint32_t *base)
{
    *p0 = s->layout == 1 ? ch * s->coef_count : 0;
    *pn = s->layout == 1 ? s->coef_count : s->planes;
    *base = s->layout == 2 ? ch * s->planes : 0;
}

/* §16.8's per-pixel formula in 64 bits from the setup. */
static void ref_pixel(const ptlf_relight_setup *s, const uint8_t *qlin,
                      const ptlf_planes *p, size_t q, uint8_t rgb[3])
{
    size_t plane = (size_t)p->width * p->height;
    uint32_t nch = s->layout == 0 ? 1u : 3u, ch, i, p0, pn, base;
    int64_t F = 40 - s->shift_e, A[3];
    for (ch = 0; ch < nch; ch++) {
        planes_of(s, ch, &p0, &pn, &base);
        A[ch] = s->ik[ch];
        for (i = p0; i < p0 + pn; i++)
            A[ch] += (int64_t)s->iw[base + i] * p->lum_model[(size_t)i * plane + q];
        FZ_ASSERT(A[ch] <= 0x7fffffffLL && A[ch] >= -0x7fffffffLL,
                  "profile 4 sum beyond 31 bits");
    }
    if (nch == 3) {
        for (ch = 0; ch < 3; ch++) {
            int64_t v = fz_rshr(A[ch], (unsigned)F);
            rgb[ch] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
        }
        return;
    }
    {
        int64_t Y = F > 14 ? fz_rshr(A[0], (unsigned)(F - 14))
                           : A[0] * ((int64_t)1 << (14 - F));
        Y = Y < 0 ? 0 : Y > ((int64_t)1 << 25) ? (int64_t)1 << 25 : Y;
        for (ch = 0; ch < 3; ch++) {
            int64_t C = (int64_t)s32(qlin + 8 * (s->planes + ch)) *
                            p->chroma[ch * plane + q] +
                        s32(qlin + 8 * (s->planes + ch) + 4);
            int64_t v;
            C = C < 0 ? 0 : C > ((int64_t)1 << 27) ? (int64_t)1 << 27 : C;
            v = fz_rshr(Y * C, 38);
            rgb[ch] = (uint8_t)(v > 255 ? 255 : v);
        }
    }
}

/* §16.8's test on the setup: |K| + 255 sum |W| <= 2^31 - 1 in every
 * channel (so every partial sum of a pixel fits 32 bits). */
static void check_shift(const ptlf_relight_setup *s)
{
    uint32_t nch = s->layout == 0 ? 1u : 3u, ch, i, p0, pn, base;
    FZ_ASSERT(s->shift_e <= 39, "shift e %u", s->shift_e);
    for (ch = 0; ch < nch; ch++) {
        int64_t t = s->ik[ch] < 0 ? -(int64_t)s->ik[ch] : s->ik[ch];
        planes_of(s, ch, &p0, &pn, &base);
        for (i = p0; i < p0 + pn; i++)
            t += 255 * (int64_t)(s->iw[base + i] < 0 ? -(int64_t)s->iw[base + i]
                                                     : s->iw[base + i]);
        FZ_ASSERT(t <= 0x7fffffffLL, "channel %u: |K| + 255 sum |W| = %lld", ch,
                  (long long)t);
    }
}

/* ref_pixel for check_relit_rows */
typedef struct image_arg {
    const ptlf_relight_setup *s;
    const uint8_t *qlin;
    const ptlf_planes *p;
} image_arg;

static void image_ref(const void *arg, size_t q, uint8_t rgb[3])
{
    const image_arg *a = (const image_arg *)arg;
    ref_pixel(a->s, a->qlin, a->p, q, rgb);
}

static void relight_one(ctx *c, uint32_t ci, const ptlf_planes *pm,
                        const ptlf_planes *pr, const int32_t L[3])
{
    ptlf_relight_setup s, s2;
    image_arg pa;
    size_t pixels = (size_t)pm->width * pm->height;
    const uint8_t *qlin;
    uint64_t ql;
    int valid = 1, k;
    ptlf_status st, st2;
    for (k = 0; k < 3; k++)
        valid &= L[k] <= (1 << 24) && L[k] >= -(1 << 24);
    valid &= L[0] != 0 || L[1] != 0 || L[2] != 0;
    memset(&s, 0, sizeof s);
    memset(&s2, 0, sizeof s2);
    st = fz_status(ptlf_relight_prepare_camera(&c->dm, ci, L, &s),
                   "ptlf_relight_prepare_camera");
    st2 = fz_status(ptlf_relight_prepare_camera(&c->dr, ci, L, &s2),
                    "ptlf_relight_prepare_camera");
    FZ_ASSERT(st == (valid ? PTLF_OK : PTLF_E_ARGUMENT) && st2 == st,
              "relight_prepare_camera(%d %d %d): %s / %s", (int)L[0],
              (int)L[1], (int)L[2], ptlf_status_name(st), ptlf_status_name(st2));
    if (st != PTLF_OK || c->relit + pixels > CAP_RELIT_PIXELS)
        return;
    FZ_ASSERT(memcmp(&s, &s2, sizeof s) == 0,
              "profile 4 setups of the memory and reader decoders differ");
    FZ_ASSERT(s.model == 2, "profile 4 setup model %u", s.model);
    check_shift(&s);
    c->relit += pixels;
    qlin = fz_global_chunk(c, PTLF_CHUNK_QLIN, &ql);
    pa.s = &s;
    pa.qlin = qlin;
    pa.p = pm;
    check_relit_rows(c, "profile 4", ci, &s, pm, pr, L, image_ref, &pa);
}

void check_image_camera(ctx *c, uint32_t ci, const ptlf_planes *pm,
                        const ptlf_planes *pr)
{
    static const int32_t lights[][3] = {
        {0, 0, 65536},  {65536, 0, 1},   {0, -65536, 0}, {20000, 10000, 50000},
        {1000, -2000, -60000}, {1, 2, 0}, {-16777216, 16777216, 16777216},
        {0, 0, 0},      {0, 0, 16777217}, {12, -3, 1},   {0, 0, -1},
    };
    ptlf_model_info mi;
    size_t pixels = (size_t)pm->width * pm->height, i;
    FZ_ASSERT(ptlf_get_model(&c->dm, &mi) == PTLF_OK, "get_model");
    FZ_ASSERT(!pm->lum_front && !pm->lum_back && pm->lum_model &&
                  !pm->chroma == (mi.layout != 0) && !pm->depth_le &&
                  !pm->horizon && !pm->visibility && pr->lum_model &&
                  !pr->chroma == (mi.layout != 0),
              "decode_camera(%u): wrong set of profile 4 planes", ci);
    FZ_ASSERT(memcmp(pm->lum_model, pr->lum_model, mi.plane_count * pixels) == 0 &&
                  (!pm->chroma || memcmp(pm->chroma, pr->chroma, 3 * pixels) == 0),
              "decode_camera(%u): profile 4 planes differ", ci);
    for (i = 0; i < sizeof lights / sizeof lights[0]; i++)
        relight_one(c, ci, pm, pr, lights[i]);
    relight_one(c, ci, pm, pr, c->p.light);
    {
        ptlf_relight_setup s;
        ptlf_mode_params mp;
        ptlf_camera cam;
        uint8_t px[3 * 4];
        int32_t L[3] = {0, 0, 1};
        if (ptlf_relight_prepare_camera(&c->dm, ci, L, &s) != PTLF_OK ||
            ptlf_get_camera(&c->dm, ci, &cam) != PTLF_OK)
            return;
        ptlf_mode_defaults(&mp);
        mp.mode = PTLF_MODE_SPECULAR;
        FZ_ASSERT(ptlf_relight_rows_mode(&s, &cam, pm, &mp, 0, 1, PTLF_RGB888, px,
                                         sizeof px) == PTLF_E_UNSUPPORTED,
                  "a profile 4 setup in the specular mode");
    }
}
