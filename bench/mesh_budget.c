/*
 * mesh_budget.c - the ceiling of a mesh light field's novel views: every
 * acquisition camera of `ptlf encode`'s light field relit by the runtime
 * (no view synthesis at all) against the 3D PTM renderer's direct render
 * of that same parabolic camera and light, the ground truth
 * `ptlf render-mesh` draws (same renderer, same options).
 *
 * Novel views blend these very camera pixels, so their error against
 * render-mesh cannot be expected to beat this one's; what it says is how
 * much of bench-mesh-views' error is the per-pixel model (PTM fit of the
 * rendered shading, 8-bit quantisation) and how much the view synthesis.
 *
 * Lights: "train" are the acquisition lights (the fit's own samples),
 * "test" the 20 world directions of bench/mesh_view_quality.sh, taken
 * into each camera's frame. Both are split by the camera-frame lz into
 * front (lz > 0.15), seam band and back (lz < -0.15). PSNR of the summed
 * squared error over each camera's foreground pixels (depth plane).
 *
 * usage: mesh_budget [MESH] [--uv MODE] [--no-shadows] [--no-specular]
 *                    [--cameras N] [--lights N] [--size S] [--every K]
 * MESH: a mesh file or builtin (default); --every K: only every Kth camera.
 */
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

#define NTEST 20

typedef struct acc {
    double se, n;
} acc;

static double psnr(const acc *a)
{
    return a->se == 0 ? 99 : 10 * log10(255.0 * 255.0 * a->n / a->se);
}

/* The mesh_view_quality.sh light spiral (world directions). */
static void test_light(int i, double l[3])
{
    double z = 1 - 2 * (i + 0.5) / NTEST, r = sqrt(1 - z * z),
           a = i * 2.39996323 + 1.9;
    l[0] = r * cos(a);
    l[1] = z;
    l[2] = r * sin(a);
}

/* The runtime's relight of a decoded camera under camera-frame light l. */
static int relight(const ptlf_info *info, const ptlf_camera *cam,
                   const ptlf_planes *pl, const double l[3], uint8_t *rgb)
{
    return view_relight_camera(cam, pl, info->flags & PTLF_FLAG_HAS_BACK,
                               info->tau_q14, l, rgb);
}

static void compare(const uint8_t *a, const uint8_t *b, const uint8_t *depth,
                    size_t px, acc *out)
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

int main(int argc, char **argv)
{
    scene_source src;
    acquire_config cfg;
    acquire_stats st;
    acq_rig rig;
    render_session rs;
    gl_ptm_options go;
    mesh m;
    material mat;
    ptlf_decoder dec;
    ptlf_limits lim;
    ptlf_info info;
    char err[2048], path[128];
    uint8_t *data, *ws, *planes = NULL, *relit, *direct;
    float *rgbf;
    size_t size = 0, px, need;
    acc tr[3], te[3], all_tr = {0, 0}, all_te = {0, 0};
    uint32_t c, every = 1;
    int i, a;
    const char *names[3] = {"front", "seam band", "back"};

    setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    scene_source_default(&src);
    acquire_config_default(&cfg);
    cfg.cameras = 42;
    cfg.lights = 42;
    cfg.size = 128;
    cfg.threads = 2;
    cfg.zstd_level = 0;
    for (a = 1; a < argc; a++) {
        const char *s = argv[a];
        if (!strcmp(s, "--no-shadows"))
            cfg.gl.shadows = 0;
        else if (!strcmp(s, "--no-specular"))
            cfg.gl.specular = 0;
        else if (a + 1 < argc && !strcmp(s, "--uv")) {
            int mode = mesh_uv_mode_parse(argv[++a]);
            if (mode < 0) {
                fprintf(stderr, "mesh_budget: --uv %s: unknown\n", argv[a]);
                return 2;
            }
            src.prep.uv = (mesh_uv_mode)mode;
        } else if (a + 1 < argc && !strcmp(s, "--cameras"))
            cfg.cameras = (uint32_t)atoi(argv[++a]);
        else if (a + 1 < argc && !strcmp(s, "--lights"))
            cfg.lights = (uint32_t)atoi(argv[++a]);
        else if (a + 1 < argc && !strcmp(s, "--size"))
            cfg.size = (uint32_t)atoi(argv[++a]);
        else if (a + 1 < argc && !strcmp(s, "--every"))
            every = (uint32_t)atoi(argv[++a]);
        else if (s[0] != '-')
            src.mesh_path = s;
        else {
            fprintf(stderr, "usage: mesh_budget [MESH] [--uv MODE] "
                            "[--no-shadows] [--no-specular] [--cameras N] "
                            "[--lights N] [--size S] [--every K]\n");
            return 2;
        }
    }
    if (every < 1)
        every = 1;
    if (scene_load(&src, &m, &mat, err, sizeof err) != 0) {
        fprintf(stderr, "mesh_budget: %s\n", err);
        return 1;
    }
    snprintf(path, sizeof path, "/tmp/ptlf-mesh-budget-%d.ptlf", (int)getpid());
    if (acquire_run(&m, &mat, &cfg, path, &st, err, sizeof err) != 0) {
        fprintf(stderr, "mesh_budget: %s\n", err);
        return 1;
    }
    data = bench_read_file(path, &size);
    unlink(path);
    if (!data) {
        fprintf(stderr, "mesh_budget: cannot read back the light field\n");
        return 1;
    }
    ptlf_limits_default(&lim);
    lim.max_width = lim.max_height = cfg.size;
    lim.max_cameras = cfg.cameras;
    ws = alloc64(ptlf_workspace_size(&lim));
    if (!ws ||
        ptlf_open_memory(&dec, data, size, &lim, ws, ptlf_workspace_size(&lim)) != PTLF_OK ||
        ptlf_get_info(&dec, &info) != PTLF_OK) {
        fprintf(stderr, "mesh_budget: cannot open the light field\n");
        return 1;
    }
    /* the rig and shadow maps acquire_run used */
    if (acq_rig_init(&rig, &cfg, acq_object_radius(&m), err, sizeof err) != 0) {
        fprintf(stderr, "mesh_budget: %s\n", err);
        return 1;
    }
    go = acq_render_options(&cfg);
    if (render_session_init(&rs, &m, &mat, &go, cfg.threads, err, sizeof err) != 0) {
        fprintf(stderr, "mesh_budget: %s\n", err);
        return 1;
    }
    px = (size_t)cfg.size * cfg.size;
    relit = malloc(3 * px);
    direct = malloc(3 * px);
    rgbf = malloc(3 * px * sizeof *rgbf);
    memset(tr, 0, sizeof tr);
    memset(te, 0, sizeof te);
    printf("budget of %s (%s%s): %u cameras %ux%u, %u lights; fit rms %.2f, "
           "quantised %.2f luminance bytes\n",
           src.mesh_path ? src.mesh_path : "builtin", cfg.gl.shadows ? "shadows" : "no shadows",
           cfg.gl.specular ? ", specular" : ", no specular", cfg.cameras,
           cfg.size, cfg.size, rig.light_count, st.rms_fit, st.rms_quant);
    for (c = 0; c < info.camera_count; c += every) {
        ptlf_camera cam;
        ptlf_planes pl;
        gl_view v;
        uint32_t l;
        if (ptlf_get_camera(&dec, c, &cam) != PTLF_OK ||
            ptlf_camera_buffer_size(&dec, c, &need) != PTLF_OK) {
            fprintf(stderr, "mesh_budget: camera %u\n", c);
            return 1;
        }
        free(planes);
        planes = malloc(need);
        if (!planes || ptlf_decode_camera(&dec, c, &pl, planes, need, 0) != PTLF_OK) {
            fprintf(stderr, "mesh_budget: camera %u does not decode\n", c);
            return 1;
        }
        acq_rig_view(&rig, c, &v);
        for (l = 0; l < rig.light_count + NTEST; l++) {
            double lw[3], lc[3];
            int cls, k;
            acc *bin;
            if (l < rig.light_count) {
                acq_rig_light_world(&rig, c, l, lw);
                for (k = 0; k < 3; k++)
                    lc[k] = rig.light[l][k];
            } else {
                test_light((int)(l - rig.light_count), lw);
                for (k = 0; k < 3; k++)
                    lc[k] = lw[0] * rig.frame[c][k + 1][0] + lw[1] * rig.frame[c][k + 1][1] +
                            lw[2] * rig.frame[c][k + 1][2];
            }
            if (render_session_view(&rs, &v, lw, rgbf, err, sizeof err) != 0) {
                fprintf(stderr, "mesh_budget: %s\n", err);
                return 1;
            }
            render_to_rgb8(rgbf, px, direct);
            if (relight(&info, &cam, &pl, lc, relit) != 0) {
                fprintf(stderr, "mesh_budget: relight of camera %u fails\n", c);
                return 1;
            }
            cls = lc[2] > 0.15 ? 0 : (lc[2] < -0.15 ? 2 : 1);
            bin = l < rig.light_count ? &tr[cls] : &te[cls];
            compare(relit, direct, pl.depth_le, px, bin);
        }
    }
    for (i = 0; i < 3; i++) {
        all_tr.se += tr[i].se;
        all_tr.n += tr[i].n;
        all_te.se += te[i].se;
        all_te.n += te[i].n;
    }
    printf("  %-10s %12s %12s\n", "lights", "train PSNR", "test PSNR");
    for (i = 0; i < 3; i++)
        printf("  %-10s %9.2f dB %9.2f dB\n", names[i], psnr(&tr[i]), psnr(&te[i]));
    printf("  %-10s %9.2f dB %9.2f dB\n", "all", psnr(&all_tr), psnr(&all_te));
    render_session_free(&rs);
    acq_rig_free(&rig);
    free(planes);
    free(relit);
    free(direct);
    free(rgbf);
    free(ws);
    free(data);
    mesh_free(&m);
    material_free(&mat);
    return 0;
}
