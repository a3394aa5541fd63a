/*
 * cmd_ptm.c - `ptlf import IN -o out.ptlf` and `ptlf export in.ptlf -o
 * OUT`: the classic formats in and out of containers. An HP .ptm becomes
 * a PTM_2D container (and a camera of any light field an HP .ptm); a CHI
 * .rti or a relight folder becomes a profile 4 IMAGE_MODEL container,
 * which exports back to a .rti (byte for byte when it came from one) or a
 * relight folder.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "atomic_file.h"
#include "cli_args.h"
#include "commands.h"
#include "file_name.h"
#include "open_container.h"
#include "ptm_convert.h"
#include "relight_dir.h"
#include "rti_file.h"
#include "rti_ptlf.h"

enum { IM_HELP, IM_OUTPUT, IM_ZSTD, IM_MINEL };
static const cli_opt import_opts[] = {{"--help", "-h", IM_HELP, 0},
                                      {"-o", NULL, IM_OUTPUT, 1},
                                      {"--zstd", NULL, IM_ZSTD, 1},
                                      {"--hsh-min-elevation", NULL, IM_MINEL, 1},
                                      {NULL, NULL, 0, 0}};

/* A .rti file: its first bytes are "#HSH" (or it is named .rti / .hsh). */
static int is_rti(const char *path)
{
    char b[4] = {0};
    size_t n, len = strlen(path);
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    n = fread(b, 1, 4, f);
    fclose(f);
    if (n == 4 && !memcmp(b, "#HSH", 4))
        return 1;
    return len > 4 && (!strcmp(path + len - 4, ".rti") ||
                       !strcmp(path + len - 4, ".hsh"));
}

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* .rti or relight folder -> profile 4. */
static int import_rti(const char *in, const char *out,
                      const ptlfw_options *opt, double min_el)
{
    rti_image im;
    char err[1024];
    int dir = is_dir(in);
    memset(&im, 0, sizeof im);
    err[0] = 0;
    if ((dir ? relight_dir_read(in, &im, err, sizeof err)
             : rti_file_read(in, &im, err, sizeof err)) != 0) {
        fprintf(stderr, "ptlf import: %s\n", err);
        return 1;
    }
    if (rti_image_write_ptlf(&im, out, opt, min_el, file_name_of(in), err,
                             sizeof err) != 0) {
        fprintf(stderr, "ptlf import: %s: %s\n", in, err);
        rti_image_free(&im);
        return 1;
    }
    fprintf(stderr, "ptlf import: %s -> %s (%ux%u %s %s, %u terms)\n", in,
            out, im.width, im.height, rti_basis_name(im.basis),
            rti_colour_name(im.colour), im.nterms);
    rti_image_free(&im);
    return 0;
}

int cmd_import(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    /* zstd 6, as `ptlf encode`: 19 is 6% (vase.rti) to 17% (relight's
     * hsh set) smaller but 20-30 times slower, 14-46 s for one 512x512
     * image on this machine: minutes for a real capture */
    ptlfw_options opt = {6, PTLFW_FILTER_AUTO, 0};
    double min_el = -1;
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
        } else if (id == IM_MINEL) {
            char *end;
            min_el = strtod(argv[++i], &end);
            if (*end || !(min_el >= 0 && min_el <= 1.5707963267948966)) {
                fprintf(stderr, "ptlf import: --hsh-min-elevation takes "
                                "radians, 0 to pi/2\n");
                return 2;
            }
        } else if (id == IM_HELP) {
            printf("usage: ptlf import IN -o OUT.ptlf [--zstd LEVEL] "
                   "[--hsh-min-elevation RAD]\n"
                   "--zstd: 0 (raw planes) .. 22, default 6 (19: a few "
                   "percent smaller, 20-30 times slower).\n"
                   "IN is an HP PTM (PTM_1.2/1.1 LRGB or RGB, JPEG_LRGB, "
                   "JPEG_RGB: a PTM_2D container), a CHI .rti (#HSH1.2) or a "
                   "relight folder (info.json + plane_k.jpg: ptm, hsh, sh, "
                   "rbf, bilinear; rgb, lrgb, mrgb): a profile 4 "
                   "IMAGE_MODEL container. HSH lights are held above the "
                   "viewer's lowest elevation: RTIViewer's 0.04 rad for "
                   ".rti, openlime's 0.15 for relight folders.\n");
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
        fprintf(stderr, "usage: ptlf import IN.ptm|IN.rti|FOLDER -o OUT.ptlf\n");
        return 2;
    }
    if (is_dir(in) || is_rti(in))
        return import_rti(in, out, &opt, min_el);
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

enum { EX_HELP, EX_OUTPUT, EX_CAMERA, EX_QUALITY };
static const cli_opt export_opts[] = {{"--help", "-h", EX_HELP, 0},
                                      {"-o", NULL, EX_OUTPUT, 1},
                                      {"--camera", NULL, EX_CAMERA, 1},
                                      {"--quality", NULL, EX_QUALITY, 1},
                                      {NULL, NULL, 0, 0}};

/* A profile 4 file -> .rti (OUT named .rti/.hsh) or a relight folder. */
static int export_image(const char *in, const char *out, int quality)
{
    container c;
    char err[1024];
    size_t len = strlen(out);
    int rc = 1;
    err[0] = 0;
    if (container_open(&c, in) != 0)
        return 1;
    if (len > 4 && (!strcmp(out + len - 4, ".rti") ||
                    !strcmp(out + len - 4, ".hsh"))) {
        uint8_t *data = NULL;
        size_t n = 0;
        if (rti_file_bytes_from_ptlf(&c.dec, &data, &n, err, sizeof err) == 0 &&
            atomic_file_write_all(out, data, n, err, sizeof err) == 0)
            rc = 0;
        free(data);
    } else {
        rti_image im;
        if (rti_image_from_ptlf(&c.dec, RTI_QUANT_RELIGHT, &im, err,
                                sizeof err) == 0) {
            int q = quality ? quality : im.relight.quality ? im.relight.quality : 95;
            if (relight_dir_write(out, &im, q, err, sizeof err) == 0)
                rc = 0;
            rti_image_free(&im);
        }
    }
    if (rc)
        fprintf(stderr, "ptlf export: %s: %s\n", in, err);
    container_close(&c);
    return rc;
}

/* The profile of a container, 0 when it cannot be opened. */
static uint32_t profile_of(const char *path)
{
    container c;
    ptlf_info info;
    uint32_t p = 0;
    if (container_open(&c, path) != 0)
        return 0;
    if (ptlf_get_info(&c.dec, &info) == PTLF_OK)
        p = info.profile;
    container_close(&c);
    return p;
}

int cmd_export(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    unsigned long camera = 0;
    long quality = 0;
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
        } else if (id == EX_QUALITY) {
            char *end;
            quality = strtol(argv[++i], &end, 10);
            if (*end || quality < 1 || quality > 100) {
                fprintf(stderr, "ptlf export: --quality takes 1 to 100\n");
                return 2;
            }
        } else if (id == EX_HELP) {
            printf("usage: ptlf export IN.ptlf [--camera N] -o OUT.ptm\n"
                   "       ptlf export IN.ptlf -o OUT.rti | -o FOLDER "
                   "[--quality Q]\n"
                   "Write one camera's front-hemisphere PTM as HP PTM_1.2 "
                   "LRGB (rows bottom to top, as RTIViewer reads them); a "
                   "profile 4 image (an imported .rti or relight folder) "
                   "as a .rti (HSH RGB; byte for byte the imported one) or "
                   "a relight folder for openlime (JPEG quality Q, the "
                   "source's or 95).\n");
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
    if (profile_of(in) == 4)
        return export_image(in, out, (int)quality);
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
