/*
 * test_acquire_relight.c - a camera of an acquired light field, relit by
 * the runtime (ptlf_relight_prepare/rows) under one of the acquisition
 * lights, against the 3D PTM renderer's direct render of the same camera
 * and light: the difference is the PTM fit (a biquadratic cannot follow
 * attached and cast shadows, paper §3.2) plus 8-bit quantisation. Both
 * models: the default QUAD9 (profile 3: horizon and visibility bits follow
 * the shadows) and the paper's (profile 1), the same rig, each file's
 * layout checked for its profile and its relit cameras against the render;
 * QUAD9 must be the closer of the two.
 *
 * Built-in torus and brick texture (64x64 texels), 12 cameras, 42 lights,
 * 128x128 images.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "png_out.h"
#include "test_acquire_support.h"

#define SIZE 128

typedef struct fixture {
    mesh m;
    material mat;
    acquire_config cfg;
    acquire_stats st;
    char path[256];
} fixture;

static fixture fxs[2]; /* 0: the default (QUAD9), 1: --model paper */
#define fx fxs[which]
static int which;
static double mean_psnr[2];

static int setup_one(int w)
{
    char err[2048];
    which = w;
    ta_env();
    if (mesh_builtin_scene(&fx.m, err, sizeof err) ||
        material_procedural(64, &fx.mat, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    acquire_config_default(&fx.cfg);
    if (w == 1)
        fx.cfg.model.kind = MODEL_PAPER;
    fx.cfg.cameras = 12;
    fx.cfg.lights = 42;
    fx.cfg.size = SIZE;
    fx.cfg.threads = 2;
    ts_temp_path(fx.path, sizeof fx.path, w ? "acq-relight-paper" : "acq-relight");
    if (acquire_run(&fx.m, &fx.mat, &fx.cfg, fx.path, &fx.st, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    printf("  acquired 12x42 at %d (%s): %llu bytes, fit rms %.2f, quantised %.2f "
           "(luminance bytes), %.1f s\n", SIZE, model_kind_name(fx.cfg.model.kind),
           (unsigned long long)fx.st.file_size, fx.st.rms_fit, fx.st.rms_quant,
           fx.st.seconds);
    return 0;
}

static int setup(void **state)
{
    (void)state;
    return setup_one(0) || setup_one(1) ? -1 : 0;
}

static int teardown(void **state)
{
    (void)state;
    for (which = 0; which < 2; which++) {
        unlink(fx.path);
        mesh_free(&fx.m);
        material_free(&fx.mat);
    }
    return 0;
}

/* Relit container vs direct render for cameras 0 and 7 and lights of the
 * front, the seam band and the back. */
static void relit_matches_direct_render(void)
{
    static uint8_t relit[SIZE * SIZE * 3], direct[SIZE * SIZE * 3],
        mask[SIZE * SIZE];
    static float rgbf[SIZE * SIZE * 3];
    const uint32_t cams[2] = {0, 7};
    ta_file f;
    acq_rig rig;
    render_session rs;
    gl_ptm_options go = fx.cfg.gl;
    char err[2048];
    double worst = 99, sum_mse = 0, cls_mse[3] = {0, 0, 0};
    int ncmp = 0, ci, cls_n[3] = {0, 0, 0};
    printf("  %s:\n", model_kind_name(fx.cfg.model.kind));
    assert_int_equal(ta_open(&f, fx.path), 0);
    assert_int_equal(acq_rig_init(&rig, &fx.cfg, 1.0001 + 1e-6, err, sizeof err), 0);
    go.shadow_size = 256; /* what acquire_run uses at this size */
    assert_int_equal(render_session_init(&rs, &fx.m, &fx.mat, &go, 2, err,
                                         sizeof err), 0);
    for (ci = 0; ci < 2; ci++) {
        uint32_t c = cams[ci], i;
        gl_view v;
        size_t q, fg = 0;
        assert_int_equal(ta_camera(&f, c), 0);
        for (q = 0; q < SIZE * SIZE; q++) {
            mask[q] = ta_depth(&f, q) != PTLF_DEPTH_NONE;
            fg += mask[q];
        }
        assert_true(fg > SIZE * SIZE / 5);
        acq_rig_view(&rig, c, &v);
        for (i = 0; i < rig.light_count; i++) {
            double lw[3], rms = 0, p;
            const double *l = rig.light[i];
            /* lights of the front, of the seam band, of the back */
            if (!(l[2] > 0.8 || (fabs(l[2]) < 0.15 && i % 3 == 0) || l[2] < -0.8))
                continue;
            acq_rig_light_world(&rig, c, i, lw);
            assert_int_equal(render_session_view(&rs, &v, lw, rgbf, err,
                                                 sizeof err), 0);
            render_to_rgb8(rgbf, SIZE * SIZE, direct);
            assert_int_equal(ta_relight(&f, l, relit), 0);
            p = ta_psnr(relit, direct, mask, SIZE * SIZE, &rms);
            printf("  camera %2u light %2u (%+.2f %+.2f %+.2f): PSNR %.1f dB "
                   "(rms %.2f)\n", c, i, l[0], l[1], l[2], p, rms);
            if (p < worst)
                worst = p;
            sum_mse += rms * rms;
            ncmp++;
            {
                int cl = l[2] > 0.15 ? 0 : (l[2] < -0.15 ? 2 : 1);
                cls_mse[cl] += rms * rms;
                cls_n[cl]++;
            }
            assert_true(p > 20.0);
            if (getenv("PTLF_TEST_DUMP")) {
                char nm[64];
                snprintf(nm, sizeof nm, "/tmp/relit_c%u_l%u.png", c, i);
                png_write_rgb(nm, relit, SIZE, SIZE, err, sizeof err);
                snprintf(nm, sizeof nm, "/tmp/direct_c%u_l%u.png", c, i);
                png_write_rgb(nm, direct, SIZE, SIZE, err, sizeof err);
            }
        }
    }
    printf("  worst PSNR %.1f dB, mean over %d views %.1f dB (front lights "
           "%.1f, seam band %.1f, back %.1f)\n", worst, ncmp,
           10 * log10(255.0 * 255.0 / (sum_mse / ncmp)),
           10 * log10(255.0 * 255.0 / (cls_mse[0] / cls_n[0])),
           10 * log10(255.0 * 255.0 / (cls_mse[1] / cls_n[1])),
           10 * log10(255.0 * 255.0 / (cls_mse[2] / cls_n[2])));
    mean_psnr[which] = 10 * log10(255.0 * 255.0 / (sum_mse / ncmp));
    render_session_free(&rs);
    acq_rig_free(&rig);
    ta_close(&f);
}

static void test_relit_matches_direct_render(void **state)
{
    (void)state;
    for (which = 0; which < 2; which++)
        relit_matches_direct_render();
    /* the model beyond the paper's must be the better one at its own
     * acquisition lights (measured: see the printout) */
    assert_true(mean_psnr[0] > mean_psnr[1] + 3);
}

/* The container says what was rendered: records, topology, lights. */
static void container_layout(void)
{
    ta_file f;
    acq_rig rig;
    char err[1024], key[256];
    uint8_t val[4096];
    uint32_t i, kl, vl;
    int found = 0, paper = fx.cfg.model.kind == MODEL_PAPER;
    assert_int_equal(ta_open(&f, fx.path), 0);
    assert_int_equal(ptlf_verify(&f.td.d), PTLF_OK);
    assert_int_equal(f.info.profile, paper ? PTLF_PROFILE_LIGHT_FIELD
                                           : PTLF_PROFILE_LIGHT_FIELD_MODEL);
    assert_int_equal(f.info.flags, paper ? PTLF_FLAG_HAS_BACK | PTLF_FLAG_HAS_DEPTH
                                         : PTLF_FLAG_HAS_DEPTH);
    assert_int_equal(f.info.camera_count, 12);
    assert_int_equal(f.info.light_count, 42);
    assert_int_equal(f.info.triangle_count, 20);
    /* profile 3 is front-only: tau 0 (spec 1.1 §15) */
    assert_int_equal(f.info.tau_q14, paper ? (uint16_t)lround(ACQ_TAU * 16384) : 0);
    assert_int_equal(acq_rig_init(&rig, &fx.cfg, 1.0001 + 1e-6, err, sizeof err), 0);
    for (i = 0; i < 12; i++) {
        ptlf_camera c;
        int a;
        assert_int_equal(ptlf_get_camera(&f.td.d, i, &c), PTLF_OK);
        assert_int_equal(c.projection, PTLF_PROJ_PARABOLIC);
        assert_int_equal(c.width, SIZE);
        for (a = 0; a < 3; a++) {
            /* axis z from the object towards the camera (spec §8.1) */
            assert_true(fabs(c.axis_q30[2][a] / 1073741824.0 -
                             c.position_q16[a] / 65536.0 / ACQ_CAMERA_RADIUS) < 1e-4);
        }
    }
    for (i = 0; i < f.info.meta_count; i++) {
        assert_int_equal(ptlf_get_meta(&f.td.d, i, key, sizeof key, val,
                                       sizeof val, &kl, &vl), PTLF_OK);
        if (!strcmp(key, "x-mesh-transform"))
            found = 1;
    }
    assert_true(found);
    acq_rig_free(&rig);
    ta_close(&f);
}

static void test_container_layout(void **state)
{
    (void)state;
    for (which = 0; which < 2; which++)
        container_layout();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_container_layout),
        cmocka_unit_test(test_relit_matches_direct_render),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
