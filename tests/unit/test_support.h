/*
 * test_support.h - shared by the unit tests: a deterministic generator of
 * small containers (through the writer), file reading, a decoder opened
 * on a buffer. Header-only so each test stays one program.
 */
#ifndef PTLF_TEST_SUPPORT_H
#define PTLF_TEST_SUPPORT_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ptlf.h"
#include "scene_builtin.h"
#include "writer.h"

static uint32_t ts_rng_state = 1;
static inline uint32_t ts_rand(void)
{
    uint32_t x = ts_rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return ts_rng_state = x;
}

/* A whole file into a new buffer of *size bytes and a terminating 0 (so
 * a text file can be used as a string). NULL if it cannot be read. */
static inline uint8_t *ts_read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    uint8_t *buf;
    long n;
    *size = 0;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc(n > 0 ? (size_t)n + 1 : 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    } else if (buf)
        buf[n > 0 ? n : 0] = 0;
    fclose(f);
    *size = (size_t)n;
    return buf;
}

static inline void ts_temp_path(char *buf, size_t cap, const char *tag)
{
    snprintf(buf, cap, "/tmp/ptlf-test-%d-%s.ptlf", (int)getpid(), tag);
}

/* `ptlf synth` of cfg into memory (a temporary file named by tag, read and
 * removed): the file's bytes, the caller's to free, and their count *size;
 * NULL with synth's message on stderr. *st gets synth's figures. */
static inline uint8_t *ts_synth(const synth_config *cfg, const char *tag,
                                synth_stats *st, size_t *size)
{
    char path[128], err[512];
    uint8_t *data;
    ts_temp_path(path, sizeof path, tag);
    if (synth_run(cfg, path, st, err, sizeof err) != 0) {
        fprintf(stderr, "synth: %s\n", err);
        return NULL;
    }
    data = ts_read_file(path, size);
    unlink(path);
    return data;
}

/* A camera on a sphere of radius 2 looking at the origin, from a unit
 * direction: axis_z = dir, x and y completing a right-handed frame. */
static inline void ts_camera_frame(ptlf_camera *c, double dx, double dy,
                                   double dz)
{
    double n = sqrt(dx * dx + dy * dy + dz * dz), z[3], up[3] = {0, 1, 0},
           x[3], y[3], l;
    int i;
    z[0] = dx / n;
    z[1] = dy / n;
    z[2] = dz / n;
    if (fabs(z[1]) > 0.9) {
        up[1] = 0;
        up[2] = 1;
    }
    x[0] = up[1] * z[2] - up[2] * z[1];
    x[1] = up[2] * z[0] - up[0] * z[2];
    x[2] = up[0] * z[1] - up[1] * z[0];
    l = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (i = 0; i < 3; i++)
        x[i] /= l;
    y[0] = z[1] * x[2] - z[2] * x[1];
    y[1] = z[2] * x[0] - z[0] * x[2];
    y[2] = z[0] * x[1] - z[1] * x[0];
    for (i = 0; i < 3; i++) {
        c->axis_q30[0][i] = (int32_t)lround(x[i] * 1073741824.0);
        c->axis_q30[1][i] = (int32_t)lround(y[i] * 1073741824.0);
        c->axis_q30[2][i] = (int32_t)lround(z[i] * 1073741824.0);
        c->position_q16[i] = (int32_t)lround(2.0 * z[i] * 65536.0);
    }
}

/* Random but legal scales and biases (rule C5). */
static inline void ts_random_quant(ptlf_camera *c, int back)
{
    int h, k;
    for (h = 0; h < 2; h++)
        for (k = 0; k < 6; k++) {
            if (h == 1 && !back) {
                c->scale_q24[h][k] = 0;
                c->bias[h][k] = 0;
                continue;
            }
            c->bias[h][k] = (int16_t)((int)(ts_rand() % 400) - 100);
            {
                uint32_t mag = 255u + (uint32_t)abs(c->bias[h][k]);
                uint32_t maxs = (1u << 27) / mag;
                c->scale_q24[h][k] = 1u + ts_rand() % (maxs / 64u + 1u);
            }
        }
}

typedef struct ts_container {
    uint8_t *data;
    size_t size;
    uint32_t camera_count;
    ptlf_camera cams[8];
    uint8_t *lumf[8], *lumb[8], *chrm[8];
    uint16_t *dpth[8];
} ts_container;

/* Octahedron light field (6 cameras) or a single 2D PTM, random planes,
 * written by the writer with the given zstd level, read back. */
static inline int ts_make(ts_container *t, int light_field, int back,
                          int zstd_level, ptlfw_filter_mode filter,
                          uint32_t w, uint32_t h, uint32_t seed)
{
    static const double oct[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                     {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    static const uint16_t tris[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4},
                                        {3, 0, 4}, {2, 0, 5}, {1, 2, 5},
                                        {3, 1, 5}, {0, 3, 5}};
    ptlfw_desc d;
    ptlfw_options o;
    ptlfw_light lights[3] = {{{0, 0, 16384}, 1}, {{16384, 0, 0}, 3},
                             {{0, 0, -16384}, 2}};
    ptlfw_meta meta[2] = {{"producer", (const uint8_t *)"unit test", 9},
                          {"object", (const uint8_t *)"noise", 5}};
    ptlfw_writer *wr;
    char err[256], path[128];
    uint32_t i, n = light_field ? 6 : 1;
    size_t px = (size_t)w * h, j;
    memset(t, 0, sizeof *t);
    ts_rng_state = seed ? seed : 1;
    t->camera_count = n;
    for (i = 0; i < n; i++) {
        ptlf_camera *c = &t->cams[i];
        memset(c, 0, sizeof *c);
        c->width = w;
        c->height = h;
        if (light_field) {
            c->projection = PTLF_PROJ_PARABOLIC;
            c->extent_q16 = 40000;
            ts_camera_frame(c, oct[i][0], oct[i][1], oct[i][2]);
            c->depth_near_q16 = 65536;
            c->depth_far_q16 = 3 * 65536;
        } else {
            c->projection = PTLF_PROJ_PLANAR;
            c->extent_q16 = 65536;
            c->axis_q30[0][0] = c->axis_q30[1][1] = c->axis_q30[2][2] =
                1 << 30;
        }
        ts_random_quant(c, back);
        t->lumf[i] = malloc(6 * px);
        t->lumb[i] = malloc(6 * px);
        t->chrm[i] = malloc(3 * px);
        t->dpth[i] = malloc(2 * px);
        /* Smooth-ish content so zstd and the row filter have work to do. */
        for (j = 0; j < 6 * px; j++) {
            t->lumf[i][j] = (uint8_t)((j % w) * 3 + (ts_rand() & 7));
            t->lumb[i][j] = (uint8_t)(ts_rand() & 0xff);
        }
        for (j = 0; j < 3 * px; j++)
            t->chrm[i][j] = (uint8_t)(128 + (ts_rand() & 63));
        for (j = 0; j < px; j++)
            t->dpth[i][j] =
                (j % 5 == 0) ? PTLF_DEPTH_NONE : (uint16_t)(ts_rand() % 65535);
    }
    memset(&d, 0, sizeof d);
    d.profile = light_field ? PTLF_PROFILE_LIGHT_FIELD : PTLF_PROFILE_PTM_2D;
    d.flags = light_field
                  ? (PTLF_FLAG_HAS_DEPTH | (back ? PTLF_FLAG_HAS_BACK : 0u))
                  : 0u;
    d.camera_count = n;
    d.cameras = t->cams;
    d.tau_q14 = light_field ? 2458 : 0;
    d.light_count = light_field && back ? 3 : 1;
    d.lights = lights;
    d.triangle_count = light_field ? 8 : 0;
    d.triangles = tris;
    d.meta_count = 2;
    d.meta = meta;
    memset(&o, 0, sizeof o);
    o.zstd_level = zstd_level;
    o.filter = filter;
    ts_temp_path(path, sizeof path, "make");
    wr = ptlfw_open(path, &d, &o, err, sizeof err);
    if (!wr) {
        fprintf(stderr, "writer: %s\n", err);
        return -1;
    }
    for (i = 0; i < n; i++)
        if (ptlfw_add_camera(wr, t->lumf[i], back ? t->lumb[i] : NULL,
                             t->chrm[i], light_field ? t->dpth[i] : NULL, err,
                             sizeof err) != 0) {
            fprintf(stderr, "writer: %s\n", err);
            ptlfw_abort(wr);
            return -1;
        }
    if (ptlfw_finish(wr, err, sizeof err) != 0) {
        fprintf(stderr, "writer: %s\n", err);
        return -1;
    }
    t->data = ts_read_file(path, &t->size);
    unlink(path);
    return t->data ? 0 : -1;
}

static inline void ts_free(ts_container *t)
{
    uint32_t i;
    for (i = 0; i < t->camera_count; i++) {
        free(t->lumf[i]);
        free(t->lumb[i]);
        free(t->chrm[i]);
        free(t->dpth[i]);
    }
    free(t->data);
}

/* A decoder with default limits and its workspace. */
typedef struct ts_decoder {
    ptlf_decoder d;
    void *ws;
    size_t ws_size;
} ts_decoder;

static inline ptlf_status ts_open(ts_decoder *td, const uint8_t *data,
                                  size_t size)
{
    ptlf_limits lim;
    ptlf_limits_default(&lim);
    td->ws_size = ptlf_workspace_size(&lim);
    td->ws = aligned_alloc(64, (td->ws_size + 63) & ~(size_t)63);
    return ptlf_open_memory(&td->d, data, size, &lim, td->ws, td->ws_size);
}

static inline void ts_close(ts_decoder *td) { free(td->ws); }

#endif
