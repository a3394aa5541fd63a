/*
 * image_file.c - see image_file.h.
 */
#include "image_file.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void msg(char *err, size_t cap, const char *fmt, ...)
{
    va_list ap;
    if (!err || cap == 0)
        return;
    va_start(ap, fmt);
    vsnprintf(err, cap, fmt, ap);
    va_end(ap);
}

static int32_t q(double v, double unit)
{
    double r = floor(v * unit + 0.5);
    if (!(r > -2147483648.0)) /* NaN too */
        return INT32_MIN;
    if (r > 2147483647.0)
        return INT32_MAX;
    return (int32_t)r;
}

int32_t ptlf_image_q24(double v) { return q(v, 16777216.0); }

/* A direction as a unit q14 vector; 0 for a zero vector. */
static int unit_q14(const double v[3], int16_t out[3])
{
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    int i;
    if (!(n > 0))
        return -1;
    for (i = 0; i < 3; i++)
        out[i] = (int16_t)q(v[i] / n, 16384.0);
    return 0;
}

int ptlf_image_write(const char *path, const ptlf_image_src *src,
                     const ptlfw_options *opt, char *err, size_t cap)
{
    ptlfw_image m;
    ptlfw_desc d;
    ptlf_camera cam;
    ptlfw_extra extra;
    ptlfw_writer *w;
    ptlfw_light *lights = NULL;
    int32_t(*qlin)[2] = NULL;
    int16_t(*samples)[3] = NULL;
    int32_t *values = NULL;
    uint8_t *srcf = NULL;
    uint32_t P, nq, i;
    size_t nv = 0;
    int rc = -1;
    if (!src || !path) {
        msg(err, cap, "no image model");
        return -1;
    }
    memset(&m, 0, sizeof m);
    m.basis = (uint8_t)src->basis;
    m.coef_count = (uint8_t)src->coef_count;
    m.layout = (uint8_t)src->layout;
    if (src->basis > 255 || src->coef_count > 48 || src->layout > 255) {
        msg(err, cap, "basis %u, %u terms, layout %u out of range",
            src->basis, src->coef_count, src->layout);
        return -1;
    }
    if (src->min_lz < 0 || src->min_lz > 1) {
        msg(err, cap, "min_lz %g outside 0..1", src->min_lz);
        return -1;
    }
    m.min_lz_q14 = (uint16_t)q(src->min_lz, 16384.0);
    P = ptlfw_image_planes(&m);
    nq = P + (m.layout == PTLF_LAYOUT_LUM ? 3u : 0u);
    if (!src->scale || !src->offset || !src->planes ||
        (m.layout == PTLF_LAYOUT_LUM && !src->chroma) || src->width < 1 ||
        src->height < 1 || src->width > PTLF_MAX_DIMENSION ||
        src->height > PTLF_MAX_DIMENSION) {
        msg(err, cap, "image model: planes, scales or size missing");
        return -1;
    }
    qlin = calloc(nq, sizeof *qlin);
    lights = calloc(src->light_count ? src->light_count : 1, sizeof *lights);
    if (!qlin || !lights) {
        msg(err, cap, "out of memory");
        goto done;
    }
    for (i = 0; i < nq; i++) {
        qlin[i][0] = ptlf_image_q24(src->scale[i]);
        qlin[i][1] = ptlf_image_q24(src->offset[i]);
    }
    m.qlin = (const int32_t(*)[2])qlin;
    for (i = 0; i < src->light_count; i++) {
        if (unit_q14(src->lights[i], lights[i].dir_q14) != 0) {
            msg(err, cap, "capture light %u is zero", i);
            goto done;
        }
        lights[i].use = 1;
    }
    if (m.basis == PTLF_BASIS_RBF || m.basis == PTLF_BASIS_BILINEAR) {
        m.sample_count = src->sample_count;
        if (m.basis == PTLF_BASIS_RBF) {
            if (!(src->rbf_sigma > 0) || !src->samples) {
                msg(err, cap, "RBF: sigma and sample directions needed");
                goto done;
            }
            m.rbf_k_q16 = (uint32_t)q(65536.0 / (src->rbf_sigma * src->rbf_sigma), 1.0);
            samples = calloc(src->sample_count ? src->sample_count : 1,
                             sizeof *samples);
            if (!samples) {
                msg(err, cap, "out of memory");
                goto done;
            }
            for (i = 0; i < src->sample_count; i++)
                if (unit_q14(src->samples[i], samples[i]) != 0) {
                    msg(err, cap, "RBF sample %u is zero", i);
                    goto done;
                }
            m.samples = (const int16_t(*)[3])samples;
        } else {
            m.grid = src->grid;
        }
        if (src->sample_count > 4096 || !src->values) {
            msg(err, cap, "BTAB: 1..4096 samples and their values needed");
            goto done;
        }
        nv = 3 * ((size_t)m.coef_count + 1) * src->sample_count;
        values = malloc((nv ? nv : 1) * sizeof *values);
        if (!values) {
            msg(err, cap, "out of memory");
            goto done;
        }
        for (i = 0; i < nv; i++)
            values[i] = q(src->values[i], 1048576.0);
        m.values = values;
    }
    memset(&cam, 0, sizeof cam);
    cam.width = src->width;
    cam.height = src->height;
    cam.projection = PTLF_PROJ_PLANAR;
    cam.extent_q16 = 65536;
    cam.axis_q30[0][0] = cam.axis_q30[1][1] = cam.axis_q30[2][2] = 1 << 30;
    memset(&d, 0, sizeof d);
    d.profile = PTLF_PROFILE_IMAGE_MODEL;
    d.camera_count = 1;
    d.cameras = &cam;
    d.light_count = src->light_count;
    d.lights = lights;
    d.meta_count = src->meta_count;
    d.meta = src->meta;
    d.image = &m;
    if (src->srcf_format) {
        srcf = malloc(8 + src->srcf_len);
        if (!srcf) {
            msg(err, cap, "out of memory");
            goto done;
        }
        memset(srcf, 0, 8);
        srcf[0] = (uint8_t)src->srcf_format;
        srcf[1] = (uint8_t)(src->srcf_format >> 8);
        srcf[2] = (uint8_t)(src->srcf_format >> 16);
        srcf[3] = (uint8_t)(src->srcf_format >> 24);
        if (src->srcf_len)
            memcpy(srcf + 8, src->srcf, src->srcf_len);
        extra.type = PTLF_CHUNK_SRCF;
        extra.data = srcf;
        extra.len = 8 + src->srcf_len;
        d.extra_count = 1;
        d.extra = &extra;
    }
    w = ptlfw_open(path, &d, opt, err, cap);
    if (!w)
        goto done;
    if (ptlfw_add_camera_image(w, src->planes, src->chroma, err, cap) != 0) {
        ptlfw_abort(w);
        goto done;
    }
    rc = ptlfw_finish(w, err, cap);
done:
    free(qlin);
    free(lights);
    free(samples);
    free(values);
    free(srcf);
    return rc;
}
