/*
 * image_modes.c - the RTI viewer modes on profile 4 files (image_modes.h).
 *
 * Specular enhancement (RTIViewer's, as runtime/relight_modes.c maps it
 * for profile 2's LRGB): h = normalize(l + (0, 0, 1)), s = clamp(n.h, 0,
 * 1)^exponent and, with I_c the relit colour at l and Y its luminance
 * (LUM: 255 x the luminance term, so I_c = Y C_c; RGB, MRGB: the mean of
 * I_R, I_G, I_B), out_c = kd I_c + ks Y s. (RTIViewer's RGB-PTM and HSH
 * shaders scale the highlight by a further 2 and 4.)
 *
 * Diffuse gain (PTM6 only: it is defined on the biquadratic): the
 * coefficients of each channel, dequantised by QLIN, are steepened about
 * the maximum of the luminance polynomial (RTIViewer; the same algebra as
 * relight_modes.c in q24), then evaluated at l.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image_modes.h"

/* openlime's normal lights: elevation 45 degrees, azimuths 30, 150, 270. */
static const double nl[3][3] = {{0.61237243569579452, 0.35355339059327373,
                                 0.70710678118654752},
                                {-0.61237243569579452, 0.35355339059327373,
                                 0.70710678118654752},
                                {0, -0.70710678118654752,
                                 0.70710678118654752}};

const char *image_basis_name(uint32_t basis)
{
    switch (basis) {
    case PTLF_BASIS_QUAD9: return "QUAD9";
    case PTLF_BASIS_PTM6: return "PTM6";
    case PTLF_BASIS_HSH: return "HSH";
    case PTLF_BASIS_SH: return "SH";
    case PTLF_BASIS_RBF: return "RBF";
    case PTLF_BASIS_BILINEAR: return "BILINEAR";
    default: return "unknown";
    }
}

const char *image_modes_refusal(const ptlf_model_info *m, uint32_t mode,
                                image_normals method)
{
    static char msg[256];
    const char *b = image_basis_name(m->basis);
    if (mode == PTLF_MODE_DIFFUSE_GAIN && m->basis != PTLF_BASIS_PTM6) {
        snprintf(msg, sizeof msg,
                 "--mode diffuse-gain is defined on the PTM biquadratic "
                 "(basis PTM6); this file's basis is %s", b);
        return msg;
    }
    if (mode != PTLF_MODE_DEFAULT && mode != PTLF_MODE_DIFFUSE_GAIN &&
        method == IMAGE_NORMALS_ANALYTIC && m->basis != PTLF_BASIS_PTM6 &&
        m->basis != PTLF_BASIS_HSH && m->basis != PTLF_BASIS_SH) {
        snprintf(msg, sizeof msg,
                 "--normals analytic is defined for PTM6, HSH and SH; this "
                 "file's basis is %s (use --normals three-light)", b);
        return msg;
    }
    return NULL;
}

int image_modes_init(image_modes *im, ptlf_decoder *dec,
                     const ptlf_planes *planes, image_normals method)
{
    uint32_t i, nq;
    memset(im, 0, sizeof *im);
    im->dec = dec;
    im->planes = planes;
    im->method = method;
    im->width = planes->width;
    im->height = planes->height;
    if (ptlf_get_model(dec, &im->model) != PTLF_OK ||
        im->model.plane_count == 0 || im->model.plane_count > 48) {
        snprintf(im->err, sizeof im->err, "no profile 4 model");
        return -1;
    }
    nq = im->model.plane_count +
         (im->model.layout == PTLF_LAYOUT_LUM ? 3u : 0u);
    for (i = 0; i < nq; i++)
        if (ptlf_get_qlin(dec, i, &im->qs[i], &im->qo[i]) != PTLF_OK) {
            snprintf(im->err, sizeof im->err, "cannot read QLIN record %u", i);
            return -1;
        }
    return 0;
}

void image_modes_free(image_modes *im)
{
    free(im->normals);
    im->normals = NULL;
}

static void unit(double v[3])
{
    double r = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (r > 0 && isfinite(r)) {
        v[0] /= r;
        v[1] /= r;
        v[2] /= r;
    } else {
        v[0] = v[1] = 0;
        v[2] = 1;
    }
}

static uint8_t to_byte(double v)
{
    return (uint8_t)(v <= 0 ? 0 : v >= 255 ? 255 : (int)lround(v));
}

/* The relit colour at l, in output steps (255 x the value), 3 per pixel:
 * §16.8's sums A / 2^F without the final clamp (LUM: Y C_c with C_c the
 * dequantised CHRM code, clamped as §16.8 clamps it). Checked against the
 * runtime's own bytes: every pixel whose value lies inside 0..255 must
 * round to within one step of ptlf_relight_rows's output. */
static int relit(image_modes *im, const double l[3], double *out, double *Y)
{
    const ptlf_planes *p = im->planes;
    size_t px = (size_t)im->width * im->height, q;
    uint32_t P = im->model.plane_count, k = im->model.coef_count;
    uint32_t layout = im->model.layout, ch, nch = layout == PTLF_LAYOUT_LUM ? 1 : 3;
    ptlf_relight_setup s;
    int32_t li[3];
    double v[3], r = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]), scale;
    uint8_t *bytes;
    ptlf_status st;
    size_t bad = 0;
    double *Yraw = NULL;
    int i;
    if (layout == PTLF_LAYOUT_LUM) {
        Yraw = malloc(px * sizeof *Yraw + 1);
        if (!Yraw) {
            snprintf(im->err, sizeof im->err, "out of memory");
            return -1;
        }
    }
    for (i = 0; i < 3; i++)
        li[i] = (int32_t)lround(l[i] / r * 16777216.0);
    st = ptlf_relight_prepare_camera(im->dec, 0, li, &s);
    if (st != PTLF_OK) {
        snprintf(im->err, sizeof im->err, "%s", ptlf_status_message(st));
        free(Yraw);
        return -1;
    }
    scale = ldexp(1.0, -(40 - (int)s.shift_e));
    for (q = 0; q < px; q++) {
        for (ch = 0; ch < nch; ch++) {
            uint32_t p0 = layout == PTLF_LAYOUT_RGB ? ch * k : 0;
            uint32_t pn = layout == PTLF_LAYOUT_RGB ? k : P;
            uint32_t wb = layout == PTLF_LAYOUT_MRGB ? ch * P : 0, j;
            int64_t a = s.ik[ch];
            for (j = p0; j < p0 + pn; j++)
                a += (int64_t)s.iw[wb + j] * p->lum_model[(size_t)j * px + q];
            v[ch] = (double)a * scale;
        }
        if (Y)
            Y[q] = layout == PTLF_LAYOUT_LUM ? v[0]
                                             : (v[0] + v[1] + v[2]) / 3;
        if (layout == PTLF_LAYOUT_LUM) {
            double y = v[0];
            Yraw[q] = y;
            for (ch = 0; ch < 3; ch++) {
                double c = ((double)s.cs[ch] * p->chroma[ch * px + q] +
                            s.co[ch]) / 16777216.0;
                v[ch] = y * (c < 0 ? 0 : c > 8 ? 8 : c);
            }
        }
        memcpy(out + 3 * q, v, sizeof v);
    }
    /* (LUM: §16.8 clamps Y to 255 x 8.03 before the colour; such pixels
     * are left out of the check below) */
    bytes = malloc(3 * px + 1);
    if (!bytes) {
        snprintf(im->err, sizeof im->err, "out of memory");
        free(Yraw);
        return -1;
    }
    st = ptlf_relight_rows(&s, p, 0, im->height, PTLF_RGB888, bytes,
                           (size_t)im->width * 3);
    for (q = 0; st == PTLF_OK && q < 3 * px; q++)
        if (out[q] > 0.5 && out[q] < 254.5 &&
            fabs(out[q] - bytes[q]) > 1.0 &&
            !(layout == PTLF_LAYOUT_LUM && Yraw && Yraw[q / 3] > 2040))
            bad++;
    free(bytes);
    free(Yraw);
    if (st != PTLF_OK || bad) {
        snprintf(im->err, sizeof im->err,
                 "internal: relit values disagree with the runtime (%s, "
                 "%zu values)", ptlf_status_message(st), bad);
        return -1;
    }
    return 0;
}

/* Dequantised luminance coefficient j of pixel q (LUM: the term; RGB:
 * the channels' sum). */
static double lum_coef(const image_modes *im, uint32_t j, size_t q)
{
    size_t px = (size_t)im->width * im->height;
    uint32_t k = im->model.coef_count, ch;
    double a = 0;
    for (ch = 0; ch < (im->model.layout == PTLF_LAYOUT_RGB ? 3u : 1u); ch++) {
        uint32_t pl = ch * k + j;
        a += ((double)im->qs[pl] * im->planes->lum_model[pl * px + q] +
              im->qo[pl]) / 16777216.0;
    }
    return a;
}

/* RTIViewer's calculateNormal on HP-ordered a (x^2, y^2, xy, x, y, 1): the
 * stationary point where it is a maximum inside the unit disc, else the
 * best of 360 points on the circle. */
static void ptm_max(const double a[6], double n[3])
{
    double den = 4 * a[0] * a[1] - a[2] * a[2];
    int i, best = 0;
    double lb = -HUGE_VAL;
    if (den > 0 && a[0] < 0) {
        double u = (a[2] * a[4] - 2 * a[1] * a[3]) / den;
        double v = (a[2] * a[3] - 2 * a[0] * a[4]) / den;
        if (u * u + v * v <= 1) {
            n[0] = u;
            n[1] = v;
            n[2] = sqrt(1 - u * u - v * v);
            return;
        }
    }
    for (i = 0; i < 360; i++) {
        double x = cos(i * M_PI / 180), y = sin(i * M_PI / 180);
        double lv = a[0] * x * x + a[1] * y * y + a[2] * x * y + a[3] * x +
                    a[4] * y + a[5];
        if (lv > lb) {
            lb = lv;
            best = i;
        }
    }
    n[0] = cos(best * M_PI / 180);
    n[1] = sin(best * M_PI / 180);
    n[2] = 0;
}

static void analytic(const image_modes *im, size_t q, double n[3])
{
    double a[6];
    uint32_t j;
    if (im->model.basis == PTLF_BASIS_PTM6) {
        for (j = 0; j < 6; j++)
            a[j] = lum_coef(im, j, q);
        ptm_max(a, n);
    } else if (im->model.basis == PTLF_BASIS_HSH) {
        /* first four terms: K0 c0 + K1 sqrt(ct - ct^2)(c1 cos phi + c3
         * sin phi) + K2 c2 (2 ct - 1); with ct = (1 + cos psi) / 2 the
         * light-dependent part is (K1 R / 2) sin psi + K2 c2 cos psi */
        double c1 = lum_coef(im, 1, q), c2 = lum_coef(im, 2, q);
        double c3 = lum_coef(im, 3, q);
        double A = sqrt(6 / M_PI) * hypot(c1, c3) / 2;
        double B = sqrt(3 / (2 * M_PI)) * c2, d = hypot(A, B);
        double u = d > 0 ? B / d : 1, ct = (1 + u) / 2;
        double st = sqrt(fmax(0, 1 - ct * ct)), phi = atan2(c3, c1);
        n[0] = st * cos(phi);
        n[1] = st * sin(phi);
        n[2] = ct;
    } else { /* SH: terms 1, 2, 3 are x, z, y */
        n[0] = lum_coef(im, 1, q);
        n[1] = lum_coef(im, 3, q);
        n[2] = lum_coef(im, 2, q);
    }
    unit(n);
}

static int normals(image_modes *im)
{
    size_t px = (size_t)im->width * im->height, q;
    double *v[3] = {NULL, NULL, NULL}, T[3][3], det;
    int i, rc = -1;
    if (im->normals)
        return 0;
    im->normals = malloc(px * 3 * sizeof(double) + 1);
    if (!im->normals)
        goto oom;
    if (im->method == IMAGE_NORMALS_ANALYTIC) {
        for (q = 0; q < px; q++)
            analytic(im, q, im->normals + 3 * q);
        return 0;
    }
    for (i = 0; i < 3; i++) {
        v[i] = malloc(px * 3 * sizeof(double) + 1);
        if (!v[i])
            goto oom;
        if (relit(im, nl[i], v[i], NULL) != 0)
            goto done;
    }
    /* T = inverse of the matrix whose rows are the lights */
    det = nl[0][0] * (nl[1][1] * nl[2][2] - nl[1][2] * nl[2][1]) -
          nl[0][1] * (nl[1][0] * nl[2][2] - nl[1][2] * nl[2][0]) +
          nl[0][2] * (nl[1][0] * nl[2][1] - nl[1][1] * nl[2][0]);
    for (i = 0; i < 3; i++) {
        int j;
        for (j = 0; j < 3; j++) {
            int r0 = (j + 1) % 3, r1 = (j + 2) % 3;
            int c0 = (i + 1) % 3, c1 = (i + 2) % 3;
            T[i][j] = (nl[r0][c0] * nl[r1][c1] - nl[r0][c1] * nl[r1][c0]) / det;
        }
    }
    for (q = 0; q < px; q++) {
        double y[3], *n = im->normals + 3 * q;
        for (i = 0; i < 3; i++)
            y[i] = v[i][3 * q] + v[i][3 * q + 1] + v[i][3 * q + 2];
        for (i = 0; i < 3; i++)
            n[i] = T[i][0] * y[0] + T[i][1] * y[1] + T[i][2] * y[2];
        unit(n);
    }
    rc = 0;
    goto done;
oom:
    snprintf(im->err, sizeof im->err, "out of memory");
done:
    for (i = 0; i < 3; i++)
        free(v[i]);
    if (rc != 0) {
        free(im->normals);
        im->normals = NULL;
    }
    return rc;
}

static double ptm_eval(const double a[6], double x, double y)
{
    return a[0] * x * x + a[1] * y * y + a[2] * x * y + a[3] * x + a[4] * y +
           a[5];
}

static int diffuse_gain(image_modes *im, double g, const double l[3],
                        uint8_t *rgb)
{
    size_t px = (size_t)im->width * im->height, q;
    double r = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    double x = l[0] / r, y = l[1] / r;
    int lum = im->model.layout == PTLF_LAYOUT_LUM;
    uint32_t ch, j;
    for (q = 0; q < px; q++) {
        double a[6], n[3], nu, nv, out[3];
        for (j = 0; j < 6; j++)
            a[j] = lum_coef(im, j, q);
        ptm_max(a, n);
        nu = n[0];
        nv = n[1];
        for (ch = 0; ch < (lum ? 1u : 3u); ch++) {
            double c[6], b[6];
            for (j = 0; j < 6; j++) {
                uint32_t pl = ch * 6 + j;
                c[j] = ((double)im->qs[pl] * im->planes->lum_model[pl * px + q] +
                        im->qo[pl]) / 16777216.0;
            }
            b[0] = g * c[0];
            b[1] = g * c[1];
            b[2] = g * c[2];
            b[3] = (1 - g) * (2 * c[0] * nu + c[2] * nv) + c[3];
            b[4] = (1 - g) * (2 * c[1] * nv + c[2] * nu) + c[4];
            b[5] = (1 - g) * (c[0] * nu * nu + c[1] * nv * nv + c[2] * nu * nv) +
                   (c[3] - b[3]) * nu + (c[4] - b[4]) * nv + c[5];
            out[ch] = 255 * ptm_eval(b, x, y);
        }
        if (lum) {
            double L = out[0];
            for (ch = 0; ch < 3; ch++) {
                uint32_t pl = im->model.plane_count + ch;
                double cc = ((double)im->qs[pl] * im->planes->chroma[ch * px + q] +
                             im->qo[pl]) / 16777216.0;
                out[ch] = (L < 0 ? 0 : L) * (cc < 0 ? 0 : cc > 8 ? 8 : cc);
            }
        }
        for (ch = 0; ch < 3; ch++)
            rgb[3 * q + ch] = to_byte(out[ch]);
    }
    return 0;
}

int image_modes_render(image_modes *im, const ptlf_mode_params *mp,
                       const double l[3], uint8_t *rgb)
{
    size_t px = (size_t)im->width * im->height, q;
    double *v, h[3], kd, ks;
    int c;
    if (mp->mode == PTLF_MODE_DIFFUSE_GAIN)
        return diffuse_gain(im, mp->gain_q8 / 256.0, l, rgb);
    if (normals(im) != 0)
        return -1;
    if (mp->mode == PTLF_MODE_NORMALS) {
        for (q = 0; q < 3 * px; q++)
            rgb[q] = to_byte((im->normals[q] + 1) * 127.5);
        return 0;
    }
    /* PTLF_MODE_SPECULAR */
    v = malloc(px * 4 * sizeof(double) + 1);
    if (!v) {
        snprintf(im->err, sizeof im->err, "out of memory");
        return -1;
    }
    if (relit(im, l, v, v + 3 * px) != 0) {
        free(v);
        return -1;
    }
    memcpy(h, l, sizeof h);
    unit(h);
    h[2] += 1;
    unit(h);
    kd = mp->kd_q14 / 16384.0;
    ks = mp->ks_q14 / 16384.0;
    for (q = 0; q < px; q++) {
        const double *n = im->normals + 3 * q, *I = v + 3 * q;
        double d = n[0] * h[0] + n[1] * h[1] + n[2] * h[2];
        double s = pow(d < 0 ? 0 : d > 1 ? 1 : d, (double)mp->exponent);
        double Y = v[3 * px + q] < 0 ? 0 : v[3 * px + q];
        for (c = 0; c < 3; c++)
            rgb[3 * q + c] = to_byte(kd * (I[c] < 0 ? 0 : I[c]) + ks * Y * s);
    }
    free(v);
    return 0;
}
