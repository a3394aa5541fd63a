/*
 * synth.c - `ptlf synth` (scene_builtin.h): the built-in scene's rig, its
 * renders, the per-pixel fit and the acquisition as a light field.
 */
#define _POSIX_C_SOURCE 200809L
#include "scene_builtin.h"
#include "vec3.h"
#include "acquire_rig.h"
#include "atomic_file.h"
#include "camera_pass.h"
#include "diag.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quantize.h"

/* ---- The rig ---- */

void synth_config_default(synth_config *c)
{
    memset(c, 0, sizeof *c);
    c->cameras = 12;
    c->lights = 42;
    c->size = 64;
    c->zstd_level = 3;
    c->threads = 1;
    model_config_default(&c->model);
}

void synth_camera_to_world(const synth_rig *r, uint32_t c, const double in[3],
                           double out[3])
{
    rig_to_world((const double(*)[3])r->frame[c], in, out);
}

void synth_metadata(const synth_rig *r, const char *fit, char *acq, size_t cap,
                    ptlfw_meta meta[4])
{
    snprintf(acq, cap,
             "ptlf synth: %u cameras (icosphere level %d) at radius %.1f "
             "looking at the origin; %u directional lights per camera "
             "(icosphere level %d, camera frame); %ux%u parabolic images, "
             "extent %.5f; depth bracket %.5f..%.5f; analytic relief sphere "
             "r=%.2f relief %.3f, Lambert kd %.2f + Blinn-Phong ks %.2f "
             "n %.0f, horizon self-shadowing; %s",
             r->camera_count, r->cam_sphere.level, SYNTH_CAMERA_RADIUS,
             r->light_count, r->light_sphere.level, r->size, r->size, r->extent,
             r->near, r->far, SCENE_RADIUS, SCENE_RELIEF, SCENE_KD, SCENE_KS,
             SCENE_SHININESS, fit);
    meta[0].key = "producer";
    meta[0].value = (const uint8_t *)"ptlf synth";
    meta[1].key = "object";
    meta[1].value = (const uint8_t *)"builtin-relief-sphere";
    meta[2].key = "units";
    meta[2].value = (const uint8_t *)"unit";
    meta[3].key = "acquisition";
    meta[3].value = (const uint8_t *)acq;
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

int synth_trace(const synth_rig *r, uint32_t c, size_t q, scene_hit *h,
                double d[3])
{
    return trace(r, c, q, h, d);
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
void synth_project_lum(const double (*rgb)[3], uint32_t n,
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
    synth_project_lum((const double(*)[3])rgbs, r->light_count, chroma, lum);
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
            synth_project_lum((const double(*)[3])rgbs, r->light_count, chroma, lum);
            ptm_relit_apply(&r->relit, lum, front, back, work);
        }
    }
    if (t)
        *t = h.t;
    return 1;
}

static void *work(void *arg)
{
    cam_pass_worker *wk = arg;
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


/* After the last camera (both synth paths): finish the file, then the
 * sizes and fit errors in st. 0, or -1 with the writer's message (the
 * writer is gone either way). */
int synth_finish(ptlfw_writer *w, const synth_rig *r, uint32_t size,
                 double sum_f, double sum_q, double t0, synth_stats *st,
                 char *err, size_t cap)
{
    st->file_size = ptlfw_bytes_written(w);
    if (ptlfw_finish(w, err, cap) != 0)
        return -1;
    st->cameras = r->camera_count;
    st->lights = r->light_count;
    st->size = size;
    st->pixels = (uint64_t)r->camera_count * size * size;
    if (st->foreground) {
        double cnt = (double)st->foreground * r->light_count;
        st->rms_fit = sqrt(sum_f / cnt) * 255;
        st->rms_quant = sqrt(sum_q / cnt) * 255;
    }
    st->seconds = now() - t0;
    return 0;
}

int synth_run(const synth_config *cfg, const char *path, synth_stats *st,
              char *err, size_t cap)
{
    synth_rig r;
    cam_job jb;
    ptlfw_writer *w = NULL;
    ptlfw_meta meta[4];
    char acq[1024], dir[4096];
    double t0 = now(), sum_f = 0, sum_q = 0;
    uint32_t c, row, size;
    size_t plane;
    int rc = -1;
    if (cfg->model.kind == MODEL_QUAD9)
        return synth_run_model(cfg, path, st, err, cap);
    memset(st, 0, sizeof *st);
    memset(&jb, 0, sizeof jb);
    if (cam_pass_check(cfg->threads, cfg->zstd_level, err, cap) != 0)
        return -1;
    if (synth_rig_init(&r, cfg, err, cap) != 0)
        return -1;
    if (atomic_file_check_dir(path, dir, sizeof dir, err, cap) != 0)
        goto out;
    size = r.size;
    plane = (size_t)size * size;
    jb.r = &r;
    jb.nthreads = cam_pass_threads(cfg->threads, size);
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
        jb.cam = c;
        jb.pass = 1;
        cam_pass_run(&jb, jb.nthreads, work);
        if (jb.oom) {
            msg(err, cap, "out of memory");
            goto out;
        }
        for (row = 0; row < size; row++)
            if (jb.maxc[row] > st->max_coef)
                st->max_coef = jb.maxc[row];
        st->clamped_planes += cam_pass_choose(
            (const quant_range(*)[12])jb.range, size, &r.cams[c]);
        if (cfg->progress)
            cfg->progress(cfg->user, 1, c + 1, r.camera_count);
    }

    /* The writer: global chunks now, cameras as they come. */
    {
        char fit[256];
        snprintf(fit, sizeof fit,
                 "front/back PTMs by one censored least-squares fit of the "
                 "blended, clamped model (seam margin %.2f at weight %.2f, "
                 "ridge %g), tau %.3f",
                 PTM_FIT_SEAM_MARGIN, PTM_RELIT_SEAM_WEIGHT, r.relit.ridge, r.tau);
        synth_metadata(&r, fit, acq, sizeof acq, meta);
    }
    w = cam_pass_open(path, r.cams, r.camera_count, r.tau_q14, r.lght,
                      r.light_count, &r.cam_sphere, meta, 4, cfg->zstd_level,
                      err, cap);
    if (!w)
        goto out;

    /* Pass 2: fit again, quantise, hand over, measure. */
    for (c = 0; c < r.camera_count; c++) {
        jb.cam = c;
        jb.pass = 2;
        cam_pass_params(&r.cams[c], jb.qp);
        cam_pass_run(&jb, jb.nthreads, work);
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
    rc = synth_finish(w, &r, size, sum_f, sum_q, t0, st, err, cap);
    w = NULL;
    if (rc != 0)
        goto out;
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
