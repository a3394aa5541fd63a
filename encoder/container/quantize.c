/*
 * quantize.c - see quantize.h.
 *
 * For a given scale s the admissible biases form an interval: with
 * x = a*2^24/s, code(x) = floor(x + b + 1/2) is >= 0 for all a >= lo iff
 * b >= -lo' - 1/2 (lo' = lo*2^24/s), and <= 255 for all a <= hi iff
 * b < 255.5 - hi'. Of the admissible biases the one of least magnitude is
 * taken (it keeps s*(255+|b|) smallest). The least s giving a non-empty
 * interval lies between range*2^24/256 and range*2^24/255; larger s only
 * lowers the precision, and the C5 product s*(255+|b|) (about
 * 255*s + |lo|*2^24, or hi*2^24 for a positive plane) grows with s, so s
 * is searched upwards from there, starting higher where the bias would
 * not fit i16.
 */
#include "quantize.h"

#include <math.h>
#include <stddef.h>

#define Q24 16777216.0

void quant_range_init(quant_range *r)
{
    r->lo = INFINITY;
    r->hi = -INFINITY;
    r->count = 0;
}

void quant_range_add(quant_range *r, double a)
{
    if (a != a)
        return;
    if (a < r->lo)
        r->lo = a;
    if (a > r->hi)
        r->hi = a;
    r->count++;
}

void quant_range_merge(quant_range *r, const quant_range *o)
{
    if (o->lo < r->lo)
        r->lo = o->lo;
    if (o->hi > r->hi)
        r->hi = o->hi;
    r->count += o->count;
}

int quant_c5_ok(quant_param q)
{
    uint64_t mag = 255u + (uint64_t)(q.bias < 0 ? -(int32_t)q.bias : q.bias);
    return q.scale_q24 >= 1 && (uint64_t)q.scale_q24 * mag <= QUANT_C5;
}

uint8_t quant_encode(double a, quant_param q)
{
    double x;
    if (a != a)
        a = 0;
    x = floor(a * Q24 / q.scale_q24 + q.bias + 0.5);
    if (x < 0)
        return 0;
    if (x > 255)
        return 255;
    return (uint8_t)x;
}

double quant_decode(uint8_t c, quant_param q)
{
    return (double)q.scale_q24 * ((int32_t)c - q.bias) / Q24;
}

/* The admissible bias of least magnitude for scale s: 1 and *b, or 0. */
static int bias_for(double lo, double hi, uint32_t s, int32_t *b)
{
    double l = lo * Q24 / s, h = hi * Q24 / s;
    double bmin = ceil(-l - 0.5), bmax = ceil(255.5 - h) - 1;
    double pick;
    if (bmin > bmax)
        return 0;
    pick = bmin > 0 ? bmin : (bmax < 0 ? bmax : 0);
    if (pick < -32768 || pick > 32767)
        return 0;
    *b = (int32_t)pick;
    /* Guard the floating-point boundaries: these are the encoder's own
     * expressions for the two ends. */
    if (floor(l + *b + 0.5) < 0 || floor(h + *b + 0.5) > 255)
        return 0;
    return 1;
}

/* 0 and q when [lo, hi] fits under C5, else -1. */
static int try_range(double lo, double hi, quant_param *q)
{
    const uint32_t smax = QUANT_C5 / 255u;
    /* Codes reach half a step beyond 0 and 255: s >= range*2^24/256. */
    double r = (hi - lo) * Q24 / 256.0, m = 0, s0;
    uint32_t s;
    int fails = 0;
    /* The i16 bias must reach the far end: for lo > 0, b ~ 255 - hi*2^24/s
     * >= -32768; for hi < 0, b ~ -lo*2^24/s <= 32767. */
    if (lo > 0)
        m = hi * Q24 / 33023.5;
    else if (hi < 0)
        m = -lo * Q24 / 32767.5;
    s0 = floor(r);
    if (floor(m) > s0)
        s0 = floor(m);
    if (s0 < 1)
        s0 = 1;
    if (s0 > smax)
        return -1;
    for (s = (uint32_t)s0; s <= smax; s++) {
        int32_t b;
        quant_param t;
        if (!bias_for(lo, hi, s, &b))
            continue;
        t.scale_q24 = s;
        t.bias = (int16_t)b;
        if (quant_c5_ok(t)) {
            *q = t;
            return 0;
        }
        if (++fails > 64) /* the C5 product only grows from here */
            return -1;
    }
    return -1;
}

int quant_choose(double lo, double hi, quant_param *q, double *clo,
                 double *chi)
{
    int clamped = 0;
    double f0, f1;
    int i;
    if (!(lo <= hi)) { /* empty or NaN */
        lo = hi = 0;
    }
    if (lo < -QUANT_LIMIT) {
        lo = -QUANT_LIMIT;
        clamped = 1;
    }
    if (hi > QUANT_LIMIT) {
        hi = QUANT_LIMIT;
        clamped = 1;
    }
    if (lo > QUANT_LIMIT) { /* the whole plane beyond the limit */
        lo = QUANT_LIMIT;
        clamped = 1;
    }
    if (hi < -QUANT_LIMIT) {
        hi = -QUANT_LIMIT;
        clamped = 1;
    }
    if (try_range(lo, hi, q) != 0) {
        /* Shrink [lo, hi] towards 0 by a factor f: f = 0 always fits. */
        clamped = 1;
        f0 = 0;
        f1 = 1;
        for (i = 0; i < 40; i++) {
            double f = (f0 + f1) / 2;
            quant_param t;
            if (try_range(lo * f, hi * f, &t) == 0)
                f0 = f;
            else
                f1 = f;
        }
        lo *= f0;
        hi *= f0;
        if (try_range(lo, hi, q) != 0) { /* cannot happen; stay safe */
            q->scale_q24 = 1;
            q->bias = 0;
            lo = hi = 0;
        }
    }
    if (clo)
        *clo = lo;
    if (chi)
        *chi = hi;
    return clamped;
}
