/*
 * p4_sample.c - a random profile 4 IMAGE_MODEL file (spec 1.2 §16)
 * written by the encoder's ptlf_image_write (image_file.h), for the CLI
 * tests, the fuzz seeds and the bench:
 *
 *   p4_sample BASIS K LAYOUT WIDTH HEIGHT N_OR_G SEED OUT.ptlf [ZSTD]
 *
 * BASIS quad9|ptm6|hsh|sh|rbf|bilinear, LAYOUT lum|rgb|mrgb; N_OR_G the
 * RBF sample count or the BILINEAR grid side (ignored otherwise); ZSTD a
 * zstd level for the planes (default 0: raw). The model is p4_file.h's
 * p4_random with a META "source" entry and a format-1 srcf chunk.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "p4_image_src.h"

static int name_of(const char *s, const char *const *names, const int *ids,
                   int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (strcmp(s, names[i]) == 0)
            return ids[i];
    return -1;
}

int main(int argc, char **argv)
{
    static const char *const bn[] = {"quad9", "ptm6", "hsh", "sh", "rbf",
                                     "bilinear"};
    static const int bi[] = {1, 2, 3, 4, 16, 17};
    static const char *const ln[] = {"lum", "rgb", "mrgb"};
    static const int li[] = {0, 1, 2};
    p4_model m;
    p4_src ps;
    ptlfw_options opt;
    ptlfw_meta meta = {"source", (const uint8_t *)"p4_sample", 9};
    double lights[2][3] = {{0, 0, 1}, {0.5, 0.5, 1}};
    char err[512];
    uint64_t st;
    int basis, layout, rc;
    if (argc < 9) {
        fprintf(stderr, "usage: p4_sample BASIS K LAYOUT W H N_OR_G SEED OUT [ZSTD]\n");
        return 2;
    }
    basis = name_of(argv[1], bn, bi, 6);
    layout = name_of(argv[3], ln, li, 3);
    if (basis < 0 || layout < 0) {
        fprintf(stderr, "p4_sample: unknown basis or layout\n");
        return 2;
    }
    st = strtoull(argv[7], NULL, 10) * 2654435761u + 1;
    p4_random(&m, (uint8_t)basis, (uint8_t)atoi(argv[2]), (uint8_t)layout,
              (uint32_t)atoi(argv[4]), (uint32_t)atoi(argv[5]),
              (uint32_t)atoi(argv[6]), &st);
    p4_image_src(&m, &ps);
    ps.src.light_count = 2;
    ps.src.lights = (const double(*)[3])lights;
    ps.src.meta_count = 1;
    ps.src.meta = &meta;
    ps.src.srcf_format = 1;
    ps.src.srcf = (const uint8_t *)"PTM_1.2 (sample header)\n";
    ps.src.srcf_len = strlen((const char *)ps.src.srcf);
    memset(&opt, 0, sizeof opt);
    opt.zstd_level = argc > 9 ? atoi(argv[9]) : 0;
    rc = ptlf_image_write(argv[8], &ps.src, &opt, err, sizeof err);
    if (rc != 0)
        fprintf(stderr, "p4_sample: %s\n", err);
    p4_src_free(&ps);
    p4_free(&m);
    return rc ? 1 : 0;
}
