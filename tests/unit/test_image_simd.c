/*
 * test_image_simd.c - profile 4's SIMD relight kernels (runtime/
 * simd_image.h) and scalar block loop against a pixel-by-pixel reference
 * of spec 1.2 §16.8, bit for bit (the cases: image_simd_cases.h).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include "test_support.h"
#include "ptlf_internal.h"

#define SIMD_FAIL(args) fail_msg args
#include "image_simd_cases.h"

static void test_image_cases(void **state)
{
    (void)state;
    assert_true(simd_image_cases(3000) >= 3000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_image_cases),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
