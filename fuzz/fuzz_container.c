/*
 * fuzz_container.c - libFuzzer target over every runtime entry point that
 * reads untrusted bytes.
 *
 * Input: a .ptlf container, optionally followed by a parameter trailer
 * (fuzz_common.h, fz_split; layout in parse_params below). The same bytes
 * are opened twice, with ptlf_open_memory and with ptlf_open_reader, and
 * every result of the two decoders must agree (status, error chunk, info,
 * cameras, lights, triangles, metadata, chunks, decoded bytes, planes,
 * relit pixels, verify). Beyond the differential checks, files the runtime
 * accepts are checked against the spec by independent oracles: layout and
 * index rules, camera/light/topology/metadata rules, chunk decoding (zstd
 * one-shot decompression + reference unfilter) and a reference §9 relight.
 * Any disagreement, unknown status, canary hit or out-of-file read aborts.
 */
#include "fuzz_common.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef PTLF_NO_ZSTD
#define ZSTD_STATIC_LINKING_ONLY
#include <zstd.h>
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Per-input work caps: keep executions fast. */
#define CAP_CHUNKS 512u            /* index entries walked */
#define CAP_CHUNK_RAW (1u << 20)   /* bytes of one decoded chunk */
#define CAP_DECODE_TOTAL (6u << 20) /* bytes decoded per input */
#define CAP_CAMERAS 256u           /* camera records checked */
#define CAP_RELIT_CAMERAS 3u       /* cameras decoded and relit */
#define CAP_CAMERA_BUF (4u << 20)  /* ptlf_decode_camera buffer */
#define CAP_RELIT_PIXELS (1u << 17) /* relit pixels per input */
#define CAP_LIGHTS 1024u
#define CAP_REOPENS 24

/* ------------------------------------------------------------------ */
/* Parameters (trailer bytes at fixed offsets; missing bytes are 0).   */

#define M_FIXUPS 7u       /* FZ_FIX_* bits */
#define M_KEEP_TRAILER 8u /* container = whole input (R8 path) */
#define M_NO_CRC 16u      /* PTLF_DECODE_NO_CRC */
#define M_TRUNCATE 32u    /* cut `trunc` bytes off the container */
#define M_FAULTS 64u      /* a third, failing reader */
#define M_LIMITS 128u     /* apply the limit fields */

#define L_CAMERAS 1u
#define L_DIMS 2u
#define L_CHUNKS 4u
#define L_IO_BLOCK 8u
#define L_NO_ZSTD 16u
#define L_WORKSPACE 32u
#define L_INVALID 64u
#define L_IO_ANY 128u

#define R_FLIP_BACK 1u  /* has_back argument opposite to the file */
#define R_PARAM_TAU 2u  /* tau from the trailer instead of the file */
#define R_SHORT_STRIDE 4u
#define R_BAD_FORMAT 8u

typedef struct params {
    uint8_t mode, trunc, limit_bits, ws_mode, relight_bits, fmt;
    uint16_t fault_at, tau, row0, rows, key_cap, value_cap;
    uint8_t stride_slack, dst_slack;
    uint32_t extra_camera, cambuf_shrink;
    ptlf_mode_params mp; /* for ptlf_relight_rows_mode */
    int32_t light[3];
    ptlf_limits lim;
    int lim_valid;
} params;

static void parse_params(const uint8_t *t, size_t n, params *p)
{
    fz_src s;
    uint16_t cams, w, h;
    uint32_t chunks, io;
    uint8_t inval;
    fz_src_init(&s, t, n);
    p->mode = fz_u8(&s);         /* 0 */
    p->trunc = fz_u8(&s);        /* 1 */
    p->fault_at = fz_u16(&s);    /* 2 */
    p->limit_bits = fz_u8(&s);   /* 4 */
    cams = fz_u16(&s);           /* 5 */
    w = fz_u16(&s);              /* 7 */
    h = fz_u16(&s);              /* 9 */
    chunks = fz_u32(&s);         /* 11 */
    io = fz_u32(&s);             /* 15 */
    p->ws_mode = fz_u8(&s);      /* 19 */
    p->light[0] = fz_i32(&s);    /* 20 */
    p->light[1] = fz_i32(&s);    /* 24 */
    p->light[2] = fz_i32(&s);    /* 28 */
    p->tau = fz_u16(&s);         /* 32 */
    p->relight_bits = fz_u8(&s); /* 34 */
    p->fmt = fz_u8(&s);          /* 35 */
    p->row0 = fz_u16(&s);        /* 36 */
    p->rows = fz_u16(&s);        /* 38 */
    p->stride_slack = fz_u8(&s); /* 40 */
    p->dst_slack = fz_u8(&s);    /* 41 */
    p->key_cap = fz_u16(&s);     /* 42 */
    p->value_cap = fz_u16(&s);   /* 44 */
    p->extra_camera = fz_u32(&s); /* 46 */
    p->cambuf_shrink = fz_u32(&s); /* 50 */
    inval = fz_u8(&s);           /* 54 */
    {
        uint8_t mode_bits = fz_u8(&s); /* 55 */
        uint16_t gain = fz_u16(&s);    /* 56 */
        uint16_t kd = fz_u16(&s);      /* 58 */
        uint16_t ks = fz_u16(&s);      /* 60 */
        uint16_t ex = fz_u16(&s);      /* 62 */
        ptlf_mode_defaults(&p->mp);
        p->mp.mode = mode_bits & 3u;
        if (mode_bits & 0x80u) { /* raw values, often invalid */
            p->mp.mode = mode_bits & 7u;
            p->mp.gain_q8 = gain;
            p->mp.kd_q14 = kd;
            p->mp.ks_q14 = ks;
            p->mp.exponent = ex;
        } else if (mode_bits & 0x40u) { /* valid values */
            p->mp.gain_q8 = 256u + gain % 2305u;
            p->mp.kd_q14 = kd % 16385u;
            p->mp.ks_q14 = ks % 16385u;
            p->mp.exponent = 1u + ex % 1000u;
        }
    }

    ptlf_limits_default(&p->lim);
    p->lim_valid = 1;
    if (!(p->mode & M_LIMITS)) {
        p->limit_bits = 0;
        p->ws_mode = 0;
        return;
    }
    if (p->limit_bits & L_CAMERAS)
        p->lim.max_cameras = 1u + cams % PTLF_MAX_CAMERAS;
    if (p->limit_bits & L_DIMS) {
        p->lim.max_width = 1u + w % PTLF_MAX_DIMENSION;
        p->lim.max_height = 1u + h % PTLF_MAX_DIMENSION;
    }
    if (p->limit_bits & L_CHUNKS)
        p->lim.max_chunks = 3u + chunks % (PTLF_MAX_CHUNKS - 2u);
    if (p->limit_bits & L_IO_BLOCK)
        p->lim.io_block = (p->limit_bits & L_IO_ANY)
                              ? 512u + io % ((1u << 20) - 511u)
                              : 512u + (io & 0x1fffu);
    if (p->limit_bits & L_NO_ZSTD)
        p->lim.use_zstd = 0;
    if (p->limit_bits & L_INVALID) {
        p->lim_valid = 0;
        switch (inval % 7u) {
        case 0: p->lim.max_cameras = inval & 1u ? 0u : PTLF_MAX_CAMERAS + 1u; break;
        case 1: p->lim.max_width = inval & 1u ? 0u : PTLF_MAX_DIMENSION + 1u; break;
        case 2: p->lim.max_height = inval & 1u ? 0u : PTLF_MAX_DIMENSION + 1u; break;
        case 3: p->lim.max_chunks = inval & 1u ? 2u : PTLF_MAX_CHUNKS + 1u; break;
        case 4: p->lim.io_block = inval & 1u ? 511u : (1u << 20) + 1u; break;
        case 5: p->lim.use_zstd = 2u + inval; break;
        default: p->lim_valid = 1; break; /* valid after all */
        }
    }
    if (!(p->limit_bits & L_WORKSPACE))
        p->ws_mode = 0;
}

/* ------------------------------------------------------------------ */
/* Decoders.                                                           */

typedef struct ctx {
    const uint8_t *file;
    size_t size;
    params p;
    uint32_t flags; /* decode flags */
    ptlf_decoder dm, dr;
    fz_reader rd;
    uint8_t *wsm, *wsr;
    size_t ws_size;
    ptlf_info info;
    ptlf_status open_status;
    int reopens;
    uint64_t decoded;
    uint64_t relit;
} ctx;

static ptlf_status open_both(ctx *c)
{
    ptlf_status sm, sr;
    c->rd.data = c->file;
    c->rd.size = c->size;
    c->rd.calls = 0;
    c->rd.fail_at = 0;
    c->rd.failed = 0;
    sm = fz_status(ptlf_open_memory(&c->dm, c->file, c->size, &c->p.lim,
                                    c->wsm, c->ws_size),
                   "ptlf_open_memory");
    sr = fz_status(ptlf_open_reader(&c->dr, fz_read, &c->rd, c->size, &c->p.lim,
                                    c->wsr, c->ws_size),
                   "ptlf_open_reader");
    FZ_ASSERT(sm == sr, "open: memory gives %s, reader gives %s",
              ptlf_status_name(sm), ptlf_status_name(sr));
    FZ_ASSERT(ptlf_error_chunk(&c->dm) == ptlf_error_chunk(&c->dr),
              "open %s: error chunk %u (memory) vs %u (reader)",
              ptlf_status_name(sm), ptlf_error_chunk(&c->dm),
              ptlf_error_chunk(&c->dr));
    return sm;
}

/* Both decoders usable again (after a sticky error), within the cap.
 * strict: both must be in the same state (they ran the same calls). */
static int healthy_as(ctx *c, int strict)
{
    ptlf_info a, b;
    ptlf_status sm = fz_status(ptlf_get_info(&c->dm, &a), "ptlf_get_info");
    ptlf_status sr = fz_status(ptlf_get_info(&c->dr, &b), "ptlf_get_info");
    FZ_ASSERT(!strict || sm == sr, "get_info: memory %s, reader %s",
              ptlf_status_name(sm), ptlf_status_name(sr));
    if (sm == PTLF_OK && sr == PTLF_OK)
        return 1;
    if (c->reopens >= CAP_REOPENS)
        return 0;
    c->reopens++;
    sm = open_both(c);
    FZ_ASSERT(sm == PTLF_OK, "reopen of a file that opened gives %s",
              ptlf_status_name(sm));
    return 1;
}
#define healthy(c) healthy_as((c), 1)

/* A call that failed with a file error must have made it sticky. */
static void check_sticky(ptlf_decoder *d, ptlf_status s, const char *what)
{
    ptlf_info info;
    if (fz_is_file_error(s)) {
        ptlf_status t = fz_status(ptlf_get_info(d, &info), "ptlf_get_info");
        FZ_ASSERT(t == s, "%s failed with %s but the decoder then says %s",
                  what, ptlf_status_name(s), ptlf_status_name(t));
    }
}

/* ------------------------------------------------------------------ */
/* Calls that need no file.                                            */

static void check_static_api(void)
{
    static int done = 0;
    ptlf_decoder z;
    ptlf_limits lim;
    ptlf_info info;
    ptlf_camera cam;
    ptlf_chunk ch;
    uint8_t b[16];
    int v;
    if (done)
        return;
    done = 1;
    FZ_ASSERT(ptlf_crc32c(0, "123456789", 9) == 0xE3069283u, "crc32c check");
    FZ_ASSERT(ptlf_crc32c(0, NULL, 0) == 0u, "crc32c of nothing");
    for (v = -2; v < 40; v++) {
        const char *n = ptlf_status_name((ptlf_status)v);
        int known = (v >= 0 && v <= 7) || (v >= 10 && v <= 31);
        FZ_ASSERT(n && ptlf_status_message((ptlf_status)v),
                  "status %d: NULL text", v);
        FZ_ASSERT(known == (strcmp(n, "PTLF_E_?") != 0),
                  "status %d: name %s", v, n);
    }
    ptlf_limits_default(&lim);
    FZ_ASSERT(ptlf_workspace_size(&lim) > 0, "default limits: no workspace");
    FZ_ASSERT(ptlf_workspace_size(NULL) == 0, "workspace_size(NULL)");
    /* A decoder that was never opened. */
    memset(&z, 0, sizeof z);
    FZ_ASSERT(ptlf_get_info(&z, &info) == PTLF_E_STATE, "closed get_info");
    FZ_ASSERT(ptlf_get_camera(&z, 0, &cam) == PTLF_E_STATE, "closed camera");
    FZ_ASSERT(ptlf_find_chunk(&z, 0, PTLF_CHUNK_LUMF, &ch) == PTLF_E_STATE,
              "closed find_chunk");
    FZ_ASSERT(ptlf_verify(&z) == PTLF_E_STATE, "closed verify");
    fz_status(ptlf_get_chunk(&z, 0, &ch), "closed get_chunk");
    memset(&ch, 0, sizeof ch);
    FZ_ASSERT(ptlf_decode_chunk(&z, &ch, b, sizeof b, 0) == PTLF_E_STATE,
              "closed decode_chunk");
    FZ_ASSERT(ptlf_get_info(NULL, &info) == PTLF_E_ARGUMENT, "NULL decoder");
    FZ_ASSERT(ptlf_verify(NULL) == PTLF_E_ARGUMENT, "NULL verify");
    FZ_ASSERT(ptlf_open_memory(NULL, b, sizeof b, &lim, NULL, 0) ==
                  PTLF_E_ARGUMENT,
              "open NULL decoder");
    FZ_ASSERT(ptlf_error_chunk(NULL) == PTLF_GLOBAL, "error_chunk(NULL)");
}

/* ------------------------------------------------------------------ */
/* Spec oracles on what an opened decoder reports.                     */

__extension__ typedef __int128 i128;

static i128 dot128(const int32_t *a, const int32_t *b)
{
    return (i128)a[0] * b[0] + (i128)a[1] * b[1] + (i128)a[2] * b[2];
}

static int within(i128 v, i128 tol) { return v <= tol && v >= -tol; }

/* C1-C6 and the caller's limits, computed exactly (spec §6.1). */
static void oracle_camera(const ctx *c, uint32_t i, const ptlf_camera *cam)
{
    const ptlf_info *in = &c->info;
    int lf = in->profile == PTLF_PROFILE_LIGHT_FIELD;
    int back = (in->flags & PTLF_FLAG_HAS_BACK) != 0;
    const i128 one = (i128)1 << 60, tol = (i128)1 << 50;
    const int32_t(*a)[3] = (const int32_t(*)[3])cam->axis_q30;
    i128 cx[3];
    int h, k, j;
    FZ_ASSERT(cam->width >= 1 && cam->width <= c->p.lim.max_width &&
                  cam->height >= 1 && cam->height <= c->p.lim.max_height,
              "accepted camera %u of %ux%u (limits %ux%u)", i, cam->width,
              cam->height, c->p.lim.max_width, c->p.lim.max_height);
    FZ_ASSERT(cam->projection == (lf ? 1u : 0u), "camera %u projection %u", i,
              cam->projection);
    FZ_ASSERT(cam->extent_q16 >= 1 && cam->extent_q16 <= 65536u &&
                  (lf || cam->extent_q16 == 65536u),
              "camera %u extent %u", i, cam->extent_q16);
    for (j = 0; j < 3; j++)
        FZ_ASSERT(within(dot128(a[j], a[j]) - one, tol),
                  "camera %u: axis %d not unit", i, j);
    FZ_ASSERT(within(dot128(a[0], a[1]), tol) &&
                  within(dot128(a[1], a[2]), tol) &&
                  within(dot128(a[2], a[0]), tol),
              "camera %u: axes not orthogonal", i);
    cx[0] = (i128)a[0][1] * a[1][2] - (i128)a[0][2] * a[1][1];
    cx[1] = (i128)a[0][2] * a[1][0] - (i128)a[0][0] * a[1][2];
    cx[2] = (i128)a[0][0] * a[1][1] - (i128)a[0][1] * a[1][0];
    FZ_ASSERT(cx[0] * a[2][0] + cx[1] * a[2][1] + cx[2] * a[2][2] > 0,
              "camera %u: frame not right-handed", i);
    if (lf) {
        FZ_ASSERT(cam->depth_near_q16 >= 0 &&
                      cam->depth_near_q16 < cam->depth_far_q16,
                  "camera %u: depth range", i);
    } else {
        FZ_ASSERT(cam->depth_near_q16 == 0 && cam->depth_far_q16 == 0,
                  "PTM_2D camera: depth range");
        for (j = 0; j < 3; j++) {
            FZ_ASSERT(cam->position_q16[j] == 0, "PTM_2D camera: position");
            for (k = 0; k < 3; k++)
                FZ_ASSERT(cam->axis_q30[j][k] == (j == k ? (1 << 30) : 0),
                          "PTM_2D camera: frame not identity");
        }
    }
    for (h = 0; h < 2; h++)
        for (k = 0; k < 6; k++) {
            int64_t s = cam->scale_q24[h][k], b = cam->bias[h][k];
            if (h == 1 && !back) {
                FZ_ASSERT(s == 0 && b == 0, "camera %u: back set without "
                                            "HAS_BACK", i);
                continue;
            }
            FZ_ASSERT(s >= 1 && s * (255 + (b < 0 ? -b : b)) <= (1 << 27),
                      "camera %u: C5 broken for set %d coefficient %d", i, h,
                      k);
        }
}

static uint64_t type_rank(uint32_t type, int global)
{
    static const uint32_t g[4] = {PTLF_CHUNK_CAMS, PTLF_CHUNK_LGHT,
                                  PTLF_CHUNK_TOPO, PTLF_CHUNK_META};
    static const uint32_t p[4] = {PTLF_CHUNK_LUMF, PTLF_CHUNK_LUMB,
                                  PTLF_CHUNK_CHRM, PTLF_CHUNK_DPTH};
    uint64_t i;
    for (i = 0; i < 4; i++)
        if ((global ? g : p)[i] == type)
            return i;
    return 4u + type;
}

static uint64_t align64(uint64_t x) { return (x + 63u) & ~(uint64_t)63u; }

/* Width and height of camera i from the CAMS bytes of the file. */
static void file_dims(const ctx *c, uint32_t i, uint64_t *w, uint64_t *h)
{
    uint64_t cams = fz_le64(c->file + 64 + 16); /* entry 0 is CAMS */
    const uint8_t *r = c->file + cams + (uint64_t)i * 144u;
    *w = fz_le32(r);
    *h = fz_le32(r + 4);
}

/* Index rules R11-R18 and R26 on an accepted file, from the raw bytes. */
static void oracle_index(const ctx *c)
{
    const ptlf_info *in = &c->info;
    uint64_t expect = align64(64u + 40u * (uint64_t)in->chunk_count);
    uint64_t prev = 0, end = 0, i, group = 0;
    unsigned seen = 0, need_g, need_c;
    int lf = in->profile == PTLF_PROFILE_LIGHT_FIELD;
    /* R17: bit k = known type of rank k in the group. */
    need_g = 1u | 2u | (lf ? 4u : 0u);
    need_c = 1u | 4u | ((in->flags & PTLF_FLAG_HAS_BACK) ? 2u : 0u) |
             ((in->flags & PTLF_FLAG_HAS_DEPTH) ? 8u : 0u);
    FZ_ASSERT(in->file_size == c->size, "file_size %llu of a %zu-byte file",
              (unsigned long long)in->file_size, c->size);
    FZ_ASSERT(in->version_major == 1, "version %u", in->version_major);
    FZ_ASSERT(in->camera_count >= 1 && in->camera_count <= c->p.lim.max_cameras &&
                  in->chunk_count >= 3 && in->chunk_count <= c->p.lim.max_chunks,
              "counts beyond limits");
    FZ_ASSERT(in->profile == PTLF_PROFILE_LIGHT_FIELD
                  ? in->camera_count >= 3 && (in->flags & ~1u) == 2u
                  : in->profile == PTLF_PROFILE_PTM_2D && in->camera_count == 1 &&
                        in->flags == 0,
              "profile %u flags %u cameras %u", in->profile, in->flags,
              in->camera_count);
    /* CAMS first (file_dims relies on it). */
    FZ_ASSERT(fz_le32(c->file + 64) == PTLF_CHUNK_CAMS &&
                  fz_le32(c->file + 68) == PTLF_GLOBAL &&
                  fz_le64(c->file + 64 + 32) == 144u * (uint64_t)in->camera_count,
              "CAMS not first or wrong length");
    for (i = 0; i < in->chunk_count; i++) {
        const uint8_t *e = c->file + 64 + 40 * i;
        uint32_t type = fz_le32(e), cam = fz_le32(e + 4);
        uint8_t codec = e[8], filter = e[9], b0 = (uint8_t)type;
        uint64_t off = fz_le64(e + 16), stored = fz_le64(e + 24),
                 raw = fz_le64(e + 32);
        int global = cam == PTLF_GLOBAL;
        uint64_t key = ((global ? 0 : (uint64_t)cam + 1u) << 34) |
                       type_rank(type, global);
        FZ_ASSERT(e[10] == 0 && e[11] == 0, "entry %llu: reserved",
                  (unsigned long long)i);
        FZ_ASSERT((b0 >= 'A' && b0 <= 'Z') || (b0 >= 'a' && b0 <= 'z'),
                  "entry %llu: type byte", (unsigned long long)i);
        FZ_ASSERT(global || cam < in->camera_count, "entry %llu: camera",
                  (unsigned long long)i);
        FZ_ASSERT(i == 0 || key > prev, "entry %llu: order",
                  (unsigned long long)i);
        FZ_ASSERT(codec <= 1 && filter <= 1 &&
                      (!global || (filter == 0 && codec == 0)),
                  "entry %llu: codec/filter", (unsigned long long)i);
        FZ_ASSERT(stored >= 1 && (codec != 0 || stored == raw) &&
                      (codec != 1 || stored <= raw + raw / 256u + 1024u),
                  "entry %llu: lengths", (unsigned long long)i);
        FZ_ASSERT(off == expect, "entry %llu: offset %llu, layout says %llu",
                  (unsigned long long)i, (unsigned long long)off,
                  (unsigned long long)expect);
        if (b0 >= 'A' && b0 <= 'Z') {
            FZ_ASSERT(type_rank(type, global) < 4,
                      "entry %llu: critical type %08x accepted in %s group",
                      (unsigned long long)i, type, global ? "global" : "camera");
        }
        if (!global && type_rank(type, 0) < 4) {
            uint64_t w, h, k = type == PTLF_CHUNK_CHRM   ? 3u
                               : type == PTLF_CHUNK_DPTH ? 2u
                                                         : 6u;
            file_dims(c, cam, &w, &h);
            FZ_ASSERT(raw == k * w * h, "entry %llu: plane raw_length",
                      (unsigned long long)i);
        } else if (!global && filter == PTLF_FILTER_ROW_DELTA) {
            uint64_t w, h;
            file_dims(c, cam, &w, &h);
            FZ_ASSERT(raw % w == 0, "entry %llu: ROW_DELTA ancillary chunk of "
                                    "%llu bytes, width %llu",
                      (unsigned long long)i, (unsigned long long)raw,
                      (unsigned long long)w);
        }
        /* R12: forbidden by the profile or the flags. */
        FZ_ASSERT(!(type == PTLF_CHUNK_TOPO && !lf) &&
                      !(type == PTLF_CHUNK_LUMB &&
                        !(in->flags & PTLF_FLAG_HAS_BACK)) &&
                      !(type == PTLF_CHUNK_DPTH &&
                        !(in->flags & PTLF_FLAG_HAS_DEPTH)),
                  "entry %llu: type %08x forbidden by profile/flags accepted",
                  (unsigned long long)i, type);
        /* R17: every group complete, none skipped. */
        if ((key >> 34) != group) {
            FZ_ASSERT((key >> 34) == group + 1u &&
                          (seen & (group ? need_c : need_g)) ==
                              (group ? need_c : need_g),
                      "group %llu incomplete (seen %x) or skipped",
                      (unsigned long long)group, seen);
            group = key >> 34;
            seen = 0;
        }
        if (type_rank(type, global) < 4)
            seen |= 1u << type_rank(type, global);
        prev = key;
        end = off + stored;
        expect = align64(end);
    }
    FZ_ASSERT(group == in->camera_count && (seen & need_c) == need_c,
              "last group %llu of %u cameras incomplete (seen %x)",
              (unsigned long long)group, in->camera_count, seen);
    FZ_ASSERT(end == c->size, "last chunk ends at %llu of %zu",
              (unsigned long long)end, c->size);
    FZ_ASSERT(in->profile != PTLF_PROFILE_PTM_2D || in->triangle_count == 0,
              "PTM_2D with triangles");
    FZ_ASSERT(in->tau_q14 < 16384u &&
                  (in->profile != PTLF_PROFILE_PTM_2D || in->tau_q14 == 0),
              "tau %u", in->tau_q14);
    FZ_ASSERT(in->light_count <= 65536u && in->meta_count <= 256u,
              "light or meta count");
    FZ_ASSERT(in->profile != PTLF_PROFILE_LIGHT_FIELD ||
                  (in->triangle_count >= 1 &&
                   in->triangle_count <= 2u * in->camera_count),
              "triangle count %u", in->triangle_count);
}

/* ------------------------------------------------------------------ */
/* Accessors: both decoders, compared, plus the oracles.               */

static void check_accessors(ctx *c)
{
    const ptlf_info *in = &c->info;
    uint32_t i, n;
    uint8_t prev_key[256];
    uint32_t prev_len = 0;

    oracle_index(c);
    {
        ptlf_chunk ch;
        size_t sz;
        ptlf_planes pl;
        int16_t dir[3];
        uint8_t b[8];
        FZ_ASSERT(ptlf_get_info(&c->dm, NULL) == PTLF_E_ARGUMENT &&
                      ptlf_get_light(&c->dm, 0, NULL, NULL) == PTLF_E_ARGUMENT &&
                      ptlf_get_triangle(&c->dm, 0, NULL) == PTLF_E_ARGUMENT &&
                      ptlf_get_chunk(&c->dm, 0, NULL) == PTLF_E_ARGUMENT &&
                      ptlf_find_chunk(&c->dm, 0, PTLF_CHUNK_LUMF, NULL) ==
                          PTLF_E_ARGUMENT &&
                      ptlf_decode_chunk(&c->dm, NULL, b, sizeof b, 0) ==
                          PTLF_E_ARGUMENT &&
                      ptlf_camera_buffer_size(&c->dm, 0, NULL) ==
                          PTLF_E_ARGUMENT &&
                      ptlf_decode_camera(&c->dm, 0, NULL, b, sizeof b, 0) ==
                          PTLF_E_ARGUMENT,
                  "an accessor accepted a NULL argument");
        FZ_ASSERT(ptlf_get_chunk(&c->dr, 0, &ch) == PTLF_OK &&
                      ptlf_chunk_in_place(&c->dm, &ch, NULL, 0) ==
                          PTLF_E_ARGUMENT &&
                      ptlf_get_light(&c->dr, 0xFFFFFFFFu, dir, NULL) ==
                          PTLF_E_ARGUMENT &&
                      ptlf_camera_buffer_size(&c->dr, 0xFFFFFFFFu, &sz) ==
                          PTLF_E_ARGUMENT &&
                      ptlf_decode_camera(&c->dr, c->info.camera_count, &pl, b,
                                         sizeof b, 0) == PTLF_E_ARGUMENT,
                  "NULL or out-of-range arguments");
    }

    n = in->camera_count < CAP_CAMERAS ? in->camera_count : CAP_CAMERAS;
    for (i = 0; i <= n; i++) {
        uint32_t cam = i < n ? i : in->camera_count - 1u;
        ptlf_camera a, b;
        ptlf_status sm, sr;
        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        sm = fz_status(ptlf_get_camera(&c->dm, cam, &a), "ptlf_get_camera");
        sr = fz_status(ptlf_get_camera(&c->dr, cam, &b), "ptlf_get_camera");
        FZ_ASSERT(sm == PTLF_OK && sr == PTLF_OK, "get_camera(%u): %s / %s",
                  cam, ptlf_status_name(sm), ptlf_status_name(sr));
        FZ_ASSERT(memcmp(&a, &b, sizeof a) == 0, "camera %u differs", cam);
        oracle_camera(c, cam, &a);
    }
    {
        ptlf_camera a;
        FZ_ASSERT(ptlf_get_camera(&c->dm, in->camera_count, &a) ==
                      PTLF_E_ARGUMENT,
                  "get_camera(camera_count)");
        FZ_ASSERT(ptlf_get_camera(&c->dm, 0, NULL) == PTLF_E_ARGUMENT,
                  "get_camera(NULL)");
    }

    n = in->light_count < CAP_LIGHTS ? in->light_count : CAP_LIGHTS;
    for (i = 0; i <= n && in->light_count > 0; i++) {
        uint32_t l = i < n ? i : in->light_count - 1u;
        int16_t da[3], db[3];
        uint8_t ua = 0, ub = 0;
        int64_t n2, dev;
        ptlf_status sm = fz_status(ptlf_get_light(&c->dm, l, da, &ua),
                                   "ptlf_get_light");
        ptlf_status sr = fz_status(ptlf_get_light(&c->dr, l, db, &ub),
                                   "ptlf_get_light");
        FZ_ASSERT(sm == PTLF_OK && sr == PTLF_OK, "get_light(%u)", l);
        FZ_ASSERT(memcmp(da, db, sizeof da) == 0 && ua == ub,
                  "light %u differs", l);
        n2 = (int64_t)da[0] * da[0] + (int64_t)da[1] * da[1] +
             (int64_t)da[2] * da[2];
        dev = n2 - ((int64_t)1 << 28);
        FZ_ASSERT(dev <= (1 << 18) && dev >= -(1 << 18), "light %u not unit",
                  l);
        FZ_ASSERT(ua != 0 && (ua & 0xfcu) == 0 &&
                      (!(ua & 2u) || (in->flags & PTLF_FLAG_HAS_BACK)),
                  "light %u use %u", l, ua);
    }
    {
        int16_t d[3];
        FZ_ASSERT(ptlf_get_light(&c->dm, in->light_count, d, NULL) ==
                      PTLF_E_ARGUMENT,
                  "get_light(light_count)");
    }

    n = in->triangle_count < CAP_LIGHTS ? in->triangle_count : CAP_LIGHTS;
    for (i = 0; i <= n && in->triangle_count > 0; i++) {
        uint32_t t = i < n ? i : in->triangle_count - 1u;
        uint16_t ta[3], tb[3];
        ptlf_status sm = fz_status(ptlf_get_triangle(&c->dm, t, ta),
                                   "ptlf_get_triangle");
        ptlf_status sr = fz_status(ptlf_get_triangle(&c->dr, t, tb),
                                   "ptlf_get_triangle");
        FZ_ASSERT(sm == PTLF_OK && sr == PTLF_OK, "get_triangle(%u)", t);
        FZ_ASSERT(memcmp(ta, tb, sizeof ta) == 0, "triangle %u differs", t);
        FZ_ASSERT(ta[0] < in->camera_count && ta[1] < in->camera_count &&
                      ta[2] < in->camera_count && ta[0] != ta[1] &&
                      ta[1] != ta[2] && ta[0] != ta[2],
                  "triangle %u breaks T2/T3", t);
    }
    {
        uint16_t t[3];
        FZ_ASSERT(ptlf_get_triangle(&c->dm, in->triangle_count, t) ==
                      PTLF_E_ARGUMENT,
                  "get_triangle(triangle_count)");
    }

    for (i = 0; i < in->meta_count; i++) {
        uint32_t kl = 0, vl = 0, kl2 = 0, vl2 = 0, j;
        fz_buf ka, va, kb, vb;
        size_t kcap, vcap;
        ptlf_status sm, sr, want;
        sm = fz_status(ptlf_get_meta(&c->dm, i, NULL, 0, NULL, 0, &kl, &vl),
                       "ptlf_get_meta");
        sr = fz_status(ptlf_get_meta(&c->dr, i, NULL, 0, NULL, 0, &kl2, &vl2),
                       "ptlf_get_meta");
        FZ_ASSERT(sm == PTLF_OK && sr == PTLF_OK && kl == kl2 && vl == vl2,
                  "get_meta(%u) lengths", i);
        FZ_ASSERT(kl >= 1 && kl <= 255 && vl <= 65535, "meta %u lengths", i);
        /* Exact buffers, or the trailer's (maybe too small) capacities. */
        kcap = (size_t)kl + 1u;
        vcap = vl;
        if (c->p.key_cap & 0x8000u)
            kcap = c->p.key_cap & 0x1ffu;
        if (c->p.value_cap & 0x8000u)
            vcap = c->p.value_cap & 0x7fffu;
        want = kcap < (size_t)kl + 1u || vcap < vl ? PTLF_E_BUFFER : PTLF_OK;
        fz_buf_init(&ka, kcap, 0);
        fz_buf_init(&va, vcap, 0);
        fz_buf_init(&kb, kcap, 0);
        fz_buf_init(&vb, vcap, 0);
        sm = fz_status(ptlf_get_meta(&c->dm, i, (char *)ka.data, kcap, va.data,
                                     vcap, &kl2, &vl2),
                       "ptlf_get_meta");
        FZ_ASSERT(sm == want && kl2 == kl && vl2 == vl,
                  "get_meta(%u, caps %zu/%zu) of %u/%u: %s", i, kcap, vcap, kl,
                  vl, ptlf_status_name(sm));
        sr = fz_status(ptlf_get_meta(&c->dr, i, (char *)kb.data, kcap, vb.data,
                                     vcap, NULL, NULL),
                       "ptlf_get_meta");
        FZ_ASSERT(sr == want, "get_meta(%u) reader: %s", i,
                  ptlf_status_name(sr));
        fz_buf_check(&ka, "ptlf_get_meta key");
        fz_buf_check(&va, "ptlf_get_meta value");
        fz_buf_check(&kb, "ptlf_get_meta key");
        fz_buf_check(&vb, "ptlf_get_meta value");
        if (want == PTLF_OK) {
            FZ_ASSERT(memcmp(ka.data, kb.data, kl + 1u) == 0 &&
                          memcmp(va.data, vb.data, vl) == 0,
                      "meta %u differs", i);
            FZ_ASSERT(ka.data[kl] == 0, "meta %u key not terminated", i);
            for (j = 0; j < kl; j++)
                FZ_ASSERT(ka.data[j] >= 0x21 && ka.data[j] <= 0x7e,
                          "meta %u key byte %u", i, j);
            if (i > 0) {
                uint32_t m = kl < prev_len ? kl : prev_len;
                int cmp = memcmp(prev_key, ka.data, m);
                FZ_ASSERT(cmp < 0 || (cmp == 0 && prev_len < kl),
                          "meta %u key not after the previous one", i);
            }
            memcpy(prev_key, ka.data, kl);
            prev_len = kl;
        }
        fz_buf_free(&ka);
        fz_buf_free(&va);
        fz_buf_free(&kb);
        fz_buf_free(&vb);
        if (want != PTLF_OK)
            break; /* keys unknown from here on: no ordering check */
    }
    {
        uint32_t kl;
        FZ_ASSERT(ptlf_get_meta(&c->dm, in->meta_count, NULL, 0, NULL, 0, &kl,
                                NULL) == PTLF_E_ARGUMENT,
                  "get_meta(meta_count)");
    }
}

/* ------------------------------------------------------------------ */
/* Chunk decoding, with a reference decoder.                           */

/* REF_HEADER: the frame header breaks §7 (exactly PTLF_E_ZSTD_FRAME);
 * REF_BAD: cut short, followed by bytes, or corrupt inside: FRAME or DATA
 * (spec §10: several faults at once may give either). */
typedef enum ref_result { REF_OK, REF_HEADER, REF_BAD, REF_SKIP } ref_result;

/* Decode chunk ch from the file bytes as the spec says (§7), into out. */
static ref_result ref_decode(const ctx *c, const ptlf_chunk *ch, uint8_t *out)
{
    const uint8_t *src = c->file + ch->offset;
    if (ch->codec == PTLF_CODEC_RAW) {
        memcpy(out, src, (size_t)ch->raw_length);
    } else {
#ifdef PTLF_NO_ZSTD
        return REF_SKIP;
#else
        ZSTD_frameHeader fh;
        size_t r = ZSTD_getFrameHeader(&fh, src, (size_t)ch->stored_length);
        size_t fsz;
        if (ZSTD_isError(r) || r != 0 || fh.frameType != ZSTD_frame ||
            fh.dictID != 0 || fh.frameContentSize != ch->raw_length ||
            fh.windowSize > ((unsigned long long)1 << 23))
            return REF_HEADER;
        fsz = ZSTD_findFrameCompressedSize(src, (size_t)ch->stored_length);
        if (ZSTD_isError(fsz) || fsz != ch->stored_length)
            return REF_BAD; /* cut short, bad block header, bytes after */
        r = ZSTD_decompress(out, (size_t)ch->raw_length, src, fsz);
        if (ZSTD_isError(r) || r != ch->raw_length)
            return REF_BAD;
#endif
    }
    if (ch->filter == PTLF_FILTER_ROW_DELTA) {
        uint64_t w, h, sample = ch->type == PTLF_CHUNK_DPTH ? 2u : 1u, row, i;
        uint64_t row_bytes;
        file_dims(c, ch->camera, &w, &h);
        row_bytes = w * sample;
        for (row = 0; row + row_bytes <= ch->raw_length; row += row_bytes) {
            uint8_t *p = out + row;
            for (i = 1; i < w; i++) {
                if (sample == 1) {
                    p[i] = (uint8_t)(p[i] + p[i - 1]);
                } else {
                    unsigned v = (unsigned)(p[2 * i] | p[2 * i + 1] << 8) +
                                 (unsigned)(p[2 * i - 2] | p[2 * i - 1] << 8);
                    p[2 * i] = (uint8_t)v;
                    p[2 * i + 1] = (uint8_t)(v >> 8);
                }
            }
        }
    }
    return REF_OK;
}

static void check_decode_one(ctx *c, const ptlf_chunk *ch)
{
    fz_buf bm, br;
    ptlf_status sm, sr;
    size_t raw = (size_t)ch->raw_length, slack = c->p.dst_slack;
    uint8_t small[1];
    ptlf_chunk bad;

    /* Too small a buffer, a forged entry: refused without harm. */
    if (raw > 0) {
        sm = fz_status(ptlf_decode_chunk(&c->dm, ch, small, raw - 1u, c->flags),
                       "ptlf_decode_chunk");
        FZ_ASSERT(sm == PTLF_E_BUFFER, "decode_chunk %u into %zu of %zu bytes: %s",
                  ch->index, raw - 1u, raw, ptlf_status_name(sm));
    }
    bad = *ch;
    bad.raw_length = 1;
    bad.stored_length = 1;
    bad.offset = 0;
    if (bad.raw_length != ch->raw_length || bad.offset != ch->offset) {
        sm = fz_status(ptlf_decode_chunk(&c->dr, &bad, small, 1, c->flags),
                       "ptlf_decode_chunk");
        FZ_ASSERT(sm == PTLF_E_ARGUMENT, "decode_chunk of a forged entry: %s",
                  ptlf_status_name(sm));
    }
    bad = *ch;
    bad.index = c->info.chunk_count;
    sm = fz_status(ptlf_decode_chunk(&c->dm, &bad, small, 1, c->flags),
                   "ptlf_decode_chunk");
    FZ_ASSERT(sm == PTLF_E_ARGUMENT, "decode_chunk of entry chunk_count: %s",
              ptlf_status_name(sm));

    if (raw > CAP_CHUNK_RAW || c->decoded + raw > CAP_DECODE_TOTAL)
        return;
    c->decoded += raw;
    fz_buf_init(&bm, raw, slack);
    fz_buf_init(&br, raw, slack);
    sm = fz_status(ptlf_decode_chunk(&c->dm, ch, bm.data, raw + slack, c->flags),
                   "ptlf_decode_chunk");
    sr = fz_status(ptlf_decode_chunk(&c->dr, ch, br.data, raw + slack, c->flags),
                   "ptlf_decode_chunk");
    fz_buf_check(&bm, "ptlf_decode_chunk (memory)");
    fz_buf_check(&br, "ptlf_decode_chunk (reader)");
    FZ_ASSERT(sm == sr, "decode_chunk %u: memory %s, reader %s", ch->index,
              ptlf_status_name(sm), ptlf_status_name(sr));
    FZ_ASSERT(ptlf_error_chunk(&c->dm) == ptlf_error_chunk(&c->dr),
              "decode_chunk %u: error chunks differ", ch->index);
    check_sticky(&c->dm, sm, "ptlf_decode_chunk");
    check_sticky(&c->dr, sr, "ptlf_decode_chunk");
    if (sm == PTLF_OK)
        FZ_ASSERT(memcmp(bm.data, br.data, raw) == 0,
                  "decode_chunk %u: memory and reader bytes differ", ch->index);

    /* The reference: expected status and bytes. */
    {
        uint8_t *ref = (uint8_t *)fz_xmalloc(raw);
        uint32_t crc = ptlf_crc32c(0, c->file + ch->offset,
                                   (size_t)ch->stored_length);
        ptlf_status want;
        ref_result rr = REF_SKIP;
        if (ch->codec == PTLF_CODEC_ZSTD && !c->p.lim.use_zstd)
            want = PTLF_E_UNSUPPORTED;
        else if (!(c->flags & PTLF_DECODE_NO_CRC) && crc != ch->crc)
            want = PTLF_E_CHUNK_CRC;
        else {
            rr = ref_decode(c, ch, ref);
            want = rr == REF_OK       ? PTLF_OK
                   : rr == REF_HEADER ? PTLF_E_ZSTD_FRAME
                                      : PTLF_E_ZSTD_DATA;
        }
        if (rr == REF_BAD)
            FZ_ASSERT(sm == PTLF_E_ZSTD_DATA || sm == PTLF_E_ZSTD_FRAME,
                      "decode_chunk %u: broken zstd frame gives %s", ch->index,
                      ptlf_status_name(sm));
        else if (rr != REF_SKIP || want != PTLF_OK)
            FZ_ASSERT(sm == want, "decode_chunk %u (codec %u filter %u): %s, "
                                  "reference says %s",
                      ch->index, ch->codec, ch->filter, ptlf_status_name(sm),
                      ptlf_status_name(want));
        if (sm == PTLF_OK && rr == REF_OK)
            FZ_ASSERT(memcmp(bm.data, ref, raw) == 0,
                      "decode_chunk %u: bytes differ from the reference",
                      ch->index);
        free(ref);
    }
    fz_buf_free(&bm);
    fz_buf_free(&br);
}

static void check_chunks(ctx *c)
{
    uint32_t i, n = c->info.chunk_count < CAP_CHUNKS ? c->info.chunk_count
                                                      : CAP_CHUNKS;
    for (i = 0; i < n; i++) {
        ptlf_chunk a, b, f;
        ptlf_status sm, sr;
        if (!healthy(c))
            return;
        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        sm = fz_status(ptlf_get_chunk(&c->dm, i, &a), "ptlf_get_chunk");
        sr = fz_status(ptlf_get_chunk(&c->dr, i, &b), "ptlf_get_chunk");
        FZ_ASSERT(sm == PTLF_OK && sr == PTLF_OK, "get_chunk(%u)", i);
        FZ_ASSERT(memcmp(&a, &b, sizeof a) == 0 && a.index == i,
                  "chunk %u differs", i);
        /* find_chunk must find exactly this entry (no duplicates). */
        memset(&f, 0, sizeof f);
        sm = fz_status(ptlf_find_chunk(&c->dr, a.camera, a.type, &f),
                       "ptlf_find_chunk");
        FZ_ASSERT(sm == PTLF_OK && memcmp(&f, &a, sizeof f) == 0,
                  "find_chunk(%u, %08x) for entry %u: %s, entry %u", a.camera,
                  a.type, i, ptlf_status_name(sm), f.index);
        check_decode_one(c, &a);
    }
    if (healthy(c)) {
        ptlf_chunk a;
        FZ_ASSERT(ptlf_get_chunk(&c->dm, c->info.chunk_count, &a) ==
                      PTLF_E_ARGUMENT,
                  "get_chunk(chunk_count)");
        FZ_ASSERT(ptlf_find_chunk(&c->dm, c->info.camera_count,
                                  PTLF_CHUNK_LUMF, &a) == PTLF_E_ARGUMENT,
                  "find_chunk(camera_count)");
        {
            /* A type that no group holds. */
            ptlf_status s = fz_status(
                ptlf_find_chunk(&c->dm, PTLF_GLOBAL, PTLF_CHUNK_LUMF, &a),
                "ptlf_find_chunk");
            FZ_ASSERT(s == PTLF_E_ARGUMENT, "find_chunk(global, LUMF): %s",
                      ptlf_status_name(s));
        }
    }
}

/* ------------------------------------------------------------------ */
/* Reference relight (spec §9), 64-bit, written from the spec alone.    */

static int64_t floor_div(int64_t a, int64_t b) /* b > 0 */
{
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

static int64_t rshr(int64_t x, unsigned n)
{
    return floor_div(x + ((int64_t)1 << (n - 1)), (int64_t)1 << n);
}

static int64_t rdiv(int64_t a, int64_t b)
{
    int64_t m = a < 0 ? -a : a, q = (2 * m + b) / (2 * b);
    return a < 0 ? -q : q;
}

static uint64_t isqrt(uint64_t s)
{
    uint64_t lo = 0, hi = (uint64_t)1 << 32;
    while (hi - lo > 1) { /* invariant lo^2 <= s < hi^2 */
        uint64_t mid = lo + (hi - lo) / 2;
        if (mid * mid <= s)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

typedef struct ref_light {
    int64_t lx, ly, lz;
    int64_t F[6], B[6];
} ref_light;

static void ref_prepare(const ptlf_camera *cam, int has_back, int64_t tau,
                        const int32_t L[3], ref_light *r)
{
    /* §9.1: scale up by 2^s, the largest s with max|L| * 2^s <= 2^24. */
    int64_t Lp[3], mx = 0, S, n, m[6], wf[6], wb[6];
    int k, front, back, sh = 0;
    for (k = 0; k < 3; k++)
        if ((L[k] < 0 ? -(int64_t)L[k] : L[k]) > mx)
            mx = L[k] < 0 ? -(int64_t)L[k] : L[k];
    while ((mx << (sh + 1)) <= ((int64_t)1 << 24))
        sh++;
    for (k = 0; k < 3; k++)
        Lp[k] = (int64_t)L[k] * ((int64_t)1 << sh);
    S = Lp[0] * Lp[0] + Lp[1] * Lp[1] + Lp[2] * Lp[2];
    n = (int64_t)isqrt((uint64_t)S);
    r->lx = rdiv(Lp[0] * 16384, n);
    r->ly = rdiv(Lp[1] * 16384, n);
    r->lz = rdiv(Lp[2] * 16384, n);
    m[0] = rshr(r->lx * r->lx, 14);
    m[1] = rshr(r->ly * r->ly, 14);
    m[2] = rshr(r->lx * r->ly, 14);
    m[3] = r->lx;
    m[4] = r->ly;
    m[5] = 16384;
    for (k = 0; k < 6; k++) {
        wf[k] = rshr((int64_t)cam->scale_q24[0][k] * m[k], 14);
        wb[k] = rshr((int64_t)cam->scale_q24[1][k] * m[k], 14);
    }
    front = !has_back || (tau > 0 && r->lz >= tau) || (tau == 0 && r->lz >= 0);
    back = !front && ((tau > 0 && r->lz <= -tau) || (tau == 0 && r->lz < 0));
    for (k = 0; k < 6; k++) {
        if (front) {
            r->F[k] = wf[k];
            r->B[k] = 0;
        } else if (back) {
            r->F[k] = 0;
            r->B[k] = wb[k];
        } else {
            int64_t alpha = floor_div((tau - r->lz) * 16384 + tau, 2 * tau);
            r->F[k] = rshr(wf[k] * (16384 - alpha), 14);
            r->B[k] = rshr(wb[k] * alpha, 14);
        }
    }
}

/* RGB888 of pixel q. */
static void ref_pixel(const ptlf_camera *cam, const ref_light *r,
                      const ptlf_planes *p, size_t q, uint8_t rgb[3])
{
    size_t plane = (size_t)p->width * p->height;
    int64_t L = 0, Y;
    int k;
    for (k = 0; k < 6; k++) {
        if (r->F[k])
            L += r->F[k] * ((int64_t)p->lum_front[(size_t)k * plane + q] -
                            cam->bias[0][k]);
        if (r->B[k])
            L += r->B[k] * ((int64_t)p->lum_back[(size_t)k * plane + q] -
                            cam->bias[1][k]);
    }
    FZ_ASSERT(L < ((int64_t)1 << 31) && L > -((int64_t)1 << 31),
              "§9.4: |L| = %lld >= 2^31 for an accepted camera", (long long)L);
    Y = rshr(L, 10);
    if (Y < 0)
        Y = 0;
    for (k = 0; k < 3; k++) {
        int64_t v = rshr(Y * p->chroma[(size_t)k * plane + q], 14);
        rgb[k] = (uint8_t)(v > 255 ? 255 : v);
    }
}

static int light_valid(const int32_t L[3])
{
    int i;
    for (i = 0; i < 3; i++)
        if (L[i] > (1 << 24) || L[i] < -(1 << 24))
            return 0;
    return L[0] || L[1] || L[2];
}

static int mode_params_valid(const ptlf_mode_params *mp)
{
    return mp->mode <= PTLF_MODE_NORMALS && mp->gain_q8 >= 256 &&
           mp->gain_q8 <= 2560 && mp->kd_q14 <= 16384 &&
           mp->ks_q14 <= 16384 && mp->exponent >= 1 && mp->exponent <= 1000;
}

/* ptlf_relight_rows_mode (informative, not bit-exact): exact statuses, no
 * writes outside the rows, memory and reader planes alike, and the
 * DEFAULT mode the same bytes as ptlf_relight_rows (plain, when given). */
static void check_modes(ctx *c, const ptlf_relight_setup *s,
                        const ptlf_camera *cam, const ptlf_planes *pm,
                        const ptlf_planes *pr, uint32_t row0, uint32_t rows,
                        ptlf_pixel_format fmt, size_t stride,
                        const uint8_t *plain)
{
    ptlf_mode_params list[4];
    uint32_t k, n = 1, y, x, h = pm->height, w = pm->width;
    size_t bpp = fmt == PTLF_RGB565 ? 2u : 3u;
    list[0] = c->p.mp;
    if (c->relit + 3u * (size_t)w * rows <= CAP_RELIT_PIXELS) {
        for (k = 1; k <= 3; k++) { /* every mode with the trailer's values */
            list[n] = c->p.mp;
            list[n++].mode = (c->p.mp.mode + k) % 4u;
        }
        c->relit += 3u * (size_t)w * rows;
    }
    for (k = 0; k < n; k++) {
        const ptlf_mode_params *mp = &list[k];
        ptlf_status st, sr, want;
        fz_buf a, b;
        size_t nrows;
        if (fmt != PTLF_RGB888 && fmt != PTLF_RGB565)
            want = PTLF_E_ARGUMENT;
        else if (s->use_back && !pm->lum_back)
            want = PTLF_E_ARGUMENT;
        else if (!mode_params_valid(mp))
            want = PTLF_E_ARGUMENT;
        else if (row0 > h || rows > h - row0)
            want = PTLF_E_ARGUMENT;
        else if (stride < (size_t)w * bpp)
            want = PTLF_E_BUFFER;
        else
            want = PTLF_OK;
        nrows = want == PTLF_OK ? rows : 1u;
        fz_buf_init(&a, stride * nrows, 0);
        fz_buf_init(&b, stride * nrows, 0);
        st = fz_status(ptlf_relight_rows_mode(s, cam, pm, mp, row0, rows, fmt,
                                              a.data, stride),
                       "ptlf_relight_rows_mode");
        FZ_ASSERT(st == want, "relight_rows_mode(mode %u gain %u kd %u ks %u "
                              "exp %u, rows %u+%u of %u, fmt %d, stride %zu): "
                              "%s, expected %s",
                  mp->mode, mp->gain_q8, mp->kd_q14, mp->ks_q14, mp->exponent,
                  row0, rows, h, (int)fmt, stride, ptlf_status_name(st),
                  ptlf_status_name(want));
        fz_buf_check(&a, "ptlf_relight_rows_mode");
        if (st == PTLF_OK) {
            sr = fz_status(ptlf_relight_rows_mode(s, cam, pr, mp, row0, rows,
                                                  fmt, b.data, stride),
                           "ptlf_relight_rows_mode");
            FZ_ASSERT(sr == PTLF_OK, "relight_rows_mode on reader planes");
            for (y = 0; y < rows; y++) {
                const uint8_t *ra = a.data + (size_t)y * stride;
                FZ_ASSERT(memcmp(ra, b.data + (size_t)y * stride, w * bpp) == 0,
                          "relight_rows_mode %u: memory and reader planes "
                          "give other pixels",
                          mp->mode);
                for (x = (uint32_t)(w * bpp); x < stride; x++)
                    FZ_ASSERT(ra[x] == FZ_CANARY_BYTE,
                              "relight_rows_mode wrote into the stride gap");
                if (mp->mode == PTLF_MODE_DEFAULT && plain)
                    FZ_ASSERT(memcmp(ra, plain + (size_t)y * stride, w * bpp) ==
                                  0,
                              "relight_rows_mode DEFAULT differs from "
                              "ptlf_relight_rows");
            }
        }
        fz_buf_free(&a);
        fz_buf_free(&b);
    }
    /* NULL camera or params. */
    {
        uint8_t px[4];
        FZ_ASSERT(ptlf_relight_rows_mode(s, NULL, pm, &list[0], 0, 0,
                                         PTLF_RGB888, px, sizeof px) ==
                          PTLF_E_ARGUMENT &&
                      ptlf_relight_rows_mode(s, cam, pm, NULL, 0, 0,
                                             PTLF_RGB888, px, sizeof px) ==
                          PTLF_E_ARGUMENT,
                  "relight_rows_mode with NULL arguments");
    }
}

/* Relight the whole camera (RGB888 and RGB565) and compare with the
 * reference; then the trailer's row range, format and stride. */
static void relight_camera(ctx *c, uint32_t ci, const ptlf_camera *cam,
                           const ptlf_planes *pm, const ptlf_planes *pr,
                           const int32_t L[3], uint16_t tau, int has_back,
                           int param_run)
{
    ptlf_relight_setup s;
    ref_light r;
    ptlf_status st, want;
    uint32_t w = pm->width, h = pm->height, y, x;
    size_t stride, pixels = (size_t)w * h;
    fz_buf out, out565, outr;

    memset(&s, 0, sizeof s);
    st = fz_status(ptlf_relight_prepare(cam, (uint32_t)has_back, tau, L, &s),
                   "ptlf_relight_prepare");
    want = tau < 16384u && light_valid(L) ? PTLF_OK : PTLF_E_ARGUMENT;
    FZ_ASSERT(st == want, "relight_prepare(light %d %d %d, tau %u): %s",
              (int)L[0], (int)L[1], (int)L[2], tau, ptlf_status_name(st));
    if (st != PTLF_OK)
        return;
    ref_prepare(cam, has_back, tau, L, &r);
    FZ_ASSERT(s.lx_q14 == r.lx && s.ly_q14 == r.ly && s.lz_q14 == r.lz,
              "relight_prepare(%d %d %d): light (%d %d %d), spec (%lld %lld "
              "%lld)",
              (int)L[0], (int)L[1], (int)L[2], s.lx_q14, s.ly_q14, s.lz_q14,
              (long long)r.lx, (long long)r.ly, (long long)r.lz);
    if (c->relit + pixels > CAP_RELIT_PIXELS)
        return;
    c->relit += pixels;

    if (!param_run) {
        uint8_t rgb[3];
        int need_back = 0, k;
        for (k = 0; k < 6; k++)
            need_back |= r.B[k] != 0;
        stride = (size_t)w * 3u + (c->p.stride_slack & 15u);
        fz_buf_init(&out, stride * h, 0);
        fz_buf_init(&outr, stride * h, 0);
        fz_buf_init(&out565, (size_t)w * 2u * h, 0);
        st = fz_status(ptlf_relight_rows(&s, pm, 0, h, PTLF_RGB888, out.data,
                                         stride),
                       "ptlf_relight_rows");
        if (need_back && !pm->lum_back) {
            FZ_ASSERT(st == PTLF_E_ARGUMENT, "relight without LUMB: %s",
                      ptlf_status_name(st));
            goto done;
        }
        FZ_ASSERT(st == PTLF_OK || (!pm->lum_back && s.use_back),
                  "relight_rows(camera %u, all rows): %s", ci,
                  ptlf_status_name(st));
        if (st != PTLF_OK)
            goto done;
        fz_buf_check(&out, "ptlf_relight_rows");
        st = fz_status(ptlf_relight_rows(&s, pm, 0, h, PTLF_RGB565,
                                         out565.data, (size_t)w * 2u),
                       "ptlf_relight_rows");
        FZ_ASSERT(st == PTLF_OK, "relight_rows RGB565: %s",
                  ptlf_status_name(st));
        fz_buf_check(&out565, "ptlf_relight_rows RGB565");
        st = fz_status(ptlf_relight_rows(&s, pr, 0, h, PTLF_RGB888, outr.data,
                                         stride),
                       "ptlf_relight_rows");
        FZ_ASSERT(st == PTLF_OK, "relight_rows on reader planes: %s",
                  ptlf_status_name(st));
        for (y = 0; y < h; y++) {
            const uint8_t *row = out.data + (size_t)y * stride;
            FZ_ASSERT(memcmp(row, outr.data + (size_t)y * stride,
                             (size_t)w * 3u) == 0,
                      "relight: memory and reader planes give other pixels");
            for (x = w * 3u; x < stride; x++)
                FZ_ASSERT(row[x] == FZ_CANARY_BYTE,
                          "relight_rows wrote between rows (byte %u of a "
                          "%zu-byte stride)",
                          x, stride);
            for (x = 0; x < w; x++) {
                uint16_t v, e;
                ref_pixel(cam, &r, pm, (size_t)y * w + x, rgb);
                FZ_ASSERT(memcmp(row + 3u * x, rgb, 3) == 0,
                          "camera %u pixel (%u,%u), light (%d %d %d) tau %u "
                          "back %d: relit %u %u %u, spec %u %u %u",
                          ci, x, y, (int)L[0], (int)L[1], (int)L[2], tau,
                          has_back, row[3 * x], row[3 * x + 1], row[3 * x + 2],
                          rgb[0], rgb[1], rgb[2]);
                e = (uint16_t)((rgb[0] >> 3) << 11 | (rgb[1] >> 2) << 5 |
                               (rgb[2] >> 3));
                memcpy(&v, out565.data + ((size_t)y * w + x) * 2u, 2);
                FZ_ASSERT(v == e, "RGB565 pixel (%u,%u): %04x, spec %04x", x,
                          y, v, e);
            }
        }
    done:
        fz_buf_free(&out);
        fz_buf_free(&outr);
        fz_buf_free(&out565);
        return;
    }

    /* The trailer's rows, format and stride: exact status expected. */
    {
        uint32_t row0 = (uint32_t)(c->p.row0 % (h + 2u));
        uint32_t rows = (uint32_t)(c->p.rows % (h + 2u));
        ptlf_pixel_format fmt = (c->p.relight_bits & R_BAD_FORMAT)
                                    ? (ptlf_pixel_format)(2 + c->p.fmt)
                                    : (ptlf_pixel_format)(c->p.fmt & 1u);
        size_t bpp = fmt == PTLF_RGB565 ? 2u : 3u, nrows;
        stride = (size_t)w * bpp + c->p.stride_slack;
        if ((c->p.relight_bits & R_SHORT_STRIDE) && stride > 0)
            stride = (size_t)w * bpp - 1u;
        if (fmt != PTLF_RGB888 && fmt != PTLF_RGB565)
            want = PTLF_E_ARGUMENT;
        else if (s.use_back && !pm->lum_back)
            want = PTLF_E_ARGUMENT;
        else if (row0 > h || rows > h - row0)
            want = PTLF_E_ARGUMENT;
        else if (stride < (size_t)w * bpp)
            want = PTLF_E_BUFFER;
        else
            want = PTLF_OK;
        nrows = want == PTLF_OK ? rows : 1u;
        fz_buf_init(&out, stride * nrows, 0);
        st = fz_status(ptlf_relight_rows(&s, pm, row0, rows, fmt, out.data,
                                         stride),
                       "ptlf_relight_rows");
        FZ_ASSERT(st == want, "relight_rows(row0 %u, rows %u of %u, fmt %d, "
                              "stride %zu): %s, expected %s",
                  row0, rows, h, (int)fmt, stride, ptlf_status_name(st),
                  ptlf_status_name(want));
        fz_buf_check(&out, "ptlf_relight_rows");
        check_modes(c, &s, cam, pm, pr, row0, rows, fmt, stride,
                    st == PTLF_OK ? out.data : NULL);
        if (st == PTLF_OK) {
            uint8_t rgb[3];
            for (y = 0; y < rows; y++) {
                const uint8_t *row = out.data + (size_t)y * stride;
                for (x = (uint32_t)(w * bpp); x < stride; x++)
                    FZ_ASSERT(row[x] == FZ_CANARY_BYTE,
                              "relight_rows wrote into the stride gap");
                for (x = 0; x < w; x++) {
                    ref_pixel(cam, &r, pm, (size_t)(row0 + y) * w + x, rgb);
                    if (fmt == PTLF_RGB888) {
                        FZ_ASSERT(memcmp(row + 3u * x, rgb, 3) == 0,
                                  "camera %u pixel (%u,%u): relit differs "
                                  "from the spec",
                                  ci, x, row0 + y);
                    } else {
                        uint16_t v, e = (uint16_t)((rgb[0] >> 3) << 11 |
                                                   (rgb[1] >> 2) << 5 |
                                                   (rgb[2] >> 3));
                        memcpy(&v, row + 2u * x, 2);
                        FZ_ASSERT(v == e, "RGB565 pixel differs from spec");
                    }
                }
            }
        }
        fz_buf_free(&out);
    }
}

/* Do [p, p+n) lie inside [base, base+size)? */
static int inside(const uint8_t *p, size_t n, const uint8_t *base, size_t size)
{
    return base && p >= base && (size_t)(p - base) <= size &&
           n <= size - (size_t)(p - base);
}

static void check_plane_ptr(const ctx *c, const uint8_t *p, size_t n,
                            const fz_buf *buf, size_t buf_size, int mem,
                            const char *which)
{
    FZ_ASSERT(inside(p, n, buf->data, buf_size) ||
                  (mem && inside(p, n, c->file, c->size)),
              "decode_camera: %s plane of %zu bytes outside the file and the "
              "buffer",
              which, n);
}

static void check_cameras(ctx *c)
{
    static const int32_t lights[][3] = {
        {0, 0, 65536},        {65536, 0, 0},       {0, -65536, 0},
        {30000, -20000, 50000}, {0, 0, -65536},    {1000, 2000, -300},
        {-16777216, 16777216, 16777216},           {1, 0, 0},
        {0, 0, 0},            {0, 0, 16777217},    {-16777217, 5, 5},
        {INT32_MIN, INT32_MIN, INT32_MIN}, {12, -3, 1},
    };
    uint32_t n = c->info.camera_count < CAP_RELIT_CAMERAS ? c->info.camera_count
                                                           : CAP_RELIT_CAMERAS;
    uint32_t k, ci;
    int file_back = (c->info.flags & PTLF_FLAG_HAS_BACK) != 0;
    for (k = 0; k <= n; k++) {
        size_t need_m = 0, need_r = 0, bufsize;
        ptlf_status sm, sr;
        ptlf_planes pm, pr;
        ptlf_camera cam;
        fz_buf bm, br;
        size_t i, pixels;
        ci = k < n ? k : (uint32_t)(c->p.extra_camera % c->info.camera_count);
        /* Not strict: with a short buffer the memory decoder can fail on
         * an in-place plane's CRC where the reader stops at PTLF_E_BUFFER. */
        if (!healthy_as(c, 0))
            return;
        sm = fz_status(ptlf_camera_buffer_size(&c->dm, ci, &need_m),
                       "ptlf_camera_buffer_size");
        sr = fz_status(ptlf_camera_buffer_size(&c->dr, ci, &need_r),
                       "ptlf_camera_buffer_size");
        FZ_ASSERT(sm == PTLF_OK && sr == PTLF_OK && need_m == need_r,
                  "camera_buffer_size(%u): %s / %s", ci, ptlf_status_name(sm),
                  ptlf_status_name(sr));
        FZ_ASSERT(ptlf_camera_buffer_size(&c->dm, c->info.camera_count,
                                          &need_m) == PTLF_E_ARGUMENT,
                  "camera_buffer_size(camera_count)");
        if (need_r > CAP_CAMERA_BUF)
            continue;
        bufsize = need_r;
        if (c->p.cambuf_shrink & 0x80000000u)
            bufsize = (c->p.cambuf_shrink & 0x7fffffffu) % (need_r + 1u);
        fz_buf_init(&bm, bufsize, 0);
        fz_buf_init(&br, bufsize, 0);
        memset(&pm, 0, sizeof pm);
        memset(&pr, 0, sizeof pr);
        sm = fz_status(ptlf_decode_camera(&c->dm, ci, &pm, bm.data, bufsize,
                                          c->flags),
                       "ptlf_decode_camera");
        sr = fz_status(ptlf_decode_camera(&c->dr, ci, &pr, br.data, bufsize,
                                          c->flags),
                       "ptlf_decode_camera");
        fz_buf_check(&bm, "ptlf_decode_camera (memory)");
        fz_buf_check(&br, "ptlf_decode_camera (reader)");
        check_sticky(&c->dm, sm, "ptlf_decode_camera");
        check_sticky(&c->dr, sr, "ptlf_decode_camera");
        /* The memory decoder uses raw planes in place: with a short buffer
         * it can succeed where the reader cannot. */
        FZ_ASSERT(sm == sr || (bufsize < need_r && sr == PTLF_E_BUFFER),
                  "decode_camera(%u, buffer %zu of %zu): memory %s, reader %s",
                  ci, bufsize, need_r, ptlf_status_name(sm),
                  ptlf_status_name(sr));
        if (sm != PTLF_OK || sr != PTLF_OK) {
            fz_buf_free(&bm);
            fz_buf_free(&br);
            continue;
        }
        FZ_ASSERT(ptlf_get_camera(&c->dm, ci, &cam) == PTLF_OK, "get_camera");
        FZ_ASSERT(pm.width == cam.width && pm.height == cam.height &&
                      pr.width == cam.width && pr.height == cam.height,
                  "decode_camera(%u): planes %ux%u / %ux%u, camera %ux%u", ci,
                  pm.width, pm.height, pr.width, pr.height, cam.width,
                  cam.height);
        pixels = (size_t)cam.width * cam.height;
        FZ_ASSERT(pm.lum_front && pm.chroma && pr.lum_front && pr.chroma &&
                      !pm.lum_back == !file_back && !pr.lum_back == !file_back &&
                      !pm.depth_le == !(c->info.flags & PTLF_FLAG_HAS_DEPTH) &&
                      !pr.depth_le == !(c->info.flags & PTLF_FLAG_HAS_DEPTH),
                  "decode_camera(%u): wrong set of planes", ci);
        check_plane_ptr(c, pm.lum_front, 6 * pixels, &bm, bufsize, 1, "LUMF");
        check_plane_ptr(c, pr.lum_front, 6 * pixels, &br, bufsize, 0, "LUMF");
        check_plane_ptr(c, pm.chroma, 3 * pixels, &bm, bufsize, 1, "CHRM");
        check_plane_ptr(c, pr.chroma, 3 * pixels, &br, bufsize, 0, "CHRM");
        FZ_ASSERT(memcmp(pm.lum_front, pr.lum_front, 6 * pixels) == 0 &&
                      memcmp(pm.chroma, pr.chroma, 3 * pixels) == 0,
                  "decode_camera(%u): planes differ", ci);
        if (file_back) {
            check_plane_ptr(c, pm.lum_back, 6 * pixels, &bm, bufsize, 1, "LUMB");
            check_plane_ptr(c, pr.lum_back, 6 * pixels, &br, bufsize, 0, "LUMB");
            FZ_ASSERT(memcmp(pm.lum_back, pr.lum_back, 6 * pixels) == 0,
                      "decode_camera(%u): LUMB differs", ci);
        }
        if (pm.depth_le) {
            check_plane_ptr(c, pm.depth_le, 2 * pixels, &bm, bufsize, 1, "DPTH");
            check_plane_ptr(c, pr.depth_le, 2 * pixels, &br, bufsize, 0, "DPTH");
            FZ_ASSERT(memcmp(pm.depth_le, pr.depth_le, 2 * pixels) == 0,
                      "decode_camera(%u): DPTH differs", ci);
        }
        /* World to camera with a validated frame: no overflow. */
        {
            int32_t wv[3] = {c->p.light[0], c->p.light[1], c->p.light[2]}, cv[3];
            ptlf_world_to_camera(&cam, wv, cv);
        }
        for (i = 0; i < sizeof lights / sizeof lights[0]; i++)
            relight_camera(c, ci, &cam, &pm, &pr, lights[i],
                           c->info.tau_q14, file_back, 0);
        /* Blend band lights at tau, and the trailer's light. */
        {
            int32_t band[3] = {9000, 0, (int32_t)c->info.tau_q14 / 2};
            relight_camera(c, ci, &cam, &pm, &pr, band, c->info.tau_q14,
                           file_back, 0);
            band[2] = -band[2];
            relight_camera(c, ci, &cam, &pm, &pr, band, c->info.tau_q14,
                           file_back, 0);
        }
        relight_camera(c, ci, &cam, &pm, &pr, c->p.light,
                       (c->p.relight_bits & R_PARAM_TAU) ? c->p.tau
                                                         : c->info.tau_q14,
                       (c->p.relight_bits & R_FLIP_BACK) ? !file_back
                                                         : file_back,
                       0);
        relight_camera(c, ci, &cam, &pm, &pr, c->p.light,
                       (c->p.relight_bits & R_PARAM_TAU) ? c->p.tau
                                                         : c->info.tau_q14,
                       (c->p.relight_bits & R_FLIP_BACK) ? !file_back
                                                         : file_back,
                       1);
        fz_buf_free(&bm);
        fz_buf_free(&br);
    }
}

/* relight_prepare with an arbitrary camera record: OK or ARGUMENT, no UB. */
static void check_prepare_any(const uint8_t *data, size_t size, const params *p)
{
    ptlf_camera cam;
    ptlf_relight_setup s;
    ptlf_status st, want;
    memset(&cam, 0, sizeof cam);
    memcpy(&cam, data, size < sizeof cam ? size : sizeof cam);
    want = p->tau < 16384u && light_valid(p->light) ? PTLF_OK : PTLF_E_ARGUMENT;
    st = fz_status(ptlf_relight_prepare(&cam, 1, p->tau, p->light, &s),
                   "ptlf_relight_prepare");
    FZ_ASSERT(st == want, "relight_prepare(any camera): %s",
              ptlf_status_name(st));
    st = fz_status(ptlf_relight_prepare(&cam, 0, 0, p->light, NULL),
                   "ptlf_relight_prepare");
    FZ_ASSERT(st == PTLF_E_ARGUMENT, "relight_prepare(NULL setup)");
}

/* ------------------------------------------------------------------ */
/* Zero copy (memory decoder only), verify.                            */

static void check_in_place(ctx *c)
{
    uint32_t i, n = c->info.chunk_count < CAP_CHUNKS ? c->info.chunk_count
                                                      : CAP_CHUNKS;
    for (i = 0; i < n; i++) {
        ptlf_chunk ch;
        const uint8_t *p = NULL;
        ptlf_status s, want;
        if (!healthy_as(c, 0)) /* only the memory decoder ran the last call */
            return;
        FZ_ASSERT(ptlf_get_chunk(&c->dm, i, &ch) == PTLF_OK, "get_chunk");
        s = fz_status(ptlf_chunk_in_place(&c->dm, &ch, &p, c->flags),
                      "ptlf_chunk_in_place");
        if (ch.codec != PTLF_CODEC_RAW || ch.filter != PTLF_FILTER_NONE)
            want = PTLF_E_UNSUPPORTED;
        else if (!(c->flags & PTLF_DECODE_NO_CRC) &&
                 ptlf_crc32c(0, c->file + ch.offset, (size_t)ch.stored_length) !=
                     ch.crc)
            want = PTLF_E_CHUNK_CRC;
        else
            want = PTLF_OK;
        FZ_ASSERT(s == want, "chunk_in_place(%u): %s, expected %s", i,
                  ptlf_status_name(s), ptlf_status_name(want));
        check_sticky(&c->dm, s, "ptlf_chunk_in_place");
        if (s == PTLF_OK)
            FZ_ASSERT(p == c->file + ch.offset, "chunk_in_place(%u): pointer",
                      i);
        s = fz_status(ptlf_chunk_in_place(&c->dr, &ch, &p, c->flags),
                      "ptlf_chunk_in_place");
        FZ_ASSERT(s == PTLF_E_UNSUPPORTED, "chunk_in_place on a reader: %s",
                  ptlf_status_name(s));
    }
}

static void check_verify(ctx *c)
{
    ptlf_status sm, sr;
    if (!healthy_as(c, 0)) /* after check_in_place */
        return;
    sm = fz_status(ptlf_verify(&c->dm), "ptlf_verify");
    sr = fz_status(ptlf_verify(&c->dr), "ptlf_verify");
    FZ_ASSERT(sm == sr && ptlf_error_chunk(&c->dm) == ptlf_error_chunk(&c->dr),
              "verify: memory %s (chunk %u), reader %s (chunk %u)",
              ptlf_status_name(sm), ptlf_error_chunk(&c->dm),
              ptlf_status_name(sr), ptlf_error_chunk(&c->dr));
    check_sticky(&c->dm, sm, "ptlf_verify");
    if (sm == PTLF_OK) {
        /* Oracle: every CRC matches and every padding byte is zero. */
        uint64_t pos = 64u + 40u * (uint64_t)c->info.chunk_count, i;
        for (i = 0; i < c->info.chunk_count; i++) {
            const uint8_t *e = c->file + 64 + 40 * i;
            uint64_t off = fz_le64(e + 16), len = fz_le64(e + 24);
            FZ_ASSERT(ptlf_crc32c(0, c->file + off, (size_t)len) ==
                          fz_le32(e + 12),
                      "verify passed a bad CRC in chunk %llu",
                      (unsigned long long)i);
            for (; pos < off; pos++)
                FZ_ASSERT(c->file[pos] == 0,
                          "verify passed padding byte %llu = %02x",
                          (unsigned long long)pos, c->file[pos]);
            pos = off + len;
        }
    }
}

/* A reader whose n-th call fails: the failing call must say PTLF_E_IO. */
typedef struct fault_run {
    ptlf_decoder d;
    fz_reader r;
    int stop;
} fault_run;

/* After one call: if its read failed, it must have said PTLF_E_IO; stop at
 * the first failure of either kind. */
static void fault_step(fault_run *f, int failed_before, ptlf_status s,
                       const char *what)
{
    fz_status(s, what);
    if (!failed_before && f->r.failed) {
        FZ_ASSERT(s == PTLF_E_IO, "%s: read %llu failed, it says %s", what,
                  (unsigned long long)f->r.fail_at, ptlf_status_name(s));
        f->stop = 1;
    }
    if (s != PTLF_OK && s != PTLF_E_ARGUMENT && s != PTLF_E_BUFFER)
        f->stop = 1;
}

#define FAULT_STEP(f, call, what)                                              \
    do {                                                                       \
        int fb_ = (f)->r.failed;                                               \
        if (!(f)->stop)                                                        \
            fault_step((f), fb_, (call), (what));                              \
    } while (0)

static void check_faults(ctx *c)
{
    fault_run f;
    ptlf_status s;
    uint32_t i;
    uint8_t *ws = (uint8_t *)fz_xmalloc(c->ws_size);
    memset(&f, 0, sizeof f);
    f.r.data = c->file;
    f.r.size = c->size;
    f.r.fail_at = 1u + c->p.fault_at;
    s = fz_status(ptlf_open_reader(&f.d, fz_read, &f.r, c->size, &c->p.lim, ws,
                                   c->ws_size),
                  "ptlf_open_reader (faulty)");
    if (f.r.failed)
        FZ_ASSERT(s == PTLF_E_IO, "open: read %llu failed, open says %s",
                  (unsigned long long)f.r.fail_at, ptlf_status_name(s));
    else
        FZ_ASSERT(s == c->open_status, "open: no read failed, but %s vs %s",
                  ptlf_status_name(s), ptlf_status_name(c->open_status));
    f.stop = s != PTLF_OK;
    if (!f.stop) {
        ptlf_info info;
        ptlf_camera cam;
        ptlf_chunk ch;
        int16_t dir[3];
        uint16_t tri[3];
        char key[256];
        uint8_t value[64];
        size_t need = 0;
        FAULT_STEP(&f, ptlf_get_info(&f.d, &info), "get_info (faulty)");
        for (i = 0; i < c->info.camera_count && i < 4u; i++)
            FAULT_STEP(&f, ptlf_get_camera(&f.d, i, &cam), "get_camera (faulty)");
        if (c->info.light_count)
            FAULT_STEP(&f, ptlf_get_light(&f.d, c->info.light_count - 1u, dir,
                                          NULL),
                       "get_light (faulty)");
        if (c->info.triangle_count)
            FAULT_STEP(&f, ptlf_get_triangle(&f.d, 0, tri),
                       "get_triangle (faulty)");
        if (c->info.meta_count)
            FAULT_STEP(&f, ptlf_get_meta(&f.d, c->info.meta_count - 1u, key,
                                         sizeof key, value, sizeof value, NULL,
                                         NULL),
                       "get_meta (faulty)");
        FAULT_STEP(&f, ptlf_find_chunk(&f.d, 0, PTLF_CHUNK_CHRM, &ch),
                   "find_chunk (faulty)");
        FAULT_STEP(&f, ptlf_camera_buffer_size(&f.d, 0, &need),
                   "camera_buffer_size (faulty)");
        if (!f.stop && need <= CAP_CAMERA_BUF) {
            ptlf_planes pl;
            uint8_t *buf = (uint8_t *)fz_xmalloc(need);
            FAULT_STEP(&f, ptlf_decode_camera(&f.d, 0, &pl, buf, need, c->flags),
                       "decode_camera (faulty)");
            free(buf);
        }
        for (i = 0; !f.stop && i < c->info.chunk_count && i < 16u; i++) {
            FAULT_STEP(&f, ptlf_get_chunk(&f.d, i, &ch), "get_chunk (faulty)");
            if (!f.stop && ch.raw_length <= CAP_CHUNK_RAW &&
                c->decoded + ch.raw_length <= CAP_DECODE_TOTAL) {
                uint8_t *buf = (uint8_t *)fz_xmalloc((size_t)ch.raw_length);
                c->decoded += ch.raw_length;
                FAULT_STEP(&f, ptlf_decode_chunk(&f.d, &ch, buf,
                                                 (size_t)ch.raw_length,
                                                 c->flags),
                           "decode_chunk (faulty)");
                free(buf);
            }
        }
        FAULT_STEP(&f, ptlf_verify(&f.d), "verify (faulty)");
    }
    free(ws);
}

/* ------------------------------------------------------------------ */

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ctx c;
    fz_input in;
    size_t need;

    check_static_api();
    memset(&c, 0, sizeof c);
    fz_split(data, size, &in);
    parse_params(in.trailer, in.trailer_size, &c.p);
    if (c.p.mode & M_KEEP_TRAILER) {
        free(in.file);
        in.file = fz_dup(data, size);
        in.file_size = size;
    }
    fz_fix_crcs(in.file, in.file_size, c.p.mode & M_FIXUPS);
    if ((c.p.mode & M_TRUNCATE) && c.p.trunc) {
        size_t cut = c.p.trunc < in.file_size ? c.p.trunc : in.file_size;
        uint8_t *t = fz_dup(in.file, in.file_size - cut); /* exact size again */
        free(in.file);
        in.file = t;
        in.file_size -= cut;
    }
    c.file = in.file;
    c.size = in.file_size;
    c.flags = (c.p.mode & M_NO_CRC) ? PTLF_DECODE_NO_CRC : 0u;

    check_prepare_any(size > 64 ? data + 64 : data, size > 64 ? size - 64 : size,
                      &c.p);

    need = ptlf_workspace_size(&c.p.lim);
    FZ_ASSERT((need == 0) == !c.p.lim_valid, "workspace_size %zu for %s limits",
              need, c.p.lim_valid ? "valid" : "invalid");
    c.ws_size = need ? need : 4096u;
    if (c.p.ws_mode % 3u == 1u)
        c.ws_size = c.ws_size > 8 ? c.ws_size - 8u : 0u; /* too small */
    else if (c.p.ws_mode % 3u == 2u)
        c.ws_size += 64u * (c.p.ws_mode & 0x3fu) + 8u; /* more than needed */
    c.wsm = (uint8_t *)fz_xmalloc(c.ws_size);
    c.wsr = (uint8_t *)fz_xmalloc(c.ws_size);

    c.open_status = open_both(&c);
    {
        static int debug = -1;
        if (debug < 0)
            debug = getenv("PTLF_FUZZ_DEBUG") != NULL;
        if (debug)
            fprintf(stderr, "fuzz: %zu+%zu bytes, mode %02x limits %02x: open "
                            "%s (chunk %u)\n",
                    c.size, in.trailer_size, c.p.mode, c.p.limit_bits,
                    ptlf_status_name(c.open_status), ptlf_error_chunk(&c.dm));
    }
    if (!c.p.lim_valid)
        FZ_ASSERT(c.open_status == PTLF_E_ARGUMENT, "invalid limits: %s",
                  ptlf_status_name(c.open_status));
    else if (c.p.ws_mode % 3u == 1u)
        FZ_ASSERT(c.open_status == PTLF_E_WORKSPACE, "small workspace: %s",
                  ptlf_status_name(c.open_status));
    if (c.p.ws_mode % 3u == 0u && c.p.lim_valid && (c.p.ws_mode & 0x40u) &&
        c.ws_size > 8) {
        /* Misaligned workspace. */
        ptlf_decoder d;
        ptlf_status s = fz_status(ptlf_open_memory(&d, c.file, c.size, &c.p.lim,
                                                   c.wsm + 4, c.ws_size - 4u),
                                  "ptlf_open_memory (misaligned)");
        FZ_ASSERT(s == PTLF_E_WORKSPACE, "misaligned workspace: %s",
                  ptlf_status_name(s));
    }

    if (c.open_status != PTLF_OK) {
        /* A failed decoder refuses everything, the same way twice. */
        ptlf_info i1;
        ptlf_camera cam;
        ptlf_chunk ch;
        ptlf_status s1 = fz_status(ptlf_get_info(&c.dm, &i1), "ptlf_get_info");
        FZ_ASSERT(s1 != PTLF_OK, "get_info OK after open failed with %s",
                  ptlf_status_name(c.open_status));
        if (fz_is_file_error(c.open_status))
            FZ_ASSERT(s1 == c.open_status, "open %s, then get_info %s",
                      ptlf_status_name(c.open_status), ptlf_status_name(s1));
        FZ_ASSERT(fz_status(ptlf_get_camera(&c.dr, 0, &cam), "ptlf_get_camera") !=
                      PTLF_OK,
                  "get_camera after failed open");
        FZ_ASSERT(fz_status(ptlf_verify(&c.dr), "ptlf_verify") != PTLF_OK,
                  "verify after failed open");
        FZ_ASSERT(fz_status(ptlf_find_chunk(&c.dm, 0, PTLF_CHUNK_LUMF, &ch),
                            "ptlf_find_chunk") != PTLF_OK,
                  "find_chunk after failed open");
        if (fz_status(ptlf_get_chunk(&c.dm, 0, &ch), "ptlf_get_chunk") ==
            PTLF_OK) {
            uint8_t b[64];
            FZ_ASSERT(fz_status(ptlf_decode_chunk(&c.dm, &ch, b, sizeof b, 0),
                                "ptlf_decode_chunk") != PTLF_OK,
                      "decode_chunk after failed open");
        }
        if ((c.p.mode & M_FAULTS) && c.p.lim_valid && c.p.ws_mode % 3u != 1u)
            check_faults(&c);
    } else {
        FZ_ASSERT(ptlf_get_info(&c.dm, &c.info) == PTLF_OK, "get_info");
        {
            ptlf_info b;
            memset(&b, 0, sizeof b);
            FZ_ASSERT(ptlf_get_info(&c.dr, &b) == PTLF_OK, "get_info");
            FZ_ASSERT(b.version_major == c.info.version_major &&
                          b.version_minor == c.info.version_minor &&
                          b.profile == c.info.profile &&
                          b.flags == c.info.flags &&
                          b.camera_count == c.info.camera_count &&
                          b.chunk_count == c.info.chunk_count &&
                          b.file_size == c.info.file_size &&
                          b.tau_q14 == c.info.tau_q14 &&
                          b.light_count == c.info.light_count &&
                          b.triangle_count == c.info.triangle_count &&
                          b.meta_count == c.info.meta_count,
                      "info differs between memory and reader");
        }
        check_accessors(&c);
        check_chunks(&c);
        check_cameras(&c);
        check_in_place(&c);
        check_verify(&c);
        if (c.p.mode & M_FAULTS)
            check_faults(&c);
    }
    free(c.wsm);
    free(c.wsr);
    free(in.file);
    return 0;
}
