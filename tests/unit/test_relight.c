/*
 * test_relight.c - the fixed-point relight (spec §9) against a
 * double-precision reference of the same model: dequantised coefficients,
 * the biquadratic, the front/back blend of paper Eq. 10, colour = L*chroma.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "test_support.h"

/* Reference: real numbers throughout, rounding only at the end. */
static void reference(const ptlf_camera *cam, int has_back, double tau,
                      const double l[3], const ptlf_planes *p, size_t q,
                      double out[3])
{
    double n = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    double x = l[0] / n, y = l[1] / n, z = l[2] / n;
    double m[6] = {x * x, y * y, x * y, x, y, 1.0};
    double lf = 0, lb = 0, alpha = 0, L;
    size_t plane = (size_t)p->width * p->height;
    int k, c;
    for (k = 0; k < 6; k++) {
        lf += cam->scale_q24[0][k] / 16777216.0 *
              (p->lum_front[k * plane + q] - cam->bias[0][k]) * m[k];
        if (has_back)
            lb += cam->scale_q24[1][k] / 16777216.0 *
                  (p->lum_back[k * plane + q] - cam->bias[1][k]) * m[k];
    }
    if (has_back) {
        if (tau > 0)
            alpha = z >= tau ? 0 : z <= -tau ? 1 : (1 - z / tau) / 2;
        else
            alpha = z >= 0 ? 0 : 1;
    }
    L = (1 - alpha) * lf + alpha * lb;
    for (c = 0; c < 3; c++) {
        double v = L * p->chroma[c * plane + q];
        out[c] = v < 0 ? 0 : v > 255 ? 255 : v;
    }
}

typedef struct stats {
    size_t pixels, within1;
    double max_diff;
} stats;

static void compare_light(ts_decoder *td, uint32_t camera, const int32_t l[3],
                          stats *st)
{
    ptlf_camera cam;
    ptlf_planes p;
    ptlf_relight_setup s;
    ptlf_info in;
    size_t need, q, px;
    uint8_t *buf, *rgb;
    double ld[3] = {l[0], l[1], l[2]};
    int c;
    ptlf_get_info(&td->d, &in);
    assert_int_equal(ptlf_get_camera(&td->d, camera, &cam), PTLF_OK);
    assert_int_equal(ptlf_camera_buffer_size(&td->d, camera, &need), PTLF_OK);
    buf = malloc(need);
    assert_int_equal(ptlf_decode_camera(&td->d, camera, &p, buf, need, 0),
                     PTLF_OK);
    px = (size_t)p.width * p.height;
    rgb = malloc(3 * px);
    assert_int_equal(ptlf_relight_prepare(&cam, in.flags & PTLF_FLAG_HAS_BACK,
                                          in.tau_q14, l, &s),
                     PTLF_OK);
    assert_int_equal(ptlf_relight_rows(&s, &p, 0, p.height, PTLF_RGB888, rgb,
                                       3 * (size_t)p.width),
                     PTLF_OK);
    for (q = 0; q < px; q++) {
        double ref[3];
        reference(&cam, (in.flags & PTLF_FLAG_HAS_BACK) != 0,
                  in.tau_q14 / 16384.0, ld, &p, q, ref);
        for (c = 0; c < 3; c++) {
            double d = fabs(rgb[3 * q + c] - ref[c]);
            if (d > st->max_diff)
                st->max_diff = d;
            st->within1 += d <= 1.0;
            st->pixels++;
        }
    }
    free(rgb);
    free(buf);
}

static void random_light(int32_t l[3])
{
    int i;
    for (i = 0; i < 3; i++)
        l[i] = (int32_t)(ts_rand() % (1u << 25)) - (1 << 24);
    if (!l[0] && !l[1] && !l[2])
        l[2] = 1;
}

static void test_against_reference(void **state)
{
    ts_container t;
    ts_decoder td;
    stats st = {0, 0, 0};
    int i;
    uint32_t cam;
    (void)state;
    assert_int_equal(ts_make(&t, 1, 1, 3, PTLFW_FILTER_AUTO, 24, 16, 11), 0);
    assert_int_equal(ts_open(&td, t.data, t.size), PTLF_OK);
    for (i = 0; i < 200; i++) {
        int32_t l[3];
        random_light(l);
        cam = (uint32_t)i % 6;
        compare_light(&td, cam, l, &st);
    }
    /* Lights in the blend band |lz| < tau and on its edges. */
    for (i = -20; i <= 20; i++) {
        int32_t l[3] = {40000, -30000, i * 1000};
        compare_light(&td, 2, l, &st);
    }
    print_message("relight vs double reference: %zu samples, %.4f%% within "
                  "1 LSB, max %.3f LSB\n",
                  st.pixels, 100.0 * st.within1 / st.pixels, st.max_diff);
    assert_true(st.within1 >= st.pixels - st.pixels / 1000); /* 99.9% */
    assert_true(st.max_diff <= 2.0);
    ts_close(&td);
    ts_free(&t);
}

/* Strips of any height give the same pixels as the whole image, and
 * RGB565 is the truncation of RGB888 (spec §9.5). */
static void test_strips_and_565(void **state)
{
    ts_container t;
    ts_decoder td;
    ptlf_camera cam;
    ptlf_planes p;
    ptlf_relight_setup s;
    size_t need, i;
    uint8_t *buf, whole[24 * 16 * 3], strip[24 * 16 * 3];
    uint16_t c565[24 * 16];
    int32_t l[3] = {20000, 10000, 50000};
    uint32_t r, h;
    (void)state;
    assert_int_equal(ts_make(&t, 1, 1, 0, PTLFW_FILTER_OFF, 24, 16, 12), 0);
    assert_int_equal(ts_open(&td, t.data, t.size), PTLF_OK);
    ptlf_get_camera(&td.d, 0, &cam);
    ptlf_camera_buffer_size(&td.d, 0, &need);
    buf = malloc(need);
    assert_int_equal(ptlf_decode_camera(&td.d, 0, &p, buf, need, 0), PTLF_OK);
    assert_int_equal(ptlf_relight_prepare(&cam, 1, 2458, l, &s), PTLF_OK);
    assert_int_equal(ptlf_relight_rows(&s, &p, 0, 16, PTLF_RGB888, whole, 72),
                     PTLF_OK);
    for (h = 1; h <= 16; h++) {
        memset(strip, 0xAA, sizeof strip);
        for (r = 0; r < 16; r += h) {
            uint32_t n = r + h > 16 ? 16 - r : h;
            assert_int_equal(ptlf_relight_rows(&s, &p, r, n, PTLF_RGB888,
                                               strip + 72 * r, 72),
                             PTLF_OK);
        }
        assert_memory_equal(whole, strip, sizeof whole);
    }
    assert_int_equal(ptlf_relight_rows(&s, &p, 0, 16, PTLF_RGB565, c565, 48),
                     PTLF_OK);
    for (i = 0; i < 24 * 16; i++)
        assert_int_equal(c565[i], (whole[3 * i] >> 3) << 11 |
                                      (whole[3 * i + 1] >> 2) << 5 |
                                      (whole[3 * i + 2] >> 3));
    /* Rows outside the image, a short stride, bad lights. */
    assert_int_equal(ptlf_relight_rows(&s, &p, 10, 7, PTLF_RGB888, whole, 72),
                     PTLF_E_ARGUMENT);
    assert_int_equal(ptlf_relight_rows(&s, &p, 0, 1, PTLF_RGB888, whole, 71),
                     PTLF_E_BUFFER);
    {
        int32_t zero[3] = {0, 0, 0}, big[3] = {(1 << 24) + 1, 0, 0},
                edge[3] = {-(1 << 24), 1 << 24, -(1 << 24)};
        assert_int_equal(ptlf_relight_prepare(&cam, 1, 0, zero, &s),
                         PTLF_E_ARGUMENT);
        assert_int_equal(ptlf_relight_prepare(&cam, 1, 0, big, &s),
                         PTLF_E_ARGUMENT);
        assert_int_equal(ptlf_relight_prepare(&cam, 1, 0, edge, &s), PTLF_OK);
    }
    free(buf);
    ts_close(&td);
    ts_free(&t);
}

/* Hand-computed case: one pixel whose polynomial is the constant 0.5
 * (a5 only), chroma (200, 100, 0): output (100, 50, 0) for any light. */
static void test_hand_computed(void **state)
{
    ptlf_camera cam;
    ptlf_planes p;
    ptlf_relight_setup s;
    uint8_t lum[6] = {0, 0, 0, 0, 0, 128}, chroma[3] = {200, 100, 0}, out[3];
    int32_t l[3] = {3, 4, 12};
    int k;
    (void)state;
    memset(&cam, 0, sizeof cam);
    for (k = 0; k < 6; k++)
        cam.scale_q24[0][k] = 1u << 16; /* 1/256 per code */
    p.width = p.height = 1;
    p.lum_front = lum;
    p.lum_back = NULL;
    p.chroma = chroma;
    p.depth_le = NULL;
    assert_int_equal(ptlf_relight_prepare(&cam, 0, 0, l, &s), PTLF_OK);
    /* (3,4,12)/13 in q14: rdiv(3*16384, 13) = 3781. */
    assert_int_equal(s.lx_q14, 3781);
    assert_int_equal(s.ly_q14, 5041);
    assert_int_equal(s.lz_q14, 15124);
    assert_int_equal(ptlf_relight_rows(&s, &p, 0, 1, PTLF_RGB888, out, 3),
                     PTLF_OK);
    assert_int_equal(out[0], 100);
    assert_int_equal(out[1], 50);
    assert_int_equal(out[2], 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_computed),
        cmocka_unit_test(test_against_reference),
        cmocka_unit_test(test_strips_and_565),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
