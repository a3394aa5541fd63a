/*
 * view_setup.c - see view_setup.h.
 */
#include "view_setup.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void view_params_default(view_params *v)
{
    memset(v, 0, sizeof *v);
    v->eye[1] = 0.4;
    v->eye[2] = 3.2;
    v->up[1] = 1;
    v->light[0] = 0.4;
    v->light[1] = 0.6;
    v->light[2] = 0.7;
    v->fov_deg = 40;
    v->width = v->height = 256;
    v->background[0] = v->background[1] = v->background[2] =
        VIEW_BACKGROUND_DEFAULT;
}

void view_rotate_y(const double p[3], double a, double out[3])
{
    double x = p[0] * cos(a) + p[2] * sin(a);
    double z = -p[0] * sin(a) + p[2] * cos(a);
    out[0] = x;
    out[1] = p[1];
    out[2] = z;
}

static int q16(double x, int32_t *o)
{
    if (!(fabs(x) < 63.99))
        return -1;
    *o = (int32_t)lround(x * 65536.0);
    return 0;
}

int view_to_runtime(const view_params *in, ptlf_view *out, char *err,
                    size_t cap)
{
    double ln = sqrt(in->light[0] * in->light[0] + in->light[1] * in->light[1] +
                     in->light[2] * in->light[2]);
    int k;
    memset(out, 0, sizeof *out);
    for (k = 0; k < 3; k++)
        if (q16(in->eye[k], &out->eye_q16[k]) || q16(in->target[k], &out->target_q16[k]) ||
            q16(in->up[k], &out->up_q16[k])) {
            snprintf(err, cap, "eye, target and up must lie within 64 units");
            return -1;
        }
    if (!(ln > 1e-9)) {
        snprintf(err, cap, "the light direction is zero");
        return -1;
    }
    for (k = 0; k < 3; k++) {
        out->light_q16[k] = (int32_t)lround(in->light[k] / ln * 16777216.0);
        out->background[k] = in->background[k];
    }
    {
        /* the runtime takes half angles whose tangents lie in [0.01, 100],
         * vertically and horizontally (width / height times the first) */
        double t = tan(in->fov_deg * M_PI / 360);
        double th = in->height ? t * in->width / in->height : t;
        if (!(t >= 0.01 && t <= 100) || !(th <= 100)) {
            snprintf(err, cap,
                     "field of view %.1f degrees at %ux%u: the tangents of the "
                     "half angles are %.3g vertically and %.3g horizontally, "
                     "and must lie in 0.01..100",
                     in->fov_deg, in->width, in->height, t, th);
            return -1;
        }
        out->tan_half_fov_q16 = (uint32_t)lround(t * 65536);
    }
    out->width = in->width;
    out->height = in->height;
    return 0;
}

int view_relight_camera(const ptlf_camera *cam, const ptlf_planes *pl,
                        int has_back, uint16_t tau_q14, const double l[3],
                        uint8_t *rgb)
{
    ptlf_relight_setup s;
    int32_t q[3];
    int k;
    for (k = 0; k < 3; k++)
        q[k] = (int32_t)lround(l[k] * 65536);
    if (ptlf_relight_prepare(cam, has_back, tau_q14, q, &s) != PTLF_OK)
        return -1;
    return ptlf_relight_rows(&s, pl, 0, cam->height, PTLF_RGB888, rgb,
                             3 * (size_t)cam->width) == PTLF_OK
               ? 0
               : -1;
}
