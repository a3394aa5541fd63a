/*
 * test_relight_model.c - spec 1.1 §15.5 (profile 3: QUAD9 basis, horizon,
 * visibility bits) against a double-precision reference written from the
 * spec's text: the dequantised coefficients a_j = s_j (c - b_j) / 2^24, the
 * nine functions 1, x, y, z, xy, yz, zx, x^2 - y^2, (3z^2 - 1)/2 of the unit
 * light, the horizon from the octahedral normal, the visibility as the
 * bits interpolated with real barycentric weights, colour = L V c clamped
 * (L at 8). Plus the spec's worked example (§15.6), the rules P1-P4, Q1,
 * V1-V4 at open, strips and RGB565, and the header checks before them.
 * Every case goes through a profile 3 file made in memory (p3_file.h)
 * and the public API: open, decode_camera, relight_prepare_camera,
 * relight_rows.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "test_support.h"
#include "p3_file.h"

#define W 37
#define H 5
#define PX (W * H)
#define RB ((W + 7) / 8)

/* The octahedron subdivided once: 18 directions, 32 triangles, in q14. */
typedef struct vset {
    uint8_t bytes[8 + 8 * 18 + 6 * 32];
    size_t len;
    int32_t d[18][3];
    int tri[32][3];
    int nd, nt;
} vset;

static int vadd(vset *v, const double x[3])
{
    double n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    int i, k;
    int32_t q[3];
    for (k = 0; k < 3; k++)
        q[k] = (int32_t)lround(x[k] / n * 16384);
    for (i = 0; i < v->nd; i++)
        if (v->d[i][0] == q[0] && v->d[i][1] == q[1] && v->d[i][2] == q[2])
            return i;
    memcpy(v->d[v->nd], q, sizeof q);
    return v->nd++;
}

static void vset_build(vset *v)
{
    static const double ax[6][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                                    {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
    static const int oct[8][3] = {{0, 1, 2}, {1, 3, 2}, {3, 4, 2}, {4, 0, 2},
                                  {1, 0, 5}, {3, 1, 5}, {4, 3, 5}, {0, 4, 5}};
    int t, k, i;
    memset(v, 0, sizeof *v);
    for (i = 0; i < 6; i++)
        vadd(v, ax[i]);
    for (t = 0; t < 8; t++) {
        int a = oct[t][0], b = oct[t][1], c = oct[t][2], ab, bc, ca;
        double m[3];
        for (k = 0; k < 3; k++)
            m[k] = ax[a][k] + ax[b][k];
        ab = vadd(v, m);
        for (k = 0; k < 3; k++)
            m[k] = ax[b][k] + ax[c][k];
        bc = vadd(v, m);
        for (k = 0; k < 3; k++)
            m[k] = ax[c][k] + ax[a][k];
        ca = vadd(v, m);
        int sub[4][3] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
        for (i = 0; i < 4; i++)
            memcpy(v->tri[v->nt++], sub[i], sizeof sub[i]);
    }
    p3_put32(v->bytes, (uint32_t)v->nd);
    p3_put32(v->bytes + 4, (uint32_t)v->nt);
    for (i = 0; i < v->nd; i++)
        for (k = 0; k < 3; k++)
            p3_put16(v->bytes + 8 + 8 * i + 2 * k, (uint32_t)(v->d[i][k] & 0xffff));
    for (t = 0; t < v->nt; t++)
        for (k = 0; k < 3; k++)
            p3_put16(v->bytes + 8 + 8 * v->nd + 6 * t + 2 * k, (uint32_t)v->tri[t][k]);
    v->len = 8 + 8 * (size_t)v->nd + 6 * (size_t)v->nt;
}

typedef struct scene {
    uint8_t modl[16], quan[72];
    uint32_t scale[9];
    int32_t bias[9];
    uint8_t lumq[9 * PX], hnrm[2 * PX], visb[18 * RB * H], chroma[3 * PX];
    vset vs;
} scene;

static void scene_random(scene *s, int horizon, int vis)
{
    int j;
    size_t q;
    memset(s, 0, sizeof *s);
    vset_build(&s->vs);
    s->modl[0] = 1;
    s->modl[1] = 9;
    s->modl[2] = (uint8_t)horizon;
    s->modl[3] = (uint8_t)vis;
    for (j = 0; j < 9; j++) {
        int32_t b = (int32_t)(ts_rand() % 400) - 100;
        uint32_t lim = (1u << 27) / (uint32_t)(255 + (b < 0 ? -b : b));
        /* scales so that the sum stays mostly in 0..1.5: small ones too */
        s->scale[j] = 1 + ts_rand() % (j == 0 ? lim : lim / 6);
        s->bias[j] = b;
        p3_put32(s->quan + 8 * j, s->scale[j]);
        p3_put16(s->quan + 8 * j + 4, (uint32_t)(b & 0xffff));
    }
    for (q = 0; q < sizeof s->lumq; q++)
        s->lumq[q] = (uint8_t)ts_rand();
    for (q = 0; q < sizeof s->hnrm; q++)
        s->hnrm[q] = (uint8_t)ts_rand();
    for (q = 0; q < sizeof s->visb; q++)
        s->visb[q] = (uint8_t)ts_rand();
    for (q = 0; q < sizeof s->chroma; q++)
        s->chroma[q] = (uint8_t)ts_rand();
}

static int bit(const scene *s, int d, size_t q)
{
    size_t i = q % W, j = q / W;
    return s->visb[(size_t)d * RB * H + j * RB + i / 8] >> (i % 8) & 1;
}

static double det(const double p[3], const double q[3], const double r[3])
{
    return (p[1] * q[2] - p[2] * q[1]) * r[0] + (p[2] * q[0] - p[0] * q[2]) * r[1] +
           (p[0] * q[1] - p[1] * q[0]) * r[2];
}

/* Reference of §15.5 in real numbers; *edge: the light is within 1e-3 of
 * a horizon or a triangle edge (where one rounding may flip a decision). */
static void reference(const scene *s, int horizon, int vis, const int32_t L[3],
                      size_t q, double out[3], int *edge)
{
    double n = sqrt((double)L[0] * L[0] + (double)L[1] * L[1] + (double)L[2] * L[2]);
    double x = L[0] / n, y = L[1] / n, z = L[2] / n, l[3] = {x, y, z};
    double f[9] = {1, x, y, z, x * y, y * z, z * x, x * x - y * y, (3 * z * z - 1) / 2};
    double lum = 0, V = 1, Hf = 1;
    int j, c;
    *edge = 0;
    for (j = 0; j < 9; j++)
        lum += s->scale[j] / 16777216.0 * (s->lumq[j * PX + q] - s->bias[j]) * f[j];
    if (lum > 8)
        lum = 8;
    if (lum < 0)
        lum = 0;
    if (horizon) {
        double U = 2.0 * s->hnrm[q] - 255, Vv = 2.0 * s->hnrm[PX + q] - 255, nv[3], h, nn;
        nv[2] = 255 - fabs(U) - fabs(Vv);
        nv[0] = nv[2] >= 0 ? U : (U > 0 ? 1 : -1) * (255 - fabs(Vv));
        nv[1] = nv[2] >= 0 ? Vv : (Vv > 0 ? 1 : -1) * (255 - fabs(U));
        nn = sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
        h = (nv[0] * x + nv[1] * y + nv[2] * z) / nn;
        if (fabs(h) < 1e-3)
            *edge = 1;
        Hf = h > 0;
    }
    if (vis) {
        int t;
        V = 1;
        for (t = 0; t < s->vs.nt; t++) {
            double a[3], b[3], cc[3], d0, d1, d2, sum;
            int k;
            for (k = 0; k < 3; k++) {
                a[k] = s->vs.d[s->vs.tri[t][0]][k];
                b[k] = s->vs.d[s->vs.tri[t][1]][k];
                cc[k] = s->vs.d[s->vs.tri[t][2]][k];
            }
            d0 = det(l, b, cc);
            d1 = det(a, l, cc);
            d2 = det(a, b, l);
            if (d0 < 0 || d1 < 0 || d2 < 0)
                continue;
            sum = d0 + d1 + d2;
            if (d0 / sum < 1e-3 || d1 / sum < 1e-3 || d2 / sum < 1e-3)
                *edge = 1;
            V = (d0 * bit(s, s->vs.tri[t][0], q) + d1 * bit(s, s->vs.tri[t][1], q) +
                 d2 * bit(s, s->vs.tri[t][2], q)) / sum;
            break;
        }
    }
    for (c = 0; c < 3; c++) {
        double v = lum * Hf * V * s->chroma[c * PX + q];
        out[c] = v > 255 ? 255 : v;
    }
}

/* The scene as a profile 3 file (p3_file.h), opened, camera 0 decoded and
 * prepared for L through the public API. */
typedef struct opened {
    uint8_t *file;
    void *ws;
    ptlf_decoder d;
    ptlf_planes p;
} opened;

static ptlf_status open_scene(opened *o, const scene *s, uint32_t w, uint32_t h)
{
    p3_parts pp;
    size_t size;
    ptlf_status st;
    memset(&pp, 0, sizeof pp);
    pp.w = w;
    pp.h = h;
    pp.modl = s->modl;
    pp.quan = s->quan;
    pp.vdir = s->modl[3] ? s->vs.bytes : NULL;
    pp.vdir_len = s->vs.len;
    pp.lumq = s->lumq;
    pp.hnrm = s->hnrm;
    pp.visb = s->visb;
    pp.visb_len = (size_t)s->vs.nd * ((w + 7) / 8) * h;
    pp.d_count = (uint32_t)s->vs.nd;
    pp.chroma = s->chroma;
    o->file = p3_make(&pp, &size);
    st = p3_open(&o->d, o->file, size, &o->ws);
    if (st == PTLF_OK)
        st = ptlf_decode_camera(&o->d, 0, &o->p, NULL, 0, 0);
    return st;
}

static void close_scene(opened *o)
{
    free(o->file);
    free(o->ws);
}

static void test_against_reference(void **st)
{
    static scene s;
    uint64_t n = 0, within = 0, flips = 0, mid = 0;
    double worst = 0;
    int it;
    opened o;
    (void)st;
    ts_rng_state = 0x1234567u;
    memset(&o, 0, sizeof o);
    for (it = 0; it < 3000; it++) {
        int horizon = it % 4 != 1, vis = it % 4 != 2;
        ptlf_relight_setup su;
        int32_t L[3];
        uint8_t rgb[3 * PX];
        size_t q;
        int k;
        if (it % 20 == 0)
            scene_random(&s, horizon, vis);
        s.modl[2] = (uint8_t)horizon;
        s.modl[3] = (uint8_t)vis;
        do
            for (k = 0; k < 3; k++)
                L[k] = (int32_t)(ts_rand() % (1u << 21)) - (1 << 20);
        while (!L[0] && !L[1] && !L[2]);
        assert_int_equal(open_scene(&o, &s, W, H), PTLF_OK);
        assert_true((o.p.horizon != NULL) == horizon);
        assert_true((o.p.visibility != NULL) == vis);
        assert_null(o.p.lum_front);
        assert_int_equal(ptlf_relight_prepare_camera(&o.d, 0, L, &su), PTLF_OK);
        assert_int_equal(su.model, 1);
        assert_int_equal(ptlf_relight_rows(&su, &o.p, 0, H, PTLF_RGB888, rgb, 3 * W), PTLF_OK);
        close_scene(&o);
        for (q = 0; q < PX; q++) {
            double ref[3];
            int edge;
            reference(&s, horizon, vis, L, q, ref, &edge);
            for (k = 0; k < 3; k++) {
                double e = fabs(rgb[3 * q + k] - ref[k]);
                n++;
                mid += rgb[3 * q + k] > 0 && rgb[3 * q + k] < 255;
                if (e <= 1.0)
                    within++;
                else if (edge)
                    flips++;
                else if (e > worst)
                    worst = e;
            }
        }
    }
    printf("model relight vs double reference: %.4f%% of %llu samples within 1 LSB "
           "(%llu beyond at a horizon or triangle edge; worst elsewhere %.2f; %.1f%% strictly inside 0..255)\n",
           100.0 * (double)within / (double)n, (unsigned long long)n,
           (unsigned long long)flips, worst, 100.0 * (double)mid / (double)n);
    assert_true((double)within >= 0.999 * (double)n);
    assert_true(worst <= 1.0);
    assert_true((double)mid >= 0.2 * (double)n); /* not a test of clamps */
}

/* The worked example's file: one pixel, the octahedron VDIR. */
typedef struct example {
    uint8_t modl[16], quan[72], vdir[P3_OCTA_VDIR_LEN];
    uint8_t lumq[9], hnrm[2], visb[6], chroma[3];
    size_t vdir_len;
    int hnrm_always;
} example;

static ptlf_status open_example(const example *x, opened *o)
{
    p3_parts pp;
    size_t size;
    ptlf_status st;
    memset(&pp, 0, sizeof pp);
    pp.w = pp.h = 1;
    pp.modl = x->modl;
    pp.quan = x->quan;
    pp.vdir = x->modl[3] == 1 ? x->vdir : NULL;
    pp.vdir_len = x->vdir_len;
    pp.lumq = x->lumq;
    pp.hnrm = x->hnrm;
    pp.visb = x->visb;
    pp.visb_len = 6;
    pp.d_count = 6;
    pp.chroma = x->chroma;
    pp.hnrm_always = x->hnrm_always;
    o->file = p3_make(&pp, &size);
    st = p3_open(&o->d, o->file, size, &o->ws);
    if (st == PTLF_OK)
        st = ptlf_decode_camera(&o->d, 0, &o->p, NULL, 0, 0);
    return st;
}

/* Open status of the example file, the file freed. */
static ptlf_status example_status(const example *x)
{
    opened o;
    ptlf_status st = open_example(x, &o);
    close_scene(&o);
    return st;
}

/* spec §15.6, the worked example, number for number, through a file. */
static void test_worked_example(void **st)
{
    static const uint32_t sc[9] = {40000, 30000, 30000, 40000, 20000, 20000, 20000, 20000, 30000};
    static const int32_t bi[9] = {10, 128, 128, 100, 128, 128, 128, 128, 128};
    static const uint8_t codes[9] = {200, 150, 140, 180, 130, 120, 135, 126, 160};
    static const uint8_t visb[6] = {1, 0, 1, 1, 1, 1}, chroma[3] = {200, 180, 160};
    example x;
    int32_t L[3] = {20000, 10000, 50000};
    ptlf_relight_setup s;
    ptlf_model_info mi;
    opened o;
    uint8_t out[3];
    int j;
    (void)st;
    memset(&x, 0, sizeof x);
    x.modl[0] = 1;
    x.modl[1] = 9;
    x.modl[2] = 1;
    x.modl[3] = 1;
    for (j = 0; j < 9; j++) {
        p3_put32(x.quan + 8 * j, sc[j]);
        p3_put16(x.quan + 8 * j + 4, (uint32_t)(bi[j] & 0xffff));
        x.lumq[j] = codes[j];
    }
    x.hnrm[0] = 200;
    x.hnrm[1] = 150;
    memcpy(x.visb, visb, 6);
    memcpy(x.chroma, chroma, 3);
    p3_vdir_octahedron(x.vdir);
    x.vdir_len = sizeof x.vdir;
    assert_int_equal(open_example(&x, &o), PTLF_OK);
    assert_int_equal(ptlf_get_model(&o.d, &mi), PTLF_OK);
    assert_int_equal(mi.basis, 1);
    assert_int_equal(mi.coef_count, 9);
    assert_int_equal(mi.direction_count, 6);
    assert_int_equal(mi.vdir_triangle_count, 8);
    assert_int_equal(ptlf_relight_prepare_camera(&o.d, 0, L, &s), PTLF_OK);
    assert_int_equal(s.lx_q14, 5983);
    assert_int_equal(s.ly_q14, 2991);
    assert_int_equal(s.lz_q14, 14956);
    assert_int_equal(s.w[3], 36514);
    assert_int_equal(s.w[8], 22498);
    assert_int_equal(s.omega[0], 4096);
    assert_int_equal(s.omega[1], 2047);
    assert_int_equal(s.omega[2], 10241);
    assert_int_equal(ptlf_relight_rows(&s, &o.p, 0, 1, PTLF_RGB888, out, 3), PTLF_OK);
    assert_int_equal(out[0], 121);
    assert_int_equal(out[1], 109);
    assert_int_equal(out[2], 97);
    close_scene(&o);
    x.hnrm[0] = 20;
    x.hnrm[1] = 10;
    assert_int_equal(open_example(&x, &o), PTLF_OK);
    assert_int_equal(ptlf_relight_prepare_camera(&o.d, 0, L, &s), PTLF_OK);
    assert_int_equal(ptlf_relight_rows(&s, &o.p, 0, 1, PTLF_RGB888, out, 3), PTLF_OK);
    assert_int_equal(out[0] + out[1] + out[2], 0);
    /* the same file in a mode other than §15.5's own: not defined */
    {
        ptlf_mode_params mp;
        ptlf_camera cam;
        ptlf_mode_defaults(&mp);
        assert_int_equal(ptlf_get_camera(&o.d, 0, &cam), PTLF_OK);
        assert_int_equal(ptlf_relight_rows_mode(&s, &cam, &o.p, &mp, 0, 1, PTLF_RGB888, out, 3),
                         PTLF_OK);
        mp.mode = PTLF_MODE_NORMALS;
        assert_int_equal(ptlf_relight_rows_mode(&s, &cam, &o.p, &mp, 0, 1, PTLF_RGB888, out, 3),
                         PTLF_E_UNSUPPORTED);
    }
    close_scene(&o);
    /* the rules, at open */
    x.modl[0] = 2;
    assert_int_equal(example_status(&x), PTLF_E_MODEL); /* P1 */
    x.modl[0] = 1;
    x.modl[1] = 6;
    assert_int_equal(example_status(&x), PTLF_E_MODEL); /* P2 */
    x.modl[1] = 9;
    x.modl[3] = 2;
    assert_int_equal(example_status(&x), PTLF_E_MODEL); /* P4 (no VDIR either) */
    x.modl[3] = 1;
    x.modl[9] = 1;
    assert_int_equal(example_status(&x), PTLF_E_RESERVED);
    x.modl[9] = 0;
    p3_put32(x.quan + 8 * 2, (1u << 27) / 383 + 1); /* 255 + |128| = 383 */
    assert_int_equal(example_status(&x), PTLF_E_CAMERA); /* Q1 */
    p3_put32(x.quan + 8 * 2, 0);
    assert_int_equal(example_status(&x), PTLF_E_CAMERA); /* Q1 */
    p3_put32(x.quan + 8 * 2, 30000);
    p3_put16(x.quan + 8 * 2 + 6, 1);
    assert_int_equal(example_status(&x), PTLF_E_RESERVED); /* QUAN reserved */
    p3_put16(x.quan + 8 * 2 + 6, 0);
    p3_put16(x.vdir + 56 + 2, 2); /* triangle 0 = (0, 2, 2) */
    assert_int_equal(example_status(&x), PTLF_E_LIGHTS); /* V3 */
    p3_put16(x.vdir + 56 + 2, 9);
    assert_int_equal(example_status(&x), PTLF_E_LIGHTS); /* V3 */
    p3_put16(x.vdir + 56, 1);
    p3_put16(x.vdir + 56 + 2, 0); /* (1, 0, 2): clockwise */
    assert_int_equal(example_status(&x), PTLF_E_LIGHTS); /* V4 */
    p3_put16(x.vdir + 56, 0);
    p3_put16(x.vdir + 56 + 2, 1);
    p3_put16(x.vdir + 8, 16000); /* not unit */
    assert_int_equal(example_status(&x), PTLF_E_LIGHTS); /* V2 */
    p3_put16(x.vdir + 8, 16384);
    x.vdir_len = sizeof x.vdir - 1;
    assert_int_equal(example_status(&x), PTLF_E_LIGHTS); /* V1 */
    x.vdir_len = sizeof x.vdir;
    x.modl[2] = 0; /* no horizon: a file without HNRM is valid */
    assert_int_equal(example_status(&x), PTLF_OK);
    x.hnrm_always = 1; /* HNRM planes that MODL does not name: R12 */
    assert_int_equal(example_status(&x), PTLF_E_CHUNK_UNKNOWN);
    x.hnrm_always = 0;
    x.modl[2] = 1;
    assert_int_equal(example_status(&x), PTLF_OK);
}

static void test_strips_and_565(void **st)
{
    static scene s;
    ptlf_relight_setup su;
    int32_t L[3] = {-3000, 12000, 7000};
    uint8_t full[3 * PX], strip[3 * W];
    uint16_t c565[W];
    uint32_t r, i;
    opened o;
    (void)st;
    ts_rng_state = 99;
    scene_random(&s, 1, 1);
    assert_int_equal(open_scene(&o, &s, W, H), PTLF_OK);
    assert_int_equal(ptlf_relight_prepare_camera(&o.d, 0, L, &su), PTLF_OK);
    assert_int_equal(ptlf_relight_rows(&su, &o.p, 0, H, PTLF_RGB888, full, 3 * W), PTLF_OK);
    for (r = 0; r < H; r++) {
        assert_int_equal(ptlf_relight_rows(&su, &o.p, r, 1, PTLF_RGB888, strip, sizeof strip), PTLF_OK);
        assert_memory_equal(strip, full + 3 * W * r, sizeof strip);
        assert_int_equal(ptlf_relight_rows(&su, &o.p, r, 1, PTLF_RGB565, c565, sizeof c565), PTLF_OK);
        for (i = 0; i < W; i++) {
            const uint8_t *c = full + 3 * (W * r + i);
            assert_int_equal(c565[i], (c[0] >> 3) << 11 | (c[1] >> 2) << 5 | (c[2] >> 3));
        }
    }
    assert_int_equal(ptlf_relight_rows(&su, &o.p, H, 1, PTLF_RGB888, strip, sizeof strip),
                     PTLF_E_ARGUMENT);
    assert_int_equal(ptlf_relight_rows(&su, &o.p, 0, 1, PTLF_RGB888, strip, 3 * W - 1),
                     PTLF_E_BUFFER);
    o.p.visibility = NULL;
    assert_int_equal(ptlf_relight_rows(&su, &o.p, 0, 1, PTLF_RGB888, strip, sizeof strip),
                     PTLF_E_ARGUMENT);
    close_scene(&o);
}

/* R10a is a build option now: with PTLF_MODEL=1 (this build) a profile 3
 * header opens past phase A; R6 and R4 still come first. */
static void test_open_profile3(void **st)
{
    FILE *fp = fopen("tests/conformance/valid/v08_lf_noback.ptlf", "rb");
    static uint8_t buf[1 << 20];
    static uint64_t ws[4096 / 8];
    ptlf_decoder d;
    ptlf_limits lim;
    size_t n;
    (void)st;
    assert_non_null(fp);
    n = fread(buf, 1, sizeof buf, fp);
    fclose(fp);
    ptlf_limits_default(&lim);
    lim.use_zstd = 0;
    assert_int_equal(PTLF_OPENS_PROFILE_MODEL, 1);
    assert_int_equal(ptlf_open_memory(&d, buf, n, &lim, ws, sizeof ws), PTLF_OK);
    p3_put32(buf + 20, PTLF_PROFILE_LIGHT_FIELD_MODEL);
    p3_put32(buf + 24, PTLF_FLAG_HAS_DEPTH);
    p3_put32(buf + 60, ptlf_crc32c(0, buf, 60));
    /* v08's LUMF is forbidden in profile 3 (R12, phase B) */
    assert_int_equal(ptlf_open_memory(&d, buf, n, &lim, ws, sizeof ws), PTLF_E_CHUNK_UNKNOWN);
    p3_put32(buf + 24, PTLF_FLAG_HAS_DEPTH | PTLF_FLAG_HAS_BACK); /* R6 first */
    p3_put32(buf + 60, ptlf_crc32c(0, buf, 60));
    assert_int_equal(ptlf_open_memory(&d, buf, n, &lim, ws, sizeof ws), PTLF_E_HEADER);
    buf[60] ^= 1;
    assert_int_equal(ptlf_open_memory(&d, buf, n, &lim, ws, sizeof ws), PTLF_E_HEADER_CRC);
    assert_string_equal(ptlf_status_name(PTLF_E_MODEL), "PTLF_E_MODEL");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_worked_example),
        cmocka_unit_test(test_against_reference),
        cmocka_unit_test(test_strips_and_565),
        cmocka_unit_test(test_open_profile3),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
