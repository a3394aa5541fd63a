/*
 * synth_model.c - `ptlf synth --model quad9` (scene_builtin.h,
 * synth_run_model): the built-in scene as a profile 3 light field (spec
 * 1.1 §15). The scene is analytic, so the horizon is its exact shading
 * normal (scene_shade's cut) and the visibility its own self-shadowing
 * factor (scene_visibility), at the lights and at the VDIR directions.
 */
#define _POSIX_C_SOURCE 200809L
#include "scene_builtin.h"
#include "acquire_rig.h"
#include "atomic_file.h"
#include "camera_pass.h"
#include "diag.h"
#include "model_camera.h"
#include "vec3.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct model_job {
    const synth_rig *r;
    model_camera *mc;
    const model_vdir *vdir;
    uint32_t cam, nthreads;
    int measure; /* 1: the second pass, the error of the quantised model */
    uint8_t *chroma;
    uint16_t *depth;
    double *err_fit; /* per row */
    uint64_t *fg;
    int oom;
} model_job;

/* One foreground pixel; returns its squared fit error at the lights. */
static double model_pixel(model_job *jb, size_t q, const scene_hit *h,
                          const double d[3], double (*rgbs)[3], double *lum,
                          float *vl, float *vd)
{
    const synth_rig *r = jb->r;
    size_t px = (size_t)r->size * r->size;
    double v[3] = {-d[0], -d[1], -d[2]}, amax, nc[3], a[MODEL_K], e2 = 0;
    uint8_t ch[3];
    uint32_t l, k;
    amax = fmax(h->albedo[0], fmax(h->albedo[1], h->albedo[2]));
    for (k = 0; k < 3; k++) {
        ch[k] = (uint8_t)lround(255 * h->albedo[k] / amax);
        jb->chroma[k * px + q] = ch[k];
    }
    jb->depth[q] = rig_depth_code(h->t, r->near, r->far);
    for (l = 0; l < r->light_count; l++) {
        double lw[3];
        synth_camera_to_world(r, jb->cam, r->light[l], lw);
        normalize3(lw);
        scene_shade(h, lw, v, rgbs[l]);
        vl[l] = (float)scene_visibility(h, lw);
    }
    synth_project_lum((const double(*)[3])rgbs, r->light_count, ch, lum);
    for (k = 0; k < 3; k++) /* world -> camera frame */
        nc[k] = dot3(h->n, r->frame[jb->cam][k + 1]);
    normalize3(nc);
    for (k = 0; !jb->measure && jb->vdir && k < jb->vdir->count; k++) {
        double dw[3];
        synth_camera_to_world(r, jb->cam, jb->vdir->dir[k], dw);
        normalize3(dw);
        vd[k] = (float)scene_visibility(h, dw);
    }
    if (jb->measure) {
        model_camera_dequant(jb->mc, q, a);
    } else {
        model_camera_pixel(jb->mc, q, lum, vl, nc, jb->vdir ? vd : NULL, 1);
        for (k = 0; k < MODEL_K; k++)
            a[k] = model_camera_coef(jb->mc, q, (int)k);
    }
    for (l = 0; l < r->light_count; l++) {
        double b[MODEL_K], y = 0, e;
        const double *ld = r->light[l];
        if (!jb->mc->cfg->horizon || dot3(nc, ld) > 0) {
            model_quad9(ld, b);
            for (k = 0; k < MODEL_K; k++)
                y += a[k] * b[k];
            y = fmax(0, y * vl[l]);
        }
        e = y - lum[l];
        e2 += e * e;
    }
    return e2;
}

static void *model_rows(void *arg)
{
    cam_pass_worker *wk = arg;
    model_job *jb = wk->job;
    const synth_rig *r = jb->r;
    uint32_t n = r->light_count, size = r->size, row, i;
    size_t plane = (size_t)size * size;
    double (*rgbs)[3] = malloc(n * sizeof *rgbs), *lum = malloc(n * sizeof *lum);
    float *vl = malloc(n * sizeof *vl), *vd = malloc(2562 * sizeof *vd);
    if (!rgbs || !lum || !vl || !vd) {
        jb->oom = 1;
        goto out;
    }
    for (row = wk->tid; row < size; row += jb->nthreads) {
        double ef = 0;
        uint64_t fg = 0;
        for (i = 0; i < size; i++) {
            size_t q = (size_t)row * size + i;
            scene_hit h;
            double d[3];
            if (!synth_trace(r, jb->cam, q, &h, d)) {
                int k;
                for (k = 0; k < 3; k++)
                    jb->chroma[k * plane + q] = 0;
                jb->depth[q] = PTLF_DEPTH_NONE;
                continue;
            }
            fg++;
            ef += model_pixel(jb, q, &h, d, rgbs, lum, vl, vd);
        }
        jb->err_fit[row] = ef;
        jb->fg[row] = fg;
    }
out:
    free(rgbs);
    free(lum);
    free(vl);
    free(vd);
    return NULL;
}

int synth_run_model(const synth_config *cfg, const char *path,
                    synth_stats *st, char *err, size_t cap)
{
    synth_rig r;
    model_job jb;
    model_fit fit;
    model_vdir vdir;
    model_camera mc;
    ptlfw_model md;
    ptlfw_writer *w = NULL;
    ptlfw_light *lights = NULL;
    ptlfw_meta meta[4];
    char acq[1024], dir[4096];
    double t0 = now(), sum_f = 0, sum_q = 0;
    uint32_t c, row, size, i;
    size_t plane;
    int rc = -1;
    memset(st, 0, sizeof *st);
    memset(&jb, 0, sizeof jb);
    memset(&fit, 0, sizeof fit);
    memset(&vdir, 0, sizeof vdir);
    memset(&mc, 0, sizeof mc);
    if (cam_pass_check(cfg->threads, cfg->zstd_level, err, cap) != 0)
        return -1;
    if (synth_rig_init(&r, cfg, err, cap) != 0)
        return -1;
    if (atomic_file_check_dir(path, dir, sizeof dir, err, cap) != 0 ||
        model_fit_init(&fit, (const double(*)[3])r.light, r.light_count, err,
                       cap) != 0 ||
        (cfg->model.visibility &&
         model_vdir_init(&vdir, cfg->model.vis_dirs, err, cap) != 0) ||
        model_camera_init(&mc, &cfg->model, &fit, &vdir, r.size, r.size, err,
                          cap) != 0)
        goto out;
    size = r.size;
    plane = (size_t)size * size;
    jb.r = &r;
    jb.mc = &mc;
    jb.vdir = cfg->model.visibility ? &vdir : NULL;
    jb.nthreads = cam_pass_threads(cfg->threads, size);
    jb.chroma = malloc(3 * plane);
    jb.depth = malloc(plane * sizeof *jb.depth);
    jb.err_fit = calloc(size, sizeof *jb.err_fit);
    jb.fg = calloc(size, sizeof *jb.fg);
    lights = malloc(r.light_count * sizeof *lights);
    if (!jb.chroma || !jb.depth || !jb.err_fit || !jb.fg || !lights) {
        msg(err, cap, "out of memory");
        goto out;
    }
    for (i = 0; i < r.light_count; i++) { /* spec §15: every light used */
        lights[i] = r.lght[i];
        lights[i].use = 1;
    }
    {
        char fit[256];
        snprintf(fit, sizeof fit,
                 "QUAD9 fitted on the lit samples (ridge %g), horizon %s, "
                 "visibility %s (%u directions)",
                 MODEL_FIT_RIDGE, cfg->model.horizon ? "oct8" : "none",
                 cfg->model.visibility ? "bits" : "none", vdir.count);
        synth_metadata(&r, fit, acq, sizeof acq, meta);
    }
    memset(&md, 0, sizeof md);
    md.basis = 1;
    md.coef_count = MODEL_K;
    md.horizon = (uint8_t)cfg->model.horizon;
    md.visibility = (uint8_t)cfg->model.visibility;
    md.dir_count = vdir.count;
    md.dir_triangle_count = vdir.tri_count;
    md.dirs = (const int16_t(*)[3])vdir.q14;
    md.dir_triangles = (const uint16_t(*)[3])vdir.tri;
    w = cam_pass_open_model(path, r.cams, r.camera_count, lights,
                            r.light_count, &r.cam_sphere, meta, 4,
                            cfg->zstd_level, NULL, 0, &md, err, cap);
    if (!w)
        goto out;
    for (c = 0; c < r.camera_count; c++) {
        ptlfw_quan rec[MODEL_K];
        ptlfw_model_planes p;
        uint32_t sat = 0;
        int j;
        jb.cam = c;
        model_camera_clear(&mc);
        cam_pass_run(&jb, jb.nthreads, model_rows);
        if (jb.oom) {
            msg(err, cap, "out of memory");
            goto out;
        }
        for (row = 0; row < size; row++) {
            sum_f += jb.err_fit[row];
            st->foreground += jb.fg[row];
        }
        if (model_camera_quantise(&mc, &sat, err, cap) != 0)
            goto out;
        jb.measure = 1;
        cam_pass_run(&jb, jb.nthreads, model_rows);
        jb.measure = 0;
        for (row = 0; row < size; row++)
            sum_q += jb.err_fit[row];
        st->clamped_planes += sat;
        for (j = 0; j < MODEL_K; j++) {
            rec[j].scale_q24 = mc.qp[j].scale_q24;
            rec[j].bias = mc.qp[j].bias;
        }
        p.lumq = mc.lumq;
        p.chroma = jb.chroma;
        p.depth = jb.depth;
        p.hnrm = mc.hnrm;
        p.visb = mc.visb;
        if (ptlfw_set_quan(w, c, rec, err, cap) != 0 ||
            ptlfw_add_camera_model(w, &p, err, cap) != 0)
            goto out;
        if (cfg->progress)
            cfg->progress(cfg->user, 2, c + 1, r.camera_count);
    }
    rc = synth_finish(w, &r, size, sum_f, sum_q, t0, st, err, cap);
    w = NULL;
    if (rc != 0)
        goto out;
out:
    if (w)
        ptlfw_abort(w);
    free(jb.chroma);
    free(jb.depth);
    free(jb.err_fit);
    free(jb.fg);
    free(lights);
    model_camera_free(&mc);
    model_vdir_free(&vdir);
    model_fit_free(&fit);
    synth_rig_free(&r);
    return rc;
}
