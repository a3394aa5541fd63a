/*
 * test_model.c - the encoder's profile 3 model stage (encoder/model/,
 * spec 1.1 §15): the octahedral normal against a decode written here
 * from §15.5's text, rule Q1 and the error of the QUAN choice, the QUAD9
 * fit of exactly quadratic pixels (the basis written here from §15.5's
 * monomials), the VDIR set against V1-V4, the VISB bit layout of §15.4,
 * and the GL visibility pass on a scene whose shadow is known (a square
 * over a base, as test_mesh_render's cast shadow).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "icosphere.h"
#include "model_basis.h"
#include "model_camera.h"
#include "model_fit.h"
#include "model_quant.h"
#include "model_vdir.h"
#include "render_mesh.h"
#include "test_acquire_support.h"

/* §15.5's decode of (cu, cv): the unnormalised cell-centre normal. */
static void oct_decode_spec(int cu, int cv, long n[3])
{
    long U = 2 * cu - 255, V = 2 * cv - 255;
    long aU = U < 0 ? -U : U, aV = V < 0 ? -V : V;
    if (aU + aV <= 255) {
        n[0] = U;
        n[1] = V;
    } else {
        n[0] = (U > 0 ? 1 : -1) * (255 - aV);
        n[1] = (V > 0 ? 1 : -1) * (255 - aU);
    }
    n[2] = 255 - aU - aV;
}

static double urand(void) { return (ts_rand() + 0.5) / 4294967296.0; }

static void random_unit(double v[3])
{
    double z = 2 * urand() - 1, a = 2 * PI * urand(), r = sqrt(1 - z * z);
    v[0] = r * cos(a);
    v[1] = r * sin(a);
    v[2] = z;
}

static void test_oct_round_trip(void **state)
{
    static const double fixed[][3] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0},
                                      {0, -1, 0}, {0.6, 0.8, 0}, {-0.5, 0.5, -0.7071}};
    double worst = 0;
    int t, k, wrong_side = 0, tested = 0;
    uint8_t uv[2];
    (void)state;
    model_oct_encode(fixed[0], uv);
    assert_int_equal(uv[0], 128); /* p = 0: floor(127.5 + 0.5) */
    assert_int_equal(uv[1], 128);
    model_oct_encode(fixed[1], uv); /* the -z pole folds onto the corners */
    {
        long n[3];
        oct_decode_spec(uv[0], uv[1], n);
        assert_true(n[2] < 0 && n[0] == 0 && n[1] == 0);
    }
    for (t = 0; t < 20000; t++) {
        double n[3], d[3], dn, cosang, l[3];
        long c[3];
        if (t < 6)
            memcpy(n, fixed[t], sizeof n);
        else
            random_unit(n);
        dn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (k = 0; k < 3; k++)
            n[k] /= dn;
        model_oct_encode(n, uv);
        oct_decode_spec(uv[0], uv[1], c);
        dn = sqrt((double)(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
        for (k = 0; k < 3; k++)
            d[k] = c[k] / dn;
        cosang = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
        worst = fmax(worst, acos(fmin(1, cosang)));
        /* the horizon test of §15.5 with a light 5 degrees or more away
         * from the true horizon agrees with the true normal */
        random_unit(l);
        {
            double nl = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
            long h = c[0] * lround(l[0] * 16384) + c[1] * lround(l[1] * 16384) +
                     c[2] * lround(l[2] * 16384);
            if (fabs(nl) > sin(5 * PI / 180)) {
                tested++;
                wrong_side += (nl > 0) != (h > 0);
            }
        }
    }
    printf("  octahedral codes: worst angle to the decoded cell centre %.3f "
           "degrees; horizon side wrong for %d of %d lights >= 5 degrees off "
           "it\n", worst * 180 / PI, wrong_side, tested);
    assert_true(worst < 1.0 * PI / 180); /* cells of 2/255 in the octahedron */
    assert_int_equal(wrong_side, 0);
}

static int q1(quant_param q)
{
    long b = q.bias < 0 ? -q.bias : q.bias;
    return q.scale_q24 >= 1 && (double)q.scale_q24 * (255 + b) <= 134217728.0;
}

static void test_quant_q1_and_error(void **state)
{
    static const double spans[][2] = {{0, 1}, {-0.2, 0.05}, {-3, 7},
                                      {-20, 20}, {5, 9}, {-0.001, 0.001},
                                      {0, 0}, {-12, -9}};
    size_t n = 5000, i, s;
    float *v = malloc(n * sizeof *v), *w = malloc(n * sizeof *w);
    (void)state;
    assert_non_null(v);
    assert_non_null(w);
    for (s = 0; s < sizeof spans / sizeof spans[0]; s++) {
        quant_param q, full;
        double e, ef;
        for (i = 0; i < n; i++)
            v[i] = (float)(spans[s][0] + (spans[s][1] - spans[s][0]) * urand());
        memcpy(w, v, n * sizeof *v);
        model_quant_choose(w, n, &q);
        assert_true(q1(q));
        quant_choose(spans[s][0], spans[s][1], &full, NULL, NULL);
        e = model_quant_error(v, n, q);
        ef = model_quant_error(v, n, full);
        /* about as good as the whole span at worst (the samples' own
         * range may round a hair less luckily) */
        assert_true(e <= ef * 1.01 + 1e-12);
    }
    free(v);
    free(w);
}

/* §15.5's nine functions, written from its monomials m0..m8 / 2^14. */
static double basis_spec(int j, const double l[3])
{
    double x = l[0], y = l[1], z = l[2];
    switch (j) {
    case 0: return 1;
    case 1: return x;
    case 2: return y;
    case 3: return z;
    case 4: return x * y;
    case 5: return y * z;
    case 6: return z * x;
    case 7: return x * x - y * y;
    default: return (3 * z * z - 1) / 2;
    }
}

static void test_fit_exact_quadratic(void **state)
{
    icosphere s, dense;
    model_fit f;
    double y[162], a[MODEL_K], c[MODEL_K], nrm[3] = {0.3, -0.2, 0.9};
    float vis[162];
    char err[256];
    uint32_t l;
    int j, trial, lit;
    double worst = 0;
    (void)state;
    assert_int_equal(icosphere_build(2, &s), 0);
    assert_int_equal(icosphere_build(4, &dense), 0);
    assert_int_equal(model_fit_init(&f, (const double(*)[3])s.v, s.vertex_count,
                                    err, sizeof err), 0);
    for (trial = 0; trial < 20; trial++) {
        int expect = 0;
        for (j = 0; j < MODEL_K; j++)
            a[j] = 2 * urand() - 1;
        for (l = 0; l < s.vertex_count; l++) {
            double q = 0, nl = nrm[0] * s.v[l][0] + nrm[1] * s.v[l][1] +
                              nrm[2] * s.v[l][2];
            for (j = 0; j < MODEL_K; j++)
                q += a[j] * basis_spec(j, s.v[l]);
            /* a third of the lit hemisphere in partial or full shadow: the
             * samples carry the shadow, the fit must see through it */
            vis[l] = l % 3 == 0 ? 0.0f : (l % 3 == 1 ? 0.75f : 1.0f);
            y[l] = nl > 0 ? q * vis[l] : 5.0; /* garbage below the horizon */
            expect += nl > 0 && vis[l] > 0.5f;
        }
        lit = model_fit_pixel(&f, y, vis, nrm, c);
        assert_int_equal(lit, expect);
        /* the luminance it predicts over the lit hemisphere (a denser set
         * of directions than the samples) */
        for (l = 0; l < dense.vertex_count; l++) {
            const double *d = dense.v[l];
            double q = 0, p = 0;
            if (nrm[0] * d[0] + nrm[1] * d[1] + nrm[2] * d[2] <= 0.1)
                continue;
            for (j = 0; j < MODEL_K; j++) {
                q += a[j] * basis_spec(j, d);
                p += c[j] * basis_spec(j, d);
            }
            worst = fmax(worst, fabs(p - q));
        }
    }
    printf("  QUAD9 fit of exact quadratics: worst luminance error over the "
           "lit hemisphere %.4g\n", worst);
    /* exact up to the ridge's bias (1e-3 of the mean diagonal: about 1.5%
     * of a unit luminance at worst on a tilted hemisphere of 54 samples) */
    assert_true(worst < 0.025);
    /* no lit sample: zeros; a single one: a (near) constant */
    for (l = 0; l < s.vertex_count; l++)
        vis[l] = 0;
    assert_int_equal(model_fit_pixel(&f, y, vis, nrm, c), 0);
    for (j = 0; j < MODEL_K; j++)
        assert_true(c[j] == 0);
    model_fit_free(&f);
    icosphere_free(&s);
    icosphere_free(&dense);
}

/* V1-V4 of spec §15.3 on the stored integers. */
static void test_vdir_rules(void **state)
{
    static const uint32_t counts[3] = {42, 162, 642};
    model_vdir v;
    char err[256];
    int k;
    (void)state;
    assert_int_equal(model_vdir_init(&v, 100, err, sizeof err), -1);
    assert_non_null(strstr(err, "--vis-dirs"));
    for (k = 0; k < 3; k++) {
        uint32_t i;
        assert_int_equal(model_vdir_init(&v, counts[k], err, sizeof err), 0);
        assert_int_equal(v.count, counts[k]);
        assert_int_equal(v.tri_count, 2 * counts[k] - 4);
        for (i = 0; i < v.count; i++) {
            long long n2 = (long long)v.q14[i][0] * v.q14[i][0] +
                           (long long)v.q14[i][1] * v.q14[i][1] +
                           (long long)v.q14[i][2] * v.q14[i][2];
            assert_true(llabs(n2 - (1ll << 28)) <= (1ll << 18));
        }
        for (i = 0; i < v.tri_count; i++) {
            const int16_t *a = v.q14[v.tri[i][0]], *b = v.q14[v.tri[i][1]],
                          *c = v.q14[v.tri[i][2]];
            long long det = ((long long)a[1] * b[2] - (long long)a[2] * b[1]) * c[0] +
                            ((long long)a[2] * b[0] - (long long)a[0] * b[2]) * c[1] +
                            ((long long)a[0] * b[1] - (long long)a[1] * b[0]) * c[2];
            assert_true(v.tri[i][0] < v.count && v.tri[i][1] < v.count &&
                        v.tri[i][2] < v.count);
            assert_true(det > 0);
        }
        model_vdir_free(&v);
    }
}

/* §15.4's layout: bit i mod 8 of byte d*R*h + j*R + i/8; the camera's
 * bits follow the shadow test above the horizon and the policy below. */
static void test_visb_layout_and_policy(void **state)
{
    model_config cfg;
    model_fit f;
    model_vdir vd;
    model_camera mc;
    const uint32_t w = 13, h = 3, R = 2;
    double light[1][3] = {{0, 0, 1}}, lum[2] = {0.5, 0};
    float vl[1] = {1}, vis[642];
    double nrm[3] = {0, 0, 1};
    char err[256];
    uint32_t d, below = 0;
    int pol;
    (void)state;
    assert_int_equal(model_vdir_init(&vd, 42, err, sizeof err), 0);
    assert_int_equal(model_fit_init(&f, (const double(*)[3])light, 1, err, sizeof err), 0);
    for (d = 0; d < vd.count; d++)
        vis[d] = d % 2 ? 0.9f : 0.1f; /* the shadow test: odd lit */
    for (pol = 0; pol < 3; pol++) {
        model_config_default(&cfg);
        cfg.kind = MODEL_QUAD9;
        cfg.vis_dirs = 42;
        cfg.below = (model_below)pol;
        assert_int_equal(model_camera_init(&mc, &cfg, &f, &vd, w, h, err, sizeof err), 0);
        model_camera_clear(&mc);
        model_camera_pixel(&mc, 2 * w + 11, lum, vl, nrm, vis, 1);
        assert_int_equal(mc.visb_size, vd.count * R * h);
        below = 0;
        for (d = 0; d < vd.count; d++) {
            size_t at = (size_t)d * R * h + 2 * R + 1;
            int bit = mc.visb[at] >> 3 & 1, want;
            int under = vd.dir[d][2] <= 0;
            size_t b;
            below += (uint32_t)under;
            want = under ? (pol == MODEL_BELOW_LIT      ? 1
                            : pol == MODEL_BELOW_SHADOW ? 0
                                                        : (int)(d % 2))
                         : (int)(d % 2);
            assert_int_equal(bit, want);
            /* every other bit of the plane is 0 */
            for (b = 0; b < R * h; b++)
                if (d * R * h + b != at)
                    assert_int_equal(mc.visb[d * R * h + b], 0);
            assert_int_equal(mc.visb[at] & ~(1u << 3), 0);
        }
        assert_true(below > 10);
        /* the camera-facing normal's code */
        assert_int_equal(mc.hnrm[2 * w + 11], 128);
        assert_int_equal(mc.hnrm[mc.px + 2 * w + 11], 128);
        model_camera_free(&mc);
    }
    model_fit_free(&f);
    model_vdir_free(&vd);
}

/* A uniform white texture. */
static void flat_material(material *mat)
{
    size_t i, px = 16;
    memset(mat, 0, sizeof *mat);
    mat->width = mat->height = 4;
    mat->coef = calloc(6 * px, sizeof(float));
    mat->chroma = malloc(3 * px * sizeof(float));
    for (i = 0; i < px; i++)
        mat->coef[5 * px + i] = 0.8f;
    for (i = 0; i < 3 * px; i++)
        mat->chroma[i] = 1;
}

#define W 96

/* Base [-1,1]^2 at z = 0, occluder [-0.3,0.3]^2 at z = 0.5: along the
 * direction (1, 0, 1)/sqrt 2 the occluder's shadow on the base is the
 * square shifted by -0.5 in x; straight up it is the square itself; from
 * below (0, 0, -1) the base hides the occluder and, the test point being
 * offset along the normal, shadows itself (so the shadow test alone
 * says "shadowed" under a surface's horizon). */
static void test_visibility_pass(void **state)
{
    static float vis[3 * W * W], pos[3 * W * W], dist[W * W];
    static const double dirs[3][3] = {{0.70710678, 0, 0.70710678}, {0, 0, 1}, {0, 0, -1}};
    static const double off[2] = {-0.5, 0};
    render_session s;
    gl_ptm_options o;
    gl_view v;
    mesh m;
    material mat;
    char err[2048];
    double eye[3] = {0, 0, 3.5}, target[3] = {0, 0, 0}, up[3] = {0, 1, 0};
    uint32_t q;
    size_t in = 0, in_dark = 0, out = 0, out_lit = 0, occ = 0, occ_lit = 0,
           below_base = 0, below_base_lit = 0, below_occ = 0, below_occ_dark = 0;
    int d;
    (void)state;
    ta_env();
    flat_material(&mat);
    assert_int_equal(ta_occluder_scene(&m, err, sizeof err), 0);
    gl_ptm_options_default(&o);
    o.shadow_size = 512;
    assert_int_equal(render_session_init(&s, &m, &mat, &o, 2, err, sizeof err), 0);
    assert_int_equal(gl_view_look_at(&v, eye, target, up, 40, W, W, 1.5), 0);
    assert_int_equal(gl_ptm_set_view(s.gl, &v, err, sizeof err), 0);
    assert_int_equal(gl_ptm_read_geometry(s.gl, dist, NULL, pos, err, sizeof err), 0);
    assert_int_equal(gl_ptm_visibility(s.gl, dirs, 3, vis, err, sizeof err), 0);
    for (q = 0; q < W * W; q++) {
        double x = pos[q], y = pos[W * W + q], z = pos[2 * W * W + q];
        if (!(dist[q] > 0) || fabs(x) > 0.95 || fabs(y) > 0.95)
            continue;
        if (z > 0.25) { /* the occluder: nothing above it */
            if (fabs(x) < 0.27 && fabs(y) < 0.27) {
                occ++;
                occ_lit += vis[q] > 0.5f && vis[W * W + q] > 0.5f;
                below_occ++;
                below_occ_dark += vis[2 * W * W + q] < 0.5f;
            }
            continue;
        }
        below_base++;
        below_base_lit += vis[2 * W * W + q] < 0.5f;
        for (d = 0; d < 2; d++) {
            double sx = x - off[d];
            const float *p = vis + (size_t)d * W * W;
            if (fabs(sx) < 0.27 && fabs(y) < 0.27) {
                in++;
                in_dark += p[q] < 0.5f;
            } else if (fabs(sx) > 0.33 || fabs(y) > 0.33) {
                out++;
                out_lit += p[q] > 0.5f;
            }
        }
    }
    printf("  visibility pass: %zu/%zu base pixels in the known shadows "
           "shadowed, %zu/%zu outside lit, occluder lit %zu/%zu; from below "
           "the base %zu/%zu shadowed, the occluder %zu/%zu shadowed\n",
           in_dark, in, out_lit, out, occ_lit, occ, below_base_lit, below_base,
           below_occ_dark, below_occ);
    assert_true(in > 200 && out > 1000 && occ > 100);
    assert_int_equal(in_dark, in);
    assert_int_equal(out_lit, out);
    assert_int_equal(occ_lit, occ);
    assert_int_equal(below_base_lit, below_base);
    assert_int_equal(below_occ_dark, below_occ);
    render_session_free(&s);
    mesh_free(&m);
    material_free(&mat);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_oct_round_trip),
        cmocka_unit_test(test_quant_q1_and_error),
        cmocka_unit_test(test_fit_exact_quadratic),
        cmocka_unit_test(test_vdir_rules),
        cmocka_unit_test(test_visb_layout_and_policy),
        cmocka_unit_test(test_visibility_pass),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
