/*
 * material_procedural.c - the built-in meso-structure texture: a tileable
 * brick relief captured as a 2D PTM the way a PTM dome would capture a real
 * sample (paper §3.2), so `ptlf encode` needs no texture file.
 *
 * The sample (one tile, 1 x 1 units, periodic): four courses of bricks 0.5
 * x 0.25 in running bond, mortar joints 0.03 wide, a bevel 0.035 wide to
 * the brick face at height 0.025, each brick tilted and raised a little
 * and coloured by a hash of its place. (An earlier version added a faint
 * high-frequency roughness: it made the light field's planes a third
 * larger for detail no camera resolves.) Normals come from central
 * differences of the height field.
 *
 * The capture: 49 directional lights on the upper hemisphere (rings at
 * elevations 15, 30, 45, 60, 75 degrees with 12, 12, 10, 8, 6 lights, and
 * the zenith), camera straight above (v = (0, 0, 1)). Per texel the
 * luminance under light l is vis(l) (n.l)+ (m + 0.2 (n.h)+^24), with m the
 * albedo's largest channel (the chromaticity is the albedo over m, so
 * colour = L * chroma, spec §9.4) and vis the self-shadowing of the height
 * field: the horizon towards the light's azimuth, found by marching the
 * (bilinearly interpolated) height field up to 0.12 units, softened over
 * 0.08 radians of elevation.
 * The 49 luminances are fitted with ptm_fit (SVD pseudo-inverse, once for
 * all texels) and quantised to 8 bits per plane (quantize.h), so the
 * texture is exactly what an 8-bit LRGB PTM file would hold.
 */
#include "material.h"
#include "diag.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ptm_fit.h"

#define PI 3.14159265358979323846

#define COURSES 4
#define BRICKS 2 /* per course */
#define JOINT 0.03
#define BEVEL 0.035
#define RELIEF 0.025

static uint32_t hash2(uint32_t a, uint32_t b)
{
    uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u;
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    h *= 0x297A2D39u;
    h ^= h >> 15;
    return h;
}

static double unit_hash(uint32_t a, uint32_t b, uint32_t salt)
{
    return (hash2(a * 31u + salt, b) & 0xFFFFFF) / 16777216.0;
}

/* Height and albedo at (x, y) in tile units (any real; periodic). */
static double relief(double x, double y, double albedo[3])
{
    double fy = y * COURSES, fx, xx, yy, d, h, tx, ty, lift, s;
    long row, col;
    uint32_t r, c;
    x -= floor(x);
    y -= floor(y);
    fy = y * COURSES;
    row = (long)floor(fy);
    yy = fy - row;
    fx = x * BRICKS + (row & 1 ? 0.5 : 0);
    col = (long)floor(fx);
    xx = fx - col;
    r = (uint32_t)(row % COURSES);
    c = (uint32_t)(col % BRICKS);
    d = fmin(fmin(xx, 1 - xx) / BRICKS, fmin(yy, 1 - yy) / COURSES);
    tx = (unit_hash(r, c, 1) - 0.5) * 0.03;
    ty = (unit_hash(r, c, 2) - 0.5) * 0.03;
    lift = (unit_hash(r, c, 3) - 0.5) * 0.008;
    if (d < JOINT / 2) {
        h = 0;
        s = 0;
    } else {
        double t = fmin(1, (d - JOINT / 2) / BEVEL);
        s = t * t * (3 - 2 * t);
        h = s * (RELIEF + lift + tx * (xx - 0.5) / BRICKS +
                 ty * (yy - 0.5) / COURSES);
    }
    if (albedo) {
        static const double mortar[3] = {0.62, 0.60, 0.56};
        double v = unit_hash(r, c, 4), base[3];
        base[0] = 0.66 + 0.16 * v;
        base[1] = 0.30 + 0.10 * unit_hash(r, c, 5);
        base[2] = 0.20 + 0.06 * v;
        for (int k = 0; k < 3; k++)
            albedo[k] = s * base[k] + (1 - s) * mortar[k];
    }
    return h;
}

/* Bilinear, periodic lookup of the tabulated height field (rows top
 * first) at (u, v). */
static double height_at(const double *hf, uint32_t n, double u, double v)
{
    double fx = u * n - 0.5, fy = (1 - v) * n - 0.5, ax, ay;
    long x0 = (long)floor(fx), y0 = (long)floor(fy);
    uint32_t xa, xb, ya, yb;
    ax = fx - x0;
    ay = fy - y0;
    xa = (uint32_t)(((x0 % (long)n) + (long)n) % (long)n);
    ya = (uint32_t)(((y0 % (long)n) + (long)n) % (long)n);
    xb = (xa + 1) % n;
    yb = (ya + 1) % n;
    return (1 - ay) * ((1 - ax) * hf[(size_t)ya * n + xa] + ax * hf[(size_t)ya * n + xb]) +
           ay * ((1 - ax) * hf[(size_t)yb * n + xa] + ax * hf[(size_t)yb * n + xb]);
}

uint32_t material_dome(double (*l)[3])
{
    static const int count[5] = {12, 12, 10, 8, 6};
    uint32_t n = 0;
    int r, i;
    for (r = 0; r < 5; r++) {
        double el = (15.0 + 15.0 * r) * PI / 180;
        for (i = 0; i < count[r]; i++) {
            double az = 2 * PI * (i + 0.5 * (r & 1)) / count[r];
            l[n][0] = cos(el) * cos(az);
            l[n][1] = cos(el) * sin(az);
            l[n][2] = sin(el);
            n++;
        }
    }
    l[n][0] = 0;
    l[n][1] = 0;
    l[n][2] = 1;
    return n + 1;
}

int material_procedural(uint32_t size, material *m, char *err, size_t cap)
{
    double dir[64][3], hmax = -INFINITY, *hf = NULL, *lum = NULL, *coef = NULL;
    float *alb = NULL;
    uint32_t nl, x, y, i;
    size_t px = (size_t)size * size;
    ptm_fit fit;
    ptm2d p;
    material raw;
    char sub[512];
    int rc = -1;
    memset(m, 0, sizeof *m);
    if (size < 16 || size > 2048) {
        msg(err, cap, "built-in texture size %u: must be 16 .. 2048", size);
        return -1;
    }
    nl = material_dome(dir);
    if (ptm_fit_init(&fit, (const double(*)[3])dir, nl, NULL, sub, sizeof sub)) {
        msg(err, cap, "built-in texture: %s", sub);
        return -1;
    }
    hf = malloc(px * sizeof *hf);
    alb = malloc(3 * px * sizeof *alb);
    lum = malloc(nl * sizeof *lum);
    coef = malloc(6 * px * sizeof *coef);
    memset(&raw, 0, sizeof raw);
    if (!hf || !alb || !lum || !coef) {
        msg(err, cap, "out of memory");
        goto out;
    }
    /* Height field at texel centres (texel (x, y), rows top first: image
     * row y is v = 1 - (y + 0.5) / size). */
    for (y = 0; y < size; y++)
        for (x = 0; x < size; x++) {
            double a[3], u = (x + 0.5) / size, v = 1 - (y + 0.5) / size;
            size_t q = (size_t)y * size + x;
            hf[q] = relief(u, v, a);
            for (i = 0; i < 3; i++)
                alb[i * px + q] = (float)a[i];
        }
    for (i = 0; i < px; i++)
        hmax = fmax(hmax, hf[i]);
    raw.width = raw.height = size;
    raw.coef = malloc(6 * px * sizeof *raw.coef);
    raw.chroma = malloc(3 * px * sizeof *raw.chroma);
    if (!raw.coef || !raw.chroma) {
        msg(err, cap, "out of memory");
        goto out;
    }
    for (y = 0; y < size; y++)
        for (x = 0; x < size; x++) {
            size_t q = (size_t)y * size + x;
            /* height in texel steps of 1/size units; v grows upwards */
            double hx = (hf[y * size + (x + 1) % size] -
                         hf[y * size + (x + size - 1) % size]) * size / 2;
            double hy = (hf[((y + size - 1) % size) * size + x] -
                         hf[((y + 1) % size) * size + x]) * size / 2;
            double n[3] = {-hx, -hy, 1}, len, mx, c6[6];
            double u0 = (x + 0.5) / size, v0 = 1 - (y + 0.5) / size;
            uint32_t l;
            len = sqrt(n[0] * n[0] + n[1] * n[1] + 1);
            n[0] /= len;
            n[1] /= len;
            n[2] /= len;
            mx = fmax(alb[q], fmax(alb[px + q], alb[2 * px + q]));
            for (i = 0; i < 3; i++)
                raw.chroma[i * px + q] = (float)(alb[i * px + q] / mx);
            for (l = 0; l < nl; l++) {
                const double *d = dir[l];
                double nl_ = n[0] * d[0] + n[1] * d[1] + n[2] * d[2], h[3],
                       hl, nh, horizon = -1, el, vis, s;
                if (nl_ <= 0) {
                    lum[l] = 0;
                    continue;
                }
                /* horizon towards the light azimuth */
                {
                    double az = sqrt(d[0] * d[0] + d[1] * d[1]);
                    double ax = az > 0 ? d[0] / az : 0, ay = az > 0 ? d[1] / az : 0;
                    for (s = 1.0 / size; s <= 0.12 && az > 0; s += 1.0 / size) {
                        double hq = height_at(hf, size, u0 + ax * s, v0 + ay * s);
                        double t = (hq - hf[q]) / s;
                        if (t > horizon)
                            horizon = t;
                        if ((hmax - hf[q]) / s <= horizon)
                            break; /* nothing farther can rise higher */
                    }
                }
                el = asin(fmin(1, d[2]));
                vis = horizon < -0.5 ? 1
                                     : (el - atan(horizon)) / 0.08 + 0.5;
                vis = fmin(1, fmax(0, vis));
                h[0] = d[0];
                h[1] = d[1];
                h[2] = d[2] + 1;
                hl = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
                nh = fmax(0, (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) / hl);
                lum[l] = vis * nl_ * (mx + 0.2 * pow(nh, 24));
            }
            ptm_fit_apply(&fit, lum, c6);
            for (i = 0; i < 6; i++)
                raw.coef[i * px + q] = (float)c6[i];
        }
    /* Quantise to 8 bits like a PTM file. */
    if (material_to_ptm2d(&raw, &p, err, cap) != 0)
        goto out;
    if (material_from_ptm2d(&p, m, err, cap) != 0) {
        ptm2d_free(&p);
        goto out;
    }
    ptm2d_free(&p);
    snprintf(m->source, sizeof m->source,
             "built-in brick relief %ux%u (49-light dome, Lambert + "
             "Blinn-Phong 0.2/24, height-field self-shadowing, 8-bit PTM)",
             size, size);
    rc = 0;
out:
    ptm_fit_free(&fit);
    material_free(&raw);
    free(hf);
    free(alb);
    free(lum);
    free(coef);
    return rc;
}
