/*
 * p4_image_src.h - p4_file.h's model as the encoder's source for
 * ptlf_image_write (image_file.h), so a test can write the same model
 * through the encoder and compare it with the file made by hand: QLIN's
 * q24 records, BTAB's q20 values and q14 directions back as the doubles
 * the writer quantises, and the RBF width that gives the model's K. The
 * lights, META and srcf are the caller's.
 */
#ifndef P4_IMAGE_SRC_H
#define P4_IMAGE_SRC_H

#include "image_file.h"
#include "p4_file.h"

typedef struct p4_src {
    ptlf_image_src src;
    double scale[51], offset[51];
    double (*dirs)[3], *vals; /* owned; p4_src_free */
} p4_src;

static inline void p4_image_src(const p4_model *m, p4_src *ps)
{
    ptlf_image_src *src = &ps->src;
    uint32_t p, i;
    memset(ps, 0, sizeof *ps);
    src->basis = m->basis;
    src->coef_count = m->k;
    src->layout = m->layout;
    src->min_lz = m->minlz / 16384.0;
    src->width = m->w;
    src->height = m->h;
    for (p = 0; p < m->P + (m->layout == PTLF_LAYOUT_LUM ? 3u : 0u); p++) {
        ps->scale[p] = m->qs[p] / 16777216.0;
        ps->offset[p] = m->qo[p] / 16777216.0;
    }
    src->scale = ps->scale;
    src->offset = ps->offset;
    src->planes = m->lumq;
    src->chroma = m->chroma;
    if (m->basis >= PTLF_BASIS_RBF) { /* the sampled bases */
        size_t nv = 3 * ((size_t)m->k + 1) * m->N, j;
        ps->vals = malloc(nv * sizeof *ps->vals);
        for (j = 0; j < nv; j++)
            ps->vals[j] = m->vals[j] / 1048576.0;
        src->values = ps->vals;
        src->sample_count = m->N;
        src->grid = m->G;
        if (m->basis == PTLF_BASIS_RBF) {
            ps->dirs = malloc(m->N * sizeof *ps->dirs);
            for (i = 0; i < m->N; i++) {
                ps->dirs[i][0] = m->dirs[i][0] / 16384.0;
                ps->dirs[i][1] = m->dirs[i][1] / 16384.0;
                ps->dirs[i][2] = m->dirs[i][2] / 16384.0;
            }
            src->samples = (const double(*)[3])ps->dirs;
            src->rbf_sigma = 256.0 / sqrt((double)m->K);
        }
    }
}

static inline void p4_src_free(p4_src *ps)
{
    free(ps->dirs);
    free(ps->vals);
    ps->dirs = NULL;
    ps->vals = NULL;
}

#endif
