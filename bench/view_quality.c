/*
 * view_quality.c - novel views from the runtime against ground truth, and
 * their speed (issue 5 §5, §6).
 *
 * Ground truth: the built-in analytic scene rendered directly (ray cast of
 * the displaced sphere, scene_shade) with the same pinhole camera as the
 * runtime's view. For 12, 42 and 162 cameras (42 lights, images of --size
 * pixels) it renders views whose eyes and lights are outside the
 * acquisition sets and reports PSNR over the pixels where either image
 * shows the object, SSIM (8x8 windows on luma, over windows touching the
 * object), frames per second of ptlf_render_rows on one thread, and two
 * threads rendering the two halves of each frame.
 *
 * usage: view_quality [--views N] [--size S] [--out W] [--cameras LIST]
 *                     [--model quad9|paper]   (synth's default: quad9)
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ptlf.h"
#include "scene_builtin.h"
#include "view_setup.h"
#include "bench_views.h"
#include "bench_common.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

/* Ground truth for one view: the same rays as the runtime (spec-free
 * pinhole: pixel centre, vertical field of view, aspect folded into x). */
static void ground_truth(const view_params *v, uint8_t *rgb, uint8_t *mask)
{
    double f[3], r[3], u[3], n, t = tan(v->fov_deg * M_PI / 360);
    uint32_t x, y;
    int k;
    for (k = 0; k < 3; k++)
        f[k] = v->target[k] - v->eye[k];
    n = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (k = 0; k < 3; k++)
        f[k] /= n;
    r[0] = f[1] * v->up[2] - f[2] * v->up[1];
    r[1] = f[2] * v->up[0] - f[0] * v->up[2];
    r[2] = f[0] * v->up[1] - f[1] * v->up[0];
    n = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    for (k = 0; k < 3; k++)
        r[k] /= n;
    u[0] = r[1] * f[2] - r[2] * f[1];
    u[1] = r[2] * f[0] - r[0] * f[2];
    u[2] = r[0] * f[1] - r[1] * f[0];
    for (y = 0; y < v->height; y++)
        for (x = 0; x < v->width; x++) {
            double sx = (2.0 * x + 1 - v->width) / v->height * t;
            double sy = (v->height - 2.0 * y - 1) / v->height * t, d[3], l[3],
                   view[3], c[3];
            scene_hit h;
            size_t q = (size_t)y * v->width + x;
            for (k = 0; k < 3; k++)
                d[k] = f[k] + sx * r[k] + sy * u[k];
            n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            for (k = 0; k < 3; k++)
                d[k] /= n;
            n = sqrt(v->light[0] * v->light[0] + v->light[1] * v->light[1] +
                     v->light[2] * v->light[2]);
            for (k = 0; k < 3; k++) {
                l[k] = v->light[k] / n;
                view[k] = -d[k];
            }
            if (!scene_intersect(v->eye, d, &h)) {
                mask[q] = 0;
                for (k = 0; k < 3; k++)
                    rgb[3 * q + k] = v->background[k];
                continue;
            }
            mask[q] = 1;
            scene_shade(&h, l, view, c);
            for (k = 0; k < 3; k++) {
                double b = floor(c[k] * 255 + 0.5);
                rgb[3 * q + k] = (uint8_t)(b < 0 ? 0 : b > 255 ? 255 : b);
            }
        }
}

static double luma(const uint8_t *p)
{
    return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
}

static void compare(const uint8_t *a, const uint8_t *b, const uint8_t *ma,
                    const uint8_t *mb, uint32_t w, uint32_t h, double *sse,
                    double *n, double *ssim_sum, double *ssim_n)
{
    uint32_t x, y, i, j;
    for (i = 0; i < w * h; i++)
        if (ma[i] || mb[i]) {
            int k;
            for (k = 0; k < 3; k++) {
                double d = (double)a[3 * i + k] - b[3 * i + k];
                *sse += d * d;
            }
            *n += 3;
        }
    for (y = 0; y + 8 <= h; y += 4)
        for (x = 0; x + 8 <= w; x += 4) {
            double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, c1, c2, ma_, mb_,
                   va, vb, cov;
            int any = 0;
            for (j = 0; j < 8; j++)
                for (i = 0; i < 8; i++) {
                    size_t q = (size_t)(y + j) * w + x + i;
                    double p = luma(a + 3 * q), s = luma(b + 3 * q);
                    any |= ma[q] | mb[q];
                    sa += p, sb += s, saa += p * p, sbb += s * s, sab += p * s;
                }
            if (!any)
                continue;
            ma_ = sa / 64, mb_ = sb / 64;
            va = saa / 64 - ma_ * ma_, vb = sbb / 64 - mb_ * mb_;
            cov = sab / 64 - ma_ * mb_;
            c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
            *ssim_sum += ((2 * ma_ * mb_ + c1) * (2 * cov + c2)) /
                         ((ma_ * ma_ + mb_ * mb_ + c1) * (va + vb + c2));
            *ssim_n += 1;
        }
}


/* VQ_DIAG: the error split by where the two images show the object:
 * both, the ground truth only (pixels the runtime leaves background) and
 * the runtime only; squared error, signed error (runtime - truth) and
 * sample counts. */
static double diag[3][3];

static void diagnose(const uint8_t *a, const uint8_t *b, const uint8_t *ma,
                     const uint8_t *mb, uint32_t w, uint32_t h)
{
    uint32_t i;
    for (i = 0; i < w * h; i++) {
        int cat = ma[i] && mb[i] ? 0 : mb[i] ? 1 : ma[i] ? 2 : -1, k;
        if (cat < 0)
            continue;
        for (k = 0; k < 3; k++) {
            double d = (double)a[3 * i + k] - b[3 * i + k];
            diag[cat][0] += d * d;
            diag[cat][1] += d;
            diag[cat][2] += 1;
        }
    }
}


int main(int argc, char **argv)
{
    uint32_t views = 20, size = 128, out = 256, cams_list[3] = {12, 42, 162},
             ncams = 3, ci, i;
    const char *model = NULL;
    char err[512];
    for (i = 1; i + 1 < (uint32_t)argc; i += 2) {
        if (!strcmp(argv[i], "--views"))
            views = (uint32_t)atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--size"))
            size = (uint32_t)atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--out"))
            out = (uint32_t)atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--model"))
            model = argv[i + 1];
        else if (!strcmp(argv[i], "--cameras")) {
            ncams = (uint32_t)sscanf(argv[i + 1], "%u,%u,%u", &cams_list[0],
                                     &cams_list[1], &cams_list[2]);
        }
    }
    printf("novel views of the built-in scene (model %s): %u views, %ux%u "
           "output, cameras %ux%u, 42 lights\n",
           model ? model : "default", views, out, out, size, size);
    printf("%8s %10s %8s %8s %12s %12s %12s\n", "cameras", "file MB",
           "PSNR dB", "SSIM", "fps 1 thr", "fps 2 thr", "ms/frame");
    for (ci = 0; ci < ncams; ci++) {
        synth_config cfg;
        uint8_t *data, *ws_dec, *ws_r[2], *img, *gt, *mask_rt, *mask_gt;
        size_t n, wsn;
        synth_stats st;
        ptlf_decoder dec;
        ptlf_limits lim;
        ptlf_renderer rr[2];
        double sse = 0, cnt = 0, ss = 0, sn = 0, t1 = 0, t2 = 0;
        uint32_t v;
        synth_config_default(&cfg);
        if (model && model_parse_option(&cfg.model, "--model", model, err,
                                        sizeof err) != 0) {
            fprintf(stderr, "view_quality: %s\n", err);
            return 2;
        }
        cfg.cameras = cams_list[ci];
        cfg.lights = 42;
        cfg.size = size;
        cfg.zstd_level = 0; /* raw planes: used in place, zero copy */
        cfg.threads = 2;
        if (bench_synth_open(&cfg, &dec, &lim, &data, &n, &ws_dec, &st) != 0)
            return 1;
        /* slots sized by the file (profile 3's VISB: 16 + D/8 B a pixel) */
        wsn = ptlf_render_workspace_size_for(&dec, 8, 1);
        for (i = 0; i < 2; i++) {
            ws_r[i] = alloc64(wsn);
            if (ptlf_render_init(&rr[i], &dec, ws_r[i], wsn, 8, 1) != PTLF_OK)
                return 1;
        }
        img = malloc((size_t)out * out * 3);
        gt = malloc((size_t)out * out * 3);
        mask_rt = malloc((size_t)out * out);
        mask_gt = malloc((size_t)out * out);
        for (v = 0; v < views; v++) {
            view_params vp;
            ptlf_view pv;
            strip_job j[2];
            pthread_t th;
            double t0;
            uint32_t q;
            bench_view(v, out, &vp);
            if (view_to_runtime(&vp, &pv, err, sizeof err) != 0)
                return 1;
            ptlf_render_set_view(&rr[0], &pv);
            t0 = now();
            if (ptlf_render_rows(&rr[0], 0, out, PTLF_RGB888, img, 3 * (size_t)out) != PTLF_OK)
                return 1;
            t1 += now() - t0;
            /* Two threads, two renderers, halves of the same frame. */
            ptlf_render_set_view(&rr[0], &pv);
            ptlf_render_set_view(&rr[1], &pv);
            j[0] = (strip_job){&rr[0], 0, out / 2, img, 3 * (size_t)out, PTLF_OK};
            j[1] = (strip_job){&rr[1], out / 2, out - out / 2,
                              img + (size_t)(out / 2) * out * 3, 3 * (size_t)out, PTLF_OK};
            t0 = now();
            pthread_create(&th, NULL, render_strip, &j[1]);
            render_strip(&j[0]);
            pthread_join(th, NULL);
            t2 += now() - t0;
            if (j[0].s != PTLF_OK || j[1].s != PTLF_OK)
                return 1;
            ground_truth(&vp, gt, mask_gt);
            for (q = 0; q < out * out; q++)
                mask_rt[q] = img[3 * q] | img[3 * q + 1] | img[3 * q + 2] ? 1 : 0;
            compare(img, gt, mask_rt, mask_gt, out, out, &sse, &cnt, &ss, &sn);
            if (getenv("VQ_DIAG"))
                diagnose(img, gt, mask_rt, mask_gt, out, out);
            if (v == 0 && getenv("VQ_DUMP")) {
                FILE *o = fopen(getenv("VQ_DUMP"), "wb");
                fprintf(o, "P6 %u %u 255\n", out, 2 * out);
                fwrite(img, 1, (size_t)out * out * 3, o);
                fwrite(gt, 1, (size_t)out * out * 3, o);
                fclose(o);
            }
        }
        printf("%8u %10.2f %8.2f %8.4f %12.1f %12.1f %12.2f\n", cfg.cameras,
               n / 1e6, 10 * log10(255.0 * 255.0 / (sse / cnt)), ss / sn,
               views / t1, views / t2, 1000 * t1 / views);
        if (getenv("VQ_DIAG")) {
            static const char *cn[3] = {"both", "truth only", "runtime only"};
            int k;
            for (k = 0; k < 3; k++) {
                double m = diag[k][2] ? diag[k][2] : 1;
                printf("    %-12s %8.0f px  %7.2f dB  mean error %+7.2f  "
                       "share of SSE %5.1f%%\n", cn[k], diag[k][2] / 3,
                       10 * log10(255.0 * 255.0 / (diag[k][0] / m)),
                       diag[k][1] / m, 100 * diag[k][0] / sse);
            }
            memset(diag, 0, sizeof diag);
        }
        fflush(stdout);
        free(img);
        free(gt);
        free(mask_rt);
        free(mask_gt);
        free(ws_r[0]);
        free(ws_r[1]);
        free(ws_dec);
        free(data);
    }
    return 0;
}
