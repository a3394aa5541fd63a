/*
 * ptm_fit.c - see ptm_fit.h. M = U S V^T (thin SVD), M+ = V S^-1 U^T.
 */
#include "ptm_fit.h"
#include "diag.h"

#include <lapacke.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ptm_monomials(double lx, double ly, double m[6])
{
    m[0] = lx * lx;
    m[1] = ly * ly;
    m[2] = lx * ly;
    m[3] = lx;
    m[4] = ly;
    m[5] = 1.0;
}

double ptm_eval(const double c[6], double lx, double ly)
{
    return c[0] * lx * lx + c[1] * ly * ly + c[2] * lx * ly + c[3] * lx +
           c[4] * ly + c[5];
}

int ptm_fit_init(ptm_fit *f, const double (*dir)[3], uint32_t n,
                 const uint8_t *mask, char *err, size_t cap)
{
    double *a = NULL, *u = NULL, vt[36], superb[5];
    uint32_t i, m = 0, r;
    int k, j, rank;
    lapack_int info;
    memset(f, 0, sizeof *f);
    for (i = 0; i < n; i++)
        if (!mask || mask[i])
            m++;
    if (m < 6) {
        msg(err, cap, "%u light%s: a PTM has 6 coefficients and needs at "
                      "least 6 well-spread lights", m, m == 1 ? "" : "s");
        return -1;
    }
    a = malloc((size_t)m * 6 * sizeof *a);
    u = malloc((size_t)m * 6 * sizeof *u);
    f->pinv = calloc((size_t)n * 6, sizeof *f->pinv);
    if (!a || !u || !f->pinv) {
        msg(err, cap, "out of memory");
        goto fail;
    }
    for (i = 0, r = 0; i < n; i++)
        if (!mask || mask[i])
            ptm_monomials(dir[i][0], dir[i][1], a + 6 * r++);
    info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'S', 'S', (lapack_int)m, 6, a, 6,
                          f->sv, u, 6, vt, 6, superb);
    if (info != 0) {
        msg(err, cap, "SVD of the %u x 6 light matrix failed (LAPACK info %d)",
            m, (int)info);
        goto fail;
    }
    for (rank = 0; rank < 6 && f->sv[rank] > f->sv[0] * 1e-10; rank++)
        ;
    if (rank < 6) {
        msg(err, cap, "light geometry of %u lights has rank %d < 6: the six "
                      "PTM terms cannot be told apart (lights on one circle "
                      "or line?)", m, rank);
        goto fail;
    }
    f->cond = f->sv[0] / f->sv[5];
    if (f->cond > PTM_FIT_MAX_COND) {
        msg(err, cap, "light geometry of %u lights is ill-conditioned "
                      "(condition number %.3g > %.0g): spread the lights "
                      "wider", m, f->cond, PTM_FIT_MAX_COND);
        goto fail;
    }
    /* pinv[k][i] = sum_j V[k][j] / s_j * U[r][j] for the r-th used light. */
    for (i = 0, r = 0; i < n; i++) {
        if (mask && !mask[i])
            continue;
        for (k = 0; k < 6; k++) {
            double s = 0;
            for (j = 0; j < 6; j++)
                s += vt[6 * j + k] / f->sv[j] * u[6 * r + j];
            f->pinv[(size_t)k * n + i] = s;
        }
        r++;
    }
    f->n = n;
    f->used = m;
    free(a);
    free(u);
    return 0;
fail:
    free(a);
    free(u);
    free(f->pinv);
    memset(f, 0, sizeof *f);
    return -1;
}

void ptm_fit_free(ptm_fit *f)
{
    free(f->pinv);
    memset(f, 0, sizeof *f);
}

void ptm_fit_apply(const ptm_fit *f, const double *lum, double coef[6])
{
    uint32_t i;
    int k;
    for (k = 0; k < 6; k++) {
        const double *p = f->pinv + (size_t)k * f->n;
        double s = 0;
        for (i = 0; i < f->n; i++)
            s += p[i] * lum[i];
        coef[k] = s;
    }
}

int ptm_hemi_init(ptm_hemi_fit *h, const double (*dir)[3], uint32_t n,
                  double margin, char *err, size_t cap)
{
    uint8_t *mf, *mb;
    uint32_t i;
    char sub[256];
    int k;
    memset(h, 0, sizeof *h);
    if (!(margin >= 0 && margin < 1)) {
        msg(err, cap, "seam margin %g outside 0 .. 1", margin);
        return -1;
    }
    h->use = calloc(n ? n : 1, 1);
    mf = calloc(n ? n : 1, 1);
    mb = calloc(n ? n : 1, 1);
    h->pinv12 = malloc((size_t)(n ? n : 1) * 12 * sizeof *h->pinv12);
    if (!h->use || !mf || !mb || !h->pinv12) {
        msg(err, cap, "out of memory");
        goto fail;
    }
    for (i = 0; i < n; i++) {
        mf[i] = dir[i][2] >= -margin;
        mb[i] = dir[i][2] <= margin;
        h->use[i] = (uint8_t)(mf[i] | mb[i] << 1);
        h->front_count += mf[i];
        h->back_count += mb[i];
    }
    if (ptm_fit_init(&h->front, dir, n, mf, sub, sizeof sub) != 0) {
        msg(err, cap, "front hemisphere (lz >= %g, %u of %u lights): %s",
            -margin, h->front_count, n, sub);
        goto fail;
    }
    if (ptm_fit_init(&h->back, dir, n, mb, sub, sizeof sub) != 0) {
        msg(err, cap, "back hemisphere (lz <= %g, %u of %u lights): %s",
            margin, h->back_count, n, sub);
        goto fail;
    }
    for (i = 0; i < n; i++)
        for (k = 0; k < 6; k++) {
            h->pinv12[12 * (size_t)i + k] = h->front.pinv[(size_t)k * n + i];
            h->pinv12[12 * (size_t)i + 6 + k] = h->back.pinv[(size_t)k * n + i];
        }
    h->n = n;
    h->margin = margin;
    free(mf);
    free(mb);
    return 0;
fail:
    free(mf);
    free(mb);
    ptm_hemi_free(h);
    return -1;
}

void ptm_hemi_free(ptm_hemi_fit *h)
{
    ptm_fit_free(&h->front);
    ptm_fit_free(&h->back);
    free(h->use);
    free(h->pinv12);
    memset(h, 0, sizeof *h);
}

void ptm_hemi_apply(const ptm_hemi_fit *h, const double *lum, double front[6],
                    double back[6])
{
    double acc[12] = {0};
    uint32_t i;
    int k;
    for (i = 0; i < h->n; i++) {
        const double *p = h->pinv12 + 12 * (size_t)i;
        double l = lum[i];
        for (k = 0; k < 12; k++)
            acc[k] += p[k] * l;
    }
    for (k = 0; k < 6; k++) {
        front[k] = acc[k];
        back[k] = acc[6 + k];
    }
}
