/*
 * acquire.c - see acquire.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "acquire.h"
#include "atomic_file.h"
#include "diag.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "part_file.h"
#include "acquire_model.h"
#include "camera_pass.h"
#include "gl_context.h"
#include "quantize.h"

#define LUMA(r, g, b) (0.299 * (r) + 0.587 * (g) + 0.114 * (b))
#define MAX_THREADS CAM_PASS_MAX_THREADS


/* ---- Per-camera CPU work ---- */

/* Phase 1 (fit): per pixel the chromaticity bytes, depth code, the twelve
 * coefficients (float planes) and their ranges; background pixels get
 * their final bytes here. Phase 2 (quantise): codes of the coefficients
 * with the camera's parameters, and the error sums. */
typedef struct cam_work {
    const acq_rig *r;
    int phase;
    uint32_t nthreads;
    const float *dist, *chroma, *lum; /* from the renderer */
    const uint8_t *ray_ok;
    float *coef;                      /* 12 planes: front a0..a5, back a0..a5 */
    float *factor;                    /* luminance scale of the chroma bytes */
    quant_range (*range)[12];         /* per thread */
    quant_param qp[12];
    uint8_t *lumf, *lumb, *chrm;
    uint16_t *depth;
    double err_fit[MAX_THREADS], err_q[MAX_THREADS];
    uint64_t fg[MAX_THREADS], fg_err[MAX_THREADS];
    int oom;
    acq_model *am;   /* profile 3, or NULL */
    int b;           /* its render buffer */
    uint32_t c;      /* the camera */
} cam_work;

static void fit_pixel(cam_work *w, size_t q, double *lum, uint32_t tid,
                      double *ef, int measure)
{
    const acq_rig *r = w->r;
    size_t px = (size_t)r->size * r->size;
    uint32_t n = r->light_count, l;
    double c[3], m, ych, f, cf[6], cb[6];
    uint8_t ch[3];
    int k;
    for (k = 0; k < 3; k++)
        c[k] = w->chroma[k * px + q];
    m = fmax(c[0], fmax(c[1], c[2]));
    for (k = 0; k < 3; k++) {
        double b = m > 0 ? floor(255 * c[k] / m + 0.5) : 0;
        ch[k] = (uint8_t)(b < 0 ? 0 : (b > 255 ? 255 : b));
        w->chrm[k * px + q] = ch[k];
    }
    w->depth[q] = rig_depth_code(w->dist[q], r->near, r->far);
    /* colour = L * C = L' * chroma bytes / 255 (spec §9.4) */
    ych = LUMA(ch[0], ch[1], ch[2]) / 255.0;
    f = ych > 0 ? LUMA(c[0], c[1], c[2]) / ych : 0;
    w->factor[q] = (float)f;
    for (l = 0; l < n; l++)
        lum[l] = w->lum[l * px + q] * (double)w->factor[q];
    if (w->am) { /* profile 3 */
        acq_model_pixel(w->am, w->b, r, w->c, q, lum, ef, measure);
        return;
    }
    ptm_relit_apply(&r->relit, lum, cf, cb, lum + n);
    for (k = 0; k < 6; k++) {
        float a = (float)cf[k], b = (float)cb[k];
        w->coef[k * px + q] = a;
        w->coef[(6 + k) * px + q] = b;
        quant_range_add(&w->range[tid][k], a);
        quant_range_add(&w->range[tid][6 + k], b);
    }
    for (l = 0; measure && l < n; l++) {
        const double *d = r->light[l];
        double e = acq_model_lum(r->tau, d[0], d[1], d[2], cf, cb) - lum[l];
        *ef += e * e;
    }
}

static void quantise_pixel(cam_work *w, size_t q, double *lum, double *eq,
                           int measure)
{
    const acq_rig *r = w->r;
    size_t px = (size_t)r->size * r->size;
    uint32_t n = r->light_count, l;
    double cf[6], cb[6], qf[6], qb[6];
    int k;
    if (w->am) { /* profile 3: only the error of the quantised model */
        if (measure) {
            for (l = 0; l < n; l++)
                lum[l] = w->lum[l * px + q] * (double)w->factor[q];
            acq_model_measure(w->am, w->b, r, w->c, q, lum, eq);
        }
        return;
    }
    for (k = 0; k < 6; k++) {
        cf[k] = w->coef[k * px + q];
        cb[k] = w->coef[(6 + k) * px + q];
    }
    rig_quantise_pixel(cf, cb, w->qp, w->lumf, w->lumb, px, q, qf, qb);
    for (l = 0; measure && l < n; l++) {
        const double *d = r->light[l];
        double e = acq_model_lum(r->tau, d[0], d[1], d[2], qf, qb) -
                   w->lum[l * px + q] * (double)w->factor[q];
        *eq += e * e;
    }
    (void)lum;
}

static void *work_rows(void *arg)
{
    cam_pass_worker *wk = arg;
    cam_work *w = wk->job;
    const acq_rig *r = w->r;
    uint32_t size = r->size, row, i;
    size_t px = (size_t)size * size;
    /* luminances, then the relit fit's work space (2 per row) */
    double *lum = malloc((r->light_count + 2 * (size_t)r->relit.rows) *
                         sizeof *lum), e = 0;
    uint64_t fg = 0, fg_err = 0;
    int k;
    if (!lum) {
        w->oom = 1;
        return NULL;
    }
    if (w->phase == 1)
        for (k = 0; k < 12; k++)
            quant_range_init(&w->range[wk->tid][k]);
    for (row = wk->tid; row < size; row += w->nthreads)
        for (i = 0; i < size; i++) {
            size_t q = (size_t)row * size + i;
            if (!(w->dist[q] > 0) || !w->ray_ok[q]) {
                if (w->phase == 1)
                    rig_background_pixel(w->lumf, w->lumb, w->chrm, w->depth,
                                         px, q);
                continue;
            }
            fg++;
            {
                /* the error statistics on a quarter of the pixels, a
                 * regular lattice: they cost as much as the fit itself */
                int measure = ((i ^ row) & 3) == 0;
                fg_err += (uint64_t)measure;
                if (w->phase == 1)
                    fit_pixel(w, q, lum, wk->tid, &e, measure);
                else
                    quantise_pixel(w, q, lum, &e, measure);
            }
        }
    if (w->phase == 1) {
        w->err_fit[wk->tid] = e;
        w->fg[wk->tid] = fg;
        w->fg_err[wk->tid] = fg_err;
    } else {
        w->err_q[wk->tid] = e;
    }
    free(lum);
    return NULL;
}

static void run_rows(cam_work *w, int phase)
{
    w->phase = phase;
    cam_pass_run(w, w->nthreads, work_rows);
}

/* Render camera c: geometry and all lights (and profile 3's normal and
 * visibility passes into am's buffer b). */
static int render_camera(gl_ptm *g, const acq_rig *r, uint32_t c,
                         double (*lw)[3], float *dist, float *chroma,
                         float *lum, acq_model *am, int b, double *t_vis,
                         char *err, size_t cap)
{
    gl_view v;
    uint32_t i;
    acq_rig_view(r, c, &v);
    for (i = 0; i < r->light_count; i++)
        acq_rig_light_world(r, c, i, lw[i]);
    if (gl_ptm_set_view(g, &v, err, cap) != 0 ||
        gl_ptm_read_geometry(g, dist, chroma, NULL, err, cap) != 0 ||
        (am ? gl_ptm_luminance_visibility(g, (const double(*)[3])lw,
                                          r->light_count, lum, am->vis_l[b],
                                          err, cap)
            : gl_ptm_luminance(g, (const double(*)[3])lw, r->light_count, lum,
                               err, cap)) != 0)
        return -1;
    if (am && acq_model_render(g, am, b, r, c, (const double(*)[3])lw, t_vis,
                               err, cap) != 0)
        return -1;
    return 0;
}



/* ---- The acquisition ---- */

/* The CPU side of one camera, after its rendering: fit, quantisation
 * parameters, quantisation, then the writer (the planes, and the record
 * with its scales and biases). It runs in its own thread while the main
 * thread renders the next camera (llvmpipe leaves about a core idle: its
 * vertex stage is single-threaded), so the stage times it books overlap
 * the rendering. One job at a time, cameras in order. */
typedef struct cam_job {
    acq_rig *r;
    cam_work *w;
    ptlfw_writer *wr;
    acquire_stats *st;
    size_t px;
    uint32_t c;
    double sum_f, sum_q;
    uint64_t n_err;
    int rc;
    char err[2048];
} cam_job;

static void *camera_cpu(void *arg)
{
    cam_job *j = arg;
    cam_work *w = j->w;
    acquire_stats *st = j->st;
    uint32_t th, c = j->c;
    double t;
    j->rc = -1;
    t = now();
    if (w->am)
        model_camera_clear(&w->am->mc);
    run_rows(w, 1);
    if (w->oom) {
        msg(j->err, sizeof j->err, "out of memory");
        return NULL;
    }
    st->t_fit += now() - t;
    if (w->am) { /* profile 3: quantise and write */
        uint32_t sat = 0;
        for (th = 0; th < w->nthreads; th++) {
            j->sum_f += w->err_fit[th];
            st->foreground += w->fg[th];
            j->n_err += w->fg_err[th];
        }
        t = now();
        if (model_camera_quantise(&w->am->mc, &sat, j->err, sizeof j->err))
            return NULL;
        run_rows(w, 2);
        for (th = 0; th < w->nthreads; th++)
            j->sum_q += w->err_q[th];
        st->clamped_planes += sat;
        st->t_quant += now() - t;
        t = now();
        if (acq_model_write(w->am, j->wr, c, w->chrm, w->depth, j->err,
                            sizeof j->err) != 0)
            return NULL;
        st->t_writer += now() - t;
        st->raw_bytes += (3 + 2 + MODEL_K) * j->px +
                         (w->am->mc.hnrm ? 2 * j->px : 0) + w->am->mc.visb_size;
        j->rc = 0;
        return NULL;
    }
    t = now();
    st->clamped_planes += cam_pass_choose((const quant_range(*)[12])w->range,
                                          w->nthreads, &j->r->cams[c]);
    for (th = 0; th < w->nthreads; th++) {
        j->sum_f += w->err_fit[th];
        st->foreground += w->fg[th];
        j->n_err += w->fg_err[th];
    }
    cam_pass_params(&j->r->cams[c], w->qp);
    run_rows(w, 2);
    if (w->oom) {
        msg(j->err, sizeof j->err, "out of memory");
        return NULL;
    }
    for (th = 0; th < w->nthreads; th++)
        j->sum_q += w->err_q[th];
    st->t_quant += now() - t;
    t = now();
    if (ptlfw_set_camera(j->wr, c, &j->r->cams[c], j->err, sizeof j->err) ||
        ptlfw_add_camera(j->wr, w->lumf, w->lumb, w->chrm, w->depth, j->err,
                         sizeof j->err)) {
        st->t_writer += now() - t;
        return NULL;
    }
    st->t_writer += now() - t;
    st->raw_bytes += 17 * j->px;
    j->rc = 0;
    return NULL;
}

/* A camera outside the part: 1x1, background, scales 1 and biases 0
 * (spec §6.6); the rig's geometry stays. */
static void placeholder_record(ptlf_camera *cam)
{
    int k;
    cam->width = cam->height = 1;
    for (k = 0; k < 6; k++) {
        cam->scale_q24[0][k] = cam->scale_q24[1][k] = 1;
        cam->bias[0][k] = cam->bias[1][k] = 0;
    }
}

static int put_placeholder(ptlfw_writer *wr, char *err, size_t cap)
{
    static const uint8_t zero[6] = {0};
    static const uint16_t bg = 0xFFFF;
    return ptlfw_add_camera(wr, zero, zero, zero, &bg, err, cap);
}

/* The existing destination, when it already is this part and verifies:
 * 1 (keep it); 0 (make it), with why in err when it is there. */
static int part_exists(const char *path, const part_info *want, char *why,
                       size_t cap)
{
    part_file f;
    char e[2048], d[1024];
    if (access(path, F_OK) != 0)
        return 0;
    if (part_file_open(&f, path, e, sizeof e) != 0) {
        msg(why, cap, "%s", e);
        return 0;
    }
    if (part_info_differs(&f.part, want, d, sizeof d)) {
        msg(why, cap, "%s: a part of another encode (its %s)", path, d);
    } else if (f.part.first != want->first || f.part.end != want->end) {
        msg(why, cap, "%s: holds cameras %u..%u, this part is %u..%u", path,
            f.part.first, f.part.end - 1, want->first, want->end - 1);
    } else if (part_file_verify(&f, e, sizeof e) != 0) {
        msg(why, cap, "%s", e);
    } else {
        part_file_close(&f);
        return 1;
    }
    part_file_close(&f);
    return 0;
}

int acquire_run(const mesh *m, const material *mat, const acquire_config *cfg,
                const char *path, acquire_stats *st, char *err, size_t cap)
{
    acq_rig r;
    gl_context ctx;
    gl_ptm *g = NULL;
    gl_ptm_options go;
    acq_model am, *amp = NULL;
    ptlfw_light *lights3 = NULL;
    cam_work w;
    cam_job job;
    pthread_t job_thread;
    int job_running = 0;
    ptlfw_writer *wr = NULL;
    ptlfw_meta meta[6];
    ptlfw_extra extra;
    part_info part;
    ptlf_camera *desc_cams = NULL;
    uint8_t part_bytes[PART_FIXED_SIZE + 2 * PART_TEXT_MAX];
    char acq[2048], norm[256], dir[4096];
    /* renderer output, double-buffered: camera c+1 renders while the job
     * works on camera c */
    float *dist[2] = {NULL, NULL}, *chroma[2] = {NULL, NULL}, *lum[2] = {NULL, NULL};
    uint8_t *ray_ok = NULL, *planes = NULL;
    double (*lw)[3] = NULL, t0 = now(), t;
    uint32_t c, size, i, j, nmeta, first, end;
    size_t px, rec; /* pixels; bytes of a camera's planes in memory */
    int rc = -1, have_ctx = 0, b;
    memset(st, 0, sizeof *st);
    memset(&w, 0, sizeof w);
    memset(&job, 0, sizeof job);
    if (cam_pass_check(cfg->threads, cfg->zstd_level, err, cap) != 0)
        return -1;
    if (acq_rig_init(&r, cfg, acq_object_radius(m), err, cap) != 0)
        return -1;
    memset(&am, 0, sizeof am);
    if (cfg->model.kind == MODEL_QUAD9) {
        if (acq_model_init(&am, &cfg->model, &r, err, cap) != 0)
            goto out;
        amp = &am;
        /* spec §15: every light is used (in the one, front, fit) */
        lights3 = malloc(r.light_count * sizeof *lights3);
        if (!lights3) {
            msg(err, cap, "out of memory");
            goto out;
        }
        for (i = 0; i < r.light_count; i++) {
            lights3[i] = r.lght[i];
            lights3[i].use = 1;
        }
    }
    first = cfg->part_end ? cfg->part_first : 0;
    end = cfg->part_end ? cfg->part_end : r.camera_count;
    if (first >= end || end > r.camera_count) {
        msg(err, cap, "cameras %u..%u: the rig has cameras 0..%u", first,
            end - 1, r.camera_count - 1);
        goto out;
    }
    if (atomic_file_check_dir(path, dir, sizeof dir, err, cap) != 0)
        goto out;
    size = r.size;
    px = (size_t)size * size;
    w.r = &r;
    w.nthreads = cam_pass_threads(cfg->threads, size);
    for (b = 0; b < 2; b++) {
        dist[b] = malloc(px * sizeof *dist[b]);
        chroma[b] = malloc(3 * px * sizeof *chroma[b]);
        lum[b] = malloc((size_t)r.light_count * px * sizeof *lum[b]);
    }
    ray_ok = malloc(px);
    lw = malloc(r.light_count * sizeof *lw);
    w.range = malloc(w.nthreads * sizeof *w.range);
    w.coef = malloc(12 * px * sizeof *w.coef);
    w.factor = malloc(px * sizeof *w.factor);
    rec = ((15 * px + 1) & ~(size_t)1) + 2 * px; /* depth 2-aligned */
    planes = malloc(rec);
    desc_cams = malloc(r.camera_count * sizeof *desc_cams);
    if (!dist[0] || !dist[1] || !chroma[0] || !chroma[1] || !lum[0] ||
        !lum[1] || !ray_ok || !lw || !w.range || !w.coef || !w.factor ||
        !planes || !desc_cams) {
        msg(err, cap, "out of memory (%ux%u, %u lights)", size, size,
            r.light_count);
        goto out;
    }
    /* the four planes of a camera, back to back */
    w.lumf = planes;
    w.lumb = planes + 6 * px;
    w.chrm = planes + 12 * px;
    w.depth = (uint16_t *)(void *)(planes + ((15 * px + 1) & ~(size_t)1));
    for (j = 0; j < size; j++)
        for (i = 0; i < size; i++) {
            double d[3];
            ray_ok[(size_t)j * size + i] =
                (uint8_t)rig_parabolic_ray(r.extent, size, size, i, j, d);
        }
    w.ray_ok = ray_ok;
    job.r = &r;
    job.w = &w;
    job.st = st;
    job.px = px;
    w.am = amp;

    if (gl_context_init(&ctx, cfg->threads, err, cap) != 0)
        goto out;
    have_ctx = 1;
    go = acq_render_options(cfg);
    if (cfg->part_end) {
        char why[2048];
        acq_part_identity(m, mat, cfg, ctx.renderer, &part);
        part.first = first;
        part.end = end;
        part.index = cfg->part_index;
        part.count = cfg->part_count;
        part.width = part.height = size;
        why[0] = 0;
        if (cfg->resume && part_exists(path, &part, why, sizeof why)) {
            st->skipped = 1;
            st->cameras = r.camera_count;
            rc = 0;
            goto out;
        }
        if (why[0]) /* say why it is made again */
            msg(st->note, sizeof st->note, "%s", why);
        extra.type = PTLF_CHUNK_PART;
        extra.data = part_bytes;
        extra.len = part_chunk_encode(&part, part_bytes, sizeof part_bytes);
        if (!extra.len) {
            msg(err, cap, "internal error: part chunk too large");
            goto out;
        }
    }
    g = gl_ptm_create(m, mat, &go, err, cap);
    if (!g)
        goto out;
    st->t_setup = now() - t0;

    /* The writer: global chunks now (the camera records at finish),
     * cameras as they come. */
    snprintf(norm, sizeof norm,
             "p_normalised = (p_file - (%.9g, %.9g, %.9g)) * %.9g",
             m->centre[0], m->centre[1], m->centre[2], m->scale);
    snprintf(acq, sizeof acq,
             "ptlf encode: %u cameras (icosphere level %d) at radius "
             "%.3f looking at the origin; %u directional lights per "
             "camera (camera frame); %ux%u parabolic images, extent "
             "%.5f; depth bracket %.5f..%.5f; 3D PTM renderer (OpenGL "
             "4.5 llvmpipe): per-pixel tangent frames, "
             "specular correction %s (n %.0f), shadow maps %s (%u); "
             "front/back PTMs by one censored least-squares fit of "
             "the blended, clamped model (seam margin %.2f at weight "
             "%.2f, ridge %g), tau %.3f; per-camera plane "
             "quantisation; UVs %s, "
             "texture scale %g",
             r.camera_count, r.cam_sphere.level, r.camera_radius, r.light_count,
             size, size, r.extent, r.near, r.far,
             go.specular ? "on" : "off", go.exponent,
             go.shadows ? "on" : "off", go.shadow_size,
             cfg->seam_margin, PTM_RELIT_SEAM_WEIGHT, r.relit.ridge,
             r.tau, m->uv_mode, go.uv_scale);
    nmeta = 0;
    meta[nmeta].key = "producer";
    meta[nmeta++].value = (const uint8_t *)"ptlf encode";
    meta[nmeta].key = "object";
    meta[nmeta++].value =
        (const uint8_t *)(cfg->object ? cfg->object : "builtin-torus");
    meta[nmeta].key = "units";
    meta[nmeta++].value = (const uint8_t *)"normalised (see x-mesh-transform)";
    meta[nmeta].key = "acquisition";
    meta[nmeta++].value = (const uint8_t *)acq;
    meta[nmeta].key = "x-mesh-transform";
    meta[nmeta++].value = (const uint8_t *)norm;
    if (cfg->source) {
        meta[nmeta].key = "source";
        meta[nmeta++].value = (const uint8_t *)cfg->source;
    }
    memcpy(desc_cams, r.cams, r.camera_count * sizeof *desc_cams);
    for (c = 0; c < r.camera_count; c++)
        if (c < first || c >= end)
            placeholder_record(&desc_cams[c]);
    t = now();
    if (amp)
        wr = cam_pass_open_model(path, desc_cams, r.camera_count, lights3,
                                 r.light_count, &r.cam_sphere, meta, nmeta,
                                 cfg->zstd_level, cfg->part_end ? &extra : NULL,
                                 cfg->part_end ? 1 : 0, &am.desc, err, cap);
    else
        wr = cam_pass_open_extra(path, desc_cams, r.camera_count, r.tau_q14,
                                 r.lght, r.light_count, &r.cam_sphere, meta,
                                 nmeta, cfg->zstd_level,
                                 cfg->part_end ? &extra : NULL,
                                 cfg->part_end ? 1 : 0, err, cap);
    st->t_writer += now() - t;
    if (!wr)
        goto out;
    job.wr = wr;
    for (c = 0; c < first; c++)
        if ((amp ? acq_model_placeholder(amp, wr, err, cap)
                 : put_placeholder(wr, err, cap)) != 0)
            goto out;
    for (c = first; c <= end; c++) {
        b = (int)(c & 1);
        if (c < end) {
            t = now();
            if (render_camera(g, &r, c, lw, dist[b], chroma[b], lum[b], amp,
                              b, &st->t_visibility, err, cap) != 0)
                goto out;
            st->t_render += now() - t;
        }
        if (job_running) { /* camera c - 1 */
            pthread_join(job_thread, NULL);
            job_running = 0;
            if (job.rc != 0) {
                msg(err, cap, "%s", job.err);
                goto out;
            }
            if (cfg->progress)
                cfg->progress(cfg->user, 1, c - first, end - first);
        }
        if (c == end)
            break;
        job.c = c;
        w.dist = dist[b];
        w.b = b;
        w.c = c;
        w.chroma = chroma[b];
        w.lum = lum[b];
        if (pthread_create(&job_thread, NULL, camera_cpu, &job) == 0) {
            job_running = 1;
        } else {
            camera_cpu(&job); /* no thread: do it here */
            if (job.rc != 0) {
                msg(err, cap, "%s", job.err);
                goto out;
            }
            if (cfg->progress)
                cfg->progress(cfg->user, 1, c + 1 - first, end - first);
        }
    }
    for (c = end; c < r.camera_count; c++)
        if ((amp ? acq_model_placeholder(amp, wr, err, cap)
                 : put_placeholder(wr, err, cap)) != 0)
            goto out;
    st->file_size = ptlfw_bytes_written(wr);
    t = now();
    rc = ptlfw_finish(wr, err, cap);
    st->t_finish = now() - t;
    wr = NULL;
    if (rc != 0)
        goto out;
    st->cameras = end - first;
    st->lights = r.light_count;
    st->size = size;
    st->pixels = (uint64_t)(end - first) * px;
    if (job.n_err) {
        double cnt = (double)job.n_err * r.light_count;
        st->rms_fit = sqrt(job.sum_f / cnt) * 255;
        st->rms_quant = sqrt(job.sum_q / cnt) * 255;
    }
    st->seconds = now() - t0;
    rc = 0;
out:
    if (job_running)
        pthread_join(job_thread, NULL);
    if (wr)
        ptlfw_abort(wr);
    if (g)
        gl_ptm_destroy(g);
    if (have_ctx)
        gl_context_free(&ctx);
    for (b = 0; b < 2; b++) {
        free(dist[b]);
        free(chroma[b]);
        free(lum[b]);
    }
    free(ray_ok);
    free(lw);
    free(w.range);
    free(w.coef);
    free(w.factor);
    free(planes);
    free(desc_cams);
    free(lights3);
    acq_model_free(&am);
    acq_rig_free(&r);
    return rc;
}
