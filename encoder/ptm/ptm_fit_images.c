/*
 * ptm_fit_images.c - see ptm_fit_images.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "ptm_fit_images.h"
#include "diag.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "image_io.h"
#include "ptm_fit.h"
#include "quantize.h"

static double psnr(double sse, double n)
{
    if (n <= 0)
        return 0;
    if (sse <= 0)
        return INFINITY;
    return 10 * log10(255.0 * 255.0 / (sse / n));
}

int ptm_fit_images(const lp_file *lp, ptm2d *out, fit_report *rep,
                   int progress, char *err, size_t cap)
{
    rgb_image *img;
    ptm_fit fit;
    uint32_t i, w = 0, h = 0;
    size_t px, q;
    double *coef = NULL, *lum = NULL, t0 = now(), sse_fit = 0, sse_q = 0;
    int k, rc = -1;
    memset(out, 0, sizeof *out);
    memset(rep, 0, sizeof *rep);
    memset(&fit, 0, sizeof fit);
    for (i = 0; i < lp->count; i++)
        if (lp->dir[i][2] < -0.01) {
            snprintf(err, cap, "light %u (%s) is below the horizon (lz = "
                               "%.3f): a 2D PTM fits the upper hemisphere",
                     i + 1, lp->paths[i], lp->dir[i][2]);
            return -1;
        }
    if (ptm_fit_init(&fit, (const double(*)[3])lp->dir, lp->count, NULL,
                     err, cap) != 0)
        return -1;
    rep->cond = fit.cond;
    img = calloc(lp->count, sizeof *img);
    if (!img) {
        snprintf(err, cap, "out of memory");
        ptm_fit_free(&fit);
        return -1;
    }
    for (i = 0; i < lp->count; i++) {
        if (image_read(lp->paths[i], (uint64_t)PTLF_MAX_DIMENSION * 8192, &img[i],
                       err, cap) != 0)
            goto done;
        if (i == 0) {
            w = img[0].width;
            h = img[0].height;
            if (w > PTLF_MAX_DIMENSION || h > PTLF_MAX_DIMENSION) {
                snprintf(err, cap, "%s: %ux%u exceeds %u", lp->paths[0], w,
                         h, PTLF_MAX_DIMENSION);
                goto done;
            }
        } else if (img[i].width != w || img[i].height != h) {
            snprintf(err, cap, "%s is %ux%u, but %s is %ux%u: all captures "
                               "must have the same size",
                     lp->paths[i], img[i].width, img[i].height, lp->paths[0],
                     w, h);
            goto done;
        }
        if (progress)
            fprintf(stderr, "\rptlf fit: loading %u/%u", i + 1, lp->count);
    }
    rep->seconds_load = now() - t0;
    t0 = now();
    px = (size_t)w * h;
    rep->images = lp->count;
    rep->width = w;
    rep->height = h;
    coef = malloc(px * 6 * sizeof *coef);
    lum = malloc(lp->count * sizeof *lum);
    out->lum = malloc(6 * px);
    out->chroma = malloc(3 * px);
    if (!coef || !lum || !out->lum || !out->chroma) {
        snprintf(err, cap, "out of memory for %ux%u", w, h);
        goto done;
    }
    memset(&out->cam, 0, sizeof out->cam);
    out->cam.width = w;
    out->cam.height = h;
    out->cam.projection = PTLF_PROJ_PLANAR;
    out->cam.extent_q16 = 65536;
    out->cam.axis_q30[0][0] = out->cam.axis_q30[1][1] =
        out->cam.axis_q30[2][2] = 1 << 30;
    for (q = 0; q < px; q++) {
        double kc[3] = {0, 0, 0}, den = 0, kmax = 0;
        int c;
        for (i = 0; i < lp->count; i++) {
            const uint8_t *p = img[i].rgb + 3 * q;
            lum[i] = (0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]) / 255.0;
            for (c = 0; c < 3; c++)
                kc[c] += p[c] / 255.0 * lum[i];
            den += lum[i] * lum[i];
        }
        ptm_fit_apply(&fit, lum, coef + 6 * q);
        /* colour = k_c * L per channel, by least squares; chroma bytes are
         * k_c / kmax and the polynomial carries kmax (spec §9.4). */
        for (c = 0; c < 3; c++) {
            kc[c] = den > 0 ? kc[c] / den : 0;
            if (kc[c] > kmax)
                kmax = kc[c];
        }
        for (c = 0; c < 3; c++)
            out->chroma[(size_t)c * px + q] =
                kmax > 0 ? (uint8_t)lround(255 * kc[c] / kmax) : 0;
        for (k = 0; k < 6; k++)
            coef[6 * q + (size_t)k] *= kmax;
        if (progress && q % ((size_t)w * 64) == 0)
            fprintf(stderr, "\rptlf fit: fitting row %zu/%u     ", q / w, h);
    }
    for (k = 0; k < 6; k++) {
        quant_range r;
        quant_param qp;
        quant_range_init(&r);
        for (q = 0; q < px; q++)
            quant_range_add(&r, coef[6 * q + (size_t)k]);
        rep->clamped_planes += (uint32_t)quant_choose(r.lo, r.hi, &qp, NULL,
                                                      NULL);
        out->cam.scale_q24[0][k] = qp.scale_q24;
        out->cam.bias[0][k] = qp.bias;
        for (q = 0; q < px; q++) {
            uint8_t code = quant_encode(coef[6 * q + (size_t)k], qp);
            double e = fabs(quant_decode(code, qp) - coef[6 * q + (size_t)k]);
            out->lum[(size_t)k * px + q] = code;
            if (e > rep->max_coef_err)
                rep->max_coef_err = e;
        }
    }
    /* Errors: the float model against the images, the quantised model
     * against the float model, both as 8-bit RGB. */
    for (i = 0; i < lp->count; i++) {
        double m[6];
        ptm_monomials(lp->dir[i][0], lp->dir[i][1], m);
        for (q = 0; q < px; q++) {
            double lf = 0, lq = 0;
            int c;
            for (k = 0; k < 6; k++) {
                quant_param qp = {out->cam.scale_q24[0][k], out->cam.bias[0][k]};
                lf += coef[6 * q + (size_t)k] * m[k];
                lq += quant_decode(out->lum[(size_t)k * px + q], qp) * m[k];
            }
            for (c = 0; c < 3; c++) {
                double ch = out->chroma[(size_t)c * px + q];
                double vf = fmin(255, fmax(0, lf * ch));
                double vq = fmin(255, fmax(0, lq * ch));
                double d = vf - img[i].rgb[3 * q + (size_t)c];
                sse_fit += d * d;
                sse_q += (vq - vf) * (vq - vf);
            }
        }
    }
    rep->fit_psnr = psnr(sse_fit, 3.0 * (double)px * lp->count);
    rep->quant_psnr = psnr(sse_q, 3.0 * (double)px * lp->count);
    rep->seconds_fit = now() - t0;
    if (progress)
        fprintf(stderr, "\rptlf fit: %u images %ux%u fitted in %.2f s      \n",
                lp->count, w, h, rep->seconds_fit);
    rc = 0;
done:
    if (rc)
        ptm2d_free(out);
    for (i = 0; i < lp->count; i++)
        image_free(&img[i]);
    free(img);
    free(coef);
    free(lum);
    ptm_fit_free(&fit);
    return rc;
}
