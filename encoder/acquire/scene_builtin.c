/*
 * scene_builtin.c - see scene_builtin.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "scene_builtin.h"
#include "vec3.h"
#include "acquire_rig.h"
#include "atomic_file.h"
#include "diag.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "acquire_rig.h"
#include "quantize.h"

#define PI 3.14159265358979323846

/* ---- The object ---- */

/* Relief: h(n) = A * sum_i w_i sin(k_i . n + phase_i), sum w_i = 1. The
 * wave vectors' lengths (9 .. 23 over the unit sphere) give bumps 0.16 to
 * 0.42 world units long on the radius-0.6 sphere. */
static const struct wave {
    double k[3], w, phase;
} waves[4] = {
    {{3.30, 8.80, 5.72}, 0.35, 0.3},   /* |k| ~ 11 */
    {{-9.10, 2.60, 8.84}, 0.30, 1.7},  /* |k| ~ 13 */
    {{4.95, -4.05, 6.30}, 0.20, 2.9},  /* |k| ~ 9 */
    {{2.30, 21.85, -6.90}, 0.15, 0.8}, /* |k| ~ 23 */
};

double scene_height(const double n[3], double grad[3])
{
    double h = 0;
    int i;
    if (grad)
        grad[0] = grad[1] = grad[2] = 0;
    for (i = 0; i < 4; i++) {
        const struct wave *w = &waves[i];
        double a = dot3(w->k, n) + w->phase;
        h += w->w * sin(a);
        if (grad) {
            double c = w->w * cos(a) * SCENE_RELIEF;
            grad[0] += c * w->k[0];
            grad[1] += c * w->k[1];
            grad[2] += c * w->k[2];
        }
    }
    return SCENE_RELIEF * h;
}

double scene_bound_radius(void) { return SCENE_RADIUS + SCENE_RELIEF; }

/* Signed "outside" function: > 0 outside the object. */
static double outside(const double o[3], const double d[3], double t)
{
    double p[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
    double r = sqrt(dot3(p, p)), n[3];
    if (r == 0)
        return -1;
    n[0] = p[0] / r;
    n[1] = p[1] / r;
    n[2] = p[2] / r;
    return r - SCENE_RADIUS - scene_height(n, NULL);
}

/* Two colours mixed by a smooth pattern, darker in the valleys. */
static void albedo_at(const double n[3], double h, double a[3])
{
    static const double c0[3] = {0.80, 0.42, 0.25}; /* terracotta */
    static const double c1[3] = {0.25, 0.45, 0.65}; /* slate blue */
    static const double a1[3] = {0.6, 0.5, -0.62}, a2[3] = {-0.3, 0.9, 0.3};
    double x = sin(4.0 * dot3(a1, n) + 0.5) + 0.6 * sin(6.0 * dot3(a2, n) + 1.1);
    double m = (x + 0.25) / 0.5, s, shade;
    int i;
    m = m < 0 ? 0 : (m > 1 ? 1 : m);
    s = m * m * (3 - 2 * m);
    shade = 0.8 + 0.2 * (h / SCENE_RELIEF * 0.5 + 0.5);
    for (i = 0; i < 3; i++)
        a[i] = ((1 - s) * c0[i] + s * c1[i]) * shade;
}

/* Horizon along 8 azimuths of the tangent plane at the hit: the largest
 * sine of elevation, seen from p over the plane through p normal to n0, of
 * the displaced surface at arc lengths 0.005 .. 0.14 along great circles. */
#define HORIZON_STEPS 10
_Static_assert(SCENE_HORIZON_DIRS == 8, "the azimuth table has 8 entries");
_Static_assert(SCENE_RADIUS == 0.6, "the arc table is for radius 0.6");

static void horizon_at(scene_hit *h)
{
    /* cos/sin of the azimuths and of the arc angles 0.005*1.45^k / R */
    static const double az[8][2] = {
        {1, 0}, {0.70710678118654752, 0.70710678118654752}, {0, 1},
        {-0.70710678118654752, 0.70710678118654752}, {-1, 0},
        {-0.70710678118654752, -0.70710678118654752}, {0, -1},
        {0.70710678118654752, -0.70710678118654752}};
    /* cos, sin of (0.005 * 1.45^k) / SCENE_RADIUS, k = 0..9 */
    static const double arc[HORIZON_STEPS][2] = {
        {0.99996527797871615, 0.0083332368830509474},
        {0.99992699741602464, 0.012083039293716815},
        {0.99984651412613235, 0.017519936924022327},
        {0.99967730505160191, 0.025402475563742626},
        {0.99932157410241784, 0.036829221190050963},
        {0.99857378738051206, 0.053389054651116812},
        {0.99700217394532031, 0.077373542947866136},
        {0.99370054400964969, 0.11206796524844294},
        {0.98677073697956075, 0.16212190672705071},
        {0.97225320171395302, 0.23393099785399835}};
    int j, k, i;
    for (j = 0; j < SCENE_HORIZON_DIRS; j++) {
        double t[3], best = -1;
        for (i = 0; i < 3; i++)
            t[i] = az[j][0] * h->e1[i] + az[j][1] * h->e2[i];
        for (k = 0; k < HORIZON_STEPS; k++) {
            double m[3], w[3], r, e;
            for (i = 0; i < 3; i++)
                m[i] = arc[k][0] * h->n0[i] + arc[k][1] * t[i];
            r = SCENE_RADIUS + scene_height(m, NULL);
            for (i = 0; i < 3; i++)
                w[i] = r * m[i] - h->p[i];
            e = dot3(w, h->n0) / sqrt(dot3(w, w));
            if (e > best)
                best = e;
        }
        h->horizon[j] = best;
    }
}

int scene_intersect(const double o[3], const double d[3], scene_hit *h)
{
    const double rb = scene_bound_radius() * 1.000001;
    const double ri = SCENE_RADIUS - SCENE_RELIEF - 1e-6;
    const double step = SCENE_RELIEF / 4;
    double b = dot3(o, d), oo = dot3(o, o), disc, t0, t1, tp, fp, t, f;
    double lo, hi, g[3], r, gn;
    int inner = 0, i, found = 0;
    disc = b * b - (oo - rb * rb);
    if (disc <= 0)
        return 0;
    t0 = -b - sqrt(disc);
    t1 = -b + sqrt(disc);
    if (t1 <= 0)
        return 0;
    if (t0 < 0)
        t0 = 0;
    disc = b * b - (oo - ri * ri);
    if (disc > 0 && -b - sqrt(disc) > t0) {
        t1 = -b - sqrt(disc); /* the inner sphere is solid object */
        inner = 1;
    }
    tp = t0;
    fp = outside(o, d, tp);
    for (t = t0 + step;; t += step) {
        if (t > t1)
            t = t1;
        f = outside(o, d, t);
        if (f < 0 || (fp >= 0 && f <= 0 && inner && t == t1)) {
            found = 1;
            break;
        }
        tp = t;
        fp = f;
        if (t == t1)
            break;
    }
    if (!found)
        return 0;
    /* Illinois (regula falsi keeping a bracket) on [tp, t]. */
    {
        double flo = fp, fhi = f;
        int side = 0;
        lo = tp;
        hi = t;
        for (i = 0; i < 60 && hi - lo > 1e-11; i++) {
            double tm = hi - fhi * (hi - lo) / (fhi - flo), fm;
            if (!(tm > lo && tm < hi))
                tm = 0.5 * (lo + hi);
            fm = outside(o, d, tm);
            if (fm == 0) {
                lo = hi = tm;
                break;
            }
            if (fm > 0) {
                lo = tm;
                flo = fm;
                if (side == -1)
                    fhi *= 0.5;
                side = -1;
            } else {
                hi = tm;
                fhi = fm;
                if (side == 1)
                    flo *= 0.5;
                side = 1;
            }
            if (fabs(fm) < 1e-13)
                break;
        }
        t = fabs(flo) < fabs(fhi) ? lo : hi;
    }
    h->t = t;
    for (i = 0; i < 3; i++)
        h->p[i] = o[i] + h->t * d[i];
    r = sqrt(dot3(h->p, h->p));
    for (i = 0; i < 3; i++)
        h->n0[i] = h->p[i] / r;
    /* grad F = n0 - (g - (g.n0) n0) / r for F(p) = |p| - R - h(p/|p|) */
    {
        double hv = scene_height(h->n0, g);
        gn = dot3(g, h->n0);
        for (i = 0; i < 3; i++)
            h->n[i] = h->n0[i] - (g[i] - gn * h->n0[i]) / r;
        normalize3(h->n);
        albedo_at(h->n0, hv, h->albedo);
    }
    {
        double a[3] = {0, 0, 1};
        if (fabs(h->n0[2]) > 0.9) {
            a[0] = 1;
            a[2] = 0;
        }
        cross3(a, h->n0, h->e1);
        normalize3(h->e1);
        cross3(h->n0, h->e1, h->e2);
    }
    horizon_at(h);
    return 1;
}

#define PENUMBRA 0.04 /* half width, in sine of elevation */

double scene_visibility(const scene_hit *h, const double l[3])
{
    double se, lt[3], x, y, hor, vis;
    int i, j0;
    /* Self-shadowing by the relief's horizon. */
    se = dot3(h->n0, l);
    for (i = 0; i < 3; i++)
        lt[i] = l[i] - se * h->n0[i];
    x = dot3(lt, h->e1);
    y = dot3(lt, h->e2);
    if (x * x + y * y > 1e-12) {
        double az = atan2(y, x), f;
        if (az < 0)
            az += 2 * PI;
        f = az / (2 * PI / SCENE_HORIZON_DIRS);
        j0 = (int)floor(f);
        f -= j0;
        j0 %= SCENE_HORIZON_DIRS;
        hor = (1 - f) * h->horizon[j0] +
              f * h->horizon[(j0 + 1) % SCENE_HORIZON_DIRS];
    } else {
        hor = -1;
    }
    vis = (se - (hor - PENUMBRA)) / (2 * PENUMBRA);
    vis = vis < 0 ? 0 : (vis > 1 ? 1 : vis);
    return vis * vis * (3 - 2 * vis);
}

void scene_shade(const scene_hit *h, const double l[3], const double v[3],
                 double rgb[3])
{
    double ndl = dot3(h->n, l), vis, hv[3], ndh, spec;
    int i;
    rgb[0] = rgb[1] = rgb[2] = 0;
    if (ndl <= 0)
        return;
    vis = scene_visibility(h, l);
    if (vis <= 0)
        return;
    for (i = 0; i < 3; i++)
        hv[i] = l[i] + v[i];
    normalize3(hv);
    ndh = dot3(h->n, hv);
    spec = ndh > 0 ? SCENE_KS * pow(ndh, SCENE_SHININESS) * ndl : 0;
    for (i = 0; i < 3; i++)
        rgb[i] = vis * (SCENE_KD * h->albedo[i] * ndl + spec);
}
