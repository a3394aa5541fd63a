/*
 * acquire_part.c - what identifies an acquisition across the parts of a
 * sharded encode (acquire.h, acq_part_identity; part_chunk.h): the
 * encoder and renderer versions, hashes of the prepared mesh and of the
 * material, and every option the bytes depend on. The thread count is not
 * one of them (test_acquire_determinism: the bytes do not depend on it).
 */
#include "acquire.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>

static uint64_t hash_arr(uint64_t h, const void *p, size_t n)
{
    uint64_t len = n;
    h = part_hash64(h, &len, sizeof len); /* NULL and empty differ from data */
    return p ? part_hash64(h, p, n) : h;
}

void acq_part_identity(const mesh *m, const material *mat,
                       const acquire_config *c, const char *renderer,
                       part_info *p)
{
    gl_ptm_options go = acq_render_options(c);
    uint64_t h = PART_HASH_INIT, lh = PART_HASH_INIT;
    char model[160];
    size_t nv = m->vertex_count;
    /* every layer of a converted material (issue 19), one otherwise */
    size_t tp = (size_t)mat->width * mat->height *
                (mat->layers ? mat->layers : 1u);
    memset(p, 0, sizeof *p);
    h = hash_arr(h, m->pos, nv * sizeof *m->pos);
    h = hash_arr(h, m->nrm, m->nrm ? nv * sizeof *m->nrm : 0);
    h = hash_arr(h, m->uv, m->uv ? nv * sizeof *m->uv : 0);
    h = hash_arr(h, m->tan, m->tan ? nv * sizeof *m->tan : 0);
    h = hash_arr(h, m->tri, (size_t)m->triangle_count * sizeof *m->tri);
    h = hash_arr(h, m->tri_mat,
                 m->tri_mat ? (size_t)m->triangle_count * sizeof *m->tri_mat : 0);
    h = hash_arr(h, m->centre, sizeof m->centre);
    h = hash_arr(h, &m->scale, sizeof m->scale);
    p->mesh_hash = h;
    h = PART_HASH_INIT;
    h = hash_arr(h, &mat->width, sizeof mat->width);
    h = hash_arr(h, &mat->height, sizeof mat->height);
    h = hash_arr(h, mat->coef, 6 * tp * sizeof *mat->coef);
    h = hash_arr(h, mat->chroma, 3 * tp * sizeof *mat->chroma);
    h = hash_arr(h, mat->spec, mat->spec ? 4 * tp * sizeof *mat->spec : 0);
    h = hash_arr(h, &mat->exponent, sizeof mat->exponent);
    h = hash_arr(h, &mat->layers, sizeof mat->layers);
    h = hash_arr(h, mat->exp_map, mat->exp_map ? tp * sizeof *mat->exp_map : 0);
    p->texture_hash = h;
    if (c->light_list)
        lh = hash_arr(lh, c->light_list,
                      c->light_list_count * sizeof *c->light_list);
    snprintf(p->encoder, sizeof p->encoder, "ptlf %s; %s",
             PTLF_LIBRARY_VERSION, renderer);
    /* the model first: a paper part against a quad9 one says so */
    if (c->model.kind == MODEL_QUAD9)
        snprintf(model, sizeof model,
                 "model=quad9 horizon=%d visibility=%d vis_dirs=%u vis_below=%d",
                 c->model.horizon, c->model.visibility,
                 c->model.visibility ? c->model.vis_dirs : 0,
                 (int)c->model.below);
    else
        snprintf(model, sizeof model, "model=paper");
    snprintf(p->options, sizeof p->options,
             "%s cameras=%u lights=%u light_list=%u:%016" PRIx64 " size=%u "
             "zstd=%d radius=%.17g tau=%.17g seam=%.17g shadows=%d "
             "shadow_size=%u specular=%d exponent=%.17g uv_scale=%.17g "
             "horizon_fade=%.17g tess_tolerance=%.17g",
             model, c->cameras, c->light_list ? 0 : c->lights,
             c->light_list ? c->light_list_count : 0, lh, c->size,
             c->zstd_level, c->camera_radius, c->tau, c->seam_margin,
             go.shadows, go.shadow_size, go.specular, go.exponent,
             go.uv_scale, go.horizon_fade, go.tess_tolerance);
}
