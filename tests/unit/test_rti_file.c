/*
 * test_rti_file.c - CHI .rti (HSH) files: the real vase reads to the
 * values its bytes hold (offsets computed here from the layout, not by the
 * reader) and writes back byte for byte; files made here with 4, 9 and 16
 * terms, odd sizes, LF or CR LF and extra comment lines do the same; every
 * malformed header, every truncation, non-finite scales and biases and
 * every layout no reader defines are refused with a message and nothing
 * is written.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "test_support.h"

#include "rti_file.h"

static const char *vase_path(void)
{
    static char path[512];
    const char *root = getenv("PTLF_SHARED");
    snprintf(path, sizeof path, "%s/data/rti/vase.rti",
             root ? root : "../shared");
    return access(path, R_OK) == 0 ? path : NULL;
}

static float le_f32(const uint8_t *b)
{
    uint32_t u = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 |
                 (uint32_t)b[3] << 24;
    float f;
    memcpy(&f, &u, 4);
    return f;
}

static void test_vase(void **state)
{
    const char *path = vase_path();
    const char head[] = "#HSH1.2\r\n3\r\n320 470 3\r\n9 2 1\r\n";
    const size_t hl = sizeof head - 1, body = hl + 72;
    rti_image im;
    char err[512];
    uint8_t *orig, *ser;
    size_t n, m, k;
    (void)state;
    if (!path) {
        print_message("skipped: ../shared/data/rti/vase.rti is absent\n");
        skip();
    }
    orig = ts_read_file(path, &n);
    assert_non_null(orig);
    assert_memory_equal(orig, head, hl);
    assert_int_equal(n, body + (size_t)320 * 470 * 27);
    assert_int_equal(rti_file_read(path, &im, err, sizeof err), 0);
    assert_int_equal(im.width, 320);
    assert_int_equal(im.height, 470);
    assert_int_equal(im.nterms, 9);
    assert_int_equal(im.nplanes, 27);
    assert_int_equal(im.basis, RTI_BASIS_HSH);
    assert_int_equal(im.colour, RTI_COLOUR_RGB);
    assert_int_equal(im.quant, RTI_QUANT_RTI);
    assert_int_equal(im.rti.header_len, hl);
    assert_memory_equal(im.rti.header, head, hl);
    /* scale and bias of term t, shared by its three planes */
    for (k = 0; k < 9; k++) {
        double s = le_f32(orig + hl + 4 * k), b = le_f32(orig + hl + 36 + 4 * k);
        assert_true(im.scale[3 * k] == s && im.scale[3 * k + 2] == s);
        assert_true(im.bias[3 * k] == b && im.bias[3 * k + 1] == b);
    }
    /* byte of (x, y, channel c, term t) at body + ((y*320 + x)*3 + c)*9 + t,
     * rows top first: plane 3t + c, index y*320 + x */
    {
        static const uint32_t pts[][4] = {{0, 0, 0, 0}, {319, 0, 2, 8},
                                          {160, 235, 1, 4}, {0, 469, 2, 3},
                                          {319, 469, 0, 7}, {77, 301, 1, 0}};
        for (k = 0; k < sizeof pts / sizeof pts[0]; k++) {
            uint32_t x = pts[k][0], y = pts[k][1], c = pts[k][2], t = pts[k][3];
            assert_int_equal(rti_plane(&im, 3 * t + c)[y * 320 + x],
                             orig[body + ((size_t)(y * 320 + x) * 3 + c) * 9 + t]);
        }
    }
    assert_int_equal(rti_file_serialise(&im, &ser, &m, err, sizeof err), 0);
    assert_int_equal(m, n);
    assert_memory_equal(ser, orig, n);
    free(ser);
    free(orig);
    rti_image_free(&im);
}

/* A .rti made here: header text as given, scales 0.5 + t/8, biases
 * -0.25 + t/16, byte of (px, c, t) = (px*7 + c*31 + t*53) & 255. */
static uint8_t *make_rti(const char *head, uint32_t w, uint32_t h, uint32_t t,
                         size_t *n)
{
    size_t hl = strlen(head), px = (size_t)w * h, i;
    uint8_t *b = malloc(hl + 8 * t + px * 3 * t);
    uint32_t k, c;
    memcpy(b, head, hl);
    for (k = 0; k < t; k++) {
        float s = 0.5f + (float)k / 8, o = -0.25f + (float)k / 16;
        memcpy(b + hl + 4 * k, &s, 4); /* little-endian host */
        memcpy(b + hl + 4 * (t + k), &o, 4);
    }
    for (i = 0; i < px; i++)
        for (c = 0; c < 3; c++)
            for (k = 0; k < t; k++)
                b[hl + 8 * t + (i * 3 + c) * t + k] =
                    (uint8_t)((i * 7 + c * 31 + k * 53) & 255);
    *n = hl + 8 * t + px * 3 * t;
    return b;
}

static void test_synthetic_round_trips(void **state)
{
    static const struct {
        const char *head;
        uint32_t w, h, t;
    } cases[] = {
        {"#HSH1.2\n3\n7 5 3\n4 2 1\n", 7, 5, 4},
        {"#HSH1.2\r\n3\r\n1 1 3\r\n16 2 1\r\n", 1, 1, 16},
        {"#HSH1.2\n# made by test_rti_file\n#\n3\n13 3 3\n16 2 1\n", 13, 3, 16},
        {"#HSH1.2\r\n3\r\n3 11 3\r\n9 2 1\r\n", 3, 11, 9},
        {"#HSH1.2\n3\n  2\t 9 3 \n4 2 1\n", 2, 9, 4},
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        size_t n, m, px;
        uint8_t *f = make_rti(cases[i].head, cases[i].w, cases[i].h,
                              cases[i].t, &n), *ser;
        rti_image im;
        char err[512];
        uint32_t k, c;
        assert_int_equal(rti_file_parse(f, n, &im, err, sizeof err), 0);
        assert_int_equal(im.width, cases[i].w);
        assert_int_equal(im.height, cases[i].h);
        assert_int_equal(im.nterms, cases[i].t);
        assert_int_equal(im.nplanes, 3 * cases[i].t);
        for (k = 0; k < cases[i].t; k++) {
            assert_true(im.scale[3 * k + 1] == 0.5 + k / 8.0);
            assert_true(im.bias[3 * k + 2] == -0.25 + k / 16.0);
            /* a real coefficient: c/255 * scale + bias */
            assert_true(fabs(rti_dequant(&im, 3 * k, 255) -
                             (0.5 + k / 8.0 - 0.25 + k / 16.0)) < 1e-12);
        }
        px = (size_t)im.width * im.height;
        for (k = 0; k < cases[i].t; k++)
            for (c = 0; c < 3; c++) {
                size_t j = px - 1;
                assert_int_equal(rti_plane(&im, 3 * k + c)[j],
                                 (j * 7 + c * 31 + k * 53) & 255);
            }
        assert_int_equal(rti_file_serialise(&im, &ser, &m, err, sizeof err), 0);
        assert_int_equal(m, n);
        assert_memory_equal(ser, f, n);
        free(ser);
        rti_image_free(&im);
        free(f);
    }
}

/* Every prefix of a valid file is refused, with a message. */
static void test_truncations(void **state)
{
    size_t n, cut;
    uint8_t *f = make_rti("#HSH1.2\r\n3\r\n3 2 3\r\n4 2 1\r\n", 3, 2, 4, &n);
    (void)state;
    for (cut = 0; cut < n; cut++) {
        rti_image im;
        char err[512] = "";
        assert_int_equal(rti_file_parse(f, cut, &im, err, sizeof err), -1);
        assert_true(err[0] != 0);
        assert_null(im.planes);
    }
    {
        rti_image im;
        char err[512] = "";
        uint8_t *g = malloc(n + 1);
        memcpy(g, f, n);
        g[n] = 0;
        assert_int_equal(rti_file_parse(g, n + 1, &im, err, sizeof err), -1);
        assert_non_null(strstr(err, "too long"));
        free(g);
    }
    free(f);
}

static void expect_refused(const char *head, uint32_t w, uint32_t h,
                           uint32_t t, const char *needle)
{
    size_t n;
    uint8_t *f = make_rti(head, w, h, t, &n);
    rti_image im;
    char err[512] = "";
    int rc = rti_file_parse(f, n, &im, err, sizeof err);
    if (rc == 0 || !strstr(err, needle))
        fail_msg("%s: rc %d, message '%s' lacks '%s'", head, rc, err, needle);
    free(f);
}

static void test_bad_headers(void **state)
{
    (void)state;
    expect_refused("HSH1.2\n3\n2 2 3\n4 2 1\n", 2, 2, 4, "first line");
    expect_refused("#HSH1.2\n1\n2 2 3\n6 2 1\n", 2, 2, 6, "RTI type 1 (PTM)");
    expect_refused("#HSH1.2\n2\n2 2 3\n9 2 1\n", 2, 2, 9, "RTI type 2 (SH)");
    expect_refused("#HSH1.2\n4\n2 2 3\n9 2 1\n", 2, 2, 9, "adaptive");
    expect_refused("#HSH1.2\n3\n2 2 3\n5 2 1\n", 2, 2, 5, "5 basis terms");
    expect_refused("#HSH1.2\n3\n2 2 3\n0 2 1\n", 2, 2, 0, "0 basis terms");
    expect_refused("#HSH1.2\n3\n2 2 3\n25 2 1\n", 2, 2, 25, "25 basis terms");
    expect_refused("#HSH1.2\n3\n2 2 1\n4 2 1\n", 2, 2, 4, "1 colour bands");
    expect_refused("#HSH1.2\n3\n2 2 3\n4 2 2\n", 2, 2, 4, "element size 2");
    expect_refused("#HSH1.2\n3\n2 2 3\n4 1 1\n", 2, 2, 4, "basis type 1");
    expect_refused("#HSH1.2\n3\n0 2 3\n4 2 1\n", 2, 2, 4, "out of range");
    expect_refused("#HSH1.2\n3\n40000 2 3\n4 2 1\n", 2, 2, 4, "out of range");
    expect_refused("#HSH1.2\n3\n32768 32768 3\n16 2 1\n", 2, 2, 4,
                   "too large");
    expect_refused("#HSH1.2\n3\n4294967295 4294967295 3\n16 2 1\n", 2, 2, 4,
                   "out of range");
    expect_refused("#HSH1.2\n3\n99999999999999999999 2 3\n4 2 1\n", 2, 2, 4,
                   "width height bands");
    expect_refused("#HSH1.2\n3\n-2 2 3\n4 2 1\n", 2, 2, 4, "width height bands");
    expect_refused("#HSH1.2\n3\n2 2\n4 2 1\n", 2, 2, 4, "width height bands");
    expect_refused("#HSH1.2\n3\n2 2 3 4\n4 2 1\n", 2, 2, 4, "width height");
    expect_refused("#HSH1.2\n3\n2x 2 3\n4 2 1\n", 2, 2, 4, "width height");
    expect_refused("#HSH1.2\n3\n2 2 3\n4 2\n", 2, 2, 4, "terms basis-type");
    expect_refused("#HSH1.2\nthree\n2 2 3\n4 2 1\n", 2, 2, 4, "RTI type");
    expect_refused("#HSH1.2\n3\r2 2 3\n4 2 1\n", 2, 2, 4, "control byte");
    /* the payload of 2x2 claims for a 3x2 header */
    expect_refused("#HSH1.2\n3\n3 2 3\n4 2 1\n", 2, 2, 4, "truncated");
    expect_refused("#HSH1.2\n3\n2 1 3\n4 2 1\n", 2, 2, 4, "too long");
}

static void test_non_finite(void **state)
{
    static const uint32_t bad[] = {0x7fc00000u, 0x7f800000u, 0xff800000u};
    size_t n, i, at;
    (void)state;
    for (i = 0; i < 3; i++)
        for (at = 0; at < 2; at++) { /* a scale, then a bias */
            const char *head = "#HSH1.2\n3\n2 2 3\n4 2 1\n";
            uint8_t *f = make_rti(head, 2, 2, 4, &n);
            rti_image im;
            char err[512] = "";
            memcpy(f + strlen(head) + 16 * at + 8, &bad[i], 4);
            assert_int_equal(rti_file_parse(f, n, &im, err, sizeof err), -1);
            assert_non_null(strstr(err, at ? "bias" : "scale"));
            assert_non_null(strstr(err, "not finite"));
            free(f);
        }
}

/* Writing: a refused image leaves no file; a good one lands whole. */
static void test_write(void **state)
{
    char path[128], err[512];
    size_t n, m;
    uint8_t *f = make_rti("#HSH1.2\n3\n5 3 3\n9 2 1\n", 5, 3, 9, &n), *back;
    rti_image im;
    struct stat st;
    (void)state;
    snprintf(path, sizeof path, "/tmp/ptlf-test-%d.rti", (int)getpid());
    unlink(path);
    assert_int_equal(rti_file_parse(f, n, &im, err, sizeof err), 0);
    /* channels of term 2 disagree: a .rti cannot say that */
    im.scale[7] += 1;
    assert_int_equal(rti_file_write(path, &im, err, sizeof err), -1);
    assert_non_null(strstr(err, "term 2"));
    assert_int_equal(stat(path, &st), -1);
    im.scale[7] -= 1;
    im.basis = RTI_BASIS_SH;
    assert_int_equal(rti_file_write(path, &im, err, sizeof err), -1);
    assert_int_equal(stat(path, &st), -1);
    im.basis = RTI_BASIS_HSH;
    im.scale[0] = NAN;
    assert_int_equal(rti_file_write(path, &im, err, sizeof err), -1);
    assert_int_equal(stat(path, &st), -1);
    im.scale[0] = 0.5;
    assert_int_equal(rti_file_write(path, &im, err, sizeof err), 0);
    back = ts_read_file(path, &m);
    assert_int_equal(m, n);
    assert_memory_equal(back, f, n);
    free(back);
    unlink(path);
    /* from the relight convention, with relight's own header form: the
     * same real coefficients */
    {
        rti_image r = im;
        uint8_t *ser;
        rti_image again;
        double *s = malloc(27 * sizeof *s), *b = malloc(27 * sizeof *b);
        uint32_t p;
        for (p = 0; p < 27; p++) {
            s[p] = im.scale[p];
            b[p] = -im.bias[p] / im.scale[p];
        }
        r.scale = s;
        r.bias = b;
        r.quant = RTI_QUANT_RELIGHT;
        r.source = RTI_SOURCE_NONE;
        assert_int_equal(rti_file_serialise(&r, &ser, &m, err, sizeof err), 0);
        assert_memory_equal(ser, "#HSH1.2\n3\n5 3 3\n9 2 1\n", 22);
        assert_int_equal(rti_file_parse(ser, m, &again, err, sizeof err), 0);
        for (p = 0; p < 27; p++)
            assert_true(fabs(rti_dequant(&again, p, 200) -
                             rti_dequant(&im, p, 200)) < 1e-6);
        assert_memory_equal(again.planes, im.planes, 27 * 15);
        rti_image_free(&again);
        free(ser);
        free(s);
        free(b);
    }
    rti_image_free(&im);
    free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vase),
        cmocka_unit_test(test_synthetic_round_trips),
        cmocka_unit_test(test_truncations),
        cmocka_unit_test(test_bad_headers),
        cmocka_unit_test(test_non_finite),
        cmocka_unit_test(test_write),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
