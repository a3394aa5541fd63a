/*
 * test_relight_dir.c - relight folders (info.json + plane_k.jpg +
 * materials.bin): the four real sets read to what their files say
 * (counted and decoded here by other means: the JSON text, the folder
 * listing, the project's own JPEG reader, materials.bin's bytes), write
 * and read back with the same header values and planes within JPEG loss
 * (PSNR printed); every basis and colour layout round trips through the
 * writer; lying or broken folders are refused naming the file and the
 * field; the writer leaves nothing behind when it refuses.
 */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "test_support.h"
#include <cjson/cJSON.h>

#include "image_io.h"
#include "relight_dir.h"
#include "rti_file.h"

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

static void write_all(const char *path, const void *b, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(b, 1, n, f), n);
    fclose(f);
}

static void rm_dir(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char p[1024];
    if (!d)
        return;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            unlink(p);
        }
    closedir(d);
    rmdir(dir);
}

static int count_entries(const char *dir, const char *prefix)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    if (!d)
        return -1;
    while ((e = readdir(d)))
        if (!strncmp(e->d_name, prefix, strlen(prefix)))
            n++;
    closedir(d);
    return n;
}

static void copy_dir(const char *from, const char *to)
{
    DIR *d = opendir(from);
    struct dirent *e;
    assert_non_null(d);
    assert_int_equal(mkdir(to, 0755), 0);
    while ((e = readdir(d)))
        if (e->d_name[0] != '.') {
            char a[1024], b[1024];
            size_t n;
            uint8_t *buf;
            snprintf(a, sizeof a, "%s/%s", from, e->d_name);
            snprintf(b, sizeof b, "%s/%s", to, e->d_name);
            buf = ts_read_file(a, &n);
            assert_non_null(buf);
            write_all(b, buf, n);
            free(buf);
        }
    closedir(d);
}

static char tmp_root[256];

static const char *tmp(const char *name)
{
    static char p[4][512];
    static int k;
    k = (k + 1) & 3;
    snprintf(p[k], sizeof p[k], "%s/%s", tmp_root, name);
    return p[k];
}

static const char *set_path(const char *set)
{
    static char path[512];
    const char *root = getenv("PTLF_SHARED");
    snprintf(path, sizeof path, "%s/data/relight/%s/info.json",
             root ? root : "../shared", set);
    if (access(path, R_OK) != 0)
        return NULL;
    path[strlen(path) - strlen("/info.json")] = 0;
    return path;
}

/* The n-th number after "key": in JSON text (the test's own reading). */
static double json_number(const char *text, const char *key, int nth)
{
    char k[64];
    const char *s;
    int i;
    snprintf(k, sizeof k, "\"%s\"", key);
    s = strstr(text, k);
    assert_non_null(s);
    s += strlen(k);
    while (*s == ' ' || *s == ':' || *s == '[')
        s++;
    for (i = 0; i < nth; i++) {
        s = strchr(s, ',');
        assert_non_null(s);
        s++;
    }
    return strtod(s, NULL);
}

static int json_count(const char *text, const char *key)
{
    char k[64];
    const char *s, *e;
    int n = 1;
    snprintf(k, sizeof k, "\"%s\"", key);
    s = strstr(text, k);
    assert_non_null(s);
    s = strchr(s, '[');
    e = strchr(s, ']');
    for (; s < e; s++)
        n += *s == ',';
    return n;
}

static double psnr(const rti_image *a, const rti_image *b)
{
    size_t n = (size_t)a->nplanes * a->width * a->height, i;
    double se = 0;
    for (i = 0; i < n; i++) {
        double d = (double)a->planes[i] - b->planes[i];
        se += d * d;
    }
    return se == 0 ? 99 : 10 * log10(255.0 * 255.0 / (se / (double)n));
}

static void assert_same_header(const rti_image *a, const rti_image *b)
{
    uint32_t p;
    assert_int_equal(a->width, b->width);
    assert_int_equal(a->height, b->height);
    assert_int_equal(a->basis, b->basis);
    assert_int_equal(a->colour, b->colour);
    assert_int_equal(a->nterms, b->nterms);
    assert_int_equal(a->nplanes, b->nplanes);
    assert_int_equal(a->nlights, b->nlights);
    assert_int_equal(a->ndim, b->ndim);
    assert_int_equal(a->resolution, b->resolution);
    assert_true(a->sigma == b->sigma);
    assert_memory_equal(a->yccplanes, b->yccplanes, sizeof a->yccplanes);
    for (p = 0; p < a->nplanes; p++) {
        assert_true(a->scale[p] == b->scale[p]);
        assert_true(a->bias[p] == b->bias[p]);
        if (a->range)
            assert_true(a->range[p] == b->range[p]);
    }
    assert_true(!a->range == !b->range);
    for (p = 0; p < 3 * a->nlights; p++)
        assert_true(a->lights[p] == b->lights[p]);
    assert_true(!a->basis_u8 == !b->basis_u8);
    if (a->basis_u8)
        assert_memory_equal(a->basis_u8, b->basis_u8,
                            ((size_t)a->nplanes + 1) * a->ndim * 3);
    /* materials.bin: as the source had it, else the basis table */
    if (a->materials_bin_len) {
        assert_int_equal(a->materials_bin_len, b->materials_bin_len);
        assert_memory_equal(a->materials_bin, b->materials_bin,
                            a->materials_bin_len);
    } else if (a->basis_u8) {
        assert_int_equal(b->materials_bin_len,
                         ((size_t)a->nplanes + 1) * a->ndim * 3);
        assert_memory_equal(a->basis_u8, b->materials_bin,
                            b->materials_bin_len);
    } else
        assert_int_equal(b->materials_bin_len, 0);
}

static void test_real_sets(void **state)
{
    static const struct {
        const char *name, *type, *colour;
        rti_basis basis;
        rti_colour c;
    } sets[] = {
        {"ptm", "ptm", "rgb", RTI_BASIS_PTM, RTI_COLOUR_RGB},
        {"lptm", "ptm", "lrgb", RTI_BASIS_PTM, RTI_COLOUR_LRGB},
        {"hsh", "hsh", "rgb", RTI_BASIS_HSH, RTI_COLOUR_RGB},
        {"rbf27", "rbf", "mrgb", RTI_BASIS_RBF, RTI_COLOUR_MRGB},
    };
    size_t s;
    int ran = 0;
    (void)state;
    for (s = 0; s < sizeof sets / sizeof sets[0]; s++) {
        const char *dir = set_path(sets[s].name);
        char path[600], err[1024], out[64];
        rti_image im, back;
        rgb_image jp;
        uint8_t *text, *mat;
        size_t n, mn, i, bytes = 0, plane;
        uint32_t p, np;
        double t0, t, q;
        struct stat st;
        if (!dir)
            continue;
        ran++;
        snprintf(path, sizeof path, "%s/info.json", dir);
        text = ts_read_file(path, &n);
        assert_non_null(text);
        np = (uint32_t)json_number((char *)text, "nplanes", 0);
        t0 = seconds();
        if (relight_dir_read(dir, &im, err, sizeof err) != 0)
            fail_msg("%s: %s", dir, err);
        t = seconds() - t0;
        assert_int_equal(im.width, (uint32_t)json_number((char *)text, "width", 0));
        assert_int_equal(im.height, (uint32_t)json_number((char *)text, "height", 0));
        assert_int_equal(im.nplanes, np);
        assert_int_equal(im.basis, sets[s].basis);
        assert_int_equal(im.colour, sets[s].c);
        assert_int_equal(im.quant, RTI_QUANT_RELIGHT);
        assert_int_equal(count_entries(dir, "plane_"), (int)(np + 2) / 3);
        assert_int_equal(3 * im.nlights, json_count((char *)text, "lights"));
        assert_true(im.lights[3] == json_number((char *)text, "lights", 3));
        for (p = 0; p < np; p += 5) {
            assert_true(im.scale[p] == json_number((char *)text, "scale", (int)p));
            assert_true(im.bias[p] == json_number((char *)text, "bias", (int)p));
        }
        /* plane 3j + c is channel c of plane_j.jpg, rows top first: the
         * project's capture-image reader must see the same */
        plane = rti_plane_size(&im);
        for (p = 0; p < np; p += 3) {
            snprintf(path, sizeof path, "%s/plane_%u.jpg", dir, p / 3);
            assert_int_equal(stat(path, &st), 0);
            bytes += (size_t)st.st_size;
            assert_int_equal(image_read(path, 1u << 24, &jp, err, sizeof err), 0);
            for (i = 0; i < plane; i += 97) {
                assert_int_equal(rti_plane(&im, p)[i], jp.rgb[3 * i]);
                if (p + 2 < np)
                    assert_int_equal(rti_plane(&im, p + 2)[i], jp.rgb[3 * i + 2]);
            }
            image_free(&jp);
        }
        snprintf(path, sizeof path, "%s/materials.bin", dir);
        mat = ts_read_file(path, &mn);
        assert_int_equal(im.materials_bin_len, mat ? mn : 0);
        if (mat)
            assert_memory_equal(im.materials_bin, mat, mn);
        if (im.colour == RTI_COLOUR_MRGB) {
            size_t row = (size_t)im.ndim * 3;
            assert_int_equal(im.ndim, im.nlights);
            assert_true(im.sigma == json_number((char *)text, "sigma", 0));
            assert_int_equal(mn, ((size_t)np + 1) * row);
            assert_memory_equal(im.basis_u8, mat, mn);
            assert_true(im.basis_f[5] == (float)(mat[5] / 255.0));
            for (p = 0; p < np; p += 4) {
                double r = json_number((char *)text, "range", (int)p);
                assert_true(im.range[p] == r);
                assert_true(im.basis_f[(p + 1) * row + 7] ==
                            (float)((mat[(p + 1) * row + 7] - 127.0) / r));
            }
        }
        bytes += n + mn;
        print_message("%s: %ux%u %s %s, %u planes, %u lights: %zu bytes, "
                      "read in %.1f ms (%.1f MB/s)\n", sets[s].name, im.width,
                      im.height, sets[s].type, sets[s].colour, np, im.nlights,
                      bytes, t * 1e3, bytes / t / 1e6);
        /* write and read back */
        snprintf(out, sizeof out, "out-%s", sets[s].name);
        if (relight_dir_write(tmp(out), &im, 95, err, sizeof err) != 0)
            fail_msg("write: %s", err);
        if (relight_dir_read(tmp(out), &back, err, sizeof err) != 0)
            fail_msg("re-read: %s", err);
        assert_same_header(&im, &back);
        q = psnr(&im, &back);
        print_message("%s: rewritten at quality 95: planes PSNR %.2f dB\n",
                      sets[s].name, q);
        assert_true(q > 45);
        rti_image_free(&back);
        rm_dir(tmp(out));
        rti_image_free(&im);
        free(text);
        free(mat);
    }
    if (!ran) {
        print_message("skipped: ../shared/data/relight is absent\n");
        skip();
    }
}

/* A synthetic image of every kind, deterministic. */
static void make_image(rti_image *im, rti_basis b, rti_colour c, uint32_t w,
                       uint32_t h, uint32_t nterms)
{
    char err[256];
    uint32_t p;
    size_t i;
    memset(im, 0, sizeof *im);
    im->width = w;
    im->height = h;
    im->basis = b;
    im->colour = c;
    im->nterms = nterms;
    im->nplanes = c == RTI_COLOUR_LRGB ? 3 + nterms
                  : c == RTI_COLOUR_MRGB || c == RTI_COLOUR_MYCC ? nterms
                                                                 : 3 * nterms;
    im->quant = RTI_QUANT_RELIGHT;
    assert_int_equal(rti_image_alloc(im, err, sizeof err), 0);
    for (p = 0; p < im->nplanes; p++) {
        im->scale[p] = 1.5 + p / 64.0;
        im->bias[p] = p / 100.0;
        /* smooth planes: JPEG keeps them well */
        for (i = 0; i < rti_plane_size(im); i++)
            rti_plane(im, p)[i] =
                (uint8_t)(128 + 100 * sin((double)(i % w) / 5 + p) *
                                    cos((double)(i / w) / 7));
    }
    im->nlights = 6;
    im->lights = malloc(18 * sizeof *im->lights);
    for (p = 0; p < 6; p++) {
        double a = p * 1.047, z = 0.8;
        im->lights[3 * p] = 0.6 * cos(a);
        im->lights[3 * p + 1] = 0.6 * sin(a);
        im->lights[3 * p + 2] = z;
    }
    if (b == RTI_BASIS_RBF || b == RTI_BASIS_BILINEAR) {
        size_t n;
        if (b == RTI_BASIS_RBF) {
            im->ndim = im->nlights;
            im->sigma = 0.125;
        } else {
            im->resolution = 4;
            im->ndim = 16;
        }
        n = ((size_t)im->nplanes + 1) * im->ndim * 3;
        im->range = malloc(im->nplanes * sizeof *im->range);
        for (p = 0; p < im->nplanes; p++)
            im->range[p] = 500 + 10 * p;
        im->basis_u8 = malloc(n);
        for (i = 0; i < n; i++)
            im->basis_u8[i] = (uint8_t)(i * 37 + 11);
        assert_int_equal(relight_basis_decode(im, err, sizeof err), 0);
    }
    if (c == RTI_COLOUR_MYCC || c == RTI_COLOUR_YCC) { /* ycc: kept as given */
        im->yccplanes[1] = im->yccplanes[2] = 1;
        im->yccplanes[0] = im->nplanes - 2;
    }
}

static void test_every_kind_round_trips(void **state)
{
    static const struct {
        rti_basis b;
        rti_colour c;
        uint32_t terms, w, h;
    } kinds[] = {
        {RTI_BASIS_PTM, RTI_COLOUR_RGB, 6, 33, 17},
        {RTI_BASIS_PTM, RTI_COLOUR_LRGB, 6, 1, 1},
        {RTI_BASIS_PTM, RTI_COLOUR_YCC, 6, 16, 9},
        {RTI_BASIS_HSH, RTI_COLOUR_RGB, 4, 31, 7},
        {RTI_BASIS_HSH, RTI_COLOUR_LRGB, 16, 9, 21},
        {RTI_BASIS_SH, RTI_COLOUR_RGB, 9, 12, 12},
        {RTI_BASIS_RBF, RTI_COLOUR_MRGB, 8, 19, 23},
        {RTI_BASIS_BILINEAR, RTI_COLOUR_MRGB, 5, 24, 8},
        {RTI_BASIS_RBF, RTI_COLOUR_MYCC, 7, 13, 13},
    };
    size_t k;
    (void)state;
    for (k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        rti_image im, back;
        char err[1024];
        double q;
        make_image(&im, kinds[k].b, kinds[k].c, kinds[k].w, kinds[k].h,
                   kinds[k].terms);
        if (relight_dir_write(tmp("kind"), &im, 98, err, sizeof err) != 0)
            fail_msg("%s %s: %s", rti_basis_name(kinds[k].b),
                     rti_colour_name(kinds[k].c), err);
        assert_int_equal(count_entries(tmp("kind"), "plane_"),
                         (int)(im.nplanes + 2) / 3);
        assert_int_equal(count_entries(tmp("kind"), "materials.bin"),
                         im.basis_u8 ? 1 : 0);
        { /* and inline, for the openlime and relight that read it there */
            char p[600];
            size_t n;
            char *text;
            snprintf(p, sizeof p, "%s/info.json", tmp("kind"));
            text = (char *)ts_read_file(p, &n);
            assert_true(!strstr(text, "\"basis\":[") == !im.basis_u8);
            free(text);
        }
        if (relight_dir_read(tmp("kind"), &back, err, sizeof err) != 0)
            fail_msg("%s %s: %s", rti_basis_name(kinds[k].b),
                     rti_colour_name(kinds[k].c), err);
        assert_same_header(&im, &back);
        q = psnr(&im, &back);
        if (q < 35)
            fail_msg("%s %s: PSNR %.1f dB", rti_basis_name(kinds[k].b),
                     rti_colour_name(kinds[k].c), q);
        rti_image_free(&back);
        rti_image_free(&im);
        rm_dir(tmp("kind"));
    }
}

/* .rti -> relight folder: the same real coefficients under relight's
 * (c/255 - bias) * scale, and the planes within JPEG loss. */
static void test_rti_to_relight(void **state)
{
    char path[512], err[1024];
    const char *root = getenv("PTLF_SHARED");
    rti_image a, b;
    uint32_t p, c;
    double q;
    (void)state;
    snprintf(path, sizeof path, "%s/data/rti/vase.rti", root ? root : "../shared");
    if (access(path, R_OK) != 0) {
        print_message("skipped: vase.rti is absent\n");
        skip();
    }
    assert_int_equal(rti_file_read(path, &a, err, sizeof err), 0);
    if (relight_dir_write(tmp("vase"), &a, 95, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(relight_dir_read(tmp("vase"), &b, err, sizeof err), 0);
    assert_int_equal(b.basis, RTI_BASIS_HSH);
    assert_int_equal(b.quant, RTI_QUANT_RELIGHT);
    for (p = 0; p < a.nplanes; p++)
        for (c = 0; c < 256; c += 15)
            assert_true(fabs(rti_dequant(&a, p, (uint8_t)c) -
                             rti_dequant(&b, p, (uint8_t)c)) < 1e-9);
    q = psnr(&a, &b);
    print_message("vase.rti -> relight folder at quality 95: PSNR %.2f dB\n", q);
    assert_true(q > 40);
    rti_image_free(&a);
    rti_image_free(&b);
    rm_dir(tmp("vase"));
}

/* The light frame: with rows stored top first, are the lights' y axis
 * image-up? The slopes (p, q) the planes imply must be a gradient field,
 * so p_row + q_col (y up) or p_row - q_col (y down) is near zero. PTM:
 * the luminance maximum; HSH: the first-order terms over the constant. */
static void curl_energies(const rti_image *im, int ptm, double *up,
                          double *down)
{
    uint32_t W = im->width, H = im->height, x, y;
    double *P = calloc((size_t)W * H, sizeof *P), *Q = calloc((size_t)W * H, sizeof *Q);
    char *ok = calloc((size_t)W * H, 1);
    size_t i;
    long n = 0;
    *up = *down = 0;
    for (i = 0; i < (size_t)W * H; i++) {
        double c[6];
        int t;
        for (t = 0; t < (ptm ? 6 : 4); t++) {
            uint32_t p = im->colour == RTI_COLOUR_LRGB ? 3 + (uint32_t)t
                                                       : 3 * (uint32_t)t + 1;
            c[t] = rti_dequant(im, p, rti_plane(im, p)[i]);
        }
        if (ptm) { /* 1 x y x^2 xy y^2: grad = 0 */
            double a = 2 * c[3], b = c[4], d = 2 * c[5], det = a * d - b * b,
                   lx, ly;
            if (det <= 1e-9 || a >= 0)
                continue;
            lx = (-c[1] * d + c[2] * b) / det;
            ly = (-a * c[2] + b * c[1]) / det;
            if (lx * lx + ly * ly >= 0.8)
                continue;
            P[i] = lx / sqrt(1 - lx * lx - ly * ly);
            Q[i] = ly / sqrt(1 - lx * lx - ly * ly);
        } else {
            if (fabs(c[0]) < 1e-3)
                continue;
            P[i] = c[1] / c[0];
            Q[i] = c[3] / c[0];
        }
        ok[i] = 1;
    }
    for (y = 1; y + 1 < H; y++)
        for (x = 1; x + 1 < W; x++) {
            double pr, qc;
            i = (size_t)y * W + x;
            if (!ok[i] || !ok[i - 1] || !ok[i + 1] || !ok[i - W] || !ok[i + W])
                continue;
            pr = (P[i + W] - P[i - W]) / 2;
            qc = (Q[i + 1] - Q[i - 1]) / 2;
            *up += (pr + qc) * (pr + qc);
            *down += (pr - qc) * (pr - qc);
            n++;
        }
    assert_true(n > 10000);
    free(P);
    free(Q);
    free(ok);
}

static void test_light_frame(void **state)
{
    const char *lptm = set_path("lptm");
    const char *root = getenv("PTLF_SHARED");
    char vase[512], err[1024];
    rti_image im;
    double up, down;
    (void)state;
    snprintf(vase, sizeof vase, "%s/data/rti/vase.rti", root ? root : "../shared");
    if (!lptm || access(vase, R_OK) != 0) {
        print_message("skipped: ../shared/data is absent\n");
        skip();
    }
    assert_int_equal(relight_dir_read(lptm, &im, err, sizeof err), 0);
    curl_energies(&im, 1, &up, &down);
    print_message("lptm: curl with y up %.3g, with y down %.3g\n", up, down);
    assert_true(up * 1.5 < down);
    rti_image_free(&im);
    assert_int_equal(rti_file_read(vase, &im, err, sizeof err), 0);
    curl_energies(&im, 0, &up, &down);
    print_message("vase.rti: curl with y up %.3g, with y down %.3g\n", up, down);
    assert_true(up * 1.5 < down);
    rti_image_free(&im);
}

/* ---- broken folders ---- */

static char *base_json;

/* The base folder: ptm lrgb 17x11 (3 JPEGs), and an rbf one. */
static void make_bases(void)
{
    rti_image im;
    char err[1024];
    size_t n;
    char p[600];
    make_image(&im, RTI_BASIS_PTM, RTI_COLOUR_LRGB, 17, 11, 6);
    for (n = 0; n < im.nplanes; n++)
        im.scale[n] = 1.5;
    if (relight_dir_write(tmp("base"), &im, 90, err, sizeof err) != 0)
        fail_msg("%s", err);
    rti_image_free(&im);
    make_image(&im, RTI_BASIS_RBF, RTI_COLOUR_MRGB, 8, 8, 4);
    if (relight_dir_write(tmp("rbf"), &im, 90, err, sizeof err) != 0)
        fail_msg("%s", err);
    rti_image_free(&im);
    { /* as newer relight writes it: the basis only in materials.bin */
        char *text, *out;
        cJSON *root;
        snprintf(p, sizeof p, "%s/info.json", tmp("rbf"));
        text = (char *)ts_read_file(p, &n);
        root = cJSON_Parse(text);
        assert_non_null(cJSON_GetObjectItemCaseSensitive(root, "basis"));
        cJSON_DeleteItemFromObjectCaseSensitive(root, "basis");
        out = cJSON_PrintUnformatted(root);
        write_all(p, out, strlen(out));
        free(out);
        free(text);
        cJSON_Delete(root);
    }
    snprintf(p, sizeof p, "%s/info.json", tmp("base"));
    base_json = (char *)ts_read_file(p, &n);
    assert_non_null(base_json);
}

static char *replace(const char *s, const char *from, const char *to)
{
    const char *at = strstr(s, from);
    char *r;
    if (!at)
        fail_msg("'%s' not in the base info.json", from);
    r = malloc(strlen(s) + strlen(to) + 1);
    memcpy(r, s, (size_t)(at - s));
    strcpy(r + (at - s), to);
    strcat(r, at + strlen(from));
    return r;
}

static void expect_read_fails(const char *dir, const char *needle,
                              const char *needle2)
{
    rti_image im;
    char err[1024] = "";
    int rc = relight_dir_read(dir, &im, err, sizeof err);
    if (rc == 0 || !strstr(err, needle) || (needle2 && !strstr(err, needle2)))
        fail_msg("rc %d, message '%s' lacks '%s' / '%s'", rc, err, needle,
                 needle2 ? needle2 : "");
    assert_null(im.planes);
    assert_null(im.scale);
}

/* Base folder with info.json's from[k] replaced by to[k] (k < n): refused
 * with a message holding needle (and needle2). */
static void json_edit(int n, const char *const *from, const char *const *to,
                      const char *needle, const char *needle2)
{
    char p[600];
    char *j = strdup(base_json), *k2;
    int k;
    for (k = 0; k < n; k++) {
        k2 = replace(j, from[k], to[k]);
        free(j);
        j = k2;
    }
    rm_dir(tmp("case"));
    copy_dir(tmp("base"), tmp("case"));
    snprintf(p, sizeof p, "%s/info.json", tmp("case"));
    write_all(p, j, strlen(j));
    free(j);
    expect_read_fails(tmp("case"), needle, needle2);
    rm_dir(tmp("case"));
}

static void json_case(const char *from, const char *to, const char *needle,
                      const char *needle2)
{
    json_edit(1, &from, &to, needle, needle2);
}

static void test_lying_json(void **state)
{
    (void)state;
    make_bases();
    {
        /* a consistent header for 12 planes (hsh lrgb, 9 terms) over the
         * folder's 3 JPEGs */
        static const char *const from[] = {"\"nplanes\":9", "\"type\":\"ptm\"",
                                           "\"scale\":[", "\"bias\":["};
        static const char *const to[] = {"\"nplanes\":12", "\"type\":\"hsh\"",
                                         "\"scale\":[1,1,1,", "\"bias\":[0,0,0,"};
        json_edit(4, from, to, "plane_3.jpg", "missing");
        json_edit(2, from, to, "\"scale\" has 9 values", "12");
    }
    json_case("\"nplanes\":9", "\"nplanes\":6", "\"scale\" has 9 values", "6");
    {
        static const char *const from[] = {"\"nplanes\":9", "\"scale\":[",
                                           "\"bias\":["};
        static const char *const to[] = {"\"nplanes\":10", "\"scale\":[1,",
                                         "\"bias\":[0,"};
        json_edit(3, from, to, "7 terms", "ptm");
    }
    json_case("\"nplanes\":9", "\"nplanes\":0", "\"nplanes\"", NULL);
    json_case("\"nplanes\":9", "\"nplanes\":1e300", "\"nplanes\"", NULL);
    json_case("\"nplanes\":9", "\"nplanes\":\"9\"", "\"nplanes\" is not a number", NULL);
    json_case("\"width\":17", "\"width\":16", "plane_0.jpg", "17x11");
    json_case("\"height\":11", "\"height\":12", "plane_0.jpg", "17x11");
    json_case("\"width\":17", "\"width\":1000000000", "\"width\"", NULL);
    /* in range, 20000 x 20000 x 9 planes (3.6 GB): refused by plane_0.jpg's
     * header before the 3.6 GB are asked for (in a child limited to 1 GiB
     * of address space, where asking would fail with "out of memory") */
    {
        char p[600], *j = replace(base_json, "\"width\":17", "\"width\":20000"),
             *k = replace(j, "\"height\":11", "\"height\":20000");
        pid_t pid;
        int status;
        rm_dir(tmp("case"));
        copy_dir(tmp("base"), tmp("case"));
        snprintf(p, sizeof p, "%s/info.json", tmp("case"));
        write_all(p, k, strlen(k));
        free(j);
        free(k);
        fflush(NULL);
        pid = fork();
        assert_true(pid >= 0);
        if (pid == 0) {
            struct rlimit rl = {1ul << 30, 1ul << 30};
            rti_image im;
            char err[1024] = "";
            setrlimit(RLIMIT_AS, &rl);
            _exit(relight_dir_read(tmp("case"), &im, err, sizeof err) == -1 &&
                          strstr(err, "plane_0.jpg") && strstr(err, "17x11")
                      ? 0 : 1);
        }
        assert_int_equal(waitpid(pid, &status, 0), pid);
        assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
        rm_dir(tmp("case"));
    }
    json_case("\"width\":17", "\"width\":-17", "\"width\"", NULL);
    json_case("\"width\":17", "\"width\":17.5", "\"width\"", NULL);
    json_case("\"width\":17,", "", "\"width\" is missing", NULL);
    json_case("\"type\":\"ptm\"", "\"type\":\"foo\"", "\"type\" 'foo'", NULL);
    json_case("\"type\":\"ptm\"", "\"type\":\"dmd\"", "\"type\" 'dmd'", NULL);
    json_case("\"type\":\"ptm\"", "\"type\":\"rbf\"", "sigma", NULL);
    json_case("\"type\":\"ptm\"", "\"type\":7", "\"type\"", NULL);
    json_case("\"colorspace\":\"lrgb\"", "\"colorspace\":\"xyz\"", "\"colorspace\" 'xyz'", NULL);
    json_case("\"colorspace\":\"lrgb\"", "\"colorspace\":\"mrgb\"", "mrgb", NULL);
    json_case("\"colorspace\":\"lrgb\",", "", "\"colorspace\" is missing", NULL);
    json_case("\"format\":\"jpg\"", "\"format\":\"png\"", "\"format\"", "png");
    json_case("\"scale\":[1.5,", "\"scale\":[1e999,", "scale\"[0]", "finite");
    json_case("\"scale\":[1.5,", "\"scale\":[", "\"scale\" has 8 values", "9");
    json_case("\"scale\":[1.5,", "\"scale\":[1.5,1.5,", "\"scale\" has 10 values", NULL);
    json_case("\"scale\":[1.5,", "\"scale\":[null,", "scale\"[0]", NULL);
    json_case("\"bias\":[0,", "\"bias\":[-1e999,", "bias\"[0]", NULL);
    json_case("\"materials\":[{", "\"materials\":[{},{", "\"materials\"", NULL);
    json_case("\"materials\":[{", "\"materials\":[3,{", "\"materials\"", NULL);
    json_case("\"lights\":[", "\"lights\":[0.5,", "\"lights\" has 19", "triples");
    json_case("\"lights\":[", "\"lights\":[7,7,7,", "light 0", NULL);
    json_case("\"quality\":90", "\"quality\":900", "\"quality\"", NULL);
    {
        rti_image im;
        char err[256] = "";
        assert_int_equal(relight_info_parse("[1,2]", 5, &im, err, sizeof err), -1);
        assert_non_null(strstr(err, "not a JSON object"));
    }
    json_case("}]}", "}]", "not valid JSON", NULL);
}

static void file_case(const char *base, const char *file, const uint8_t *data,
                      size_t n, const char *needle, const char *needle2)
{
    char p[600];
    rm_dir(tmp("case"));
    copy_dir(tmp(base), tmp("case"));
    snprintf(p, sizeof p, "%s/%s", tmp("case"), file);
    if (data)
        write_all(p, data, n);
    else
        assert_int_equal(unlink(p), 0);
    expect_read_fails(tmp("case"), needle, needle2);
    rm_dir(tmp("case"));
}

static void test_broken_files(void **state)
{
    char p[600];
    uint8_t *jpg, junk[64];
    size_t n, i;
    (void)state;
    snprintf(p, sizeof p, "%s/plane_1.jpg", tmp("base"));
    jpg = ts_read_file(p, &n);
    assert_non_null(jpg);
    file_case("base", "info.json", NULL, 0, "info.json", "cannot open");
    file_case("base", "plane_1.jpg", NULL, 0, "plane_1.jpg", "missing");
    /* one JPEG more than nplanes 9 implies */
    file_case("base", "plane_3.jpg", jpg, n, "plane_3.jpg exists", "nplanes");
    file_case("base", "plane_1.jpg", jpg, n / 2, "plane_1.jpg", NULL);
    file_case("base", "plane_1.jpg", jpg, 300, "plane_1.jpg", NULL);
    file_case("base", "plane_2.jpg", (const uint8_t *)"hello", 5, "plane_2.jpg",
              "not a JPEG");
    /* the entropy-coded data overwritten */
    for (i = n / 2; i < n - 2; i++)
        jpg[i] = (uint8_t)(i * 131);
    file_case("base", "plane_0.jpg", jpg, n, "plane_0.jpg", NULL);
    for (i = 0; i < sizeof junk; i++)
        junk[i] = (uint8_t)(i * 77 + 3);
    junk[0] = 0xFF;
    junk[1] = 0xD8;
    file_case("base", "plane_0.jpg", junk, sizeof junk, "plane_0.jpg", NULL);
    file_case("rbf", "materials.bin", NULL, 0, "materials.bin", "basis");
    file_case("rbf", "materials.bin", junk, sizeof junk, "materials.bin",
              "64 bytes");
    free(jpg);
    /* every prefix of the JSON is refused with a message */
    {
        size_t len = strlen(base_json), cut;
        for (cut = 0; cut < len; cut++) {
            rti_image im;
            char err[512] = "";
            assert_int_equal(relight_info_parse(base_json, cut, &im, err,
                                                sizeof err), -1);
            assert_true(err[0] != 0);
        }
    }
}

static void test_writer_refuses(void **state)
{
    rti_image im;
    char err[1024], p[600];
    struct stat st;
    size_t n;
    uint8_t *before, *after;
    (void)state;
    make_image(&im, RTI_BASIS_HSH, RTI_COLOUR_RGB, 9, 5, 9);
    /* into the non-empty base folder: refused, base unchanged */
    snprintf(p, sizeof p, "%s/info.json", tmp("base"));
    before = ts_read_file(p, &n);
    assert_int_equal(relight_dir_write(tmp("base"), &im, 90, err, sizeof err), -1);
    assert_non_null(strstr(err, "not empty"));
    after = ts_read_file(p, &n);
    assert_string_equal(before, after);
    free(before);
    free(after);
    /* an inconsistent image: no folder at all */
    im.nplanes = 26;
    assert_int_equal(relight_dir_write(tmp("new"), &im, 90, err, sizeof err), -1);
    assert_non_null(strstr(err, "27 planes"));
    assert_int_equal(stat(tmp("new"), &st), -1);
    im.nplanes = 27;
    im.bias[4] = INFINITY;
    assert_int_equal(relight_dir_write(tmp("new"), &im, 90, err, sizeof err), -1);
    assert_int_equal(stat(tmp("new"), &st), -1);
    im.bias[4] = 0;
    assert_int_equal(relight_dir_write(tmp("new"), &im, 101, err, sizeof err), -1);
    assert_int_equal(stat(tmp("new"), &st), -1);
    /* .rti convention with a zero scale cannot be said in relight's */
    im.quant = RTI_QUANT_RTI;
    im.scale[3] = 0;
    assert_int_equal(relight_dir_write(tmp("new"), &im, 90, err, sizeof err), -1);
    assert_non_null(strstr(err, "plane 3"));
    assert_int_equal(stat(tmp("new"), &st), -1);
    /* an empty folder is filled */
    im.scale[3] = 1;
    assert_int_equal(mkdir(tmp("new"), 0755), 0);
    assert_int_equal(relight_dir_write(tmp("new"), &im, 90, err, sizeof err), 0);
    assert_int_equal(count_entries(tmp("new"), "plane_"), 9);
    assert_int_equal(count_entries(tmp_root, "new.tmp"), 0);
    rm_dir(tmp("new"));
    rti_image_free(&im);
}

static int setup(void **state)
{
    (void)state;
    snprintf(tmp_root, sizeof tmp_root, "/tmp/ptlf-test-relight-XXXXXX");
    return mkdtemp(tmp_root) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    rm_dir(tmp("base"));
    rm_dir(tmp("rbf"));
    rm_dir(tmp("case"));
    free(base_json);
    rmdir(tmp_root);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_real_sets),
        cmocka_unit_test(test_every_kind_round_trips),
        cmocka_unit_test(test_rti_to_relight),
        cmocka_unit_test(test_light_frame),
        cmocka_unit_test(test_lying_json),
        cmocka_unit_test(test_broken_files),
        cmocka_unit_test(test_writer_refuses),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
