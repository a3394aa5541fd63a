/*
 * test_acquire_depth.c - the depth planes of an acquisition against the
 * mesh: for sampled pixels of several cameras, the distance decoded from
 * DPTH (spec §8.3) against a brute-force double-precision ray cast of the
 * pixel's view ray (spec §8.2) through the prepared mesh, and the
 * foreground (depth != 0xFFFF) against the ray cast's hits.
 *
 * Tolerance: one depth step ((far - near) / 65534, about 3e-5 units for
 * the unit sphere seen from radius 3) plus float rounding, on pixels whose
 * neighbours are foreground too; at the silhouette a pixel may fall to the
 * neighbouring triangle of the tessellated projection, so there the error
 * is only bounded loosely and the coverage may differ by a pixel.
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

#define SIZE 128
#define STEP 2 /* every STEP-th pixel in each direction */

static int step_px = STEP;

static void check_depth(const mesh *m, const material *mat, const char *tag,
                        const uint32_t *cams, int ncams)
{
    acquire_config cfg;
    acquire_stats st;
    acq_rig rig;
    ta_file f;
    char err[2048], path[256];
    double max_in = 0, max_all = 0, sum = 0, step;
    size_t n_in = 0, n_all = 0, miss = 0, extra = 0, fg = 0;
    uint32_t i, j;
    int ci;
    acquire_config_default(&cfg);
    cfg.cameras = 12;
    cfg.lights = 12;
    cfg.size = SIZE;
    cfg.threads = 2;
    cfg.gl.shadows = 0; /* depth only matters here */
    ts_temp_path(path, sizeof path, tag);
    assert_int_equal(acquire_run(m, mat, &cfg, path, &st, err, sizeof err), 0);
    assert_int_equal(acq_rig_init(&rig, &cfg, acq_object_radius(m), err, sizeof err), 0);
    assert_int_equal(ta_open(&f, path), 0);
    step = (rig.far - rig.near) / 65534;
    for (ci = 0; ci < ncams; ci++) {
        uint32_t c = cams[ci];
        assert_int_equal(ta_camera(&f, c), 0);
        for (j = 1; j + 1 < SIZE; j += (uint32_t)step_px)
            for (i = 1; i + 1 < SIZE; i += (uint32_t)step_px) {
                size_t q = (size_t)j * SIZE + i;
                double d[3], w[3], t;
                uint16_t code = ta_depth(&f, q);
                int hit, interior;
                if (!rig_parabolic_ray(rig.extent, SIZE, SIZE, i, j, d))
                    continue;
                rig_to_world((const double(*)[3])rig.frame[c], d, w);
                hit = mesh_ray_hit(m, rig.frame[c][0], w, &t);
                fg += code != PTLF_DEPTH_NONE;
                if (hit && code == PTLF_DEPTH_NONE) {
                    miss++;
                    continue;
                }
                if (!hit && code != PTLF_DEPTH_NONE) {
                    extra++;
                    continue;
                }
                if (!hit)
                    continue;
                {
                    double e = fabs(rig_depth_distance(code, rig.near, rig.far) - t);
                    interior = ta_depth(&f, q - 1) != PTLF_DEPTH_NONE &&
                               ta_depth(&f, q + 1) != PTLF_DEPTH_NONE &&
                               ta_depth(&f, q - SIZE) != PTLF_DEPTH_NONE &&
                               ta_depth(&f, q + SIZE) != PTLF_DEPTH_NONE;
                    /* interior but at a depth discontinuity (an occluding
                     * edge behind the pixel's neighbours) counts as edge */
                    if (interior) {
                        int dd = abs((int)ta_depth(&f, q - 1) - (int)ta_depth(&f, q + 1)) +
                                 abs((int)ta_depth(&f, q - SIZE) - (int)ta_depth(&f, q + SIZE));
                        if (dd * step > 0.05)
                            interior = 0;
                    }
                    if (interior) {
                        max_in = fmax(max_in, e);
                        sum += e;
                        n_in++;
                    }
                    max_all = fmax(max_all, e);
                    n_all++;
                }
            }
    }
    printf("  %s: %zu sampled foreground pixels in %d cameras; depth step "
           "%.2e\n", tag, fg, ncams, step);
    printf("    interior (%zu): mean error %.2e, largest %.2e (%.2f steps)\n",
           n_in, sum / (n_in ? n_in : 1), max_in, max_in / step);
    printf("    all hits (%zu): largest %.2e; coverage: %zu hit but "
           "background, %zu background but foreground\n",
           n_all, max_all, miss, extra);
    assert_true(n_in > 1000);
    assert_true(max_in < 2 * step + 1e-5);
    assert_true(miss + extra <= fg / 100 + 2);
    assert_true(max_all < 0.05);
    ta_close(&f);
    acq_rig_free(&rig);
    unlink(path);
}

static void test_depth_torus(void **state)
{
    static const uint32_t cams[3] = {0, 5, 9};
    mesh m;
    material mat;
    char err[1024];
    (void)state;
    ta_env();
    assert_int_equal(mesh_builtin_scene(&m, err, sizeof err), 0);
    assert_int_equal(material_procedural(32, &mat, err, sizeof err), 0);
    check_depth(&m, &mat, "torus", cams, 3);
    mesh_free(&m);
    material_free(&mat);
}

/* Twelve big triangles: the parabolic images of their edges are clearly
 * curved, so coverage and depth rest on the tessellation and the per-pixel
 * ray (every pixel of four cameras is checked). */
static void test_depth_cube(void **state)
{
    static const uint32_t cams[4] = {0, 3, 6, 10};
    static const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                    {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    mesh m;
    material mat;
    mesh_prepare_options o;
    char err[1024];
    int f, k;
    (void)state;
    ta_env();
    assert_int_equal(mesh_alloc(&m, 8, 12, 0, 0), 0);
    for (k = 0; k < 8; k++) {
        m.pos[k][0] = (k & 1) ? 1.0f : -1.0f;
        m.pos[k][1] = (k & 2) ? 1.0f : -1.0f;
        m.pos[k][2] = (k & 4) ? 1.0f : -1.0f;
    }
    for (f = 0; f < 6; f++) {
        m.tri[2 * f][0] = (uint32_t)faces[f][0];
        m.tri[2 * f][1] = (uint32_t)faces[f][2];
        m.tri[2 * f][2] = (uint32_t)faces[f][1];
        m.tri[2 * f + 1][0] = (uint32_t)faces[f][0];
        m.tri[2 * f + 1][1] = (uint32_t)faces[f][3];
        m.tri[2 * f + 1][2] = (uint32_t)faces[f][2];
    }
    mesh_prepare_defaults(&o);
    o.uv = MESH_UV_BOX;
    assert_int_equal(mesh_prepare(&m, &o, err, sizeof err), 0);
    assert_int_equal(material_procedural(32, &mat, err, sizeof err), 0);
    step_px = 1;
    check_depth(&m, &mat, "cube (12 triangles)", cams, 4);
    step_px = STEP;
    mesh_free(&m);
    material_free(&mat);
}

static void test_depth_bust(void **state)
{
    static const uint32_t cams[2] = {2, 11};
    const char *dir = ta_mesh_dir();
    char path[1200], err[1024];
    mesh m;
    material mat;
    mesh_prepare_options o;
    (void)state;
    if (!dir) {
        printf("  (skipped: no test meshes; set PTLF_SHARED to the folder "
               "holding data/meshes)\n");
        return;
    }
    ta_env();
    snprintf(path, sizeof path, "%s/demosthenes-low-res.drc", dir);
    mesh_prepare_defaults(&o);
    o.uv = MESH_UV_SPHERICAL;
    assert_int_equal(mesh_load(path, &o, &m, err, sizeof err), 0);
    assert_int_equal(material_procedural(32, &mat, err, sizeof err), 0);
    check_depth(&m, &mat, "bust", cams, 2);
    mesh_free(&m);
    material_free(&mat);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_depth_torus),
        cmocka_unit_test(test_depth_cube),
        cmocka_unit_test(test_depth_bust),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
