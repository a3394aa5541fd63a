/*
 * test_fit_images.c - `ptlf fit` end to end on captures rendered from a
 * known polynomial: the coefficients come back; bad captures and light
 * sets are refused with a message.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <sys/stat.h>

#include <cmocka.h>
#include <stdio.h>
#include <jpeglib.h>

#include "lp_file.h"
#include "png_out.h"
#include "ptm_fit_images.h"
#include "quantize.h"
#include "test_support.h"

enum { W = 24, H = 16, N = 40 };

static char dir[256];

/* Truth for pixel q: a grey surface whose luminance is the polynomial. */
static void truth(size_t q, double a[6])
{
    double x = (double)(q % W) / W, y = (double)(q / W) / H;
    a[0] = -0.20 + 0.1 * x; /* x^2 */
    a[1] = -0.15 + 0.1 * y; /* y^2 */
    a[2] = 0.05 * (x - y);  /* xy */
    a[3] = 0.20 * (x - 0.5); /* x */
    a[4] = 0.15 * (0.5 - y); /* y */
    a[5] = 0.55 + 0.1 * x * y;
}

static void light(int i, double l[3])
{
    /* A spiral over the upper hemisphere, like a capture dome. */
    double t = (i + 0.5) / N, el = asin(0.15 + 0.85 * t);
    double az = i * 2.39996323;
    l[0] = cos(el) * cos(az);
    l[1] = cos(el) * sin(az);
    l[2] = sin(el);
}

static void write_captures(const char *lpname, int n, int odd_size)
{
    char path[512], err[256];
    FILE *lp;
    int i;
    snprintf(path, sizeof path, "%s/%s", dir, lpname);
    lp = fopen(path, "w");
    fprintf(lp, "%d\n", n);
    for (i = 0; i < n; i++) {
        uint8_t img[W * H * 3];
        double l[3], m[6], a[6];
        size_t q;
        uint32_t w = (odd_size && i == 3) ? W - 1 : W;
        light(i, l);
        m[0] = l[0] * l[0], m[1] = l[1] * l[1], m[2] = l[0] * l[1];
        m[3] = l[0], m[4] = l[1], m[5] = 1;
        for (q = 0; q < (size_t)w * H; q++) {
            double L = 0;
            int k;
            truth(q % w + (q / w) * W, a);
            for (k = 0; k < 6; k++)
                L += a[k] * m[k];
            img[3 * q] = img[3 * q + 1] = img[3 * q + 2] =
                (uint8_t)lround(fmin(255, fmax(0, 255 * L)));
        }
        snprintf(path, sizeof path, "%s/cap_%02d.png", dir, i);
        assert_int_equal(png_write_rgb(path, img, w, H, err, sizeof err), 0);
        fprintf(lp, "cap_%02d.png %.9f %.9f %.9f\n", i, l[0], l[1], l[2]);
    }
    fclose(lp);
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/ptlf-fit-%d", (int)getpid());
    mkdir(dir, 0700);
    return 0;
}

static int teardown(void **state)
{
    char cmd[300];
    (void)state;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void test_known_polynomial_recovered(void **state)
{
    char path[512], err[512];
    lp_file lp;
    ptm2d p;
    fit_report rep;
    size_t q;
    double maxerr = 0;
    (void)state;
    write_captures("good.lp", N, 0);
    snprintf(path, sizeof path, "%s/good.lp", dir);
    assert_int_equal(lp_read(path, &lp, err, sizeof err), 0);
    assert_int_equal(lp.count, N);
    if (ptm_fit_images(&lp, &p, &rep, 0, err, sizeof err) != 0)
        fail_msg("%s", err);
    for (q = 0; q < (size_t)W * H; q++) {
        double a[6];
        int k;
        truth(q, a);
        /* grey: chroma 255 for every channel, so L is the polynomial */
        assert_int_equal(p.chroma[q], 255);
        for (k = 0; k < 6; k++) {
            quant_param qp = {p.cam.scale_q24[0][k], p.cam.bias[0][k]};
            double e = fabs(quant_decode(p.lum[(size_t)k * W * H + q], qp) - a[k]);
            if (e > maxerr)
                maxerr = e;
        }
    }
    print_message("fit of a known polynomial: largest coefficient error %.5f "
                  "(fit PSNR %.2f dB, quantisation PSNR %.2f dB, cond %.2f)\n",
                  maxerr, rep.fit_psnr, rep.quant_psnr, rep.cond);
    /* Bounded by the 8-bit captures (+-0.5/255 through a well-conditioned
     * pseudo-inverse) plus half a quantisation step. */
    assert_true(maxerr < 0.01);
    assert_true(rep.fit_psnr > 45);
    ptm2d_free(&p);
    lp_free(&lp);
}

static void expect_fit_error(const char *lpname, const char *words)
{
    char path[512], err[512] = "";
    lp_file lp;
    ptm2d p;
    fit_report rep;
    snprintf(path, sizeof path, "%s/%s", dir, lpname);
    if (lp_read(path, &lp, err, sizeof err) == 0) {
        assert_int_equal(ptm_fit_images(&lp, &p, &rep, 0, err, sizeof err), -1);
        lp_free(&lp);
    }
    if (!strstr(err, words))
        fail_msg("'%s' lacks '%s'", err, words);
}

/* The eight good captures of good.lp (written first) and one bad line. */
static void with_bad_line(const char *name, const char *bad)
{
    char path[512];
    double l[3];
    FILE *f;
    int i;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "w");
    fprintf(f, "9\n");
    for (i = 0; i < 8; i++) {
        light(i * 5, l);
        fprintf(f, "cap_%02d.png %.6f %.6f %.6f\n", i * 5, l[0], l[1], l[2]);
    }
    fprintf(f, "%s\n", bad);
    fclose(f);
}

/* A copy of capture src as dst without its last `drop` bytes. */
static void write_cut(const char *src, const char *dst, long drop)
{
    char a[512], b[512], buf[1 << 16];
    FILE *in, *out;
    size_t n;
    snprintf(a, sizeof a, "%s/%s", dir, src);
    snprintf(b, sizeof b, "%s/%s", dir, dst);
    in = fopen(a, "rb");
    out = fopen(b, "wb");
    assert_non_null(in);
    assert_non_null(out);
    n = fread(buf, 1, sizeof buf, in);
    assert_true((long)n > drop && n < sizeof buf);
    fwrite(buf, 1, n - (size_t)drop, out);
    fclose(in);
    fclose(out);
}

/* A noisy W x H JPEG capture (libjpeg's own writer). */
static void write_jpeg(const char *name)
{
    struct jpeg_compress_struct ci;
    struct jpeg_error_mgr jerr;
    unsigned char row[W * 3];
    char path[512];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "wb");
    assert_non_null(f);
    memset(row, 128, sizeof row);
    ci.err = jpeg_std_error(&jerr);
    jpeg_create_compress(&ci);
    jpeg_stdio_dest(&ci, f);
    ci.image_width = W;
    ci.image_height = H;
    ci.input_components = 3;
    ci.in_color_space = JCS_RGB;
    jpeg_set_defaults(&ci);
    jpeg_start_compress(&ci, TRUE);
    while (ci.next_scanline < ci.image_height) {
        JSAMPROW r = row;
        unsigned i; /* noise, so the scan data is most of the file */
        for (i = 0; i < sizeof row; i++)
            row[i] = (unsigned char)((i * 7919u + ci.next_scanline * 104729u) >> 3);
        jpeg_write_scanlines(&ci, &r, 1);
    }
    jpeg_finish_compress(&ci);
    jpeg_destroy_compress(&ci);
    fclose(f);
}

static void test_bad_captures(void **state)
{
    char path[512];
    FILE *f;
    (void)state;
    write_captures("odd.lp", 8, 1);
    expect_fit_error("odd.lp", "same size");
    /* too few lights, and all from one direction */
    write_captures("few.lp", 5, 0);
    expect_fit_error("few.lp", "6");
    snprintf(path, sizeof path, "%s/same.lp", dir);
    f = fopen(path, "w");
    fprintf(f, "8\n");
    for (int i = 0; i < 8; i++)
        fprintf(f, "cap_00.png 0.1 0.2 0.97\n");
    fclose(f);
    expect_fit_error("same.lp", "rank");
    with_bad_line("missing.lp", "nope.png 0 0.5 0.8");
    expect_fit_error("missing.lp", "nope.png: cannot open");
    snprintf(path, sizeof path, "%s/short.lp", dir);
    f = fopen(path, "w");
    fprintf(f, "3\ncap_00.png 0 0 1\n");
    fclose(f);
    expect_fit_error("short.lp", "ends after 1 of 3");
    with_bad_line("notimg.lp", "good.lp 0 0.5 0.8");
    expect_fit_error("notimg.lp", "not a PNG or JPEG");
    with_bad_line("below.lp", "cap_01.png 0 0.5 -0.8");
    expect_fit_error("below.lp", "below the horizon");
    snprintf(path, sizeof path, "%s/nan.lp", dir);
    f = fopen(path, "w");
    fprintf(f, "1\ncap_00.png nan 0 1\n");
    fclose(f);
    expect_fit_error("nan.lp", "expected 'image lx ly lz'");
    snprintf(path, sizeof path, "%s/count.lp", dir);
    f = fopen(path, "w");
    fprintf(f, "-4\n");
    fclose(f);
    expect_fit_error("count.lp", "number of images");
    /* a capture cut short is refused, not padded: libjpeg alone fills a
     * truncated JPEG with grey and libpng stops at the cut */
    write_cut("cap_00.png", "cut.png", 40);
    with_bad_line("cutpng.lp", "cut.png 0 0.5 0.8");
    expect_fit_error("cutpng.lp", "cut.png: PNG");
    write_jpeg("whole.jpg");
    write_cut("whole.jpg", "cut.jpg", 40); /* into the scan data */
    with_bad_line("cutjpg.lp", "cut.jpg 0 0.5 0.8");
    expect_fit_error("cutjpg.lp", "cut.jpg: JPEG: the data ends before the 24x16");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_polynomial_recovered),
        cmocka_unit_test(test_bad_captures),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
