/*
 * p4_file.h - a spec 1.2 profile 4 IMAGE_MODEL file made in memory from
 * its parts (RAW chunks laid out by p3_file.h's p3_build from §3-§6 and
 * §16, not by the encoder): one PLANAR camera of w x h pixels, one light,
 * MODL, QLIN, BTAB for the sampled bases, LUMQ, and CHRM for layout LUM.
 * Tests change a part (or the chunk list) to break one rule at a time.
 */
#ifndef P4_FILE_H
#define P4_FILE_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "p3_file.h"

typedef struct p4_model {
    uint8_t basis, k, layout;
    uint16_t minlz;
    uint32_t w, h, P;
    int32_t qs[51], qo[51];          /* QLIN: P records (+3 for LUM) */
    uint32_t N, G, K;                /* BTAB */
    int16_t (*dirs)[3];              /* RBF: N directions */
    int32_t *vals;                   /* 3 (k + 1) N q20 */
    uint8_t *lumq, *chroma;          /* P w h; 3 w h for LUM */
    /* the chunks' bytes, made by p4_bytes */
    uint8_t cams[144], lght[16], modl[16];
    uint8_t *qlin, *btab;
    size_t qlin_len, btab_len;
} p4_model;

typedef struct p4_list {
    p3_chunk ch[16];
    size_t n;
    uint32_t profile, flags, cameras;
} p4_list;

static inline uint32_t p4_planes(uint32_t k, uint32_t layout)
{
    return layout == PTLF_LAYOUT_RGB ? 3 * k : k;
}

/* The model's chunk bytes from its fields. */
static inline void p4_bytes(p4_model *m)
{
    uint32_t nq = m->P + (m->layout == PTLF_LAYOUT_LUM ? 3u : 0u), i;
    int rbf = m->basis == PTLF_BASIS_RBF;
    size_t nv;
    uint8_t *v;
    memset(m->cams, 0, sizeof m->cams);
    p3_put32(m->cams, m->w);
    p3_put32(m->cams + 4, m->h);
    m->cams[8] = PTLF_PROJ_PLANAR;
    p3_put32(m->cams + 12, 65536);
    p3_put32(m->cams + 28, 1u << 30);
    p3_put32(m->cams + 28 + 16, 1u << 30);
    p3_put32(m->cams + 28 + 32, 1u << 30);
    memset(m->lght, 0, sizeof m->lght);
    p3_put32(m->lght + 4, 1);
    p3_put16(m->lght + 12, 16384);
    m->lght[14] = 1;
    memset(m->modl, 0, sizeof m->modl);
    m->modl[0] = m->basis;
    m->modl[1] = m->k;
    m->modl[4] = m->layout;
    p3_put16(m->modl + 5, m->minlz);
    free(m->qlin);
    m->qlin_len = 8 * (size_t)nq;
    m->qlin = calloc(1, m->qlin_len);
    for (i = 0; i < nq; i++) {
        p3_put32(m->qlin + 8 * i, (uint32_t)m->qs[i]);
        p3_put32(m->qlin + 8 * i + 4, (uint32_t)m->qo[i]);
    }
    free(m->btab);
    m->btab = NULL;
    m->btab_len = 0;
    if (m->basis < PTLF_BASIS_RBF)
        return;
    nv = 3 * ((size_t)m->k + 1) * m->N;
    m->btab_len = 16 + (rbf ? 8 * (size_t)m->N : 0) + 4 * nv;
    m->btab = calloc(1, m->btab_len);
    p3_put32(m->btab, m->N);
    p3_put32(m->btab + 4, m->G);
    p3_put32(m->btab + 8, m->K);
    for (i = 0; rbf && i < m->N; i++) {
        p3_put16(m->btab + 16 + 8 * i, (uint16_t)m->dirs[i][0]);
        p3_put16(m->btab + 18 + 8 * i, (uint16_t)m->dirs[i][1]);
        p3_put16(m->btab + 20 + 8 * i, (uint16_t)m->dirs[i][2]);
    }
    v = m->btab + 16 + (rbf ? 8 * (size_t)m->N : 0);
    for (i = 0; i < nv; i++)
        p3_put32(v + 4 * i, (uint32_t)m->vals[i]);
}

static inline void p4_add(p4_list *l, uint32_t type, uint32_t camera,
                          const uint8_t *data, size_t len)
{
    l->ch[l->n].type = type;
    l->ch[l->n].camera = camera;
    l->ch[l->n].data = data;
    l->ch[l->n].len = len;
    l->n++;
}

/* The valid file's chunk list (§5's order). */
static inline void p4_list_of(const p4_model *m, p4_list *l)
{
    size_t px = (size_t)m->w * m->h;
    l->n = 0;
    l->profile = PTLF_PROFILE_IMAGE_MODEL;
    l->flags = 0;
    l->cameras = 1;
    p4_add(l, PTLF_CHUNK_CAMS, PTLF_GLOBAL, m->cams, sizeof m->cams);
    p4_add(l, PTLF_CHUNK_LGHT, PTLF_GLOBAL, m->lght, sizeof m->lght);
    p4_add(l, PTLF_CHUNK_MODL, PTLF_GLOBAL, m->modl, sizeof m->modl);
    p4_add(l, PTLF_CHUNK_QLIN, PTLF_GLOBAL, m->qlin, m->qlin_len);
    if (m->btab)
        p4_add(l, PTLF_CHUNK_BTAB, PTLF_GLOBAL, m->btab, m->btab_len);
    if (m->layout == PTLF_LAYOUT_LUM)
        p4_add(l, PTLF_CHUNK_CHRM, 0, m->chroma, 3 * px);
    p4_add(l, PTLF_CHUNK_LUMQ, 0, m->lumq, m->P * px);
}

/* The file of a list (malloc'ed), version 1.2. */
static inline uint8_t *p4_build_list(const p4_list *l, size_t *size)
{
    uint8_t *f = p3_build(l->profile, l->flags, l->cameras, l->ch, l->n, size);
    p3_put16(f + 14, 2);
    p3_put32(f + 60, ptlf_crc32c(0, f, 60));
    return f;
}

static inline uint8_t *p4_make(const p4_model *m, size_t *size)
{
    p4_list l;
    p4_list_of(m, &l);
    return p4_build_list(&l, size);
}

static inline void p4_free(p4_model *m)
{
    free(m->qlin);
    free(m->btab);
    free(m->dirs);
    free(m->vals);
    free(m->lumq);
    free(m->chroma);
    memset(m, 0, sizeof *m);
}

/* A deterministic xorshift generator for the tests' random models. */
static inline uint32_t p4_rand(uint64_t *st)
{
    uint64_t x = *st;
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    *st = x;
    return (uint32_t)(x >> 11);
}
static inline double p4_uniform(uint64_t *st, double lo, double hi)
{
    return lo + (hi - lo) * (p4_rand(st) / 4294967296.0);
}

/* A random model of this basis, k and layout: w x h random codes, scales
 * and offsets that keep most values in range (term 0 around one half,
 * the others smaller), random unit RBF samples (sigma 0.15 .. 0.45) or
 * a G x G grid, BTAB values in q20. */
static inline void p4_random(p4_model *m, uint8_t basis, uint8_t k,
                             uint8_t layout, uint32_t w, uint32_t h,
                             uint32_t N_or_G, uint64_t *st)
{
    uint32_t i, P, nq;
    size_t px = (size_t)w * h, j, nv;
    memset(m, 0, sizeof *m);
    m->basis = basis;
    m->k = k;
    m->layout = layout;
    m->w = w;
    m->h = h;
    m->P = P = p4_planes(k, layout);
    if (basis == PTLF_BASIS_HSH)
        m->minlz = (uint16_t)(p4_rand(st) % 2 ? 655 : p4_rand(st) % 4000);
    nq = P + (layout == PTLF_LAYOUT_LUM ? 3u : 0u);
    for (i = 0; i < nq; i++) {
        int term = (int)(i % k);
        double range, centre;
        if (i >= P) { /* chroma: 0 .. ~1.2 */
            range = p4_uniform(st, 0.8, 1.2);
            centre = 0;
            m->qs[i] = (int32_t)lround(range / 255 * 16777216.0);
            m->qo[i] = 0;
            continue;
        }
        if (basis >= PTLF_BASIS_RBF) {
            range = p4_uniform(st, 0.2, 1.0);
            centre = p4_uniform(st, -0.1, 0.1);
        } else if (term == 0) {
            range = p4_uniform(st, 0.6, 1.6);
            centre = p4_uniform(st, 0.2, 0.5) * range;
            centre = basis == PTLF_BASIS_PTM6 && term == 0 ? 0 : centre;
        } else {
            range = p4_uniform(st, 0.1, 0.8) / (1 + term / 4);
            centre = 0;
        }
        if (basis == PTLF_BASIS_PTM6 && term == 5) { /* PTM6's constant */
            range = p4_uniform(st, 0.6, 1.4);
            centre = p4_uniform(st, 0.2, 0.5) * range;
        }
        m->qs[i] = (int32_t)lround(range / 255 * 16777216.0);
        m->qo[i] = (int32_t)lround((centre - range / 2) * 16777216.0);
    }
    m->lumq = malloc(P * px);
    for (j = 0; j < P * px; j++)
        m->lumq[j] = (uint8_t)p4_rand(st);
    if (layout == PTLF_LAYOUT_LUM) {
        m->chroma = malloc(3 * px);
        for (j = 0; j < 3 * px; j++)
            m->chroma[j] = (uint8_t)p4_rand(st);
    }
    if (basis == PTLF_BASIS_RBF) {
        double sigma = p4_uniform(st, 0.15, 0.45);
        m->N = N_or_G;
        m->K = (uint32_t)lround(65536.0 / (sigma * sigma));
        m->dirs = malloc(m->N * sizeof *m->dirs);
        for (i = 0; i < m->N; i++) {
            double v[3], n;
            do {
                v[0] = p4_uniform(st, -1, 1);
                v[1] = p4_uniform(st, -1, 1);
                v[2] = p4_uniform(st, 0, 1);
                n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            } while (n < 0.2 || n > 1);
            m->dirs[i][0] = (int16_t)lround(v[0] / n * 16384);
            m->dirs[i][1] = (int16_t)lround(v[1] / n * 16384);
            m->dirs[i][2] = (int16_t)lround(v[2] / n * 16384);
        }
    } else if (basis == PTLF_BASIS_BILINEAR) {
        m->G = N_or_G;
        m->N = m->G * m->G;
    }
    if (basis >= PTLF_BASIS_RBF) {
        nv = 3 * ((size_t)k + 1) * m->N;
        m->vals = malloc(nv * sizeof *m->vals);
        for (j = 0; j < nv; j++) {
            int p = (int)(j / 3 / m->N);
            double t = p == 0 ? p4_uniform(st, 0.2, 0.8)
                              : p4_uniform(st, -1.5, 1.5) / sqrt((double)k);
            m->vals[j] = (int32_t)lround(t * 1048576.0);
        }
    }
    p4_bytes(m);
}

#endif
