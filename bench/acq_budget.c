/*
 * acq_budget.c - error budget of the built-in scene at the acquisition
 * cameras themselves (no view synthesis): where between the ground truth
 * and the runtime's relight of the container the error comes from.
 *
 * The light field is acquired with synth_run; then for every camera and
 * foreground pixel, for the acquisition lights ("train") and for test
 * lights outside that set (the world light directions of view_quality,
 * taken into each camera's frame: "test"), the ground truth (scene_shade,
 * rounded to bytes like view_quality's) is compared with
 *   X  exact luminance x stored chroma bytes (the LRGB model alone),
 *   a  the unquantised double least-squares PTM fit x stored chroma,
 *   b  the same fit x ideal chroma (the ground truth's own colour ratios
 *      per light: the luminance fit error alone),
 *   c  the quantised coefficients, evaluated in double x stored chroma,
 *   d  the runtime's relight of the container (ptlf_relight_*),
 * each as PSNR (dB) and mean signed error (grey levels, model - truth).
 *
 * The paper's model (--model paper); QUAD9's budget at the cameras of a
 * mesh is mesh_budget's and model_budget's.
 *
 * usage: acq_budget [--cameras N] [--size S] [--tests N]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench_common.h"
#include "ptlf.h"
#include "scene_builtin.h"

#define NCOMP 5
static const char *names[NCOMP] = {
    "X exact L x stored chroma", "a double fit x stored chroma",
    "b double fit x ideal chroma", "c quantised fit (double eval)",
    "d runtime relight"};

typedef struct acc {
    double se, sum, n;
} acc;

static double to_byte(double v)
{
    v = floor(v + 0.5);
    return v < 0 ? 0 : (v > 255 ? 255 : v);
}

static void add(acc *a, double model, double truth)
{
    double d = model - truth;
    a->se += d * d;
    a->sum += d;
    a->n += 1;
}

static double psnr(const acc *a)
{
    return a->se == 0 ? 99 : 10 * log10(255.0 * 255.0 * a->n / a->se);
}

#define LUMA(r, g, b) (0.299 * (r) + 0.587 * (g) + 0.114 * (b))

int main(int argc, char **argv)
{
    synth_config cfg;
    synth_rig r;
    char err[512];
    synth_stats st;
    uint32_t tests = 20, i, c, nl, nt, l, px_i, px_j;
    uint8_t *data, *ws;
    size_t n;
    ptlf_decoder dec;
    ptlf_limits lim;
    acc A[2][NCOMP], Z[2][3];
    int set, k;
    synth_config_default(&cfg);
    cfg.model.kind = MODEL_PAPER; /* stages a-c are the paper's PTM fit */
    cfg.cameras = 42;
    cfg.size = 128;
    cfg.threads = 2;
    cfg.zstd_level = 0;
    for (i = 1; i + 1 < (uint32_t)argc; i += 2) {
        if (!strcmp(argv[i], "--cameras"))
            cfg.cameras = (uint32_t)atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--size"))
            cfg.size = (uint32_t)atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--tests"))
            tests = (uint32_t)atoi(argv[i + 1]);
    }
    memset(A, 0, sizeof A);
    memset(Z, 0, sizeof Z);
    if (bench_synth_open(&cfg, &dec, &lim, &data, &n, &ws, &st) != 0)
        return 1;
    if (synth_rig_init(&r, &cfg, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    nl = r.light_count;
    nt = nl + tests;
    {
        uint32_t w = r.size;
        size_t px = (size_t)w * w, bs;
        double (*ld)[3] = malloc(nt * sizeof *ld); /* camera frame */
        double *lum = malloc(nl * sizeof *lum);
        double (*ref)[3] = malloc(nt * sizeof *ref);
        uint8_t *out = malloc(3 * px * nt);
        for (c = 0; c < r.camera_count; c++) {
            ptlf_camera cam;
            ptlf_planes pl;
            uint8_t *buf;
            double qs[2][6], qb[2][6];
            ptlf_get_camera(&dec, c, &cam);
            ptlf_camera_buffer_size(&dec, c, &bs);
            buf = malloc(bs);
            if (ptlf_decode_camera(&dec, c, &pl, buf, bs, 0) != PTLF_OK)
                return 1;
            for (k = 0; k < 12; k++) {
                qs[k / 6][k % 6] = cam.scale_q24[k / 6][k % 6] / 16777216.0;
                qb[k / 6][k % 6] = cam.bias[k / 6][k % 6];
            }
            for (l = 0; l < nt; l++) {
                ptlf_relight_setup rs;
                int32_t L[3];
                if (l < nl) {
                    memcpy(ld[l], r.light[l], sizeof ld[l]);
                } else {
                    uint32_t v = l - nl;
                    double laz = 2.0 + 1.7 * v, lel = -0.3 + 0.9 * (v % 5) / 4;
                    double wd[3] = {cos(lel) * sin(laz), sin(lel),
                                    cos(lel) * cos(laz)};
                    for (k = 0; k < 3; k++)
                        ld[l][k] = wd[0] * r.frame[c][1 + k][0] +
                                   wd[1] * r.frame[c][1 + k][1] +
                                   wd[2] * r.frame[c][1 + k][2];
                }
                for (k = 0; k < 3; k++)
                    L[k] = (int32_t)lround(ld[l][k] * 65536);
                if (l < nl)
                    for (k = 0; k < 3; k++)
                        L[k] = r.lght[l].dir_q14[k];
                if (ptlf_relight_prepare(&cam, 1, r.tau_q14, L, &rs) != PTLF_OK ||
                    ptlf_relight_rows(&rs, &pl, 0, w, PTLF_RGB888,
                                      out + 3 * px * l, 3 * (size_t)w) != PTLF_OK)
                    return 1;
            }
            for (px_j = 0; px_j < w; px_j++)
                for (px_i = 0; px_i < w; px_i++) {
                    size_t q = (size_t)px_j * w + px_i;
                    double cf[6], cb[6], t, qf[2][6];
                    uint8_t ch[3];
                    if (!synth_fit_pixel(&r, c, px_i, px_j, lum, cf, cb, ch, &t))
                        continue;
                    synth_render_lights(&r, c, px_i, px_j,
                                        (const double(*)[3])ld, nt, ref);
                    for (k = 0; k < 6; k++) {
                        qf[0][k] = qs[0][k] * (pl.lum_front[k * px + q] - qb[0][k]);
                        qf[1][k] = qs[1][k] * (pl.lum_back[k * px + q] - qb[1][k]);
                    }
                    for (l = 0; l < nt; l++) {
                        double ych = LUMA(ch[0], ch[1], ch[2]);
                        double tl = LUMA(ref[l][0], ref[l][1], ref[l][2]) * 255 / ych;
                        double ma = synth_model_lum(&r, ld[l][0], ld[l][1], ld[l][2], cf, cb);
                        double mc = synth_model_lum(&r, ld[l][0], ld[l][1], ld[l][2], qf[0], qf[1]);
                        double tlum = LUMA(ref[l][0], ref[l][1], ref[l][2]);
                        set = l < nl ? 0 : 1;
                        for (k = 0; k < 3; k++) {
                            double gt = to_byte(ref[l][k] * 255);
                            add(&A[set][0], to_byte(tl * ch[k]), gt);
                            add(&A[set][1], fmin(255, to_byte(ma * ch[k])), gt);
                            add(&A[set][2],
                                to_byte(tlum > 0 ? ref[l][k] * 255 * ma * ych / 255 / tlum
                                                 : ma * ch[k]), gt);
                            add(&A[set][3], fmin(255, to_byte(mc * ch[k])), gt);
                            add(&A[set][4], out[3 * px * l + 3 * q + k], gt);
                            add(&Z[set][ld[l][2] >= r.tau ? 0 : ld[l][2] > -r.tau ? 1 : 2],
                                out[3 * px * l + 3 * q + k], gt);
                        }
                    }
                }
            free(buf);
        }
        free(ld);
        free(lum);
        free(ref);
        free(out);
    }
    printf("error budget at the %u acquisition cameras (%ux%u, %u lights; "
           "test: %u lights outside the set)\n", r.camera_count, r.size,
           r.size, nl, tests);
    printf("%-32s %9s %9s %9s %9s\n", "", "train dB", "bias", "test dB", "bias");
    for (k = 0; k < NCOMP; k++)
        printf("%-32s %9.2f %9.2f %9.2f %9.2f\n", names[k], psnr(&A[0][k]),
               A[0][k].sum / A[0][k].n, psnr(&A[1][k]), A[1][k].sum / A[1][k].n);
    printf("%-32s", "d by light: front/seam/back");
    for (set = 0; set < 2; set++)
        printf("   %5.2f %5.2f %5.2f (%2.0f%%)", psnr(&Z[set][0]), psnr(&Z[set][1]),
               psnr(&Z[set][2]), 100 * Z[set][1].n / A[set][4].n);
    printf("\n");
    printf("synth: fit rms %.3f, quantised %.3f luminance bytes, %u clamped planes\n",
           st.rms_fit, st.rms_quant, st.clamped_planes);
    synth_rig_free(&r);
    free(ws);
    free(data);
    return 0;
}
