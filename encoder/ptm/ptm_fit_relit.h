/*
 * ptm_fit_relit.h - front and back PTMs of a pixel fitted for the model
 * the runtime actually evaluates (spec §9.3-9.4 in real numbers):
 *
 *     L(l) = max(0, (1 - a(lz)) f(lx, ly) + a(lz) b(lx, ly))
 *
 * with a(lz) the back weight of the hemisphere blend (0 for lz >= tau, 1
 * for lz <= -tau, (tau - lz) / (2 tau) between). The blend is linear in
 * the twelve coefficients, so one least-squares problem over all lights
 * gives both sets (instead of two separate fits that ignore the blend);
 * and the clamp at 0 is honoured by a censored fit: a light under which
 * the pixel is black (L = 0) and the model already predicts <= 0 costs
 * nothing. That minimises the convex
 *
 *     sum_{L_i > 0} (p_i - L_i)^2 + sum_{L_i = 0} max(0, p_i)^2
 *
 * (p_i the unclamped blend), an upper bound of the clamped model's squared
 * error, by Newton's method on its active set: solve with every lit light
 * and every black light the model lights, repeat until the set stops
 * changing (at most PTM_RELIT_ITERATIONS times).
 *
 * Regularisation: inside the blend band only the blend of f and b is
 * pinned by the lights there (on a 42-light icosphere: the lights at lz =
 * 0, where only (f + b) / 2 is), which leaves f - b free: novel lights in
 * the band are badly served, and a large f - b makes the relit image
 * change fast while a light moves through the band. So
 *   - lights of the seam band |lz| <= margin also enter each hemisphere
 *     on its own, with weight seam_weight (the old separate front/back
 *     fits, as a soft prior);
 *   - when the light set has lights in the seam band (which tell what
 *     the pixel does there), f - b is pulled towards 0 on PTM_RELIT_RING
 *     directions of the equator lz = 0, weight PTM_RELIT_CONTINUITY each
 *     (not censored): without it, where censoring frees f or b between
 *     the seam lights, a light moving through the band can change a
 *     pixel by 30 grey levels per degree. Without seam lights f and b
 *     extrapolate on their own, as for a flat surface lit from the front
 *     and black from behind, which they must reproduce exactly;
 *   - the normal equations (12 x 12, packed, LAPACKE_dppsv) get a small
 *     ridge, which matters when censoring leaves a hemisphere with too
 *     few lights to pin its six coefficients (it pulls them towards 0
 *     instead of letting one pixel blow up its plane's quantisation
 *     range);
 *   - a pixel with a coefficient beyond |a| = PTM_RELIT_BOUND is
 *     fitted again with 4 times the ridge until all are inside (at most
 *     PTM_RELIT_BOUND_TRIES times). Rule C5 lets a coefficient plane of
 *     both signs span only about hi + 2|lo| <= 8 (quantize.h), so one
 *     pixel beyond about 2.7 makes the plane clamp and every pixel of it
 *     lose precision: with 162 lights the torus's planes clamped
 *     (luminance rms 11.7 grey levels fitted, 13.4 quantised; bounded:
 *     11.7 both, +1.0 dB at novel lights, bench/mesh_budget.c). Pixels
 *     inside the bound (98-99% on the torus and the bust) are fitted as
 *     before (a ridge grown for every pixel biased exact fits:
 *     test_acquire_quad).
 * The weights were chosen on the built-in scene (bench/acq_budget.c,
 * novel lights) and the seam continuity test.
 */
#ifndef PTLF_PTM_FIT_RELIT_H
#define PTLF_PTM_FIT_RELIT_H

#include <stddef.h>
#include <stdint.h>

#ifndef PTM_RELIT_RIDGE /* (overridable for experiments) */
#define PTM_RELIT_ITERATIONS 8
#define PTM_RELIT_RIDGE 1e-3
#define PTM_RELIT_SEAM_WEIGHT 0.1
#define PTM_RELIT_CONTINUITY 0.01
#define PTM_RELIT_RING 16
#endif
#ifndef PTM_RELIT_BOUND /* |a| a fit may reach before its ridge grows */
#define PTM_RELIT_BOUND 2.5
#define PTM_RELIT_BOUND_TRIES 6
#endif

typedef struct ptm_relit_fit {
    uint32_t n, rows;   /* lights; rows of the problem */
    uint32_t *light;    /* per row: its light (UINT32_MAX: continuity row) */
    double *wt;         /* per row: sqrt of its weight */
    double tau;
    double ridge;
    int iterations;     /* 0: plain (uncensored) least squares */
    double (*row)[12];  /* per light: (1 - a) m, a m */
    double (*outer)[78];/* per light: row row^T, packed upper, column-major */
    double all[78];     /* sum of outer over every light */
    uint8_t *use;       /* per light: bit 0 in a front row, bit 1 in a back row */
} ptm_relit_fit;

/* dir: unit camera-frame light directions; tau as stored (tau_q14 /
 * 16384); margin: the seam band (lights with |lz| <= margin also serve
 * each hemisphere alone, with weight seam_weight; 0: not at all).
 * Returns 0, or -1 with a message when memory runs out or the
 * unregularised problem is singular (too few lights on a side). */
int ptm_relit_init(ptm_relit_fit *f, const double (*dir)[3], uint32_t n,
                   double tau, double margin, double seam_weight, char *err,
                   size_t err_cap);
void ptm_relit_free(ptm_relit_fit *f);
/* Doubles of work space ptm_relit_apply needs at most for n lights. */
#define PTM_RELIT_WORK(n) (2 * (3 * (size_t)(n) + PTM_RELIT_RING))
/* Fit one pixel's luminances lum[0..n-1] (>= 0). work: 2 * rows doubles
 * (at most PTM_RELIT_WORK(n)). */
void ptm_relit_apply(const ptm_relit_fit *f, const double *lum,
                     double front[6], double back[6], double *work);

#endif
