/*
 * cmd_fit.c - `ptlf fit --lp captures.lp -o object.ptlf`: a 2D PTM from
 * photographs with known light directions (RTIBuilder .lp files).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_args.h"
#include "commands.h"
#include "ptm_fit_images.h"

enum { O_LP, O_OUTPUT, O_JSON, O_VERBOSE, O_ZSTD, O_HELP };
static const cli_opt fit_opts[] = {
    {"--lp", NULL, O_LP, 1},           {"-o", NULL, O_OUTPUT, 1},
    {"--json", NULL, O_JSON, 0},       {"--verbose", "-v", O_VERBOSE, 0},
    {"--zstd", NULL, O_ZSTD, 1},       {"--help", "-h", O_HELP, 0},
    {NULL, NULL, 0, 0}};

int cmd_fit(int argc, char **argv)
{
    const char *lp_path = NULL, *out = NULL;
    ptlfw_options opt = {19, PTLFW_FILTER_AUTO, 0};
    int json = 0, verbose = 0, i, k;
    lp_file lp;
    ptm2d p;
    fit_report rep;
    char err[1024];
    for (i = 0; i < argc; i++) {
        /* a value option without its value counts as unknown */
        const cli_opt *o = cli_find_value(fit_opts, argc, argv, i);
        int id = o ? o->id : -1;
        if (id == O_LP)
            lp_path = argv[++i];
        else if (id == O_OUTPUT)
            out = argv[++i];
        else if (id == O_JSON)
            json = 1;
        else if (id == O_VERBOSE)
            verbose = 1;
        else if (id == O_ZSTD) {
            char *end;
            opt.zstd_level = (int)strtol(argv[++i], &end, 10);
            if (*end || opt.zstd_level < 0 || opt.zstd_level > 22) {
                fprintf(stderr, "ptlf fit: --zstd takes 0 (raw) to 22\n");
                return 2;
            }
        } else if (id == O_HELP) {
            printf("usage: ptlf fit --lp CAPTURES.lp -o OUT.ptlf [--zstd N] "
                   "[--json] [--verbose]\n"
                   "Fit a PTM to PNG or JPEG captures; the .lp file has a "
                   "count line, then 'image lx ly lz' lines.\n");
            return 0;
        } else {
            fprintf(stderr, "ptlf fit: unknown argument '%s'\n", argv[i]);
            return 2;
        }
    }
    if (!lp_path || !out) {
        fprintf(stderr, "usage: ptlf fit --lp CAPTURES.lp -o OUT.ptlf\n");
        return 2;
    }
    if (lp_read(lp_path, &lp, err, sizeof err) != 0) {
        fprintf(stderr, "ptlf fit: %s\n", err);
        return 1;
    }
    if (ptm_fit_images(&lp, &p, &rep, verbose || isatty(2), err,
                       sizeof err) != 0) {
        fprintf(stderr, "ptlf fit: %s\n", err);
        lp_free(&lp);
        return 1;
    }
    {
        ptlfw_meta meta[2];
        char acq[128];
        snprintf(acq, sizeof acq, "%u captures, fitted by ptlf fit",
                 rep.images);
        meta[0].key = "acquisition";
        meta[0].value = (const uint8_t *)acq;
        meta[0].value_len = strlen(acq);
        meta[1].key = "producer";
        meta[1].value = (const uint8_t *)"ptlf fit";
        meta[1].value_len = 8;
        if (ptm2d_write_ptlf(out, &p, meta, 2, &opt, err, sizeof err) != 0) {
            fprintf(stderr, "ptlf fit: %s\n", err);
            ptm2d_free(&p);
            lp_free(&lp);
            return 1;
        }
    }
    if (json) {
        printf("{\n  \"images\": %u,\n  \"width\": %u,\n  \"height\": %u,\n"
               "  \"condition_number\": %.3f,\n  \"fit_psnr_db\": %.3f,\n"
               "  \"quantisation_psnr_db\": %.3f,\n"
               "  \"max_coefficient_error\": %.6g,\n"
               "  \"clamped_planes\": %u,\n  \"seconds_load\": %.3f,\n"
               "  \"seconds_fit\": %.3f,\n  \"planes\": [",
               rep.images, rep.width, rep.height, rep.cond,
               isinf(rep.fit_psnr) ? 999.0 : rep.fit_psnr,
               isinf(rep.quant_psnr) ? 999.0 : rep.quant_psnr,
               rep.max_coef_err, rep.clamped_planes, rep.seconds_load,
               rep.seconds_fit);
        for (k = 0; k < 6; k++)
            printf("%s\n    {\"coefficient\": %d, \"scale_q24\": %u, "
                   "\"scale\": %.9g, \"bias\": %d}",
                   k ? "," : "", k, p.cam.scale_q24[0][k],
                   p.cam.scale_q24[0][k] / 16777216.0, p.cam.bias[0][k]);
        printf("\n  ]\n}\n");
    } else if (verbose) {
        fprintf(stderr, "ptlf fit: fit error PSNR %.2f dB, quantisation loss "
                        "PSNR %.2f dB, condition %.2f\n",
                rep.fit_psnr, rep.quant_psnr, rep.cond);
        for (k = 0; k < 6; k++)
            fprintf(stderr, "  a%d: scale %.6g (q24 %u), bias %d\n", k,
                    p.cam.scale_q24[0][k] / 16777216.0, p.cam.scale_q24[0][k],
                    p.cam.bias[0][k]);
    }
    ptm2d_free(&p);
    lp_free(&lp);
    return 0;
}
