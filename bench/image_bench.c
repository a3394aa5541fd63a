/*
 * image_bench.c - profile 4 (spec 1.2 §16) relight throughput of one
 * 512x512 image, RGB888, one core, for the bases the importers write:
 * HSH9 RGB, PTM6 LUM, PTM6 RGB, SH9 RGB, RBF MRGB k=27 (60 samples) and
 * BILINEAR MRGB k=9 (8x8 grid). Each relight (the light's prepare, then
 * ptlf_relight_rows in strips of 16 rows) is timed interleaved with a
 * memcpy of the planes it reads (P + 3 CHRM planes for LUM), so machine
 * noise hits both alike; medians of the rounds. The files are made in
 * memory (tests/unit/p4_file.h), opened in place.
 *
 *   image_bench                 every case, side by side
 *   image_bench --callgrind C N relight case C (0..5) N times, nothing else
 *   image_bench --prepare       the per-light prepare alone, microseconds
 *   image_bench --write C FILE  write case C's file (web/bench/bench_web.mjs
 *                               relights the same bytes in the browser)
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ptlf.h"
#include "p4_file.h"

#define W 512
#define H 512
#define ROUNDS 11
#define FRAMES 12
#define STRIP 16

typedef struct bcase {
    const char *name;
    uint8_t basis, k, layout;
    uint32_t n_or_g;
} bcase;

static const bcase cases[6] = {
    {"HSH9 RGB", PTLF_BASIS_HSH, 9, PTLF_LAYOUT_RGB, 0},
    {"PTM6 LUM", PTLF_BASIS_PTM6, 6, PTLF_LAYOUT_LUM, 0},
    {"PTM6 RGB", PTLF_BASIS_PTM6, 6, PTLF_LAYOUT_RGB, 0},
    {"SH9 RGB", PTLF_BASIS_SH, 9, PTLF_LAYOUT_RGB, 0},
    {"RBF MRGB k=27 N=60", PTLF_BASIS_RBF, 27, PTLF_LAYOUT_MRGB, 60},
    {"BILINEAR MRGB k=9 G=8", PTLF_BASIS_BILINEAR, 9, PTLF_LAYOUT_MRGB, 8},
};

typedef struct opened {
    p4_model m;
    uint8_t *file;
    void *ws;
    ptlf_decoder d;
    ptlf_planes p;
    size_t bytes; /* the planes relight reads */
    size_t size;  /* of file */
} opened;

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static int open_case(int c, opened *o)
{
    uint64_t st = 1234 + (uint64_t)c;
    size_t size;
    p4_random(&o->m, cases[c].basis, cases[c].k, cases[c].layout, W, H,
              cases[c].n_or_g, &st);
    o->file = p4_make(&o->m, &size);
    o->size = size;
    o->bytes = (size_t)(o->m.P + (o->m.layout == PTLF_LAYOUT_LUM ? 3 : 0)) * W * H;
    if (p3_open(&o->d, o->file, size, &o->ws) != PTLF_OK ||
        ptlf_decode_camera(&o->d, 0, &o->p, NULL, 0, 0) != PTLF_OK)
        return -1;
    return 0;
}

/* One frame: the light prepared, then the rows in strips. */
static int frame(opened *o, const int32_t light[3], uint8_t *out)
{
    ptlf_relight_setup s;
    uint32_t r;
    if (ptlf_relight_prepare_camera(&o->d, 0, light, &s) != PTLF_OK)
        return -1;
    for (r = 0; r < H; r += STRIP)
        if (ptlf_relight_rows(&s, &o->p, r, STRIP, PTLF_RGB888,
                              out + (size_t)r * 3 * W, 3 * W) != PTLF_OK)
            return -1;
    return 0;
}

int main(int argc, char **argv)
{
    static opened o[6];
    uint8_t *out = malloc(3 * (size_t)W * H), *dst = malloc(48 * (size_t)W * H + 64);
    int32_t light[3] = {3000000, -2000000, 14000000};
    uint32_t sink = 0;
    int c, r, f;
    if (argc > 3 && !strcmp(argv[1], "--write")) {
        FILE *fp;
        c = atoi(argv[2]);
        if (c < 0 || c > 5 || open_case(c, &o[c]) != 0)
            return 1;
        fp = fopen(argv[3], "wb");
        if (!fp || fwrite(o[c].file, 1, o[c].size, fp) != o[c].size ||
            fclose(fp) != 0) {
            fprintf(stderr, "image_bench: cannot write %s\n", argv[3]);
            return 1;
        }
        printf("%s: %s, %zu bytes\n", argv[3], cases[c].name, o[c].size);
        return 0;
    }
    if (argc > 3 && !strcmp(argv[1], "--callgrind")) {
        int n = atoi(argv[3]);
        c = atoi(argv[2]);
        if (c < 0 || c > 5 || open_case(c, &o[c]) != 0)
            return 1;
        for (f = 0; f < n; f++)
            if (frame(&o[c], light, out) != 0)
                return 1;
        printf("relit %d frames of %s\n", n, cases[c].name);
        return 0;
    }
    for (c = 0; c < 6; c++)
        if (open_case(c, &o[c]) != 0) {
            fprintf(stderr, "image_bench: case %s does not open\n", cases[c].name);
            return 1;
        }
    if (argc > 1 && !strcmp(argv[1], "--prepare")) {
        for (c = 0; c < 6; c++) {
            ptlf_relight_setup s;
            double t[ROUNDS];
            for (r = 0; r < ROUNDS; r++) {
                double t0 = now();
                for (f = 0; f < 200; f++) {
                    int32_t l[3] = {light[0] + f, light[1], light[2]};
                    ptlf_relight_prepare_camera(&o[c].d, 0, l, &s);
                    sink += (uint32_t)s.iw[0];
                }
                t[r] = (now() - t0) / 200;
            }
            qsort(t, ROUNDS, sizeof t[0], cmp);
            printf("  prepare %-22s %8.2f us a light\n", cases[c].name,
                   t[ROUNDS / 2] * 1e6);
        }
        return sink == 0xFFFFFFFFu;
    }
    printf("profile 4 relight %dx%d RGB888, 1 core, strips of %d rows "
           "(median of %d rounds of %d frames, prepare included), against a "
           "memcpy of the planes it reads:\n", W, H, STRIP, ROUNDS, FRAMES);
    for (c = 0; c < 6; c++) {
        double tr[ROUNDS], tm[ROUNDS];
        const uint8_t *src = o[c].p.lum_model;
        for (r = 0; r < ROUNDS; r++) {
            double t0 = now();
            for (f = 0; f < FRAMES; f++) {
                int32_t l[3] = {light[0] + f * 1000, light[1], light[2]};
                frame(&o[c], l, out);
            }
            tr[r] = (now() - t0) / FRAMES;
            sink += out[r];
            t0 = now();
            for (f = 0; f < FRAMES; f++) {
                /* LUMQ, and CHRM for LUM: each plane set is contiguous */
                memcpy(dst, src, (size_t)o[c].m.P * W * H);
                if (o[c].p.chroma)
                    memcpy(dst + (size_t)o[c].m.P * W * H, o[c].p.chroma,
                           3 * (size_t)W * H);
                dst[f] ^= 1; /* keep the copy alive */
            }
            tm[r] = (now() - t0) / FRAMES;
            sink += dst[r];
        }
        qsort(tr, ROUNDS, sizeof tr[0], cmp);
        qsort(tm, ROUNDS, sizeof tm[0], cmp);
        printf("  %-22s P=%2u: %7.1f frames/s, %5.2f ns/pixel; memcpy of %5.2f MB "
               "%7.1f/s; ratio %.2f\n",
               cases[c].name, o[c].m.P, 1.0 / tr[ROUNDS / 2],
               tr[ROUNDS / 2] * 1e9 / ((double)W * H), o[c].bytes / 1e6,
               1.0 / tm[ROUNDS / 2], tr[ROUNDS / 2] / tm[ROUNDS / 2]);
    }
    free(out);
    free(dst);
    return sink == 0xFFFFFFFFu;
}
