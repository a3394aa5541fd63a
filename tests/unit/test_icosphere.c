/*
 * test_icosphere.c - counts, unit length, Euler characteristic, closed
 * manifold (every edge in exactly two triangles, once each way),
 * orientation and determinism of the subdivided icosahedron.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "icosphere.h"

static const uint32_t expect_v[4] = {12, 42, 162, 642};

static void test_counts(void **st)
{
    int k;
    (void)st;
    for (k = 0; k <= 3; k++) {
        icosphere s;
        assert_int_equal(icosphere_build(k, &s), 0);
        assert_int_equal(s.vertex_count, expect_v[k]);
        assert_int_equal(s.triangle_count, 20u << (2 * k));
        assert_int_equal(s.triangle_count, 2 * s.vertex_count - 4);
        assert_int_equal(icosphere_level_for_count(expect_v[k]), k);
        icosphere_free(&s);
    }
    assert_int_equal(icosphere_level_for_count(13), -1);
    {
        icosphere s;
        assert_int_equal(icosphere_build(-1, &s), -1);
        assert_int_equal(icosphere_build(ICOSPHERE_MAX_LEVEL + 1, &s), -1);
    }
}

static void test_unit_and_distinct(void **st)
{
    int k;
    (void)st;
    for (k = 0; k <= 3; k++) {
        icosphere s;
        uint32_t i, j;
        double dmin = 1e9;
        assert_int_equal(icosphere_build(k, &s), 0);
        for (i = 0; i < s.vertex_count; i++) {
            double *p = s.v[i];
            assert_true(fabs(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] - 1.0) <
                        1e-12);
            for (j = 0; j < i; j++) {
                double dx = p[0] - s.v[j][0], dy = p[1] - s.v[j][1],
                       dz = p[2] - s.v[j][2];
                double d = sqrt(dx * dx + dy * dy + dz * dz);
                if (d < dmin)
                    dmin = d;
            }
        }
        /* Neighbours are ~1.05 / 2^k apart; no duplicates. */
        assert_true(dmin > 0.5 / (1 << k));
        icosphere_free(&s);
    }
}

/* V - E + F = 2 with E counted from the triangles, and each directed edge
 * used exactly once (consistent orientation of a closed surface). */
static void test_euler_and_edges(void **st)
{
    int k;
    (void)st;
    for (k = 0; k <= 3; k++) {
        icosphere s;
        uint32_t t, e = 0, n;
        uint8_t *dir;
        assert_int_equal(icosphere_build(k, &s), 0);
        n = s.vertex_count;
        dir = calloc((size_t)n * n, 1);
        assert_non_null(dir);
        for (t = 0; t < s.triangle_count; t++) {
            int j;
            assert_true(s.tri[t][0] != s.tri[t][1] &&
                        s.tri[t][1] != s.tri[t][2] &&
                        s.tri[t][2] != s.tri[t][0]);
            for (j = 0; j < 3; j++) {
                uint32_t a = s.tri[t][j], b = s.tri[t][(j + 1) % 3];
                assert_true(a < n && b < n);
                assert_int_equal(dir[(size_t)a * n + b], 0);
                dir[(size_t)a * n + b] = 1;
            }
        }
        for (t = 0; t < n * n; t++)
            if (dir[t]) {
                uint32_t a = t / n, b = t % n;
                assert_int_equal(dir[(size_t)b * n + a], 1); /* twin */
                if (a < b)
                    e++;
            }
        assert_int_equal((int)n - (int)e + (int)s.triangle_count, 2);
        free(dir);
        icosphere_free(&s);
    }
}

static void test_orientation(void **st)
{
    int k;
    (void)st;
    for (k = 0; k <= 3; k++) {
        icosphere s;
        uint32_t t;
        assert_int_equal(icosphere_build(k, &s), 0);
        for (t = 0; t < s.triangle_count; t++) {
            const double *a = s.v[s.tri[t][0]], *b = s.v[s.tri[t][1]],
                         *c = s.v[s.tri[t][2]];
            double u[3], v[3], nrm[3], g[3];
            int j;
            for (j = 0; j < 3; j++) {
                u[j] = b[j] - a[j];
                v[j] = c[j] - a[j];
                g[j] = (a[j] + b[j] + c[j]) / 3;
            }
            nrm[0] = u[1] * v[2] - u[2] * v[1];
            nrm[1] = u[2] * v[0] - u[0] * v[2];
            nrm[2] = u[0] * v[1] - u[1] * v[0];
            assert_true(nrm[0] * g[0] + nrm[1] * g[1] + nrm[2] * g[2] > 0);
        }
        icosphere_free(&s);
    }
}

/* Same output twice, and level k is a prefix of level k+1's vertices. */
static void test_deterministic_prefix(void **st)
{
    int k;
    (void)st;
    for (k = 0; k < 3; k++) {
        icosphere a, b, c;
        assert_int_equal(icosphere_build(k, &a), 0);
        assert_int_equal(icosphere_build(k, &b), 0);
        assert_int_equal(icosphere_build(k + 1, &c), 0);
        assert_memory_equal(a.v, b.v, a.vertex_count * sizeof *a.v);
        assert_memory_equal(a.tri, b.tri, a.triangle_count * sizeof *a.tri);
        assert_memory_equal(a.v, c.v, a.vertex_count * sizeof *a.v);
        icosphere_free(&a);
        icosphere_free(&b);
        icosphere_free(&c);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_counts),
        cmocka_unit_test(test_unit_and_distinct),
        cmocka_unit_test(test_euler_and_edges),
        cmocka_unit_test(test_orientation),
        cmocka_unit_test(test_deterministic_prefix),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
