/*
 * test_ptm_fit.c - the SVD fit of ptm_fit.c: luminances rendered from
 * known polynomials are recovered, for one light set and for front/back
 * hemisphere sets; degenerate light sets are refused with a message.
 * The relit fit keeps coefficients inside the format for any light count.
 * End to end (synth_run, the writer, the runtime): relighting a camera of
 * the built-in scene with an acquisition light matches the float PTM
 * model closely and the float rendering as well as a PTM can; depth
 * codes put the surface where it is.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "icosphere.h"
#include "ptm_fit.h"
#include "ptm_fit_relit.h"
#include "quantize.h"
#include "scene_builtin.h"
#include "test_support.h"

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

static void random_poly(double c[6])
{
    int k;
    for (k = 0; k < 6; k++)
        c[k] = urand() * 4 - 2;
}

/* Largest coefficient error over many pixels for lights of icosphere
 * levels 0..2 (12, 42, 162 lights): exact data, so round-off only. */
static void test_recover_single(void **st)
{
    int lvl;
    (void)st;
    for (lvl = 0; lvl <= 2; lvl++) {
        icosphere s;
        ptm_fit f;
        char err[256];
        double *lum, worst = 0;
        uint32_t i;
        int p, k;
        assert_int_equal(icosphere_build(lvl, &s), 0);
        if (ptm_fit_init(&f, (const double(*)[3])s.v, s.vertex_count, NULL,
                         err, sizeof err) != 0)
            fail_msg("%s", err);
        assert_int_equal(f.used, s.vertex_count);
        assert_true(f.cond > 1 && f.cond < 20);
        lum = malloc(s.vertex_count * sizeof *lum);
        for (p = 0; p < 1000; p++) {
            double c[6], got[6];
            random_poly(c);
            for (i = 0; i < s.vertex_count; i++)
                lum[i] = ptm_eval(c, s.v[i][0], s.v[i][1]);
            ptm_fit_apply(&f, lum, got);
            for (k = 0; k < 6; k++)
                if (fabs(got[k] - c[k]) > worst)
                    worst = fabs(got[k] - c[k]);
        }
        assert_true(worst < 1e-9);
        free(lum);
        ptm_fit_free(&f);
        icosphere_free(&s);
    }
}

/* Different polynomials in front (lz > 0) and back (lz < 0); margin 0 and
 * random lights (none at lz = 0), so each hemisphere's own data is exact. */
static void test_recover_hemispheres(void **st)
{
    enum { N = 80 };
    double dir[N][3], lum[N];
    ptm_hemi_fit h;
    char err[256];
    double worst = 0;
    int i, p, k;
    (void)st;
    for (i = 0; i < N; i++) {
        double z = urand() * 2 - 1, a = urand() * 6.283185307179586,
               r = sqrt(1 - z * z);
        if (fabs(z) < 1e-3)
            z = 0.5;
        dir[i][0] = r * cos(a);
        dir[i][1] = r * sin(a);
        dir[i][2] = z;
    }
    if (ptm_hemi_init(&h, (const double(*)[3])dir, N, 0.0, err, sizeof err))
        fail_msg("%s", err);
    assert_int_equal(h.front_count + h.back_count, N);
    for (i = 0; i < N; i++)
        assert_int_equal(h.use[i], dir[i][2] >= 0 ? 1 : 2);
    for (p = 0; p < 500; p++) {
        double cf[6], cb[6], gf[6], gb[6];
        random_poly(cf);
        random_poly(cb);
        for (i = 0; i < N; i++)
            lum[i] = dir[i][2] >= 0 ? ptm_eval(cf, dir[i][0], dir[i][1])
                                    : ptm_eval(cb, dir[i][0], dir[i][1]);
        ptm_hemi_apply(&h, lum, gf, gb);
        for (k = 0; k < 6; k++) {
            worst = fmax(worst, fabs(gf[k] - cf[k]));
            worst = fmax(worst, fabs(gb[k] - cb[k]));
        }
    }
    assert_true(worst < 1e-9);
    ptm_hemi_free(&h);
}

/* The seam margin shares lights: with the default margin every icosphere
 * light set used by synth splits into two well-conditioned halves. */
static void test_seam_sharing(void **st)
{
    int lvl;
    (void)st;
    for (lvl = 0; lvl <= 2; lvl++) {
        icosphere s;
        ptm_hemi_fit h;
        char err[256];
        uint32_t i, shared = 0;
        assert_int_equal(icosphere_build(lvl, &s), 0);
        if (ptm_hemi_init(&h, (const double(*)[3])s.v, s.vertex_count,
                          PTM_FIT_SEAM_MARGIN, err, sizeof err))
            fail_msg("%s", err);
        for (i = 0; i < s.vertex_count; i++) {
            double z = s.v[i][2];
            assert_int_equal(h.use[i], (z >= -0.2 ? 1 : 0) | (z <= 0.2 ? 2 : 0));
            shared += h.use[i] == 3;
        }
        assert_true(shared > 0);
        assert_true(h.front_count >= 6 && h.back_count >= 6);
        assert_true(h.front.cond < 20 && h.back.cond < 20);
        ptm_hemi_free(&h);
        icosphere_free(&s);
    }
}

/* The relit fit (acquisition's) keeps every coefficient plane
 * quantisable without clamping (rule C5 allows about hi + 2|lo| <= 8 for
 * a plane of both signs, quantize.h) however few lights light a pixel:
 * random Lambert pixels (any normal, albedo 0.2 .. 1) in the cast shadow
 * of a random half-space, on 12, 42 and 162 icosphere lights. (The fixed
 * ridge alone let 162-light fits reach |a| = 8.5 here, and planes of real
 * acquisitions clamped: the whole plane then loses precision.) */
static void test_relit_bounded(void **st)
{
    int lvl;
    (void)st;
    for (lvl = 0; lvl <= 2; lvl++) {
        icosphere s;
        ptm_relit_fit f;
        quant_range r[12];
        char err[256];
        double *lum, *work, worst = 0;
        int t, k, clamped = 0;
        assert_int_equal(icosphere_build(lvl, &s), 0);
        if (ptm_relit_init(&f, (const double(*)[3])s.v, s.vertex_count, 0.15,
                           PTM_FIT_SEAM_MARGIN, PTM_RELIT_SEAM_WEIGHT, err,
                           sizeof err))
            fail_msg("%s", err);
        lum = malloc(s.vertex_count * sizeof *lum);
        work = malloc(PTM_RELIT_WORK(s.vertex_count) * sizeof *work);
        assert_non_null(lum);
        assert_non_null(work);
        for (k = 0; k < 12; k++)
            quant_range_init(&r[k]);
        for (t = 0; t < 20000; t++) {
            double n[3], sh[3], c, albedo, nn, fb[12];
            uint32_t i;
            for (k = 0; k < 3; k++) {
                n[k] = urand() * 2 - 1;
                sh[k] = urand() * 2 - 1;
            }
            nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            for (k = 0; k < 3; k++)
                n[k] /= nn;
            c = urand() * 1.6 - 0.8;
            albedo = 0.2 + 0.8 * urand();
            for (i = 0; i < s.vertex_count; i++) {
                const double *l = s.v[i];
                double d = n[0] * l[0] + n[1] * l[1] + n[2] * l[2],
                       e = sh[0] * l[0] + sh[1] * l[1] + sh[2] * l[2];
                lum[i] = d > 0 && e > c ? albedo * d : 0;
            }
            ptm_relit_apply(&f, lum, fb, fb + 6, work);
            for (k = 0; k < 12; k++) {
                quant_range_add(&r[k], fb[k]);
                worst = fmax(worst, fabs(fb[k]));
            }
        }
        for (k = 0; k < 12; k++) {
            quant_param q;
            clamped += quant_choose(r[k].lo, r[k].hi, &q, NULL, NULL);
        }
        printf("relit fit, %u lights: largest |coefficient| %.2f, %d of 12 "
               "planes clamped\n", s.vertex_count, worst, clamped);
        assert_int_equal(clamped, 0);
        free(lum);
        free(work);
        ptm_relit_free(&f);
        icosphere_free(&s);
    }
}

static void test_refuse_degenerate(void **st)
{
    double ring[16][3], five[5][3], q[16][3];
    ptm_fit f;
    ptm_hemi_fit h;
    char err[256];
    icosphere s;
    uint32_t i;
    (void)st;
    /* Lights on one circle: x^2 + y^2 is constant, rank 5. */
    for (i = 0; i < 16; i++) {
        double a = i * 6.283185307179586 / 16;
        ring[i][0] = 0.8 * cos(a);
        ring[i][1] = 0.8 * sin(a);
        ring[i][2] = 0.6;
        /* the same ring rounded to q14: no longer exactly rank 5, but
         * hopelessly ill-conditioned */
        q[i][0] = round(cos(a) * 16384) / 16384;
        q[i][1] = round(sin(a) * 16384) / 16384;
        q[i][2] = 0;
    }
    err[0] = 0;
    assert_int_equal(ptm_fit_init(&f, (const double(*)[3])ring, 16, NULL,
                                  err, sizeof err), -1);
    assert_non_null(strstr(err, "rank 5 < 6"));
    assert_null(f.pinv);
    assert_int_equal(ptm_fit_init(&f, (const double(*)[3])q, 16, NULL, err,
                                  sizeof err), -1);
    assert_non_null(strstr(err, "ill-conditioned"));
    /* Too few lights. */
    for (i = 0; i < 5; i++) {
        five[i][0] = urand() - 0.5;
        five[i][1] = urand() - 0.5;
        five[i][2] = 0.5;
    }
    assert_int_equal(ptm_fit_init(&f, (const double(*)[3])five, 5, NULL, err,
                                  sizeof err), -1);
    assert_non_null(strstr(err, "at least 6"));
    /* A mask leaving fewer than 6. */
    assert_int_equal(icosphere_build(1, &s), 0);
    {
        uint8_t mask[42] = {1, 1, 1, 1, 1};
        assert_int_equal(ptm_fit_init(&f, (const double(*)[3])s.v, 42, mask,
                                      err, sizeof err), -1);
    }
    /* Hemisphere split of an all-front light set: the back is empty. */
    {
        double front[42][3];
        uint32_t n = 0;
        for (i = 0; i < s.vertex_count; i++)
            if (s.v[i][2] > 0.3)
                memcpy(front[n++], s.v[i], sizeof front[0]);
        assert_int_equal(ptm_hemi_init(&h, (const double(*)[3])front, n,
                                       0.2, err, sizeof err), -1);
        assert_non_null(strstr(err, "back hemisphere"));
        assert_null(h.use);
    }
    icosphere_free(&s);
}

/* ---- End to end on the built-in scene ---- */

static synth_config e2e_cfg;
static synth_rig e2e_rig;
static uint8_t *e2e_data;
static size_t e2e_size;
static ts_decoder e2e_dec;

static int e2e_setup(void **st)
{
    char err[512];
    synth_stats s;
    (void)st;
    synth_config_default(&e2e_cfg);
    e2e_cfg.model.kind = MODEL_PAPER; /* this file's subject: the PTM fit */
    e2e_cfg.size = 48;
    e2e_cfg.threads = 2;
    e2e_data = ts_synth(&e2e_cfg, "synth", &s, &e2e_size);
    if (!e2e_data || e2e_size != s.file_size)
        return -1;
    if (ts_open(&e2e_dec, e2e_data, e2e_size) != PTLF_OK)
        return -1;
    if (synth_rig_init(&e2e_rig, &e2e_cfg, err, sizeof err) != 0)
        return -1;
    printf("synth 12x42 at 48: %zu bytes, fit RMS %.2f luminance bytes "
           "(%.2f before quantisation)\n",
           e2e_size, s.rms_quant, s.rms_fit);
    return 0;
}

static int e2e_teardown(void **st)
{
    (void)st;
    ts_close(&e2e_dec);
    free(e2e_data);
    synth_rig_free(&e2e_rig);
    return 0;
}

static double psnr(double se, double n)
{
    return se == 0 ? 99.0 : 10 * log10(255.0 * 255.0 * n / se);
}

/* Relight every camera for every acquisition light with the runtime and
 * compare on foreground pixels (a) with the float PTM model (fit before
 * quantisation, colour = L * chroma), which checks quantisation, the
 * writer and the runtime: > 40 dB; (b) with the float rendering, which
 * measures how well a biquadratic PTM captures the scene: > 27 dB over
 * all images, > 22 dB for the worst single image. */
static void test_relight_psnr(void **st)
{
    const synth_rig *r = &e2e_rig;
    uint32_t w = r->size, c, l, i, j;
    size_t px = (size_t)w * w, bs;
    uint32_t nl = r->light_count;
    uint8_t *out = malloc(3 * px), *mask = malloc(px);
    double *lum = malloc(nl * sizeof *lum);
    double (*coef)[12] = malloc(px * sizeof *coef);
    uint8_t (*chroma)[3] = malloc(px * sizeof *chroma);
    double (*ref)[3] = malloc(px * nl * sizeof *ref); /* pixel-major */
    double se_model = 0, se_ref = 0, n_all = 0, worst_ref = 99, worst_model = 99;
    (void)st;
    assert_non_null(out);
    assert_non_null(ref);
    for (c = 0; c < r->camera_count; c++) {
        ptlf_camera cam;
        ptlf_planes pl;
        uint8_t *buf;
        assert_int_equal(ptlf_get_camera(&e2e_dec.d, c, &cam), PTLF_OK);
        assert_int_equal(ptlf_camera_buffer_size(&e2e_dec.d, c, &bs), PTLF_OK);
        buf = malloc(bs);
        assert_int_equal(ptlf_decode_camera(&e2e_dec.d, c, &pl, buf, bs, 0),
                         PTLF_OK);
        for (j = 0; j < w; j++)
            for (i = 0; i < w; i++) {
                size_t q = (size_t)j * w + i;
                double t;
                int fg = synth_fit_pixel(r, c, i, j, lum, coef[q], coef[q] + 6,
                                         chroma[q], &t);
                mask[q] = (uint8_t)fg;
                assert_int_equal(synth_render_lights(r, c, i, j,
                                                     (const double(*)[3])r->light,
                                                     nl, ref + q * nl), fg);
                if (fg) {
                    int k;
                    for (k = 0; k < 3; k++)
                        assert_int_equal(pl.chroma[k * px + q], chroma[q][k]);
                }
            }
        for (l = 0; l < nl; l++) {
            int32_t L[3] = {r->lght[l].dir_q14[0], r->lght[l].dir_q14[1],
                            r->lght[l].dir_q14[2]};
            ptlf_relight_setup rs;
            double sm = 0, sr = 0, n = 0;
            assert_int_equal(ptlf_relight_prepare(&cam, 1, r->tau_q14, L, &rs),
                             PTLF_OK);
            assert_int_equal(ptlf_relight_rows(&rs, &pl, 0, w, PTLF_RGB888, out,
                                               3 * (size_t)w), PTLF_OK);
            for (i = 0; i < px; i++) {
                double lm;
                int k;
                if (!mask[i])
                    continue;
                lm = synth_model_lum(r, r->light[l][0], r->light[l][1],
                                     r->light[l][2], coef[i], coef[i] + 6);
                for (k = 0; k < 3; k++) {
                    double v = floor(lm * chroma[i][k] + 0.5), d;
                    double rv = floor(ref[i * nl + l][k] * 255 + 0.5);
                    v = v > 255 ? 255 : v;
                    rv = rv < 0 ? 0 : (rv > 255 ? 255 : rv);
                    d = out[3 * i + k] - v;
                    sm += d * d;
                    d = out[3 * i + k] - rv;
                    sr += d * d;
                    n++;
                }
            }
            se_model += sm;
            se_ref += sr;
            n_all += n;
            worst_model = fmin(worst_model, psnr(sm, n));
            worst_ref = fmin(worst_ref, psnr(sr, n));
        }
        free(buf);
    }
    printf("relight vs float PTM model: %.2f dB (worst image %.2f dB)\n",
           psnr(se_model, n_all), worst_model);
    printf("relight vs float rendering: %.2f dB (worst image %.2f dB), "
           "%u cameras x %u lights\n",
           psnr(se_ref, n_all), worst_ref, r->camera_count, r->light_count);
    assert_true(psnr(se_model, n_all) > 40);
    assert_true(worst_model > 35);
    assert_true(psnr(se_ref, n_all) > 27);
    assert_true(worst_ref > 22);
    free(out);
    free(ref);
    free(mask);
    free(lum);
    free(coef);
    free(chroma);
}

/* The container's globals are the rig's, and every depth code puts its
 * point on the object's surface (spec §8.3): |X| = R + h(X/|X|). */
static void test_synth_geometry(void **st)
{
    const synth_rig *r = &e2e_rig;
    ptlf_info in;
    uint32_t c, l, i, j, w = r->size;
    size_t px = (size_t)w * w, bs;
    double worst = 0;
    (void)st;
    assert_int_equal(ptlf_get_info(&e2e_dec.d, &in), PTLF_OK);
    assert_int_equal(in.camera_count, 12);
    assert_int_equal(in.light_count, 42);
    assert_int_equal(in.triangle_count, 20);
    assert_int_equal(in.flags, PTLF_FLAG_HAS_BACK | PTLF_FLAG_HAS_DEPTH);
    assert_int_equal(in.tau_q14, r->tau_q14);
    for (l = 0; l < in.light_count; l++) {
        int16_t d[3];
        uint8_t use;
        assert_int_equal(ptlf_get_light(&e2e_dec.d, l, d, &use), PTLF_OK);
        assert_memory_equal(d, r->lght[l].dir_q14, sizeof d);
        assert_int_equal(use, r->relit.use[l]);
    }
    for (c = 0; c < in.camera_count; c++) {
        ptlf_camera cam;
        ptlf_planes pl;
        uint8_t *buf;
        double near, far, ctr[3], ax[3][3];
        int k;
        assert_int_equal(ptlf_get_camera(&e2e_dec.d, c, &cam), PTLF_OK);
        near = cam.depth_near_q16 / 65536.0;
        far = cam.depth_far_q16 / 65536.0;
        for (k = 0; k < 3; k++) {
            int a;
            ctr[k] = cam.position_q16[k] / 65536.0;
            for (a = 0; a < 3; a++)
                ax[a][k] = cam.axis_q30[a][k] / 1073741824.0;
        }
        assert_int_equal(ptlf_camera_buffer_size(&e2e_dec.d, c, &bs), PTLF_OK);
        buf = malloc(bs);
        assert_int_equal(ptlf_decode_camera(&e2e_dec.d, c, &pl, buf, bs, 0),
                         PTLF_OK);
        for (j = 0; j < w; j++)
            for (i = 0; i < w; i++) {
                size_t q = (size_t)j * w + i;
                unsigned code = pl.depth_le[2 * q] | pl.depth_le[2 * q + 1] << 8;
                double s = 2.0 * (i + 0.5) / w - 1, tt = 1 - 2.0 * (j + 0.5) / w;
                double e = cam.extent_q16 / 65536.0, u = e * s, v = e * tt;
                double r2 = u * u + v * v, dc[3], X[3], rad, n[3], t;
                double rgb[3];
                int fg = synth_render_pixel(r, c, i, j, r->light[0], rgb);
                assert_int_equal(code == PTLF_DEPTH_NONE, !fg);
                if (!fg) {
                    for (k = 0; k < 6; k++)
                        assert_int_equal(pl.lum_front[k * px + q], 0);
                    continue;
                }
                assert_true(r2 < 1);
                dc[0] = 2 * u / (1 + r2);
                dc[1] = 2 * v / (1 + r2);
                dc[2] = -(1 - r2) / (1 + r2);
                t = near + (far - near) * code / 65534.0;
                for (k = 0; k < 3; k++)
                    X[k] = ctr[k] + t * (dc[0] * ax[0][k] + dc[1] * ax[1][k] +
                                         dc[2] * ax[2][k]);
                rad = sqrt(X[0] * X[0] + X[1] * X[1] + X[2] * X[2]);
                for (k = 0; k < 3; k++)
                    n[k] = X[k] / rad;
                worst = fmax(worst, fabs(rad - SCENE_RADIUS - scene_height(n, NULL)));
            }
        free(buf);
    }
    printf("depth: largest |surface residual| %.2e world units\n", worst);
    /* depth step (far-near)/65534 ~ 2.4e-5, times the surface slope */
    assert_true(worst < 1e-4);
}

int main(void)
{
    const struct CMUnitTest e2e[] = {
        cmocka_unit_test(test_synth_geometry),
        cmocka_unit_test(test_relight_psnr),
    };
    int rc;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_recover_single),
        cmocka_unit_test(test_recover_hemispheres),
        cmocka_unit_test(test_seam_sharing),
        cmocka_unit_test(test_refuse_degenerate),
        cmocka_unit_test(test_relit_bounded),
    };
    rc = cmocka_run_group_tests(tests, NULL, NULL);
    return rc | cmocka_run_group_tests_name("synth end to end", e2e, e2e_setup,
                                            e2e_teardown);
}
