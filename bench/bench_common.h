/*
 * bench_common.h - what the view and budget benchmarks share: 64-byte
 * aligned buffers (renderer and decoder workspaces want them), reading a
 * whole light field file into one, and a strip of a frame rendered on a
 * thread of its own.
 */
#ifndef PTLF_BENCH_COMMON_H
#define PTLF_BENCH_COMMON_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <unistd.h>

#include "ptlf.h"
#include "scene_builtin.h"

static inline void *alloc64(size_t n)
{
    return aligned_alloc(64, (n + 63) & ~(size_t)63);
}

/* The whole file in a 64-byte aligned buffer, *n its size; NULL when it
 * cannot be read. */
static inline uint8_t *bench_read_file(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    uint8_t *data = NULL;
    long len;
    if (!fp)
        return NULL;
    if (fseek(fp, 0, SEEK_END) == 0 && (len = ftell(fp)) > 0 &&
        fseek(fp, 0, SEEK_SET) == 0 && (data = alloc64((size_t)len)) &&
        fread(data, 1, (size_t)len, fp) != (size_t)len) {
        free(data);
        data = NULL;
    }
    fclose(fp);
    if (data)
        *n = (size_t)len;
    return data;
}

/* `ptlf synth` of cfg into memory (a temporary file, read and removed)
 * and a decoder open on it with limits of that size: *data (*size bytes)
 * and *ws are the caller's to free; *st gets synth's figures. 0, or -1 with a message on stderr. */
static inline int bench_synth_open(const synth_config *cfg, ptlf_decoder *dec,
                                   ptlf_limits *lim, uint8_t **data,
                                   size_t *size, uint8_t **ws,
                                   synth_stats *st)
{
    char path[128], err[512];
    size_t n = 0;
    snprintf(path, sizeof path, "/tmp/ptlf-bench-%d-%u.ptlf", (int)getpid(),
             cfg->cameras);
    if (synth_run(cfg, path, st, err, sizeof err) != 0) {
        fprintf(stderr, "synth: %s\n", err);
        return -1;
    }
    *data = bench_read_file(path, &n);
    unlink(path);
    ptlf_limits_default(lim);
    lim->max_width = lim->max_height = cfg->size;
    lim->max_cameras = cfg->cameras;
    *ws = alloc64(ptlf_workspace_size(lim));
    if (!*data || !*ws ||
        ptlf_open_memory(dec, *data, n, lim, *ws, ptlf_workspace_size(lim)) !=
            PTLF_OK) {
        fprintf(stderr, "synth: cannot open the light field\n");
        return -1;
    }
    *size = n;
    return 0;
}

/* Rows row0 .. row0+rows-1 of a frame by one renderer (a thread's job). */
typedef struct strip_job {
    ptlf_renderer *r;
    uint32_t row0, rows;
    uint8_t *dst;
    size_t stride;
    ptlf_status s;
} strip_job;

static inline void *render_strip(void *p)
{
    strip_job *j = p;
    j->s = ptlf_render_rows(j->r, j->row0, j->rows, PTLF_RGB888, j->dst,
                            j->stride);
    return NULL;
}

#endif
