/*
 * model_fit.h - the QUAD9 fit of one pixel (spec 1.1 §15.5's rationale):
 * least squares of the nine basis functions on the pixel's *lit*
 * samples, the acquisition lights above its horizon (n.l > 0) and not in
 * cast shadow there (visibility > 1/2), each sample divided by its
 * visibility (the renderer's PCF gives partial values at shadow edges;
 * the relight multiplies by the visibility again). The horizon cut and
 * the shadows are left to HNRM and VISB.
 *
 * Normal equations (9x9, the pixel's subset of the lights) solved by
 * LAPACKE (Cholesky, dppsv) with a ridge relative to their trace: 1e-3
 * with MODEL_FIT_FEW or more lit samples; with fewer (a pixel lit from a
 * narrow cone only) 0.1 on the eight non-constant terms, so the fit
 * tends to a constant plus a gentle slope instead of extrapolating a
 * quadric over the rest of the hemisphere; no lit sample at all gives
 * all zeros (the pixel is dark under every acquisition light).
 */
#ifndef PTLF_MODEL_FIT_H
#define PTLF_MODEL_FIT_H

#include <stddef.h>
#include <stdint.h>

#include "model_basis.h"

#ifndef MODEL_FIT_RIDGE /* -D for experiments (bench) */
#define MODEL_FIT_RIDGE 1e-3
#endif
#define MODEL_FIT_RIDGE_FEW 0.1
#define MODEL_FIT_FEW 12

typedef struct model_fit {
    uint32_t n;
    double (*light)[3];      /* camera-frame unit directions */
    double (*b)[MODEL_K];    /* the basis at each light */
} model_fit;

int model_fit_init(model_fit *f, const double (*light)[3], uint32_t n,
                   char *err, size_t cap);
void model_fit_free(model_fit *f);

/* Fit coef[0..8] to luminances y[0..n-1] with per-light visibility vis
 * (NULL: visible everywhere) for the camera-frame normal nrm (NULL: every
 * light above the horizon). Returns the number of lit samples, or -1 if
 * the solver failed (coef then 0). */
int model_fit_pixel(const model_fit *f, const double *y, const float *vis,
                    const double nrm[3], double coef[MODEL_K]);

#endif
