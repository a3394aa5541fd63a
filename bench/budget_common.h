/*
 * budget_common.h - what bench/mesh_budget.c and bench/model_budget.c
 * share: their options, the scene and the acquisition (`ptlf encode`'s
 * acquire_run, into a temporary file read back whole), the rig and the
 * renderer session the ground truth comes from, the 20 test lights of
 * mesh_view_quality.sh, the runtime relight of a camera of the file (any
 * profile) and PSNR sums over the foreground.
 *
 * Every profile goes through the runtime: ptlf_open_memory,
 * ptlf_decode_camera, ptlf_relight_prepare_camera (spec §9, or §15.5 for
 * profile 3) and ptlf_relight_rows.
 */
#ifndef PTLF_BUDGET_COMMON_H
#define PTLF_BUDGET_COMMON_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "acquire.h"
#include "bench_common.h"
#include "ptlf.h"
#include "render_mesh.h"
#include "view_setup.h"

#define BUDGET_NTEST 20

typedef struct budget_acc {
    double se, n;
} budget_acc;

static inline double budget_psnr(const budget_acc *a)
{
    return a->se == 0 ? 99 : 10 * log10(255.0 * 255.0 * a->n / a->se);
}

/* The test lights (world directions): the mesh_view_quality.sh spiral
 * over the sphere, or with cap_deg > 0 a spiral over the cap of that
 * half-angle about cap (--test-cap: e.g. lights from above and behind,
 * where an object shadows itself most). */
static inline void budget_test_light(const double cap[3], double cap_deg,
                                     int i, double l[3])
{
    double t = (i + 0.5) / BUDGET_NTEST, a = i * 2.39996323 + 1.9;
    if (cap_deg <= 0) {
        double z = 1 - 2 * t, r = sqrt(1 - z * z);
        l[0] = r * cos(a);
        l[1] = z;
        l[2] = r * sin(a);
    } else {
        double ct = 1 - t * (1 - cos(cap_deg * M_PI / 180)), st = sqrt(1 - ct * ct);
        double u[3], v[3], h[3] = {0, 0, 1}, n;
        int k;
        if (fabs(cap[2]) > 0.9)
            h[0] = 1, h[2] = 0;
        u[0] = h[1] * cap[2] - h[2] * cap[1]; /* u = h x cap, v = cap x u */
        u[1] = h[2] * cap[0] - h[0] * cap[2];
        u[2] = h[0] * cap[1] - h[1] * cap[0];
        n = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        for (k = 0; k < 3; k++)
            u[k] /= n;
        v[0] = cap[1] * u[2] - cap[2] * u[1];
        v[1] = cap[2] * u[0] - cap[0] * u[2];
        v[2] = cap[0] * u[1] - cap[1] * u[0];
        for (k = 0; k < 3; k++)
            l[k] = ct * cap[k] + st * (cos(a) * u[k] + sin(a) * v[k]);
    }
}

/* World direction w in camera c's frame. */
static inline void budget_to_camera(const acq_rig *rig, uint32_t c,
                                    const double w[3], double l[3])
{
    int k;
    for (k = 0; k < 3; k++)
        l[k] = w[0] * rig->frame[c][k + 1][0] + w[1] * rig->frame[c][k + 1][1] +
               w[2] * rig->frame[c][k + 1][2];
}

/* ---- the options and the scene ---- */

typedef struct budget {
    const char *prog;
    scene_source src;
    acquire_config cfg;
    uint32_t every;
    mesh m;
    material mat;
    acq_rig rig;
    render_session rs;
    gl_ptm_options go;
    size_t px;
    double cap[3], cap_deg; /* --test-cap X,Y,Z,DEG; cap_deg 0: the sphere */
} budget;

/* The shared options (MESH, --uv, --flip-v, --no-shadows, --no-specular,
 * --cameras, --lights, --size, --every, and the model options of
 * model_config.h); others go to extra(argc, argv, &i, user), which
 * returns 1 when it took argv[i] (and its values), 0 for unknown. 0, or
 * -1 after printing usage. */
static inline int budget_args(budget *b, const char *prog, int argc,
                              char **argv,
                              int (*extra)(int, char **, int *, void *),
                              void *user, const char *more)
{
    int a;
    memset(b, 0, sizeof *b);
    b->prog = prog;
    b->every = 1;
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    scene_source_default(&b->src);
    acquire_config_default(&b->cfg);
    b->cfg.cameras = 42;
    b->cfg.lights = 42;
    b->cfg.size = 128;
    b->cfg.threads = 2;
    b->cfg.zstd_level = 6; /* the sizes printed are those of `ptlf encode` */
    for (a = 1; a < argc; a++) {
        const char *s = argv[a];
        char err[256];
        if (!strcmp(s, "--no-shadows"))
            b->cfg.gl.shadows = 0;
        else if (!strcmp(s, "--no-specular"))
            b->cfg.gl.specular = 0;
        else if (!strcmp(s, "--flip-v"))
            b->src.prep.flip_v = 1;
        else if (a + 1 < argc && !strcmp(s, "--uv")) {
            int mode = mesh_uv_mode_parse(argv[++a]);
            if (mode < 0) {
                fprintf(stderr, "%s: --uv %s: unknown\n", prog, argv[a]);
                return -1;
            }
            b->src.prep.uv = (mesh_uv_mode)mode;
        } else if (a + 1 < argc && !strcmp(s, "--cameras"))
            b->cfg.cameras = (uint32_t)atoi(argv[++a]);
        else if (a + 1 < argc && !strcmp(s, "--lights"))
            b->cfg.lights = (uint32_t)atoi(argv[++a]);
        else if (a + 1 < argc && !strcmp(s, "--size"))
            b->cfg.size = (uint32_t)atoi(argv[++a]);
        else if (a + 1 < argc && !strcmp(s, "--every"))
            b->every = (uint32_t)atoi(argv[++a]);
        else if (a + 1 < argc && !strcmp(s, "--test-cap")) {
            double n;
            if (sscanf(argv[++a], "%lf,%lf,%lf,%lf", &b->cap[0], &b->cap[1],
                       &b->cap[2], &b->cap_deg) != 4 ||
                !((n = sqrt(b->cap[0] * b->cap[0] + b->cap[1] * b->cap[1] +
                            b->cap[2] * b->cap[2])) > 0) ||
                !(b->cap_deg > 0 && b->cap_deg <= 180)) {
                fprintf(stderr, "%s: --test-cap %s: want X,Y,Z,DEG (a direction "
                                "and a half-angle 0 < DEG <= 180)\n", prog, argv[a]);
                return -1;
            }
            b->cap[0] /= n, b->cap[1] /= n, b->cap[2] /= n;
        }
        else if (a + 1 < argc &&
                 (!strcmp(s, "--horizon") || !strcmp(s, "--visibility") ||
                  !strcmp(s, "--vis-dirs") || !strcmp(s, "--vis-below"))) {
            if (model_parse_option(&b->cfg.model, s, argv[++a], err, sizeof err)) {
                fprintf(stderr, "%s: %s\n", prog, err);
                return -1;
            }
        } else if (extra && extra(argc, argv, &a, user))
            continue;
        else if (s[0] != '-')
            b->src.mesh_path = s;
        else {
            fprintf(stderr, "usage: %s [MESH] [--uv MODE] [--flip-v] "
                            "[--no-shadows] [--no-specular] [--cameras N] "
                            "[--lights N] [--size S] [--every K] [--test-cap X,Y,Z,DEG] [--horizon H] "
                            "[--visibility V] [--vis-dirs N] [--vis-below B]%s\n",
                    prog, more ? more : "");
            return -1;
        }
    }
    if (b->every < 1)
        b->every = 1;
    return 0;
}

/* Load the scene and build the rig. 0, or -1 with a message on stderr. */
static inline int budget_setup(budget *b)
{
    char err[2048];
    if (scene_load(&b->src, &b->m, &b->mat, err, sizeof err) != 0 ||
        acq_rig_init(&b->rig, &b->cfg, acq_object_radius(&b->m), err,
                     sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", b->prog, err);
        return -1;
    }
    return 0;
}

/* The renderer session of the ground truth, with acquire_run's options:
 * after the encodes (acquire_run makes and ends a GL context of its own). */
static inline int budget_render_init(budget *b)
{
    char err[2048];
    b->go = acq_render_options(&b->cfg);
    if (render_session_init(&b->rs, &b->m, &b->mat, &b->go, b->cfg.threads,
                            err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", b->prog, err);
        return -1;
    }
    b->px = (size_t)b->cfg.size * b->cfg.size;
    return 0;
}

static inline void budget_free(budget *b)
{
    render_session_free(&b->rs);
    acq_rig_free(&b->rig);
    mesh_free(&b->m);
    material_free(&b->mat);
}

/* ---- a light field of the scene, and its runtime relight ---- */

typedef struct budget_lf {
    uint8_t *data, *ws, *planes;
    size_t size;
    acquire_stats st;
    ptlf_decoder dec;
    ptlf_info info;
    uint32_t camera;        /* decoded in planes, or UINT32_MAX */
    ptlf_camera cam;
    ptlf_planes pl;
} budget_lf;

/* Encode the scene with model `model` into memory and open it. */
static inline int budget_lf_make(budget *b, const model_config *model,
                                 budget_lf *f)
{
    acquire_config cfg = b->cfg;
    ptlf_limits lim;
    char err[2048], path[160];
    memset(f, 0, sizeof *f);
    f->camera = UINT32_MAX;
    cfg.model = *model;
    snprintf(path, sizeof path, "/tmp/ptlf-budget-%d-%d.ptlf", (int)getpid(),
             (int)model->kind);
    if (acquire_run(&b->m, &b->mat, &cfg, path, &f->st, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", b->prog, err);
        return -1;
    }
    f->data = bench_read_file(path, &f->size);
    unlink(path);
    if (!f->data || f->size < 64) {
        fprintf(stderr, "%s: cannot read back the light field\n", b->prog);
        return -1;
    }
    ptlf_limits_default(&lim);
    lim.max_width = lim.max_height = cfg.size;
    lim.max_cameras = cfg.cameras;
    f->ws = alloc64(ptlf_workspace_size(&lim));
    if (!f->ws ||
        ptlf_open_memory(&f->dec, f->data, f->size, &lim, f->ws,
                         ptlf_workspace_size(&lim)) != PTLF_OK ||
        ptlf_get_info(&f->dec, &f->info) != PTLF_OK) {
        fprintf(stderr, "%s: cannot open the light field\n", b->prog);
        return -1;
    }
    return 0;
}

static inline void budget_lf_free(budget_lf *f)
{
    free(f->planes);
    free(f->ws);
    free(f->data);
}

/* Decode camera c (once). 0, or -1. */
static inline int budget_lf_camera(budget_lf *f, uint32_t c)
{
    size_t need;
    if (f->camera == c)
        return 0;
    f->camera = UINT32_MAX;
    if (ptlf_get_camera(&f->dec, c, &f->cam) != PTLF_OK ||
        ptlf_camera_buffer_size(&f->dec, c, &need) != PTLF_OK)
        return -1;
    free(f->planes);
    f->planes = malloc(need);
    if (!f->planes ||
        ptlf_decode_camera(&f->dec, c, &f->pl, f->planes, need, 0) != PTLF_OK)
        return -1;
    f->camera = c;
    return 0;
}

/* Camera c of the file relit by the runtime under camera-frame light l:
 * rgb (RGB888); *depth_le its depth plane. 0, or -1. */
static inline int budget_lf_relight(budget_lf *f, uint32_t c, const double l[3],
                                    uint8_t *rgb, const uint8_t **depth_le)
{
    ptlf_relight_setup s;
    int32_t q[3];
    int k;
    if (budget_lf_camera(f, c) != 0)
        return -1;
    *depth_le = f->pl.depth_le;
    for (k = 0; k < 3; k++)
        q[k] = (int32_t)lround(l[k] * 65536);
    if (ptlf_relight_prepare_camera(&f->dec, c, q, &s) != PTLF_OK)
        return -1;
    return ptlf_relight_rows(&s, &f->pl, 0, f->cam.height, PTLF_RGB888, rgb,
                             3 * (size_t)f->cam.width) == PTLF_OK
               ? 0
               : -1;
}

/* Sum the squared RGB errors of a against b over the foreground (depth). */
static inline void budget_compare(const uint8_t *a, const uint8_t *b,
                                  const uint8_t *depth, size_t px,
                                  budget_acc *out)
{
    size_t q;
    for (q = 0; q < px; q++) {
        int k;
        if ((depth[2 * q] | depth[2 * q + 1] << 8) == PTLF_DEPTH_NONE)
            continue;
        for (k = 0; k < 3; k++) {
            double e = (double)a[3 * q + k] - b[3 * q + k];
            out->se += e * e;
        }
        out->n += 3;
    }
}

#endif
