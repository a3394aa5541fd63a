/*
 * cmd_info.c - `ptlf info FILE [--json]`: header, cameras, lights,
 * topology, metadata and the chunk index of a container.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_args.h"
#include "commands.h"
#include "open_container.h"

static const char *profile_name(uint32_t p)
{
    return p == PTLF_PROFILE_LIGHT_FIELD ? "LIGHT_FIELD"
           : p == PTLF_PROFILE_PTM_2D    ? "PTM_2D"
           : p == PTLF_PROFILE_LIGHT_FIELD_MODEL ? "LIGHT_FIELD_MODEL"
           : p == PTLF_PROFILE_IMAGE_MODEL ? "IMAGE_MODEL"
                                         : "?";
}

/* Profile 4's names (spec 1.2 §16.1). */
static const char *basis_name(uint32_t b)
{
    return b == PTLF_BASIS_QUAD9      ? "quad9"
           : b == PTLF_BASIS_PTM6     ? "ptm6"
           : b == PTLF_BASIS_HSH      ? "hsh"
           : b == PTLF_BASIS_SH       ? "sh"
           : b == PTLF_BASIS_RBF      ? "rbf"
           : b == PTLF_BASIS_BILINEAR ? "bilinear"
                                      : "unknown";
}

static const char *layout_name(uint32_t l)
{
    return l == PTLF_LAYOUT_LUM ? "lum" : l == PTLF_LAYOUT_RGB ? "rgb"
           : l == PTLF_LAYOUT_MRGB ? "mrgb" : "?";
}

/* The srcf chunk's format (§16.9): 1 .rti, 2 relight info.json; 0 none. */
static uint32_t srcf_format(ptlf_decoder *d, uint64_t *len)
{
    ptlf_chunk ch;
    uint8_t b[8];
    *len = 0;
    if (ptlf_find_chunk(d, PTLF_GLOBAL, PTLF_CHUNK_SRCF, &ch) != PTLF_OK ||
        ch.raw_length < 8)
        return 0;
    {
        uint8_t *all = malloc((size_t)ch.raw_length);
        uint32_t f = 0;
        if (all && ptlf_decode_chunk(d, &ch, all, (size_t)ch.raw_length, 0) ==
                       PTLF_OK) {
            memcpy(b, all, 8);
            f = b[0] | b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
            *len = ch.raw_length - 8;
        }
        free(all);
        return f;
    }
}

static const char *srcf_name(uint32_t f)
{
    return f == 1 ? "rti" : f == 2 ? "relight" : "unknown";
}

static void fourcc(uint32_t t, char out[5])
{
    int i;
    for (i = 0; i < 4; i++) {
        unsigned char ch = (unsigned char)(t >> (8 * i));
        out[i] = (ch >= 0x20 && ch < 0x7f) ? (char)ch : '?';
    }
    out[4] = 0;
}

static void json_string(const uint8_t *s, size_t n)
{
    size_t i;
    putchar('"');
    for (i = 0; i < n; i++) {
        unsigned char ch = s[i];
        if (ch == '"' || ch == '\\')
            printf("\\%c", ch);
        else if (ch < 0x20)
            printf("\\u%04x", ch);
        else
            putchar(ch);
    }
    putchar('"');
}

/* Profile 3's model (spec 1.1 §15.1, §15.3) from MODL and VDIR: 0, or -1
 * when the file has none. */
typedef struct model_desc {
    unsigned basis, k, horizon, visibility, dirs, tris;
} model_desc;

static int read_model(ptlf_decoder *d, model_desc *m)
{
    ptlf_chunk ch;
    uint8_t modl[16], head[8];
    memset(m, 0, sizeof *m);
    if (ptlf_find_chunk(d, PTLF_GLOBAL, PTLF_FOURCC('M', 'O', 'D', 'L'), &ch) !=
            PTLF_OK ||
        ch.raw_length != 16 || ptlf_decode_chunk(d, &ch, modl, 16, 0) != PTLF_OK)
        return -1;
    m->basis = modl[0];
    m->k = modl[1];
    m->horizon = modl[2];
    m->visibility = modl[3];
    if (m->visibility &&
        ptlf_find_chunk(d, PTLF_GLOBAL, PTLF_FOURCC('V', 'D', 'I', 'R'), &ch) ==
            PTLF_OK &&
        ch.raw_length >= 8) {
        uint8_t *b = malloc((size_t)ch.raw_length);
        if (b && ptlf_decode_chunk(d, &ch, b, (size_t)ch.raw_length, 0) == PTLF_OK) {
            memcpy(head, b, 8);
            m->dirs = head[0] | head[1] << 8 | (unsigned)head[2] << 16 |
                      (unsigned)head[3] << 24;
            m->tris = head[4] | head[5] << 8 | (unsigned)head[6] << 16 |
                      (unsigned)head[7] << 24;
        }
        free(b);
    }
    return 0;
}

static int print_info(container *c, int json)
{
    ptlf_decoder *d = &c->dec;
    ptlf_info in;
    uint32_t i;
    uint64_t raw_total = 0, stored_total = 0;
    ptlf_get_info(d, &in);
    for (i = 0; i < in.chunk_count; i++) {
        ptlf_chunk ch;
        if (ptlf_get_chunk(d, i, &ch) != PTLF_OK)
            return 1;
        raw_total += ch.raw_length;
        stored_total += ch.stored_length;
    }
    if (!json) {
        printf("file:          %s\n", c->path);
        printf("version:       %u.%u\n", in.version_major, in.version_minor);
        printf("profile:       %s\n", profile_name(in.profile));
        printf("flags:        %s%s%s\n",
               in.flags & PTLF_FLAG_HAS_BACK ? " HAS_BACK" : "",
               in.flags & PTLF_FLAG_HAS_DEPTH ? " HAS_DEPTH" : "",
               in.flags ? "" : " none");
        printf("file size:     %llu bytes (%llu raw, ratio %.2f)\n",
               (unsigned long long)in.file_size,
               (unsigned long long)raw_total,
               stored_total ? (double)raw_total / (double)stored_total : 0.0);
        printf("cameras:       %u\n", in.camera_count);
        printf("lights:        %u (tau %.4f)\n", in.light_count,
               in.tau_q14 / 16384.0);
        printf("triangles:     %u\n", in.triangle_count);
        printf("metadata:      %u entries\n", in.meta_count);
        if (in.profile == PTLF_PROFILE_LIGHT_FIELD_MODEL) {
            model_desc md;
            if (read_model(d, &md) == 0) {
                printf("model:         %s, %u coefficients\n",
                       md.basis == 1 ? "quad9" : "unknown", md.k);
                printf("horizon:       %s\n", md.horizon ? "oct8" : "none");
                if (md.visibility)
                    printf("visibility:    bits, %u directions (%u "
                           "triangles)\n", md.dirs, md.tris);
                else
                    printf("visibility:    none\n");
            }
        } else if (in.profile == PTLF_PROFILE_IMAGE_MODEL) {
            ptlf_model_info mi;
            uint64_t sl;
            uint32_t sf;
            if (ptlf_get_model(d, &mi) == PTLF_OK) {
                printf("model:         %s, %u terms, layout %s, %u planes\n",
                       basis_name(mi.basis), mi.coef_count,
                       layout_name(mi.layout), mi.plane_count);
                printf("min_lz:        %u (q14, %.4f)\n", mi.min_lz_q14,
                       mi.min_lz_q14 / 16384.0);
                if (mi.basis == PTLF_BASIS_RBF)
                    printf("btab:          %u samples, K %u (sigma %.4f)\n",
                           mi.sample_count, mi.rbf_k_q16,
                           mi.rbf_k_q16 ? 256.0 / sqrt((double)mi.rbf_k_q16)
                                        : 0.0);
                else if (mi.basis == PTLF_BASIS_BILINEAR)
                    printf("btab:          %ux%u grid\n", mi.grid, mi.grid);
            }
            sf = srcf_format(d, &sl);
            if (sf)
                printf("source file:   %s (srcf, %llu bytes)\n", srcf_name(sf),
                       (unsigned long long)sl);
        } else if (in.profile == PTLF_PROFILE_LIGHT_FIELD) {
            printf("model:         paper (front%s PTMs)\n",
                   in.flags & PTLF_FLAG_HAS_BACK ? " and back" : "");
        }
    } else {
        printf("{\n  \"file\": ");
        json_string((const uint8_t *)c->path, strlen(c->path));
        printf(",\n  \"version\": [%u, %u],\n  \"profile\": \"%s\",\n"
               "  \"flags\": %u,\n  \"has_back\": %s,\n  \"has_depth\": %s,\n"
               "  \"file_size\": %llu,\n  \"raw_size\": %llu,\n"
               "  \"camera_count\": %u,\n  \"chunk_count\": %u,\n"
               "  \"tau_q14\": %u,\n  \"light_count\": %u,\n"
               "  \"triangle_count\": %u,\n",
               in.version_major, in.version_minor, profile_name(in.profile),
               in.flags, in.flags & PTLF_FLAG_HAS_BACK ? "true" : "false",
               in.flags & PTLF_FLAG_HAS_DEPTH ? "true" : "false",
               (unsigned long long)in.file_size, (unsigned long long)raw_total,
               in.camera_count, in.chunk_count, in.tau_q14, in.light_count,
               in.triangle_count);
        if (in.profile == PTLF_PROFILE_LIGHT_FIELD_MODEL) {
            model_desc md;
            if (read_model(d, &md) == 0)
                printf("  \"model\": \"%s\",\n  \"coef_count\": %u,\n"
                       "  \"horizon\": \"%s\",\n  \"visibility\": \"%s\",\n"
                       "  \"direction_count\": %u,\n",
                       md.basis == 1 ? "quad9" : "unknown", md.k,
                       md.horizon ? "oct8" : "none",
                       md.visibility ? "bits" : "none", md.dirs);
        } else if (in.profile == PTLF_PROFILE_IMAGE_MODEL) {
            ptlf_model_info mi;
            uint64_t sl;
            uint32_t sf = srcf_format(d, &sl);
            if (ptlf_get_model(d, &mi) == PTLF_OK)
                printf("  \"model\": \"%s\",\n  \"coef_count\": %u,\n"
                       "  \"layout\": \"%s\",\n  \"plane_count\": %u,\n"
                       "  \"min_lz_q14\": %u,\n  \"sample_count\": %u,\n"
                       "  \"grid\": %u,\n  \"rbf_k_q16\": %u,\n",
                       basis_name(mi.basis), mi.coef_count,
                       layout_name(mi.layout), mi.plane_count, mi.min_lz_q14,
                       mi.sample_count, mi.grid, mi.rbf_k_q16);
            if (sf)
                printf("  \"source_format\": \"%s\",\n", srcf_name(sf));
        } else if (in.profile == PTLF_PROFILE_LIGHT_FIELD) {
            printf("  \"model\": \"paper\",\n");
        }
    }

    /* metadata */
    if (json)
        printf("  \"metadata\": {");
    for (i = 0; i < in.meta_count; i++) {
        char key[256];
        uint8_t value[65536];
        uint32_t kl, vl;
        if (ptlf_get_meta(d, i, key, sizeof key, value, sizeof value, &kl,
                          &vl) != PTLF_OK)
            return 1;
        if (json) {
            printf("%s\n    ", i ? "," : "");
            json_string((const uint8_t *)key, kl);
            printf(": ");
            json_string(value, vl);
        } else {
            printf("  %s = %.*s\n", key, (int)(vl > 200 ? 200 : vl), value);
        }
    }
    if (json)
        printf("%s},\n  \"cameras\": [", in.meta_count ? "\n  " : "");
    else
        printf("cameras:\n");
    for (i = 0; i < in.camera_count; i++) {
        ptlf_camera cam;
        if (ptlf_get_camera(d, i, &cam) != PTLF_OK)
            return 1;
        if (json) {
            printf("%s\n    {\"width\": %u, \"height\": %u, \"projection\": "
                   "\"%s\", \"extent_q16\": %u, \"position\": [%.6f, %.6f, "
                   "%.6f], \"depth_near\": %.6f, \"depth_far\": %.6f}",
                   i ? "," : "", cam.width, cam.height,
                   cam.projection ? "PARABOLIC" : "PLANAR", cam.extent_q16,
                   cam.position_q16[0] / 65536.0, cam.position_q16[1] / 65536.0,
                   cam.position_q16[2] / 65536.0, cam.depth_near_q16 / 65536.0,
                   cam.depth_far_q16 / 65536.0);
        } else if (i < 16 || i + 1 == in.camera_count) {
            printf("  %4u: %ux%u %s position (%.4f, %.4f, %.4f)\n", i,
                   cam.width, cam.height,
                   cam.projection ? "parabolic" : "planar",
                   cam.position_q16[0] / 65536.0, cam.position_q16[1] / 65536.0,
                   cam.position_q16[2] / 65536.0);
        } else if (i == 16) {
            printf("  ... (%u more)\n", in.camera_count - 17);
        }
    }
    if (json)
        printf("\n  ],\n  \"chunks\": [");
    else
        printf("chunks:\n  %5s %-4s %6s %-5s %-9s %12s %12s %12s %10s\n", "#",
               "type", "camera", "codec", "filter", "offset", "stored", "raw",
               "crc32c");
    for (i = 0; i < in.chunk_count; i++) {
        ptlf_chunk ch;
        char t[5];
        ptlf_get_chunk(d, i, &ch);
        fourcc(ch.type, t);
        if (json) {
            printf("%s\n    {\"type\": \"%s\", \"camera\": %lld, \"codec\": "
                   "\"%s\", \"filter\": \"%s\", \"offset\": %llu, "
                   "\"stored_length\": %llu, \"raw_length\": %llu, "
                   "\"crc\": \"0x%08x\"}",
                   i ? "," : "", t,
                   ch.camera == PTLF_GLOBAL ? -1LL : (long long)ch.camera,
                   ch.codec ? "zstd" : "raw",
                   ch.filter ? "row_delta" : "none",
                   (unsigned long long)ch.offset,
                   (unsigned long long)ch.stored_length,
                   (unsigned long long)ch.raw_length, ch.crc);
        } else if (i < 40 || i + 1 == in.chunk_count) {
            char cam[12];
            if (ch.camera == PTLF_GLOBAL)
                snprintf(cam, sizeof cam, "-");
            else
                snprintf(cam, sizeof cam, "%u", ch.camera);
            printf("  %5u %-4s %6s %-5s %-9s %12llu %12llu %12llu 0x%08x\n", i,
                   t, cam, ch.codec ? "zstd" : "raw",
                   ch.filter ? "row_delta" : "none",
                   (unsigned long long)ch.offset,
                   (unsigned long long)ch.stored_length,
                   (unsigned long long)ch.raw_length, ch.crc);
        } else if (i == 40) {
            printf("  ... (%u more)\n", in.chunk_count - 41);
        }
    }
    if (json)
        printf("\n  ]\n}\n");
    return 0;
}

enum { O_JSON, O_HELP };
static const cli_opt info_opts[] = {{"--json", NULL, O_JSON, 0},
                                    {"--help", "-h", O_HELP, 0},
                                    {NULL, NULL, 0, 0}};

int cmd_info(int argc, char **argv)
{
    const char *path = NULL;
    int json = 0, i, rc;
    container c;
    for (i = 0; i < argc; i++) {
        const cli_opt *o = cli_find(info_opts, argv[i]);
        int id = o ? o->id : -1;
        if (id == O_JSON)
            json = 1;
        else if (id == O_HELP) {
            printf("usage: ptlf info FILE [--json]\n"
                   "Print the header, cameras, metadata and chunk index.\n");
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "ptlf info: unknown option '%s'\n", argv[i]);
            return 2;
        } else if (path) {
            fprintf(stderr, "ptlf info: one file at a time\n");
            return 2;
        } else
            path = argv[i];
    }
    if (!path) {
        fprintf(stderr, "usage: ptlf info FILE [--json]\n");
        return 2;
    }
    if (container_open(&c, path) != 0) {
        container_close(&c);
        return 1;
    }
    rc = print_info(&c, json);
    container_close(&c);
    return rc;
}
