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

#include "p4_file.h"
#include "image_file.h"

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
    ptlf_image_src src;
    ptlfw_options opt;
    ptlfw_meta meta = {"source", (const uint8_t *)"p4_sample", 9};
    double scale[51], offset[51], lights[2][3] = {{0, 0, 1}, {0.5, 0.5, 1}};
    double (*dirs)[3] = NULL, *vals = NULL;
    char err[512];
    uint64_t st;
    int basis, layout, rc;
    uint32_t p, i;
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
    memset(&src, 0, sizeof src);
    src.basis = m.basis;
    src.coef_count = m.k;
    src.layout = m.layout;
    src.min_lz = m.minlz / 16384.0;
    src.width = m.w;
    src.height = m.h;
    for (p = 0; p < m.P + (m.layout == 0 ? 3u : 0u); p++) {
        scale[p] = m.qs[p] / 16777216.0;
        offset[p] = m.qo[p] / 16777216.0;
    }
    src.scale = scale;
    src.offset = offset;
    src.planes = m.lumq;
    src.chroma = m.chroma;
    src.light_count = 2;
    src.lights = (const double(*)[3])lights;
    if (m.basis >= PTLF_BASIS_RBF) {
        size_t nv = 3 * ((size_t)m.k + 1) * m.N, j;
        vals = malloc(nv * sizeof *vals);
        for (j = 0; j < nv; j++)
            vals[j] = m.vals[j] / 1048576.0;
        src.values = vals;
        src.sample_count = m.N;
        src.grid = m.G;
        if (m.basis == PTLF_BASIS_RBF) {
            dirs = malloc(m.N * sizeof *dirs);
            for (i = 0; i < m.N; i++) {
                dirs[i][0] = m.dirs[i][0] / 16384.0;
                dirs[i][1] = m.dirs[i][1] / 16384.0;
                dirs[i][2] = m.dirs[i][2] / 16384.0;
            }
            src.samples = (const double(*)[3])dirs;
            src.rbf_sigma = 256.0 / sqrt((double)m.K);
        }
    }
    src.meta_count = 1;
    src.meta = &meta;
    src.srcf_format = 1;
    src.srcf = (const uint8_t *)"PTM_1.2 (sample header)\n";
    src.srcf_len = strlen((const char *)src.srcf);
    memset(&opt, 0, sizeof opt);
    opt.zstd_level = argc > 9 ? atoi(argv[9]) : 0;
    rc = ptlf_image_write(argv[8], &src, &opt, err, sizeof err);
    if (rc != 0)
        fprintf(stderr, "p4_sample: %s\n", err);
    free(dirs);
    free(vals);
    p4_free(&m);
    return rc ? 1 : 0;
}
