/*
 * model_quant.c - see model_quant.h.
 */
#include "model_quant.h"

#include <math.h>
#include <stdlib.h>

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

double model_quant_error(const float *v, size_t n, quant_param q)
{
    double s = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        double e = quant_decode(quant_encode(v[i], q), q) - v[i];
        s += e * e;
    }
    return s;
}

int model_quant_choose(float *v, size_t n, quant_param *q)
{
    /* trimmed fractions at each end */
    static const double trim[] = {0, 1e-4, 1e-3, 3e-3, 1e-2};
    double best = -1;
    size_t t;
    int sat;
    if (n == 0) {
        quant_choose(0, 0, q, NULL, NULL);
        return 0;
    }
    qsort(v, n, sizeof *v, cmp_float);
    for (t = 0; t < sizeof trim / sizeof trim[0]; t++) {
        size_t k = (size_t)(trim[t] * (double)n), lo = k, hi = n - 1 - k;
        quant_param c;
        double e;
        if (t > 0 && k == 0)
            continue; /* the same range as untrimmed */
        if (lo > hi)
            break;
        quant_choose(v[lo], v[hi], &c, NULL, NULL);
        e = model_quant_error(v, n, c);
        if (best < 0 || e < best) {
            best = e;
            *q = c;
        }
    }
    {
        quant_param full;
        sat = quant_choose(v[0], v[n - 1], &full, NULL, NULL);
    }
    return sat;
}
