/*
 * test_quantize.c - scale/bias choice of quantize.c: rule C5 always holds,
 * the round trip error is at most scale/2 (q24) for every value of the
 * (possibly clamped) range, the scale is the least possible when nothing
 * binds, and clamping is reported exactly when the range had to shrink.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <cmocka.h>

#include "quantize.h"

#define Q24 16777216.0

static uint64_t rng = 88172645463325252ull;
static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

/* Check q against [lo, hi] (the range after clamping): C5, both ends and
 * samples in between land on codes within scale/2. */
static void check_plane(double lo, double hi, quant_param q)
{
    int i;
    double tol = q.scale_q24 / 2.0 + 1e-6; /* q24 units */
    assert_true(quant_c5_ok(q));
    assert_true(q.scale_q24 >= 1);
    for (i = 0; i <= 64; i++) {
        double a = i == 64 ? hi : lo + (hi - lo) * (i == 0 ? 0 : urand());
        uint8_t c = quant_encode(a, q);
        double back = quant_decode(c, q);
        if (fabs(back - a) * Q24 > tol)
            fail_msg("a=%.17g in [%.17g, %.17g]: scale %u bias %d code %u "
                     "gives %.17g (error %.3f > %.3f q24)",
                     a, lo, hi, q.scale_q24, q.bias, c, back,
                     fabs(back - a) * Q24, tol);
    }
    /* Ends must not saturate beyond them: code 0 and 255 are in range. */
    assert_true(fabs(quant_decode(quant_encode(lo, q), q) - lo) * Q24 <= tol);
    assert_true(fabs(quant_decode(quant_encode(hi, q), q) - hi) * Q24 <= tol);
}

static void one(double lo, double hi, int expect_clamp)
{
    quant_param q;
    double clo, chi;
    int c = quant_choose(lo, hi, &q, &clo, &chi);
    if (expect_clamp >= 0 && c != expect_clamp)
        fail_msg("[%.17g, %.17g]: clamped %d, expected %d", lo, hi, c,
                 expect_clamp);
    assert_true(clo <= chi);
    assert_true(clo >= -QUANT_LIMIT && chi <= QUANT_LIMIT);
    if (!c && lo <= hi)
        assert_true(clo == lo && chi == hi);
    if (!(lo <= hi)) /* empty plane: codes of 0 */
        assert_true(clo == 0 && chi == 0);
    check_plane(clo, chi, q);
}

static void test_fixed_cases(void **st)
{
    (void)st;
    one(0, 0, 0);             /* zero range at 0 */
    one(1e-9, 1e-9, 0);       /* zero range, tiny */
    one(5, 5, 0);             /* zero range away from 0: bias beyond i16 at s=1 */
    one(-7.9, -7.9, 0);
    one(-7.99, -7.99, 1);  /* negative planes: the i16 bias and C5 cap |a| near 7.94 */
    one(7.99, 7.99, 0);
    one(0.1, 2.5, 0);         /* all positive */
    one(-3.0, -0.25, 0);      /* all negative */
    one(-1.0, 1.5, 0);        /* both signs */
    one(0, 1, 0);
    one(-1, 0, 0);
    one(7.5, 8.0, -1);        /* at the C5 edge, may need to shrink */
    one(-8, 8, 1);            /* C5 caps a mixed range well below ±8 */
    one(-100, 100, 1);        /* huge */
    one(-1e9, -1e8, 1);
    one(50, 60, 1);
    one(NAN, NAN, 0);         /* empty plane */
    one(1, -1, 0);            /* empty (lo > hi) */
}

static void test_natural_scale(void **st)
{
    quant_param q;
    (void)st;
    /* Range 2.55: natural scale ceil(2.55*2^24/255) = 167773; the half
     * code of slack at each end can allow down to 2.55*2^24/256. */
    assert_int_equal(quant_choose(-1.0, 1.55, &q, NULL, NULL), 0);
    assert_true(q.scale_q24 >= 167117 && q.scale_q24 <= 167773);
    assert_int_equal(quant_encode(0.0, q), q.bias);
    assert_true(quant_encode(-1.0, q) == 0 || quant_encode(-1.0, q) == 1);
    assert_true(quant_encode(1.55, q) >= 254);
    /* Saturation outside the range. */
    assert_int_equal(quant_encode(-5, q), 0);
    assert_int_equal(quant_encode(5, q), 255);
    assert_int_equal(quant_encode(NAN, q), quant_encode(0, q));
}

static void test_random_ranges(void **st)
{
    int i, clamps = 0;
    (void)st;
    for (i = 0; i < 20000; i++) {
        double a, b, mag;
        int kind = i % 6;
        quant_param q;
        double clo, chi;
        int c;
        mag = kind == 5 ? 1000.0 : pow(10.0, -6 + 7 * urand()); /* 1e-6 .. 10 */
        a = (urand() * 2 - 1) * mag;
        b = (urand() * 2 - 1) * mag;
        if (kind == 1) { /* all positive */
            a = fabs(a);
            b = fabs(b);
        } else if (kind == 2) { /* all negative */
            a = -fabs(a);
            b = -fabs(b);
        } else if (kind == 3) { /* degenerate */
            b = a;
        } else if (kind == 4) { /* one end at 0 */
            b = 0;
        }
        if (a > b) {
            double t = a;
            a = b;
            b = t;
        }
        c = quant_choose(a, b, &q, &clo, &chi);
        clamps += c;
        assert_true(quant_c5_ok(q));
        if (!c) {
            double natural = ceil((b - a) * Q24 / 255.0);
            /* the i16 bias needs s >= about m*2^24/(32767+255) */
            double m = a > 0 ? b : (b < 0 ? -a : 0);
            if (ceil(m * Q24 / 32767.0) > natural)
                natural = ceil(m * Q24 / 32767.0);
            assert_true(clo == a && chi == b);
            /* Least scale when neither the i16 bias nor C5 binds. */
            if (fabs(a) < 1 && fabs(b) < 1 && natural > 2 &&
                q.scale_q24 > natural + 1)
                fail_msg("[%.17g, %.17g]: scale %u, natural %.0f", a, b,
                         q.scale_q24, natural);
        }
        /* Clamped exactly when C5 with an i16 bias cannot cover the range:
         * about what s*(255+|b|)/2^24 must reach at the least. */
        {
            double need;
            if (a >= 0)
                need = b;
            else if (b <= 0)
                need = fmax((b - a) * 255.0 / 256.0, -a * 255.0 / 33022.0) - a;
            else
                need = (b - a) * 255.0 / 256.0 - a;
            if (c && need < 7.9)
                fail_msg("[%.17g, %.17g] clamped, needs only %g", a, b, need);
            if (!c && need > 8.02)
                fail_msg("[%.17g, %.17g] not clamped, needs %g", a, b, need);
        }
        check_plane(clo, chi, q);
    }
    assert_true(clamps > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fixed_cases),
        cmocka_unit_test(test_natural_scale),
        cmocka_unit_test(test_random_ranges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
