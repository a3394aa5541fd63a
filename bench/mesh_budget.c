/*
 * mesh_budget.c - the ceiling of a mesh light field's novel views: every
 * acquisition camera of `ptlf encode`'s light field relit by the runtime
 * (no view synthesis at all) against the 3D PTM renderer's direct render
 * of that same parabolic camera and light, the ground truth
 * `ptlf render-mesh` draws (same renderer, same options).
 *
 * Novel views blend these very camera pixels, so their error against
 * render-mesh cannot be expected to beat this one's; what it says is how
 * much of bench-mesh-views' error is the per-pixel model (fit of the
 * rendered shading, 8-bit quantisation) and how much the view synthesis.
 *
 * Models: the paper's (profile 1) and spec 1.1 §15's quad9 (profile 3,
 * with the model options given), each through the real file and the
 * runtime, scored against the same renders; --model picks one.
 *
 * Lights: "train" are the acquisition lights (the fit's own samples),
 * "test" the 20 world directions of bench/mesh_view_quality.sh, taken
 * into each camera's frame. Both are split by the camera-frame lz into
 * front (lz > 0.15), seam band and back (lz < -0.15). PSNR of the summed
 * squared error over each camera's foreground pixels (depth plane).
 *
 * usage: mesh_budget [MESH] [options of budget_common.h] [--model
 *                    paper|quad9|both]
 * MESH: a mesh file or builtin (default); --every K: only every Kth camera.
 */
#include "budget_common.h"

typedef struct which {
    int paper, quad9;
} which;

static int extra(int argc, char **argv, int *a, void *user)
{
    which *w = user;
    if (*a + 1 < argc && !strcmp(argv[*a], "--model")) {
        const char *v = argv[++*a];
        w->paper = !strcmp(v, "paper") || !strcmp(v, "both");
        w->quad9 = !strcmp(v, "quad9") || !strcmp(v, "both");
        if (!w->paper && !w->quad9) {
            fprintf(stderr, "mesh_budget: --model %s: paper, quad9 or both\n", v);
            exit(2);
        }
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    static const char *names[3] = {"front", "seam band", "back"};
    budget b;
    budget_lf lf[2];
    model_config mc[2];
    which w = {1, 1};
    uint8_t *relit, *direct;
    float *rgbf;
    budget_acc tr[2][3], te[2][3];
    uint32_t c;
    int i, k, on[2];
    if (budget_args(&b, "mesh_budget", argc, argv, extra, &w,
                    " [--model paper|quad9|both]") != 0)
        return 2;
    if (budget_setup(&b) != 0)
        return 1;
    on[0] = w.paper;
    on[1] = w.quad9;
    mc[0] = mc[1] = b.cfg.model;
    mc[0].kind = MODEL_PAPER;
    mc[1].kind = MODEL_QUAD9;
    memset(tr, 0, sizeof tr);
    memset(te, 0, sizeof te);
    for (k = 0; k < 2; k++)
        if (on[k] && budget_lf_make(&b, &mc[k], &lf[k]) != 0)
            return 1;
    if (budget_render_init(&b) != 0)
        return 1;
    relit = malloc(3 * b.px);
    direct = malloc(3 * b.px);
    rgbf = malloc(3 * b.px * sizeof *rgbf);
    if (!relit || !direct || !rgbf)
        return 1;
    printf("budget of %s (%s%s): %u cameras %ux%u, %u lights\n",
           b.src.mesh_path ? b.src.mesh_path : "builtin",
           b.cfg.gl.shadows ? "shadows" : "no shadows",
           b.cfg.gl.specular ? ", specular" : ", no specular", b.cfg.cameras,
           b.cfg.size, b.cfg.size, b.rig.light_count);
    for (k = 0; k < 2; k++)
        if (on[k])
            printf("  %-6s %9llu bytes, %.3f B a camera-pixel (zstd 6), fit "
                   "rms %.2f, quantised %.2f luminance bytes; encode %.1f s "
                   "(visibility passes %.2f s a camera)\n",
                   k ? "quad9" : "paper", (unsigned long long)lf[k].st.file_size,
                   (double)lf[k].st.file_size / (double)lf[k].st.pixels,
                   lf[k].st.rms_fit, lf[k].st.rms_quant, lf[k].st.seconds,
                   lf[k].st.t_visibility / lf[k].st.cameras);
    for (c = 0; c < b.rig.camera_count; c += b.every) {
        gl_view v;
        uint32_t l;
        char err[2048];
        acq_rig_view(&b.rig, c, &v);
        for (l = 0; l < b.rig.light_count + BUDGET_NTEST; l++) {
            double lw[3], lc[3];
            int cls;
            if (l < b.rig.light_count) {
                acq_rig_light_world(&b.rig, c, l, lw);
                memcpy(lc, b.rig.light[l], sizeof lc);
            } else {
                budget_test_light(b.cap, b.cap_deg, (int)(l - b.rig.light_count), lw);
                budget_to_camera(&b.rig, c, lw, lc);
            }
            if (render_session_view(&b.rs, &v, lw, rgbf, err, sizeof err) != 0) {
                fprintf(stderr, "mesh_budget: %s\n", err);
                return 1;
            }
            render_to_rgb8(rgbf, b.px, direct);
            cls = lc[2] > 0.15 ? 0 : (lc[2] < -0.15 ? 2 : 1);
            for (k = 0; k < 2; k++) {
                const uint8_t *depth;
                if (!on[k])
                    continue;
                if (budget_lf_relight(&lf[k], c, lc, relit, &depth) != 0) {
                    fprintf(stderr, "mesh_budget: relight of camera %u fails\n", c);
                    return 1;
                }
                budget_compare(relit, direct, depth, b.px,
                               l < b.rig.light_count ? &tr[k][cls] : &te[k][cls]);
            }
        }
    }
    for (k = 0; k < 2; k++) {
        budget_acc at = {0, 0}, ae = {0, 0};
        if (!on[k])
            continue;
        for (i = 0; i < 3; i++) {
            at.se += tr[k][i].se;
            at.n += tr[k][i].n;
            ae.se += te[k][i].se;
            ae.n += te[k][i].n;
        }
        printf("  %-6s %-10s %12s %12s\n", k ? "quad9" : "paper", "lights",
               "train PSNR", "test PSNR");
        for (i = 0; i < 3; i++)
            printf("  %-6s %-10s %9.2f dB %9.2f dB\n", "", names[i],
                   budget_psnr(&tr[k][i]), budget_psnr(&te[k][i]));
        printf("  %-6s %-10s %9.2f dB %9.2f dB\n", "", "all", budget_psnr(&at),
               budget_psnr(&ae));
        budget_lf_free(&lf[k]);
    }
    free(relit);
    free(direct);
    free(rgbf);
    budget_free(&b);
    return 0;
}
