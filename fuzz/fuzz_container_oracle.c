/*
 * fuzz_container_oracle.c - the container fuzz target's file-free calls and its
 * oracles of the index, the records and the accessors
 * (fuzz_container.h).
 */
#include "fuzz_container.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ */
/* Calls that need no file.                                            */

void check_static_api(void)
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
        int known = (v >= 0 && v <= 7) || (v >= 10 && v <= 32);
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
    /* profile 3 is a light field whose front set is reserved (C6) */
    int p3 = in->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL;
    int lf = in->profile == PTLF_PROFILE_LIGHT_FIELD || p3;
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
                  "PTM_2D / IMAGE_MODEL camera: depth range");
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
            /* profiles 3 and 4 quantise in QUAN / QLIN: C6 */
            if ((h == 1 && !back) ||
                (h == 0 && (p3 || in->profile == PTLF_PROFILE_IMAGE_MODEL))) {
                FZ_ASSERT(s == 0 && b == 0, "camera %u: reserved set %d not 0",
                          i, h);
                continue;
            }
            FZ_ASSERT(s >= 1 && s * (255 + (b < 0 ? -b : b)) <= (1 << 27),
                      "camera %u: C5 broken for set %d coefficient %d", i, h,
                      k);
        }
}

/* §5's order: CAMS LGHT TOPO META MODL QUAN VDIR QLIN BTAB; LUMF LUMB
 * CHRM DPTH LUMQ HNRM VISB (ranks 0-8 and 0-6), then ancillary types by
 * value. Without the models compiled in, the 1.1 and 1.2 types are
 * unknown: refused anyway (R12). */
#define KNOWN_TYPES 9u
static uint64_t type_rank(uint32_t type, int global)
{
    static const uint32_t g[9] = {PTLF_CHUNK_CAMS, PTLF_CHUNK_LGHT,
                                  PTLF_CHUNK_TOPO, PTLF_CHUNK_META,
                                  PTLF_CHUNK_MODL, PTLF_CHUNK_QUAN,
                                  PTLF_CHUNK_VDIR, PTLF_CHUNK_QLIN,
                                  PTLF_CHUNK_BTAB};
    static const uint32_t p[7] = {PTLF_CHUNK_LUMF, PTLF_CHUNK_LUMB,
                                  PTLF_CHUNK_CHRM, PTLF_CHUNK_DPTH,
                                  PTLF_CHUNK_LUMQ, PTLF_CHUNK_HNRM,
                                  PTLF_CHUNK_VISB};
    uint64_t i;
    for (i = 0; i < (global ? 9u : 7u); i++)
        if ((global ? g : p)[i] == type)
            return i;
    return KNOWN_TYPES + type;
}

static uint64_t align64(uint64_t x) { return (x + 63u) & ~(uint64_t)63u; }

/* Width and height of camera i from the CAMS bytes of the file. */
void file_dims(const ctx *c, uint32_t i, uint64_t *w, uint64_t *h)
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
    unsigned seen = 0, need_g, need_c, may_g, may_c;
    int p3 = in->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL;
    int p4 = in->profile == PTLF_PROFILE_IMAGE_MODEL;
    int lf = in->profile == PTLF_PROFILE_LIGHT_FIELD || p3;
    /* R17: bit k = known type of rank k in the group; profile 3's VDIR,
     * HNRM, VISB and profile 4's BTAB and CHRM follow MODL (oracle_model,
     * oracle_image) */
    need_g = 1u | 2u | (lf ? 4u : 0u) | (p3 ? 16u | 32u : 0u) |
             (p4 ? 16u | 128u : 0u);
    need_c = p3   ? 4u | 8u | 16u
             : p4 ? 16u
                  : 1u | 4u | ((in->flags & PTLF_FLAG_HAS_BACK) ? 2u : 0u) |
                        ((in->flags & PTLF_FLAG_HAS_DEPTH) ? 8u : 0u);
    may_g = need_g | 8u | (p3 ? 64u : 0u) | (p4 ? 256u : 0u);
    may_c = need_c | (p3 ? 32u | 64u : 0u) | (p4 ? 4u : 0u);
    FZ_ASSERT(!p3 || PTLF_OPENS_PROFILE_MODEL,
              "profile 3 opened by a runtime without it (R10a)");
    FZ_ASSERT(!p4 || PTLF_OPENS_PROFILE_IMAGE,
              "profile 4 opened by a runtime without it (R10a)");
    FZ_ASSERT(in->file_size == c->size, "file_size %llu of a %zu-byte file",
              (unsigned long long)in->file_size, c->size);
    FZ_ASSERT(in->version_major == 1, "version %u", in->version_major);
    FZ_ASSERT(in->camera_count >= 1 && in->camera_count <= c->p.lim.max_cameras &&
                  in->chunk_count >= 3 && in->chunk_count <= c->p.lim.max_chunks,
              "counts beyond limits");
    FZ_ASSERT(lf ? in->camera_count >= 3 && (in->flags & ~1u) == 2u &&
                       (!p3 || in->flags == 2u)
                  : (in->profile == PTLF_PROFILE_PTM_2D || p4) &&
                        in->camera_count == 1 && in->flags == 0,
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
            FZ_ASSERT(type_rank(type, global) < KNOWN_TYPES &&
                          ((global ? may_g : may_c) >> type_rank(type, global) & 1u),
                      "entry %llu: critical type %08x accepted in %s group of "
                      "profile %u",
                      (unsigned long long)i, type, global ? "global" : "camera",
                      in->profile);
        }
        FZ_ASSERT(type != PTLF_CHUNK_VISB || filter == PTLF_FILTER_NONE,
                  "entry %llu: VISB with a filter", (unsigned long long)i);
        if (!global && type_rank(type, 0) >= 4 && type_rank(type, 0) < KNOWN_TYPES) {
            /* LUMQ, HNRM, VISB: R34, oracle_model; profile 4's LUMQ:
             * oracle_image */
        } else if (!global && type_rank(type, 0) < 4) {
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
        if (type_rank(type, global) < KNOWN_TYPES)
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
    FZ_ASSERT(lf || in->triangle_count == 0, "PTM_2D or IMAGE_MODEL with triangles");
    FZ_ASSERT(in->tau_q14 < 16384u &&
                  (in->profile == PTLF_PROFILE_LIGHT_FIELD || in->tau_q14 == 0),
              "tau %u", in->tau_q14);
    FZ_ASSERT(in->light_count <= 65536u && in->meta_count <= 256u,
              "light or meta count");
    FZ_ASSERT(!lf ||
                  (in->triangle_count >= 1 &&
                   in->triangle_count <= 2u * in->camera_count),
              "triangle count %u", in->triangle_count);
}

/* ------------------------------------------------------------------ */
/* Accessors: both decoders, compared, plus the oracles.               */

void check_accessors(ctx *c)
{
    const ptlf_info *in = &c->info;
    uint32_t i, n;
    uint8_t prev_key[256];
    uint32_t prev_len = 0;

    oracle_index(c);
    oracle_model(c);
    oracle_image(c);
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

const uint8_t *fz_global_chunk(const ctx *c, uint32_t type, uint64_t *len)
{
    uint32_t i;
    for (i = 0; i < c->info.chunk_count; i++) {
        const uint8_t *e = c->file + 64 + 40 * (size_t)i;
        if (fz_le32(e + 4) != PTLF_GLOBAL)
            break;
        if (fz_le32(e) == type) {
            *len = fz_le64(e + 32);
            return c->file + fz_le64(e + 16);
        }
    }
    *len = 0;
    return NULL;
}
