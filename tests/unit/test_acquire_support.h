/*
 * test_acquire_support.h - shared by the test_acquire_* programs: the
 * environment (hermetic Mesa), small acquisitions, decoding a camera and
 * relighting it through the runtime, image comparisons. Header-only so
 * each test stays one program.
 */
#ifndef PTLF_TEST_ACQUIRE_SUPPORT_H
#define PTLF_TEST_ACQUIRE_SUPPORT_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "acquire.h"
#include "ptlf.h"
#include "render_mesh.h"
#include "test_support.h"
#include "view_setup.h"

static inline void ta_env(void)
{
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
}

/* The folder of the real test meshes, or NULL (tests then skip). */
static inline const char *ta_mesh_dir(void)
{
    static char buf[1024];
    const char *s = getenv("PTLF_SHARED");
    struct stat st;
    snprintf(buf, sizeof buf, "%s/data/meshes", s ? s : "../shared");
    if (stat(buf, &st) == 0)
        return buf;
    snprintf(buf, sizeof buf, "/work/shared/data/meshes");
    if (stat(buf, &st) == 0)
        return buf;
    return NULL;
}

/* An open container with one camera decoded. */
typedef struct ta_file {
    uint8_t *data;
    size_t size;
    ts_decoder td;
    ptlf_info info;
    ptlf_camera cam;
    ptlf_planes pl;
    uint8_t *buf;
    uint32_t camera; /* the decoded camera's number */
} ta_file;

static inline int ta_open(ta_file *f, const char *path)
{
    memset(f, 0, sizeof *f);
    f->data = ts_read_file(path, &f->size);
    if (!f->data)
        return -1;
    if (ts_open(&f->td, f->data, f->size) != PTLF_OK)
        return -1;
    return ptlf_get_info(&f->td.d, &f->info) == PTLF_OK ? 0 : -1;
}

static inline int ta_camera(ta_file *f, uint32_t c)
{
    size_t need;
    free(f->buf);
    f->buf = NULL;
    if (ptlf_get_camera(&f->td.d, c, &f->cam) != PTLF_OK ||
        ptlf_camera_buffer_size(&f->td.d, c, &need) != PTLF_OK)
        return -1;
    f->buf = malloc(need);
    if (!f->buf)
        return -1;
    f->camera = c;
    return ptlf_decode_camera(&f->td.d, c, &f->pl, f->buf, need, 0) == PTLF_OK
               ? 0
               : -1;
}

static inline void ta_close(ta_file *f)
{
    free(f->buf);
    ts_close(&f->td);
    free(f->data);
    memset(f, 0, sizeof *f);
}

/* Relight the decoded camera under a camera-frame light (any scale):
 * §9 for profile 1, §15.5 for profile 3 (ptlf_relight_prepare_camera
 * reads the camera's record and, for profile 3, its QUAN records). */
static inline int ta_relight(ta_file *f, const double l[3], uint8_t *rgb)
{
    ptlf_relight_setup s;
    int32_t q[3];
    int k;
    for (k = 0; k < 3; k++)
        q[k] = (int32_t)lround(l[k] * 65536);
    if (ptlf_relight_prepare_camera(&f->td.d, f->camera, q, &s) != PTLF_OK)
        return -1;
    return ptlf_relight_rows(&s, &f->pl, 0, f->cam.height, PTLF_RGB888, rgb,
                             3 * (size_t)f->cam.width) == PTLF_OK
               ? 0
               : -1;
}

/* Depth code of pixel q (little-endian plane). */
static inline uint16_t ta_depth(const ta_file *f, size_t q)
{
    return (uint16_t)(f->pl.depth_le[2 * q] | f->pl.depth_le[2 * q + 1] << 8);
}

/* PSNR (dB) of two RGB888 images over the pixels where mask is set. */
static inline double ta_psnr(const uint8_t *a, const uint8_t *b,
                             const uint8_t *mask, size_t pixels, double *rms)
{
    double s = 0;
    size_t i, n = 0;
    int k;
    for (i = 0; i < pixels; i++) {
        if (mask && !mask[i])
            continue;
        for (k = 0; k < 3; k++) {
            double d = (double)a[3 * i + k] - b[3 * i + k];
            s += d * d;
        }
        n += 3;
    }
    if (!n)
        return 0;
    s /= (double)n;
    if (rms)
        *rms = sqrt(s);
    return s > 0 ? 10 * log10(255.0 * 255.0 / s) : 99;
}

#define TEX 32
#ifndef PI
#define PI 3.14159265358979323846
#endif

/* A known TEX x TEX texture: smooth coefficients and colours, 8-bit
 * exact (quantised like a PTM file, then read back). */
static inline void ta_known_texture(material *out)
{
    material raw;
    ptm2d p;
    char err[256];
    uint32_t x, y;
    size_t px = TEX * TEX;
    memset(&raw, 0, sizeof raw);
    raw.width = raw.height = TEX;
    raw.coef = malloc(6 * px * sizeof(float));
    raw.chroma = malloc(3 * px * sizeof(float));
    for (y = 0; y < TEX; y++)
        for (x = 0; x < TEX; x++) {
            double u = (x + 0.5) / TEX, v = (y + 0.5) / TEX;
            size_t q = (size_t)y * TEX + x;
            raw.coef[0 * px + q] = (float)(-0.30 + 0.10 * sin(2 * PI * u));
            raw.coef[1 * px + q] = (float)(-0.25 + 0.10 * cos(2 * PI * v));
            raw.coef[2 * px + q] = (float)(0.08 * sin(2 * PI * (u + v)));
            raw.coef[3 * px + q] = (float)(0.15 * cos(2 * PI * u));
            raw.coef[4 * px + q] = (float)(0.12 * sin(2 * PI * v));
            raw.coef[5 * px + q] = (float)(0.75 + 0.10 * sin(2 * PI * u * v));
            raw.chroma[0 * px + q] = (float)(0.9 - 0.3 * u);
            raw.chroma[1 * px + q] = (float)(0.4 + 0.5 * v);
            raw.chroma[2 * px + q] = (float)(0.3 + 0.3 * u * v);
        }
    if (material_to_ptm2d(&raw, &p, err, sizeof err) == 0) {
        material_from_ptm2d(&p, out, err, sizeof err);
        ptm2d_free(&p);
    }
    material_free(&raw);
}

/* Bilinear sample of plane k (rows top first) at (u, v), v up, repeat:
 * what GL_LINEAR does at level 0. */
static inline double ta_sample(const float *plane, double u, double v)
{
    double fx = u * TEX - 0.5, fy = v * TEX - 0.5, ax, ay, r = 0;
    long x0 = (long)floor(fx), y0 = (long)floor(fy);
    int i, j;
    ax = fx - x0;
    ay = fy - y0;
    for (j = 0; j < 2; j++)
        for (i = 0; i < 2; i++) {
            long x = ((x0 + i) % TEX + TEX) % TEX, y = ((y0 + j) % TEX + TEX) % TEX;
            double w = (i ? ax : 1 - ax) * (j ? ay : 1 - ay);
            r += w * plane[(size_t)(TEX - 1 - y) * TEX + (size_t)x];
        }
    return r;
}

/* A shadow of known shape: the base square [-1,1]^2 at z = 0 and an
 * occluder [-0.3,0.3]^2 at z = 0.5, normals +z, not normalised. 0, or -1
 * with a message. */
static inline int ta_occluder_scene(mesh *m, char *err, size_t cap)
{
    mesh_prepare_options po;
    uint32_t k;
    if (mesh_alloc(m, 8, 4, 1, 1) != 0)
        return -1;
    for (k = 0; k < 8; k++) {
        double sz = k < 4 ? 1 : 0.3;
        m->pos[k][0] = (float)((k & 1) ? sz : -sz);
        m->pos[k][1] = (float)((k & 2) ? sz : -sz);
        m->pos[k][2] = k < 4 ? 0.0f : 0.5f;
        m->nrm[k][2] = 1;
        m->uv[k][0] = (k & 1) ? 1.0f : 0.0f;
        m->uv[k][1] = (k & 2) ? 1.0f : 0.0f;
    }
    for (k = 0; k < 2; k++) { /* two triangles a square */
        uint32_t b = 4 * k;
        m->tri[2 * k][0] = b;
        m->tri[2 * k][1] = b + 1;
        m->tri[2 * k][2] = b + 3;
        m->tri[2 * k + 1][0] = b;
        m->tri[2 * k + 1][1] = b + 3;
        m->tri[2 * k + 1][2] = b + 2;
    }
    mesh_prepare_defaults(&po);
    po.normalise = 0;
    return mesh_prepare(m, &po, err, cap);
}

#endif
