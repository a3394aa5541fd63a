/*
 * test_render.c - the fixed-point novel-view renderer: against the
 * double-precision reference of the same algorithm (ref_render.h), strips
 * and formats, camera slots, and every refusal of bad views and files.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "ref_render.h"
#include "scene_builtin.h"
#include "test_support.h"

typedef struct fixture {
    uint8_t *data;
    size_t size;
    ts_decoder td;
} fixture;

static fixture fx;

static int setup(void **state)
{
    synth_config cfg;
    synth_stats st;
    (void)state;
    synth_config_default(&cfg);
    /* ref_render.h follows the paper's model (§9); profile 3 taps are
     * test_render_model's, against a profile 1 twin */
    cfg.model.kind = MODEL_PAPER;
    cfg.cameras = 12;
    cfg.lights = 42;
    cfg.size = 48;
    cfg.zstd_level = 1;
    cfg.threads = 2;
    fx.data = ts_synth(&cfg, "render", &st, &fx.size);
    return fx.data && ts_open(&fx.td, fx.data, fx.size) == PTLF_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    ts_close(&fx.td);
    free(fx.data);
    return 0;
}

static void *ws_for(uint32_t slots, size_t *n)
{
    *n = ptlf_render_workspace_size(&fx.td.d.lim, slots, 0);
    return *n ? aligned_alloc(64, (*n + 63) & ~(size_t)63) : NULL;
}

static void render(ptlf_renderer *r, const view_params *vp, uint8_t *img,
                   uint32_t strip)
{
    ptlf_view v;
    char err[128];
    uint32_t y;
    assert_int_equal(view_to_runtime(vp, &v, err, sizeof err), 0);
    assert_int_equal(ptlf_render_set_view(r, &v), PTLF_OK);
    for (y = 0; y < vp->height; y += strip) {
        uint32_t n = y + strip > vp->height ? vp->height - y : strip;
        assert_int_equal(ptlf_render_rows(r, y, n, PTLF_RGB888,
                                          img + (size_t)y * vp->width * 3,
                                          (size_t)vp->width * 3),
                         PTLF_OK);
    }
}

/* The fixed-point renderer agrees with the double reference. */
static void test_against_reference(void **state)
{
    ptlf_renderer r;
    ref_scene rs;
    size_t wsn;
    void *ws = ws_for(6, &wsn);
    uint32_t v, q, px = 96 * 96, both = 0, either = 0, close = 0;
    double sad = 0, maxd = 0;
    uint8_t *a = malloc(px * 3), *b = malloc(px * 3), *mb = malloc(px);
    (void)state;
    /* Limits sized to the file: 12 cameras of 48x48. */
    fx.td.d.lim.max_cameras = 12;
    fx.td.d.lim.max_width = fx.td.d.lim.max_height = 48;
    ws = ws_for(6, &wsn);
    assert_int_equal(ptlf_render_init(&r, &fx.td.d, ws, wsn, 6, 0), PTLF_OK);
    assert_int_equal(ref_load(&rs, &fx.td.d), 0);
    for (v = 0; v < 8; v++) {
        view_params vp;
        double az = 0.3 + 0.9 * v, el = -0.4 + 0.1 * v;
        view_params_default(&vp);
        vp.width = vp.height = 96;
        vp.fov_deg = 30;
        vp.eye[0] = 3 * cos(el) * sin(az);
        vp.eye[1] = 3 * sin(el);
        vp.eye[2] = 3 * cos(el) * cos(az);
        vp.light[0] = sin(1.3 * v);
        vp.light[1] = 0.5;
        vp.light[2] = cos(1.3 * v);
        /* magenta: a colour the scene never produces marks misses */
        vp.background[0] = 255, vp.background[1] = 0, vp.background[2] = 255;
        render(&r, &vp, a, 96);
        ref_render(&rs, &vp, b, mb);
        for (q = 0; q < px; q++) {
            int ma = !(a[3 * q] == 255 && a[3 * q + 1] == 0 && a[3 * q + 2] == 255);
            if (ma || mb[q])
                either++;
            if (ma && mb[q]) {
                double d = 0;
                int k;
                both++;
                for (k = 0; k < 3; k++)
                    d = fmax(d, fabs((double)a[3 * q + k] - b[3 * q + k]));
                sad += d;
                maxd = fmax(maxd, d);
                close += d <= 3;
            }
        }
    }
    print_message("fixed point vs double reference: %u object pixels, %.2f%% "
                  "coverage agreement, %.2f%% within 3 LSB, mean %.3f, max "
                  "%.0f LSB\n",
                  either, 100.0 * both / either, 100.0 * close / both,
                  sad / both, maxd);
    assert_true(both * 100 >= either * 98); /* same silhouettes */
    assert_true(close * 100 >= both * 97);
    assert_true(sad / both < 1.0);
    ref_free(&rs);
    free(a);
    free(b);
    free(mb);
    free(ws);
}

/* Strips of any height equal the whole frame; 3 slots suffice; RGB565 is
 * the truncation of RGB888. */
static void test_strips_slots_formats(void **state)
{
    ptlf_renderer r3, r12;
    size_t n3, n12;
    void *w3 = ws_for(3, &n3), *w12 = ws_for(12, &n12);
    view_params vp;
    uint8_t whole[64 * 48 * 3], part[64 * 48 * 3];
    uint16_t c565[64 * 48];
    ptlf_view v;
    char err[64];
    size_t i;
    (void)state;
    assert_int_equal(ptlf_render_init(&r3, &fx.td.d, w3, n3, 3, 0), PTLF_OK);
    assert_int_equal(ptlf_render_init(&r12, &fx.td.d, w12, n12, 12, 0), PTLF_OK);
    view_params_default(&vp);
    vp.width = 64;
    vp.height = 48;
    render(&r12, &vp, whole, 48);
    render(&r3, &vp, part, 5);
    assert_memory_equal(whole, part, sizeof whole);
    assert_true(r3.loads >= r12.loads);
    view_to_runtime(&vp, &v, err, sizeof err);
    ptlf_render_set_view(&r12, &v);
    assert_int_equal(ptlf_render_rows(&r12, 0, 48, PTLF_RGB565, c565, 128), PTLF_OK);
    for (i = 0; i < 64 * 48; i++)
        assert_int_equal(c565[i], (whole[3 * i] >> 3) << 11 |
                                      (whole[3 * i + 1] >> 2) << 5 |
                                      (whole[3 * i + 2] >> 3));
    free(w3);
    free(w12);
}

static void test_refusals(void **state)
{
    ptlf_renderer r;
    size_t n;
    void *ws = ws_for(4, &n);
    view_params vp;
    ptlf_view v;
    char err[64];
    uint8_t img[16 * 3];
    (void)state;
    assert_int_equal(ptlf_render_init(&r, &fx.td.d, ws, n - 1, 4, 0), PTLF_E_WORKSPACE);
    assert_int_equal(ptlf_render_init(&r, &fx.td.d, (uint8_t *)ws + 8, n, 4, 0), PTLF_E_WORKSPACE);
    assert_int_equal(ptlf_render_workspace_size(&fx.td.d.lim, 2, 0), 0);
    assert_int_equal(ptlf_render_init(&r, &fx.td.d, ws, n, 4, 0), PTLF_OK);
    /* Rendering before a view is set. */
    assert_int_equal(ptlf_render_rows(&r, 0, 1, PTLF_RGB888, img, 48), PTLF_E_ARGUMENT);
    view_params_default(&vp);
    vp.width = 16;
    vp.height = 1;
    view_to_runtime(&vp, &v, err, sizeof err);
    assert_int_equal(ptlf_render_set_view(&r, &v), PTLF_OK);
    assert_int_equal(ptlf_render_rows(&r, 0, 2, PTLF_RGB888, img, 48), PTLF_E_ARGUMENT);
    assert_int_equal(ptlf_render_rows(&r, 0, 1, PTLF_RGB888, img, 47), PTLF_E_BUFFER);
    assert_int_equal(ptlf_render_rows(&r, 0, 1, (ptlf_pixel_format)7, img, 48), PTLF_E_ARGUMENT);
    {
        ptlf_view bad = v;
        memset(bad.up_q16, 0, sizeof bad.up_q16); /* zero up */
        assert_int_equal(ptlf_render_set_view(&r, &bad), PTLF_E_ARGUMENT);
        bad = v;
        bad.up_q16[0] = 0, bad.up_q16[1] = 0, bad.up_q16[2] = 65536; /* parallel */
        bad.eye_q16[0] = bad.eye_q16[1] = 0, bad.eye_q16[2] = 3 << 16;
        assert_int_equal(ptlf_render_set_view(&r, &bad), PTLF_E_ARGUMENT);
        bad = v;
        memcpy(bad.target_q16, bad.eye_q16, sizeof bad.eye_q16); /* eye = target */
        assert_int_equal(ptlf_render_set_view(&r, &bad), PTLF_E_ARGUMENT);
        bad = v;
        bad.tan_half_fov_q16 = 10; /* field of view out of range */
        assert_int_equal(ptlf_render_set_view(&r, &bad), PTLF_E_ARGUMENT);
        bad = v;
        bad.width = 100000; /* huge */
        assert_int_equal(ptlf_render_set_view(&r, &bad), PTLF_E_ARGUMENT);
        bad = v;
        bad.width = 8192; /* a strip: the horizontal half angle's tangent */
        bad.height = 1;   /* would be 8192 tan, far over the limit of 100 */
        bad.tan_half_fov_q16 = 65536;
        assert_int_equal(ptlf_render_set_view(&r, &bad), PTLF_E_ARGUMENT);
        bad.width = 100; /* exactly 100: still a view */
        assert_int_equal(ptlf_render_set_view(&r, &bad), PTLF_OK);
        bad = v;
        memset(bad.light_q16, 0, sizeof bad.light_q16);
        assert_int_equal(ptlf_render_set_view(&r, &bad), PTLF_E_ARGUMENT);
        bad = v;
        bad.eye_q16[0] = 0, bad.eye_q16[1] = 0, bad.eye_q16[2] = 65536; /* inside */
        assert_int_equal(ptlf_render_set_view(&r, &bad), PTLF_E_UNSUPPORTED);
        bad = v;
        bad.eye_q16[2] = 1 << 23; /* beyond 64 units */
        assert_int_equal(ptlf_render_set_view(&r, &bad), PTLF_E_ARGUMENT);
    }
    free(ws);
}

/* A 2D PTM has no depth or topology: no novel views. Compressed planes
 * with in-place-only slots are refused on first use. */
static void test_unsupported_files(void **state)
{
    ts_container t;
    ts_decoder td;
    ptlf_renderer r;
    size_t n;
    void *ws;
    view_params vp;
    ptlf_view v;
    char err[64];
    uint8_t img[256 * 3];
    (void)state;
    assert_int_equal(ts_make(&t, 0, 0, 0, PTLFW_FILTER_OFF, 4, 4, 1), 0);
    assert_int_equal(ts_open(&td, t.data, t.size), PTLF_OK);
    n = ptlf_render_workspace_size(&td.d.lim, 3, 1);
    ws = aligned_alloc(64, (n + 63) & ~(size_t)63);
    assert_int_equal(ptlf_render_init(&r, &td.d, ws, n, 3, 1), PTLF_E_UNSUPPORTED);
    free(ws);
    ts_close(&td);
    ts_free(&t);
    n = ptlf_render_workspace_size(&fx.td.d.lim, 3, 1);
    ws = aligned_alloc(64, (n + 63) & ~(size_t)63);
    assert_int_equal(ptlf_render_init(&r, &fx.td.d, ws, n, 3, 1), PTLF_OK);
    view_params_default(&vp);
    vp.width = 1; /* the one ray through the centre hits the object */
    vp.height = 1;
    vp.eye[1] = 0;
    view_to_runtime(&vp, &v, err, sizeof err);
    assert_int_equal(ptlf_render_set_view(&r, &v), PTLF_OK);
    assert_int_equal(ptlf_render_rows(&r, 0, 1, PTLF_RGB888, img, 768), PTLF_E_UNSUPPORTED);
    free(ws);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_reference),
        cmocka_unit_test(test_strips_slots_formats),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_unsupported_files),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
