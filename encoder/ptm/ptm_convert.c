/*
 * ptm_convert.c - see ptm_convert.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "ptm_convert.h"
#include "diag.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quantize.h"

static void init_camera(ptlf_camera *c, uint32_t w, uint32_t h)
{
    memset(c, 0, sizeof *c);
    c->width = w;
    c->height = h;
    c->projection = PTLF_PROJ_PLANAR;
    c->extent_q16 = 65536;
    c->axis_q30[0][0] = c->axis_q30[1][1] = c->axis_q30[2][2] = 1 << 30;
}

static int alloc_planes(ptm2d *out, size_t px, char *err, size_t cap)
{
    out->lum = malloc(6 * px);
    out->chroma = malloc(3 * px);
    if (!out->lum || !out->chroma) {
        ptm2d_free(out);
        msg(err, cap, "out of memory");
        return -1;
    }
    return 0;
}

/* Requantise coefficient plane k from real values (ptlf units). */
static int requantise(ptm2d *out, int k, const double *a, size_t px)
{
    quant_range r;
    quant_param q;
    size_t i;
    int clamped;
    quant_range_init(&r);
    for (i = 0; i < px; i++)
        quant_range_add(&r, a[i]);
    clamped = quant_choose(r.lo, r.hi, &q, NULL, NULL);
    out->cam.scale_q24[0][k] = q.scale_q24;
    out->cam.bias[0][k] = q.bias;
    for (i = 0; i < px; i++)
        out->lum[(size_t)k * px + i] = quant_encode(a[i], q);
    return clamped;
}

int ptm2d_from_hp(const hp_ptm *hp, ptm2d *out, char *note, size_t note_cap,
                  char *err, size_t cap)
{
    size_t px = (size_t)hp->width * hp->height, i;
    int k, requant = 0, clamped = 0;
    double *a;
    memset(out, 0, sizeof *out);
    if (note && note_cap)
        note[0] = 0;
    init_camera(&out->cam, hp->width, hp->height);
    if (alloc_planes(out, px, err, cap) != 0)
        return -1;
    a = malloc(px * sizeof *a);
    if (!a) {
        ptm2d_free(out);
        msg(err, cap, "out of memory");
        return -1;
    }
    if (!hp->rgb) {
        memcpy(out->chroma, hp->planes + 6 * px, 3 * px);
        for (k = 0; k < 6; k++) {
            double s = hp->scale[k] * 16777216.0 / 255.0;
            quant_param q;
            q.scale_q24 = (uint32_t)lround(s);
            q.bias = (int16_t)lround(hp->bias[k]);
            if (s >= 1 && s < 4294967295.0 && hp->bias[k] == floor(hp->bias[k]) &&
                fabs(hp->bias[k]) <= 32767 && quant_c5_ok(q)) {
                /* Exact: the bytes stay as they are. */
                out->cam.scale_q24[0][k] = q.scale_q24;
                out->cam.bias[0][k] = q.bias;
                memcpy(out->lum + (size_t)k * px, hp->planes + (size_t)k * px,
                       px);
                continue;
            }
            requant = 1;
            for (i = 0; i < px; i++)
                a[i] = (hp->planes[(size_t)k * px + i] - hp->bias[k]) *
                       hp->scale[k] / 255.0;
            clamped |= requantise(out, k, a, px);
        }
        if (requant)
            msg(note, note_cap, "coefficients requantised (scale/bias outside "
                                "ptlf's integer rule C5)%s",
                clamped ? "; some coefficients beyond |a| <= 8 saturate" : "");
    } else {
        /* RGB PTM: one polynomial per channel. ptlf keeps one luminance
         * polynomial and a constant chromaticity per pixel (paper Eq. 2),
         * so L is the Eq. 1 mix of the three and each channel's ratio to it
         * is fitted by least squares over the light hemisphere. */
        static const double wl[3] = {0.299, 0.587, 0.114};
        double (*lc)[6] = malloc(px * sizeof *lc);
        double *kmaxs = malloc(px * sizeof *kmaxs);
        int n = 0;
        double samples[64][6];
        int sx, sy;
        if (!lc || !kmaxs) {
            free(lc);
            free(kmaxs);
            free(a);
            ptm2d_free(out);
            msg(err, cap, "out of memory");
            return -1;
        }
        for (sy = -3; sy <= 3; sy++)
            for (sx = -3; sx <= 3; sx++) {
                double x = sx / 3.5, y = sy / 3.5;
                if (x * x + y * y < 1 && n < 64) {
                    double m[6] = {x * x, y * y, x * y, x, y, 1};
                    memcpy(samples[n++], m, sizeof m);
                }
            }
        for (i = 0; i < px; i++) {
            double ac[3][6], kc[3], kmax = 0;
            int c, j;
            for (c = 0; c < 3; c++)
                for (k = 0; k < 6; k++)
                    ac[c][k] = (hp->planes[(size_t)(6 * c + k) * px + i] -
                                hp->bias[k]) *
                               hp->scale[k];
            for (k = 0; k < 6; k++)
                lc[i][k] = wl[0] * ac[0][k] + wl[1] * ac[1][k] +
                           wl[2] * ac[2][k];
            for (c = 0; c < 3; c++) {
                double num = 0, den = 0;
                for (j = 0; j < n; j++) {
                    double lv = 0, cv = 0;
                    for (k = 0; k < 6; k++) {
                        lv += lc[i][k] * samples[j][k];
                        cv += ac[c][k] * samples[j][k];
                    }
                    num += cv * lv;
                    den += lv * lv;
                }
                kc[c] = den > 0 ? num / den : 0;
                if (kc[c] < 0)
                    kc[c] = 0;
                if (kc[c] > kmax)
                    kmax = kc[c];
            }
            for (c = 0; c < 3; c++)
                out->chroma[(size_t)c * px + i] =
                    kmax > 0 ? (uint8_t)lround(255.0 * kc[c] / kmax) : 0;
            kmaxs[i] = kmax;
        }
        for (k = 0; k < 6; k++) {
            for (i = 0; i < px; i++)
                a[i] = lc[i][k] * kmaxs[i] / 255.0;
            clamped |= requantise(out, k, a, px);
        }
        free(lc);
        free(kmaxs);
        msg(note, note_cap, "RGB PTM converted to LRGB (one luminance "
                            "polynomial, constant chromaticity per pixel)%s",
            clamped ? "; some coefficients beyond |a| <= 8 saturate" : "");
    }
    free(a);
    return 0;
}

int ptm2d_to_hp(const ptm2d *in, hp_ptm *out, char *err, size_t cap)
{
    size_t px = (size_t)in->cam.width * in->cam.height;
    int k;
    memset(out, 0, sizeof *out);
    out->width = in->cam.width;
    out->height = in->cam.height;
    snprintf(out->version, sizeof out->version, "PTM_1.2");
    snprintf(out->format, sizeof out->format, "PTM_FORMAT_LRGB");
    for (k = 0; k < 6; k++) {
        out->scale[k] = in->cam.scale_q24[0][k] * 255.0 / 16777216.0;
        out->bias[k] = in->cam.bias[0][k];
    }
    out->planes = malloc(9 * px);
    if (!out->planes) {
        msg(err, cap, "out of memory");
        return -1;
    }
    memcpy(out->planes, in->lum, 6 * px);
    memcpy(out->planes + 6 * px, in->chroma, 3 * px);
    return 0;
}

int ptm2d_write_ptlf(const char *path, const ptm2d *p, const ptlfw_meta *meta,
                     uint32_t meta_count, const ptlfw_options *opt, char *err,
                     size_t cap)
{
    ptlfw_desc d;
    ptlfw_writer *w;
    memset(&d, 0, sizeof d);
    d.profile = PTLF_PROFILE_PTM_2D;
    d.camera_count = 1;
    d.cameras = &p->cam;
    d.meta = meta;
    d.meta_count = meta_count;
    w = ptlfw_open(path, &d, opt, err, cap);
    if (!w)
        return -1;
    if (ptlfw_add_camera(w, p->lum, NULL, p->chroma, NULL, err, cap) != 0) {
        ptlfw_abort(w);
        return -1;
    }
    return ptlfw_finish(w, err, cap);
}

int ptm2d_read_ptlf(const char *path, uint32_t camera, ptm2d *out, char *err,
                    size_t cap)
{
    FILE *f = fopen(path, "rb");
    uint8_t *data = NULL, *buf = NULL;
    long n;
    ptlf_limits lim;
    ptlf_decoder d;
    ptlf_planes pl;
    ptlf_info in;
    void *ws = NULL;
    size_t need, px;
    ptlf_status s;
    int rc = -1;
    memset(out, 0, sizeof *out);
    if (!f) {
        msg(err, cap, "%s: cannot open", path);
        return -1;
    }
    if (fseek(f, 0, SEEK_END) || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) ||
        !(data = malloc(n ? (size_t)n : 1)) ||
        fread(data, 1, (size_t)n, f) != (size_t)n) {
        msg(err, cap, "%s: cannot read", path);
        fclose(f);
        free(data);
        return -1;
    }
    fclose(f);
    ptlf_limits_default(&lim);
    ws = aligned_alloc(64, (ptlf_workspace_size(&lim) + 63) & ~(size_t)63);
    s = ws ? ptlf_open_memory(&d, data, (size_t)n, &lim, ws,
                              ptlf_workspace_size(&lim))
           : PTLF_E_WORKSPACE;
    if (s == PTLF_OK)
        s = ptlf_get_info(&d, &in);
    if (s == PTLF_OK && camera >= in.camera_count) {
        msg(err, cap, "%s: camera %u does not exist (%u cameras)", path,
            camera, in.camera_count);
        goto done;
    }
    if (s == PTLF_OK)
        s = ptlf_get_camera(&d, camera, &out->cam);
    if (s == PTLF_OK)
        s = ptlf_camera_buffer_size(&d, camera, &need);
    if (s == PTLF_OK && !(buf = malloc(need ? need : 1)))
        s = PTLF_E_BUFFER;
    if (s == PTLF_OK)
        s = ptlf_decode_camera(&d, camera, &pl, buf, need, 0);
    if (s != PTLF_OK) {
        msg(err, cap, "%s: %s (%s)", path, ptlf_status_message(s),
            ptlf_status_name(s));
        goto done;
    }
    px = (size_t)out->cam.width * out->cam.height;
    if (alloc_planes(out, px, err, cap) != 0)
        goto done;
    memcpy(out->lum, pl.lum_front, 6 * px);
    memcpy(out->chroma, pl.chroma, 3 * px);
    rc = 0;
done:
    free(buf);
    free(ws);
    free(data);
    return rc;
}

void ptm2d_free(ptm2d *p)
{
    free(p->lum);
    free(p->chroma);
    p->lum = p->chroma = NULL;
}
