/*
 * ptm_fit_images.h - a classic 2D PTM from a stack of captures (paper
 * §3.2): luminance by Eq. 1, a biquadratic per pixel by least squares with
 * one pseudo-inverse for the light geometry (ptm_fit), a constant
 * chromaticity per pixel, and 8-bit quantisation per coefficient plane.
 */
#ifndef PTLF_PTM_FIT_IMAGES_H
#define PTLF_PTM_FIT_IMAGES_H

#include <stddef.h>
#include <stdint.h>

#include "lp_file.h"
#include "ptm_convert.h"

typedef struct fit_report {
    uint32_t images, width, height;
    double cond;          /* condition number of the light geometry */
    double fit_psnr;      /* float model vs the input images, RGB bytes */
    double quant_psnr;    /* quantised model vs the float model */
    double max_coef_err;  /* largest |a - dequantised a| */
    uint32_t clamped_planes;
    double seconds_load, seconds_fit;
} fit_report;

/* progress: print progress to stderr. Returns 0 or -1 with a message. */
int ptm_fit_images(const lp_file *lp, ptm2d *out, fit_report *rep,
                   int progress, char *err, size_t cap);

#endif
