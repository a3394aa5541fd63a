/*
 * test_acquire_seam.c - continuity of the relit luminance across the
 * front/back seam (paper §5.3, spec §9.3): lights sweep through lz = 0 in
 * 1 degree steps; per step the largest change of any foreground pixel's
 * luminance (Eq. 1 of the relit RGB888) is measured inside the blend band
 * (|lz| < tau) and, as the reference for how fast the light alone changes
 * the image, outside it. The same sweep relit with tau = 0 (no blend)
 * shows the jump the blend removes.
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

#include "test_acquire_support.h"

#define SIZE 96
#define PI 3.14159265358979323846

static int relight_tau(ta_file *f, const double l[3], uint16_t tau,
                       uint8_t *rgb)
{
    return view_relight_camera(&f->cam, &f->pl,
                               f->info.flags & PTLF_FLAG_HAS_BACK, tau, l, rgb);
}

static void test_seam_continuity(void **state)
{
    static uint8_t prev[SIZE * SIZE * 3], cur[SIZE * SIZE * 3];
    static const uint32_t cams[2] = {0, 6};
    static const double az[3] = {0, 2.1, 4.2};
    mesh m;
    material mat;
    acquire_config cfg;
    acquire_stats st;
    ta_file f;
    char err[2048], path[256];
    double tau;
    int ci, ai, blend;
    double jump_band[2] = {0, 0}, jump_out[2] = {0, 0}, mean_band[2] = {0, 0};
    size_t n_band[2] = {0, 0};
    (void)state;
    ta_env();
    assert_int_equal(mesh_builtin_scene(&m, err, sizeof err), 0);
    assert_int_equal(material_procedural(64, &mat, err, sizeof err), 0);
    acquire_config_default(&cfg);
    cfg.model.kind = MODEL_PAPER; /* the seam is the paper's front/back blend */
    cfg.cameras = 12;
    cfg.lights = 42;
    cfg.size = SIZE;
    cfg.threads = 2;
    ts_temp_path(path, sizeof path, "acq-seam");
    assert_int_equal(acquire_run(&m, &mat, &cfg, path, &st, err, sizeof err), 0);
    assert_int_equal(ta_open(&f, path), 0);
    tau = f.info.tau_q14 / 16384.0;
    for (blend = 0; blend < 2; blend++)
        for (ci = 0; ci < 2; ci++) {
            assert_int_equal(ta_camera(&f, cams[ci]), 0);
            for (ai = 0; ai < 3; ai++) {
                int deg;
                for (deg = 30; deg >= -30; deg--) {
                    double th = deg * PI / 180, l[3];
                    size_t q;
                    double jmax = 0, jsum = 0;
                    size_t cnt = 0;
                    l[0] = cos(th) * cos(az[ai]);
                    l[1] = cos(th) * sin(az[ai]);
                    l[2] = sin(th);
                    assert_int_equal(relight_tau(&f, l, blend ? f.info.tau_q14 : 0,
                                                 cur), 0);
                    if (deg < 30) {
                        double lz0 = sin((deg + 1) * PI / 180);
                        int in_band = fabs(lz0) < tau || fabs(l[2]) < tau ||
                                      (lz0 >= 0) != (l[2] >= 0);
                        for (q = 0; q < SIZE * SIZE; q++) {
                            double y0, y1;
                            if (ta_depth(&f, q) == PTLF_DEPTH_NONE)
                                continue;
                            y0 = 0.299 * prev[3 * q] + 0.587 * prev[3 * q + 1] +
                                 0.114 * prev[3 * q + 2];
                            y1 = 0.299 * cur[3 * q] + 0.587 * cur[3 * q + 1] +
                                 0.114 * cur[3 * q + 2];
                            jmax = fmax(jmax, fabs(y1 - y0));
                            jsum += fabs(y1 - y0);
                            cnt++;
                        }
                        if (in_band) {
                            jump_band[blend] = fmax(jump_band[blend], jmax);
                            mean_band[blend] += jsum / (cnt ? cnt : 1);
                            n_band[blend]++;
                        } else {
                            jump_out[blend] = fmax(jump_out[blend], jmax);
                        }
                    }
                    memcpy(prev, cur, sizeof cur);
                }
            }
        }
    printf("  largest luminance change per 1 degree step (0..255), over "
           "foreground pixels of 2 cameras x 3 sweeps through lz = 0:\n");
    printf("    blend band (|lz| < tau = %.3f): %.1f (mean per pixel %.2f); "
           "away from the seam: %.1f\n", tau, jump_band[1],
           mean_band[1] / (n_band[1] ? n_band[1] : 1), jump_out[1]);
    printf("    the same without the blend (tau = 0): %.1f at the seam "
           "(mean per pixel %.2f)\n", jump_band[0],
           mean_band[0] / (n_band[0] ? n_band[0] : 1));
    /* the blend keeps the seam as smooth as the light's own motion */
    assert_true(jump_band[1] <= 2.0 * jump_out[1] + 4);
    assert_true(jump_band[1] < jump_band[0]);
    ta_close(&f);
    unlink(path);
    mesh_free(&m);
    material_free(&mat);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seam_continuity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
