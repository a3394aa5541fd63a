/*
 * test_materials.c - asset materials to 3D PTMs (material_convert.c,
 * material_mtl.c, the glTF reader of mesh_draco.cc) and the renderer's
 * layered path, against expectations written here from the mapping in
 * README "Materials", not from the code:
 *   - the fitted luminance PTM of a texel follows kd (n.l) under a tilted
 *     normal, including the attached shadow, within the biquadratic's
 *     fit error;
 *   - a glTF quad written by the test (constant sRGB base colour, constant
 *     tilted normal map, roughness 1, metalness 0) rendered head-on gives
 *     c (n.l) + c / max(c) F0 (e + 8) / 8 (n.l) (n.h) at the centre;
 *   - the same quad as OBJ + MTL, and two materials on one mesh, each
 *     triangle drawn with its own;
 *   - bad assets (missing buffer, broken image, zero-length normals, an
 *     unsupported required extension, a truncated image) fail with exit
 *     1, a message naming the file and the material, and no output;
 *   - car.drc with CesiumMilkTruck.png (skipped without ../shared).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "png_out.h"
#include "test_acquire_support.h"

static double srgb(double v)
{
    return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
}

static void test_mapping(void **state)
{
    double c[3] = {0.5, 0.25, 0.1}, kd, ks, ch[3];
    (void)state;
    /* e = 2 / r^4 - 2, clamped to 1 .. 1000 */
    assert_true(fabs(material_exponent_of_roughness(0.5) - 30) < 1e-9);
    assert_true(fabs(material_exponent_of_roughness(1) - 1) < 1e-9);
    assert_true(fabs(material_exponent_of_roughness(0.05) - 1000) < 1e-9);
    material_pbr_weights(c, 0, 30, &kd, &ks, ch);
    assert_true(fabs(kd - 0.5) < 1e-12);
    assert_true(fabs(ks - 0.04 * 38 / 8) < 1e-12);
    assert_true(fabs(ch[1] - 0.5) < 1e-12 && fabs(ch[0] - 1) < 1e-12);
    material_pbr_weights(c, 1, 30, &kd, &ks, ch);
    assert_true(fabs(kd) < 1e-12 && fabs(ks - 0.5 * 38 / 8) < 1e-12);
}

static void test_texel_lambert(void **state)
{
    double n[3] = {0.35, -0.25, 1}, l = sqrt(0.35 * 0.35 + 0.0625 + 1), a[6],
           worst = 0, worst_shadow = 0;
    int i, j;
    (void)state;
    for (i = 0; i < 3; i++)
        n[i] /= l;
    material_texel_ptm(n, 0.8, 0, 1, a);
    for (i = 0; i < 8; i++)
        for (j = 0; j < 16; j++) {
            double el = (20 + 10 * i) * PI / 180, az = 2 * PI * j / 16;
            double d[3] = {cos(el) * cos(az), cos(el) * sin(az), sin(el)};
            double nl = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
            double want = 0.8 * (nl > 0 ? nl : 0), got = ptm_eval(a, d[0], d[1]);
            if (nl > 0.3)
                worst = fmax(worst, fabs(got - want));
            else if (nl < -0.05)
                worst_shadow = fmax(worst_shadow, got);
        }
    /* a biquadratic of a clamped cosine: within 0.08 of 0.8 where lit */
    print_message("  lit: worst |PTM - 0.8 n.l| %.3f; attached shadow: "
                  "largest PTM %.3f\n", worst, worst_shadow);
    assert_true(worst < 0.08);
    assert_true(worst_shadow < 0.12);
}

/* ---- synthetic assets ---- */

static char dir[512];

static void path_in(char *buf, size_t cap, const char *name)
{
    snprintf(buf, cap, "%s/%s", dir, name);
}

static void write_const_png(const char *name, uint32_t w, uint32_t h,
                            const uint8_t rgb[3])
{
    char p[768];
    uint8_t *img = malloc((size_t)w * h * 3);
    size_t i;
    assert_non_null(img);
    for (i = 0; i < (size_t)w * h; i++)
        memcpy(img + 3 * i, rgb, 3);
    path_in(p, sizeof p, name);
    assert_int_equal(png_write_rgb(p, img, w, h, NULL, 0), 0);
    free(img);
}

static void write_file(const char *name, const void *data, size_t n)
{
    char p[768];
    FILE *f;
    path_in(p, sizeof p, name);
    f = fopen(p, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    fclose(f);
}

/* A 2x2 quad in z = 0 facing +z: two triangles, material `mat0` for the
 * first and `mat1` for the second when two is set. extra goes into the
 * top-level JSON object (extensions). */
static void write_gltf(const char *name, const char *bin, int two,
                       const char *normal_img, const char *extra)
{
    /* glTF UV: v = 0 at the top of the image, i.e. at y = +1 */
    float pos[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    float nrm[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
    uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    uint8_t buf[140];
    char json[4096];
    int n;
    memcpy(buf, pos, 48);
    memcpy(buf + 48, nrm, 48);
    memcpy(buf + 96, uv, 32);
    memcpy(buf + 128, idx, 12);
    write_file("quad.bin", buf, sizeof buf);
    n = snprintf(json, sizeof json,
        "{\"asset\":{\"version\":\"2.0\"},%s\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
        "\"nodes\":[{\"mesh\":0}],"
        "\"meshes\":[{\"primitives\":[%s]}],"
        "\"materials\":[{\"name\":\"mat0\",\"pbrMetallicRoughness\":{"
        "\"baseColorTexture\":{\"index\":0},\"metallicFactor\":0,"
        "\"roughnessFactor\":1}%s%s},"
        "{\"name\":\"mat1\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.2,0.4,0.8,1],"
        "\"metallicFactor\":0,\"roughnessFactor\":1}}],"
        "\"textures\":[{\"source\":0}%s],"
        "\"images\":[{\"uri\":\"base.png\"}%s%s%s],"
        "\"buffers\":[{\"uri\":\"%s\",\"byteLength\":140}],"
        "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":48},"
        "{\"buffer\":0,\"byteOffset\":48,\"byteLength\":48},"
        "{\"buffer\":0,\"byteOffset\":96,\"byteLength\":32},"
        "{\"buffer\":0,\"byteOffset\":128,\"byteLength\":%d}%s],"
        "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":4,"
        "\"type\":\"VEC3\",\"min\":[-1,-1,0],\"max\":[1,1,0]},"
        "{\"bufferView\":1,\"componentType\":5126,\"count\":4,\"type\":\"VEC3\"},"
        "{\"bufferView\":2,\"componentType\":5126,\"count\":4,\"type\":\"VEC2\"},"
        "{\"bufferView\":3,\"componentType\":5123,\"count\":%d,\"type\":\"SCALAR\"}%s]}",
        extra ? extra : "",
        two ? "{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,\"TEXCOORD_0\":2},"
              "\"indices\":3,\"material\":0},"
              "{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,\"TEXCOORD_0\":2},"
              "\"indices\":4,\"material\":1}"
            : "{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,\"TEXCOORD_0\":2},"
              "\"indices\":3,\"material\":0}",
        normal_img ? ",\"normalTexture\":{\"index\":1}" : "", "",
        normal_img ? ",{\"source\":1}" : "",
        normal_img ? ",{\"uri\":\"" : "", normal_img ? normal_img : "",
        normal_img ? "\"}" : "", bin, two ? 6 : 12,
        two ? ",{\"buffer\":0,\"byteOffset\":134,\"byteLength\":6}" : "",
        two ? 3 : 6,
        two ? ",{\"bufferView\":4,\"componentType\":5123,\"count\":3,"
              "\"type\":\"SCALAR\"}" : "");
    assert_true(n > 0 && (size_t)n < sizeof json);
    write_file(name, json, (size_t)n);
}

static const uint8_t base_rgb[3] = {200, 120, 60};
static double tilt[3]; /* the normal map's normal, as stored */

static void make_assets(void)
{
    uint8_t nm[3];
    double t[3] = {0.3, 0.2, 1}, l = sqrt(0.09 + 0.04 + 1);
    int k;
    snprintf(dir, sizeof dir, "/tmp/ptlf-materials-%d", (int)getpid());
    mkdir(dir, 0700);
    for (k = 0; k < 3; k++) {
        double v = floor((t[k] / l + 1) / 2 * 255 + 0.5);
        nm[k] = (uint8_t)v;
        tilt[k] = 2 * v / 255 - 1;
    }
    l = sqrt(tilt[0] * tilt[0] + tilt[1] * tilt[1] + tilt[2] * tilt[2]);
    for (k = 0; k < 3; k++)
        tilt[k] /= l;
    write_const_png("base.png", 8, 8, base_rgb);
    write_const_png("normal.png", 8, 8, nm);
    write_gltf("quad.gltf", "quad.bin", 0, "normal.png", NULL);
}

/* Render the asset head-on (eye on the axis), no shadows; centre pixel. */
static int render_centre(const char *asset, const double light[3], float out[3],
                         int with_bg, float *corners)
{
    scene_source src;
    render_mesh_params p;
    mesh m;
    material mat;
    char err[2048], path[768];
    static float rgb[64 * 64 * 3];
    path_in(path, sizeof path, asset);
    scene_source_default(&src);
    src.mesh_path = path;
    if (scene_load(&src, &m, &mat, err, sizeof err) != 0) {
        print_message("  %s\n", err);
        return -1;
    }
    render_mesh_defaults(&p);
    p.width = p.height = 64;
    p.gl.shadows = 0;
    p.has_background = with_bg;
    memcpy(p.light, light, sizeof p.light);
    if (render_mesh(&m, &mat, &p, NULL, rgb, err, sizeof err) != 0) {
        print_message("  %s\n", err);
        mesh_free(&m);
        material_free(&mat);
        return -1;
    }
    /* the centre of a 64x64 image: average of the four middle pixels */
    for (int k = 0; k < 3; k++)
        out[k] = (rgb[3 * (31 * 64 + 31) + k] + rgb[3 * (31 * 64 + 32) + k] +
                  rgb[3 * (32 * 64 + 31) + k] + rgb[3 * (32 * 64 + 32) + k]) / 4;
    if (corners) { /* near the lower-right and upper-left corners */
        for (int k = 0; k < 3; k++) {
            corners[k] = rgb[3 * (44 * 64 + 44) + k];
            corners[3 + k] = rgb[3 * (19 * 64 + 19) + k];
        }
    }
    mesh_free(&m);
    material_free(&mat);
    return 0;
}

/* Analytic: c (n.l) + c / max(c) * 0.04 (1 + 8) / 8 (n.l) (n.h), v = +z. */
static void expect(const double c[3], const double n[3], const double lw[3],
                   double want[3])
{
    double l[3], h[3], ll = sqrt(lw[0] * lw[0] + lw[1] * lw[1] + lw[2] * lw[2]),
           hl, nl, nh, mx = fmax(c[0], fmax(c[1], c[2]));
    int k;
    for (k = 0; k < 3; k++)
        l[k] = lw[k] / ll;
    h[0] = l[0];
    h[1] = l[1];
    h[2] = l[2] + 1;
    hl = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    nl = fmax(0, n[0] * l[0] + n[1] * l[1] + n[2] * l[2]);
    nh = fmax(0, (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) / hl);
    for (k = 0; k < 3; k++)
        want[k] = c[k] * nl + c[k] / mx * 0.04 * 9 / 8 * nl * nh;
}

static void test_gltf_quad(void **state)
{
    static const double lights[3][3] = {{0.5, 0.3, 1}, {-0.6, 0.2, 0.8},
                                        {0.1, -0.9, 0.5}};
    double c[3], worst = 0;
    int i, k;
    (void)state;
    ta_env();
    make_assets();
    for (k = 0; k < 3; k++)
        c[k] = srgb(base_rgb[k] / 255.0);
    for (i = 0; i < 3; i++) {
        float got[3];
        double want[3];
        assert_int_equal(render_centre("quad.gltf", lights[i], got, 0, NULL), 0);
        expect(c, tilt, lights[i], want);
        for (k = 0; k < 3; k++)
            worst = fmax(worst, fabs(got[k] - want[k]));
        print_message("  light %d: got %.3f %.3f %.3f, Lambert + highlight "
                      "%.3f %.3f %.3f\n", i, got[0], got[1], got[2], want[0],
                      want[1], want[2]);
    }
    assert_true(worst < 0.04); /* the biquadratic's fit error */
}

static void test_obj_mtl(void **state)
{
    static const char obj[] =
        "mtllib quad.mtl\n"
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "vn 0 0 1\n"
        "usemtl left\nf 1/1/1 2/2/1 3/3/1\n"
        "usemtl right\nf 1/1/1 3/3/1 4/4/1\n";
    static const char mtl[] =
        "newmtl right\nKd 0.1 0.6 0.2\nPr 1\n"
        "newmtl left\nKd 0.7 0.3 0.2\nPr 1\nnorm normal.png\n";
    const double light[3] = {0.5, 0.3, 1};
    double c0[3] = {0.7, 0.3, 0.2}, c1[3] = {0.1, 0.6, 0.2}, flat[3] = {0, 0, 1},
           w0[3], w1[3];
    float got[3], corners[6];
    int k;
    (void)state;
    ta_env();
    make_assets();
    write_file("quad.obj", obj, sizeof obj - 1);
    write_file("quad.mtl", mtl, sizeof mtl - 1);
    assert_int_equal(render_centre("quad.obj", light, got, 0, corners), 0);
    /* lower right: triangle 1 (left, normal map), upper left: 2 (flat) */
    expect(c0, tilt, light, w0);
    expect(c1, flat, light, w1);
    for (k = 0; k < 3; k++) {
        assert_true(fabs(corners[k] - w0[k]) < 0.05);
        assert_true(fabs(corners[3 + k] - w1[k]) < 0.05);
    }
}

static void test_two_materials(void **state)
{
    const double light[3] = {0.2, 0.3, 1};
    double c0[3], c1[3] = {0.2, 0.4, 0.8}, w0[3], w1[3], flat[3] = {0, 0, 1};
    float got[3], corners[6];
    int k;
    (void)state;
    ta_env();
    make_assets();
    for (k = 0; k < 3; k++)
        c0[k] = srgb(base_rgb[k] / 255.0);
    write_gltf("two.gltf", "quad.bin", 1, NULL, NULL);
    /* re-write the buffer with a second index list: triangle 0 2 3 */
    {
        float pos[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
        float nrm[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
        float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
        uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
        uint8_t buf[140];
        memcpy(buf, pos, 48);
        memcpy(buf + 48, nrm, 48);
        memcpy(buf + 96, uv, 32);
        memcpy(buf + 128, idx, 12);
        write_file("quad.bin", buf, sizeof buf);
    }
    assert_int_equal(render_centre("two.gltf", light, got, 0, corners), 0);
    expect(c0, flat, light, w0);
    expect(c1, flat, light, w1);
    for (k = 0; k < 3; k++) {
        assert_true(fabs(corners[k] - w0[k]) < 0.04);
        assert_true(fabs(corners[3 + k] - w1[k]) < 0.04);
    }
}

/* ---- bad input through the CLI ---- */

static int run_capture(const char *const *args, char *errbuf, size_t cap)
{
    char log[768];
    pid_t pid;
    int st = 0;
    FILE *f;
    size_t n;
    path_in(log, sizeof log, "stderr.txt");
    pid = fork();
    if (pid == 0) {
        if (!freopen(log, "w", stderr))
            _exit(126);
        alarm(60);
        execv("build/ptlf", (char *const *)args);
        _exit(127);
    }
    waitpid(pid, &st, 0);
    errbuf[0] = 0;
    if ((f = fopen(log, "r"))) {
        n = fread(errbuf, 1, cap - 1, f);
        errbuf[n] = 0;
        fclose(f);
    }
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void bad_case(const char *asset, const char *want1, const char *want2)
{
    char in[768], out[768], err[4096];
    const char *args[] = {"build/ptlf", "render-mesh", in, "--size", "32",
                          "-o", out, NULL};
    path_in(in, sizeof in, asset);
    path_in(out, sizeof out, "bad.png");
    unlink(out);
    assert_int_equal(run_capture(args, err, sizeof err), 1);
    print_message("  %s", err);
    assert_non_null(strstr(err, want1));
    if (want2)
        assert_non_null(strstr(err, want2));
    assert_int_equal(access(out, F_OK), -1);
}

static void test_bad_assets(void **state)
{
    static const uint8_t zero[3] = {128, 128, 128};
    char p[768];
    uint8_t *png;
    size_t n;
    (void)state;
    if (access("build/ptlf", X_OK) != 0) {
        printf("  (skipped: build/ptlf not found)\n");
        return;
    }
    make_assets();
    write_gltf("nobuf.gltf", "missing.bin", 0, NULL, NULL);
    bad_case("nobuf.gltf", "nobuf.gltf", NULL);
    write_gltf("noimg.gltf", "quad.bin", 0, "absent.png", NULL);
    bad_case("noimg.gltf", "mat0", "absent.png");
    write_file("broken.png", "\x89PNG\r\n\x1a\nnot really", 18);
    write_gltf("broken.gltf", "quad.bin", 0, "broken.png", NULL);
    bad_case("broken.gltf", "mat0", "broken.png");
    /* a PNG cut short: its header declares more rows than it holds */
    path_in(p, sizeof p, "normal.png");
    png = ts_read_file(p, &n);
    assert_non_null(png);
    write_file("short.png", png, n - 20);
    free(png);
    write_gltf("short.gltf", "quad.bin", 0, "short.png", NULL);
    bad_case("short.gltf", "mat0", "short.png");
    write_const_png("zero.png", 4, 4, zero);
    write_gltf("zero.gltf", "quad.bin", 0, "zero.png", NULL);
    bad_case("zero.gltf", "zero-length", "mat0");
    write_gltf("ext.gltf", "quad.bin", 0, NULL,
               "\"extensionsUsed\":[\"EXT_not_a_thing\"],"
               "\"extensionsRequired\":[\"EXT_not_a_thing\"],");
    bad_case("ext.gltf", "ext.gltf", "EXT_not_a_thing");
}

static void test_car(void **state)
{
    char mesh_p[1100], tex[1100], out[256], err[4096];
    const char *args[] = {"build/ptlf", "render-mesh", mesh_p, "--flip-v",
                          "--base-color", tex, "--eye", "2,1,2.5",
                          "--size", "64", "-o", out, NULL};
    const char *dirm = ta_mesh_dir();
    (void)state;
    if (!dirm || access("build/ptlf", X_OK) != 0) {
        printf("  (skipped: ../shared/data/meshes or build/ptlf not found)\n");
        return;
    }
    snprintf(mesh_p, sizeof mesh_p, "%s/car.drc", dirm);
    snprintf(tex, sizeof tex, "%s/CesiumMilkTruck.png", dirm);
    ts_temp_path(out, sizeof out, "car.png");
    assert_int_equal(run_capture(args, err, sizeof err), 0);
    assert_int_equal(access(out, F_OK), 0);
    unlink(out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mapping),
        cmocka_unit_test(test_texel_lambert),
        cmocka_unit_test(test_gltf_quad),
        cmocka_unit_test(test_obj_mtl),
        cmocka_unit_test(test_two_materials),
        cmocka_unit_test(test_bad_assets),
        cmocka_unit_test(test_car),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    if (dir[0]) {
        char cmd[600];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
        if (system(cmd) != 0)
            rc = rc ? rc : 1;
    }
    return rc;
}
