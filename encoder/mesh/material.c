/*
 * material.c - PTM textures for the 3D PTM renderer (material.h): loading,
 * the per-texel specular estimate of paper §4.2, conversion back to 8 bits.
 */
#define _POSIX_C_SOURCE 200809L
#include "material.h"
#include "diag.h"
#include "file_name.h"

#include <errno.h>
#include <pthread.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hp_ptm.h"
#include "ptm_fit.h"
#include "quantize.h"

#define PI 3.14159265358979323846

void material_free(material *m)
{
    if (!m)
        return;
    free(m->coef);
    free(m->chroma);
    free(m->spec);
    free(m->exp_map);
    memset(m, 0, sizeof *m);
}

static int material_alloc(material *m, uint32_t w, uint32_t h)
{
    size_t px = (size_t)w * h;
    memset(m, 0, sizeof *m);
    m->width = w;
    m->height = h;
    m->coef = malloc(6 * px * sizeof *m->coef);
    m->chroma = malloc(3 * px * sizeof *m->chroma);
    if (!m->coef || !m->chroma) {
        material_free(m);
        return -1;
    }
    return 0;
}

int material_from_ptm2d(const ptm2d *p, material *m, char *err, size_t cap)
{
    size_t px = (size_t)p->cam.width * p->cam.height, i;
    int k;
    if (!px) {
        msg(err, cap, "empty PTM");
        return -1;
    }
    if (material_alloc(m, p->cam.width, p->cam.height) != 0) {
        msg(err, cap, "out of memory (%ux%u texture)", p->cam.width,
            p->cam.height);
        return -1;
    }
    for (k = 0; k < 6; k++) {
        double s = p->cam.scale_q24[0][k] / 16777216.0;
        int b = p->cam.bias[0][k];
        for (i = 0; i < px; i++)
            m->coef[k * px + i] = (float)(s * (p->lum[k * px + i] - b));
    }
    for (i = 0; i < 3 * px; i++)
        m->chroma[i] = (float)(p->chroma[i] / 255.0);
    return 0;
}

int material_load(const char *path, material *m, char *err, size_t cap)
{
    static const uint8_t ptlf_id[8] = {0xAB, 0x50, 0x54, 0x4C,
                                       0x46, 0x20, 0x31, 0xBB};
    uint8_t head[64];
    size_t n;
    char sub[768];
    FILE *f = fopen(path, "rb");
    memset(m, 0, sizeof *m);
    if (!f) {
        msg(err, cap, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    n = fread(head, 1, sizeof head, f);
    fclose(f);
    if (n >= 6 && !memcmp(head, "PTM_1.", 6)) {
        hp_ptm hp;
        ptm2d p;
        if (hp_ptm_read(path, &hp, sub, sizeof sub) != 0) {
            msg(err, cap, "%s: %s", path, sub);
            return -1;
        }
        if (ptm2d_from_hp(&hp, &p, NULL, 0, sub, sizeof sub) != 0) {
            hp_ptm_free(&hp);
            msg(err, cap, "%s: %s", path, sub);
            return -1;
        }
        hp_ptm_free(&hp);
        if (material_from_ptm2d(&p, m, err, cap) != 0) {
            ptm2d_free(&p);
            return -1;
        }
        ptm2d_free(&p);
        snprintf(m->source, sizeof m->source, "%s (HP PTM, %ux%u)",
                 file_name_of(path),
                 m->width, m->height);
        return 0;
    }
    if (n >= 64 && !memcmp(head, ptlf_id, sizeof ptlf_id)) {
        uint32_t profile = (uint32_t)head[20] | (uint32_t)head[21] << 8 |
                           (uint32_t)head[22] << 16 | (uint32_t)head[23] << 24;
        ptm2d p;
        if (profile != PTLF_PROFILE_PTM_2D) {
            msg(err, cap, "%s: a .ptlf %s, not a 2D PTM texture (profile "
                          "PTM_2D)", path,
                profile == PTLF_PROFILE_LIGHT_FIELD ||
                        profile == PTLF_PROFILE_LIGHT_FIELD_MODEL
                    ? "light field"
                    : "container of unknown profile");
            return -1;
        }
        if (ptm2d_read_ptlf(path, 0, &p, sub, sizeof sub) != 0) {
            msg(err, cap, "%s", sub);
            return -1;
        }
        if (material_from_ptm2d(&p, m, err, cap) != 0) {
            ptm2d_free(&p);
            return -1;
        }
        ptm2d_free(&p);
        snprintf(m->source, sizeof m->source, "%s (PTM_2D, %ux%u)",
                 file_name_of(path),
                 m->width, m->height);
        return 0;
    }
    msg(err, cap, "%s: not a PTM texture (expected an HP .ptm file or a "
                  ".ptlf PTM_2D container)", path);
    return -1;
}

/* ---- Paper §4.2 ---- */

static double lum_at(const double a[6], double x, double y)
{
    return ptm_eval(a, x, y);
}

/* l_max of the polynomial (Eq. 7, or a grid search). */
static void find_lmax(const double a[6], double l[3], double *lmax)
{
    double det = 4 * a[0] * a[1] - a[2] * a[2], bx = 0, by = 0, best;
    int ok = 0, i, j;
    if (det > 1e-12 && a[0] < 0) {
        double x0 = (a[2] * a[4] - 2 * a[1] * a[3]) / det;
        double y0 = (a[2] * a[3] - 2 * a[0] * a[4]) / det;
        if (x0 * x0 + y0 * y0 <= 0.97 * 0.97) {
            bx = x0;
            by = y0;
            ok = 1;
        }
    }
    best = lum_at(a, bx, by);
    if (!ok) {
        best = -INFINITY;
        for (i = 0; i <= 16; i++)
            for (j = 0; j < (i ? 32 : 1); j++) {
                double r = 0.97 * i / 16, ph = 2 * PI * j / 32;
                double x = r * cos(ph), y = r * sin(ph), v = lum_at(a, x, y);
                if (v > best) {
                    best = v;
                    bx = x;
                    by = y;
                }
            }
    }
    l[0] = bx;
    l[1] = by;
    l[2] = sqrt(fmax(0, 1 - bx * bx - by * by));
    *lmax = best;
}

/* What Eq. 8's ratio L_rot / L_max is for a purely diffuse texel. The
 * paper takes n.l_rot = cos 60 = 1/2, true of the cosine itself; but a
 * biquadratic fitted to a cosine over a dome of lights follows it only
 * roughly, and gives about 0.4 instead, which Eq. 8 would read as 20%
 * specular in every diffuse texture. So the ratio of a Lambertian PTM
 * fitted over the 49-light dome of material_procedural.c (normal up) is
 * the reference: kd = (L_rot / L_max) / ratio, clamped to [0, 1]. */
static pthread_once_t ratio_once = PTHREAD_ONCE_INIT;
static double lambert_ratio_value = 0.5;

static void lambert_ratio_init(void)
{
    double dir[MATERIAL_DOME_LIGHTS][3], lum[MATERIAL_DOME_LIGHTS], a[6], lr = 0;
    ptm_fit fit;
    uint32_t n = material_dome(dir), i;
    for (i = 0; i < n; i++)
        lum[i] = dir[i][2]; /* Lambertian, normal up */
    if (ptm_fit_init(&fit, (const double(*)[3])dir, n, NULL, NULL, 0) != 0)
        return;
    ptm_fit_apply(&fit, lum, a);
    for (i = 0; i < 4; i++) /* l_max is the zenith; 60 degrees off it */
        lr += ptm_eval(a, 0.86602540378443865 * cos(PI / 2 * i),
                       0.86602540378443865 * sin(PI / 2 * i));
    lr /= 4;
    if (lr > 0 && ptm_eval(a, 0, 0) > 0)
        lambert_ratio_value = lr / ptm_eval(a, 0, 0);
    ptm_fit_free(&fit);
}

double material_lambert_ratio(void)
{
    pthread_once(&ratio_once, lambert_ratio_init);
    return lambert_ratio_value;
}

/* d/dtheta of the model at the light l_max, as a function of beta. */
static double stationarity(double beta, double alpha, double kd, double ks,
                           double n)
{
    double c = cos(alpha - beta), s = sin(alpha - beta);
    double cn1 = pow(fmax(c, 0), n - 1);
    return 0.5 * ks * n * cos(beta) * cn1 * s - sin(beta) * (kd + ks * cn1 * c);
}

void material_specular_texel(const double a[6], double n_exp, double nrm[3],
                             double *rho_ks, double *kd_out, double *ks_out)
{
    double l[3], lmax, theta, alpha, lo, hi, beta, kd, ks, lrot = 0, model;
    int i, cnt = 0;
    find_lmax(a, l, &lmax);
    nrm[0] = l[0];
    nrm[1] = l[1];
    nrm[2] = l[2];
    *rho_ks = 0;
    if (kd_out)
        *kd_out = 1;
    if (ks_out)
        *ks_out = 0;
    if (!(lmax > 1e-6))
        return;
    /* Eq. 8: four directions 60 degrees off l_max. */
    {
        double e1[3], e2[3], t[3] = {1, 0, 0}, d, len;
        int k;
        if (fabs(l[0]) > 0.9) {
            t[0] = 0;
            t[1] = 1;
        }
        d = t[0] * l[0] + t[1] * l[1] + t[2] * l[2];
        for (k = 0; k < 3; k++)
            e1[k] = t[k] - d * l[k];
        len = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
        for (k = 0; k < 3; k++)
            e1[k] /= len;
        e2[0] = l[1] * e1[2] - l[2] * e1[1];
        e2[1] = l[2] * e1[0] - l[0] * e1[2];
        e2[2] = l[0] * e1[1] - l[1] * e1[0];
        for (i = 0; i < 4; i++) {
            double ph = PI / 2 * i, r[3];
            for (k = 0; k < 3; k++)
                r[k] = 0.5 * l[k] + 0.86602540378443865 *
                                        (cos(ph) * e1[k] + sin(ph) * e2[k]);
            if (r[2] < 0.05)
                continue; /* below the texture's horizon: no sample */
            lrot += fmax(0, lum_at(a, r[0], r[1]));
            cnt++;
        }
    }
    if (!cnt) {
        kd = 1;
    } else {
        lrot /= cnt;
        kd = fmin(1, fmax(0, lrot / lmax / material_lambert_ratio()));
    }
    ks = 1 - kd;
    theta = acos(fmin(1, fmax(-1, l[2]))); /* angle l_max .. v_acq */
    alpha = theta / 2;
    beta = 0;
    if (ks > 0 && alpha > 1e-9) {
        lo = 0;
        hi = alpha;
        for (i = 0; i < 50; i++) {
            double mid = 0.5 * (lo + hi);
            if (stationarity(mid, alpha, kd, ks, n_exp) > 0)
                lo = mid;
            else
                hi = mid;
        }
        beta = 0.5 * (lo + hi);
        /* Turn l_max by beta towards v = (0, 0, 1). */
        {
            double w0 = sin(theta - beta) / sin(theta), w1 = sin(beta) / sin(theta);
            double len;
            nrm[0] = w0 * l[0];
            nrm[1] = w0 * l[1];
            nrm[2] = w0 * l[2] + w1;
            len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
            nrm[0] /= len;
            nrm[1] /= len;
            nrm[2] /= len;
        }
    }
    model = cos(beta) * (kd + ks * pow(fmax(0, cos(alpha - beta)), n_exp));
    *rho_ks = model > 1e-9 ? lmax / model * ks : 0;
    if (kd_out)
        *kd_out = kd;
    if (ks_out)
        *ks_out = ks;
}

int material_estimate_specular(material *m, double exponent, char *err,
                               size_t cap)
{
    size_t px = (size_t)m->width * m->height, i;
    if (!(exponent >= 1 && exponent <= 1000)) {
        msg(err, cap, "specular exponent %g: must be 1 .. 1000", exponent);
        return -1;
    }
    free(m->spec);
    m->spec = malloc(4 * px * sizeof *m->spec);
    if (!m->spec) {
        msg(err, cap, "out of memory");
        return -1;
    }
    for (i = 0; i < px; i++) {
        double a[6], n[3], rks;
        int k;
        for (k = 0; k < 6; k++)
            a[k] = m->coef[k * px + i];
        material_specular_texel(a, exponent, n, &rks, NULL, NULL);
        for (k = 0; k < 3; k++)
            m->spec[k * px + i] = (float)n[k];
        m->spec[3 * px + i] = (float)rks;
    }
    m->exponent = exponent;
    return 0;
}

int material_to_ptm2d(const material *m, ptm2d *out, char *err, size_t cap)
{
    size_t px = (size_t)m->width * m->height, i;
    int k;
    memset(out, 0, sizeof *out);
    out->cam.width = m->width;
    out->cam.height = m->height;
    out->cam.projection = PTLF_PROJ_PLANAR;
    out->cam.extent_q16 = 65536;
    out->cam.axis_q30[0][0] = out->cam.axis_q30[1][1] =
        out->cam.axis_q30[2][2] = 1 << 30;
    out->lum = malloc(6 * px);
    out->chroma = malloc(3 * px);
    if (!out->lum || !out->chroma) {
        ptm2d_free(out);
        msg(err, cap, "out of memory");
        return -1;
    }
    for (k = 0; k < 6; k++) {
        quant_range r;
        quant_param q;
        quant_range_init(&r);
        for (i = 0; i < px; i++)
            quant_range_add(&r, m->coef[k * px + i]);
        quant_choose(r.lo, r.hi, &q, NULL, NULL);
        out->cam.scale_q24[0][k] = q.scale_q24;
        out->cam.bias[0][k] = q.bias;
        for (i = 0; i < px; i++)
            out->lum[k * px + i] = quant_encode(m->coef[k * px + i], q);
    }
    for (i = 0; i < 3 * px; i++) {
        double v = floor(m->chroma[i] * 255 + 0.5);
        out->chroma[i] = (uint8_t)(v < 0 ? 0 : (v > 255 ? 255 : v));
    }
    return 0;
}
