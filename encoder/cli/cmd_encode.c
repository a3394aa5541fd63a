/*
 * cmd_encode.c - `ptlf encode`: acquire a PTM-textured mesh as a spherical
 * PTM light field (acquire.h) and write it.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "acquire.h"
#include "diag.h"
#include "cli_args.h"
#include "commands.h"
#include "file_name.h"
#include "scene_args.h"
#include "render_mesh.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: ptlf encode [MESH] [--ptm TEX] [options] -o OBJECT.ptlf\n"
            "\n"
            "Render MESH (.drc, .obj, .ply; default or `builtin`: the built-in\n"
            "torus) textured with a 2D PTM from cameras on an icosphere around\n"
            "it (paper §5.1) under lights all around (§5.3), fit front and\n"
            "back PTMs per pixel and write the light field.\n"
            "\n"
            "  -o, --output FILE   destination (written atomically)\n"
            "  --ptm TEX           .ptm or PTM_2D .ptlf (default: built-in brick relief)\n"
            "  --cameras N         12, 42, 162 or 642 (default 42)\n"
            "  --lights N          12, 42 or 162 lights per camera (default 42)\n"
            "  --lights-file F     camera-frame light directions, one 'x y z' per line\n"
            "  --size N            image width and height, 8..4096 (default 512)\n"
            "  --uv MODE           generate UVs: spherical, cylindrical, box\n"
            "  --force-uv          generate UVs even if the mesh has some\n"
            "  --flip-v            v = 1 - v (glTF-origin UVs, e.g. car.drc)\n"
            "  --ptm-scale S       texture repeats per UV unit (default 1)\n"
            "  --no-shadows        no macro self-shadowing\n"
            "  --shadow-size N     shadow map size (default: the image size)\n"
            "  --no-specular       no view-dependent specular correction\n"
            "  --exponent N        its exponent (default 32)\n"
            "  --texture-size N    size of the built-in texture (default 256)\n"
            "  --base-color IMG    PNG/JPEG base colour (sRGB) for a mesh without\n"
            "                      materials (.drc, .ply), or instead of the asset's\n"
            "  --normal-map IMG    tangent-space normal map (with or without --base-color)\n"
            "  --metallic M        metalness of that material, 0..1 (default 0)\n"
            "  --roughness R       roughness of that material, 0..1 (default 1)\n"
            "  --material-size N   largest converted material texture (default 1024)\n"
            "  --model M           paper (profile 1, default) or quad9: spec 1.1\n"
            "                      §15's 9-term model fitted on the lit samples\n"
            "                      (profile 3)\n"
            "  --horizon H         quad9: oct8 (default; output cut below the\n"
            "                      pixel's normal) or none\n"
            "  --visibility V      quad9: bits (default; cast shadows as one bit\n"
            "                      per direction) or none\n"
            "  --vis-dirs N        quad9: 42, 162 (default), 642 or 2562 directions\n"
            "  --vis-below B       quad9: bits below the horizon: lit (default),\n"
            "                      shadow or test (the shadow test's own)\n"
            "  --zstd LEVEL        0 (raw planes) .. 22 (default 6)\n"
            "  --part K/N          only part K (0..N-1) of N: cameras\n"
            "                      K*C/N .. (K+1)*C/N-1 of the C, into a part file\n"
            "                      for `ptlf merge` (spec §6.6)\n"
            "  --cameras-range A:B only cameras A..B-1, into a part file\n"
            "  --force             with a part: encode it even when the\n"
            "                      destination already is this part and verifies\n"
            "                      (otherwise it is kept: reruns resume)\n"
            "  --two-pass          obsolete, ignored: every encode renders each\n"
            "                      camera once and keeps no temporary copy\n"
            "  --threads N         1..64 (default: the online CPUs, at most 8)\n"
            "  -q, --quiet         no progress on stderr\n");
}

static int parse_num(const char *opt, const char *s, double lo, double hi,
                     double *out)
{
    return cli_parse_num("encode", opt, s, lo, hi, out);
}

typedef struct progress_state {
    int tty;
    double t0;
} progress_state;

/* A bar with an ETA on a terminal; otherwise one line at the start. */
static void progress(void *user, int pass, uint32_t cam, uint32_t n)
{
    progress_state *p = user;
    double el = now() - p->t0, eta = cam ? el / cam * (n - cam) : 0;
    char bar[41];
    uint32_t fill = (uint32_t)(40.0 * cam / n + 0.5), k;
    (void)pass;
    if (!p->tty)
        return;
    for (k = 0; k < 40; k++)
        bar[k] = k < fill ? '#' : '.';
    bar[40] = 0;
    fprintf(stderr, "\rptlf encode: [%s] camera %u/%u  %.0fs, ETA %.0fs ",
            bar, cam, n, el, eta);
    if (cam == n)
        fputc('\n', stderr);
    fflush(stderr);
}

/* "K/N" or "A:B" into the range of cameras of C; 0, or -1 (usage). */
static int parse_part(const char *opt, const char *val, int range,
                      uint32_t v[2])
{
    char *e;
    unsigned long a, b;
    errno = 0;
    a = strtoul(val, &e, 10);
    if (e == val || *e != (range ? ':' : '/') || val[0] == '-')
        goto bad;
    b = strtoul(e + 1, &e, 10);
    if (*e || errno || a > 16384 || b > 16384 || (range ? a >= b : a >= b))
        goto bad;
    v[0] = (uint32_t)a;
    v[1] = (uint32_t)b;
    return 0;
bad:
    fprintf(stderr, "ptlf encode: %s '%s': expected %s\n", opt, val,
            range ? "A:B with A < B (cameras A..B-1)"
                  : "K/N with 0 <= K < N (part K of N, from 0)");
    return -1;
}

enum { O_HELP, O_QUIET, O_TWO_PASS, O_FORCE, O_OUTPUT, O_CAMERAS, O_LIGHTS,
       O_LIGHTS_FILE, O_SIZE, O_ZSTD, O_THREADS, O_PART, O_RANGE, O_MODEL };
/* and the scene options (scene_args.h) */
static const cli_opt encode_opts[] = {
    {"--help", "-h", O_HELP, 0},           {"--quiet", "-q", O_QUIET, 0},
    {"--two-pass", NULL, O_TWO_PASS, 0},   {"--output", "-o", O_OUTPUT, 1},
    {"--cameras", NULL, O_CAMERAS, 1},     {"--lights", NULL, O_LIGHTS, 1},
    {"--lights-file", NULL, O_LIGHTS_FILE, 1}, {"--size", NULL, O_SIZE, 1},
    {"--zstd", NULL, O_ZSTD, 1},           {"--threads", NULL, O_THREADS, 1},
    {"--part", NULL, O_PART, 1},           {"--cameras-range", NULL, O_RANGE, 1},
    {"--force", NULL, O_FORCE, 0},         {"--model", NULL, O_MODEL, 1},
    {"--horizon", NULL, O_MODEL, 1},       {"--visibility", NULL, O_MODEL, 1},
    {"--vis-dirs", NULL, O_MODEL, 1},      {"--vis-below", NULL, O_MODEL, 1},
    {NULL, NULL, 0, 0}};

int cmd_encode(int argc, char **argv)
{
    acquire_config cfg;
    acquire_stats st;
    scene_source src;
    material_convert_stats conv = {0, 0};
    double t_load;
    progress_state ps;
    mesh m;
    material mat;
    const char *out = NULL, *lights_file = NULL;
    double (*ldir)[3] = NULL, v;
    char err[2048], source[1400];
    int i, quiet = 0, rc, force = 0, part_mode = 0; /* 1 --part, 2 range */
    uint32_t pv[2] = {0, 0};
    long ncpu;
    acquire_config_default(&cfg);
    scene_source_default(&src);
    src.stats = &conv;
    cfg.cameras = 42;
    cfg.size = 512;
    cfg.zstd_level = 6; /* 5% smaller than 3 for about 1 s per 30 cameras */
    ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    cfg.threads = ncpu < 1 ? 1 : (ncpu > 8 ? 8 : (int)ncpu);
    memset(&ps, 0, sizeof ps);
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        const cli_opt *o = cli_find(encode_opts, a);
        if (o && o->id == O_HELP) {
            usage(stdout);
            return 0;
        }
        if (o && o->id == O_QUIET) {
            quiet = 1;
            continue;
        }
        if (o && o->id == O_TWO_PASS) /* obsolete: one pass, no spool */
            continue;
        if (o && o->id == O_FORCE) {
            force = 1;
            continue;
        }
        switch (scene_arg("encode", argc, argv, &i, o != NULL, 0, &src, &cfg.gl)) {
        case SCENE_ARG_TAKEN:
            continue;
        case SCENE_ARG_UNKNOWN:
            usage(stderr);
            return 2;
        case SCENE_ARG_BAD:
            return 2;
        case SCENE_ARG_OWN:
            break;
        }
        if (o->id == O_OUTPUT) {
            out = val;
        } else if (o->id == O_MODEL) {
            if (model_parse_option(&cfg.model, a, val, err, sizeof err) != 0) {
                fprintf(stderr, "ptlf encode: %s\n", err);
                return 2; /* a bad option value, as every other */
            }
        } else if (o->id == O_LIGHTS_FILE) {
            lights_file = val;
        } else if (o->id == O_PART || o->id == O_RANGE) {
            if (part_mode) {
                fprintf(stderr, "ptlf encode: give one of --part and "
                                "--cameras-range, once\n");
                return 2;
            }
            part_mode = o->id == O_PART ? 1 : 2;
            if (parse_part(a, val, part_mode == 2, pv))
                return 2;
        } else {
            if (parse_num(a, val, -1e9, 1e9, &v))
                return 2;
            if (o->id == O_CAMERAS) {
                if (v != 12 && v != 42 && v != 162 && v != 642) {
                    fprintf(stderr, "ptlf encode: --cameras %s: must be 12, "
                                    "42, 162 or 642 (icosphere levels 0..3)\n",
                            val);
                    return 2;
                }
                cfg.cameras = (uint32_t)v;
            } else if (o->id == O_LIGHTS) {
                if (v != 12 && v != 42 && v != 162) {
                    fprintf(stderr, "ptlf encode: --lights %s: must be 12, 42 "
                                    "or 162 (or use --lights-file)\n", val);
                    return 2;
                }
                cfg.lights = (uint32_t)v;
            } else if (o->id == O_SIZE) {
                if (parse_num(a, val, 8, 4096, &v) || v != floor(v))
                    return 2;
                cfg.size = (uint32_t)v;
            } else if (o->id == O_ZSTD) {
                if (parse_num(a, val, 0, 22, &v))
                    return 2;
                cfg.zstd_level = (int)v;
            } else {
                if (parse_num(a, val, 1, 64, &v))
                    return 2;
                cfg.threads = (int)v;
            }
        }
    }
    if (!out) {
        fprintf(stderr, "ptlf encode: no output file (-o FILE)\n");
        usage(stderr);
        return 2;
    }
    if (part_mode == 1) {
        if (pv[1] > cfg.cameras) {
            fprintf(stderr, "ptlf encode: --part %u/%u: more parts than the "
                            "%u cameras\n", pv[0], pv[1], cfg.cameras);
            return 2;
        }
        cfg.part_index = pv[0];
        cfg.part_count = pv[1];
        cfg.part_first = (uint32_t)((uint64_t)pv[0] * cfg.cameras / pv[1]);
        cfg.part_end = (uint32_t)((uint64_t)(pv[0] + 1) * cfg.cameras / pv[1]);
    } else if (part_mode == 2) {
        if (pv[1] > cfg.cameras) {
            fprintf(stderr, "ptlf encode: --cameras-range %u:%u: the rig has "
                            "cameras 0..%u\n", pv[0], pv[1], cfg.cameras - 1);
            return 2;
        }
        cfg.part_index = PART_NO_INDEX;
        cfg.part_count = 0;
        cfg.part_first = pv[0];
        cfg.part_end = pv[1];
    }
    cfg.resume = part_mode && !force;
    if (lights_file) {
        int n = rig_read_lights_file(lights_file, &ldir, err, sizeof err);
        if (n < 0) {
            fprintf(stderr, "ptlf encode: %s\n", err);
            return 1;
        }
        cfg.light_list = (const double(*)[3])ldir;
        cfg.light_list_count = (uint32_t)n;
    }
    t_load = now();
    if (scene_load(&src, &m, &mat, err, sizeof err) != 0) {
        fprintf(stderr, "ptlf encode: %s\n", err);
        free(ldir);
        return 1;
    }
    t_load = now() - t_load;
    snprintf(source, sizeof source, "mesh %s (%u vertices, %u triangles, UVs %s%s%s); texture %s",
             src.mesh_path ? file_name_of(src.mesh_path) : "builtin torus", m.vertex_count,
             m.triangle_count, m.uv_mode, m.units[0] ? ", units " : "", m.units,
             mat.source);
    cfg.object = src.mesh_path ? file_name_of(src.mesh_path) : "builtin-torus";
    cfg.source = source;
    if (!quiet) {
        ps.tty = isatty(2);
        ps.t0 = now();
        cfg.progress = progress;
        cfg.user = &ps;
        char what[96] = "";
        if (part_mode)
            snprintf(what, sizeof what, " (%s: cameras %u..%u)",
                     part_mode == 1 ? "part" : "range", cfg.part_first,
                     cfg.part_end - 1);
        fprintf(stderr, "ptlf encode: %u cameras%s x %u lights, %ux%u, %u "
                        "triangles, zstd %d, %d thread%s -> %s\n",
                cfg.cameras, what,
                cfg.light_list ? cfg.light_list_count : cfg.lights,
                cfg.size, cfg.size, m.triangle_count, cfg.zstd_level,
                cfg.threads, cfg.threads == 1 ? "" : "s", out);
    }
    rc = acquire_run(&m, &mat, &cfg, out, &st, err, sizeof err);
    mesh_free(&m);
    material_free(&mat);
    free(ldir);
    if (rc != 0) {
        if (ps.tty)
            fputc('\n', stderr);
        fprintf(stderr, "ptlf encode: %s\n", err);
        return 1;
    }
    if (st.note[0] && !quiet)
        fprintf(stderr, "ptlf encode: %s; encoded again\n", st.note);
    if (st.skipped) {
        if (!quiet)
            fprintf(stderr, "ptlf encode: %s: already this part (cameras "
                            "%u..%u) and verifies; kept (--force encodes it "
                            "again)\n", out, cfg.part_first, cfg.part_end - 1);
        return 0;
    }
    if (!quiet)
        fprintf(stderr,
                "ptlf encode: %s: %llu bytes (%.2f bytes per camera-pixel), "
                "%.1f s (render %.1f, fit %.1f, quantise %.2f, write %.1f); "
                "fit rms %.2f, after quantisation %.2f (luminance bytes)%s\n",
                out, (unsigned long long)st.file_size,
                (double)st.file_size / (double)st.pixels, st.seconds,
                st.t_render, st.t_fit, st.t_quant, st.t_writer + st.t_finish,
                st.rms_fit, st.rms_quant,
                st.clamped_planes ? "; some coefficient planes clamped" : "");
    if (!quiet && cfg.model.kind == MODEL_QUAD9)
        fprintf(stderr, "ptlf encode: model quad9 (horizon %s, visibility "
                        "%s%s%u%s): visibility passes %.2f s, %.3f s a camera\n",
                cfg.model.horizon ? "oct8" : "none",
                cfg.model.visibility ? "bits on " : "none",
                "", cfg.model.visibility ? cfg.model.vis_dirs : 0,
                cfg.model.visibility ? " directions" : "", st.t_visibility,
                st.cameras ? st.t_visibility / st.cameras : 0);
    if (!quiet && conv.texels)
        fprintf(stderr, "ptlf encode: materials: %llu texels converted in %.2f s "
                        "(%.2f Mtexels/s), %.1f%% of the encode (%.1f s with "
                        "loading)\n",
                (unsigned long long)conv.texels, conv.seconds,
                conv.seconds > 0 ? (double)conv.texels / conv.seconds / 1e6 : 0,
                100 * conv.seconds / (st.seconds + t_load), st.seconds + t_load);
    return 0;
}
