/*
 * view_speed.c - speed of novel views (issue 5 §6): renders the benchmark
 * views (bench_views.h) of a light field file with ptlf_render_rows, on one
 * thread and on two threads (each rendering half of every frame with its
 * own renderer over the same decoder), and reports frames per second.
 *
 * Raw planes are used in place from the file in memory (zero copy), as on
 * a device with the file in flash; compressed files get decoding slots.
 * The first pass over the views is a warm-up (slots, caches); then
 * --passes timed passes. Under callgrind (--callgrind) it renders each view
 * once, between CALLGRIND_START/STOP_INSTRUMENTATION, so that the
 * instruction count is that of the rendering alone.
 *
 * usage: view_speed FILE [--size N] [--views N] [--passes N] [--callgrind]
 */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <valgrind/callgrind.h>

#include "ptlf.h"
#include "bench_views.h"
#include "bench_common.h"

#define SLOTS 8


static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + t.tv_nsec * 1e-9;
}


static int set_view(ptlf_renderer *r, uint32_t v, uint32_t size)
{
    view_params vp;
    ptlf_view pv;
    char err[256];
    bench_view(v, size, &vp);
    if (view_to_runtime(&vp, &pv, err, sizeof err) != 0) {
        fprintf(stderr, "view_speed: %s\n", err);
        return -1;
    }
    return ptlf_render_set_view(r, &pv) == PTLF_OK ? 0 : -1;
}

/* One pass over the views: threads 1 or 2. Returns seconds, < 0 on error. */
static double pass(ptlf_renderer rr[2], uint32_t views, uint32_t size,
                   int threads, uint8_t *img)
{
    double t = 0, t0;
    uint32_t v;
    for (v = 0; v < views; v++) {
        strip_job j[2];
        pthread_t th;
        int k;
        for (k = 0; k < threads; k++)
            if (set_view(&rr[k], v, size) != 0)
                return -1;
        if (threads == 1) {
            j[0] = (strip_job){&rr[0], 0, size, img, 3 * (size_t)size, PTLF_OK};
            t0 = now();
            render_strip(&j[0]);
            t += now() - t0;
        } else {
            j[0] = (strip_job){&rr[0], 0, size / 2, img, 3 * (size_t)size, PTLF_OK};
            j[1] = (strip_job){&rr[1], size / 2, size - size / 2,
                         img + (size_t)(size / 2) * size * 3, 3 * (size_t)size,
                         PTLF_OK};
            t0 = now();
            if (pthread_create(&th, NULL, render_strip, &j[1]) != 0)
                return -1;
            render_strip(&j[0]);
            pthread_join(th, NULL);
            t += now() - t0;
        }
        for (k = 0; k < threads; k++)
            if (j[k].s != PTLF_OK) {
                fprintf(stderr, "view_speed: %s\n", ptlf_status_message(j[k].s));
                return -1;
            }
    }
    return t;
}

int main(int argc, char **argv)
{
    uint32_t size = 512, views = 20, passes = 3, i;
    int cg = 0;
    const char *path = NULL;
    uint8_t *data, *wsd, *wsr[2], *img;
    size_t n, wn;
    ptlf_limits lim;
    ptlf_decoder dec;
    ptlf_renderer rr[2];
    ptlf_info in;
    uint32_t in_place = 1;
    for (i = 1; i < (uint32_t)argc; i++) {
        if (!strcmp(argv[i], "--callgrind"))
            cg = 1;
        else if (i + 1 < (uint32_t)argc && !strcmp(argv[i], "--size"))
            size = (uint32_t)atoi(argv[++i]);
        else if (i + 1 < (uint32_t)argc && !strcmp(argv[i], "--views"))
            views = (uint32_t)atoi(argv[++i]);
        else if (i + 1 < (uint32_t)argc && !strcmp(argv[i], "--passes"))
            passes = (uint32_t)atoi(argv[++i]);
        else
            path = argv[i];
    }
    if (!path || size < 2 || size > 4096 || views < 1 || passes < 1) {
        fprintf(stderr, "usage: view_speed FILE [--size N] [--views N] "
                        "[--passes N] [--callgrind]\n");
        return 2;
    }
    data = bench_read_file(path, &n);
    if (!data) {
        fprintf(stderr, "view_speed: cannot read %s\n", path);
        return 1;
    }
    ptlf_limits_default(&lim);
    wsd = alloc64(ptlf_workspace_size(&lim));
    if (ptlf_open_memory(&dec, data, n, &lim, wsd, ptlf_workspace_size(&lim)) !=
            PTLF_OK ||
        ptlf_get_info(&dec, &in) != PTLF_OK) {
        fprintf(stderr, "view_speed: %s is not a valid light field\n", path);
        return 1;
    }
    /* Raw planes in place; compressed ones (PTLF_E_UNSUPPORTED on the
     * first rows) need decoding slots. */
    img = malloc(3 * (size_t)size * size);
    for (;;) {
        ptlf_status s = PTLF_OK;
        wn = ptlf_render_workspace_size_for(&dec, SLOTS, in_place);
        for (i = 0; i < 2; i++) {
            wsr[i] = alloc64(wn);
            if (s == PTLF_OK)
                s = ptlf_render_init(&rr[i], &dec, wsr[i], wn, SLOTS, in_place);
        }
        if (s == PTLF_OK && set_view(&rr[0], 0, size) == 0)
            s = ptlf_render_rows(&rr[0], 0, size, PTLF_RGB888, img, 3 * (size_t)size);
        if (s == PTLF_E_UNSUPPORTED && in_place) {
            free(wsr[0]);
            free(wsr[1]);
            in_place = 0;
            continue;
        }
        if (s != PTLF_OK) {
            fprintf(stderr, "view_speed: no novel views of %s: %s\n", path,
                    ptlf_status_message(s));
            return 1;
        }
        break;
    }
    if (cg) {
        CALLGRIND_START_INSTRUMENTATION;
        if (pass(rr, views, size, 1, img) < 0)
            return 1;
        CALLGRIND_STOP_INSTRUMENTATION;
        printf("%u views %ux%u rendered once for callgrind: per view %.0f "
               "background, %.0f refined, %.0f marched pixels\n",
               views, size, size, (double)rr[0].misses / views,
               (double)rr[0].refined / views, (double)rr[0].marched / views);
        return 0;
    }
    {
        double t1 = 1e30, t2 = 1e30, t;
        if (pass(rr, views, size, 1, img) < 0) /* warm-up */
            return 1;
        for (i = 0; i < passes; i++) {
            if ((t = pass(rr, views, size, 1, img)) < 0)
                return 1;
            if (t < t1)
                t1 = t;
            if ((t = pass(rr, views, size, 2, img)) < 0)
                return 1;
            if (t < t2)
                t2 = t;
        }
        printf("%u cameras, %ux%u: %.1f fps 1 thread (%.2f ms/frame), %.1f fps "
               "2 threads; %s planes; best of %u passes over %u views\n",
               in.camera_count, size, size, views / t1, 1000 * t1 / views,
               views / t2, in_place ? "raw in-place" : "decoded", passes, views);
    }
    return 0;
}
