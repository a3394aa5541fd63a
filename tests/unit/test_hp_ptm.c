/*
 * test_hp_ptm.c - HP .ptm import and export: the real coin file round
 * trips byte for byte and relights like the double reference; every
 * supported layout parses to the right planes; malformed files are refused
 * with a message.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <stdio.h>

#include <cmocka.h>
#include <jpeglib.h>

#include "hp_ptm.h"
#include "ptm_convert.h"
#include "test_support.h"

static const char *real_ptm(void)
{
    static char path[512];
    const char *root = getenv("PTLF_SHARED");
    snprintf(path, sizeof path, "%s/data/ptm/Athenian_Tetradrachma_Obv.ptm",
             root ? root : "../shared");
    return access(path, R_OK) == 0 ? path : NULL;
}

static void test_real_file_round_trip(void **state)
{
    const char *path = real_ptm();
    hp_ptm hp, back;
    ptm2d p, q;
    char err[512], note[256], tmp[128];
    uint8_t *orig, *ser;
    size_t n, m;
    (void)state;
    if (!path) {
        print_message("skipped: ../shared/data/ptm is absent\n");
        skip();
    }
    orig = ts_read_file(path, &n);
    assert_int_equal(hp_ptm_read(path, &hp, err, sizeof err), 0);
    assert_int_equal(hp.width, 500);
    assert_int_equal(hp.height, 500);
    assert_int_equal(hp.rgb, 0);
    assert_int_equal(ptm2d_from_hp(&hp, &p, note, sizeof note, err, sizeof err), 0);
    assert_string_equal(note, ""); /* exact: no requantisation */
    /* Through a container and back. */
    ts_temp_path(tmp, sizeof tmp, "coin");
    {
        ptlfw_options o = {3, PTLFW_FILTER_AUTO, 0};
        assert_int_equal(ptm2d_write_ptlf(tmp, &p, NULL, 0, &o, err, sizeof err), 0);
    }
    assert_int_equal(ptm2d_read_ptlf(tmp, 0, &q, err, sizeof err), 0);
    unlink(tmp);
    assert_int_equal(ptm2d_to_hp(&q, &back, err, sizeof err), 0);
    assert_int_equal(hp_ptm_serialise_lrgb(&back, &ser, &m, err, sizeof err), 0);
    /* Same coefficient and RGB bytes, and here even the same header. */
    assert_int_equal(m, n);
    assert_memory_equal(ser, orig, n);
    free(ser);
    free(orig);
    hp_ptm_free(&hp);
    hp_ptm_free(&back);
    ptm2d_free(&p);
    ptm2d_free(&q);
}

/* The fixed-point relight of the real coin against double precision:
 * HP's formula a_k = (c - bias) * scale, L/255 * rgb. */
static void test_real_file_relight_reference(void **state)
{
    const char *path = real_ptm();
    hp_ptm hp;
    ptm2d p;
    char err[512];
    size_t px, i, total = 0, within1 = 0;
    double maxd = 0;
    uint8_t *rgb;
    int t;
    (void)state;
    if (!path) {
        print_message("skipped: ../shared/data/ptm is absent\n");
        skip();
    }
    assert_int_equal(hp_ptm_read(path, &hp, err, sizeof err), 0);
    assert_int_equal(ptm2d_from_hp(&hp, &p, NULL, 0, err, sizeof err), 0);
    px = (size_t)hp.width * hp.height;
    rgb = malloc(3 * px);
    ts_rng_state = 99;
    for (t = 0; t < 40; t++) {
        ptlf_planes pl = {p.cam.width, p.cam.height, p.lum, NULL, p.chroma, NULL, NULL, NULL, NULL};
        ptlf_relight_setup s;
        double l[3], n;
        int32_t li[3];
        do {
            l[0] = (ts_rand() % 20001) / 10000.0 - 1;
            l[1] = (ts_rand() % 20001) / 10000.0 - 1;
            l[2] = (ts_rand() % 10001) / 10000.0;
            n = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
        } while (n < 0.1);
        for (i = 0; i < 3; i++) {
            l[i] /= n;
            li[i] = (int32_t)lround(l[i] * 16777216.0);
        }
        assert_int_equal(ptlf_relight_prepare(&p.cam, 0, 0, li, &s), PTLF_OK);
        assert_int_equal(ptlf_relight_rows(&s, &pl, 0, pl.height, PTLF_RGB888,
                                           rgb, 3 * (size_t)pl.width),
                         PTLF_OK);
        for (i = 0; i < px; i++) {
            /* Image row y of ptlf is file row h-1-y of the HP file; the
             * planes are already flipped, so index i is the same pixel. */
            double m[6] = {l[0] * l[0], l[1] * l[1], l[0] * l[1], l[0], l[1], 1};
            double L = 0;
            int k, c;
            for (k = 0; k < 6; k++)
                L += (hp.planes[(size_t)k * px + i] - hp.bias[k]) *
                     hp.scale[k] * m[k];
            for (c = 0; c < 3; c++) {
                double v = hp.planes[(size_t)(6 + c) * px + i] * L / 255.0;
                double d;
                v = v < 0 ? 0 : v > 255 ? 255 : v;
                d = fabs(v - rgb[3 * i + (size_t)c]);
                if (d > maxd)
                    maxd = d;
                within1 += d <= 1.0;
                total++;
            }
        }
    }
    print_message("real PTM relight vs double: %zu samples, %.4f%% within "
                  "1 LSB, max %.3f LSB\n",
                  total, 100.0 * within1 / total, maxd);
    assert_true(within1 * 1000 >= total * 999);
    assert_true(maxd <= 2.0);
    free(rgb);
    hp_ptm_free(&hp);
    ptm2d_free(&p);
}

/* A small synthetic HP file: header text then payload. */
static uint8_t *make_file(const char *header, const uint8_t *payload,
                          size_t plen, size_t *n)
{
    size_t hl = strlen(header);
    uint8_t *b = malloc(hl + plen + 1);
    memcpy(b, header, hl);
    if (plen)
        memcpy(b + hl, payload, plen);
    *n = hl + plen;
    return b;
}

static void test_layouts(void **state)
{
    uint8_t payload[18 * 6];
    size_t n, i;
    uint8_t *f;
    hp_ptm p;
    char err[256];
    (void)state;
    for (i = 0; i < sizeof payload; i++)
        payload[i] = (uint8_t)(i * 7 + 1);
    /* PTM_1.2 LRGB, 3x2, width and height on one line, a space before the
     * newlines: pixel (x, file row y) coefficient k at 6*(y*3+x)+k. */
    f = make_file("PTM_1.2\nPTM_FORMAT_LRGB\n3 2\n1 1 1 1 1 1 \n0 0 0 0 0 0 \n",
                  payload, 9 * 6, &n);
    assert_int_equal(hp_ptm_parse(f, n, &p, err, sizeof err), 0);
    /* Image row 0 (top) is file row 1. */
    assert_int_equal(p.planes[0 * 6 + 0], payload[6 * 3 + 0]);
    /* image index 4 = (x 1, image row 1) = file row 0 */
    assert_int_equal(p.planes[2 * 6 + 4], payload[6 * 1 + 2]);
    assert_int_equal(p.planes[6 * 6 + 3], payload[36 + 3 * 0 + 0]);
    hp_ptm_free(&p);
    free(f);
    /* PTM_1.1 LRGB: 9 interleaved bytes per pixel. */
    f = make_file("PTM_1.1\nPTM_FORMAT_LRGB\n3\n2\n1 1 1 1 1 1\n0 0 0 0 0 0\n",
                  payload, 9 * 6, &n);
    assert_int_equal(hp_ptm_parse(f, n, &p, err, sizeof err), 0);
    assert_int_equal(p.planes[7 * 6 + 0], payload[9 * 3 + 7]);
    hp_ptm_free(&p);
    free(f);
    /* PTM_1.2 RGB: three channel blocks of 6 interleaved coefficients. */
    f = make_file("PTM_1.2\nPTM_FORMAT_RGB\n3\n2\n1 1 1 1 1 1\n0 0 0 0 0 0\n",
                  payload, 18 * 6, &n);
    assert_int_equal(hp_ptm_parse(f, n, &p, err, sizeof err), 0);
    assert_int_equal(p.rgb, 1);
    assert_int_equal(p.planes[(6 * 2 + 1) * 6 + 0], payload[2 * 36 + 6 * 3 + 1]);
    {
        ptm2d q;
        char note[256];
        assert_int_equal(ptm2d_from_hp(&p, &q, note, sizeof note, err, sizeof err), 0);
        assert_non_null(strstr(note, "RGB PTM converted"));
        ptm2d_free(&q);
    }
    hp_ptm_free(&p);
    free(f);
}

/* JPEG_LRGB: nine greyscale JFIF planes, one with a reference plane and
 * one with side info, made here with libjpeg. */
static size_t jpeg_plane(const uint8_t *img, uint32_t w, uint32_t h,
                         uint8_t **out)
{
    struct jpeg_compress_struct c;
    struct jpeg_error_mgr e;
    unsigned long size = 0;
    uint32_t y;
    *out = NULL;
    c.err = jpeg_std_error(&e);
    jpeg_create_compress(&c);
    jpeg_mem_dest(&c, out, &size);
    c.image_width = w;
    c.image_height = h;
    c.input_components = 1;
    c.in_color_space = JCS_GRAYSCALE;
    jpeg_set_defaults(&c);
    jpeg_set_quality(&c, 100, TRUE);
    jpeg_start_compress(&c, TRUE);
    for (y = 0; y < h; y++) {
        JSAMPROW row = (JSAMPROW)(img + (size_t)y * w);
        jpeg_write_scanlines(&c, &row, 1);
    }
    jpeg_finish_compress(&c);
    jpeg_destroy_compress(&c);
    return size;
}

static void test_jpeg_lrgb(void **state)
{
    enum { W = 16, H = 8 };
    uint8_t planes[9][W * H], stored[W * H], *jp[9], *file, *p;
    size_t sizes[9], total = 0, i;
    char head[1024];
    int k, hl;
    hp_ptm out;
    char err[256];
    (void)state;
    for (k = 0; k < 9; k++)
        for (i = 0; i < W * H; i++)
            planes[k][i] = (uint8_t)(100 + 20 * k + (i % W) * 3);
    for (k = 0; k < 9; k++) {
        const uint8_t *src = planes[k];
        if (k == 1) { /* plane 1 stored relative to plane 0 */
            for (i = 0; i < W * H; i++)
                stored[i] = (uint8_t)(planes[1][i] - planes[0][i] + 128);
            src = stored;
        }
        sizes[k] = jpeg_plane(src, W, H, &jp[k]);
        total += sizes[k];
    }
    hl = snprintf(head, sizeof head,
                  "PTM_1.2\nPTM_FORMAT_JPEG_LRGB\n%d\n%d\n1 1 1 1 1 1\n"
                  "0 0 0 0 0 0\n100\n0 0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0 0\n"
                  "0 0 0 0 0 0 0 0 0\n0 1 2 3 4 5 6 7 8\n"
                  "-1 0 -1 -1 -1 -1 -1 -1 -1\n",
                  W, H);
    for (k = 0; k < 9; k++)
        hl += snprintf(head + hl, sizeof head - (size_t)hl, "%zu ", sizes[k]);
    hl += snprintf(head + hl, sizeof head - (size_t)hl,
                   "\n0 0 5 0 0 0 0 0 0\n");
    file = malloc((size_t)hl + total + 5);
    memcpy(file, head, (size_t)hl);
    p = file + hl;
    for (k = 0; k < 9; k++) {
        memcpy(p, jp[k], sizes[k]);
        p += sizes[k];
        if (k == 2) { /* side info: pixel 5 of plane 2 becomes 7 */
            p[0] = 0, p[1] = 0, p[2] = 0, p[3] = 5, p[4] = 7;
            p += 5;
        }
        free(jp[k]);
    }
    assert_int_equal(hp_ptm_parse(file, (size_t)(p - file), &out, err, sizeof err), 0);
    for (k = 0; k < 9; k++)
        for (i = 0; i < W * H; i++) {
            /* file row y is image row H-1-y */
            size_t fi = (H - 1 - i / W) * W + i % W;
            int want = (k == 2 && fi == 5) ? 7 : planes[k][fi];
            int d = abs(out.planes[(size_t)k * W * H + i] - want);
            if (d > 2)
                fail_msg("plane %d pixel %zu: %d, want %d", k, i,
                         out.planes[(size_t)k * W * H + i], want);
        }
    hp_ptm_free(&out);
    /* Sizes that run past the end of the file are refused. */
    assert_int_equal(hp_ptm_parse(file, (size_t)hl + 10, &out, err, sizeof err), -1);
    assert_non_null(strstr(err, "past the end"));
    free(file);
}

static void refused(const char *header, size_t payload, const char *words)
{
    uint8_t *pl = calloc(1, payload + 1), *f;
    size_t n;
    hp_ptm p;
    char err[256] = "";
    f = make_file(header, pl, payload, &n);
    if (hp_ptm_parse(f, n, &p, err, sizeof err) != -1)
        fail_msg("accepted: %s", header);
    if (!strstr(err, words))
        fail_msg("message '%s' lacks '%s'", err, words);
    free(pl);
    free(f);
}

static void test_malformed(void **state)
{
    (void)state;
    refused("", 0, "not an HP PTM");
    refused("PTM_2.0\n", 10, "not an HP PTM");
    refused("PTM_1.2\nPTM_FORMAT_LUM\n2\n2\n", 0, "not supported");
    refused("PTM_1.2\nPTM_FORMAT_LRGB\n-2\n2\n", 0, "out of range");
    refused("PTM_1.2\nPTM_FORMAT_LRGB\n100000\n100000\n", 0, "out of range");
    refused("PTM_1.2\nPTM_FORMAT_LRGB\n2 x\n", 0, "width/height");
    refused("PTM_1.2\nPTM_FORMAT_LRGB\n2\n2\n1 1 nan 1 1 1\n0 0 0 0 0 0\n",
            36, "scale 2");
    refused("PTM_1.2\nPTM_FORMAT_LRGB\n2\n2\n1 1 0 1 1 1\n0 0 0 0 0 0\n", 36,
            "scale 2");
    refused("PTM_1.2\nPTM_FORMAT_LRGB\n2\n2\n1 1 1 1 1 1\n0 0 0\n", 0,
            "bias");
    refused("PTM_1.2\nPTM_FORMAT_LRGB\n2\n2\n1 1 1 1 1 1\n0 0 0 0 0 0\n", 35,
            "truncated");
    refused("PTM_1.2\nPTM_FORMAT_JPEG_LRGB\n2\n2\n1 1 1 1 1 1\n0 0 0 0 0 0\n"
            "100\n0 0 0\n",
            0, "malformed JPEG header");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_real_file_round_trip),
        cmocka_unit_test(test_real_file_relight_reference),
        cmocka_unit_test(test_layouts),
        cmocka_unit_test(test_jpeg_lrgb),
        cmocka_unit_test(test_malformed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
