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

#define KD 0.85
#define KS 0.25
#define SHININESS 32.0
#define PENUMBRA 0.04 /* half width, in sine of elevation */

void scene_shade(const scene_hit *h, const double l[3], const double v[3],
                 double rgb[3])
{
    double ndl = dot3(h->n, l), se, lt[3], x, y, hor, vis, hv[3], ndh, spec;
    int i, j0;
    rgb[0] = rgb[1] = rgb[2] = 0;
    if (ndl <= 0)
        return;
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
    vis = vis * vis * (3 - 2 * vis);
    if (vis <= 0)
        return;
    for (i = 0; i < 3; i++)
        hv[i] = l[i] + v[i];
    normalize3(hv);
    ndh = dot3(h->n, hv);
    spec = ndh > 0 ? KS * pow(ndh, SHININESS) * ndl : 0;
    for (i = 0; i < 3; i++)
        rgb[i] = vis * (KD * h->albedo[i] * ndl + spec);
}

/* ---- The rig ---- */

void synth_config_default(synth_config *c)
{
    memset(c, 0, sizeof *c);
    c->cameras = 12;
    c->lights = 42;
    c->size = 64;
    c->zstd_level = 3;
    c->threads = 1;
}

void synth_camera_to_world(const synth_rig *r, uint32_t c, const double in[3],
                           double out[3])
{
    rig_to_world((const double(*)[3])r->frame[c], in, out);
}

void synth_rig_free(synth_rig *r)
{
    icosphere_free(&r->cam_sphere);
    icosphere_free(&r->light_sphere);
    ptm_hemi_free(&r->fit);
    ptm_relit_free(&r->relit);
    free(r->cams);
    free(r->frame);
    free(r->light);
    free(r->lght);
    free(r->ray);
    free(r->ray_ok);
    memset(r, 0, sizeof *r);
}

int synth_rig_init(synth_rig *r, const synth_config *cfg, char *err,
                   size_t cap)
{
    int lc = icosphere_level_for_count(cfg->cameras);
    int ll = icosphere_level_for_count(cfg->lights);
    const double D = SYNTH_CAMERA_RADIUS, rb = scene_bound_radius();
    const double ri = SCENE_RADIUS - SCENE_RELIEF;
    double near, far;
    uint32_t c, i, j, n;
    char sub[300];
    memset(r, 0, sizeof *r);
    if (lc < 0 || lc > 3) {
        msg(err, cap, "--cameras %u: must be 12, 42, 162 or 642", cfg->cameras);
        return -1;
    }
    if (ll < 0 || ll > 2) {
        msg(err, cap, "--lights %u: must be 12, 42 or 162", cfg->lights);
        return -1;
    }
    if (cfg->size < 4 || cfg->size > 4096) {
        msg(err, cap, "--size %u: must be 4 .. 4096", cfg->size);
        return -1;
    }
    r->cfg = *cfg;
    if (icosphere_build(lc, &r->cam_sphere) || icosphere_build(ll, &r->light_sphere)) {
        msg(err, cap, "out of memory");
        goto fail;
    }
    r->camera_count = r->cam_sphere.vertex_count;
    r->light_count = r->light_sphere.vertex_count;
    r->size = cfg->size;
    n = r->size * r->size;
    r->cams = calloc(r->camera_count, sizeof *r->cams);
    r->frame = calloc(r->camera_count, sizeof *r->frame);
    r->light = calloc(r->light_count, sizeof *r->light);
    r->lght = calloc(r->light_count, sizeof *r->lght);
    r->ray = calloc(n, sizeof *r->ray);
    r->ray_ok = calloc(n, 1);
    if (!r->cams || !r->frame || !r->light || !r->lght || !r->ray || !r->ray_ok) {
        msg(err, cap, "out of memory");
        goto fail;
    }

    /* Extent: the bounding sphere's silhouette, at angle asin(rb/D) off
     * the axis, maps to parabolic radius tan(angle/2) (spec §8.2). */
    r->extent = rig_extent(rb, D, SYNTH_FILL);
    /* Depth bracket: nearest point of the bounding sphere; farthest point
     * any ray can reach before the solid inner sphere or after grazing the
     * relief shell (sqrt(D^2-ri^2) + sqrt(rb^2-ri^2)). */
    near = floor((D - rb) * 65536) / 65536;
    far = ceil((sqrt(D * D - ri * ri) + sqrt(rb * rb - ri * ri)) * 65536) / 65536;
    r->near = near;
    r->far = far;

    /* Records, and the frames rendered from: what the file says. */
    for (c = 0; c < r->camera_count; c++)
        rig_camera_record(&r->cams[c], r->cam_sphere.v[c], D, r->extent,
                          r->size, near, far, r->frame[c]);

    /* Lights: icosphere vertices taken as camera-frame directions, q14. */
    {
        double (*dir)[3] = r->light;
        if (rig_lights_q14((const double(*)[3])r->light_sphere.v,
                           r->light_count, r->lght, dir) != 0) {
            msg(err, cap, "a zero light direction"); /* not on an icosphere */
            goto fail;
        }
        if (ptm_hemi_init(&r->fit, (const double(*)[3])dir, r->light_count,
                          PTM_FIT_SEAM_MARGIN, sub, sizeof sub) != 0) {
            msg(err, cap, "%u lights: %s", r->light_count, sub);
            goto fail;
        }
        for (i = 0; i < r->light_count; i++)
            r->lght[i].use = r->fit.use[i];
    }
    /* A wide blend band: fitted for the blend (ptm_fit_relit.h), the two
     * PTMs and the blend weight linear in lz make a richer model of the
     * band than one hemisphere's polynomial; on the 42 lights, whose band
     * then holds the rings at lz = 0 and +-0.31, novel lights gain 0.55
     * dB over tau 0.15 at the acquisition cameras (0.3 .. 0.45: within
     * 0.2 dB of that; 0.6 and more lose). */
    r->tau_q14 = (uint16_t)lround(SYNTH_TAU * 16384);
    r->tau = r->tau_q14 / 16384.0;
    if (ptm_relit_init(&r->relit, (const double(*)[3])r->light, r->light_count,
                       r->tau, PTM_FIT_SEAM_MARGIN, PTM_RELIT_SEAM_WEIGHT, sub,
                       sizeof sub) != 0) {
        msg(err, cap, "%u lights: %s", r->light_count, sub);
        goto fail;
    }
    for (i = 0; i < r->light_count; i++)
        r->lght[i].use = r->relit.use[i];

    /* View rays, the same for every camera (spec §8.2). */
    for (j = 0; j < r->size; j++)
        for (i = 0; i < r->size; i++) {
            size_t q = (size_t)j * r->size + i;
            r->ray_ok[q] = (uint8_t)rig_parabolic_ray(r->extent, r->size, r->size,
                                                      i, j, r->ray[q]);
        }
    return 0;
fail:
    synth_rig_free(r);
    return -1;
}

/* Trace pixel q of camera c: 1 and the hit, or 0. d gets the world ray. */
static int trace(const synth_rig *r, uint32_t c, size_t q, scene_hit *h,
                 double d[3])
{
    if (!r->ray_ok[q])
        return 0;
    synth_camera_to_world(r, c, r->ray[q], d);
    normalize3(d);
    return scene_intersect(r->frame[c][0], d, h);
}

int synth_render_lights(const synth_rig *r, uint32_t c, uint32_t i,
                        uint32_t j, const double (*l)[3], uint32_t n,
                        double (*rgb)[3])
{
    scene_hit h;
    double d[3], v[3], lw[3];
    uint32_t k;
    for (k = 0; k < n; k++)
        rgb[k][0] = rgb[k][1] = rgb[k][2] = 0;
    if (!trace(r, c, (size_t)j * r->size + i, &h, d))
        return 0;
    v[0] = -d[0];
    v[1] = -d[1];
    v[2] = -d[2];
    for (k = 0; k < n; k++) {
        synth_camera_to_world(r, c, l[k], lw);
        normalize3(lw);
        scene_shade(&h, lw, v, rgb[k]);
    }
    return 1;
}

int synth_render_pixel(const synth_rig *r, uint32_t c, uint32_t i, uint32_t j,
                       const double l[3], double rgb[3])
{
    return synth_render_lights(r, c, i, j, (const double(*)[3])l, 1,
                               (double(*)[3])rgb);
}

void synth_render_image(const synth_rig *r, uint32_t c, const double l[3],
                        uint8_t *rgb, uint8_t *mask)
{
    uint32_t i, j;
    for (j = 0; j < r->size; j++)
        for (i = 0; i < r->size; i++) {
            double px[3];
            size_t q = (size_t)j * r->size + i;
            int k, fg = synth_render_pixel(r, c, i, j, l, px);
            if (mask)
                mask[q] = (uint8_t)fg;
            for (k = 0; k < 3; k++) {
                double v = floor(px[k] * 255 + 0.5);
                rgb[3 * q + k] = (uint8_t)(v < 0 ? 0 : (v > 255 ? 255 : v));
            }
        }
}

/* ---- The pipeline ---- */


typedef struct cam_job {
    const synth_rig *r;
    uint32_t cam;
    int pass; /* 1: ranges, 2: planes and errors */
    uint32_t nthreads;
    /* per row */
    quant_range (*range)[12];
    double *err_fit, *err_q, *maxc;
    uint64_t *fg;
    /* pass 2 */
    uint8_t *lumf, *lumb, *chroma;
    uint16_t *depth;
    quant_param qp[12];
    int oom;
} cam_job;

typedef struct worker {
    cam_job *job;
    uint32_t tid;
} worker;

double synth_model_lum(const synth_rig *r, double lx, double ly, double lz,
                       const double cf[6], const double cb[6])
{
    double m[6], f = 0, b = 0, a;
    int k;
    ptm_monomials(lx, ly, m);
    for (k = 0; k < 6; k++) {
        f += cf[k] * m[k];
        b += cb[k] * m[k];
    }
    if (lz >= r->tau)
        a = 0;
    else if (lz <= -r->tau)
        a = 1;
    else
        a = (r->tau - lz) / (2 * r->tau);
    f = (1 - a) * f + a * b;
    return f > 0 ? f : 0;
}

/* The luminance that reproduces rgb best as L * chroma bytes (least
 * squares over the three channels): 255 (chroma . rgb) / (chroma . chroma). */
static void project_lum(const double (*rgb)[3], uint32_t n,
                        const uint8_t ch[3], double *lum)
{
    double cc = (double)ch[0] * ch[0] + (double)ch[1] * ch[1] +
                (double)ch[2] * ch[2];
    uint32_t l;
    for (l = 0; l < n; l++)
        lum[l] = cc > 0 ? 255 * (ch[0] * rgb[l][0] + ch[1] * rgb[l][1] +
                                 ch[2] * rgb[l][2]) / cc
                        : 0;
}

int synth_fit_pixel(const synth_rig *r, uint32_t c, uint32_t i, uint32_t j,
                    double *lum, double front[6], double back[6],
                    uint8_t chroma[3], double *t)
{
    double rgbs[162][3], work[PTM_RELIT_WORK(162)];
    scene_hit h;
    double d[3], v[3], amax;
    uint32_t l;
    int k;
    if (!trace(r, c, (size_t)j * r->size + i, &h, d))
        return 0;
    v[0] = -d[0];
    v[1] = -d[1];
    v[2] = -d[2];
    /* Colour = L * chroma bytes / 255 (spec §9.4; chroma at a peak of 255
     * for precision). First the albedo as the chromaticity, and per light
     * the luminance that reproduces the rendered RGB best with it (least
     * squares over the channels: for a diffuse pixel exactly, for a white
     * highlight on a coloured albedo in between); the PTM fit; then the
     * chromaticity that is least-squares optimal for the fitted
     * luminances (their squares weight the lights: a highlight pulls it
     * towards white where the PTM reproduces the highlight), and the
     * luminances and fit once more for the rounded bytes. */
    amax = fmax(h.albedo[0], fmax(h.albedo[1], h.albedo[2]));
    for (k = 0; k < 3; k++)
        chroma[k] = (uint8_t)lround(255 * h.albedo[k] / amax);
    for (l = 0; l < r->light_count; l++) {
        double lw[3];
        synth_camera_to_world(r, c, r->light[l], lw);
        scene_shade(&h, lw, v, rgbs[l]);
    }
    project_lum((const double(*)[3])rgbs, r->light_count, chroma, lum);
    ptm_relit_apply(&r->relit, lum, front, back, work);
    {
        double num[3] = {0, 0, 0}, den = 0, pk;
        for (l = 0; l < r->light_count; l++) {
            const double *d = r->light[l];
            double p = synth_model_lum(r, d[0], d[1], d[2], front, back);
            for (k = 0; k < 3; k++)
                num[k] += p * rgbs[l][k];
            den += p * p;
        }
        pk = fmax(num[0], fmax(num[1], num[2]));
        if (den > 0 && pk > 0) {
            for (k = 0; k < 3; k++)
                chroma[k] = (uint8_t)lround(255 * num[k] / pk);
            project_lum((const double(*)[3])rgbs, r->light_count, chroma, lum);
            ptm_relit_apply(&r->relit, lum, front, back, work);
        }
    }
    if (t)
        *t = h.t;
    return 1;
}

static void *work(void *arg)
{
    worker *wk = arg;
    cam_job *jb = wk->job;
    const synth_rig *r = jb->r;
    uint32_t n = r->light_count, size = r->size, row, i, l;
    size_t plane = (size_t)size * size;
    double *lum = malloc(n * sizeof *lum);
    if (!lum) {
        jb->oom = 1;
        return NULL;
    }
    for (row = wk->tid; row < size; row += jb->nthreads) {
        double ef = 0, eq = 0, mc = 0;
        uint64_t fg = 0;
        int k;
        if (jb->pass == 1)
            for (k = 0; k < 12; k++)
                quant_range_init(&jb->range[row][k]);
        for (i = 0; i < size; i++) {
            size_t q = (size_t)row * size + i;
            double cf[6], cb[6], qf[6], qb[6], t;
            uint8_t ch[3];
            if (!synth_fit_pixel(r, jb->cam, i, row, lum, cf, cb, ch, &t)) {
                if (jb->pass == 2)
                    rig_background_pixel(jb->lumf, jb->lumb, jb->chroma,
                                         jb->depth, plane, q);
                continue;
            }
            fg++;
            for (k = 0; k < 6; k++)
                mc = fmax(mc, fmax(fabs(cf[k]), fabs(cb[k])));
            if (jb->pass == 1) {
                for (k = 0; k < 6; k++) {
                    quant_range_add(&jb->range[row][k], cf[k]);
                    quant_range_add(&jb->range[row][6 + k], cb[k]);
                }
                continue;
            }
            rig_quantise_pixel(cf, cb, jb->qp, jb->lumf, jb->lumb, plane, q,
                               qf, qb);
            for (k = 0; k < 3; k++)
                jb->chroma[k * plane + q] = ch[k];
            jb->depth[q] = rig_depth_code(t, r->near, r->far);
            for (l = 0; l < n; l++) {
                const double *ld = r->light[l];
                double a = synth_model_lum(r, ld[0], ld[1], ld[2], cf, cb) - lum[l];
                double b = synth_model_lum(r, ld[0], ld[1], ld[2], qf, qb) - lum[l];
                ef += a * a;
                eq += b * b;
            }
        }
        jb->err_fit[row] = ef;
        jb->err_q[row] = eq;
        jb->fg[row] = fg;
        jb->maxc[row] = mc;
    }
    free(lum);
    return NULL;
}

static void run_camera(cam_job *jb)
{
    worker wk[64];
    pthread_t th[64];
    int started[64] = {0};
    uint32_t t, nt = jb->nthreads;
    for (t = 0; t < nt; t++) {
        wk[t].job = jb;
        wk[t].tid = t;
    }
    for (t = 1; t < nt; t++)
        started[t] = pthread_create(&th[t], NULL, work, &wk[t]) == 0;
    work(&wk[0]);
    for (t = 1; t < nt; t++) {
        if (started[t])
            pthread_join(th[t], NULL);
        else
            work(&wk[t]); /* could not start a thread: do its rows here */
    }
}

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}


int synth_run(const synth_config *cfg, const char *path, synth_stats *st,
              char *err, size_t cap)
{
    synth_rig r;
    cam_job jb;
    ptlfw_writer *w = NULL;
    ptlfw_desc desc;
    ptlfw_options opt;
    ptlfw_meta meta[4];
    char acq[1024], dir[4096];
    double t0 = now_seconds(), sum_f = 0, sum_q = 0;
    uint32_t c, row, k, size;
    size_t plane;
    int rc = -1;
    memset(st, 0, sizeof *st);
    memset(&jb, 0, sizeof jb);
    if (cfg->threads < 1 || cfg->threads > 64) {
        msg(err, cap, "--threads %d: must be 1 .. 64", cfg->threads);
        return -1;
    }
    if (cfg->zstd_level < 0 || cfg->zstd_level > 22) {
        msg(err, cap, "--zstd %d: must be 0 (raw) .. 22", cfg->zstd_level);
        return -1;
    }
    if (synth_rig_init(&r, cfg, err, cap) != 0)
        return -1;
    if (atomic_file_check_dir(path, dir, sizeof dir, err, cap) != 0)
        goto out;
    size = r.size;
    plane = (size_t)size * size;
    jb.r = &r;
    jb.nthreads = (uint32_t)cfg->threads;
    if (jb.nthreads > size)
        jb.nthreads = size;
    jb.range = malloc(size * sizeof *jb.range);
    jb.err_fit = calloc(size, sizeof *jb.err_fit);
    jb.err_q = calloc(size, sizeof *jb.err_q);
    jb.maxc = calloc(size, sizeof *jb.maxc);
    jb.fg = calloc(size, sizeof *jb.fg);
    jb.lumf = malloc(6 * plane);
    jb.lumb = malloc(6 * plane);
    jb.chroma = malloc(3 * plane);
    jb.depth = malloc(plane * sizeof *jb.depth);
    if (!jb.range || !jb.err_fit || !jb.err_q || !jb.maxc || !jb.fg ||
        !jb.lumf || !jb.lumb || !jb.chroma || !jb.depth) {
        msg(err, cap, "out of memory");
        goto out;
    }

    /* Pass 1: each plane's coefficient range, hence scale and bias. */
    for (c = 0; c < r.camera_count; c++) {
        quant_range all[12];
        jb.cam = c;
        jb.pass = 1;
        run_camera(&jb);
        if (jb.oom) {
            msg(err, cap, "out of memory");
            goto out;
        }
        for (k = 0; k < 12; k++)
            quant_range_init(&all[k]);
        for (row = 0; row < size; row++) {
            for (k = 0; k < 12; k++)
                quant_range_merge(&all[k], &jb.range[row][k]);
            if (jb.maxc[row] > st->max_coef)
                st->max_coef = jb.maxc[row];
        }
        for (k = 0; k < 12; k++) {
            quant_param q;
            st->clamped_planes +=
                (uint32_t)quant_choose(all[k].lo, all[k].hi, &q, NULL, NULL);
            r.cams[c].scale_q24[k / 6][k % 6] = q.scale_q24;
            r.cams[c].bias[k / 6][k % 6] = q.bias;
        }
        if (cfg->progress)
            cfg->progress(cfg->user, 1, c + 1, r.camera_count);
    }

    /* The writer: global chunks now, cameras as they come. */
    snprintf(acq, sizeof acq,
             "ptlf synth: %u cameras (icosphere level %d) at radius %.1f "
             "looking at the origin; %u directional lights per camera "
             "(icosphere level %d, camera frame); %ux%u parabolic images, "
             "extent %.5f; depth bracket %.5f..%.5f; analytic relief sphere "
             "r=%.2f relief %.3f, Lambert kd %.2f + Blinn-Phong ks %.2f "
             "n %.0f, horizon self-shadowing; front/back PTMs by one "
             "censored least-squares fit of the blended, clamped model "
             "(seam margin %.2f at weight %.2f, ridge %g), tau %.3f",
             r.camera_count, r.cam_sphere.level, SYNTH_CAMERA_RADIUS,
             r.light_count, r.light_sphere.level, size, size, r.extent,
             r.near, r.far, SCENE_RADIUS, SCENE_RELIEF, KD, KS, SHININESS,
             PTM_FIT_SEAM_MARGIN, PTM_RELIT_SEAM_WEIGHT, r.relit.ridge, r.tau);
    meta[0].key = "producer";
    meta[0].value = (const uint8_t *)"ptlf synth";
    meta[1].key = "object";
    meta[1].value = (const uint8_t *)"builtin-relief-sphere";
    meta[2].key = "units";
    meta[2].value = (const uint8_t *)"unit";
    meta[3].key = "acquisition";
    meta[3].value = (const uint8_t *)acq;
    for (k = 0; k < 4; k++)
        meta[k].value_len = strlen((const char *)meta[k].value);
    memset(&desc, 0, sizeof desc);
    desc.profile = PTLF_PROFILE_LIGHT_FIELD;
    desc.flags = PTLF_FLAG_HAS_BACK | PTLF_FLAG_HAS_DEPTH;
    desc.camera_count = r.camera_count;
    desc.cameras = r.cams;
    desc.tau_q14 = r.tau_q14;
    desc.light_count = r.light_count;
    desc.lights = r.lght;
    desc.triangle_count = r.cam_sphere.triangle_count;
    desc.triangles = (const uint16_t(*)[3])r.cam_sphere.tri;
    desc.meta_count = 4;
    desc.meta = meta;
    memset(&opt, 0, sizeof opt);
    opt.zstd_level = cfg->zstd_level;
    opt.filter = PTLFW_FILTER_AUTO;
    w = ptlfw_open(path, &desc, &opt, err, cap);
    if (!w)
        goto out;

    /* Pass 2: fit again, quantise, hand over, measure. */
    for (c = 0; c < r.camera_count; c++) {
        jb.cam = c;
        jb.pass = 2;
        for (k = 0; k < 12; k++) {
            jb.qp[k].scale_q24 = r.cams[c].scale_q24[k / 6][k % 6];
            jb.qp[k].bias = r.cams[c].bias[k / 6][k % 6];
        }
        run_camera(&jb);
        if (jb.oom) {
            msg(err, cap, "out of memory");
            goto out;
        }
        for (row = 0; row < size; row++) {
            sum_f += jb.err_fit[row];
            sum_q += jb.err_q[row];
            st->foreground += jb.fg[row];
        }
        if (ptlfw_add_camera(w, jb.lumf, jb.lumb, jb.chroma, jb.depth, err,
                             cap) != 0)
            goto out;
        if (cfg->progress)
            cfg->progress(cfg->user, 2, c + 1, r.camera_count);
    }
    st->file_size = ptlfw_bytes_written(w);
    rc = ptlfw_finish(w, err, cap);
    w = NULL;
    if (rc != 0)
        goto out;
    st->cameras = r.camera_count;
    st->lights = r.light_count;
    st->size = size;
    st->pixels = (uint64_t)r.camera_count * plane;
    if (st->foreground) {
        double cnt = (double)st->foreground * r.light_count;
        st->rms_fit = sqrt(sum_f / cnt) * 255;
        st->rms_quant = sqrt(sum_q / cnt) * 255;
    }
    st->seconds = now_seconds() - t0;
    rc = 0;
out:
    if (w)
        ptlfw_abort(w);
    free(jb.range);
    free(jb.err_fit);
    free(jb.err_q);
    free(jb.maxc);
    free(jb.fg);
    free(jb.lumf);
    free(jb.lumb);
    free(jb.chroma);
    free(jb.depth);
    synth_rig_free(&r);
    return rc;
}
