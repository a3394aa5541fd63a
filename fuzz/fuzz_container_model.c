/*
 * fuzz_container_model.c - the container fuzz target's profile 3 oracles
 * (spec 1.1 §15), written from the spec, not from the runtime: on a file
 * the runtime accepted, MODL (P1-P4), QUAN (Q1), VDIR (V1-V4), the chunk
 * presence MODL asks for and the R34 plane lengths, all read from the
 * file's bytes; a camera's planes; and its relight against a reference of
 * §15.5 in 64-bit arithmetic (fuzz_container.h).
 */
#include "fuzz_container.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int16_t le16s(const uint8_t *p)
{
    return (int16_t)(uint16_t)(p[0] | p[1] << 8);
}
static uint32_t le16(const uint8_t *p) { return (uint32_t)(p[0] | p[1] << 8); }


static void dir_of(const uint8_t *vdir, uint32_t i, int64_t v[3])
{
    int k;
    for (k = 0; k < 3; k++)
        v[k] = le16s(vdir + 8 + 8 * (size_t)i + 2 * (size_t)k);
}

static int64_t det(const int64_t a[3], const int64_t b[3], const int64_t d[3])
{
    return (a[1] * b[2] - a[2] * b[1]) * d[0] + (a[2] * b[0] - a[0] * b[2]) * d[1] +
           (a[0] * b[1] - a[1] * b[0]) * d[2];
}

void oracle_model(const ctx *c)
{
    const ptlf_info *in = &c->info;
    const uint8_t *modl, *quan, *vdir;
    uint64_t ml, ql, vl, i, D = 0, T = 0;
    uint32_t k;
    ptlf_model_info mi;
    FZ_ASSERT(ptlf_get_model((ptlf_decoder *)&c->dm, &mi) == PTLF_OK,
              "get_model on an open file");
    modl = fz_global_chunk(c, PTLF_CHUNK_MODL, &ml);
    quan = fz_global_chunk(c, PTLF_CHUNK_QUAN, &ql);
    vdir = fz_global_chunk(c, PTLF_CHUNK_VDIR, &vl);
    if (in->profile == PTLF_PROFILE_IMAGE_MODEL) { /* oracle_image */
        FZ_ASSERT(!quan && !vdir && mi.direction_count == 0,
                  "profile 4 with QUAN or VDIR");
        return;
    }
    if (in->profile != PTLF_PROFILE_LIGHT_FIELD_MODEL) {
        FZ_ASSERT(!modl && !quan && !vdir && mi.basis == 0 && mi.coef_count == 0 &&
                      mi.direction_count == 0,
                  "profile %u with a model", in->profile);
        return;
    }
    /* R31 */
    FZ_ASSERT(modl && ml == 16 && modl[0] == 1 && modl[1] == 9 && modl[2] <= 1 &&
                  modl[3] <= 1,
              "MODL accepted against P1-P4");
    for (k = 4; k < 16; k++)
        FZ_ASSERT(modl[k] == 0, "MODL reserved byte %u", k);
    FZ_ASSERT(mi.basis == 1 && mi.coef_count == 9 && mi.horizon == modl[2] &&
                  mi.visibility == modl[3],
              "get_model differs from MODL");
    /* R32 */
    FZ_ASSERT(quan && ql == 72u * in->camera_count, "QUAN length %llu",
              (unsigned long long)ql);
    for (i = 0; i < 9u * in->camera_count; i++) {
        const uint8_t *r = quan + 8 * i;
        int64_t s = fz_le32(r), b = le16s(r + 4);
        FZ_ASSERT(s >= 1 && s * (255 + (b < 0 ? -b : b)) <= ((int64_t)1 << 27) &&
                      le16(r + 6) == 0,
                  "QUAN record %llu breaks Q1", (unsigned long long)i);
    }
    /* R33, and VDIR iff MODL names a visibility */
    FZ_ASSERT(!vdir == !modl[3], "VDIR present %d, visibility %u", vdir != NULL,
              modl[3]);
    if (vdir) {
        FZ_ASSERT(vl >= 8, "VDIR of %llu bytes", (unsigned long long)vl);
        D = fz_le32(vdir);
        T = fz_le32(vdir + 4);
        FZ_ASSERT(D >= 4 && D <= 2562 && T >= 1 && T <= 2 * D &&
                      vl == 8 + 8 * D + 6 * T,
                  "VDIR counts %llu %llu", (unsigned long long)D,
                  (unsigned long long)T);
        FZ_ASSERT(mi.direction_count == D && mi.vdir_triangle_count == T,
                  "get_model's VDIR counts");
        for (i = 0; i < D; i++) {
            int64_t v[3], n2;
            dir_of(vdir, (uint32_t)i, v);
            n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - ((int64_t)1 << 28);
            FZ_ASSERT(n2 <= (1 << 18) && n2 >= -(1 << 18) &&
                          le16(vdir + 8 + 8 * i + 6) == 0,
                      "VDIR direction %llu", (unsigned long long)i);
        }
        for (i = 0; i < T; i++) {
            const uint8_t *t = vdir + 8 + 8 * D + 6 * i;
            uint32_t a = le16(t), b = le16(t + 2), e = le16(t + 4);
            int64_t va[3], vb[3], ve[3];
            FZ_ASSERT(a < D && b < D && e < D && a != b && b != e && a != e,
                      "VDIR triangle %llu breaks V3", (unsigned long long)i);
            dir_of(vdir, a, va);
            dir_of(vdir, b, vb);
            dir_of(vdir, e, ve);
            FZ_ASSERT(det(va, vb, ve) > 0, "VDIR triangle %llu breaks V4",
                      (unsigned long long)i);
        }
    }
    /* per camera: HNRM iff horizon, VISB iff visibility; R34 lengths */
    {
        uint32_t cam = PTLF_GLOBAL;
        unsigned seen = 0, want = (modl[2] ? 1u : 0u) | (modl[3] ? 2u : 0u);
        for (i = 0; i <= in->chunk_count; i++) {
            const uint8_t *e = c->file + 64 + 40 * i;
            uint32_t type = i < in->chunk_count ? fz_le32(e) : 0,
                     ec = i < in->chunk_count ? fz_le32(e + 4) : 0xFFFFFFFEu;
            uint64_t w, h, raw = i < in->chunk_count ? fz_le64(e + 32) : 0;
            if (ec == PTLF_GLOBAL)
                continue;
            if (ec != cam) {
                FZ_ASSERT(cam == PTLF_GLOBAL || seen == want,
                          "camera %u: HNRM/VISB %x, MODL wants %x", cam, seen, want);
                cam = ec;
                seen = 0;
            }
            if (i == in->chunk_count)
                break;
            file_dims(c, ec, &w, &h);
            if (type == PTLF_CHUNK_LUMQ)
                FZ_ASSERT(raw == 9 * w * h, "LUMQ length");
            if (type == PTLF_CHUNK_HNRM) {
                FZ_ASSERT(modl[2] && raw == 2 * w * h, "HNRM length or presence");
                seen |= 1u;
            }
            if (type == PTLF_CHUNK_VISB) {
                FZ_ASSERT(modl[3] && raw == D * ((w + 7) / 8) * h,
                          "VISB length or presence");
                seen |= 2u;
            }
        }
    }
}

/* ------------------------------------------------------------------ */
/* §15.5 reference.                                                    */


typedef struct ref_model {
    int64_t l[3], W[9], b[9];
    int64_t omega[3];
    uint32_t e[3];
    int horizon, vis, vis_all;
} ref_model;

static void ref_prepare(const ctx *c, uint32_t ci, const int32_t L[3],
                        ref_model *r)
{
    uint64_t ql, vl;
    const uint8_t *modl = fz_global_chunk(c, PTLF_CHUNK_MODL, &ql);
    const uint8_t *quan = fz_global_chunk(c, PTLF_CHUNK_QUAN, &ql);
    const uint8_t *vdir = fz_global_chunk(c, PTLF_CHUNK_VDIR, &vl);
    int64_t m[9], x, y, z;
    int j;
    ref_light_q14(L, r->l);
    x = r->l[0];
    y = r->l[1];
    z = r->l[2];
    m[0] = 16384;
    m[1] = x;
    m[2] = y;
    m[3] = z;
    m[4] = fz_rshr(x * y, 14);
    m[5] = fz_rshr(y * z, 14);
    m[6] = fz_rshr(z * x, 14);
    m[7] = fz_rshr(x * x - y * y, 14);
    m[8] = fz_rshr(3 * z * z - ((int64_t)1 << 28), 15);
    for (j = 0; j < 9; j++) {
        const uint8_t *q = quan + 72 * (size_t)ci + 8 * (size_t)j;
        r->W[j] = fz_rshr((int64_t)fz_le32(q) * m[j], 14);
        r->b[j] = le16s(q + 4);
    }
    r->horizon = modl[2];
    r->vis = modl[3];
    r->vis_all = 1;
    if (r->vis) {
        uint32_t D = fz_le32(vdir), T = fz_le32(vdir + 4), t;
        for (t = 0; t < T; t++) {
            const uint8_t *tp = vdir + 8 + 8 * (size_t)D + 6 * (size_t)t;
            int64_t a[3], b[3], e[3], d0, d1, d2, sum;
            dir_of(vdir, le16(tp), a);
            dir_of(vdir, le16(tp + 2), b);
            dir_of(vdir, le16(tp + 4), e);
            d0 = det(r->l, b, e);
            d1 = det(a, r->l, e);
            d2 = det(a, b, r->l);
            if (d0 < 0 || d1 < 0 || d2 < 0)
                continue;
            sum = d0 + d1 + d2;
            r->omega[0] = (16384 * d0) / sum; /* floors: all >= 0 */
            r->omega[1] = (16384 * d1) / sum;
            r->omega[2] = 16384 - r->omega[0] - r->omega[1];
            r->e[0] = le16(tp);
            r->e[1] = le16(tp + 2);
            r->e[2] = le16(tp + 4);
            r->vis_all = 0;
            break;
        }
    }
}

static void ref_pixel(const ref_model *r, const ptlf_planes *p, size_t q,
                      uint8_t rgb[3])
{
    size_t plane = (size_t)p->width * p->height;
    int64_t L = 0, Y, V = 16384, Yp;
    int j, H = 1;
    for (j = 0; j < 9; j++)
        L += r->W[j] * ((int64_t)p->lum_model[(size_t)j * plane + q] - r->b[j]);
    FZ_ASSERT(L < ((int64_t)1 << 31) && L > -((int64_t)1 << 31),
              "§15.5: |L| = %lld >= 2^31 for an accepted file", (long long)L);
    Y = fz_rshr(L, 10);
    Y = Y < 0 ? 0 : Y > (1 << 17) ? (1 << 17) : Y;
    if (r->horizon) {
        int64_t U = 2 * (int64_t)p->horizon[q] - 255,
                Vp = 2 * (int64_t)p->horizon[plane + q] - 255, n[3];
        int64_t au = U < 0 ? -U : U, av = Vp < 0 ? -Vp : Vp;
        if (au + av <= 255) {
            n[0] = U;
            n[1] = Vp;
        } else {
            n[0] = (U > 0 ? 1 : -1) * (255 - av);
            n[1] = (Vp > 0 ? 1 : -1) * (255 - au);
        }
        n[2] = 255 - au - av;
        H = n[0] * r->l[0] + n[1] * r->l[1] + n[2] * r->l[2] > 0;
    }
    if (r->vis && !r->vis_all) {
        size_t R = ((size_t)p->width + 7) / 8, i = q % p->width, row = q / p->width;
        V = 0;
        for (j = 0; j < 3; j++)
            V += r->omega[j] *
                 (p->visibility[(size_t)r->e[j] * R * p->height + row * R + i / 8] >>
                      (i % 8) &
                  1);
    }
    Yp = H ? fz_rshr(Y * V, 14) : 0;
    for (j = 0; j < 3; j++) {
        int64_t v = fz_rshr(Yp * p->chroma[(size_t)j * plane + q], 14);
        rgb[j] = (uint8_t)(v > 255 ? 255 : v);
    }
}

/* ref_pixel for check_relit_rows */
typedef struct model_arg {
    const ref_model *r;
    const ptlf_planes *p;
} model_arg;

static void model_ref(const void *arg, size_t q, uint8_t rgb[3])
{
    const model_arg *a = (const model_arg *)arg;
    ref_pixel(a->r, a->p, q, rgb);
}

static void relight_one(ctx *c, uint32_t ci, const ptlf_planes *pm,
                        const ptlf_planes *pr, const int32_t L[3])
{
    ptlf_relight_setup s;
    ref_model r;
    model_arg pa;
    size_t pixels = (size_t)pm->width * pm->height;
    int valid = 1, k;
    ptlf_status st;
    for (k = 0; k < 3; k++)
        valid &= L[k] <= (1 << 24) && L[k] >= -(1 << 24);
    valid &= L[0] != 0 || L[1] != 0 || L[2] != 0;
    memset(&s, 0, sizeof s);
    st = fz_status(ptlf_relight_prepare_camera(&c->dm, ci, L, &s),
                   "ptlf_relight_prepare_camera");
    FZ_ASSERT(st == (valid ? PTLF_OK : PTLF_E_ARGUMENT),
              "relight_prepare_camera(%d %d %d): %s", (int)L[0], (int)L[1],
              (int)L[2], ptlf_status_name(st));
    if (st != PTLF_OK || c->relit + pixels > CAP_RELIT_PIXELS)
        return;
    c->relit += pixels;
    ref_prepare(c, ci, L, &r);
    FZ_ASSERT(s.model == 1 && s.lx_q14 == r.l[0] && s.ly_q14 == r.l[1] &&
                  s.lz_q14 == r.l[2],
              "profile 3 setup: light (%d %d %d), spec (%lld %lld %lld)",
              s.lx_q14, s.ly_q14, s.lz_q14, (long long)r.l[0],
              (long long)r.l[1], (long long)r.l[2]);
    pa.r = &r;
    pa.p = pm;
    check_relit_rows(c, "profile 3", ci, &s, pm, pr, L, model_ref, &pa);
}

void check_model_camera(ctx *c, uint32_t ci, const ptlf_planes *pm,
                        const ptlf_planes *pr)
{
    static const int32_t lights[][3] = {
        {0, 0, 65536},   {65536, 0, 1},    {0, -65536, 0},  {20000, 10000, 50000},
        {1000, -2000, -60000}, {1, 2, 0},  {-16777216, 16777216, 16777216},
        {0, 0, 0},       {0, 0, 16777217}, {12, -3, 1},
    };
    ptlf_model_info mi;
    size_t pixels = (size_t)pm->width * pm->height, i;
    FZ_ASSERT(ptlf_get_model(&c->dm, &mi) == PTLF_OK, "get_model");
    FZ_ASSERT(!pm->lum_front && !pm->lum_back && pm->lum_model && pm->chroma &&
                  pm->depth_le && !pm->horizon == !mi.horizon &&
                  !pm->visibility == !mi.visibility && !pr->lum_front &&
                  pr->lum_model && !pr->horizon == !mi.horizon &&
                  !pr->visibility == !mi.visibility,
              "decode_camera(%u): wrong set of profile 3 planes", ci);
    FZ_ASSERT(memcmp(pm->lum_model, pr->lum_model, 9 * pixels) == 0 &&
                  memcmp(pm->chroma, pr->chroma, 3 * pixels) == 0 &&
                  (!pm->horizon || memcmp(pm->horizon, pr->horizon, 2 * pixels) == 0) &&
                  (!pm->visibility ||
                   memcmp(pm->visibility, pr->visibility,
                          (size_t)mi.direction_count * ((pm->width + 7) / 8) *
                              pm->height) == 0),
              "decode_camera(%u): profile 3 planes differ", ci);
    for (i = 0; i < sizeof lights / sizeof lights[0]; i++)
        relight_one(c, ci, pm, pr, lights[i]);
    relight_one(c, ci, pm, pr, c->p.light);
    /* the enhancement modes are not defined for profile 3 */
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
                  "a profile 3 setup in the specular mode");
    }
}
