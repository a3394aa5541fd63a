/*
 * ref_render.h - a double-precision reference of the runtime's novel-view
 * algorithm (runtime/render.c): same steps, real numbers, so the
 * fixed-point renderer can be measured against it. Header-only, for the
 * tests and benchmarks.
 *
 * It reads the container through the runtime's decoder (planes and
 * records) but does all geometry and shading itself.
 */
#ifndef PTLF_REF_RENDER_H
#define PTLF_REF_RENDER_H

#ifndef BLEND_FLOOR
#define BLEND_FLOOR 1536 /* as runtime/render.c */
#endif
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ptlf.h"
#include "view_setup.h"

typedef struct ref_cam {
    double pos[3], ax[3][3], e, near, span;
    uint32_t w, h;
    ptlf_camera rec;
    ptlf_planes pl;
    uint8_t *buf;
} ref_cam;

typedef struct ref_scene {
    uint32_t n, ntri, has_back;
    double tau, sphere, object;
    ref_cam *cam;
    uint16_t (*tri)[3];
} ref_scene;

static inline int ref_load(ref_scene *s, ptlf_decoder *d)
{
    ptlf_info in;
    uint32_t i;
    double minnear = 1e30;
    ptlf_get_info(d, &in);
    memset(s, 0, sizeof *s);
    s->n = in.camera_count;
    s->ntri = in.triangle_count;
    s->has_back = in.flags & PTLF_FLAG_HAS_BACK;
    s->tau = in.tau_q14 / 16384.0;
    s->cam = calloc(s->n, sizeof *s->cam);
    s->tri = calloc(s->ntri, sizeof *s->tri);
    for (i = 0; i < s->n; i++) {
        ref_cam *c = &s->cam[i];
        size_t need;
        int k, j;
        if (ptlf_get_camera(d, i, &c->rec) != PTLF_OK ||
            ptlf_camera_buffer_size(d, i, &need) != PTLF_OK)
            return -1;
        c->buf = malloc(need);
        if (ptlf_decode_camera(d, i, &c->pl, c->buf, need, 0) != PTLF_OK)
            return -1;
        for (k = 0; k < 3; k++) {
            c->pos[k] = c->rec.position_q16[k] / 65536.0;
            for (j = 0; j < 3; j++)
                c->ax[k][j] = c->rec.axis_q30[k][j] / 1073741824.0;
        }
        c->e = c->rec.extent_q16 / 65536.0;
        c->near = c->rec.depth_near_q16 / 65536.0;
        c->span = (c->rec.depth_far_q16 - c->rec.depth_near_q16) / 65536.0;
        c->w = c->rec.width;
        c->h = c->rec.height;
        s->sphere = fmax(s->sphere, sqrt(c->pos[0] * c->pos[0] +
                                         c->pos[1] * c->pos[1] +
                                         c->pos[2] * c->pos[2]));
        minnear = fmin(minnear, c->near);
    }
    s->object = s->sphere - fmax(0, minnear);
    for (i = 0; i < s->ntri; i++)
        ptlf_get_triangle(d, i, s->tri[i]);
    return 0;
}

static inline void ref_free(ref_scene *s)
{
    uint32_t i;
    for (i = 0; i < s->n; i++)
        free(s->cam[i].buf);
    free(s->cam);
    free(s->tri);
}

static inline double ref_dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline int ref_project(const ref_cam *c, const double x[3], double *px,
                              double *py, double *dist)
{
    double v[3], vc[3], r, u, w;
    int k;
    for (k = 0; k < 3; k++)
        v[k] = x[k] - c->pos[k];
    for (k = 0; k < 3; k++)
        vc[k] = ref_dot(c->ax[k], v);
    r = sqrt(ref_dot(vc, vc));
    if (r < 64 / 65536.0 || (r - vc[2]) * 4 < r)
        return 0;
    u = vc[0] / (r - vc[2]);
    w = vc[1] / (r - vc[2]);
    if (fabs(u) > c->e * M_SQRT2 || fabs(w) > c->e * M_SQRT2)
        return 0;
    *px = u * c->w / (2 * c->e) + c->w / 2.0 - 0.5;
    *py = -w * c->h / (2 * c->e) + c->h / 2.0 - 0.5;
    *dist = r;
    return *px > -0.5 && *py > -0.5 && *px < c->w - 0.5 && *py < c->h - 0.5;
}

static inline uint32_t ref_code(const ref_cam *c, int x, int y)
{
    size_t q = (size_t)y * c->w + (size_t)x;
    return c->pl.depth_le[2 * q] | (uint32_t)c->pl.depth_le[2 * q + 1] << 8;
}

/* Bilinear over the four nearest pixels, background left out. */
static inline int ref_taps(const ref_cam *c, double px, double py, int xs[4],
                           int ys[4], double wt[4])
{
    int x0, y0, k, n = 0;
    double fx, fy;
    px = fmax(px, 0);
    py = fmax(py, 0);
    x0 = (int)floor(px);
    y0 = (int)floor(py);
    fx = px - x0;
    fy = py - y0;
    for (k = 0; k < 4; k++) {
        int dx = k & 1, dy = k >> 1;
        double w = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
        int x = x0 + dx > (int)c->w - 1 ? (int)c->w - 1 : x0 + dx;
        int y = y0 + dy > (int)c->h - 1 ? (int)c->h - 1 : y0 + dy;
        if (w <= 0 || ref_code(c, x, y) == 0xFFFF)
            continue;
        xs[n] = x, ys[n] = y, wt[n] = w;
        n++;
    }
    return n;
}

static inline int ref_depth(const ref_cam *c, double px, double py, double *t)
{
    int xs[4], ys[4], n, k;
    double wt[4], acc = 0, ws = 0;
    n = ref_taps(c, px, py, xs, ys, wt);
    for (k = 0; k < n; k++) {
        acc += wt[k] * ref_code(c, xs[k], ys[k]);
        ws += wt[k];
    }
    if (!n || ws < 9.0 / 16) /* the silhouette: 9/16 of the weight */
        return 0;
    *t = c->near + c->span * (acc / ws) / 65534.0;
    return 1;
}

/* Distance behind the depth surface, or 0 return for no surface. */
static inline int ref_behind(const ref_cam *c, const double x[3], double *f,
                             double *px, double *py)
{
    double d, t;
    if (!ref_project(c, x, px, py, &d) || !ref_depth(c, *px, *py, &t))
        return 0;
    *f = d - t;
    return 1;
}

/* Relight of one pixel in real numbers (spec §9 model, not its rounding). */
static inline void ref_relight_pixel(const ref_scene *s, const ref_cam *c,
                                     const double l[3], size_t q, double o[3])
{
    double m[6] = {l[0] * l[0], l[1] * l[1], l[0] * l[1], l[0], l[1], 1};
    size_t plane = (size_t)c->w * c->h;
    double lf = 0, lb = 0, a = 0, L;
    int k;
    for (k = 0; k < 6; k++) {
        lf += c->rec.scale_q24[0][k] / 16777216.0 *
              (c->pl.lum_front[k * plane + q] - c->rec.bias[0][k]) * m[k];
        if (s->has_back)
            lb += c->rec.scale_q24[1][k] / 16777216.0 *
                  (c->pl.lum_back[k * plane + q] - c->rec.bias[1][k]) * m[k];
    }
    if (s->has_back)
        a = s->tau > 0 ? (l[2] >= s->tau ? 0 : l[2] <= -s->tau ? 1 : (1 - l[2] / s->tau) / 2)
                       : (l[2] >= 0 ? 0 : 1);
    L = fmax(0, (1 - a) * lf + a * lb);
    for (k = 0; k < 3; k++)
        o[k] = fmin(255, L * c->pl.chroma[k * plane + q]);
}

/* The runtime's refinement (render_depth.c ptlf_refine_hit()): t -> g(t) through the
 * main camera's depth, secant steps on g(t) - t after the first. */
static inline int ref_refine(const ref_cam *const cs[3], int mc,
                             const double eye[3], const double d[3], double t0,
                             double lo, double hi, double *t)
{
    const ref_cam *c = cs[mc];
    double tt = t0, tp = 0, hp = 0;
    int it, k;
    for (it = 0; it < 6; it++) {
        double xp[3], px, py, dist, dep, nt = 0, h, next;
        for (k = 0; k < 3; k++)
            xp[k] = eye[k] + tt * d[k];
        if (!ref_project(c, xp, &px, &py, &dist) || !ref_depth(c, px, py, &dep))
            return 0;
        for (k = 0; k < 3; k++)
            nt += (c->pos[k] + (xp[k] - c->pos[k]) * dep / dist - eye[k]) * d[k];
        h = nt - tt;
        if (nt < lo || nt > hi)
            return 0;
        if (fabs(h) < fmax(16 / 65536.0, c->near * c->e / (2.0 * c->w))) {
            *t = nt;
            return 1;
        }
        next = nt;
        if (it > 0 && h != hp) {
            double sc = tt - h * (tt - tp) / (h - hp);
            if (sc > lo && sc < hi)
                next = sc;
        }
        tp = tt;
        hp = h;
        tt = next;
    }
    return 0;
}

/* The runtime's free-space test (render_depth.c ptlf_ray_is_free()). */
static inline int ref_is_free(const ref_cam *const cs[3], int mc,
                              const double bw[3], double tol,
                              const double eye[3], const double d[3], double t)
{
    double xp[3], fo, px, py;
    int k, m;
    for (k = 0; k < 3; k++)
        xp[k] = eye[k] + t * d[k];
    if (!ref_behind(cs[mc], xp, &fo, &px, &py) || fo < 0)
        return 1;
    for (m = 0; m < 3; m++) {
        double dist, dep;
        if (m == mc || !ref_project(cs[m], xp, &px, &py, &dist))
            continue;
        if (!ref_depth(cs[m], px, py, &dep) ? bw[m] >= 256 / 16384.0
                                            : dist - dep < -tol)
            return 1; /* past its silhouette, or clearly before its surface */
    }
    return 0;
}

/* The view's frame: forward f from the eye to the target, right r = f x
 * up, up u = r x f, all unit. */
static inline void ref_view_frame(const view_params *v, double f[3],
                                  double r[3], double u[3])
{
    double n;
    int k;
    for (k = 0; k < 3; k++)
        f[k] = v->target[k] - v->eye[k];
    n = sqrt(ref_dot(f, f));
    for (k = 0; k < 3; k++)
        f[k] /= n;
    r[0] = f[1] * v->up[2] - f[2] * v->up[1];
    r[1] = f[2] * v->up[0] - f[0] * v->up[2];
    r[2] = f[0] * v->up[1] - f[1] * v->up[0];
    n = sqrt(ref_dot(r, r));
    for (k = 0; k < 3; k++)
        r[k] /= n;
    u[0] = r[1] * f[2] - r[2] * f[1];
    u[1] = r[2] * f[0] - r[0] * f[2];
    u[2] = r[0] * f[1] - r[1] * f[0];
}

/* The camera-sphere triangle the ray from eye along the unit d enters
 * through (Moller-Trumbore against the cameras' positions; the first
 * front face, the sphere being convex) and its barycentrics; -1 when
 * none. */
static inline int ref_find_triangle(const ref_scene *s, const double eye[3],
                                    const double d[3], double bw[3])
{
    uint32_t i;
    int k;
    for (i = 0; i < s->ntri; i++) {
        const double *A = s->cam[s->tri[i][0]].pos, *B = s->cam[s->tri[i][1]].pos,
                     *C = s->cam[s->tri[i][2]].pos;
        double e1[3], e2[3], p[3], tv[3], qv[3], det, uu, vv;
        for (k = 0; k < 3; k++) {
            e1[k] = B[k] - A[k];
            e2[k] = C[k] - A[k];
            tv[k] = eye[k] - A[k];
        }
        p[0] = d[1] * e2[2] - d[2] * e2[1];
        p[1] = d[2] * e2[0] - d[0] * e2[2];
        p[2] = d[0] * e2[1] - d[1] * e2[0];
        det = ref_dot(e1, p);
        if (det <= 0)
            continue;
        uu = ref_dot(tv, p);
        if (uu < 0 || uu > det)
            continue;
        qv[0] = tv[1] * e1[2] - tv[2] * e1[1];
        qv[1] = tv[2] * e1[0] - tv[0] * e1[2];
        qv[2] = tv[0] * e1[1] - tv[1] * e1[0];
        vv = ref_dot(d, qv);
        if (vv < 0 || uu + vv > det || ref_dot(e2, qv) <= 0)
            continue;
        bw[1] = uu / det;
        bw[2] = vv / det;
        bw[0] = 1 - bw[1] - bw[2];
        return (int)i;
    }
    return -1;
}

/* The reference of ptlf_render_rows for a whole view. mask gets 1 where
 * the object was hit. */
static inline void ref_render(const ref_scene *s, const view_params *v,
                              uint8_t *rgb, uint8_t *mask)
{
    double f[3], r[3], u[3], n, t = tan(v->fov_deg * M_PI / 360), lw[3];
    uint32_t x, y;
    int k;
    ref_view_frame(v, f, r, u);
    n = sqrt(ref_dot(v->light, v->light));
    for (k = 0; k < 3; k++)
        lw[k] = v->light[k] / n;
    for (y = 0; y < v->height; y++) {
        int prev_hit = 0;
        double prev_t = 0, prev_dt = 0;
        for (x = 0; x < v->width; x++) {
            size_t q = (size_t)y * v->width + x;
            double sx = (2.0 * x + 1 - v->width) / v->height * t;
            double sy = (v->height - 2.0 * y + -1) / v->height * t;
            double d[3], b, cc, disc, tin, tout, bw[3] = {0, 0, 0}, tt = 0;
            double tol = s->object / 32 + 64 / 65536.0;
            int tri = -1, mc = 0, found = 0, m;
            for (k = 0; k < 3; k++) {
                d[k] = f[k] + sx * r[k] + sy * u[k];
                rgb[3 * q + k] = v->background[k];
            }
            mask[q] = 0;
            n = sqrt(ref_dot(d, d));
            for (k = 0; k < 3; k++)
                d[k] /= n;
            b = ref_dot(v->eye, d);
            cc = ref_dot(v->eye, v->eye) - s->object * s->object;
            disc = b * b - cc;
            if (disc <= 0)
                continue; /* as the runtime: the row's last hit stays */
            tin = fmax(0, -b - sqrt(disc));
            tout = -b + sqrt(disc);
            tri = ref_find_triangle(s, v->eye, d, bw);
            if (tri < 0)
                continue;
            for (m = 1; m < 3; m++)
                if (bw[m] > bw[mc])
                    mc = m;
            {
                const ref_cam *cs[3] = {&s->cam[s->tri[tri][0]],
                                        &s->cam[s->tri[tri][1]],
                                        &s->cam[s->tri[tri][2]]};
                /* start where the row's last two hits point to */
                double t0 = prev_hit ? prev_t + prev_dt : tin;
                if (t0 <= tin || t0 >= tout)
                    t0 = prev_hit && prev_t > tin && prev_t < tout ? prev_t : tin;
                found = ref_refine(cs, mc, v->eye, d, t0, tin, tout, &tt);
                if (!found) {
                    double step = 2 * s->object / 30, lo = tin, hi = tin;
                    for (;;) {
                        int j;
                        if (ref_is_free(cs, mc, bw, tol, v->eye, d, hi)) {
                            if (hi >= tout)
                                break;
                            lo = hi;
                            hi = fmin(hi + step, tout);
                            continue;
                        }
                        found = 1;
                        tt = hi;
                        if (hi == tin || ref_refine(cs, mc, v->eye, d, hi, lo, hi, &tt))
                            break;
                        for (j = 0; j < 7; j++) {
                            double mid = (lo + hi) / 2;
                            if (ref_is_free(cs, mc, bw, tol, v->eye, d, mid))
                                lo = mid;
                            else
                                hi = mid;
                        }
                        tt = hi;
                        break;
                    }
                }
            }
            prev_dt = prev_hit && found ? tt - prev_t : 0;
            prev_hit = found;
            prev_t = tt;
            if (!found)
                continue;
            {
                double xp[3], acc[3] = {0, 0, 0}, wsum = 0, best = 1e30,
                              cbest[3] = {0, 0, 0};
                int any = 0;
                for (k = 0; k < 3; k++)
                    xp[k] = v->eye[k] + tt * d[k];
                for (m = 0; m < 3; m++) {
                    const ref_cam *c = &s->cam[s->tri[tri][m]];
                    double fo, px, py, col[3] = {0, 0, 0}, lc[3], tw = 0;
                    int xs[4], ys[4], nt, j;
                    double wt[4];
                    if (m != mc && bw[m] <= BLEND_FLOOR / 16384.0)
                        continue; /* as the runtime: negligible weight */
                    if (!ref_behind(c, xp, &fo, &px, &py))
                        continue;
                    nt = ref_taps(c, px, py, xs, ys, wt);
                    if (!nt)
                        continue;
                    for (k = 0; k < 3; k++)
                        lc[k] = ref_dot(c->ax[k], lw);
                    for (j = 0; j < nt; j++) {
                        double o[3];
                        ref_relight_pixel(s, c, lc, (size_t)ys[j] * c->w + xs[j], o);
                        for (k = 0; k < 3; k++)
                            col[k] += wt[j] * o[k];
                        tw += wt[j];
                    }
                    for (k = 0; k < 3; k++)
                        col[k] /= tw;
                    if (fabs(fo) < best) {
                        best = fabs(fo);
                        memcpy(cbest, col, sizeof col);
                        any = 1;
                    }
                    if (fo > tol)
                        continue;
                    {
                        double f = BLEND_FLOOR / 16384.0;
                        double wb = bw[m] >= 2 * f ? bw[m] : 2 * (bw[m] - f);
                        for (k = 0; k < 3; k++)
                            acc[k] += wb * col[k];
                        wsum += wb;
                    }
                }
                if (!any)
                    continue;
                for (k = 0; k < 3; k++)
                    rgb[3 * q + k] = (uint8_t)lround(wsum > 0 ? acc[k] / wsum : cbest[k]);
                mask[q] = 1;
            }
        }
    }
}

#endif
