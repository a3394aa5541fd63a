/*
 * model_camera.c - see model_camera.h.
 */
#include "model_camera.h"
#include "diag.h"
#include "model_quant.h"

#include <stdlib.h>
#include <string.h>

/* Values per plane the range is chosen on: a regular subsample beyond,
 * so the sort stays cheap at 512x512 and more. */
#define CHOOSE_MAX 65536

int model_camera_init(model_camera *m, const model_config *cfg,
                      const model_fit *fit, const model_vdir *vdir,
                      uint32_t w, uint32_t h, char *err, size_t cap)
{
    memset(m, 0, sizeof *m);
    m->cfg = cfg;
    m->fit = fit;
    m->vdir = cfg->visibility ? vdir : NULL;
    m->w = w;
    m->h = h;
    m->px = (size_t)w * h;
    m->coef = malloc(MODEL_K * m->px * sizeof *m->coef);
    m->fg = malloc(m->px);
    m->lumq = malloc(MODEL_K * m->px);
    if (cfg->horizon)
        m->hnrm = malloc(2 * m->px);
    if (m->vdir) {
        m->visb_size = model_visb_size(m->vdir->count, w, h);
        m->visb = malloc(m->visb_size);
    }
    if (!m->coef || !m->fg || !m->lumq || (cfg->horizon && !m->hnrm) ||
        (m->vdir && !m->visb)) {
        model_camera_free(m);
        msg(err, cap, "out of memory (%ux%u model planes)", w, h);
        return -1;
    }
    return 0;
}

void model_camera_free(model_camera *m)
{
    free(m->coef);
    free(m->fg);
    free(m->lumq);
    free(m->hnrm);
    free(m->visb);
    memset(m, 0, sizeof *m);
}

void model_camera_clear(model_camera *m)
{
    memset(m->coef, 0, MODEL_K * m->px * sizeof *m->coef);
    memset(m->fg, 0, m->px);
    memset(m->lumq, 0, MODEL_K * m->px);
    if (m->hnrm)
        memset(m->hnrm, 0, 2 * m->px);
    if (m->visb)
        memset(m->visb, 0, m->visb_size);
    m->few_lit = 0;
}

int model_camera_pixel(model_camera *m, size_t q, const double *lum,
                       const float *vis_light, const double nrm[3],
                       const float *vis_dir, size_t stride)
{
    double c[MODEL_K];
    int j, lit;
    uint32_t d, i = (uint32_t)(q % m->w), row = (uint32_t)(q / m->w);
    /* without a horizon the output is not cut, so every light counts */
    lit = model_fit_pixel(m->fit, lum, vis_light, m->cfg->horizon ? nrm : NULL,
                          c);
    if (lit >= 0 && lit < MODEL_FIT_FEW)
        m->few_lit++;
    for (j = 0; j < MODEL_K; j++)
        m->coef[(size_t)j * m->px + q] = (float)c[j];
    m->fg[q] = 1;
    if (m->hnrm) {
        uint8_t uv[2];
        model_oct_encode(nrm, uv);
        m->hnrm[q] = uv[0];
        m->hnrm[m->px + q] = uv[1];
    }
    if (m->visb)
        for (d = 0; d < m->vdir->count; d++)
            if (model_vis_bit(m->cfg->horizon ? nrm : NULL, m->vdir->dir[d],
                              vis_dir ? vis_dir[d * stride] : 1.0f,
                              m->cfg->below))
                model_visb_set(m->visb, m->w, m->h, d, i, row);
    return lit;
}

void model_camera_dequant(const model_camera *m, size_t q, double a[MODEL_K])
{
    int j;
    for (j = 0; j < MODEL_K; j++)
        a[j] = quant_decode(m->lumq[(size_t)j * m->px + q], m->qp[j]);
}

int model_camera_quantise(model_camera *m, uint32_t *saturated, char *err,
                          size_t cap)
{
    size_t n = 0, q, step, k;
    float *v;
    uint32_t sat = 0;
    int j;
    for (q = 0; q < m->px; q++)
        n += m->fg[q];
    step = n > CHOOSE_MAX ? (n + CHOOSE_MAX - 1) / CHOOSE_MAX : 1;
    v = malloc((n / step + 1) * sizeof *v);
    if (!v) {
        msg(err, cap, "out of memory");
        return -1;
    }
    for (j = 0; j < MODEL_K; j++) {
        const float *plane = m->coef + (size_t)j * m->px;
        size_t seen = 0;
        k = 0;
        for (q = 0; q < m->px; q++)
            if (m->fg[q] && seen++ % step == 0)
                v[k++] = plane[q];
        sat += (uint32_t)model_quant_choose(v, k, &m->qp[j]);
        for (q = 0; q < m->px; q++)
            m->lumq[(size_t)j * m->px + q] =
                m->fg[q] ? quant_encode(plane[q], m->qp[j]) : 0;
    }
    free(v);
    if (saturated)
        *saturated = sat;
    return 0;
}
