/*
 * model_vdir.c - see model_vdir.h.
 */
#include "model_vdir.h"
#include "diag.h"
#include "icosphere.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void model_vdir_free(model_vdir *v)
{
    free(v->q14);
    free(v->dir);
    free(v->tri);
    memset(v, 0, sizeof *v);
}

/* Exact (a x b) . c of q14 vectors (below 2^45). */
static int64_t det3(const int16_t a[3], const int16_t b[3], const int16_t c[3])
{
    int64_t x = (int64_t)a[1] * b[2] - (int64_t)a[2] * b[1];
    int64_t y = (int64_t)a[2] * b[0] - (int64_t)a[0] * b[2];
    int64_t z = (int64_t)a[0] * b[1] - (int64_t)a[1] * b[0];
    return x * c[0] + y * c[1] + z * c[2];
}

int model_vdir_init(model_vdir *v, uint32_t count, char *err, size_t cap)
{
    int level = icosphere_level_for_count(count);
    icosphere s;
    uint32_t i;
    int k;
    memset(v, 0, sizeof *v);
    if (level < 1 || level > 4) {
        msg(err, cap, "--vis-dirs %u: must be 42, 162, 642 or 2562", count);
        return -1;
    }
    if (icosphere_build(level, &s) != 0) {
        msg(err, cap, "out of memory");
        return -1;
    }
    v->count = s.vertex_count;
    v->tri_count = s.triangle_count;
    v->q14 = malloc(v->count * sizeof *v->q14);
    v->dir = malloc(v->count * sizeof *v->dir);
    v->tri = malloc(v->tri_count * sizeof *v->tri);
    if (!v->q14 || !v->dir || !v->tri) {
        icosphere_free(&s);
        model_vdir_free(v);
        msg(err, cap, "out of memory");
        return -1;
    }
    for (i = 0; i < v->count; i++) {
        double n = 0;
        for (k = 0; k < 3; k++) {
            v->q14[i][k] = (int16_t)lround(s.v[i][k] * 16384);
            n += (double)v->q14[i][k] * v->q14[i][k];
        }
        for (k = 0; k < 3; k++)
            v->dir[i][k] = v->q14[i][k] / sqrt(n);
    }
    memcpy(v->tri, s.tri, v->tri_count * sizeof *v->tri);
    icosphere_free(&s);

    for (i = 0; i < v->tri_count; i++)
        if (det3(v->q14[v->tri[i][0]], v->q14[v->tri[i][1]],
                 v->q14[v->tri[i][2]]) <= 0) { /* V4 */
            msg(err, cap, "internal: visibility triangle %u not "
                          "counter-clockwise in q14", i);
            model_vdir_free(v);
            return -1;
        }
    return 0;
}

size_t model_visb_size(uint32_t count, uint32_t w, uint32_t h)
{
    return (size_t)count * ((w + 7) / 8) * h;
}

void model_visb_set(uint8_t *visb, uint32_t w, uint32_t h, uint32_t d,
                    uint32_t i, uint32_t j)
{
    size_t r = (w + 7) / 8;
    visb[(size_t)d * r * h + (size_t)j * r + i / 8] |= (uint8_t)(1u << (i % 8));
}

int model_vis_bit(const double nrm[3], const double dir[3], float vis,
                  model_below below)
{
    double nd = nrm ? nrm[0] * dir[0] + nrm[1] * dir[1] + nrm[2] * dir[2] : 1;
    if (nd <= 0) {
        if (below == MODEL_BELOW_LIT)
            return 1;
        if (below == MODEL_BELOW_SHADOW)
            return 0;
    }
    return vis > 0.5f;
}
