/*
 * arith.c - 64-bit division shared by the runtime's files.
 *
 * On 32-bit cores the compiler turns a 64-bit "/" into a call to libgcc's
 * __aeabi_ldivmod/__udivmoddi4, about 900 bytes of Cortex-M4 code. Builds
 * for size (-Os) on such cores use a short restoring division loop
 * instead; every other build uses the compiler's division. Both give C's
 * quotient, truncated toward zero, so the results are identical.
 */
#include "ptlf_internal.h"

/* PTLF_SMALL_DIV can also be defined by hand (the unit test does, to
 * check it against the compiler's division on the host). */
#if defined(__OPTIMIZE_SIZE__) && UINTPTR_MAX <= 0xffffffffu && !defined(PTLF_SMALL_DIV)
#define PTLF_SMALL_DIV 1
#endif

uint64_t ptlf_udiv64(uint64_t n, uint64_t d)
{
#ifdef PTLF_SMALL_DIV
    /* One quotient bit per step, shifted into n as its bits shift out;
     * r < d <= 2^63 keeps r << 1 in range. */
    uint64_t r = 0;
    int i;
    for (i = 0; i < 64; i++) {
        r = r << 1 | n >> 63;
        n <<= 1;
        if (r >= d) {
            r -= d;
            n |= 1u;
        }
    }
    return n;
#else
    return n / d;
#endif
}

int64_t ptlf_sdiv64(int64_t n, int64_t d)
{
    uint64_t un = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    uint64_t ud = d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
    int64_t q = (int64_t)ptlf_udiv64(un, ud);
    return (n < 0) != (d < 0) ? -q : q;
}
