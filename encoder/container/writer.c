/*
 * writer.c - see writer.h. The layout rules are spec §3 and §5: chunks in
 * index order at 64-byte aligned offsets, no gaps but zero padding.
 */
#define _POSIX_C_SOURCE 200809L
#include "writer.h"
#include "diag.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#define ZSTD_STATIC_LINKING_ONLY /* ZSTD_getCParams: the window rule of spec §7 */
#include <zstd.h>

#include "atomic_file.h"
#include "writer_internal.h"

#define ZSTD_WINDOW_LOG_MAX 23 /* spec §7 */

static int is_image(const ptlfw_writer *w)
{
    return w->desc.profile == PTLF_PROFILE_IMAGE_MODEL;
}

uint32_t ptlfw_image_planes(const ptlfw_image *m)
{
    return m->layout == PTLF_LAYOUT_RGB ? 3u * m->coef_count : m->coef_count;
}

int ptlfw_image_sampled(const ptlfw_image *m)
{
    return m->basis == PTLF_BASIS_RBF || m->basis == PTLF_BASIS_BILINEAR;
}

static void put16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}
static void put32(uint8_t *p, uint32_t v)
{
    put16(p, v & 0xffffu);
    put16(p + 2, v >> 16);
}
static void put64(uint8_t *p, uint64_t v)
{
    put32(p, (uint32_t)v);
    put32(p + 4, (uint32_t)(v >> 32));
}

static uint64_t align64(uint64_t x) { return (x + 63u) & ~(uint64_t)63u; }

static void encode_camera(uint8_t *r, const ptlf_camera *c)
{
    int i, j;
    memset(r, 0, PTLF_CAMERA_RECORD_SIZE);
    put32(r, c->width);
    put32(r + 4, c->height);
    r[8] = (uint8_t)c->projection;
    put32(r + 12, c->extent_q16);
    for (i = 0; i < 3; i++)
        put32(r + 16 + 4 * i, (uint32_t)c->position_q16[i]);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            put32(r + 28 + 12 * i + 4 * j, (uint32_t)c->axis_q30[i][j]);
    put32(r + 64, (uint32_t)c->depth_near_q16);
    put32(r + 68, (uint32_t)c->depth_far_q16);
    for (i = 0; i < 6; i++) {
        put32(r + 72 + 4 * i, c->scale_q24[0][i]);
        put32(r + 96 + 4 * i, c->scale_q24[1][i]);
        put16(r + 120 + 2 * i, (uint16_t)c->bias[0][i]);
        put16(r + 132 + 2 * i, (uint16_t)c->bias[1][i]);
    }
}

uint64_t ptlfw_add_entry(ptlfw_writer *w, uint32_t type, uint32_t camera,
                         uint32_t codec, uint32_t filter, uint32_t crc,
                         uint64_t stored_len, uint64_t raw_len)
{
    uint8_t *e = w->entries[w->next_chunk++];
    uint64_t at = w->next_offset;
    memset(e, 0, PTLF_INDEX_ENTRY_SIZE);
    put32(e, type);
    put32(e + 4, camera);
    e[8] = (uint8_t)codec;
    e[9] = (uint8_t)filter;
    put32(e + 12, crc);
    put64(e + 16, at);
    put64(e + 24, stored_len);
    put64(e + 32, raw_len);
    w->end = at + stored_len;
    w->next_offset = align64(w->end);
    return at;
}

/* Store one chunk at the next aligned offset and record its entry. */
static int put_chunk(ptlfw_writer *w, uint32_t type, uint32_t camera,
                     uint32_t codec, uint32_t filter, const uint8_t *stored,
                     uint64_t stored_len, uint64_t raw_len, char *err,
                     size_t cap)
{
    uint64_t at;
    if (w->next_chunk >= w->chunk_count) {
        msg(err, cap, "internal error: more chunks than planned");
        return -1;
    }
    at = ptlfw_add_entry(w, type, camera, codec, filter,
                         ptlf_crc32c(0, stored, (size_t)stored_len), stored_len,
                         raw_len);
    return atomic_file_write_at(&w->out, at, stored, (size_t)stored_len, err,
                                cap) != 0
               ? -1
               : 0;
}

static int ensure_scratch(ptlfw_writer *w, size_t need, char *err, size_t cap)
{
    int i;
    if (need <= w->scratch_cap)
        return 0;
    for (i = 0; i < 2; i++) {
        uint8_t *p = realloc(w->scratch[i], need);
        if (!p) {
            msg(err, cap, "out of memory (%zu bytes)", need);
            return -1;
        }
        w->scratch[i] = p;
    }
    w->scratch_cap = need;
    return 0;
}

static void delta_rows(uint8_t *dst, const uint8_t *src, size_t len,
                       uint32_t width, unsigned sample)
{
    size_t row = (size_t)width * sample, r, i;
    for (r = 0; r + row <= len; r += row) {
        if (sample == 1) {
            dst[r] = src[r];
            for (i = 1; i < width; i++)
                dst[r + i] = (uint8_t)(src[r + i] - src[r + i - 1]);
        } else {
            uint32_t prev = (uint32_t)src[r] | (uint32_t)src[r + 1] << 8;
            dst[r] = src[r];
            dst[r + 1] = src[r + 1];
            for (i = 1; i < width; i++) {
                uint32_t v = (uint32_t)src[r + 2 * i] |
                             (uint32_t)src[r + 2 * i + 1] << 8;
                put16(dst + r + 2 * i, (v - prev) & 0xffffu);
                prev = v;
            }
        }
    }
}

/* Compress src into w->scratch[slot]; returns the size or 0 on failure. */
static size_t compress_into(ptlfw_writer *w, int slot, const uint8_t *src,
                            size_t len)
{
    size_t r = ZSTD_compress2(w->zc, w->scratch[slot], w->scratch_cap, src,
                              len);
    return ZSTD_isError(r) ? 0 : r;
}

/* A per-camera plane: choose codec and filter, store it. */
static int put_plane(ptlfw_writer *w, uint32_t type, const uint8_t *raw,
                     size_t len, uint32_t width, char *err, size_t cap)
{
    unsigned sample = type == PTLF_CHUNK_DPTH ? 2u : 1u;
    size_t bound = ZSTD_compressBound(len), best = 0, alt = 0;
    uint8_t *filtered;
    uint32_t filter = PTLF_FILTER_NONE;
    if (w->opt.zstd_level <= 0)
        return put_chunk(w, type, w->next_camera, PTLF_CODEC_RAW,
                         PTLF_FILTER_NONE, raw, len, len, err, cap);
    if (ensure_scratch(w, bound > len ? bound : len, err, cap) != 0)
        return -1;
    if (w->opt.filter != PTLFW_FILTER_ON || type == PTLF_CHUNK_VISB)
        best = compress_into(w, 0, raw, len);
    if (w->opt.filter != PTLFW_FILTER_OFF && type != PTLF_CHUNK_VISB) {
        /* ROW_DELTA is defined on byte samples of whole pixels: never for
         * VISB's bits (spec §15.4) */
        filtered = malloc(len);
        if (!filtered) {
            msg(err, cap, "out of memory (%zu bytes)", len);
            return -1;
        }
        delta_rows(filtered, raw, len, width, sample);
        alt = compress_into(w, 1, filtered, len);
        free(filtered);
        if (alt && (!best || alt < best)) {
            best = alt;
            filter = PTLF_FILTER_ROW_DELTA;
        }
    }
    if (!best) {
        msg(err, cap, "zstd compression failed");
        return -1;
    }
    if (best >= len) /* incompressible: raw is smaller and usable in place */
        return put_chunk(w, type, w->next_camera, PTLF_CODEC_RAW,
                         PTLF_FILTER_NONE, raw, len, len, err, cap);
    return put_chunk(w, type, w->next_camera, PTLF_CODEC_ZSTD, filter,
                     w->scratch[filter == PTLF_FILTER_ROW_DELTA ? 1 : 0], best,
                     len, err, cap);
}

static int cmp_meta(const void *a, const void *b)
{
    const ptlfw_meta *x = a, *y = b;
    size_t lx = strlen(x->key), ly = strlen(y->key);
    int c = memcmp(x->key, y->key, lx < ly ? lx : ly);
    if (c)
        return c;
    return lx < ly ? -1 : lx > ly;
}

static int put_meta(ptlfw_writer *w, char *err, size_t cap)
{
    const ptlfw_desc *d = &w->desc;
    ptlfw_meta *sorted;
    uint8_t *buf, *p;
    size_t total = 4, i, j;
    int rc;
    if (d->meta_count > 256) {
        msg(err, cap, "too many metadata entries (%u, at most 256)",
            d->meta_count);
        return -1;
    }
    sorted = malloc(d->meta_count * sizeof *sorted);
    if (!sorted) {
        msg(err, cap, "out of memory");
        return -1;
    }
    memcpy(sorted, d->meta, d->meta_count * sizeof *sorted);
    qsort(sorted, d->meta_count, sizeof *sorted, cmp_meta);
    for (i = 0; i < d->meta_count; i++) {
        size_t kl = strlen(sorted[i].key);
        if (kl < 1 || kl > 255 || sorted[i].value_len > 65535) {
            msg(err, cap, "metadata key '%s': key must be 1..255 bytes, value "
                          "at most 65535", sorted[i].key);
            free(sorted);
            return -1;
        }
        for (j = 0; j < kl; j++)
            if ((unsigned char)sorted[i].key[j] < 0x21 ||
                (unsigned char)sorted[i].key[j] > 0x7e) {
                msg(err, cap, "metadata key '%s': only printable ASCII "
                              "without spaces", sorted[i].key);
                free(sorted);
                return -1;
            }
        if (i > 0 && cmp_meta(&sorted[i - 1], &sorted[i]) == 0) {
            msg(err, cap, "metadata key '%s' given twice", sorted[i].key);
            free(sorted);
            return -1;
        }
        total += 4 + kl + sorted[i].value_len;
    }
    if (total > 1048576) {
        msg(err, cap, "metadata too large (%zu bytes, at most 1 MiB)", total);
        free(sorted);
        return -1;
    }
    buf = malloc(total);
    if (!buf) {
        free(sorted);
        msg(err, cap, "out of memory");
        return -1;
    }
    put32(buf, d->meta_count);
    p = buf + 4;
    for (i = 0; i < d->meta_count; i++) {
        size_t kl = strlen(sorted[i].key);
        put16(p, (uint32_t)kl);
        put16(p + 2, (uint32_t)sorted[i].value_len);
        memcpy(p + 4, sorted[i].key, kl);
        if (sorted[i].value_len)
            memcpy(p + 4 + kl, sorted[i].value, sorted[i].value_len);
        p += 4 + kl + sorted[i].value_len;
    }
    rc = put_chunk(w, PTLF_CHUNK_META, PTLF_GLOBAL, PTLF_CODEC_RAW,
                   PTLF_FILTER_NONE, buf, total, total, err, cap);
    free(buf);
    free(sorted);
    return rc;
}

/* The index entry of a global chunk of n bytes whose bytes (and CRC) are
 * written by ptlfw_finish, when every record is final (CAMS, QUAN): its
 * place now. Returns its offset. */
static uint64_t reserve_global(ptlfw_writer *w, uint32_t type, size_t n)
{
    return ptlfw_add_entry(w, type, PTLF_GLOBAL, 0, 0, 0, n, n);
}

/* Profile 3's MODL, QUAN (its place only: written at finish) and VDIR. */
static int put_model(ptlfw_writer *w, char *err, size_t cap)
{
    const ptlfw_model *m = &w->model;
    uint8_t modl[16], *buf;
    size_t n, i;
    int rc;
    memset(modl, 0, sizeof modl);
    modl[0] = m->basis;
    modl[1] = m->coef_count;
    modl[2] = m->horizon;
    modl[3] = m->visibility;
    if (put_chunk(w, PTLF_CHUNK_MODL, PTLF_GLOBAL, 0, 0, modl, sizeof modl,
                  sizeof modl, err, cap) != 0)
        return -1;
    n = (size_t)8 * m->coef_count * w->desc.camera_count;
    w->quan_entry = w->next_chunk;
    w->quan_offset = reserve_global(w, PTLF_CHUNK_QUAN, n);
    if (!m->visibility)
        return 0;
    n = 8 + 8 * (size_t)m->dir_count + 6 * (size_t)m->dir_triangle_count;
    buf = calloc(1, n);
    if (!buf) {
        msg(err, cap, "out of memory");
        return -1;
    }
    put32(buf, m->dir_count);
    put32(buf + 4, m->dir_triangle_count);
    for (i = 0; i < m->dir_count; i++) {
        put16(buf + 8 + 8 * i, (uint16_t)m->dirs[i][0]);
        put16(buf + 10 + 8 * i, (uint16_t)m->dirs[i][1]);
        put16(buf + 12 + 8 * i, (uint16_t)m->dirs[i][2]);
    }
    for (i = 0; i < m->dir_triangle_count; i++) {
        uint8_t *t = buf + 8 + 8 * (size_t)m->dir_count + 6 * i;
        put16(t, m->dir_triangles[i][0]);
        put16(t + 2, m->dir_triangles[i][1]);
        put16(t + 4, m->dir_triangles[i][2]);
    }
    rc = put_chunk(w, PTLF_CHUNK_VDIR, PTLF_GLOBAL, 0, 0, buf, n, n, err, cap);
    free(buf);
    return rc;
}

/* Profile 4's MODL, QLIN and (sampled bases) BTAB. */
static int put_image(ptlfw_writer *w, char *err, size_t cap)
{
    const ptlfw_image *m = w->desc.image;
    uint32_t P = ptlfw_image_planes(m), nq = P + (m->layout == 0 ? 3u : 0u), i;
    uint8_t modl[16], *buf;
    size_t n;
    int rc;
    memset(modl, 0, sizeof modl);
    modl[0] = m->basis;
    modl[1] = m->coef_count;
    modl[4] = m->layout;
    put16(modl + 5, m->min_lz_q14);
    if (put_chunk(w, PTLF_CHUNK_MODL, PTLF_GLOBAL, 0, 0, modl, sizeof modl,
                  sizeof modl, err, cap) != 0)
        return -1;
    buf = calloc(nq, 8);
    if (!buf) {
        msg(err, cap, "out of memory");
        return -1;
    }
    for (i = 0; i < nq; i++) {
        put32(buf + 8 * i, (uint32_t)m->qlin[i][0]);
        put32(buf + 8 * i + 4, (uint32_t)m->qlin[i][1]);
    }
    rc = put_chunk(w, PTLF_CHUNK_QLIN, PTLF_GLOBAL, 0, 0, buf, 8 * (size_t)nq,
                   8 * (size_t)nq, err, cap);
    free(buf);
    if (rc || !ptlfw_image_sampled(m))
        return rc;
    {
        int rbf = m->basis == PTLF_BASIS_RBF;
        size_t N = m->sample_count, nv = 3 * ((size_t)m->coef_count + 1) * N;
        uint8_t *v;
        n = 16 + (rbf ? 8 * N : 0) + 4 * nv;
        buf = calloc(1, n);
        if (!buf) {
            msg(err, cap, "out of memory");
            return -1;
        }
        put32(buf, m->sample_count);
        put32(buf + 4, rbf ? 0 : m->grid);
        put32(buf + 8, rbf ? m->rbf_k_q16 : 0);
        for (i = 0; rbf && i < N; i++) {
            put16(buf + 16 + 8 * i, (uint16_t)m->samples[i][0]);
            put16(buf + 18 + 8 * i, (uint16_t)m->samples[i][1]);
            put16(buf + 20 + 8 * i, (uint16_t)m->samples[i][2]);
        }
        v = buf + 16 + (rbf ? 8 * N : 0);
        for (i = 0; i < nv; i++)
            put32(v + 4 * i, (uint32_t)m->values[i]);
        rc = put_chunk(w, PTLF_CHUNK_BTAB, PTLF_GLOBAL, 0, 0, buf, n, n, err,
                       cap);
        free(buf);
    }
    return rc;
}

static int put_globals(ptlfw_writer *w, char *err, size_t cap)
{
    const ptlfw_desc *d = &w->desc;
    size_t n = (size_t)d->camera_count * PTLF_CAMERA_RECORD_SIZE, i;
    uint8_t *buf;
    int rc;
    /* CAMS is entry 0; its place and size are fixed, its bytes at finish */
    reserve_global(w, PTLF_CHUNK_CAMS, n);

    n = 8 + 8 * (size_t)d->light_count;
    buf = calloc(1, n);
    if (!buf) {
        msg(err, cap, "out of memory");
        return -1;
    }
    put16(buf, d->tau_q14);
    put32(buf + 4, d->light_count);
    for (i = 0; i < d->light_count; i++) {
        uint8_t *l = buf + 8 + 8 * i;
        put16(l, (uint16_t)d->lights[i].dir_q14[0]);
        put16(l + 2, (uint16_t)d->lights[i].dir_q14[1]);
        put16(l + 4, (uint16_t)d->lights[i].dir_q14[2]);
        l[6] = d->lights[i].use;
    }
    rc = put_chunk(w, PTLF_CHUNK_LGHT, PTLF_GLOBAL, 0, 0, buf, n, n, err, cap);
    free(buf);
    if (rc)
        return rc;

    if (d->profile != PTLF_PROFILE_PTM_2D && !is_image(w)) {
        n = 4 + 6 * (size_t)d->triangle_count;
        buf = malloc(n);
        if (!buf) {
            msg(err, cap, "out of memory");
            return -1;
        }
        put32(buf, d->triangle_count);
        for (i = 0; i < d->triangle_count; i++) {
            put16(buf + 4 + 6 * i, d->triangles[i][0]);
            put16(buf + 6 + 6 * i, d->triangles[i][1]);
            put16(buf + 8 + 6 * i, d->triangles[i][2]);
        }
        rc = put_chunk(w, PTLF_CHUNK_TOPO, PTLF_GLOBAL, 0, 0, buf, n, n, err,
                       cap);
        free(buf);
        if (rc)
            return rc;
    }
    if (d->meta_count && put_meta(w, err, cap) != 0)
        return -1;
    if (is_model(w) && put_model(w, err, cap) != 0)
        return -1;
    if (is_image(w) && put_image(w, err, cap) != 0)
        return -1;
    for (i = 0; i < d->extra_count; i++)
        if (put_chunk(w, d->extra[i].type, PTLF_GLOBAL, PTLF_CODEC_RAW,
                      PTLF_FILTER_NONE, d->extra[i].data, d->extra[i].len,
                      d->extra[i].len, err, cap) != 0)
            return -1;
    return 0;
}

static uint32_t lf_profile(uint32_t profile)
{
    return profile == PTLF_PROFILE_LIGHT_FIELD ||
           profile == PTLF_PROFILE_LIGHT_FIELD_MODEL;
}

ptlfw_writer *ptlfw_open(const char *path, const ptlfw_desc *desc,
                         const ptlfw_options *opt, char *err, size_t cap)
{
    ptlfw_writer *w;
    uint32_t per_camera;
    if (ptlfw_check_desc(desc, err, cap) != 0)
        return NULL;
    w = calloc(1, sizeof *w);
    if (!w) {
        msg(err, cap, "out of memory");
        return NULL;
    }
    w->desc = *desc;
    if (desc->image) {
        w->image = *desc->image;
        w->desc.image = &w->image;
    }
    if (opt)
        w->opt = *opt;
    w->cameras = malloc(desc->camera_count * sizeof *w->cameras);
    per_camera = 2u + ((desc->flags & PTLF_FLAG_HAS_BACK) ? 1u : 0u) +
                 ((desc->flags & PTLF_FLAG_HAS_DEPTH) ? 1u : 0u);
    if (is_model(w)) /* CHRM, DPTH, LUMQ, HNRM?, VISB? */
        per_camera = 3u + desc->model->horizon + desc->model->visibility;
    if (desc->profile == PTLF_PROFILE_IMAGE_MODEL) /* LUMQ, CHRM for LUM */
        per_camera = 1u + (desc->image->layout == PTLF_LAYOUT_LUM);
    w->chunk_count = 2u + lf_profile(desc->profile) +
                     (desc->meta_count > 0) + desc->extra_count +
                     (is_model(w) ? 2u + desc->model->visibility : 0u) +
                     (is_image(w) ? 2u + ptlfw_image_sampled(desc->image) : 0u) +
                     per_camera * desc->camera_count;
    if (is_model(w)) {
        const ptlfw_model *m = desc->model;
        uint32_t i, nq = m->coef_count * desc->camera_count;
        w->model = *m;
        w->quan = malloc(nq * sizeof *w->quan);
        if (m->visibility) {
            w->dirs = malloc(m->dir_count * sizeof *w->dirs);
            w->dtri = malloc(m->dir_triangle_count * sizeof *w->dtri);
        }
        if (!w->quan || (m->visibility && (!w->dirs || !w->dtri))) {
            msg(err, cap, "out of memory");
            goto fail_mem;
        }
        for (i = 0; i < nq; i++) {
            w->quan[i].scale_q24 = desc->quan ? desc->quan[i].scale_q24 : 1;
            w->quan[i].bias = desc->quan ? desc->quan[i].bias : 0;
        }
        if (m->visibility) {
            memcpy(w->dirs, m->dirs, m->dir_count * sizeof *w->dirs);
            memcpy(w->dtri, m->dir_triangles,
                   m->dir_triangle_count * sizeof *w->dtri);
            w->model.dirs = (const int16_t(*)[3])w->dirs;
            w->model.dir_triangles = (const uint16_t(*)[3])w->dtri;
        }
        w->desc.model = &w->model;
        w->desc.quan = NULL;
        /* spec §4: profile 3 is written as 1.1 or later */
        if (w->opt.version_minor < 1)
            w->opt.version_minor = 1;
    }
    /* spec §4: profile 4 is written as 1.2 or later */
    if (is_image(w) && w->opt.version_minor < 2)
        w->opt.version_minor = 2;
    w->extra = desc->extra_count
                   ? malloc(desc->extra_count * sizeof *w->extra) : NULL;
    if (desc->extra_count && w->extra) {
        memcpy(w->extra, desc->extra, desc->extra_count * sizeof *w->extra);
        w->desc.extra = w->extra;
    }
    w->entries = calloc(w->chunk_count, PTLF_INDEX_ENTRY_SIZE);
    w->zc = ZSTD_createCCtx();
    if (!w->cameras || !w->entries || !w->zc ||
        (desc->extra_count && !w->extra)) {
        msg(err, cap, "out of memory");
        goto fail_mem;
    }
    memcpy(w->cameras, desc->cameras, desc->camera_count * sizeof *w->cameras);
    w->desc.cameras = w->cameras;
    if (w->opt.zstd_level > 0) {
        ZSTD_compressionParameters cp = ZSTD_getCParams(w->opt.zstd_level, 0, 0);
        int wl = cp.windowLog > ZSTD_WINDOW_LOG_MAX ? ZSTD_WINDOW_LOG_MAX
                                                    : (int)cp.windowLog;
        if (w->opt.zstd_level > ZSTD_maxCLevel()) {
            msg(err, cap, "zstd level %d out of range 1..%d", w->opt.zstd_level,
                ZSTD_maxCLevel());
            goto fail_mem;
        }
        ZSTD_CCtx_setParameter(w->zc, ZSTD_c_compressionLevel,
                               w->opt.zstd_level);
        ZSTD_CCtx_setParameter(w->zc, ZSTD_c_windowLog, wl);
        ZSTD_CCtx_setParameter(w->zc, ZSTD_c_contentSizeFlag, 1);
        ZSTD_CCtx_setParameter(w->zc, ZSTD_c_checksumFlag, 0);
    }
    if (atomic_file_open(&w->out, path, err, cap) != 0)
        goto fail_mem;
    w->next_offset =
        align64(PTLF_HEADER_SIZE + (uint64_t)PTLF_INDEX_ENTRY_SIZE * w->chunk_count);
    if (put_globals(w, err, cap) != 0) {
        ptlfw_abort(w);
        return NULL;
    }
    return w;
fail_mem:
    free(w->cameras);
    free(w->entries);
    free(w->extra);
    free(w->quan);
    free(w->dirs);
    free(w->dtri);
    ZSTD_freeCCtx(w->zc);
    free(w);
    return NULL;
}

static int put_depth(ptlfw_writer *w, const uint16_t *depth, size_t px,
                     uint32_t width, char *err, size_t cap);

int ptlfw_add_camera(ptlfw_writer *w, const uint8_t *lum_front,
                     const uint8_t *lum_back, const uint8_t *chroma,
                     const uint16_t *depth, char *err, size_t cap)
{
    const ptlf_camera *c;
    size_t px;
    int back = (w->desc.flags & PTLF_FLAG_HAS_BACK) != 0;
    int dep = (w->desc.flags & PTLF_FLAG_HAS_DEPTH) != 0;
    if (w->next_camera >= w->desc.camera_count) {
        msg(err, cap, "more cameras than declared (%u)", w->desc.camera_count);
        return -1;
    }
    if (is_model(w) || is_image(w)) {
        msg(err, cap, "internal: a profile %u camera goes through "
                      "ptlfw_add_camera_%s", w->desc.profile,
            is_model(w) ? "model" : "image");
        return -1;
    }
    if (!lum_front || !chroma || (back && !lum_back) || (dep && !depth)) {
        msg(err, cap, "camera %u: a plane the flags require is missing",
            w->next_camera);
        return -1;
    }
    c = &w->cameras[w->next_camera];
    px = (size_t)c->width * c->height;
    if (put_plane(w, PTLF_CHUNK_LUMF, lum_front, 6 * px, c->width, err, cap))
        return -1;
    if (back &&
        put_plane(w, PTLF_CHUNK_LUMB, lum_back, 6 * px, c->width, err, cap))
        return -1;
    if (put_plane(w, PTLF_CHUNK_CHRM, chroma, 3 * px, c->width, err, cap))
        return -1;
    if (dep && put_depth(w, depth, px, c->width, err, cap))
        return -1;
    w->next_camera++;
    return 0;
}

/* DPTH's little-endian bytes from native samples. */
static int put_depth(ptlfw_writer *w, const uint16_t *depth, size_t px,
                     uint32_t width, char *err, size_t cap)
{
    uint8_t *le = malloc(2 * px);
    size_t i;
    int rc;
    if (!le) {
        msg(err, cap, "out of memory");
        return -1;
    }
    for (i = 0; i < px; i++)
        put16(le + 2 * i, depth[i]);
    rc = put_plane(w, PTLF_CHUNK_DPTH, le, 2 * px, width, err, cap);
    free(le);
    return rc;
}

int ptlfw_add_camera_model(ptlfw_writer *w, const ptlfw_model_planes *p,
                           char *err, size_t cap)
{
    const ptlf_camera *c;
    const ptlfw_model *m = &w->model;
    size_t px;
    if (!is_model(w)) {
        msg(err, cap, "internal: not a profile 3 file");
        return -1;
    }
    if (w->next_camera >= w->desc.camera_count) {
        msg(err, cap, "more cameras than declared (%u)", w->desc.camera_count);
        return -1;
    }
    if (!p->lumq || !p->chroma || !p->depth || (m->horizon && !p->hnrm) ||
        (m->visibility && !p->visb)) {
        msg(err, cap, "camera %u: a plane the model requires is missing",
            w->next_camera);
        return -1;
    }
    c = &w->cameras[w->next_camera];
    px = (size_t)c->width * c->height;
    /* spec §5's camera group order: CHRM, DPTH, LUMQ, HNRM, VISB */
    if (put_plane(w, PTLF_CHUNK_CHRM, p->chroma, 3 * px, c->width, err, cap) ||
        put_depth(w, p->depth, px, c->width, err, cap) ||
        put_plane(w, PTLF_CHUNK_LUMQ, p->lumq, m->coef_count * px, c->width,
                  err, cap) ||
        (m->horizon && put_plane(w, PTLF_CHUNK_HNRM, p->hnrm, 2 * px,
                                 c->width, err, cap)) ||
        (m->visibility &&
         put_plane(w, PTLF_CHUNK_VISB, p->visb,
                   (size_t)m->dir_count * ((c->width + 7) / 8) * c->height,
                   c->width, err, cap)))
        return -1;
    w->next_camera++;
    return 0;
}

int ptlfw_add_camera_image(ptlfw_writer *w, const uint8_t *lumq,
                           const uint8_t *chroma, char *err, size_t cap)
{
    const ptlf_camera *c;
    const ptlfw_image *m = w->desc.image;
    size_t px;
    if (!is_image(w) || w->next_camera != 0) {
        msg(err, cap, "internal: not a profile 4 file, or camera 0 written");
        return -1;
    }
    if (!lumq || (m->layout == PTLF_LAYOUT_LUM && !chroma)) {
        msg(err, cap, "camera 0: a plane the model requires is missing");
        return -1;
    }
    c = &w->cameras[0];
    px = (size_t)c->width * c->height;
    /* spec §5's camera group order: CHRM, LUMQ */
    if ((m->layout == PTLF_LAYOUT_LUM &&
         put_plane(w, PTLF_CHUNK_CHRM, chroma, 3 * px, c->width, err, cap)) ||
        put_plane(w, PTLF_CHUNK_LUMQ, lumq, ptlfw_image_planes(m) * px,
                  c->width, err, cap))
        return -1;
    w->next_camera++;
    return 0;
}

int ptlfw_set_quan(ptlfw_writer *w, uint32_t c, const ptlfw_quan *rec,
                   char *err, size_t cap)
{
    uint32_t j;
    if (!is_model(w) || c >= w->desc.camera_count) {
        msg(err, cap, "internal: QUAN records of camera %u", c);
        return -1;
    }
    for (j = 0; j < w->model.coef_count; j++)
        if (!ptlfw_quan_ok(&rec[j])) {
            msg(err, cap, "camera %u coefficient %u: scale %u, bias %d break "
                          "rule Q1", c, j, rec[j].scale_q24, rec[j].bias);
            return -1;
        }
    memcpy(w->quan + (size_t)c * w->model.coef_count, rec,
           w->model.coef_count * sizeof *rec);
    return 0;
}

int ptlfw_set_camera(ptlfw_writer *w, uint32_t c, const ptlf_camera *cam,
                     char *err, size_t cap)
{
    const ptlf_camera *o;
    if (c >= w->desc.camera_count) {
        msg(err, cap, "camera %u: only %u cameras", c, w->desc.camera_count);
        return -1;
    }
    o = &w->cameras[c];
    if (cam->width != o->width || cam->height != o->height ||
        cam->projection != o->projection) {
        msg(err, cap, "camera %u: its size or projection changed", c);
        return -1;
    }
    w->cameras[c] = *cam;
    return 0;
}

/* The chunk types of a camera group, in order, for the file's flags
 * and model. */
uint64_t ptlfw_bytes_written(const ptlfw_writer *w) { return w->end; }

static void free_writer(ptlfw_writer *w)
{
    free(w->quan);
    free(w->dirs);
    free(w->dtri);
    free(w->extra);
    free(w->cameras);
    free(w->entries);
    free(w->scratch[0]);
    free(w->scratch[1]);
    ZSTD_freeCCtx(w->zc);
    free(w);
}

/* QUAN's bytes at the place put_model kept, and its CRC. */
static int put_quan(ptlfw_writer *w, char *err, size_t cap)
{
    size_t n = (size_t)w->model.coef_count * w->desc.camera_count, i;
    uint8_t *buf = calloc(n ? n : 1, 8);
    int rc;
    if (!buf) {
        msg(err, cap, "out of memory");
        return -1;
    }
    for (i = 0; i < n; i++) {
        put32(buf + 8 * i, w->quan[i].scale_q24);
        put16(buf + 8 * i + 4, (uint16_t)w->quan[i].bias);
    }
    put32(w->entries[w->quan_entry] + 12, ptlf_crc32c(0, buf, 8 * n));
    rc = atomic_file_write_at(&w->out, w->quan_offset, buf, 8 * n, err, cap);
    free(buf);
    return rc;
}

int ptlfw_finish(ptlfw_writer *w, char *err, size_t cap)
{
    static const uint8_t ident[12] = {0xAB, 0x50, 0x54, 0x4C, 0x46, 0x20,
                                      0x31, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
    uint8_t h[PTLF_HEADER_SIZE];
    size_t index_len = (size_t)w->chunk_count * PTLF_INDEX_ENTRY_SIZE;
    int rc;
    if (w->next_camera != w->desc.camera_count ||
        w->next_chunk != w->chunk_count) {
        msg(err, cap, "only %u of %u cameras were written", w->next_camera,
            w->desc.camera_count);
        ptlfw_abort(w);
        return -1;
    }
    {
        size_t n = (size_t)w->desc.camera_count * PTLF_CAMERA_RECORD_SIZE, i;
        uint8_t *buf = malloc(n), *e = w->entries[0];
        uint64_t at = PTLF_HEADER_SIZE + index_len;
        if (!buf) {
            msg(err, cap, "out of memory");
            ptlfw_abort(w);
            return -1;
        }
        for (i = 0; i < w->desc.camera_count; i++) {
            ptlf_camera cam = w->cameras[i];
            if (is_model(w) || is_image(w)) /* C6: scales, biases reserved */
                memset(cam.scale_q24, 0, sizeof cam.scale_q24),
                    memset(cam.bias, 0, sizeof cam.bias);
            encode_camera(buf + i * PTLF_CAMERA_RECORD_SIZE, &cam);
        }
        put32(e + 12, ptlf_crc32c(0, buf, n));
        rc = atomic_file_write_at(&w->out, align64(at), buf, n, err, cap);
        free(buf);
        if (rc != 0) {
            ptlfw_abort(w);
            return -1;
        }
    }
    if (is_model(w) && put_quan(w, err, cap) != 0) {
        ptlfw_abort(w);
        return -1;
    }
    memset(h, 0, sizeof h);
    memcpy(h, ident, sizeof ident);
    put16(h + 12, PTLF_VERSION_MAJOR);
    put16(h + 14, w->opt.version_minor);
    put32(h + 16, PTLF_HEADER_SIZE);
    put32(h + 20, w->desc.profile);
    put32(h + 24, w->desc.flags);
    put32(h + 28, w->desc.camera_count);
    put32(h + 32, w->chunk_count);
    put64(h + 40, PTLF_HEADER_SIZE);
    put64(h + 48, w->end);
    put32(h + 56, ptlf_crc32c(0, w->entries, index_len));
    put32(h + 60, ptlf_crc32c(0, h, 60));
    rc = atomic_file_write_at(&w->out, PTLF_HEADER_SIZE, w->entries,
                              index_len, err, cap);
    if (rc == 0)
        rc = atomic_file_write_at(&w->out, 0, h, sizeof h, err, cap);
    if (rc != 0) {
        ptlfw_abort(w);
        return -1;
    }
    rc = atomic_file_commit(&w->out, err, cap);
    free_writer(w);
    return rc;
}

void ptlfw_abort(ptlfw_writer *w)
{
    if (!w)
        return;
    atomic_file_abort(&w->out);
    free_writer(w);
}
