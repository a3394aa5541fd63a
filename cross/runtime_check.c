/*
 * runtime_check.c - every output of the runtime as checksums, one line
 * each, for the files named on the command line: info and camera records,
 * every plane through the memory and the reader path, relight of every
 * camera at several lights (both hemispheres and the blend band) into
 * RGB888 and RGB565 in strips, the four viewer modes, and novel views in
 * both formats with and without plane buffers.
 *
 * The same program runs on the host and under qemu-user on the cross
 * targets (big-endian powerpc, 32-bit arm); the outputs must be the same
 * bytes. RGB565 pixels are native-endian uint16, so they are checksummed
 * as values (little-endian bytes) to compare across byte orders. zstd is
 * off on every side, so compressed chunks give the same refusal.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ptlf.h"
#include "../tests/memory_source.h"

static int errors;

/* CRC of 32-bit values as little-endian bytes. */
static uint32_t crc_u32(uint32_t crc, uint32_t v)
{
    uint8_t b[4];
    b[0] = (uint8_t)v;
    b[1] = (uint8_t)(v >> 8);
    b[2] = (uint8_t)(v >> 16);
    b[3] = (uint8_t)(v >> 24);
    return ptlf_crc32c(crc, b, 4);
}

/* CRC of a strip of pixels: bytes for RGB888, values for RGB565. */
static uint32_t crc_pixels(uint32_t crc, const uint8_t *p, size_t w,
                           size_t rows, size_t stride, ptlf_pixel_format fmt)
{
    size_t r, i;
    for (r = 0; r < rows; r++) {
        const uint8_t *row = p + r * stride;
        if (fmt == PTLF_RGB888) {
            crc = ptlf_crc32c(crc, row, 3 * w);
        } else {
            for (i = 0; i < w; i++) {
                uint16_t v;
                uint8_t b[2];
                memcpy(&v, row + 2 * i, 2);
                b[0] = (uint8_t)v;
                b[1] = (uint8_t)(v >> 8);
                crc = ptlf_crc32c(crc, b, 2);
            }
        }
    }
    return crc;
}

static uint32_t crc_camera(const ptlf_camera *c)
{
    uint32_t crc = 0;
    int i, j;
    crc = crc_u32(crc, c->width);
    crc = crc_u32(crc, c->height);
    crc = crc_u32(crc, c->projection);
    crc = crc_u32(crc, c->extent_q16);
    for (i = 0; i < 3; i++) {
        crc = crc_u32(crc, (uint32_t)c->position_q16[i]);
        for (j = 0; j < 3; j++)
            crc = crc_u32(crc, (uint32_t)c->axis_q30[i][j]);
    }
    crc = crc_u32(crc, (uint32_t)c->depth_near_q16);
    crc = crc_u32(crc, (uint32_t)c->depth_far_q16);
    for (i = 0; i < 2; i++)
        for (j = 0; j < 6; j++) {
            crc = crc_u32(crc, c->scale_q24[i][j]);
            crc = crc_u32(crc, (uint32_t)(int32_t)c->bias[i][j]);
        }
    return crc;
}

static uint32_t crc_setup(const ptlf_relight_setup *s)
{
    uint32_t crc = 0;
    int k;
    for (k = 0; k < 6; k++) {
        crc = crc_u32(crc, (uint32_t)s->wf[k]);
        crc = crc_u32(crc, (uint32_t)s->wb[k]);
    }
    crc = crc_u32(crc, (uint32_t)s->k);
    crc = crc_u32(crc, s->use_front | (uint32_t)s->use_back << 8 |
                           (uint32_t)s->alpha_q14 << 16);
    crc = crc_u32(crc, (uint32_t)(int32_t)s->lx_q14);
    crc = crc_u32(crc, (uint32_t)(int32_t)s->ly_q14);
    crc = crc_u32(crc, (uint32_t)(int32_t)s->lz_q14);
#if PTLF_IMAGE_MODEL
    if (s->model == 2) { /* profile 4 (spec 1.2 §16.8) */
        for (k = 0; k < (int)(3 * PTLF_IMAGE_PLANES_MAX); k++)
            crc = crc_u32(crc, (uint32_t)s->iw[k]);
        for (k = 0; k < 3; k++) {
            crc = crc_u32(crc, (uint32_t)s->ik[k]);
            crc = crc_u32(crc, (uint32_t)s->cs[k] ^ (uint32_t)s->co[k] << 1);
        }
        crc = crc_u32(crc, s->layout | (uint32_t)s->shift_e << 8 |
                               (uint32_t)s->planes << 16 |
                               (uint32_t)s->coef_count << 24);
        return crc;
    }
#endif
    if (s->model) { /* profile 3 (spec 1.1 §15.5) */
        for (k = 0; k < PTLF_MODEL_K_MAX; k++)
            crc = crc_u32(crc, (uint32_t)s->w[k]);
        for (k = 0; k < 3; k++)
            crc = crc_u32(crc, s->omega[k] | (uint32_t)s->dir[k] << 16);
        crc = crc_u32(crc, s->horizon | (uint32_t)s->visibility << 8 |
                               (uint32_t)s->vis_all << 16);
    }
    return crc;
}

static void *aligned(size_t n)
{
    n = (n + 63) & ~(size_t)63;
    return n ? aligned_alloc(64, n) : NULL;
}

/* Lights in the camera frame: straight on, oblique, grazing (blend band
 * for tau 0.15), behind (back hemisphere), and unnormalised/small. */
static const int32_t lights[][3] = {
    {0, 0, 16384},    {6000, -4000, 14000}, {16000, 3000, 800},
    {-9000, 9000, -9000}, {3, -2, 1},       {-16777216, 16777216, 4000000}};
#define NLIGHTS (sizeof lights / sizeof lights[0])

static void check_relight(ptlf_decoder *d, const ptlf_info *in, uint32_t ci,
                          const ptlf_planes *pl)
{
    ptlf_camera cam;
    size_t li, w, h;
    uint8_t *img;
    if (ptlf_get_camera(d, ci, &cam) != PTLF_OK)
        return;
    w = cam.width;
    h = cam.height;
    img = malloc(w * h * 3 + 1);
    for (li = 0; li < NLIGHTS; li++) {
        ptlf_relight_setup rs;
        uint32_t c888 = 0, c565 = 0;
        int f;
        /* profile 3 through the decoder (its QUAN and VDIR), the others
         * through the camera record */
        ptlf_status s =
            in->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL ||
                    in->profile == PTLF_PROFILE_IMAGE_MODEL
                ? ptlf_relight_prepare_camera(d, ci, lights[li], &rs)
                : ptlf_relight_prepare(&cam, in->flags & PTLF_FLAG_HAS_BACK,
                                       in->tau_q14, lights[li], &rs);
        if (s != PTLF_OK) {
            printf("  relight %u light %u: %s\n", ci, (unsigned)li,
                   ptlf_status_name(s));
            continue;
        }
        for (f = 0; f < 2; f++) {
            ptlf_pixel_format fmt = f ? PTLF_RGB565 : PTLF_RGB888;
            size_t bpp = f ? 2 : 3, stride = w * bpp + 4, y = 0, n = 3;
            uint32_t crc = 0;
            /* Strips of 3 rows (the last one shorter). */
            free(img);
            img = malloc(stride * n + 1);
            while (y < h) {
                size_t rows = h - y < n ? h - y : n;
                s = ptlf_relight_rows(&rs, pl, (uint32_t)y, (uint32_t)rows,
                                      fmt, img, stride);
                if (s != PTLF_OK)
                    break;
                crc = crc_pixels(crc, img, w, rows, stride, fmt);
                y += rows;
            }
            if (s != PTLF_OK)
                crc = 0xdead0000u | (uint32_t)s;
            if (f)
                c565 = crc;
            else
                c888 = crc;
        }
        printf("  relight %u light %u: setup %08x rgb888 %08x rgb565 %08x\n",
               ci, (unsigned)li, crc_setup(&rs), c888, c565);
        if (li == 1) {
            uint32_t m;
            for (m = 0; m < 4; m++) {
                ptlf_mode_params mp;
                ptlf_mode_defaults(&mp);
                mp.mode = m;
                free(img);
                img = malloc(w * h * 3 + 1);
                s = ptlf_relight_rows_mode(&rs, &cam, pl, &mp, 0,
                                           (uint32_t)h, PTLF_RGB888, img,
                                           w * 3);
                printf("  mode %u camera %u: %s %08x\n", m, ci,
                       ptlf_status_name(s),
                       s == PTLF_OK ? crc_pixels(0, img, w, h, w * 3,
                                                 PTLF_RGB888)
                                    : 0u);
            }
        }
    }
    free(img);
}

/* Novel views through a decoder opened with limits fitted to the file
 * (the render workspace follows the decoder's limits). */
static void check_render(const uint8_t *data, size_t size,
                         const ptlf_info *in, uint32_t maxw, uint32_t maxh,
                         int reader, uint32_t slots, uint32_t in_place_only)
{
    static const ptlf_view views[2] = {
        {{0, 0, 5 << 16}, {0, 0, 0}, {0, 1 << 16, 0}, {1 << 16, 1 << 16, 1 << 16},
         30000, 40, 32, {10, 20, 30}},
        {{3 << 16, 2 << 16, -(3 << 16)}, {0, 0, 0}, {0, 1 << 16, 0},
         {-(1 << 16), 0, -(1 << 16)}, 24000, 48, 36, {0, 0, 0}}};
    const char *tag = reader ? "buffered" : "in-place";
    ptlf_renderer r;
    ptlf_decoder dec, *d = &dec;
    ptlf_limits lim;
    src sr;
    size_t need, nd;
    void *ws, *wd;
    ptlf_status s;
    int v, f;
    sr.p = data;
    sr.n = size;
    ptlf_limits_default(&lim);
    lim.use_zstd = 0;
    lim.max_cameras = in->camera_count;
    lim.max_chunks = in->chunk_count;
    lim.max_width = maxw;
    lim.max_height = maxh;
    lim.io_block = 512;
    nd = ptlf_workspace_size(&lim);
    wd = aligned(nd);
    s = reader ? ptlf_open_reader(d, read_cb, &sr, size, &lim, wd, nd)
               : ptlf_open_memory(d, data, size, &lim, wd, nd);
    need = ptlf_render_workspace_size(&lim, slots, in_place_only);
    ws = aligned(need);
    if (s == PTLF_OK)
        s = ptlf_render_init(&r, d, ws, need, slots, in_place_only);
    if (s != PTLF_OK) {
        printf("  render %s: init %s\n", tag, ptlf_status_name(s));
        free(ws);
        free(wd);
        return;
    }
    for (v = 0; v < 2; v++) {
        s = ptlf_render_set_view(&r, &views[v]);
        if (s != PTLF_OK) {
            printf("  render %s view %d: %s\n", tag, v, ptlf_status_name(s));
            continue;
        }
        for (f = 0; f < 2; f++) {
            ptlf_pixel_format fmt = f ? PTLF_RGB565 : PTLF_RGB888;
            size_t w = views[v].width, h = views[v].height, bpp = f ? 2 : 3;
            size_t stride = w * bpp, y;
            uint8_t *strip = malloc(stride * 8);
            uint32_t crc = 0;
            for (y = 0; y < h && s == PTLF_OK; y += 8) {
                size_t rows = h - y < 8 ? h - y : 8;
                s = ptlf_render_rows(&r, (uint32_t)y, (uint32_t)rows, fmt,
                                     strip, stride);
                if (s == PTLF_OK)
                    crc = crc_pixels(crc, strip, w, rows, stride, fmt);
            }
            free(strip);
            printf("  render %s view %d %s: %s %08x loads %u misses %u "
                   "refined %u marched %u\n",
                   tag, v, f ? "rgb565" : "rgb888", ptlf_status_name(s), crc,
                   r.loads, r.misses, r.refined, r.marched);
        }
    }
    free(ws);
    free(wd);
}

static void check_file(const char *path)
{
    size_t size = 0;
    uint8_t *data = read_all(path, &size);
    const char *base = strrchr(path, '/');
    ptlf_limits lim, lim_r;
    ptlf_decoder dm, dr;
    ptlf_info in;
    void *wsm, *wsr;
    size_t nm, nr;
    src sr;
    ptlf_status s, s2;
    uint32_t ci, maxw = 1, maxh = 1;
    base = base ? base + 1 : path;
    if (!data) {
        printf("%s: unreadable\n", base);
        errors++;
        return;
    }
    sr.p = data;
    sr.n = size;
    ptlf_limits_default(&lim);
    lim.use_zstd = 0;
    lim_r = lim;
    lim_r.io_block = 512;
    nm = ptlf_workspace_size(&lim);
    nr = ptlf_workspace_size(&lim_r);
    wsm = aligned(nm);
    wsr = aligned(nr);
    s = ptlf_open_memory(&dm, data, size, &lim, wsm, nm);
    s2 = ptlf_open_reader(&dr, read_cb, &sr, size, &lim_r, wsr, nr);
    printf("%s: open %s / %s", base, ptlf_status_name(s),
           ptlf_status_name(s2));
    if (s != PTLF_OK || s2 != PTLF_OK) {
        printf(" chunk %u\n", ptlf_error_chunk(&dm));
        goto out;
    }
    s = ptlf_verify(&dm);
    s2 = ptlf_verify(&dr);
    printf(", verify %s / %s\n", ptlf_status_name(s), ptlf_status_name(s2));
    if (s != PTLF_OK) { /* reopen: verify errors are sticky */
        ptlf_open_memory(&dm, data, size, &lim, wsm, nm);
        ptlf_open_reader(&dr, read_cb, &sr, size, &lim_r, wsr, nr);
    }
    ptlf_get_info(&dm, &in);
    printf("  info %u.%u profile %u flags %u cameras %u chunks %u size %llu "
           "tau %u lights %u triangles %u meta %u\n",
           in.version_major, in.version_minor, in.profile, in.flags,
           in.camera_count, in.chunk_count, (unsigned long long)in.file_size,
           in.tau_q14, in.light_count, in.triangle_count, in.meta_count);
    for (ci = 0; ci < in.light_count; ci++) {
        int16_t dir[3];
        uint8_t use;
        if (ptlf_get_light(&dm, ci, dir, &use) == PTLF_OK && ci < 2)
            printf("  light %u: %d %d %d use %u\n", ci, dir[0], dir[1],
                   dir[2], use);
    }
    for (ci = 0; ci < in.meta_count; ci++) {
        char key[256];
        uint8_t val[512];
        uint32_t kl, vl;
        s = ptlf_get_meta(&dm, ci, key, sizeof key, val, sizeof val, &kl, &vl);
        printf("  meta %u: %s %s %u %08x\n", ci, ptlf_status_name(s),
               s == PTLF_OK ? key : "-", vl,
               s == PTLF_OK ? ptlf_crc32c(0, val, vl) : 0u);
    }
    for (ci = 0; ci < in.camera_count; ci++) {
        ptlf_camera cam;
        ptlf_planes pm, pr;
        size_t need = 0;
        uint8_t *bm, *br;
        size_t px;
        uint32_t crc[2][4];
        int path_i, k;
        s = ptlf_get_camera(&dm, ci, &cam);
        if (s != PTLF_OK)
            continue;
        px = (size_t)cam.width * cam.height;
        if (cam.width > maxw)
            maxw = cam.width;
        if (cam.height > maxh)
            maxh = cam.height;
        ptlf_camera_buffer_size(&dm, ci, &need);
        bm = malloc(need + 1);
        br = malloc(need + 1);
        s = ptlf_decode_camera(&dm, ci, &pm, bm, need, 0);
        s2 = ptlf_decode_camera(&dr, ci, &pr, br, need, 0);
        memset(crc, 0, sizeof crc);
        for (path_i = 0; path_i < 2; path_i++) {
            const ptlf_planes *p = path_i ? &pr : &pm;
            if ((path_i ? s2 : s) != PTLF_OK)
                continue;
            /* profile 3: LUMQ and HNRM in the places of LUMF and LUMB,
             * VISB folded into the CHRM CRC */
            if (p->lum_front)
                crc[path_i][0] = ptlf_crc32c(0, p->lum_front, 6 * px);
            else {
                /* profile 3: k = 9 planes; profile 4: P planes (§16.4) */
                ptlf_model_info mi;
                ptlf_get_model(&dm, &mi);
                crc[path_i][0] = ptlf_crc32c(
                    0, p->lum_model,
                    (in.profile == PTLF_PROFILE_IMAGE_MODEL ? mi.plane_count
                                                            : 9u) * px);
            }
            crc[path_i][1] =
                p->lum_back    ? ptlf_crc32c(0, p->lum_back, 6 * px)
                : p->horizon   ? ptlf_crc32c(0, p->horizon, 2 * px)
                               : 0;
            /* profile 4 has CHRM only in layout LUM */
            crc[path_i][2] = p->chroma ? ptlf_crc32c(0, p->chroma, 3 * px) : 0;
            if (p->visibility) {
                ptlf_model_info mi;
                ptlf_get_model(&dm, &mi);
                crc[path_i][2] = ptlf_crc32c(
                    crc[path_i][2], p->visibility,
                    (size_t)mi.direction_count * ((cam.width + 7) / 8) *
                        cam.height);
            }
            crc[path_i][3] =
                p->depth_le ? ptlf_crc32c(0, p->depth_le, 2 * px) : 0;
        }
        for (k = 0; k < 4; k++)
            if (crc[0][k] != crc[1][k]) {
                printf("  ERROR camera %u plane %d: memory and reader differ\n",
                       ci, k);
                errors++;
            }
        printf("  camera %u: record %08x decode %s/%s planes %08x %08x %08x "
               "%08x\n",
               ci, crc_camera(&cam), ptlf_status_name(s),
               ptlf_status_name(s2), crc[0][0], crc[0][1], crc[0][2],
               crc[0][3]);
        if (s == PTLF_OK)
            check_relight(&dm, &in, ci, &pm);
        free(bm);
        free(br);
    }
    if (in.profile != PTLF_PROFILE_PTM_2D &&
        in.profile != PTLF_PROFILE_IMAGE_MODEL) { /* light fields, profile 3 too */
        check_render(data, size, &in, maxw, maxh, 0, 3, 1);
        check_render(data, size, &in, maxw, maxh, 1, 4, 0);
    }
out:
    free(wsm);
    free(wsr);
    free(data);
}

int main(int argc, char **argv)
{
    int i;
    printf("crc32c check %08x\n", ptlf_crc32c(0, "123456789", 9));
    for (i = 1; i < argc; i++)
        check_file(argv[i]);
    return errors ? 1 : 0;
}
