/*
 * test_ptm_fit.c - the SVD fit of ptm_fit.c: luminances rendered from
 * known polynomials are recovered, for one light set and for front/back
 * hemisphere sets; degenerate light sets are refused with a message.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "icosphere.h"
#include "ptm_fit.h"

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

static void random_poly(double c[6])
{
    int k;
    for (k = 0; k < 6; k++)
        c[k] = urand() * 4 - 2;
}

/* Largest coefficient error over many pixels for lights of icosphere
 * levels 0..2 (12, 42, 162 lights): exact data, so round-off only. */
static void test_recover_single(void **st)
{
    int lvl;
    (void)st;
    for (lvl = 0; lvl <= 2; lvl++) {
        icosphere s;
        ptm_fit f;
        char err[256];
        double *lum, worst = 0;
        uint32_t i;
        int p, k;
        assert_int_equal(icosphere_build(lvl, &s), 0);
        if (ptm_fit_init(&f, (const double(*)[3])s.v, s.vertex_count, NULL,
                         err, sizeof err) != 0)
            fail_msg("%s", err);
        assert_int_equal(f.used, s.vertex_count);
        assert_true(f.cond > 1 && f.cond < 20);
        lum = malloc(s.vertex_count * sizeof *lum);
        for (p = 0; p < 1000; p++) {
            double c[6], got[6];
            random_poly(c);
            for (i = 0; i < s.vertex_count; i++)
                lum[i] = ptm_eval(c, s.v[i][0], s.v[i][1]);
            ptm_fit_apply(&f, lum, got);
            for (k = 0; k < 6; k++)
                if (fabs(got[k] - c[k]) > worst)
                    worst = fabs(got[k] - c[k]);
        }
        assert_true(worst < 1e-9);
        free(lum);
        ptm_fit_free(&f);
        icosphere_free(&s);
    }
}

/* Different polynomials in front (lz > 0) and back (lz < 0); margin 0 and
 * random lights (none at lz = 0), so each hemisphere's own data is exact. */
static void test_recover_hemispheres(void **st)
{
    enum { N = 80 };
    double dir[N][3], lum[N];
    ptm_hemi_fit h;
    char err[256];
    double worst = 0;
    int i, p, k;
    (void)st;
    for (i = 0; i < N; i++) {
        double z = urand() * 2 - 1, a = urand() * 6.283185307179586,
               r = sqrt(1 - z * z);
        if (fabs(z) < 1e-3)
            z = 0.5;
        dir[i][0] = r * cos(a);
        dir[i][1] = r * sin(a);
        dir[i][2] = z;
    }
    if (ptm_hemi_init(&h, (const double(*)[3])dir, N, 0.0, err, sizeof err))
        fail_msg("%s", err);
    assert_int_equal(h.front_count + h.back_count, N);
    for (i = 0; i < N; i++)
        assert_int_equal(h.use[i], dir[i][2] >= 0 ? 1 : 2);
    for (p = 0; p < 500; p++) {
        double cf[6], cb[6], gf[6], gb[6];
        random_poly(cf);
        random_poly(cb);
        for (i = 0; i < N; i++)
            lum[i] = dir[i][2] >= 0 ? ptm_eval(cf, dir[i][0], dir[i][1])
                                    : ptm_eval(cb, dir[i][0], dir[i][1]);
        ptm_hemi_apply(&h, lum, gf, gb);
        for (k = 0; k < 6; k++) {
            worst = fmax(worst, fabs(gf[k] - cf[k]));
            worst = fmax(worst, fabs(gb[k] - cb[k]));
        }
    }
    assert_true(worst < 1e-9);
    ptm_hemi_free(&h);
}

/* The seam margin shares lights: with the default margin every icosphere
 * light set used by synth splits into two well-conditioned halves. */
static void test_seam_sharing(void **st)
{
    int lvl;
    (void)st;
    for (lvl = 0; lvl <= 2; lvl++) {
        icosphere s;
        ptm_hemi_fit h;
        char err[256];
        uint32_t i, shared = 0;
        assert_int_equal(icosphere_build(lvl, &s), 0);
        if (ptm_hemi_init(&h, (const double(*)[3])s.v, s.vertex_count,
                          PTM_FIT_SEAM_MARGIN, err, sizeof err))
            fail_msg("%s", err);
        for (i = 0; i < s.vertex_count; i++) {
            double z = s.v[i][2];
            assert_int_equal(h.use[i], (z >= -0.2 ? 1 : 0) | (z <= 0.2 ? 2 : 0));
            shared += h.use[i] == 3;
        }
        assert_true(shared > 0);
        assert_true(h.front_count >= 6 && h.back_count >= 6);
        assert_true(h.front.cond < 20 && h.back.cond < 20);
        ptm_hemi_free(&h);
        icosphere_free(&s);
    }
}

static void test_refuse_degenerate(void **st)
{
    double ring[16][3], five[5][3], q[16][3];
    ptm_fit f;
    ptm_hemi_fit h;
    char err[256];
    icosphere s;
    uint32_t i;
    (void)st;
    /* Lights on one circle: x^2 + y^2 is constant, rank 5. */
    for (i = 0; i < 16; i++) {
        double a = i * 6.283185307179586 / 16;
        ring[i][0] = 0.8 * cos(a);
        ring[i][1] = 0.8 * sin(a);
        ring[i][2] = 0.6;
        /* the same ring rounded to q14: no longer exactly rank 5, but
         * hopelessly ill-conditioned */
        q[i][0] = round(cos(a) * 16384) / 16384;
        q[i][1] = round(sin(a) * 16384) / 16384;
        q[i][2] = 0;
    }
    err[0] = 0;
    assert_int_equal(ptm_fit_init(&f, (const double(*)[3])ring, 16, NULL,
                                  err, sizeof err), -1);
    assert_non_null(strstr(err, "rank 5 < 6"));
    assert_null(f.pinv);
    assert_int_equal(ptm_fit_init(&f, (const double(*)[3])q, 16, NULL, err,
                                  sizeof err), -1);
    assert_non_null(strstr(err, "ill-conditioned"));
    /* Too few lights. */
    for (i = 0; i < 5; i++) {
        five[i][0] = urand() - 0.5;
        five[i][1] = urand() - 0.5;
        five[i][2] = 0.5;
    }
    assert_int_equal(ptm_fit_init(&f, (const double(*)[3])five, 5, NULL, err,
                                  sizeof err), -1);
    assert_non_null(strstr(err, "at least 6"));
    /* A mask leaving fewer than 6. */
    assert_int_equal(icosphere_build(1, &s), 0);
    {
        uint8_t mask[42] = {1, 1, 1, 1, 1};
        assert_int_equal(ptm_fit_init(&f, (const double(*)[3])s.v, 42, mask,
                                      err, sizeof err), -1);
    }
    /* Hemisphere split of an all-front light set: the back is empty. */
    {
        double front[42][3];
        uint32_t n = 0;
        for (i = 0; i < s.vertex_count; i++)
            if (s.v[i][2] > 0.3)
                memcpy(front[n++], s.v[i], sizeof front[0]);
        assert_int_equal(ptm_hemi_init(&h, (const double(*)[3])front, n,
                                       0.2, err, sizeof err), -1);
        assert_non_null(strstr(err, "back hemisphere"));
        assert_null(h.use);
    }
    icosphere_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_recover_single),
        cmocka_unit_test(test_recover_hemispheres),
        cmocka_unit_test(test_seam_sharing),
        cmocka_unit_test(test_refuse_degenerate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
