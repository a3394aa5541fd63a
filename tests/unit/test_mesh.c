/*
 * test_mesh.c - mesh loading through the draco shim, preparation
 * (normals, normalisation, zero-area triangles), generated UVs and tangent
 * frames, and the refusals of bad input.
 *
 * The real meshes live outside the repository ($PTLF_SHARED/data/meshes,
 * default ../shared); tests that need them skip with a message when the
 * folder is absent.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "icosphere.h"
#include "mesh.h"

static const char *mesh_dir(void)
{
    static char buf[1024];
    const char *s = getenv("PTLF_SHARED");
    struct stat st;
    snprintf(buf, sizeof buf, "%s/data/meshes", s ? s : "../shared");
    if (stat(buf, &st) == 0)
        return buf;
    snprintf(buf, sizeof buf, "/work/shared/data/meshes");
    if (stat(buf, &st) == 0)
        return buf;
    return NULL;
}

static int mesh_path(char *out, size_t cap, const char *name)
{
    const char *d = mesh_dir();
    if (!d) {
        printf("  (skipped: no test meshes; set PTLF_SHARED to the folder "
               "holding data/meshes)\n");
        return -1;
    }
    snprintf(out, cap, "%s/%s", d, name);
    return 0;
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static double dot3f(const float *a, const float *b)
{
    return (double)a[0] * b[0] + (double)a[1] * b[1] + (double)a[2] * b[2];
}

/* Every vertex: unit normal, unit tangent orthogonal to it, w = +-1. */
static void check_frames(const mesh *m)
{
    uint32_t i;
    for (i = 0; i < m->vertex_count; i++) {
        assert_true(fabs(dot3f(m->nrm[i], m->nrm[i]) - 1) < 1e-4);
        assert_true(fabs(dot3f(m->tan[i], m->tan[i]) - 1) < 1e-4);
        assert_true(fabs(dot3f(m->nrm[i], m->tan[i])) < 1e-4);
        assert_true(m->tan[i][3] == 1 || m->tan[i][3] == -1);
    }
}

static double max_radius(const mesh *m)
{
    double r = 0;
    uint32_t i;
    for (i = 0; i < m->vertex_count; i++)
        r = fmax(r, sqrt(dot3f(m->pos[i], m->pos[i])));
    return r;
}

static void test_quad_frame(void **state)
{
    mesh m;
    char err[512];
    uint32_t i;
    (void)state;
    assert_int_equal(mesh_builtin_quad(&m, 4, err, sizeof err), 0);
    assert_int_equal(mesh_prepare(&m, NULL, err, sizeof err), 0);
    assert_int_equal(m.triangle_count, 32);
    assert_true(fabs(max_radius(&m) - 1) < 1e-6);
    for (i = 0; i < m.vertex_count; i++) {
        assert_true(fabs(m.tan[i][0] - 1) < 1e-6);
        assert_true(fabs(m.nrm[i][2] - 1) < 1e-6);
        assert_true(m.tan[i][3] == 1);
    }
    mesh_free(&m);
}

/* The torus's frames are right-handed: b = w n x t points along dP/dv. */
static void test_torus_frames(void **state)
{
    mesh m;
    char err[512];
    uint32_t i, f;
    (void)state;
    assert_int_equal(mesh_builtin_scene(&m, err, sizeof err), 0);
    assert_true(fabs(max_radius(&m) - 1) < 1e-5);
    check_frames(&m);
    for (i = 0; i < m.vertex_count; i++)
        assert_true(m.tan[i][3] == 1);
    /* triangles are counter-clockwise around their outward normals */
    for (f = 0; f < m.triangle_count; f += 97) {
        const uint32_t *t = m.tri[f];
        double e1[3], e2[3], n[3];
        int k;
        for (k = 0; k < 3; k++) {
            e1[k] = m.pos[t[1]][k] - m.pos[t[0]][k];
            e2[k] = m.pos[t[2]][k] - m.pos[t[0]][k];
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        assert_true(n[0] * m.nrm[t[0]][0] + n[1] * m.nrm[t[0]][1] +
                        n[2] * m.nrm[t[0]][2] > 0);
    }
    mesh_free(&m);
}

/* An icosphere as a mesh without normals or UVs. */
static void sphere_mesh(mesh *m, int level, double scale, double shift)
{
    icosphere s;
    uint32_t i;
    int k;
    assert_int_equal(icosphere_build(level, &s), 0);
    assert_int_equal(mesh_alloc(m, s.vertex_count, s.triangle_count, 0, 0), 0);
    for (i = 0; i < s.vertex_count; i++)
        for (k = 0; k < 3; k++)
            m->pos[i][k] = (float)(s.v[i][k] * scale + shift);
    for (i = 0; i < s.triangle_count; i++)
        for (k = 0; k < 3; k++)
            m->tri[i][k] = s.tri[i][k];
    icosphere_free(&s);
}

/* Generated spherical UVs: the seam is split (no triangle spans more than
 * a quarter turn of u), frames are right-handed with t pointing east and
 * smooth normals are the radial direction after normalisation. */
static void test_spherical_uv(void **state)
{
    mesh m;
    mesh_prepare_options o;
    char err[512];
    uint32_t i, f, nv0;
    (void)state;
    sphere_mesh(&m, 3, 5.0, 3.0);
    nv0 = m.vertex_count;
    mesh_prepare_defaults(&o);
    /* without --uv: refused with a hint */
    assert_int_equal(mesh_prepare(&m, &o, err, sizeof err), -1);
    assert_non_null(strstr(err, "--uv"));
    mesh_free(&m);
    sphere_mesh(&m, 3, 5.0, 3.0);
    o.uv = MESH_UV_SPHERICAL;
    assert_int_equal(mesh_prepare(&m, &o, err, sizeof err), 0);
    assert_true(m.vertex_count > nv0); /* seam vertices were split */
    assert_string_equal(m.uv_mode, "spherical");
    assert_true(fabs(m.scale - 0.2) < 1e-6);
    assert_true(fabs(m.centre[0] - 3) < 1e-5);
    check_frames(&m);
    for (i = 0; i < m.vertex_count; i++) {
        double r = sqrt(dot3f(m.pos[i], m.pos[i]));
        assert_true(fabs(r - 1) < 1e-5);
        /* smooth normal ~ radial */
        assert_true(dot3f(m.pos[i], m.nrm[i]) / r > 0.995);
        /* tangent points east: along (z, 0, -x) rotated... i.e. along
         * increasing longitude atan2(x, z) */
        {
            double ex = m.pos[i][2], ez = -m.pos[i][0], el = sqrt(ex * ex + ez * ez);
            if (el > 0.2) {
                double c = (m.tan[i][0] * ex + m.tan[i][2] * ez) / el;
                assert_true(c > 0.95);
                assert_true(m.tan[i][3] == 1);
            }
        }
    }
    for (f = 0; f < m.triangle_count; f++) {
        double lo = 9, hi = -9;
        int k;
        for (k = 0; k < 3; k++) {
            lo = fmin(lo, m.uv[m.tri[f][k]][0]);
            hi = fmax(hi, m.uv[m.tri[f][k]][0]);
        }
        assert_true(hi - lo < 0.5);
    }
    mesh_free(&m);
}

static void test_box_and_cylindrical_uv(void **state)
{
    mesh m;
    mesh_prepare_options o;
    char err[512];
    uint32_t i;
    (void)state;
    mesh_prepare_defaults(&o);
    o.uv = MESH_UV_BOX;
    sphere_mesh(&m, 2, 1.0, 0.0);
    assert_int_equal(mesh_prepare(&m, &o, err, sizeof err), 0);
    check_frames(&m);
    for (i = 0; i < m.vertex_count; i++) {
        assert_true(m.uv[i][0] >= 0 && m.uv[i][0] <= 1);
        assert_true(m.uv[i][1] >= 0 && m.uv[i][1] <= 1);
    }
    mesh_free(&m);
    o.uv = MESH_UV_CYLINDRICAL;
    sphere_mesh(&m, 2, 1.0, 0.0);
    assert_int_equal(mesh_prepare(&m, &o, err, sizeof err), 0);
    check_frames(&m);
    mesh_free(&m);
}

static void test_real_meshes(void **state)
{
    char path[1200], err[1024];
    mesh m;
    mesh_prepare_options o;
    (void)state;
    if (mesh_path(path, sizeof path, "demosthenes-low-res.drc"))
        return;
    mesh_prepare_defaults(&o);
    /* the bust has no UVs: refused without --uv ... */
    assert_int_equal(mesh_load(path, &o, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "no texture coordinates"));
    /* ... and usable with generated ones; normals computed */
    o.uv = MESH_UV_SPHERICAL;
    assert_int_equal(mesh_load(path, &o, &m, err, sizeof err), 0);
    assert_int_equal(m.triangle_count, 16719);
    assert_true(m.vertex_count >= 8394);
    assert_int_equal(m.normals_from_file, 0);
    assert_true(fabs(max_radius(&m) - 1) < 1e-5);
    check_frames(&m);
    mesh_free(&m);
    /* OBJ of the same bust */
    assert_int_equal(mesh_path(path, sizeof path, "demosthenes-low-res.obj"), 0);
    o.uv = MESH_UV_CYLINDRICAL;
    assert_int_equal(mesh_load(path, &o, &m, err, sizeof err), 0);
    assert_int_equal(m.triangle_count, 16719);
    mesh_free(&m);
    /* the car has UVs and normals */
    assert_int_equal(mesh_path(path, sizeof path, "car.drc"), 0);
    mesh_prepare_defaults(&o);
    o.flip_v = 1;
    assert_int_equal(mesh_load(path, &o, &m, err, sizeof err), 0);
    assert_int_equal(m.vertex_count, 1856);
    assert_int_equal(m.triangle_count, 1744);
    assert_int_equal(m.uv_from_file, 1);
    assert_int_equal(m.normals_from_file, 1);
    assert_string_equal(m.uv_mode, "file");
    check_frames(&m);
    mesh_free(&m);
    /* a mesh without UVs from an OBJ: the error path */
    assert_int_equal(mesh_path(path, sizeof path, "test_nm.obj"), 0);
    mesh_prepare_defaults(&o);
    assert_int_equal(mesh_load(path, &o, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "--uv"));
    /* not a mesh */
    assert_int_equal(mesh_path(path, sizeof path, "CesiumMilkTruck.png"), 0);
    assert_int_equal(mesh_load(path, &o, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a readable mesh"));
}

static void test_bad_input(void **state)
{
    char err[1024], path[256];
    mesh m;
    mesh_prepare_options o;
    (void)state;
    mesh_prepare_defaults(&o);
    o.uv = MESH_UV_SPHERICAL;
    assert_int_equal(mesh_load("/nonexistent/x.obj", &o, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open"));
    snprintf(path, sizeof path, "/tmp/ptlf-test-mesh-%d.obj", (int)getpid());
    /* text that is not a mesh */
    write_text(path, "hello, this is not a mesh\n");
    assert_int_equal(mesh_load(path, &o, &m, err, sizeof err), -1);
    printf("  not a mesh: %s\n", err);
    /* a NaN coordinate */
    write_text(path, "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
    assert_int_equal(mesh_load(path, &o, &m, err, sizeof err), -1);
    printf("  NaN: %s\n", err);
    assert_non_null(strstr(err, "degenerate"));
    /* zero area: collinear and repeated corners */
    write_text(path, "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n");
    assert_int_equal(mesh_load(path, &o, &m, err, sizeof err), -1);
    printf("  zero area: %s\n", err);
    assert_non_null(strstr(err, "zero area"));
    /* one good and one zero-area triangle: the bad one is dropped */
    write_text(path, "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n");
    assert_int_equal(mesh_load(path, &o, &m, err, sizeof err), 0);
    assert_int_equal(m.triangle_count, 1);
    assert_int_equal(m.dropped_triangles, 1);
    mesh_free(&m);
    unlink(path);
}

static void test_ray_hit(void **state)
{
    mesh m;
    char err[256];
    double o[3] = {0.1, 0.2, 5}, d[3] = {0, 0, -1}, t;
    (void)state;
    assert_int_equal(mesh_builtin_quad(&m, 2, err, sizeof err), 0);
    assert_int_equal(mesh_prepare(&m, NULL, err, sizeof err), 0);
    assert_int_equal(mesh_ray_hit(&m, o, d, &t), 1);
    assert_true(fabs(t - 5) < 1e-9);
    o[0] = 3;
    assert_int_equal(mesh_ray_hit(&m, o, d, &t), 0);
    mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quad_frame),
        cmocka_unit_test(test_torus_frames),
        cmocka_unit_test(test_spherical_uv),
        cmocka_unit_test(test_box_and_cylindrical_uv),
        cmocka_unit_test(test_real_meshes),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_ray_hit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
