/*
 * cmd_rti.c - `ptlf rti IN [-o OUT] [--quality Q]`: a single-image RTI
 * source (a CHI .rti file or a relight folder) described, or converted:
 * OUT ending in .rti is written as a .rti, anything else as a relight
 * folder (encoder/rti; docs/rti-formats.md).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli_args.h"
#include "commands.h"
#include "relight_dir.h"
#include "rti_file.h"

enum { RT_HELP, RT_OUTPUT, RT_QUALITY };
static const cli_opt rti_opts[] = {{"--help", "-h", RT_HELP, 0},
                                   {"-o", NULL, RT_OUTPUT, 1},
                                   {"--quality", NULL, RT_QUALITY, 1},
                                   {NULL, NULL, 0, 0}};

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n >= m && !strcmp(s + n - m, tail);
}

int cmd_rti(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    int quality = 0, i, rc;
    char err[1024];
    rti_image im;
    struct stat st;
    for (i = 0; i < argc; i++) {
        const cli_opt *o = cli_find_value(rti_opts, argc, argv, i);
        int id = o ? o->id : -1;
        if (id == RT_OUTPUT)
            out = argv[++i];
        else if (id == RT_QUALITY) {
            char *end;
            quality = (int)strtol(argv[++i], &end, 10);
            if (*end || quality < 1 || quality > 100) {
                fprintf(stderr, "ptlf rti: --quality takes 1 to 100\n");
                return 2;
            }
        } else if (id == RT_HELP) {
            printf("usage: ptlf rti IN [-o OUT] [--quality Q]\n"
                   "Describe a CHI .rti file (HSH) or a relight folder "
                   "(info.json + plane_k.jpg);\nwith -o convert it: OUT "
                   "ending in .rti is a .rti, else a relight folder\n"
                   "(JPEG quality Q, default the source's or 95).\n");
            return 0;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "ptlf rti: unknown option '%s'\n", argv[i]);
            return 2;
        } else if (!in)
            in = argv[i];
        else {
            fprintf(stderr, "ptlf rti: one input\n");
            return 2;
        }
    }
    if (!in) {
        fprintf(stderr, "usage: ptlf rti IN [-o OUT] [--quality Q]\n");
        return 2;
    }
    if (stat(in, &st) == 0 && S_ISDIR(st.st_mode))
        rc = relight_dir_read(in, &im, err, sizeof err);
    else
        rc = rti_file_read(in, &im, err, sizeof err);
    if (rc != 0) {
        fprintf(stderr, "ptlf rti: %s\n", err);
        return 1;
    }
    printf("%s: %ux%u %s %s, %u terms, %u planes, %u lights, values %s\n",
           in, im.width, im.height, rti_basis_name(im.basis),
           rti_colour_name(im.colour), im.nterms, im.nplanes, im.nlights,
           rti_quant_name(im.quant));
    rc = 0;
    if (out) {
        if (ends_with(out, ".rti"))
            rc = rti_file_write(out, &im, err, sizeof err);
        else
            rc = relight_dir_write(out, &im, quality, err, sizeof err);
        if (rc != 0)
            fprintf(stderr, "ptlf rti: %s\n", err);
        else
            printf("wrote %s\n", out);
    }
    rti_image_free(&im);
    return rc ? 1 : 0;
}
