/*
 * simd_rows_check.h - the check the SIMD case files share
 * (relight_simd_cases.h: profiles 1 and 3; image_simd_cases.h: profile
 * 4): ptlf_relight_rows of a random strip of a w x h camera, in both pixel
 * formats with a random stride, against a pixel reference, every pixel bit
 * for bit, the stride's padding untouched. The includer defines
 * SIMD_FAIL((fmt, ...)) and includes <stdio.h>, <stdlib.h>, <string.h>
 * and ptlf_internal.h first.
 */
#ifndef SIMD_ROWS_CHECK_H
#define SIMD_ROWS_CHECK_H

/* The reference's pixel q (c in 0..255 each). */
typedef void (*simd_ref_pixel)(const ptlf_relight_setup *s,
                               const ptlf_planes *p, size_t q, uint32_t c[3]);

/* out: room for h rows of 2 w + 8 ... 3 w + 8 bytes; rnd draws the strip
 * and the strides; desc names the case in the messages. */
static void simd_check_rows(const ptlf_relight_setup *s, const ptlf_planes *p,
                            uint8_t *out, uint32_t (*rnd)(void),
                            simd_ref_pixel ref, const char *desc)
{
    uint32_t w = p->width, h = p->height, fmt, r, j, row0, rows;
    for (fmt = 0; fmt < 2; fmt++) {
        size_t bpp = fmt ? 2 : 3, stride = w * bpp + rnd() % 9, q;
        ptlf_pixel_format f = fmt ? PTLF_RGB565 : PTLF_RGB888;
        row0 = rnd() % h;
        rows = 1 + rnd() % (h - row0);
        memset(out, 0xA5, stride * rows);
        if (ptlf_relight_rows(s, p, row0, rows, f, out, stride) != PTLF_OK)
            SIMD_FAIL(("%s w %u: ptlf_relight_rows failed", desc, w));
        for (r = 0; r < rows; r++) {
            const uint8_t *o = out + r * stride;
            for (j = 0; j < w; j++) {
                uint32_t c[3];
                q = (size_t)(row0 + r) * w + j;
                ref(s, p, q, c);
                if (fmt == 0) {
                    if (o[3 * j] != c[0] || o[3 * j + 1] != c[1] ||
                        o[3 * j + 2] != c[2])
                        SIMD_FAIL(("%s w %u row %u col %u: %u %u %u, reference "
                                   "%u %u %u",
                                   desc, w, row0 + r, j, o[3 * j], o[3 * j + 1],
                                   o[3 * j + 2], c[0], c[1], c[2]));
                } else {
                    uint16_t v, e = (uint16_t)((c[0] >> 3) << 11 |
                                               (c[1] >> 2) << 5 | (c[2] >> 3));
                    memcpy(&v, o + 2 * j, 2);
                    if (v != e)
                        SIMD_FAIL(("%s 565 w %u row %u col %u: %04x, reference "
                                   "%04x",
                                   desc, w, row0 + r, j, v, e));
                }
            }
            for (j = (uint32_t)(w * bpp); j < stride; j++)
                if (o[j] != 0xA5)
                    SIMD_FAIL(("%s w %u row %u: padding byte %u written", desc,
                               w, row0 + r, j));
        }
    }
}

#endif
