/*
 * model_fit.c - see model_fit.h.
 */
#include "model_fit.h"
#include "diag.h"

#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#define P(i, j) ((i) + (j) * ((j) + 1) / 2) /* packed upper, i <= j */
#define NP (MODEL_K * (MODEL_K + 1) / 2)

int model_fit_init(model_fit *f, const double (*light)[3], uint32_t n,
                   char *err, size_t cap)
{
    uint32_t i;
    memset(f, 0, sizeof *f);
    f->light = malloc((n ? n : 1) * sizeof *f->light);
    f->b = malloc((n ? n : 1) * sizeof *f->b);
    if (!f->light || !f->b) {
        model_fit_free(f);
        msg(err, cap, "out of memory");
        return -1;
    }
    f->n = n;
    for (i = 0; i < n; i++) {
        memcpy(f->light[i], light[i], sizeof f->light[i]);
        model_quad9(light[i], f->b[i]);
    }
    return 0;
}

void model_fit_free(model_fit *f)
{
    free(f->light);
    free(f->b);
    memset(f, 0, sizeof *f);
}

int model_fit_pixel(const model_fit *f, const double *y, const float *vis,
                    const double nrm[3], double coef[MODEL_K])
{
    double g[NP], tr = 0, ridge;
    uint32_t l;
    int i, j, lit = 0;
    memset(g, 0, sizeof g);
    memset(coef, 0, MODEL_K * sizeof *coef);
    for (l = 0; l < f->n; l++) {
        const double *b = f->b[l], *d = f->light[l];
        double v = vis ? vis[l] : 1, t;
        if (nrm && nrm[0] * d[0] + nrm[1] * d[1] + nrm[2] * d[2] <= 0)
            continue;
        if (!(v > 0.5))
            continue;
        t = y[l] / (v < 1 ? v : 1);
        for (j = 0; j < MODEL_K; j++) {
            for (i = 0; i <= j; i++)
                g[P(i, j)] += b[i] * b[j];
            coef[j] += b[j] * t;
        }
        lit++;
    }
    if (!lit)
        return 0;
    for (i = 0; i < MODEL_K; i++)
        tr += g[P(i, i)];
    tr /= MODEL_K;
    if (lit >= MODEL_FIT_FEW) {
        ridge = MODEL_FIT_RIDGE * tr;
        for (i = 0; i < MODEL_K; i++)
            g[P(i, i)] += ridge;
    } else {
        ridge = MODEL_FIT_RIDGE_FEW * tr;
        g[P(0, 0)] += 1e-9 * tr;
        for (i = 1; i < MODEL_K; i++)
            g[P(i, i)] += ridge;
    }
    if (LAPACKE_dppsv(LAPACK_COL_MAJOR, 'U', MODEL_K, 1, g, coef, MODEL_K) != 0) {
        memset(coef, 0, MODEL_K * sizeof *coef);
        return -1;
    }
    return lit;
}
