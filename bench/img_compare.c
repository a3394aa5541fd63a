/*
 * img_compare.c - PSNR and SSIM of two RGB images (PNG or JPEG) over the
 * pixels where either shows the object (differs from the background
 * colour given), as the novel-view quality benchmarks report them. The
 * background colour marks the mask only: errors are computed with
 * background pixels black, so any marker colour gives the same figures.
 * SSIM: 8x8 windows with stride 4 on luma (BT.601), C1 = (0.01*255)^2,
 * C2 = (0.03*255)^2, averaged over windows that touch the object.
 *
 * --magnify: A is smaller than B by an integer factor and is first
 * magnified to B's size bilinearly over its object pixels (a pixel whose
 * nearest source pixel is background stays background): what the ground
 * truth rendered at a light field's camera resolution loses by
 * magnification alone.
 *
 * PTLF_SHEET=OUT.png in the environment: also write B | A | 4 |A - B|
 * side by side (truth | result | error, when A is the result).
 *
 * usage: img_compare [--magnify] A.png B.png [R,G,B]
 * prints "psnr ssim pixels"
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image_io.h"
#include "png_out.h"

static double luma(const uint8_t *p)
{
    return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
}

/* a (w x h, background bg) magnified f times, bilinear over the object. */
static int magnify(rgb_image *a, uint32_t f, const unsigned bg[3])
{
    uint32_t w = a->width, h = a->height, W = w * f, H = h * f, x, y;
    uint8_t *o = malloc((size_t)W * H * 3);
    if (!o)
        return -1;
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            double fx = (x + 0.5) / f - 0.5, fy = (y + 0.5) / f - 0.5;
            long x0 = (long)floor(fx), y0 = (long)floor(fy);
            const uint8_t *np = a->rgb + 3 * ((size_t)(y / f) * w + x / f);
            uint8_t *d = o + 3 * ((size_t)y * W + x);
            int k, i, j, is_bg = np[0] == bg[0] && np[1] == bg[1] && np[2] == bg[2];
            double s[3] = {0, 0, 0}, ws = 0;
            if (is_bg) {
                memcpy(d, np, 3);
                continue;
            }
            for (j = 0; j < 2; j++)
                for (i = 0; i < 2; i++) {
                    long sx = x0 + i, sy = y0 + j;
                    const uint8_t *p;
                    double wt = (i ? fx - x0 : 1 - (fx - x0)) *
                                (j ? fy - y0 : 1 - (fy - y0));
                    sx = sx < 0 ? 0 : (sx >= (long)w ? (long)w - 1 : sx);
                    sy = sy < 0 ? 0 : (sy >= (long)h ? (long)h - 1 : sy);
                    p = a->rgb + 3 * ((size_t)sy * w + (size_t)sx);
                    if (p[0] == bg[0] && p[1] == bg[1] && p[2] == bg[2])
                        continue;
                    for (k = 0; k < 3; k++)
                        s[k] += wt * p[k];
                    ws += wt;
                }
            for (k = 0; k < 3; k++)
                d[k] = (uint8_t)floor(s[k] / ws + 0.5); /* ws > 0: np is object */
        }
    free(a->rgb);
    a->rgb = o;
    a->width = W;
    a->height = H;
    return 0;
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
    int mag = argc > 1 && !strcmp(argv[1], "--magnify");
    argv += mag;
    argc -= mag;
    if (argc < 3) {
        fprintf(stderr, "usage: img_compare [--magnify] A.png B.png [R,G,B]\n");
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
    if (mag && (a.width == 0 || b.width % a.width || b.width / a.width != b.height / a.height ||
                b.height % a.height || magnify(&a, b.width / a.width, bg) != 0)) {
        fprintf(stderr, "img_compare: --magnify needs B an integer multiple of A\n");
        return 1;
    }
    if (a.width != b.width || a.height != b.height) {
        fprintf(stderr, "img_compare: sizes differ\n");
        return 1;
    }
    n = (size_t)a.width * a.height;
    if (getenv("PTLF_SHEET")) {
        uint8_t *sh = malloc(9 * n);
        for (y = 0; sh && y < a.height; y++)
            for (x = 0; x < a.width; x++)
                for (u = 0; u < 3; u++) {
                    size_t s0 = 3 * ((size_t)y * a.width + x) + u, row = (size_t)y * 3 * a.width;
                    int d = 4 * abs((int)a.rgb[s0] - (int)b.rgb[s0]);
                    sh[3 * (row + x) + u] = b.rgb[s0];
                    sh[3 * (row + a.width + x) + u] = a.rgb[s0];
                    sh[3 * (row + 2 * a.width + x) + u] = (uint8_t)(d > 255 ? 255 : d);
                }
        if (!sh || png_write_rgb(getenv("PTLF_SHEET"), sh, 3 * a.width, a.height, err, sizeof err))
            fprintf(stderr, "img_compare: sheet: %s\n", sh ? err : "out of memory");
        free(sh);
    }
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
