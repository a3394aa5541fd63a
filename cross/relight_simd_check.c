/*
 * relight_simd_check.c - the cases of tests/unit/relight_simd_cases.h
 * without cmocka, for targets run under qemu-user (the NEON kernel of
 * runtime/simd.h in an aarch64 -O2 build: `make test-simd-cross`), and
 * those of tests/unit/image_simd_cases.h (profile 4, simd_image.h).
 * Prints the first mismatch and exits 1, or prints a summary.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ptlf_internal.h"

/* as runtime/simd.h picks it */
#if defined(__OPTIMIZE_SIZE__) || defined(PTLF_NO_SIMD)
#define KERNEL "none"
#elif defined(__SSE2__) && defined(__x86_64__) &&                             \
    (defined(__GNUC__) || defined(__clang__)) && !defined(PTLF_NO_AVX2)
#define KERNEL "SSE2, AVX2 where the CPU has it"
#elif defined(__SSE2__)
#define KERNEL "SSE2"
#elif defined(__ARM_NEON)
#define KERNEL "NEON"
#else
#define KERNEL "none"
#endif

#define SIMD_FAIL(args)                                                        \
    do {                                                                       \
        printf args;                                                           \
        printf("\n");                                                          \
        exit(1);                                                               \
    } while (0)
#include "relight_simd_cases.h"
#include "image_simd_cases.h"

int main(void)
{
    simd_random_weights();
    simd_random_lights();
    printf("relight rows = scalar pixels: 2100 setups, both formats (kernel: %s)\n",
           KERNEL);
#if PTLF_MODEL
    simd_random_models();
    printf("profile 3 relight rows = scalar pixels: 1500 setups, both formats (kernel: %s)\n",
           KERNEL);
#endif
    printf("profile 4 relight rows = the 16.8 reference: %u runs of 2000 setups, "
           "both formats (kernel: %s)\n",
           (unsigned)simd_image_cases(2000), KERNEL);
    return 0;
}
