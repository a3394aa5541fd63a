/*
 * image_r10a.c - R10a for profile 4 (spec 1.2 §4, §10): the runtime built
 * without it (-DPTLF_IMAGE_MODEL=0, and -DPTLF_MODEL=0 -DPTLF_IMAGE_MODEL=0)
 * refuses every valid profile 4 file with PTLF_E_UNSUPPORTED, after phase
 * A: a damaged one still gets the status of its damage (a bad header CRC,
 * R4; a file cut short, R7; a bad index CRC, R10), and a profile 4 header
 * with flags set is still R6's. Linked with the runtime's sources built
 * that way (tests/tests.mk). Exit 0 when every case holds.
 */
#include <stdio.h>

#include "p4_file.h"

static int fails;

static void expect(const char *what, ptlf_status got, ptlf_status want)
{
    if (got != want) {
        printf("FAIL: %s: %s, expected %s\n", what, ptlf_status_name(got),
               ptlf_status_name(want));
        fails++;
    }
}

static ptlf_status open_bytes(uint8_t *f, size_t size)
{
    ptlf_decoder d;
    void *ws;
    ptlf_status s = p3_open(&d, f, size, &ws);
    free(ws);
    return s;
}

int main(void)
{
    static const uint8_t cases[3][3] = {{PTLF_BASIS_HSH, 9, PTLF_LAYOUT_RGB},
                                        {PTLF_BASIS_PTM6, 6, PTLF_LAYOUT_LUM},
                                        {PTLF_BASIS_RBF, 5, PTLF_LAYOUT_MRGB}};
    uint64_t st = 9;
    int c;
    if (PTLF_OPENS_PROFILE_IMAGE) {
        printf("image_r10a: built with profile 4; nothing to check\n");
        return 1;
    }
    for (c = 0; c < 3; c++) {
        p4_model m;
        p4_list l;
        uint8_t *f;
        size_t size;
        p4_random(&m, cases[c][0], cases[c][1], cases[c][2], 5, 4, 6, &st);
        f = p4_make(&m, &size);
        expect("valid file", open_bytes(f, size), PTLF_E_UNSUPPORTED);
        f[60] ^= 1; /* header CRC: R4 */
        expect("header CRC", open_bytes(f, size), PTLF_E_HEADER_CRC);
        f[60] ^= 1;
        expect("cut short", open_bytes(f, size - 1), PTLF_E_TRUNCATED);
        f[64 + 12] ^= 1; /* entry 0's crc field: the index CRC, R10 */
        expect("index CRC", open_bytes(f, size), PTLF_E_INDEX_CRC);
        free(f);
        p4_list_of(&m, &l);
        l.flags = 2;
        f = p4_build_list(&l, &size);
        expect("flags", open_bytes(f, size), PTLF_E_HEADER);
        free(f);
        p4_free(&m);
    }
    printf("image_r10a: %s\n", fails ? "FAILED" : "profile 4 refused by R10a after phase A");
    return fails != 0;
}
