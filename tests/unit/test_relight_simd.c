/*
 * test_relight_simd.c - the SIMD relight kernels (profiles 1 and 3) against
 * the scalar relight, bit for bit (the cases: relight_simd_cases.h).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "test_support.h"
#include "ptlf_internal.h"

#define SIMD_FAIL(args) fail_msg args
#include "relight_simd_cases.h"

static void test_random_weights(void **state)
{
    (void)state;
    simd_random_weights();
}

static void test_random_lights(void **state)
{
    (void)state;
    simd_random_lights();
}

#if PTLF_MODEL
static void test_random_models(void **state)
{
    (void)state;
    simd_random_models();
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_weights),
        cmocka_unit_test(test_random_lights),
#if PTLF_MODEL
        cmocka_unit_test(test_random_models),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
