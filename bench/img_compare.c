/*
 * img_compare.c - PSNR and SSIM of two RGB images (PNG or JPEG) over the
 * pixels where either shows the object (differs from the background
 * colour given), as the novel-view quality benchmarks report them. The
 * background colour marks the mask only: errors are computed with
 * background pixels black, so any marker colour gives the same figures.
 * SSIM: 8x8 windows with stride 4 on luma (BT.601), C1 = (0.01*255)^2,
 * C2 = (0.03*255)^2, averaged over windows that touch the object.
 *
 * usage: img_compare A.png B.png [R,G,B]   prints "psnr ssim pixels"
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image_io.h"

static double luma(const uint8_t *p)
{
    return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
}

int main(int argc, char **argv)
{
    rgb_image a, b;
    char err[512];
    unsigned bg[3] = {0, 0, 0};
    uint8_t *mask;
    size_t n, i;
    double sse = 0, cnt = 0, ss = 0, sn = 0;
    uint32_t x, y, u, v;
    if (argc < 3) {
        fprintf(stderr, "usage: img_compare A.png B.png [R,G,B]\n");
        return 2;
    }
    if (argc > 3 && sscanf(argv[3], "%u,%u,%u", &bg[0], &bg[1], &bg[2]) != 3) {
        fprintf(stderr, "img_compare: background is R,G,B\n");
        return 2;
    }
    if (image_read(argv[1], 1u << 26, &a, err, sizeof err) ||
        image_read(argv[2], 1u << 26, &b, err, sizeof err)) {
        fprintf(stderr, "img_compare: %s\n", err);
        return 1;
    }
    if (a.width != b.width || a.height != b.height) {
        fprintf(stderr, "img_compare: sizes differ\n");
        return 1;
    }
    n = (size_t)a.width * a.height;
    mask = malloc(n);
    for (i = 0; i < n; i++) {
        int k, fa = 0, fb = 0;
        for (k = 0; k < 3; k++) {
            fa |= a.rgb[3 * i + k] != bg[k];
            fb |= b.rgb[3 * i + k] != bg[k];
        }
        mask[i] = (uint8_t)(fa | fb);
        /* the background colour only marks where no object is: errors and
         * SSIM are those of the images on black, whatever colour marked it */
        for (k = 0; k < 3; k++) {
            if (!fa)
                a.rgb[3 * i + k] = 0;
            if (!fb)
                b.rgb[3 * i + k] = 0;
        }
        if (mask[i]) {
            for (k = 0; k < 3; k++) {
                double d = (double)a.rgb[3 * i + k] - b.rgb[3 * i + k];
                sse += d * d;
            }
            cnt += 3;
        }
    }
    for (y = 0; y + 8 <= a.height; y += 4)
        for (x = 0; x + 8 <= a.width; x += 4) {
            double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, ma, mb, va, vb,
                   cov, c1 = 6.5025, c2 = 58.5225;
            int any = 0;
            for (v = 0; v < 8; v++)
                for (u = 0; u < 8; u++) {
                    size_t q = (size_t)(y + v) * a.width + x + u;
                    double p = luma(a.rgb + 3 * q), s = luma(b.rgb + 3 * q);
                    any |= mask[q];
                    sa += p, sb += s, saa += p * p, sbb += s * s, sab += p * s;
                }
            if (!any)
                continue;
            ma = sa / 64, mb = sb / 64;
            va = saa / 64 - ma * ma, vb = sbb / 64 - mb * mb;
            cov = sab / 64 - ma * mb;
            ss += ((2 * ma * mb + c1) * (2 * cov + c2)) /
                  ((ma * ma + mb * mb + c1) * (va + vb + c2));
            sn += 1;
        }
    printf("%.3f %.4f %.0f\n",
           cnt ? 10 * log10(255.0 * 255.0 / (sse / cnt + 1e-12)) : 99.0,
           sn ? ss / sn : 1.0, cnt / 3);
    free(mask);
    image_free(&a);
    image_free(&b);
    return 0;
}
