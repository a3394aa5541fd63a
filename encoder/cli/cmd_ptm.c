/*
 * cmd_ptm.c - `ptlf import in.ptm -o out.ptlf` and
 * `ptlf export in.ptlf [--camera N] -o view.ptm`: classic HP PTMs in and
 * out of containers.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_args.h"
#include "commands.h"
#include "file_name.h"
#include "ptm_convert.h"

enum { IM_HELP, IM_OUTPUT, IM_ZSTD };
static const cli_opt import_opts[] = {{"--help", "-h", IM_HELP, 0},
                                      {"-o", NULL, IM_OUTPUT, 1},
                                      {"--zstd", NULL, IM_ZSTD, 1},
                                      {NULL, NULL, 0, 0}};

int cmd_import(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    ptlfw_options opt = {19, PTLFW_FILTER_AUTO, 0};
    char err[1024], note[256];
    hp_ptm hp;
    ptm2d p;
    int i;
    for (i = 0; i < argc; i++) {
        /* a value option without its value counts as unknown */
        const cli_opt *o = cli_find_value(import_opts, argc, argv, i);
        int id = o ? o->id : -1;
        if (id == IM_OUTPUT)
            out = argv[++i];
        else if (id == IM_ZSTD) {
            char *end;
            opt.zstd_level = (int)strtol(argv[++i], &end, 10);
            if (*end || opt.zstd_level < 0 || opt.zstd_level > 22) {
                fprintf(stderr, "ptlf import: --zstd takes 0 (raw) to 22\n");
                return 2;
            }
        } else if (id == IM_HELP) {
            printf("usage: ptlf import IN.ptm -o OUT.ptlf [--zstd LEVEL]\n"
                   "Convert an HP PTM (PTM_1.2/1.1 LRGB or RGB, JPEG_LRGB, "
                   "JPEG_RGB) into a PTM_2D container.\n");
            return 0;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "ptlf import: unknown option '%s'\n", argv[i]);
            return 2;
        } else if (!in)
            in = argv[i];
        else {
            fprintf(stderr, "ptlf import: one input file\n");
            return 2;
        }
    }
    if (!in || !out) {
        fprintf(stderr, "usage: ptlf import IN.ptm -o OUT.ptlf\n");
        return 2;
    }
    if (hp_ptm_read(in, &hp, err, sizeof err) != 0) {
        fprintf(stderr, "ptlf import: %s\n", err);
        return 1;
    }
    if (ptm2d_from_hp(&hp, &p, note, sizeof note, err, sizeof err) != 0) {
        fprintf(stderr, "ptlf import: %s: %s\n", in, err);
        hp_ptm_free(&hp);
        return 1;
    }
    if (note[0])
        fprintf(stderr, "ptlf import: %s: %s\n", in, note);
    {
        ptlfw_meta meta[3];
        char fmt[64];
        snprintf(fmt, sizeof fmt, "%s %s", hp.version, hp.format);
        meta[0].key = "producer";
        meta[0].value = (const uint8_t *)"ptlf import";
        meta[0].value_len = strlen("ptlf import");
        meta[1].key = "source";
        meta[1].value = (const uint8_t *)file_name_of(in);
        meta[1].value_len = strlen(file_name_of(in));
        meta[2].key = "x-hp-format";
        meta[2].value = (const uint8_t *)fmt;
        meta[2].value_len = strlen(fmt);
        if (ptm2d_write_ptlf(out, &p, meta, 3, &opt, err, sizeof err) != 0) {
            fprintf(stderr, "ptlf import: %s\n", err);
            ptm2d_free(&p);
            hp_ptm_free(&hp);
            return 1;
        }
    }
    fprintf(stderr, "ptlf import: %s -> %s (%ux%u %s)\n", in, out, hp.width,
            hp.height, hp.format);
    ptm2d_free(&p);
    hp_ptm_free(&hp);
    return 0;
}

enum { EX_HELP, EX_OUTPUT, EX_CAMERA };
static const cli_opt export_opts[] = {{"--help", "-h", EX_HELP, 0},
                                      {"-o", NULL, EX_OUTPUT, 1},
                                      {"--camera", NULL, EX_CAMERA, 1},
                                      {NULL, NULL, 0, 0}};

int cmd_export(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    unsigned long camera = 0;
    char err[1024];
    ptm2d p;
    hp_ptm hp;
    int i;
    for (i = 0; i < argc; i++) {
        const cli_opt *o = cli_find_value(export_opts, argc, argv, i);
        int id = o ? o->id : -1;
        if (id == EX_OUTPUT)
            out = argv[++i];
        else if (id == EX_CAMERA) {
            char *end;
            camera = strtoul(argv[++i], &end, 10);
            if (*end || camera > PTLF_MAX_CAMERAS) {
                fprintf(stderr, "ptlf export: --camera takes a camera "
                                "number\n");
                return 2;
            }
        } else if (id == EX_HELP) {
            printf("usage: ptlf export IN.ptlf [--camera N] -o OUT.ptm\n"
                   "Write one camera's front-hemisphere PTM as HP PTM_1.2 "
                   "LRGB (rows bottom to top, as RTIViewer reads them).\n");
            return 0;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "ptlf export: unknown option '%s'\n", argv[i]);
            return 2;
        } else if (!in)
            in = argv[i];
        else {
            fprintf(stderr, "ptlf export: one input file\n");
            return 2;
        }
    }
    if (!in || !out) {
        fprintf(stderr, "usage: ptlf export IN.ptlf [--camera N] -o OUT.ptm\n");
        return 2;
    }
    if (ptm2d_read_ptlf(in, (uint32_t)camera, &p, err, sizeof err) != 0) {
        fprintf(stderr, "ptlf export: %s\n", err);
        return 1;
    }
    if (ptm2d_to_hp(&p, &hp, err, sizeof err) != 0 ||
        hp_ptm_write_lrgb(out, &hp, err, sizeof err) != 0) {
        fprintf(stderr, "ptlf export: %s\n", err);
        ptm2d_free(&p);
        hp_ptm_free(&hp);
        return 1;
    }
    ptm2d_free(&p);
    hp_ptm_free(&hp);
    return 0;
}
