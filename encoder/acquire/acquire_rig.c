/*
 * acquire_rig.c - see acquire_rig.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "acquire_rig.h"
#include "vec3.h"
#include "diag.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void rig_camera_frame(const double z[3], double x[3], double y[3])
{
    double up[3] = {0, 1, 0};
    if (fabs(z[1]) > 0.9) {
        up[1] = 0;
        up[2] = 1;
    }
    cross3(up, z, x);
    normalize3(x);
    cross3(z, x, y);
}

double rig_extent(double rb, double D, double fill)
{
    double e = tan(asin(rb / D) / 2) / fill;
    long q = lround(e * 65536);
    if (q < 1)
        q = 1;
    if (q > 65536)
        q = 65536;
    return q / 65536.0;
}

void rig_depth_bracket(double rb, double D, double *near, double *far)
{
    *near = floor((D - rb) * 65536) / 65536;
    *far = ceil((D + rb) * 65536) / 65536;
}

void rig_camera_record(ptlf_camera *k, const double z_in[3], double D,
                       double extent, uint32_t size, double near, double far,
                       double frame[4][3])
{
    double z[3] = {z_in[0], z_in[1], z_in[2]}, x[3], y[3];
    int a;
    normalize3(z);
    rig_camera_frame(z, x, y);
    memset(k, 0, sizeof *k);
    k->width = k->height = size;
    k->projection = PTLF_PROJ_PARABOLIC;
    k->extent_q16 = (uint32_t)lround(extent * 65536);
    for (a = 0; a < 3; a++) {
        k->position_q16[a] = (int32_t)lround(D * z[a] * 65536);
        k->axis_q30[0][a] = (int32_t)lround(x[a] * 1073741824.0);
        k->axis_q30[1][a] = (int32_t)lround(y[a] * 1073741824.0);
        k->axis_q30[2][a] = (int32_t)lround(z[a] * 1073741824.0);
    }
    k->depth_near_q16 = (int32_t)lround(near * 65536);
    k->depth_far_q16 = (int32_t)lround(far * 65536);
    if (frame)
        for (a = 0; a < 3; a++) {
            frame[0][a] = k->position_q16[a] / 65536.0;
            frame[1][a] = k->axis_q30[0][a] / 1073741824.0;
            frame[2][a] = k->axis_q30[1][a] / 1073741824.0;
            frame[3][a] = k->axis_q30[2][a] / 1073741824.0;
        }
}

int rig_parabolic_ray(double extent, uint32_t width, uint32_t height,
                      uint32_t i, uint32_t j, double d[3])
{
    double s = 2.0 * (i + 0.5) / width - 1, t = 1 - 2.0 * (j + 0.5) / height;
    double u = extent * s, v = extent * t, r2 = u * u + v * v;
    if (r2 >= 1) {
        d[0] = d[1] = d[2] = 0;
        return 0;
    }
    d[0] = 2 * u / (1 + r2);
    d[1] = 2 * v / (1 + r2);
    d[2] = -(1 - r2) / (1 + r2);
    return 1;
}

uint16_t rig_depth_code(double t, double near, double far)
{
    double c = floor((t - near) / (far - near) * 65534 + 0.5);
    return (uint16_t)(c < 0 ? 0 : (c > 65534 ? 65534 : c));
}

double rig_depth_distance(uint16_t code, double near, double far)
{
    return near + (far - near) * code / 65534.0;
}

void rig_to_world(const double f[4][3], const double in[3], double out[3])
{
    int a;
    for (a = 0; a < 3; a++)
        out[a] = in[0] * f[1][a] + in[1] * f[2][a] + in[2] * f[3][a];
}

int rig_lights_q14(const double (*in)[3], uint32_t n, ptlfw_light *rec,
                   double (*dir)[3])
{
    uint32_t i;
    for (i = 0; i < n; i++) {
        double v[3] = {in[i][0], in[i][1], in[i][2]};
        int a;
        normalize3(v);
        if (!(dot3(v, v) > 0.5))
            return -1;
        memset(&rec[i], 0, sizeof rec[i]);
        for (a = 0; a < 3; a++) {
            long q = lround(v[a] * 16384);
            rec[i].dir_q14[a] = (int16_t)q;
            dir[i][a] = q / 16384.0;
        }
        normalize3(dir[i]);
    }
    return 0;
}

int rig_read_lights_file(const char *path, double (**out)[3], char *err,
                         size_t cap)
{
    FILE *f = fopen(path, "r");
    char line[512];
    double (*dir)[3] = NULL;
    uint32_t n = 0, alloc = 0, lineno = 0;
    *out = NULL;
    if (!f) {
        msg(err, cap, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    while (fgets(line, sizeof line, f)) {
        char *p = line, *end;
        double v[3];
        int k;
        lineno++;
        if (strchr(line, '#'))
            *strchr(line, '#') = 0;
        for (char *c = line; *c; c++)
            if (*c == ',')
                *c = ' ';
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '\n' || *p == '\r' || !*p)
            continue;
        for (k = 0; k < 3; k++) {
            errno = 0;
            v[k] = strtod(p, &end);
            if (end == p || errno || !isfinite(v[k]))
                break;
            p = end;
        }
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
            p++;
        if (k < 3 || *p) {
            msg(err, cap, "%s:%u: expected three numbers x y z", path, lineno);
            goto fail;
        }
        if (!(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > 1e-12)) {
            msg(err, cap, "%s:%u: a light direction must not be zero", path,
                lineno);
            goto fail;
        }
        if (n == 65536) {
            msg(err, cap, "%s: more than 65536 lights", path);
            goto fail;
        }
        if (n == alloc) {
            double (*g)[3];
            alloc = alloc ? 2 * alloc : 64;
            g = realloc(dir, alloc * sizeof *dir);
            if (!g) {
                msg(err, cap, "out of memory");
                goto fail;
            }
            dir = g;
        }
        memcpy(dir[n++], v, sizeof v);
    }
    fclose(f);
    if (!n) {
        msg(err, cap, "%s: no light directions in the file", path);
        free(dir);
        return -1;
    }
    *out = dir;
    return (int)n;
fail:
    fclose(f);
    free(dir);
    return -1;
}

void rig_background_pixel(uint8_t *lumf, uint8_t *lumb, uint8_t *chroma,
                          uint16_t *depth, size_t px, size_t q)
{
    int k;
    for (k = 0; k < 6; k++) {
        lumf[k * px + q] = 0;
        lumb[k * px + q] = 0;
    }
    for (k = 0; k < 3; k++)
        chroma[k * px + q] = 0;
    depth[q] = PTLF_DEPTH_NONE;
}

void rig_quantise_pixel(const double cf[6], const double cb[6],
                        const quant_param qp[12], uint8_t *lumf,
                        uint8_t *lumb, size_t px, size_t q, double qf[6],
                        double qb[6])
{
    int k;
    for (k = 0; k < 6; k++) {
        uint8_t a = quant_encode(cf[k], qp[k]);
        uint8_t b = quant_encode(cb[k], qp[6 + k]);
        lumf[k * px + q] = a;
        lumb[k * px + q] = b;
        qf[k] = quant_decode(a, qp[k]);
        qb[k] = quant_decode(b, qp[6 + k]);
    }
}
