/*
 * cmd_synth.c - `ptlf synth`: acquire the built-in analytic scene as a
 * spherical PTM light field (scene_builtin.h) and write it.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_args.h"
#include "commands.h"
#include "scene_builtin.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: ptlf synth -o FILE [options]\n"
            "\n"
            "Render the built-in relief sphere from cameras on an icosphere\n"
            "(paper §5.1), fit front and back PTMs per pixel and write the\n"
            "light field.\n"
            "\n"
            "  -o, --output FILE   destination (written atomically)\n"
            "  --cameras N         12, 42, 162 or 642 (default 12)\n"
            "  --lights N          lights per camera: 12, 42 or 162 (default 42)\n"
            "  --size N            image width and height, 4..4096 (default 64)\n"
            "  --model M           paper (profile 1, default) or quad9 (spec 1.1\n"
            "                      §15, profile 3: the scene's exact normals and\n"
            "                      self-shadowing as horizon and visibility)\n"
            "  --horizon H         quad9: oct8 (default) or none\n"
            "  --visibility V      quad9: bits (default) or none\n"
            "  --vis-dirs N        quad9: 42, 162 (default), 642 or 2562 directions\n"
            "  --vis-below B       quad9: bits below the horizon: lit (default),\n"
            "                      shadow or test\n"
            "  --zstd LEVEL        0 (raw planes) .. 22 (default 3)\n"
            "  --threads N         1..64 (default: the online CPUs, at most 8)\n"
            "  -q, --quiet         no progress on stderr\n");
}

static int parse_int(const char *opt, const char *s, long lo, long hi,
                     long *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi) {
        fprintf(stderr, "ptlf synth: %s '%s': expected an integer %ld..%ld\n",
                opt, s, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

typedef struct progress_state {
    int tty;
    int last_pass;
} progress_state;

static void progress(void *user, int pass, uint32_t cam, uint32_t n)
{
    progress_state *p = user;
    if (p->tty) {
        fprintf(stderr, "\rptlf synth: pass %d/2 (%s) camera %u/%u ", pass,
                pass == 1 ? "coefficient ranges" : "fit, quantise, write", cam,
                n);
        if (pass == 2 && cam == n)
            fputc('\n', stderr);
    } else if (pass != p->last_pass) {
        fprintf(stderr, "ptlf synth: pass %d/2 (%s), %u cameras\n", pass,
                pass == 1 ? "coefficient ranges" : "fit, quantise, write", n);
    }
    p->last_pass = pass;
}

enum { O_HELP, O_QUIET, O_OUTPUT, O_CAMERAS, O_LIGHTS, O_SIZE, O_ZSTD, O_THREADS,
       O_MODEL };
static const cli_opt synth_opts[] = {
    {"--help", "-h", O_HELP, 0},       {"--quiet", "-q", O_QUIET, 0},
    {"--output", "-o", O_OUTPUT, 1},   {"--cameras", NULL, O_CAMERAS, 1},
    {"--lights", NULL, O_LIGHTS, 1},   {"--size", NULL, O_SIZE, 1},
    {"--zstd", NULL, O_ZSTD, 1},       {"--threads", NULL, O_THREADS, 1},
    {"--model", NULL, O_MODEL, 1},     {"--horizon", NULL, O_MODEL, 1},
    {"--visibility", NULL, O_MODEL, 1}, {"--vis-dirs", NULL, O_MODEL, 1},
    {"--vis-below", NULL, O_MODEL, 1}, {NULL, NULL, 0, 0}};

int cmd_synth(int argc, char **argv)
{
    synth_config cfg;
    synth_stats st;
    progress_state ps = {0, 0};
    const char *out = NULL;
    char err[1024];
    int i, quiet = 0;
    long v, ncpu;
    synth_config_default(&cfg);
    ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    cfg.threads = ncpu < 1 ? 1 : (ncpu > 8 ? 8 : (int)ncpu);
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        const cli_opt *o = cli_find(synth_opts, a);
        if (o && o->id == O_HELP) {
            usage(stdout);
            return 0;
        } else if (o && o->id == O_QUIET) {
            quiet = 1;
            continue;
        }
        if (!o) {
            fprintf(stderr, "ptlf synth: unknown option '%s'\n", a);
            usage(stderr);
            return 2;
        }
        if (cli_need_value("synth", a, i + 1 < argc ? argv[i + 1] : NULL))
            return 2;
        i++;
        if (o->id == O_OUTPUT) {
            out = argv[i];
        } else if (o->id == O_MODEL) {
            if (model_parse_option(&cfg.model, a, argv[i], err, sizeof err)) {
                fprintf(stderr, "ptlf synth: %s\n", err);
                return 2; /* a bad option value, as every other */
            }
        } else if (o->id == O_CAMERAS) {
            if (parse_int(a, argv[i], 1, INT_MAX, &v))
                return 2;
            if (v != 12 && v != 42 && v != 162 && v != 642) {
                fprintf(stderr, "ptlf synth: --cameras %ld: must be 12, 42, "
                                "162 or 642 (icosphere levels 0..3)\n", v);
                return 2;
            }
            cfg.cameras = (uint32_t)v;
        } else if (o->id == O_LIGHTS) {
            if (parse_int(a, argv[i], 1, INT_MAX, &v))
                return 2;
            if (v != 12 && v != 42 && v != 162) {
                fprintf(stderr, "ptlf synth: --lights %ld: must be 12, 42 or "
                                "162\n", v);
                return 2;
            }
            cfg.lights = (uint32_t)v;
        } else if (o->id == O_SIZE) {
            if (parse_int(a, argv[i], 4, 4096, &v))
                return 2;
            cfg.size = (uint32_t)v;
        } else if (o->id == O_ZSTD) {
            if (parse_int(a, argv[i], 0, 22, &v))
                return 2;
            cfg.zstd_level = (int)v;
        } else {
            if (parse_int(a, argv[i], 1, 64, &v))
                return 2;
            cfg.threads = (int)v;
        }
    }
    if (!out) {
        fprintf(stderr, "ptlf synth: no output file (-o FILE)\n");
        usage(stderr);
        return 2;
    }
    if (!quiet) {
        ps.tty = isatty(2);
        cfg.progress = progress;
        cfg.user = &ps;
        fprintf(stderr,
                "ptlf synth: %u cameras x %u lights, %ux%u, zstd %d, %d "
                "thread%s -> %s\n",
                cfg.cameras, cfg.lights, cfg.size, cfg.size, cfg.zstd_level,
                cfg.threads, cfg.threads == 1 ? "" : "s", out);
    }
    if (synth_run(&cfg, out, &st, err, sizeof err) != 0) {
        if (ps.tty && ps.last_pass)
            fputc('\n', stderr);
        fprintf(stderr, "ptlf synth: %s\n", err);
        return 1;
    }
    if (st.clamped_planes)
        fprintf(stderr,
                "ptlf synth: warning: %u coefficient plane%s clamped to fit "
                "rule C5 (largest |coefficient| %.3g)\n",
                st.clamped_planes, st.clamped_planes == 1 ? "" : "s",
                st.max_coef);
    printf("%s: %u cameras x %u lights, %ux%u; %llu bytes, %.3f bytes per "
           "camera-pixel; fit RMS %.2f luminance bytes (%.2f before "
           "quantisation); %.2f s\n",
           out, st.cameras, st.lights, st.size, st.size,
           (unsigned long long)st.file_size,
           (double)st.file_size / (double)st.pixels, st.rms_quant, st.rms_fit,
           st.seconds);
    return 0;
}
