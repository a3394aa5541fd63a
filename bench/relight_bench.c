/*
 * relight_bench.c - relight throughput of one 512x512 camera (RGB888, one
 * core) against a memcpy of the same input bytes (6 coefficient planes and
 * 3 chroma planes), measured interleaved in the same run so that machine
 * noise hits both alike. Prints frames/s, ns/pixel and the ratio.
 *
 * With --callgrind N it relights N frames and nothing else, for
 * `valgrind --tool=callgrind` instruction counts per pixel. --model: the
 * same camera as profile 3 (spec 1.1 §15.5: nine LUMQ planes, a horizon
 * and a visibility on the octahedron's 6 directions), in a file made in
 * memory (tests/unit/p3_file.h) and relit through the decoder, so that
 * the two relights are compared side by side.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ptlf.h"
#include "p3_file.h"

#define W 512
#define H 512
#define ROUNDS 15
#define FRAMES 40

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

/* The profile 3 twin: a file whose camera 0 is W x H with random LUMQ,
 * HNRM and VISB planes and the chroma planes; opened from memory (planes
 * in place), camera 0 decoded and prepared for light. */
static int model_camera(const uint8_t *chroma, const int32_t light[3],
                        ptlf_decoder *d, ptlf_planes *p, ptlf_relight_setup *s)
{
    static uint8_t modl[16] = {1, 9, 1, 1}, quan[72], vdir[P3_OCTA_VDIR_LEN];
    size_t px = (size_t)W * H, i, size;
    uint8_t *lumq = malloc(9 * px), *hnrm = malloc(2 * px),
            *visb = malloc(6 * (size_t)((W + 7) / 8) * H), *f;
    uint32_t x = 777;
    p3_parts pp;
    void *ws;
    int j, k;
    for (i = 0; i < 9 * px; i++) {
        x ^= x << 13, x ^= x >> 17, x ^= x << 5;
        lumq[i] = (uint8_t)x;
    }
    for (i = 0; i < 2 * px; i++)
        hnrm[i] = (uint8_t)(96 + (i * 7 % 64)); /* mostly lit normals */
    for (i = 0; i < 6 * (size_t)((W + 7) / 8) * H; i++)
        visb[i] = (uint8_t)(0xf7 ^ (i * 13));
    for (j = 0; j < 9; j++) {
        p3_put32(quan + 8 * j, j ? 40000u : 80000u);
        p3_put16(quan + 8 * j + 4, j ? 128u : 0u);
    }
    p3_vdir_octahedron(vdir);
    memset(&pp, 0, sizeof pp);
    pp.w = W;
    pp.h = H;
    pp.modl = modl;
    pp.quan = quan;
    pp.vdir = vdir;
    pp.vdir_len = sizeof vdir;
    pp.lumq = lumq;
    pp.hnrm = hnrm;
    pp.visb = visb;
    pp.visb_len = 6 * (size_t)((W + 7) / 8) * H;
    pp.d_count = 6;
    pp.chroma = chroma;
    f = p3_make(&pp, &size); /* kept: the planes are used in place */
    free(lumq);
    free(hnrm);
    free(visb);
    if (p3_open(d, f, size, &ws) != PTLF_OK ||
        ptlf_decode_camera(d, 0, p, NULL, 0, 0) != PTLF_OK)
        return -1;
    return ptlf_relight_prepare_camera(d, 0, light, s) == PTLF_OK ? 0 : -1;
}

int main(int argc, char **argv)
{
    size_t px = (size_t)W * H, i;
    uint8_t *lum = malloc(6 * px), *chroma = malloc(3 * px);
    uint8_t *out = malloc(3 * px), *src = malloc(9 * px), *dst = malloc(9 * px);
    ptlf_camera cam;
    ptlf_planes p;
    ptlf_relight_setup s;
    int32_t light[3] = {3000000, -2000000, 14000000};
    double tr[ROUNDS], tm[ROUNDS];
    uint32_t x = 12345, sink = 0;
    int r, f, k, model = argc > 1 && !strcmp(argv[1], "--model");
    ptlf_decoder md;
    if (model) {
        argc--;
        argv++;
    }
    for (i = 0; i < 6 * px; i++) {
        x ^= x << 13, x ^= x >> 17, x ^= x << 5;
        lum[i] = (uint8_t)x;
    }
    for (i = 0; i < 3 * px; i++)
        chroma[i] = (uint8_t)(i * 31);
    memcpy(src, lum, 6 * px);
    memcpy(src + 6 * px, chroma, 3 * px);
    memset(&cam, 0, sizeof cam);
    cam.width = W;
    cam.height = H;
    for (k = 0; k < 6; k++) {
        cam.scale_q24[0][k] = 80000;
        cam.bias[0][k] = (int16_t)(k == 5 ? 0 : 128);
    }
    p.width = W;
    p.height = H;
    p.lum_front = lum;
    p.lum_back = NULL;
    p.chroma = chroma;
    p.depth_le = NULL;
    if (ptlf_relight_prepare(&cam, 0, 0, light, &s) != PTLF_OK)
        return 1;
    if (model && model_camera(chroma, light, &md, &p, &s) != 0)
        return 1;
    if (argc > 2 && !strcmp(argv[1], "--callgrind")) {
        int n = atoi(argv[2]);
        for (f = 0; f < n; f++)
            ptlf_relight_rows(&s, &p, 0, H, PTLF_RGB888, out, 3 * W);
        printf("relit %d frames of %dx%d%s\n", n, W, H, model ? " (profile 3)" : "");
        return 0;
    }
    for (r = 0; r < ROUNDS; r++) {
        double t0 = now();
        for (f = 0; f < FRAMES; f++)
            ptlf_relight_rows(&s, &p, 0, H, PTLF_RGB888, out, 3 * W);
        tr[r] = (now() - t0) / FRAMES;
        sink += out[r];
        t0 = now();
        for (f = 0; f < FRAMES; f++) {
            memcpy(dst, src, 9 * px);
            src[f] ^= dst[px + (size_t)f]; /* keep the copy alive */
        }
        tm[r] = (now() - t0) / FRAMES;
        sink += dst[r];
    }
    qsort(tr, ROUNDS, sizeof tr[0], cmp);
    qsort(tm, ROUNDS, sizeof tm[0], cmp);
    printf("relight %dx%d RGB888%s, 1 core: %.0f frames/s, %.2f ns/pixel "
           "(median of %d rounds of %d frames)\n",
           W, H, model ? " (profile 3 camera)" : "", 1.0 / tr[ROUNDS / 2],
           tr[ROUNDS / 2] * 1e9 / (double)px,
           ROUNDS, FRAMES);
    printf("memcpy of the same %zu input bytes: %.0f copies/s\n", 9 * px,
           1.0 / tm[ROUNDS / 2]);
    printf("relight / memcpy time ratio: %.2f (target <= 4)\n",
           tr[ROUNDS / 2] / tm[ROUNDS / 2]);
    free(lum);
    free(chroma);
    free(out);
    free(src);
    free(dst);
    return sink == 0xFFFFFFFFu;
}
