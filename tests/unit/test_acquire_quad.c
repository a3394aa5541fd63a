/*
 * test_acquire_quad.c - a flat quad with a known PTM texture, seen head-on
 * by an acquisition camera, must give back that PTM: with the camera frame
 * equal to the texture's tangent frame, a light (lx, ly, lz) of the camera
 * is (lu, lv, lz) of the texture, so for lights above the surface the
 * rendered luminance is exactly the texture's polynomial and the front fit
 * recovers its coefficients (bilinearly interpolated at each pixel's UV).
 *
 * Lights: icosphere level 2 without the seam band (|lz| >= 0.25), so the
 * front fit sees only lights the quad can show (the horizon fade and the
 * dark side play no part) and the back fit only lights from behind.
 * Shadows on (a flat quad must not shadow itself: no acne), the specular
 * correction off (the quad is seen from slightly different directions
 * across the image; the correction would rightly change the luminance).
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

#include "icosphere.h"
#include "test_acquire_support.h"

#define SIZE 96
#define PI 3.14159265358979323846

static void test_quad_reproduces_ptm(void **state)
{
    mesh m;
    material mat;
    acquire_config cfg;
    acquire_stats st;
    acq_rig rig;
    icosphere ls;
    double (*lights)[3];
    uint32_t nl = 0, i, j, c = 0;
    char err[2048], path[256];
    ta_file f;
    double h, max_da = 0, max_da_k[6] = {0}, qstep[6], max_back = 0;
    size_t checked = 0, fg = 0, expect_fg = 0, px = SIZE * SIZE;
    static uint8_t relit[SIZE * SIZE * 3], want[SIZE * SIZE * 3], mask[SIZE * SIZE];
    int k;
    (void)state;
    ta_env();
    ta_known_texture(&mat);
    /* the quad, normalised (half size 1/sqrt 2), turned into camera 0's
     * frame: x -> axis x, y -> axis y, normal -> axis z */
    assert_int_equal(mesh_builtin_quad(&m, 8, err, sizeof err), 0);
    assert_int_equal(mesh_prepare(&m, NULL, err, sizeof err), 0);
    acquire_config_default(&cfg);
    cfg.model.kind = MODEL_PAPER; /* the front fit's coefficients (profile 1) */
    cfg.cameras = 12;
    cfg.size = SIZE;
    cfg.threads = 2;
    cfg.gl.specular = 0;
    assert_int_equal(icosphere_build(2, &ls), 0);
    lights = malloc(ls.vertex_count * sizeof *lights);
    for (i = 0; i < ls.vertex_count; i++)
        if (fabs(ls.v[i][2]) >= 0.25)
            memcpy(lights[nl++], ls.v[i], sizeof lights[0]);
    icosphere_free(&ls);
    cfg.light_list = (const double(*)[3])lights;
    cfg.light_list_count = nl;
    assert_int_equal(acq_rig_init(&rig, &cfg, 1.0001 + 1e-6, err, sizeof err), 0);
    for (i = 0; i < m.vertex_count; i++) {
        float p[3], n[3], t[3];
        memcpy(p, m.pos[i], sizeof p);
        memcpy(n, m.nrm[i], sizeof n);
        memcpy(t, m.tan[i], sizeof t);
        for (k = 0; k < 3; k++) {
            m.pos[i][k] = (float)(p[0] * rig.frame[c][1][k] + p[1] * rig.frame[c][2][k] +
                                  p[2] * rig.frame[c][3][k]);
            m.nrm[i][k] = (float)(n[0] * rig.frame[c][1][k] + n[1] * rig.frame[c][2][k] +
                                  n[2] * rig.frame[c][3][k]);
            m.tan[i][k] = (float)(t[0] * rig.frame[c][1][k] + t[1] * rig.frame[c][2][k] +
                                  t[2] * rig.frame[c][3][k]);
        }
    }
    ts_temp_path(path, sizeof path, "acq-quad");
    assert_int_equal(acquire_run(&m, &mat, &cfg, path, &st, err, sizeof err), 0);
    printf("  %u lights (|lz| >= 0.25), fit rms %.3f, quantised %.3f luminance "
           "bytes over all cameras\n", nl, st.rms_fit, st.rms_quant);
    assert_int_equal(ta_open(&f, path), 0);
    assert_int_equal(ta_camera(&f, c), 0);
    for (k = 0; k < 6; k++)
        qstep[k] = f.cam.scale_q24[0][k] / 16777216.0;
    h = 0; /* the quad's half size */
    for (i = 0; i < m.vertex_count; i++)
        h = fmax(h, fabs(m.pos[i][0] * rig.frame[c][1][0] + m.pos[i][1] * rig.frame[c][1][1] +
                         m.pos[i][2] * rig.frame[c][1][2]));
    for (j = 0; j < SIZE; j++)
        for (i = 0; i < SIZE; i++) {
            double d[3], w[3], t, x, y, u, v, num, den, fscale;
            size_t q = (size_t)j * SIZE + i;
            int hit;
            mask[q] = 0;
            fg += ta_depth(&f, q) != PTLF_DEPTH_NONE;
            if (!rig_parabolic_ray(rig.extent, SIZE, SIZE, i, j, d))
                continue;
            rig_to_world((const double(*)[3])rig.frame[c], d, w);
            num = -(rig.frame[c][0][0] * rig.frame[c][3][0] +
                    rig.frame[c][0][1] * rig.frame[c][3][1] +
                    rig.frame[c][0][2] * rig.frame[c][3][2]);
            den = w[0] * rig.frame[c][3][0] + w[1] * rig.frame[c][3][1] +
                  w[2] * rig.frame[c][3][2];
            t = num / den;
            x = y = 0;
            for (k = 0; k < 3; k++) {
                double p = rig.frame[c][0][k] + t * w[k];
                x += p * rig.frame[c][1][k];
                y += p * rig.frame[c][2][k];
            }
            hit = fabs(x) < h && fabs(y) < h;
            expect_fg += hit;
            /* away from the border by 1.5 pixels' worth */
            if (!(fabs(x) < h * 0.96 && fabs(y) < h * 0.96))
                continue;
            assert_true(ta_depth(&f, q) != PTLF_DEPTH_NONE);
            u = (x / h + 1) / 2;
            v = (y / h + 1) / 2;
            /* the container's luminance is relative to its chromaticity
             * bytes, scaled to a peak of 255 (spec §9.4) */
            {
                double cc[3], mx, yb = 0, yc = 0;
                static const double wl[3] = {0.299, 0.587, 0.114};
                for (k = 0; k < 3; k++)
                    cc[k] = ta_sample(mat.chroma + (size_t)k * TEX * TEX, u, v);
                mx = fmax(cc[0], fmax(cc[1], cc[2]));
                for (k = 0; k < 3; k++) {
                    yb += wl[k] * floor(255 * cc[k] / mx + 0.5) / 255;
                    yc += wl[k] * cc[k];
                }
                fscale = yc / yb;
            }
            for (k = 0; k < 6; k++) {
                double want_a = fscale * ta_sample(mat.coef + (size_t)k * TEX * TEX, u, v);
                double got = qstep[k] * (f.pl.lum_front[(size_t)k * px + q] -
                                         f.cam.bias[0][k]);
                double da = fabs(got - want_a);
                if (da > max_da_k[k])
                    max_da_k[k] = da;
                if (da / qstep[k] > max_da)
                    max_da = da / qstep[k];
                {
                    double b = fabs((f.info.flags & PTLF_FLAG_HAS_BACK)
                                        ? f.cam.scale_q24[1][k] / 16777216.0 *
                                              (f.pl.lum_back[(size_t)k * px + q] -
                                               f.cam.bias[1][k])
                                        : 0);
                    if (b > max_back)
                        max_back = b;
                }
            }
            mask[q] = 1;
            checked++;
        }
    printf("  camera 0: %zu foreground pixels (the quad covers %zu pixel "
           "centres), %zu checked away from the border\n", fg, expect_fg, checked);
    printf("  front coefficients vs the texture: largest error %.2f "
           "quantisation steps (a0..a5: %.5f %.5f %.5f %.5f %.5f %.5f)\n",
           max_da, max_da_k[0], max_da_k[1], max_da_k[2], max_da_k[3],
           max_da_k[4], max_da_k[5]);
    printf("  back coefficients: largest |a| %.5f (lights behind the quad see "
           "nothing)\n", max_back);
    assert_true(checked > 1000);
    assert_true(labs((long)fg - (long)expect_fg) <= (long)(expect_fg / 50));
    assert_true(max_da < 1.0);
    assert_true(max_back < 0.01);
    /* relit under lights of the front, against L(l) * C of the texture */
    {
        static const double L[3][3] = {{0, 0, 1}, {0.5, 0.3, 0.81}, {-0.6, 0.2, 0.77}};
        int li;
        for (li = 0; li < 3; li++) {
            double rms = 0, p, n = sqrt(L[li][0] * L[li][0] + L[li][1] * L[li][1] +
                                    L[li][2] * L[li][2]);
            double lx = L[li][0] / n, ly = L[li][1] / n;
            assert_int_equal(ta_relight(&f, L[li], relit), 0);
            memset(want, 0, sizeof want);
            for (j = 0; j < SIZE; j++)
                for (i = 0; i < SIZE; i++) {
                    size_t q = (size_t)j * SIZE + i;
                    double d[3], w[3], t, x = 0, y = 0, u, v, a[6], lum, num, den;
                    if (!mask[q])
                        continue;
                    rig_parabolic_ray(rig.extent, SIZE, SIZE, i, j, d);
                    rig_to_world((const double(*)[3])rig.frame[c], d, w);
                    num = -(rig.frame[c][0][0] * rig.frame[c][3][0] +
                            rig.frame[c][0][1] * rig.frame[c][3][1] +
                            rig.frame[c][0][2] * rig.frame[c][3][2]);
                    den = w[0] * rig.frame[c][3][0] + w[1] * rig.frame[c][3][1] +
                          w[2] * rig.frame[c][3][2];
                    t = num / den;
                    for (k = 0; k < 3; k++) {
                        double pp = rig.frame[c][0][k] + t * w[k];
                        x += pp * rig.frame[c][1][k];
                        y += pp * rig.frame[c][2][k];
                    }
                    u = (x / h + 1) / 2;
                    v = (y / h + 1) / 2;
                    for (k = 0; k < 6; k++)
                        a[k] = ta_sample(mat.coef + (size_t)k * TEX * TEX, u, v);
                    lum = fmax(0, ptm_eval(a, lx, ly));
                    for (k = 0; k < 3; k++) {
                        double cc = floor(255 * lum *
                                              ta_sample(mat.chroma + (size_t)k * TEX * TEX, u, v) +
                                          0.5);
                        want[3 * q + k] = (uint8_t)(cc > 255 ? 255 : cc);
                    }
                }
            p = ta_psnr(relit, want, mask, px, &rms);
            printf("  relit under (%+.2f %+.2f %+.2f) vs the texture's PTM: "
                   "PSNR %.1f dB (rms %.2f)\n", L[li][0] / n, L[li][1] / n,
                   L[li][2] / n, p, rms);
            assert_true(p > 40);
        }
    }
    ta_close(&f);
    unlink(path);
    acq_rig_free(&rig);
    free(lights);
    mesh_free(&m);
    material_free(&mat);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quad_reproduces_ptm),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
