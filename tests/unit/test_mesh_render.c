/*
 * test_mesh_render.c - the 3D PTM renderer (render_mesh.h, gl_ptm.h) with
 * a perspective camera:
 *   - a flat quad with a known PTM seen head-on gives colour = L(l) * C of
 *     the texture at each pixel's exact UV (tangent frame, UV origin,
 *     light transform, perspective rays);
 *   - a small quad above a big one casts the shadow the geometry predicts,
 *     and nothing else is darkened (no acne);
 *   - the §4.2 estimate recovers the normal and the diffuse/specular split
 *     of a PTM fitted to Blinn-Phong samples, and leaves a Lambertian
 *     texel without a specular part;
 *   - `ptlf render-mesh` writes a PNG, and refuses bad arguments.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "ptm_fit.h"
#include "test_acquire_support.h"

#define W 128

static void test_quad_perspective(void **state)
{
    static float rgb[W * W * 3];
    static uint8_t got[W * W * 3], want[W * W * 3], mask[W * W];
    render_session s;
    render_mesh_params p;
    mesh m;
    material mat;
    char err[2048];
    double h, p_db, rms = 0;
    uint32_t i, j;
    size_t n = 0;
    (void)state;
    ta_env();
    ta_known_texture(&mat);
    assert_int_equal(mesh_builtin_quad(&m, 4, err, sizeof err), 0);
    assert_int_equal(mesh_prepare(&m, NULL, err, sizeof err), 0);
    h = m.pos[0][0] < 0 ? -m.pos[0][0] : m.pos[0][0];
    render_mesh_defaults(&p);
    p.width = p.height = W;
    p.gl.specular = 0; /* seen from a point: v varies over the image */
    p.light[0] = 0.4;
    p.light[1] = -0.3;
    p.light[2] = 1;
    assert_int_equal(render_session_init(&s, &m, &mat, &p.gl, 2, err, sizeof err), 0);
    assert_int_equal(render_session_perspective(&s, &p, got, rgb, err, sizeof err), 0);
    {
        double ln = sqrt(0.16 + 0.09 + 1), lx = 0.4 / ln, ly = -0.3 / ln;
        double ty = tan(p.fov_deg * PI / 360), tx = ty;
        memset(want, 0, sizeof want);
        for (j = 0; j < W; j++)
            for (i = 0; i < W; i++) {
                double sx = 2.0 * (i + 0.5) / W - 1, sy = 1 - 2.0 * (j + 0.5) / W;
                double d[3] = {sx * tx, sy * ty, -1}, t = 3, x, y, u, v, a[6], L;
                size_t q = (size_t)j * W + i;
                int k;
                x = t * d[0]; /* the ray from (0, 0, 3) meets z = 0 at t = 3 */
                y = t * d[1];
                mask[q] = fabs(x) < h * 0.98 && fabs(y) < h * 0.98;
                if (!mask[q])
                    continue;
                n++;
                u = (x / h + 1) / 2;
                v = (y / h + 1) / 2;
                for (k = 0; k < 6; k++)
                    a[k] = ta_sample(mat.coef + (size_t)k * TEX * TEX, u, v);
                L = fmax(0, ptm_eval(a, lx, ly));
                for (k = 0; k < 3; k++) {
                    double c = floor(255 * L * ta_sample(mat.chroma + (size_t)k * TEX * TEX, u, v) + 0.5);
                    want[3 * q + k] = (uint8_t)(c > 255 ? 255 : c);
                }
            }
    }
    p_db = ta_psnr(got, want, mask, W * W, &rms);
    printf("  head-on quad, perspective, %zu pixels: PSNR %.1f dB (rms %.2f) "
           "against L(l) * C of the texture\n", n, p_db, rms);
    assert_true(n > 3000);
    assert_true(p_db > 45);
    {
        /* --background: pixels that see no surface get the colour, the
         * quad's own pixels stay as they were (even where they are dark) */
        static uint8_t bg[W * W * 3];
        double ty = tan(p.fov_deg * PI / 360);
        size_t inside = 0, outside = 0;
        p.has_background = 1;
        p.background[0] = 255;
        p.background[1] = 0;
        p.background[2] = 255;
        assert_int_equal(render_session_perspective(&s, &p, bg, rgb, err, sizeof err), 0);
        for (j = 0; j < W; j++)
            for (i = 0; i < W; i++) {
                size_t q = (size_t)j * W + i;
                double x = 3 * (2.0 * (i + 0.5) / W - 1) * ty,
                       y = 3 * (1 - 2.0 * (j + 0.5) / W) * ty;
                if (mask[q]) {
                    assert_memory_equal(bg + 3 * q, got + 3 * q, 3);
                    inside++;
                } else if (fabs(x) > h * 1.02 || fabs(y) > h * 1.02) {
                    assert_int_equal(bg[3 * q], 255);
                    assert_int_equal(bg[3 * q + 1], 0);
                    assert_int_equal(bg[3 * q + 2], 255);
                    outside++;
                }
            }
        assert_true(inside == n && outside > 1000);
    }
    render_session_free(&s);
    mesh_free(&m);
    material_free(&mat);
}

/* The real coin PTM (HP LRGB, 500x500) on the head-on quad, zoomed in so
 * that texels are magnified (level 0): colour = L(l) * C bilinearly at
 * each pixel's UV, the coin upright (file row 0 at the bottom). */
static void test_real_ptm(void **state)
{
    static float rgb[W * W * 3];
    static uint8_t got[W * W * 3], want[W * W * 3];
    char path[1200], err[2048];
    const char *sh = getenv("PTLF_SHARED");
    render_session s;
    render_mesh_params p;
    mesh m;
    material mat;
    double h, db, rms = 0, ty, lx, ly, ln;
    uint32_t i, j, tw;
    (void)state;
    snprintf(path, sizeof path, "%s/data/ptm/Athenian_Tetradrachma_Obv.ptm",
             sh ? sh : "../shared");
    if (access(path, R_OK) != 0)
        snprintf(path, sizeof path,
                 "/work/shared/data/ptm/Athenian_Tetradrachma_Obv.ptm");
    if (access(path, R_OK) != 0) {
        printf("  (skipped: no real PTM; set PTLF_SHARED to the folder holding "
               "data/ptm)\n");
        return;
    }
    ta_env();
    assert_int_equal(material_load(path, &mat, err, sizeof err), 0);
    assert_int_equal(mat.width, 500);
    tw = mat.width;
    assert_int_equal(mesh_builtin_quad(&m, 2, err, sizeof err), 0);
    assert_int_equal(mesh_prepare(&m, NULL, err, sizeof err), 0);
    h = fabs(m.pos[0][0]);
    render_mesh_defaults(&p);
    p.width = p.height = W;
    p.fov_deg = 5;
    p.gl.specular = 0;
    p.light[0] = -0.3;
    p.light[1] = 0.4;
    p.light[2] = 1;
    ln = sqrt(0.09 + 0.16 + 1);
    lx = -0.3 / ln;
    ly = 0.4 / ln;
    assert_int_equal(render_session_init(&s, &m, &mat, &p.gl, 2, err, sizeof err), 0);
    assert_int_equal(render_session_perspective(&s, &p, got, rgb, err, sizeof err), 0);
    ty = tan(p.fov_deg * PI / 360);
    for (j = 0; j < W; j++)
        for (i = 0; i < W; i++) {
            double x = 3 * (2.0 * (i + 0.5) / W - 1) * ty,
                   y = 3 * (1 - 2.0 * (j + 0.5) / W) * ty;
            double u = (x / h + 1) / 2, v = (y / h + 1) / 2, a[6], L = 0, fx, fy;
            size_t q = (size_t)j * W + i;
            int k;
            /* bilinear at level 0 of a tw x tw texture, v up */
            fx = u * tw - 0.5;
            fy = v * tw - 0.5;
            for (k = 0; k < 9; k++) {
                long x0 = (long)floor(fx), y0 = (long)floor(fy);
                double ax = fx - x0, ay = fy - y0, r = 0;
                const float *pl = k < 6 ? mat.coef + (size_t)k * tw * tw
                                        : mat.chroma + (size_t)(k - 6) * tw * tw;
                int di, dj;
                for (dj = 0; dj < 2; dj++)
                    for (di = 0; di < 2; di++) {
                        long xx = x0 + di, yy = y0 + dj;
                        r += (di ? ax : 1 - ax) * (dj ? ay : 1 - ay) *
                             pl[(size_t)(tw - 1 - yy) * tw + (size_t)xx];
                    }
                if (k < 6)
                    a[k] = r;
                else {
                    double c;
                    if (k == 6) {
                        L = fmax(0, ptm_eval(a, lx, ly));
                    }
                    c = floor(255 * L * r + 0.5);
                    want[3 * q + (k - 6)] = (uint8_t)(c > 255 ? 255 : c);
                }
            }
        }
    db = ta_psnr(got, want, NULL, W * W, &rms);
    printf("  real coin PTM (500x500 LRGB) on the quad, zoomed to magnify: "
           "PSNR %.1f dB (rms %.2f) against the file's PTM\n", db, rms);
    assert_true(db > 45);
    render_session_free(&s);
    mesh_free(&m);
    material_free(&mat);
}

/* A uniform texture: a5 only, white. */
static void flat_material(material *mat, double a5)
{
    size_t i, px = 4 * 4;
    memset(mat, 0, sizeof *mat);
    mat->width = mat->height = 4;
    mat->coef = calloc(6 * px, sizeof(float));
    mat->chroma = malloc(3 * px * sizeof(float));
    for (i = 0; i < px; i++)
        mat->coef[5 * px + i] = (float)a5;
    for (i = 0; i < 3 * px; i++)
        mat->chroma[i] = 1;
}

static void test_cast_shadow(void **state)
{
    static float rgb[W * W * 3], rgb0[W * W * 3];
    render_session s, s0;
    render_mesh_params p;
    gl_ptm_options o;
    mesh m;
    material mat;
    char err[2048];
    uint32_t i, j;
    size_t in_shadow = 0, lit = 0, dark_in = 0, dark_lit = 0;
    double lx = 1, lz = 1, off, worst_lit = 0;
    (void)state;
    ta_env();
    flat_material(&mat, 0.8);
    /* base [-1,1]^2 at z = 0, occluder [-0.3,0.3]^2 at z = 0.5 */
    assert_int_equal(ta_occluder_scene(&m, err, sizeof err), 0);
    render_mesh_defaults(&p);
    p.width = p.height = W;
    p.light[0] = lx;
    p.light[1] = 0;
    p.light[2] = lz;
    p.eye[2] = 3.5;
    o = p.gl;
    assert_int_equal(render_session_init(&s, &m, &mat, &o, 2, err, sizeof err), 0);
    assert_int_equal(render_session_perspective(&s, &p, NULL, rgb, err, sizeof err), 0);
    render_session_free(&s);
    o.shadows = 0;
    assert_int_equal(render_session_init(&s0, &m, &mat, &o, 2, err, sizeof err), 0);
    assert_int_equal(render_session_perspective(&s0, &p, NULL, rgb0, err, sizeof err), 0);
    render_session_free(&s0);
    /* the occluder's shadow on the base: shifted by -0.5 * lx / lz in x */
    off = -0.5 * lx / lz;
    {
        double ty = tan(p.fov_deg * PI / 360);
        for (j = 0; j < W; j++)
            for (i = 0; i < W; i++) {
                double sx = 2.0 * (i + 0.5) / W - 1, sy = 1 - 2.0 * (j + 0.5) / W;
                double dx = sx * ty, dy = sy * ty, x, y, xo, yo;
                size_t q = (size_t)j * W + i;
                /* ray from (0, 0, 3.5): hits the occluder plane first? */
                xo = 3.0 * dx;
                yo = 3.0 * dy;
                if (fabs(xo) < 0.3 + 0.02 && fabs(yo) < 0.3 + 0.02)
                    continue; /* the occluder (or its edge) itself */
                x = 3.5 * dx;
                y = 3.5 * dy;
                if (fabs(x) > 0.97 || fabs(y) > 0.97)
                    continue;
                if (fabs(x - off) < 0.3 - 0.03 && fabs(y) < 0.3 - 0.03) {
                    in_shadow++;
                    dark_in += rgb[3 * q] < 0.05f;
                } else if (fabs(x - off) > 0.3 + 0.03 || fabs(y) > 0.3 + 0.03) {
                    lit++;
                    dark_lit += rgb[3 * q] < 0.5f * rgb0[3 * q];
                    worst_lit = fmax(worst_lit, fabs(rgb[3 * q] - rgb0[3 * q]));
                }
            }
    }
    printf("  cast shadow: %zu of %zu pixels inside the predicted shadow are "
           "dark; %zu of %zu outside darkened (largest change outside %.4f)\n",
           dark_in, in_shadow, dark_lit, lit, worst_lit);
    assert_true(in_shadow > 100);
    assert_int_equal(dark_in, in_shadow);
    assert_int_equal(dark_lit, 0);
    assert_true(worst_lit < 1e-3);
    mesh_free(&m);
    material_free(&mat);
}

/* Luminance of a Blinn-Phong surface (paper Eq. 6) seen from (0, 0, 1). */
static double blinn(const double n[3], const double l[3], double kd, double ks,
                    double e)
{
    double h[3] = {l[0], l[1], l[2] + 1}, hl, nl, nh;
    hl = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    nl = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
    nh = (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) / hl;
    if (nl <= 0)
        return 0;
    return nl * (kd + ks * pow(fmax(nh, 0), e));
}

static void test_specular_estimate(void **state)
{
    /* a dense dome of lights, as a PTM capture would have */
    double dir[200][3], lum[200];
    ptm_fit fit;
    char err[256];
    uint32_t n = 0, i;
    int r, a, c;
    static const struct {
        double tilt, kd, ks, e;
    } cases[4] = {{0.0, 1.0, 0.0, 16}, {0.3, 1.0, 0.0, 16}, {0.2, 0.6, 0.4, 16},
                  {0.35, 0.5, 0.5, 32}};
    (void)state;
    for (r = 1; r <= 8; r++)
        for (a = 0; a < 4 * r; a++) {
            double el = (90.0 - 10.0 * r) * PI / 180, az = 2 * PI * a / (4 * r);
            dir[n][0] = cos(el) * cos(az);
            dir[n][1] = cos(el) * sin(az);
            dir[n][2] = sin(el);
            n++;
        }
    dir[n][0] = 0;
    dir[n][1] = 0;
    dir[n][2] = 1;
    n++;
    assert_int_equal(ptm_fit_init(&fit, (const double(*)[3])dir, n, NULL, err, sizeof err), 0);
    for (c = 0; c < 4; c++) {
        double nt[3] = {sin(cases[c].tilt), 0, cos(cases[c].tilt)}, coef[6],
               ne[3], rks, kd, ks, ang;
        for (i = 0; i < n; i++)
            lum[i] = blinn(nt, dir[i], cases[c].kd, cases[c].ks, cases[c].e);
        ptm_fit_apply(&fit, lum, coef);
        material_specular_texel(coef, cases[c].e, ne, &rks, &kd, &ks);
        ang = acos(fmin(1, ne[0] * nt[0] + ne[1] * nt[1] + ne[2] * nt[2])) * 180 / PI;
        printf("  texel with normal tilted %.0f deg, kd %.1f ks %.1f n %.0f: "
               "normal off by %.1f deg, kd %.2f ks %.2f (rho ks %.3f)\n",
               cases[c].tilt * 180 / PI, cases[c].kd, cases[c].ks, cases[c].e,
               ang, kd, ks, rks);
        assert_true(ang < 12);
        if (cases[c].ks == 0)
            assert_true(ks < 0.1);
        else if (cases[c].e <= 16)
            assert_true(ks > 0.1);
        /* a lobe as narrow as n = 32 is beyond a biquadratic: the fitted
         * PTM is a smooth bump, which Eq. 8 rightly reads as diffuse */
    }
    ptm_fit_free(&fit);
}

static int run(const char *const *args)
{
    pid_t pid = fork();
    int st = 0;
    if (pid == 0) {
        freopen("/dev/null", "w", stderr);
        alarm(60);
        execv("build/ptlf", (char *const *)args);
        _exit(127);
    }
    waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_cli(void **state)
{
    char out[256];
    const char *ok[] = {"build/ptlf", "render-mesh", "builtin", "--eye", "0,1.5,3",
                        "--light", "1,1,1", "--size", "64x48", "--fov", "35",
                        "--texture-size", "32", "-o", out, NULL};
    const char *bad_vec[] = {"build/ptlf", "render-mesh", "builtin", "--eye", "0,1",
                             "-o", out, NULL};
    const char *no_mesh[] = {"build/ptlf", "render-mesh", "-o", out, NULL};
    const char *up_par[] = {"build/ptlf", "render-mesh", "builtin", "--eye", "0,3,0",
                            "--texture-size", "16", "-o", out, NULL};
    uint8_t *png;
    size_t n;
    (void)state;
    if (access("build/ptlf", X_OK) != 0) {
        printf("  (skipped: build/ptlf not found)\n");
        return;
    }
    ts_temp_path(out, sizeof out, "render-mesh.png");
    unlink(out);
    assert_int_equal(run(ok), 0);
    png = ts_read_file(out, &n);
    assert_non_null(png);
    assert_true(n > 100 && !memcmp(png + 1, "PNG", 3));
    free(png);
    unlink(out);
    assert_int_equal(run(bad_vec), 2);
    assert_int_equal(run(no_mesh), 2);
    assert_int_equal(run(up_par), 1); /* up parallel to the view direction */
    assert_int_equal(access(out, F_OK), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quad_perspective),
        cmocka_unit_test(test_real_ptm),
        cmocka_unit_test(test_cast_shadow),
        cmocka_unit_test(test_specular_estimate),
        cmocka_unit_test(test_cli),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
