/*
 * acquire_setup.c - `ptlf encode`'s settings and rig (acquire.h): the
 * configuration's defaults, camera and light records, the renderer
 * options, and the model the fit is measured against.
 */
#define _POSIX_C_SOURCE 200809L
#include "acquire.h"
#include "diag.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void acquire_config_default(acquire_config *c)
{
    memset(c, 0, sizeof *c);
    c->cameras = 12;
    c->lights = 42;
    c->size = 256;
    c->zstd_level = 3;
    c->threads = 1;
    c->camera_radius = ACQ_CAMERA_RADIUS;
    c->tau = ACQ_TAU;
    c->seam_margin = PTM_FIT_SEAM_MARGIN;
    gl_ptm_options_default(&c->gl);
    c->gl.shadow_size = 0;
    model_config_default(&c->model);
}

void acq_rig_free(acq_rig *r)
{
    icosphere_free(&r->cam_sphere);
    free(r->cams);
    free(r->frame);
    free(r->light);
    free(r->lght);
    ptm_hemi_free(&r->fit);
    ptm_relit_free(&r->relit);
    memset(r, 0, sizeof *r);
}

double acq_object_radius(const mesh *m)
{
    double rad = 0;
    uint32_t i;
    for (i = 0; i < m->vertex_count; i++)
        rad = fmax(rad, sqrt((double)m->pos[i][0] * m->pos[i][0] +
                             (double)m->pos[i][1] * m->pos[i][1] +
                             (double)m->pos[i][2] * m->pos[i][2]));
    return rad * 1.0001 + 1e-6;
}

gl_ptm_options acq_render_options(const acquire_config *c)
{
    gl_ptm_options o = c->gl;
    if (!o.shadow_size)
        o.shadow_size = c->size < 256 ? 256 : (c->size > 2048 ? 2048 : c->size);
    return o;
}

int acq_rig_init(acq_rig *r, const acquire_config *c, double object_radius,
                 char *err, size_t cap)
{
    int lc = icosphere_level_for_count(c->cameras);
    uint32_t i, n;
    char sub[512];
    double (*in)[3] = NULL;
    icosphere ls;
    memset(r, 0, sizeof *r);
    memset(&ls, 0, sizeof ls);
    if (lc < 0 || lc > 3) {
        msg(err, cap, "%u cameras: must be 12, 42, 162 or 642 (icosphere "
                      "levels 0..3)", c->cameras);
        return -1;
    }
    if (c->size < 8 || c->size > 4096) {
        msg(err, cap, "image size %u: must be 8 .. 4096", c->size);
        return -1;
    }
    if (!(object_radius > 0) || !(c->camera_radius > object_radius * 1.05)) {
        msg(err, cap, "camera radius %g must exceed the object's radius %g",
            c->camera_radius, object_radius);
        return -1;
    }
    if (!(c->tau >= 0 && c->tau < 1) || !(c->seam_margin >= 0 && c->seam_margin < 1)) {
        msg(err, cap, "tau and seam margin must be in [0, 1)");
        return -1;
    }
    if (c->light_list) {
        n = c->light_list_count;
        in = (double(*)[3])c->light_list;
        if (n < 1 || n > 65536) {
            msg(err, cap, "%u lights: must be 1 .. 65536", n);
            return -1;
        }
    } else {
        int ll = icosphere_level_for_count(c->lights);
        if (ll < 0 || ll > 2) {
            msg(err, cap, "%u lights: must be 12, 42 or 162 (icosphere "
                          "levels 0..2), or a list (--lights-file)", c->lights);
            return -1;
        }
        if (icosphere_build(ll, &ls) != 0) {
            msg(err, cap, "out of memory");
            return -1;
        }
        n = ls.vertex_count;
        in = ls.v;
    }
    if (icosphere_build(lc, &r->cam_sphere) != 0) {
        icosphere_free(&ls);
        msg(err, cap, "out of memory");
        return -1;
    }
    r->camera_count = r->cam_sphere.vertex_count;
    r->light_count = n;
    r->size = c->size;
    r->camera_radius = c->camera_radius;
    r->object_radius = object_radius;
    r->cams = calloc(r->camera_count, sizeof *r->cams);
    r->frame = calloc(r->camera_count, sizeof *r->frame);
    r->light = calloc(n, sizeof *r->light);
    r->lght = calloc(n, sizeof *r->lght);
    if (!r->cams || !r->frame || !r->light || !r->lght) {
        icosphere_free(&ls);
        msg(err, cap, "out of memory");
        goto fail;
    }
    if (rig_lights_q14((const double(*)[3])in, n, r->lght, r->light) != 0) {
        icosphere_free(&ls);
        msg(err, cap, "a light direction is zero");
        goto fail;
    }
    icosphere_free(&ls);
    if (ptm_hemi_init(&r->fit, (const double(*)[3])r->light, n, c->seam_margin,
                      sub, sizeof sub) != 0) {
        uint32_t nf = 0, nb = 0;
        for (i = 0; i < n; i++) {
            nf += r->light[i][2] >= -c->seam_margin;
            nb += r->light[i][2] <= c->seam_margin;
        }
        if (nf < 6 || nb < 6)
            msg(err, cap, "too few lights per hemisphere: %u lights, %u in "
                          "the front fit and %u in the back fit (lights with "
                          "|lz| < %.2f count for both); each fit needs at "
                          "least 6 well-spread lights", n, nf, nb,
                c->seam_margin);
        else
            msg(err, cap, "%u lights (%u front, %u back): %s", n, nf, nb, sub);
        goto fail;
    }
    r->tau_q14 = (uint16_t)lround(c->tau * 16384);
    r->tau = r->tau_q14 / 16384.0;
    if (ptm_relit_init(&r->relit, (const double(*)[3])r->light, n, r->tau,
                       c->seam_margin, PTM_RELIT_SEAM_WEIGHT, sub,
                       sizeof sub) != 0) {
        msg(err, cap, "%u lights: %s", n, sub);
        goto fail;
    }
    for (i = 0; i < n; i++)
        r->lght[i].use = r->relit.use[i];
    r->extent = rig_extent(object_radius, r->camera_radius, RIG_FILL);
    rig_depth_bracket(object_radius, r->camera_radius, &r->near, &r->far);
    for (i = 0; i < r->camera_count; i++)
        rig_camera_record(&r->cams[i], r->cam_sphere.v[i], r->camera_radius, r->extent,
                          r->size, r->near, r->far, r->frame[i]);
    return 0;
fail:
    acq_rig_free(r);
    return -1;
}

void acq_rig_view(const acq_rig *r, uint32_t c, gl_view *v)
{
    int a, k;
    memset(v, 0, sizeof *v);
    v->projection = GL_VIEW_PARABOLIC;
    for (a = 0; a < 3; a++) {
        v->centre[a] = r->frame[c][0][a];
        for (k = 0; k < 3; k++)
            v->axis[k][a] = r->frame[c][1 + k][a];
    }
    v->extent = r->extent;
    v->near = r->near;
    v->far = r->far;
    v->width = v->height = r->size;
}

void acq_rig_light_world(const acq_rig *r, uint32_t c, uint32_t i,
                         double w[3])
{
    rig_to_world((const double(*)[3])r->frame[c], r->light[i], w);
}

double acq_model_lum(double tau, double lx, double ly, double lz,
                     const double cf[6], const double cb[6])
{
    double f = ptm_eval(cf, lx, ly), b = ptm_eval(cb, lx, ly), a;
    if (lz >= tau && (tau > 0 || lz >= 0))
        a = 0;
    else if ((tau > 0 && lz <= -tau) || (tau == 0 && lz < 0))
        a = 1;
    else
        a = (tau - lz) / (2 * tau);
    f = (1 - a) * f + a * b;
    return f > 0 ? f : 0;
}
