/*
 * arith.c - 64-bit division shared by the runtime's files.
 *
 * On 32-bit cores the compiler turns a 64-bit "/" into a call to libgcc's
 * __aeabi_ldivmod/__udivmoddi4, about 900 bytes of Cortex-M4 code. Builds
 * for size (-Os) on such cores use a short restoring division loop
 * instead; every other build inlines the compiler's division (see
 * ptlf_internal.h). Both give C's quotient, truncated toward zero, so the
 * results are identical.
 */
#include "ptlf_internal.h"

/* PTLF_SMALL_DIV (ptlf_internal.h) can also be defined by hand: the unit
 * test does, to check the loop against the compiler's division on the
 * host. Without it the header's inline divisions are all there is. */
#ifdef PTLF_SMALL_DIV
uint64_t ptlf_udiv64(uint64_t n, uint64_t d)
{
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
}

int64_t ptlf_sdiv64(int64_t n, int64_t d)
{
    uint64_t un = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    uint64_t ud = d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
    int64_t q = (int64_t)ptlf_udiv64(un, ud);
    return (n < 0) != (d < 0) ? -q : q;
}
#else
typedef int ptlf_arith_unused; /* ISO C wants a declaration in every file */
#endif
