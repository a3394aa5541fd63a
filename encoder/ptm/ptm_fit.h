/*
 * ptm_fit.h - least-squares fitting of biquadratic PTMs (paper §3.2, Eq. 4)
 * and of separate front and back hemisphere PTMs (paper §5.3).
 *
 * For N light directions (unit vectors in the camera frame, spec §8.1) the
 * matrix M has rows [x², y², xy, x, y, 1] (the coefficient order a0..a5 of
 * spec §9.2). Its pseudo-inverse M+ (6 x N) is computed once by SVD
 * (LAPACKE_dgesvd); the least-squares coefficients of a pixel with
 * luminances L[0..N-1] are then the mat-vec M+ L. Because an acquisition
 * places the same lights around every camera (paper §5.1), one fitter
 * serves every pixel of every camera.
 */
#ifndef PTLF_PTM_FIT_H
#define PTLF_PTM_FIT_H

#include <stddef.h>
#include <stdint.h>

/* Geometries with cond(M) = s_max/s_min above this are refused: their
 * coefficients would amplify the rendering's errors by more than that. */
#define PTM_FIT_MAX_COND 1e4
/* Default seam margin: lights with |lz| < margin serve both hemispheres. */
#define PTM_FIT_SEAM_MARGIN 0.2

typedef struct ptm_fit {
    uint32_t n;       /* lights (columns of pinv) */
    uint32_t used;    /* lights taking part (the others have zero columns) */
    double cond;      /* condition number of M over the used lights */
    double sv[6];     /* singular values of M, largest first */
    double *pinv;     /* 6 x n, row-major: coefficient k = sum_i pinv[k*n+i] L[i] */
} ptm_fit;

/* The six monomials of a light, in coefficient order. */
void ptm_monomials(double lx, double ly, double m[6]);
/* The polynomial at (lx, ly). */
double ptm_eval(const double coef[6], double lx, double ly);

/* Build the pseudo-inverse for lights dir[0..n-1], of which only those with
 * mask[i] != 0 take part (mask NULL: all). Directions need not be exactly
 * unit (only x and y are used). Returns 0, or -1 with a message in err
 * when fewer than 6 lights take part, M has rank < 6, its condition number
 * exceeds PTM_FIT_MAX_COND, or memory runs out. */
int ptm_fit_init(ptm_fit *f, const double (*dir)[3], uint32_t n,
                 const uint8_t *mask, char *err, size_t err_cap);
void ptm_fit_free(ptm_fit *f);
/* coef = pinv * lum (lum has n entries; unused lights are ignored). */
void ptm_fit_apply(const ptm_fit *f, const double *lum, double coef[6]);

/* Front and back fits over one light set: a light with lz >= -margin is in
 * the front fit, one with lz <= margin in the back fit, so lights near the
 * seam (|lz| < margin) serve both. */
typedef struct ptm_hemi_fit {
    uint32_t n;
    double margin;
    uint8_t *use;                  /* per light: bit 0 front, bit 1 back (LGHT use) */
    uint32_t front_count, back_count;
    ptm_fit front, back;
    double *pinv12;                /* n x 12: per light the 6 front then 6 back weights */
} ptm_hemi_fit;

/* Returns 0, or -1 with a message naming the hemisphere that is
 * under-determined or ill-conditioned. */
int ptm_hemi_init(ptm_hemi_fit *h, const double (*dir)[3], uint32_t n,
                  double margin, char *err, size_t err_cap);
void ptm_hemi_free(ptm_hemi_fit *h);
/* Both fits of one pixel in one pass over its n luminances. */
void ptm_hemi_apply(const ptm_hemi_fit *h, const double *lum,
                    double front[6], double back[6]);

#endif
