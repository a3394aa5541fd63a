/*
 * p4_normals.c - a profile 4 file of known normals for test_image_modes.sh
 * (issue 16), written by the encoder's ptlf_image_write:
 *
 *   p4_normals BASIS K LAYOUT W H OUT.ptlf NORMALS.f64
 *
 * BASIS ptm6|hsh|sh, LAYOUT lum|rgb. The scene: a hemisphere of normals
 * (tilt up to 53 degrees) in the middle of the image, around it a plane of
 * normal normalize(0.3, 0.2, 0.93); albedo rho = 0.45 .. 0.75 across the
 * columns, colour (1, 0.8, 0.6) (RGB: scaling each channel's terms; LUM:
 * the CHRM planes). The coefficients are computed from the normal n so that
 *
 *  - at openlime's three normal lights (elevation 45 degrees) the
 *    luminance is exactly rho n.l (so the three-light estimate is exact),
 *  - the luminance's analytic maximum (PTM6: the biquadratic's stationary
 *    point; HSH: the 4-term closed form; SH: the band-1 direction) is n,
 *
 * PTM6 (HP order): a = (-rho/2, -rho/2, 0, rho nx, rho ny, rho (nz/sqrt 2
 * + 1/4)). HSH: c1, c3 give rho n.l's xy part at cos theta = 1/sqrt 2,
 * c2 puts the 4-term maximum at cos theta = nz, c0 the rest. SH: c = rho n
 * / K1 in the order x, z, y (rho n.l for every light). Higher terms are 0.
 * Then quantised to 8 bits per plane (scale and offset from its range).
 * NORMALS.f64: the true unit normals, float64 little-endian, W*H*3, rows
 * top first (y up: row 0 is the top).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image_file.h"
#include "ptlf.h"

static void normal_at(uint32_t i, uint32_t j, uint32_t w, uint32_t h,
                      double n[3])
{
    double u = (2 * (i + 0.5) / w - 1) / 0.9, v = -(2 * (j + 0.5) / h - 1) / 0.9;
    double r2 = u * u + v * v;
    if (r2 < 0.64) {
        n[0] = u;
        n[1] = v;
        n[2] = sqrt(1 - r2);
    } else {
        double l = sqrt(0.3 * 0.3 + 0.2 * 0.2 + 0.93 * 0.93);
        n[0] = 0.3 / l;
        n[1] = 0.2 / l;
        n[2] = 0.93 / l;
    }
}

/* The luminance terms of normal n and albedo rho. */
static void terms(uint32_t basis, const double n[3], double rho, double *c)
{
    const double s2 = sqrt(0.5);
    if (basis == PTLF_BASIS_PTM6) {
        c[0] = c[1] = -rho / 2;
        c[2] = 0;
        c[3] = rho * n[0];
        c[4] = rho * n[1];
        c[5] = rho * (n[2] * s2 + 0.25);
    } else if (basis == PTLF_BASIS_HSH) {
        double K0 = 1 / sqrt(2 * M_PI), K1 = sqrt(6 / M_PI);
        double K2 = sqrt(3 / (2 * M_PI)), q = sqrt(s2 - 0.5);
        double u = 2 * n[2] - 1, f = rho * s2 / (2 * q); /* A = f sin(alpha) */
        double B = f * u * sqrt(1 + n[2]) / (2 * sqrt(n[2]));
        c[1] = rho * n[0] * s2 / (q * K1);
        c[3] = rho * n[1] * s2 / (q * K1);
        c[2] = B / K2;
        c[0] = (rho * n[2] * s2 - B * (2 * s2 - 1)) / K0;
    } else { /* SH: x, z, y */
        double K1 = sqrt(3) / (2 * sqrt(M_PI));
        c[0] = 0;
        c[1] = rho * n[0] / K1;
        c[2] = rho * n[2] / K1;
        c[3] = rho * n[1] / K1;
    }
}

int main(int argc, char **argv)
{
    static const double col[3] = {1.0, 0.8, 0.6};
    static const double lights[1][3] = {{0, 0, 1}};
    ptlf_image_src src;
    ptlfw_options opt;
    uint32_t basis, k, layout, w, h, P, i, j, p, ch;
    double *val, scale[51], offset[51], cterm[16];
    uint8_t *codes, *chroma = NULL;
    size_t px, q;
    char err[512];
    FILE *f;
    int rc;
    if (argc != 8) {
        fprintf(stderr, "usage: p4_normals ptm6|hsh|sh K lum|rgb W H OUT.ptlf NORMALS.f64\n");
        return 2;
    }
    basis = !strcmp(argv[1], "ptm6") ? PTLF_BASIS_PTM6
            : !strcmp(argv[1], "hsh") ? PTLF_BASIS_HSH
            : !strcmp(argv[1], "sh") ? PTLF_BASIS_SH : 0;
    k = (uint32_t)atoi(argv[2]);
    layout = !strcmp(argv[3], "rgb") ? PTLF_LAYOUT_RGB : PTLF_LAYOUT_LUM;
    w = (uint32_t)atoi(argv[4]);
    h = (uint32_t)atoi(argv[5]);
    if (!basis || k > 16 || k < 4 || w < 2 || h < 2 || w > 4096 || h > 4096) {
        fprintf(stderr, "p4_normals: bad arguments\n");
        return 2;
    }
    P = layout == PTLF_LAYOUT_RGB ? 3 * k : k;
    px = (size_t)w * h;
    val = calloc((size_t)P * px, sizeof *val);
    codes = calloc((size_t)P * px, 1);
    if (layout == PTLF_LAYOUT_LUM)
        chroma = malloc(3 * px);
    f = fopen(argv[7], "wb");
    if (!val || !codes || (layout == PTLF_LAYOUT_LUM && !chroma) || !f) {
        fprintf(stderr, "p4_normals: out of memory or cannot write\n");
        return 1;
    }
    for (j = 0; j < h; j++)
        for (i = 0; i < w; i++) {
            double n[3], rho = 0.45 + 0.3 * i / (w - 1);
            q = (size_t)j * w + i;
            normal_at(i, j, w, h, n);
            fwrite(n, sizeof n, 1, f);
            memset(cterm, 0, sizeof cterm);
            terms(basis, n, rho, cterm);
            for (p = 0; p < P; p++) {
                ch = layout == PTLF_LAYOUT_RGB ? p / k : 0;
                val[(size_t)p * px + q] =
                    cterm[p % k] * (layout == PTLF_LAYOUT_RGB ? col[ch] : 1);
            }
            if (chroma)
                for (ch = 0; ch < 3; ch++)
                    chroma[ch * px + q] = (uint8_t)lround(col[ch] * 255);
        }
    fclose(f);
    for (p = 0; p < P; p++) {
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (q = 0; q < px; q++) {
            double v = val[(size_t)p * px + q];
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
        }
        scale[p] = hi > lo ? (hi - lo) / 255 : 1.0 / 255;
        offset[p] = lo;
        for (q = 0; q < px; q++)
            codes[(size_t)p * px + q] =
                (uint8_t)lround((val[(size_t)p * px + q] - lo) / scale[p]);
    }
    if (chroma)
        for (ch = 0; ch < 3; ch++) {
            scale[P + ch] = 1.0 / 255;
            offset[P + ch] = 0;
        }
    memset(&src, 0, sizeof src);
    src.basis = basis;
    src.coef_count = k;
    src.layout = layout;
    src.width = w;
    src.height = h;
    src.scale = scale;
    src.offset = offset;
    src.planes = codes;
    src.chroma = chroma;
    src.light_count = 1;
    src.lights = lights;
    memset(&opt, 0, sizeof opt);
    rc = ptlf_image_write(argv[6], &src, &opt, err, sizeof err);
    if (rc != 0)
        fprintf(stderr, "p4_normals: %s\n", err);
    free(val);
    free(codes);
    free(chroma);
    return rc ? 1 : 0;
}
