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

/* Relight the decoded camera under a camera-frame light (any scale). */
static inline int ta_relight(ta_file *f, const double l[3], uint8_t *rgb)
{
    ptlf_relight_setup s;
    int32_t q[3];
    int k;
    for (k = 0; k < 3; k++)
        q[k] = (int32_t)lround(l[k] * 65536);
    if (ptlf_relight_prepare(&f->cam, f->info.flags & PTLF_FLAG_HAS_BACK,
                             f->info.tau_q14, q, &s) != PTLF_OK)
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

#endif
