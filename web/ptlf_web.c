/*
 * ptlf_web.c - the runtime in a WebAssembly module (issue 17): the C
 * library functions the runtime needs (memcpy, memset), a bump allocator
 * over the module's memory, the zstd hook that calls JavaScript, and
 * flat-integer entry points for web/ptlf.js. The runtime itself is
 * the files of runtime/, unchanged, compiled with -DPTLF_NO_ZSTD -DPTLF_ZSTD_HOOK=1,
 * the profile 3 model (PTLF_MODEL=1, spec 1.1 §15) and the profile 4
 * image model (PTLF_IMAGE_MODEL=1, spec 1.2 §16) in.
 *
 * One file is open at a time (module state below); a page that wants two
 * instantiates the module twice. This file is not the runtime: it may keep
 * state, as any embedding does.
 */
#include "ptlf.h"

/* web/web.mk passes -DPTLF_MODEL=1 -DPTLF_IMAGE_MODEL=1: the page opens
 * every profile, and ptlf_relight_setup (its size depends on the switch)
 * is the runtime's own. */
#if !PTLF_MODEL || !PTLF_IMAGE_MODEL
#error "the WebAssembly module is built with profiles 3 and 4 (PTLF_MODEL=1, PTLF_IMAGE_MODEL=1)"
#endif

#define WEB_EXPORT(name) __attribute__((export_name(#name)))
#define WEB_IMPORT(name)                                                       \
    __attribute__((import_module("env"), import_name(#name)))

/* JavaScript: decompress one zstd frame into dst (raw bytes), 0 on success. */
WEB_IMPORT(zstd_decompress)
int js_zstd_decompress(const uint8_t *frame, size_t len, uint8_t *dst,
                       size_t raw);
/* JavaScript: copy len bytes of the file at offset into dst, 0 on success. */
WEB_IMPORT(file_read)
int js_file_read(uint32_t offset, void *dst, size_t len);

/* With -mbulk-memory these are single memory.copy / memory.fill. */
void *memcpy(void *d, const void *s, size_t n)
{
    __builtin_memcpy(d, s, n);
    return d;
}
void *memset(void *d, int c, size_t n)
{
    __builtin_memset(d, c, n);
    return d;
}

/* ---- memory: a bump allocator from __heap_base, reset per file ---- */

extern unsigned char __heap_base;
static uintptr_t heap_top;

static void forget_buffers(void);

/* Everything allocated is given back: the next file starts at __heap_base,
 * and no buffer of the last one (the strip) is used again. */
WEB_EXPORT(web_reset) void web_reset(void)
{
    heap_top = (uintptr_t)&__heap_base;
    forget_buffers();
}

/* n bytes, 64-byte aligned; 0 when memory cannot grow. */
WEB_EXPORT(web_alloc) void *web_alloc(uint32_t n)
{
    uintptr_t p, end, have;
    if (!heap_top)
        web_reset();
    p = (heap_top + 63u) & ~(uintptr_t)63u;
    end = p + n;
    if (end < p)
        return 0;
    have = __builtin_wasm_memory_size(0) * 65536u;
    if (end > have &&
        __builtin_wasm_memory_grow(0, (end - have + 65535u) / 65536u) ==
            (size_t)-1)
        return 0;
    heap_top = end;
    return (void *)p;
}

/* ---- the open file ---- */

static struct {
    const uint8_t *file;
    uint32_t size;
    ptlf_limits lim;
    ptlf_decoder dec;
    ptlf_info info;
    ptlf_status status;
    /* the camera relit by web_relight */
    uint32_t camera;
    ptlf_camera cam;
    ptlf_planes planes;
    uint8_t *cam_buf;
    size_t cam_buf_size;
    /* novel views */
    ptlf_renderer r;
    uint32_t r_ready;
    /* an RGB888 strip, expanded to RGBA for the canvas */
    uint8_t *strip;
    size_t strip_size;
    uint32_t out[16];
} W;

static int zstd_hook(void *user, const uint8_t *frame, size_t len,
                     uint8_t *dst, size_t raw);

static void forget_buffers(void)
{
    W.strip = 0;
    W.strip_size = 0;
    W.cam_buf = 0;
    W.cam_buf_size = 0;
    W.camera = 0xffffffffu;
    W.r_ready = 0;
}

static int read_cb(void *user, uint64_t offset, void *dst, size_t len)
{
    (void)user;
    if (offset > 0xffffffffu)
        return 1;
    return js_file_read((uint32_t)offset, dst, len);
}

static ptlf_status open_common(uint32_t size, int reader)
{
    size_t wsn;
    void *ws;
    ptlf_status s;
    W.r_ready = 0;
    W.camera = 0xffffffffu;
    W.cam_buf = 0;
    W.cam_buf_size = 0;
    ptlf_limits_default(&W.lim);
    W.lim.use_zstd = 0; /* zstd comes through the hook */
    if (reader)
        W.lim.io_block = 512;
    wsn = ptlf_workspace_size(&W.lim);
    ws = web_alloc((uint32_t)wsn);
    if (!ws)
        return PTLF_E_WORKSPACE;
    s = reader ? ptlf_open_reader(&W.dec, read_cb, 0, size, &W.lim, ws, wsn)
               : ptlf_open_memory(&W.dec, W.file, size, &W.lim, ws, wsn);
    if (s == PTLF_OK)
        s = ptlf_set_zstd_hook(&W.dec, zstd_hook, 0);
    if (s == PTLF_OK)
        s = ptlf_get_info(&W.dec, &W.info);
    W.status = s;
    return s;
}

/* Open size bytes at data (from web_alloc) in memory. */
WEB_EXPORT(web_open) int32_t web_open(const uint8_t *data, uint32_t size)
{
    W.file = data;
    W.size = size;
    return (int32_t)open_common(size, 0);
}

/* Open a file of size bytes read through JavaScript's file_read. */
WEB_EXPORT(web_open_reader) int32_t web_open_reader(uint32_t size)
{
    W.file = 0;
    W.size = size;
    return (int32_t)open_common(size, 1);
}

/* The header values: profile, flags, cameras, chunks, file size (low,
 * high), tau_q14, lights, triangles, meta entries, version major, minor,
 * the chunk of the last error, camera 0's width and height. */
WEB_EXPORT(web_info) uint32_t *web_info(void)
{
    ptlf_camera c0;
    const ptlf_info *in = &W.info;
    uint32_t v[15];
    int i;
    v[0] = in->profile;
    v[1] = in->flags;
    v[2] = in->camera_count;
    v[3] = in->chunk_count;
    v[4] = (uint32_t)in->file_size;
    v[5] = (uint32_t)(in->file_size >> 32);
    v[6] = in->tau_q14;
    v[7] = in->light_count;
    v[8] = in->triangle_count;
    v[9] = in->meta_count;
    v[10] = in->version_major;
    v[11] = in->version_minor;
    v[12] = ptlf_error_chunk(&W.dec);
    v[13] = v[14] = 0;
    if (W.status == PTLF_OK && ptlf_get_camera(&W.dec, 0, &c0) == PTLF_OK) {
        v[13] = c0.width;
        v[14] = c0.height;
    }
    for (i = 0; i < 15; i++)
        W.out[i] = v[i];
    return W.out;
}

WEB_EXPORT(web_status_name) const char *web_status_name(int32_t s)
{
    return ptlf_status_name((ptlf_status)s);
}
WEB_EXPORT(web_status_message) const char *web_status_message(int32_t s)
{
    return ptlf_status_message((ptlf_status)s);
}

/* ---- zstd through JavaScript, and the content checksum ---- */

/* XXH64 (the zstd frame's Content_Checksum is its low 32 bits, seed 0),
 * written from the published algorithm description. */
#define P1 0x9E3779B185EBCA87ull
#define P2 0xC2B2AE3D27D4EB4Full
#define P3 0x165667B19E3779F9ull
#define P4 0x85EBCA77C2B2AE63ull
#define P5 0x27D4EB2F165667C5ull
static uint64_t rotl64(uint64_t x, unsigned r)
{
    return x << r | x >> (64u - r);
}
static uint64_t rd64(const uint8_t *p)
{
    uint64_t v = 0;
    int i;
    for (i = 7; i >= 0; i--)
        v = v << 8 | p[i];
    return v;
}
static uint32_t rd32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
           (uint32_t)p[3] << 24;
}
static uint64_t xxh_round(uint64_t acc, uint64_t in)
{
    return rotl64(acc + in * P2, 31) * P1;
}
static uint64_t xxh_merge(uint64_t h, uint64_t v)
{
    return (h ^ xxh_round(0, v)) * P1 + P4;
}
static uint64_t xxh64(const uint8_t *p, size_t n)
{
    const uint8_t *end = p + n;
    uint64_t h;
    if (n >= 32) {
        uint64_t v1 = P1 + P2, v2 = P2, v3 = 0, v4 = 0ull - P1;
        for (; end - p >= 32; p += 32) {
            v1 = xxh_round(v1, rd64(p));
            v2 = xxh_round(v2, rd64(p + 8));
            v3 = xxh_round(v3, rd64(p + 16));
            v4 = xxh_round(v4, rd64(p + 24));
        }
        h = rotl64(v1, 1) + rotl64(v2, 7) + rotl64(v3, 12) + rotl64(v4, 18);
        h = xxh_merge(xxh_merge(xxh_merge(xxh_merge(h, v1), v2), v3), v4);
    } else {
        h = P5;
    }
    h += (uint64_t)n;
    for (; end - p >= 8; p += 8)
        h = rotl64(h ^ xxh_round(0, rd64(p)), 27) * P1 + P4;
    if (end - p >= 4) {
        h = rotl64(h ^ (uint64_t)rd32(p) * P1, 23) * P2 + P3;
        p += 4;
    }
    for (; p < end; p++)
        h = rotl64(h ^ *p * P5, 11) * P1;
    h ^= h >> 33;
    h *= P2;
    h ^= h >> 29;
    h *= P3;
    return h ^ h >> 32;
}

/* The runtime has checked the frame rules; JavaScript decodes, and here the
 * Content_Checksum (spec §7: SHOULD), which fzstd does not check. */
static int zstd_hook(void *user, const uint8_t *frame, size_t len,
                     uint8_t *dst, size_t raw)
{
    (void)user;
    if (js_zstd_decompress(frame, len, dst, raw) != 0)
        return 1;
    if ((frame[4] & 4u) &&
        (uint32_t)xxh64(dst, raw) != rd32(frame + len - 4))
        return 1;
    return 0;
}

/* ---- relighting a camera (the 2D PTM, a profile 4 image, or one camera
 * of a light field) ---- */

static uint8_t *strip_buffer(size_t n)
{
    if (n > W.strip_size) {
        W.strip = web_alloc((uint32_t)n);
        W.strip_size = W.strip ? n : 0;
    }
    return W.strip;
}

static ptlf_status load_camera(uint32_t camera)
{
    size_t need;
    ptlf_status s;
    if (W.status != PTLF_OK)
        return W.status;
    if (camera == W.camera)
        return PTLF_OK;
    s = ptlf_get_camera(&W.dec, camera, &W.cam);
    if (s == PTLF_OK)
        s = ptlf_camera_buffer_size(&W.dec, camera, &need);
    if (s != PTLF_OK)
        return s;
    if (need > W.cam_buf_size) {
        W.cam_buf = web_alloc((uint32_t)need);
        W.cam_buf_size = W.cam_buf ? need : 0;
        if (!W.cam_buf)
            return PTLF_E_BUFFER;
    }
    s = ptlf_decode_camera(&W.dec, camera, &W.planes, W.cam_buf,
                           W.cam_buf_size, 0);
    if (s == PTLF_OK)
        W.camera = camera;
    return s;
}

/* RGB888 rows to RGBA (alpha 255). */
static void rgb_to_rgba(const uint8_t *rgb, uint8_t *rgba, size_t pixels)
{
    size_t i;
    for (i = 0; i < pixels; i++) {
        rgba[4 * i] = rgb[3 * i];
        rgba[4 * i + 1] = rgb[3 * i + 1];
        rgba[4 * i + 2] = rgb[3 * i + 2];
        rgba[4 * i + 3] = 255;
    }
}

#define STRIP_ROWS 16u

/* Relight camera for the camera-frame light (lx, ly, lz) (any scale,
 * |component| <= 2^24) in a mode (ptlf_mode; 0 = spec §9, §15.5 for a
 * profile 3 camera's LUMQ/HNRM/VISB planes, or §16.8 for a profile 4
 * image: its P planes in LUMQ, CHRM for layout LUM) into rgba (width *
 * height * 4 bytes), as `ptlf relight` does. The mode parameters are
 * those of ptlf_mode_params; 0 takes the default. The other modes are the
 * paper's (PTLF_E_UNSUPPORTED for profiles 3 and 4). */
WEB_EXPORT(web_relight)
int32_t web_relight(uint32_t camera, int32_t lx, int32_t ly, int32_t lz,
                    uint32_t mode, uint32_t gain_q8, uint32_t kd_q14,
                    uint32_t ks_q14, uint32_t exponent, uint8_t *rgba)
{
    ptlf_relight_setup rs;
    ptlf_mode_params mp;
    int32_t l[3];
    uint32_t y, w, h;
    uint8_t *strip;
    ptlf_status s = load_camera(camera);
    if (s != PTLF_OK)
        return (int32_t)s;
    l[0] = lx;
    l[1] = ly;
    l[2] = lz;
    w = W.cam.width;
    h = W.cam.height;
    ptlf_mode_defaults(&mp);
    mp.mode = mode;
    if (gain_q8)
        mp.gain_q8 = gain_q8;
    if (kd_q14)
        mp.kd_q14 = kd_q14;
    if (ks_q14)
        mp.ks_q14 = ks_q14;
    if (exponent)
        mp.exponent = exponent;
    /* any profile: §9 with the camera record, or §15.5 with the camera's
     * QUAN records and VDIR (profile 3) */
    __builtin_memset(&rs, 0, sizeof rs);
    s = ptlf_relight_prepare_camera(&W.dec, camera, l, &rs);
    if (s != PTLF_OK)
        return (int32_t)s;
    strip = strip_buffer((size_t)w * STRIP_ROWS * 3);
    if (!strip)
        return PTLF_E_BUFFER;
    for (y = 0; y < h && s == PTLF_OK; y += STRIP_ROWS) {
        uint32_t n = h - y < STRIP_ROWS ? h - y : STRIP_ROWS;
        s = mode == PTLF_MODE_DEFAULT
                ? ptlf_relight_rows(&rs, &W.planes, y, n, PTLF_RGB888, strip,
                                    (size_t)w * 3)
                : ptlf_relight_rows_mode(&rs, &W.cam, &W.planes, &mp, y, n,
                                         PTLF_RGB888, strip, (size_t)w * 3);
        if (s == PTLF_OK)
            rgb_to_rgba(strip, rgba + (size_t)y * w * 4, (size_t)w * n);
    }
    return (int32_t)s;
}

/* ---- novel views ---- */

#define RENDER_SLOTS 6u /* as `ptlf view` */

WEB_EXPORT(web_render_init) int32_t web_render_init(void)
{
    ptlf_limits lim = W.dec.lim;
    uint32_t k, mw = 1, mh = 1;
    size_t wsn;
    void *ws;
    ptlf_status s;
    if (W.status != PTLF_OK)
        return (int32_t)W.status;
    if (W.r_ready)
        return PTLF_OK;
    /* Slot buffers sized by the file's cameras, not the format maximum. */
    for (k = 0; k < W.info.camera_count; k++) {
        ptlf_camera c;
        if (ptlf_get_camera(&W.dec, k, &c) == PTLF_OK) {
            mw = c.width > mw ? c.width : mw;
            mh = c.height > mh ? c.height : mh;
        }
    }
    lim.max_width = mw;
    lim.max_height = mh;
    lim.max_cameras = W.info.camera_count < 3 ? 3 : W.info.camera_count;
    W.dec.lim = lim; /* as the tool does: the renderer reads these limits */
    /* Sized by the open file, as `ptlf view`: a profile 3 camera with
     * visibility needs 16 + D/8 bytes a pixel, more than the limits tell;
     * 0 when the file's cameras do not fit this address space. */
    wsn = ptlf_render_workspace_size_for(&W.dec, RENDER_SLOTS, 0);
    ws = wsn ? web_alloc((uint32_t)wsn) : 0;
    if (!ws)
        return PTLF_E_WORKSPACE;
    s = ptlf_render_init(&W.r, &W.dec, ws, wsn, RENDER_SLOTS, 0);
    W.r_ready = s == PTLF_OK;
    return (int32_t)s;
}

/* A view (ptlf_view's fields: q16 eye, target, up; the light as a world
 * direction; tan(fov/2) q16; size; background 0xRRGGBB) into rgba. */
WEB_EXPORT(web_render)
int32_t web_render(const int32_t *p, uint32_t width, uint32_t height,
                   uint32_t background, uint8_t *rgba)
{
    ptlf_view v;
    uint32_t y, k;
    uint8_t *strip;
    ptlf_status s;
    if (!W.r_ready)
        return PTLF_E_STATE;
    for (k = 0; k < 3; k++) {
        v.eye_q16[k] = p[k];
        v.target_q16[k] = p[3 + k];
        v.up_q16[k] = p[6 + k];
        v.light_q16[k] = p[9 + k];
    }
    v.tan_half_fov_q16 = (uint32_t)p[12];
    v.width = width;
    v.height = height;
    v.background[0] = (uint8_t)(background >> 16);
    v.background[1] = (uint8_t)(background >> 8);
    v.background[2] = (uint8_t)background;
    s = ptlf_render_set_view(&W.r, &v);
    if (s != PTLF_OK)
        return (int32_t)s;
    strip = strip_buffer((size_t)width * STRIP_ROWS * 3);
    if (!strip)
        return PTLF_E_BUFFER;
    for (y = 0; y < height && s == PTLF_OK; y += STRIP_ROWS) {
        uint32_t n = height - y < STRIP_ROWS ? height - y : STRIP_ROWS;
        s = ptlf_render_rows(&W.r, y, n, PTLF_RGB888, strip,
                             (size_t)width * 3);
        if (s == PTLF_OK)
            rgb_to_rgba(strip, rgba + (size_t)y * width * 4,
                        (size_t)width * n);
    }
    return (int32_t)s;
}

/* ---- checks for the conformance vectors (web/test) ---- */

WEB_EXPORT(web_verify) int32_t web_verify(void)
{
    return W.status != PTLF_OK ? (int32_t)W.status
                               : (int32_t)ptlf_verify(&W.dec);
}

/* Decode chunk c into a fresh buffer (raw + stored bytes: room for the
 * staged frame of a reader-opened file), its CRC-32C in *crc. */
static ptlf_status decode_one(const ptlf_chunk *c, uint32_t *crc)
{
    uintptr_t mark = heap_top;
    size_t n = (size_t)c->raw_length + (size_t)c->stored_length;
    uint8_t *buf = web_alloc((uint32_t)n + 1u);
    ptlf_status s = buf ? ptlf_decode_chunk(&W.dec, c, buf, n, 0)
                        : PTLF_E_BUFFER;
    if (s == PTLF_OK && crc)
        *crc = ptlf_crc32c(0, buf, (size_t)c->raw_length);
    heap_top = mark;
    return s;
}

/* Every per-camera chunk in index order (the vectors' "decode" stage). */
WEB_EXPORT(web_decode_all) int32_t web_decode_all(void)
{
    uint32_t i;
    ptlf_status s = W.status;
    for (i = 0; s == PTLF_OK && i < W.info.chunk_count; i++) {
        ptlf_chunk c;
        s = ptlf_get_chunk(&W.dec, i, &c);
        if (s == PTLF_OK && c.camera != PTLF_GLOBAL)
            s = decode_one(&c, 0);
    }
    return (int32_t)s;
}

/* out: raw_length, CRC-32C of the decoded plane. */
WEB_EXPORT(web_plane) int32_t web_plane(uint32_t camera, uint32_t type)
{
    ptlf_chunk c;
    ptlf_status s = ptlf_find_chunk(&W.dec, camera, type, &c);
    W.out[0] = (uint32_t)c.raw_length;
    if (s == PTLF_OK)
        s = decode_one(&c, &W.out[1]);
    return (int32_t)s;
}

/* The per-pixel model (ptlf_get_model: spec 1.1 §15.1, §15.3; 1.2 §16.1,
 * §16.3); out: basis, coef_count, horizon, visibility, VDIR direction and
 * triangle counts, and for profile 4 layout, min_lz_q14, the plane count
 * P, BTAB's sample count N, grid G and rbf_k_q16 K (all 0 for profiles 1
 * and 2). */
WEB_EXPORT(web_model) int32_t web_model(void)
{
    ptlf_model_info m;
    ptlf_status s = W.status != PTLF_OK ? W.status : ptlf_get_model(&W.dec, &m);
    if (s != PTLF_OK)
        __builtin_memset(&m, 0, sizeof m);
    W.out[0] = m.basis;
    W.out[1] = m.coef_count;
    W.out[2] = m.horizon;
    W.out[3] = m.visibility;
    W.out[4] = m.direction_count;
    W.out[5] = m.vdir_triangle_count;
    W.out[6] = m.layout;
    W.out[7] = m.min_lz_q14;
    W.out[8] = m.plane_count;
    W.out[9] = m.sample_count;
    W.out[10] = m.grid;
    W.out[11] = m.rbf_k_q16;
    return (int32_t)s;
}

/* out: width, height, projection, extent_q16. */
WEB_EXPORT(web_camera) int32_t web_camera(uint32_t camera)
{
    ptlf_camera c;
    ptlf_status s = ptlf_get_camera(&W.dec, camera, &c);
    W.out[0] = c.width;
    W.out[1] = c.height;
    W.out[2] = c.projection;
    W.out[3] = c.extent_q16;
    return (int32_t)s;
}

/* Metadata entry i: key (NUL-terminated) into key[256]; out: value
 * length, CRC-32C of the value. */
WEB_EXPORT(web_meta) int32_t web_meta(uint32_t i, char *key)
{
    uintptr_t mark = heap_top;
    uint8_t *val = web_alloc(65536);
    uint32_t kl = 0, vl = 0;
    ptlf_status s = val ? ptlf_get_meta(&W.dec, i, key, 256, val, 65536, &kl,
                                        &vl)
                        : PTLF_E_BUFFER;
    W.out[0] = vl;
    W.out[1] = s == PTLF_OK ? ptlf_crc32c(0, val, vl) : 0;
    heap_top = mark;
    return (int32_t)s;
}

/* out: CRC-32C of camera's RGB888 relight (spec §9) for (lx, ly, lz). */
WEB_EXPORT(web_relight_crc)
int32_t web_relight_crc(uint32_t camera, int32_t lx, int32_t ly, int32_t lz)
{
    uintptr_t mark = heap_top;
    ptlf_relight_setup rs;
    int32_t l[3];
    uint8_t *rgb;
    size_t n;
    ptlf_status s;
    W.camera = 0xffffffffu; /* decode afresh, as the native runner does */
    W.cam_buf_size = 0;
    s = load_camera(camera);
    l[0] = lx;
    l[1] = ly;
    l[2] = lz;
    __builtin_memset(&rs, 0, sizeof rs);
    if (s == PTLF_OK)
        s = ptlf_relight_prepare_camera(&W.dec, camera, l, &rs);
    n = (size_t)W.cam.width * W.cam.height * 3;
    rgb = s == PTLF_OK ? web_alloc((uint32_t)n) : 0;
    if (s == PTLF_OK && !rgb)
        s = PTLF_E_BUFFER;
    if (s == PTLF_OK)
        s = ptlf_relight_rows(&rs, &W.planes, 0, W.cam.height, PTLF_RGB888,
                              rgb, (size_t)W.cam.width * 3);
    if (s == PTLF_OK)
        W.out[0] = ptlf_crc32c(0, rgb, n);
    heap_top = mark;
    W.camera = 0xffffffffu;
    W.cam_buf_size = 0;
    return (int32_t)s;
}

WEB_EXPORT(web_out) uint32_t *web_out(void) { return W.out; }
