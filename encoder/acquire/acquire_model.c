/*
 * acquire_model.c - see acquire_model.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "acquire_model.h"
#include "diag.h"
#include "vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void acq_model_free(acq_model *am)
{
    int b;
    model_fit_free(&am->fit);
    model_vdir_free(&am->vdir);
    model_camera_free(&am->mc);
    for (b = 0; b < 2; b++) {
        free(am->nrm[b]);
        free(am->vis_l[b]);
        free(am->vis_d[b]);
    }
    free(am->scratch);
    free(am->dw);
    memset(am, 0, sizeof *am);
}

int acq_model_init(acq_model *am, const model_config *cfg, const acq_rig *r,
                   char *err, size_t cap)
{
    size_t px = (size_t)r->size * r->size;
    uint32_t nd;
    int b;
    memset(am, 0, sizeof *am);
    am->cfg = cfg;
    am->px = px;
    if (model_fit_init(&am->fit, (const double(*)[3])r->light, r->light_count,
                       err, cap) != 0)
        return -1;
    if (cfg->visibility && model_vdir_init(&am->vdir, cfg->vis_dirs, err, cap) != 0)
        goto fail;
    if (model_camera_init(&am->mc, cfg, &am->fit, &am->vdir, r->size, r->size,
                          err, cap) != 0)
        goto fail;
    nd = am->vdir.count;
    for (b = 0; b < 2; b++) {
        am->nrm[b] = malloc(3 * px * sizeof *am->nrm[b]);
        am->vis_l[b] = malloc((size_t)r->light_count * px * sizeof *am->vis_l[b]);
        am->vis_d[b] = malloc(nd ? nd * px : 1);
        if (!am->nrm[b] || !am->vis_l[b] || !am->vis_d[b])
            goto oom;
    }
    am->scratch = malloc(GL_PTM_BATCH * px * sizeof *am->scratch);
    am->dw = malloc((nd ? nd : 1) * sizeof *am->dw);
    if (!am->scratch || !am->dw)
        goto oom;
    am->desc.basis = 1;
    am->desc.coef_count = MODEL_K;
    am->desc.horizon = (uint8_t)cfg->horizon;
    am->desc.visibility = (uint8_t)cfg->visibility;
    am->desc.dir_count = nd;
    am->desc.dir_triangle_count = am->vdir.tri_count;
    am->desc.dirs = (const int16_t(*)[3])am->vdir.q14;
    am->desc.dir_triangles = (const uint16_t(*)[3])am->vdir.tri;
    return 0;
oom:
    msg(err, cap, "out of memory (model buffers of %ux%u, %u directions)",
        r->size, r->size, nd);
fail:
    acq_model_free(am);
    return -1;
}

int acq_model_render(gl_ptm *g, acq_model *am, int b, const acq_rig *r,
                     uint32_t c, const double (*lw)[3], double *t_vis,
                     char *err, size_t cap)
{
    uint32_t d, k, nd = am->vdir.count;
    size_t q, px = am->px;
    double t;
    if (gl_ptm_read_normal(g, am->nrm[b], err, cap) != 0)
        return -1;
    (void)lw;
    t = now();
    for (d = 0; d < nd; d++)
        rig_to_world((const double(*)[3])r->frame[c], am->vdir.dir[d], am->dw[d]);
    for (d = 0; d < nd; d += GL_PTM_BATCH) {
        uint32_t m = nd - d < GL_PTM_BATCH ? nd - d : GL_PTM_BATCH;
        if (gl_ptm_visibility(g, (const double(*)[3])am->dw + d, m, am->scratch,
                              err, cap) != 0)
            return -1;
        for (k = 0; k < m; k++) {
            const float *s = am->scratch + k * px;
            uint8_t *o = am->vis_d[b] + (size_t)(d + k) * px;
            for (q = 0; q < px; q++) {
                float v = s[q] * 255.0f + 0.5f;
                o[q] = (uint8_t)(v <= 0 ? 0 : (v >= 255 ? 255 : v));
            }
        }
    }
    *t_vis += now() - t;
    return 0;
}

double acq_q9_lum(const double a[MODEL_K], const double l[3],
                     const double nrm[3], double v)
{
    double bs[MODEL_K], y = 0;
    int j;
    if (nrm && dot3(nrm, l) <= 0)
        return 0;
    model_quad9(l, bs);
    for (j = 0; j < MODEL_K; j++)
        y += a[j] * bs[j];
    y *= v;
    return y > 0 ? y : 0;
}

/* The pixel's camera-frame normal from buffer b. */
static void normal_cam(const acq_model *am, int b, const acq_rig *r,
                       uint32_t c, size_t q, double nc[3])
{
    double nw[3];
    int k;
    for (k = 0; k < 3; k++)
        nw[k] = am->nrm[b][(size_t)k * am->px + q];
    for (k = 0; k < 3; k++) /* world -> camera frame */
        nc[k] = dot3(nw, r->frame[c][k + 1]);
    normalize3(nc);
}

void acq_model_measure(const acq_model *am, int b, const acq_rig *r,
                       uint32_t c, size_t q, const double *lum, double *eq)
{
    double nc[3], a[MODEL_K];
    uint32_t l;
    normal_cam(am, b, r, c, q, nc);
    model_camera_dequant(&am->mc, q, a);
    for (l = 0; l < r->light_count; l++) {
        double e = acq_q9_lum(a, r->light[l], am->cfg->horizon ? nc : NULL,
                              am->vis_l[b][(size_t)l * am->px + q]) - lum[l];
        *eq += e * e;
    }
}

void acq_model_pixel(acq_model *am, int b, const acq_rig *r, uint32_t c,
                     size_t q, double *lum, double *ef, int measure)
{
    uint32_t n = r->light_count, l;
    size_t px = am->px;
    float *vl = (float *)(lum + n); /* the work space after the samples */
    double nc[3], a[MODEL_K];
    const float *vis_dir = NULL;
    float vdf[2562];
    int k;
    for (l = 0; l < n; l++)
        vl[l] = am->vis_l[b][(size_t)l * px + q];
    normal_cam(am, b, r, c, q, nc);
    if (am->vdir.count) {
        uint32_t d;
        for (d = 0; d < am->vdir.count; d++)
            vdf[d] = am->vis_d[b][(size_t)d * px + q] / 255.0f;
        vis_dir = vdf;
    }
    model_camera_pixel(&am->mc, q, lum, vl, nc, vis_dir, 1);
    if (!measure)
        return;
    for (k = 0; k < MODEL_K; k++)
        a[k] = model_camera_coef(&am->mc, q, k);
    for (l = 0; l < n; l++) {
        double e = acq_q9_lum(a, r->light[l], am->cfg->horizon ? nc : NULL,
                                 vl[l]) - lum[l];
        *ef += e * e;
    }
}

int acq_model_write(acq_model *am, ptlfw_writer *wr, uint32_t c,
                    const uint8_t *chroma, const uint16_t *depth, char *err,
                    size_t cap)
{
    ptlfw_quan rec[MODEL_K];
    ptlfw_model_planes p;
    int j;
    for (j = 0; j < MODEL_K; j++) {
        rec[j].scale_q24 = am->mc.qp[j].scale_q24;
        rec[j].bias = am->mc.qp[j].bias;
    }
    p.lumq = am->mc.lumq;
    p.chroma = chroma;
    p.depth = depth;
    p.hnrm = am->mc.hnrm;
    p.visb = am->mc.visb;
    if (ptlfw_set_quan(wr, c, rec, err, cap) != 0 ||
        ptlfw_add_camera_model(wr, &p, err, cap) != 0)
        return -1;
    return 0;
}

int acq_model_placeholder(const acq_model *am, ptlfw_writer *wr, char *err,
                          size_t cap)
{
    static const uint16_t bg = 0xFFFF;
    uint8_t zero[2562];
    ptlfw_model_planes p;
    memset(zero, 0, sizeof zero);
    p.lumq = p.chroma = p.hnrm = p.visb = zero;
    p.depth = &bg;
    (void)am;
    return ptlfw_add_camera_model(wr, &p, err, cap);
}
