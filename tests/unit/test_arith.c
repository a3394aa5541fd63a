/*
 * test_arith.c - the runtime's 64-bit division (runtime/arith.c), built
 * here with its small restoring loop (PTLF_SMALL_DIV, what -Os builds for
 * 32-bit cores use) and checked against the compiler's "/" on edge values
 * and a million random operands of every magnitude and sign.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "test_support.h"

#define PTLF_SMALL_DIV 1
#include "../../runtime/arith.c"

static uint64_t next(void)
{
    uint64_t hi = ts_rand();
    return hi << 32 | ts_rand();
}

/* A random value of random bit length: small and huge operands alike. */
static uint64_t rand_bits(unsigned max_bits)
{
    unsigned b = (unsigned)(next() % max_bits) + 1;
    return b >= 64 ? next() : next() & (((uint64_t)1 << b) - 1);
}

static void test_unsigned(void **state)
{
    static const uint64_t edge[] = {0, 1, 2, 3, 63, 64, 65535, 65536,
                                    0xffffffffull, 0x100000000ull,
                                    0x7fffffffffffffffull,
                                    0x8000000000000000ull,
                                    0xffffffffffffffffull};
    size_t i, j;
    int k;
    (void)state;
    for (i = 0; i < sizeof edge / sizeof edge[0]; i++)
        for (j = 1; j < sizeof edge / sizeof edge[0]; j++)
            if (edge[j] <= 0x8000000000000000ull)
                assert_int_equal(ptlf_udiv64(edge[i], edge[j]), edge[i] / edge[j]);
    for (k = 0; k < 1000000; k++) {
        uint64_t n = rand_bits(64), d = rand_bits(63);
        if (d == 0)
            d = 1;
        assert_int_equal(ptlf_udiv64(n, d), n / d);
    }
}

static void test_signed(void **state)
{
    int k;
    (void)state;
    assert_int_equal(ptlf_sdiv64(-7, 2), -3);
    assert_int_equal(ptlf_sdiv64(7, -2), -3);
    assert_int_equal(ptlf_sdiv64(-7, -2), 3);
    assert_int_equal(ptlf_sdiv64(INT64_MAX, -1), -INT64_MAX);
    assert_int_equal(ptlf_sdiv64(INT64_MIN + 1, INT64_MIN + 1), 1);
    for (k = 0; k < 1000000; k++) {
        int64_t n = (int64_t)(rand_bits(63)), d = (int64_t)rand_bits(62);
        if (d == 0)
            d = 1;
        if (next() & 1)
            n = -n;
        if (next() & 1)
            d = -d;
        assert_int_equal(ptlf_sdiv64(n, d), n / d);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unsigned),
        cmocka_unit_test(test_signed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
