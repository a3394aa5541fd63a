/*
 * vec3.h - the few 3-vector helpers (double) the encoder's geometry code
 * shares. Header-only and static inline: they are one line of arithmetic
 * each, and the files that use them must compute exactly the same values
 * (the containers are deterministic to the byte).
 */
#ifndef PTLF_VEC3_H
#define PTLF_VEC3_H

#include <math.h>

static inline double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* o = a x b (o may be a or b) */
static inline void cross3(const double a[3], const double b[3], double o[3])
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2],
           z = a[0] * b[1] - a[1] * b[0];
    o[0] = x;
    o[1] = y;
    o[2] = z;
}

/* v / |v|; a zero vector stays zero */
static inline void normalize3(double v[3])
{
    double n = sqrt(dot3(v, v));
    if (n > 0) {
        v[0] /= n;
        v[1] /= n;
        v[2] /= n;
    }
}

#endif
