/*
 * ptm_fit_relit.c - see ptm_fit_relit.h.
 */
#include "ptm_fit_relit.h"
#include "diag.h"
#include "ptm_fit.h"

#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define P(i, j) ((i) + (j) * ((j) + 1) / 2) /* packed upper, i <= j */

/* Back weight of the blend, spec §9.3 in real numbers. */
static double back_weight(double tau, double lz)
{
    if (lz >= tau && (tau > 0 || lz >= 0))
        return 0;
    if ((tau > 0 && lz <= -tau) || (tau == 0 && lz < 0))
        return 1;
    return (tau - lz) / (2 * tau);
}

void ptm_relit_free(ptm_relit_fit *f)
{
    free(f->row);
    free(f->outer);
    free(f->use);
    free(f->light);
    free(f->wt);
    memset(f, 0, sizeof *f);
}

/* Solve (G + ridge I) c = rhs; G packed. 0 or -1. */
static int solve(const double g[78], double ridge, const double rhs[12],
                 double c[12])
{
    double a[78];
    int k;
    memcpy(a, g, sizeof a);
    for (k = 0; k < 12; k++) {
        a[P(k, k)] += ridge;
        c[k] = rhs[k];
    }
    return LAPACKE_dppsv(LAPACK_COL_MAJOR, 'U', 12, 1, a, c, 12) == 0 ? 0 : -1;
}

static int in_seam(double lz, double margin)
{
    return lz >= -margin && lz <= margin;
}

int ptm_relit_init(ptm_relit_fit *f, const double (*dir)[3], uint32_t n,
                   double tau, double margin, double sw, char *err,
                   size_t cap)
{
    uint32_t i, rows = n, r;
    int j, k;
    double c[12], rhs[12] = {0};
    const int ring = PTM_RELIT_RING;
    double mu = 0;
    memset(f, 0, sizeof *f);
    for (i = 0; i < n; i++)
        if (in_seam(dir[i][2], margin)) {
            rows += sw > 0 ? 2 : 0;
            mu = PTM_RELIT_CONTINUITY; /* the band has lights */
        }
    if (mu > 0)
        rows += (uint32_t)ring;
    f->row = calloc(rows, sizeof *f->row);
    f->outer = calloc(rows, sizeof *f->outer);
    f->light = calloc(rows, sizeof *f->light);
    f->wt = calloc(rows, sizeof *f->wt);
    f->use = calloc(n ? n : 1, 1);
    if (!f->row || !f->outer || !f->use || !f->light || !f->wt) {
        ptm_relit_free(f);
        msg(err, cap, "out of memory");
        return -1;
    }
    f->n = n;
    f->rows = rows;
    f->tau = tau;
    f->ridge = PTM_RELIT_RIDGE;
    f->iterations = PTM_RELIT_ITERATIONS;
    for (i = 0, r = 0; i < n; i++) {
        double m[6], a = back_weight(tau, dir[i][2]);
        ptm_monomials(dir[i][0], dir[i][1], m);
        for (k = 0; k < 6; k++) {
            f->row[r][k] = (1 - a) * m[k];
            f->row[r][6 + k] = a * m[k];
        }
        f->light[r] = i;
        f->wt[r++] = 1;
        f->use[i] = (uint8_t)((a < 1) | (a > 0) << 1);
        if (sw > 0 && in_seam(dir[i][2], margin)) {
            double q = sqrt(sw);
            for (k = 0; k < 6; k++) {
                f->row[r][k] = q * m[k];
                f->row[r + 1][6 + k] = q * m[k];
            }
            f->light[r] = f->light[r + 1] = i;
            f->wt[r++] = q;
            f->wt[r++] = q;
            f->use[i] = 3;
        }
    }
    /* continuity rows: sqrt(mu) (f - b) = 0 on a ring at lz = 0 */
    for (j = 0; mu > 0 && j < ring; j++, r++) {
        double m[6], q = sqrt(mu),
                     az = 2 * 3.14159265358979323846 * (j + 0.5) / ring;
        ptm_monomials(cos(az), sin(az), m);
        for (k = 0; k < 6; k++) {
            f->row[r][k] = q * m[k];
            f->row[r][6 + k] = -q * m[k];
        }
        f->light[r] = UINT32_MAX;
        f->wt[r] = 0;
    }
    for (r = 0; r < rows; r++)
        for (j = 0; j < 12; j++)
            for (k = 0; k <= j; k++) {
                f->outer[r][P(k, j)] = f->row[r][k] * f->row[r][j];
                f->all[P(k, j)] += f->outer[r][P(k, j)];
            }
    if (solve(f->all, 0, rhs, c) != 0) {
        msg(err, cap, "the %u lights do not determine the front and back "
                      "PTMs of the blended model (too few on a side)", n);
        ptm_relit_free(f);
        return -1;
    }
    return 0;
}

/* The censored fit with the given ridge into c. */
static void fit_ridge(const ptm_relit_fit *f, const double *lum, double ridge,
                      double c[12], double *work)
{
    uint32_t n = f->rows, i;
    uint8_t *act = (uint8_t *)(work + n); /* rows bytes */
    double rhs[12] = {0}, t[12], g[78];
    int it, k;
    for (i = 0; i < n; i++) {
        for (k = 0; k < 12; k++)
            if (f->light[i] != UINT32_MAX)
                rhs[k] += f->row[i][k] * f->wt[i] * lum[f->light[i]];
        act[i] = 1;
    }
    if (solve(f->all, ridge, rhs, c) != 0)
        memset(c, 0, 12 * sizeof *c);
    for (it = 0; it < f->iterations; it++) {
        int changed = 0;
        for (i = 0; i < n; i++) {
            double p = 0;
            uint8_t a;
            for (k = 0; k < 12; k++)
                p += f->row[i][k] * c[k];
            work[i] = p;
            a = (uint8_t)(f->light[i] == UINT32_MAX || lum[f->light[i]] > 0 || p > 0);
            changed |= a != act[i];
            act[i] = a;
        }
        if (!changed)
            break;
        memcpy(g, f->all, sizeof g);
        for (i = 0; i < n; i++)
            if (!act[i])
                for (k = 0; k < 78; k++)
                    g[k] -= f->outer[i][k];
        /* lum = 0 at the censored lights: rhs unchanged */
        if (solve(g, ridge, rhs, t) != 0)
            break;
        memcpy(c, t, sizeof t);
    }
}

void ptm_relit_apply(const ptm_relit_fit *f, const double *lum,
                     double front[6], double back[6], double *work)
{
    double c[12], ridge = f->ridge, big;
    int k, tries;
    for (tries = 0;; tries++) {
        fit_ridge(f, lum, ridge, c, work);
        for (big = 0, k = 0; k < 12; k++)
            big = fmax(big, fabs(c[k]));
        if (big <= PTM_RELIT_BOUND || tries == PTM_RELIT_BOUND_TRIES)
            break;
        ridge *= 4;
    }
    for (k = 0; k < 6; k++) {
        front[k] = c[k];
        back[k] = c[6 + k];
    }
}
