/*
 * view_diag.c - where a mesh light field's novel views lose against the
 * acquisition cameras relit (issue 15): the runtime's views of a light
 * field FILE scored against the 3D PTM renderer's own render of each
 * view (what `ptlf render-mesh` draws), with the error taken apart.
 *
 * Part A, at acquisition cameras (every --every'th, the first --test-lights of
 * the 20 test lights of bench/mesh_view_quality.sh):
 *   camera      the camera relit by the runtime against the renderer's
 *               render of that parabolic camera (the per-pixel model
 *               alone: the ceiling);
 *   view@cam    a perspective view from the camera's eye (pushed out by
 *               1/2000 of the radius: the runtime wants the eye outside
 *               the camera sphere), its orientation, and the field of
 *               view whose centre scale is the camera's (tan(fov/2) = 2e),
 *               the camera's size; against the perspective truth: the
 *               runtime's view, the relit camera warped into the view
 *               (the exact direction map, bilinear as the runtime's taps,
 *               background taps out and the 9/16 silhouette: what the
 *               renderer would give with perfect depth and only this
 *               camera), and the truth camera image warped alike (the
 *               resampling alone, no model error); and the runtime's
 *               view against the warped relit camera (does the renderer
 *               reproduce the camera?);
 *   +1/2 px     the same view turned by half a camera pixel about the
 *               camera's y axis (every tap at half a pixel: most blur).
 * Part B, the --views novel views of bench/mesh_view_quality.sh (eyes at
 * 4.2, fov 30, lights all round) scored over the pixels where either
 * image shows the object, split into
 *   band        pixels within 2 px of the object/background boundary of
 *               the truth or of the view,
 *   agree       other object pixels where the triangle's cameras that see
 *               the true surface point (the truth's position, their depth
 *               maps with the runtime's tolerance) agree within --agree
 *               levels on every channel, or only one sees it,
 *   disagree    the rest (parallax, depth error, view dependence),
 *   and, on the pixels both show, what oracles give: the triangle's
 *   cameras blended by Eq. 9 at the TRUE point (no depth search error),
 *   the main camera alone there, and the best of the three per pixel (a
 *   bound on camera choice).
 * --sheets DIR: camera-C.png for each camera of part A at the first
 * light, the view at the camera: truth | view | 4x error | the truth
 * camera warped | 4x error; and for the first 4 views truth | view | 4x error | the view
 * with its interior from the oracle Eq. 9 at the true point (band pixels
 * the view's own) | its 4x error (view-N.png).
 *
 * usage: view_diag MESH [--uv M] [--flip-v] --lf FILE [--cameras N
 *        --size S as the file was encoded] [--every K] [--test-lights L]
 *        [--views V] [--out N] [--agree T] [--sheets DIR]
 *        [--truth-shadow N: the truth's shadow map size, default 2048 as
 *        render-mesh's; 0: the acquisition's, the camera size]
 */
#include "budget_common.h"
#include "gl_ptm.h"
#include "png_out.h"
#include "ref_render.h"

typedef struct dopt {
    const char *lf, *sheets;
    int views, out, lights, agree, shadow;
} dopt;

static int extra(int argc, char **argv, int *a, void *user)
{
    dopt *o = user;
    const char *s = argv[*a];
    if (*a + 1 >= argc)
        return 0;
    if (!strcmp(s, "--lf"))
        o->lf = argv[++*a];
    else if (!strcmp(s, "--sheets"))
        o->sheets = argv[++*a];
    else if (!strcmp(s, "--views"))
        o->views = atoi(argv[++*a]);
    else if (!strcmp(s, "--out"))
        o->out = atoi(argv[++*a]);
    else if (!strcmp(s, "--test-lights"))
        o->lights = atoi(argv[++*a]);
    else if (!strcmp(s, "--agree"))
        o->agree = atoi(argv[++*a]);
    else if (!strcmp(s, "--truth-shadow"))
        o->shadow = atoi(argv[++*a]);
    else
        return 0;
    return 1;
}

/* ---- accumulators ---- */
static const uint8_t MAG[3] = {255, 0, 255};

/* as img_compare: background (the magenta marker) counts as black */
static void acc_px(budget_acc *a, const uint8_t *x, const uint8_t *y)
{
    int k, bx = !memcmp(x, MAG, 3), by = !memcmp(y, MAG, 3);
    for (k = 0; k < 3; k++) {
        double e = (double)(bx ? 0 : x[k]) - (by ? 0 : y[k]);
        a->se += e * e;
    }
    a->n += 3;
}

/* ---- the runtime renderer ---- */
typedef struct rt {
    ptlf_decoder dec;
    ptlf_renderer r;
    uint8_t *data, *ws, *rws;
    size_t size;
} rt;

static int rt_open(rt *t, const char *path)
{
    ptlf_limits lim;
    ptlf_info in;
    uint32_t c, mw = 1, mh = 1;
    size_t n;
    memset(t, 0, sizeof *t);
    t->data = bench_read_file(path, &t->size);
    if (!t->data)
        return -1;
    ptlf_limits_default(&lim);
    lim.max_width = lim.max_height = 8192;
    lim.max_cameras = PTLF_MAX_CAMERAS;
    t->ws = alloc64(ptlf_workspace_size(&lim));
    if (!t->ws || ptlf_open_memory(&t->dec, t->data, t->size, &lim, t->ws,
                                   ptlf_workspace_size(&lim)) != PTLF_OK)
        return -1;
    ptlf_get_info(&t->dec, &in);
    for (c = 0; c < in.camera_count; c++) {
        ptlf_camera cam;
        if (ptlf_get_camera(&t->dec, c, &cam) == PTLF_OK) {
            mw = cam.width > mw ? cam.width : mw;
            mh = cam.height > mh ? cam.height : mh;
        }
    }
    lim.max_width = mw;
    lim.max_height = mh;
    lim.max_cameras = in.camera_count < 3 ? 3 : in.camera_count;
    t->dec.lim = lim;
    n = ptlf_render_workspace_size_for(&t->dec, 6, 0);
    t->rws = n ? alloc64(n) : NULL;
    return t->rws && ptlf_render_init(&t->r, &t->dec, t->rws, n, 6, 0) == PTLF_OK
               ? 0
               : -1;
}

static int rt_view(rt *t, const view_params *vp, uint8_t *rgb)
{
    ptlf_view v;
    char err[256];
    if (view_to_runtime(vp, &v, err, sizeof err) != 0 ||
        ptlf_render_set_view(&t->r, &v) != PTLF_OK)
        return -1;
    return ptlf_render_rows(&t->r, 0, v.height, PTLF_RGB888, rgb,
                            3 * (size_t)v.width) == PTLF_OK
               ? 0
               : -1;
}

/* ---- the truth ---- */
static int gt_view(budget *b, const view_params *vp, uint8_t *rgb, float *dist,
                   float *pos)
{
    gl_view v;
    char err[2048];
    size_t px = (size_t)vp->width * vp->height, q;
    float *f = malloc(3 * px * sizeof *f);
    if (!f || gl_view_look_at(&v, vp->eye, vp->target, vp->up, vp->fov_deg,
                              vp->width, vp->height, 1.0) != 0 ||
        render_session_view(&b->rs, &v, vp->light, f, err, sizeof err) != 0 ||
        gl_ptm_read_geometry(b->rs.gl, dist, NULL, pos, err, sizeof err) != 0) {
        fprintf(stderr, "view_diag: truth: %s\n", err);
        free(f);
        return -1;
    }
    render_to_rgb8(f, px, rgb);
    for (q = 0; q < px; q++)
        if (!(dist[q] > 0))
            memcpy(rgb + 3 * q, MAG, 3);
    free(f);
    return 0;
}

/* The parabolic camera c's truth under world light lw (fg: dist > 0). */
static int gt_camera(budget *b, uint32_t c, const double lw[3], uint8_t *rgb,
                     float *dist)
{
    gl_view v;
    char err[2048];
    size_t px = (size_t)b->cfg.size * b->cfg.size;
    float *f = malloc(3 * px * sizeof *f);
    acq_rig_view(&b->rig, c, &v);
    if (!f || render_session_view(&b->rs, &v, lw, f, err, sizeof err) != 0 ||
        gl_ptm_read_geometry(b->rs.gl, dist, NULL, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "view_diag: camera truth: %s\n", err);
        free(f);
        return -1;
    }
    render_to_rgb8(f, px, rgb);
    free(f);
    return 0;
}

/* ---- camera images relit by the runtime ---- */
static int relight_cam(rt *t, const ref_cam *c, uint32_t ci, const double lw[3],
                       uint8_t *rgb)
{
    ptlf_relight_setup s;
    int32_t q[3];
    int k;
    for (k = 0; k < 3; k++)
        q[k] = (int32_t)lround(ref_dot(c->ax[k], lw) * 65536);
    if (ptlf_relight_prepare_camera(&t->dec, ci, q, &s) != PTLF_OK)
        return -1;
    return ptlf_relight_rows(&s, &c->pl, 0, c->h, PTLF_RGB888, rgb,
                             3 * (size_t)c->w) == PTLF_OK
               ? 0
               : -1;
}

/* An RGB8 camera image at (px, py), filter 0: bilinear over the
 * foreground taps (the runtime's taps: 9/16 of the weight must be
 * foreground); 1: Catmull-Rom over the 4x4 pixels around, bilinear where
 * one of them is background or off the image; 2: the nearest pixel. 1
 * and out, or 0 past the silhouette. */
static int sample_f(const ref_cam *c, const uint8_t *img, double px, double py,
                    double out[3], int filter)
{
    int xs[4], ys[4], n, j, k;
    double wt[4], ws = 0;
    n = ref_taps(c, px, py, xs, ys, wt);
    for (j = 0; j < n; j++)
        ws += wt[j];
    if (!n || ws < 9.0 / 16)
        return 0;
    if (filter == 2) {
        int x = (int)lround(fmax(px, 0)), y = (int)lround(fmax(py, 0));
        x = x > (int)c->w - 1 ? (int)c->w - 1 : x;
        y = y > (int)c->h - 1 ? (int)c->h - 1 : y;
        if (ref_code(c, x, y) != 0xFFFF) {
            for (k = 0; k < 3; k++)
                out[k] = img[3 * ((size_t)y * c->w + (size_t)x) + k];
            return 1;
        }
    }
    if (filter == 1) {
        int x0 = (int)floor(px), y0 = (int)floor(py), ok = 1, a, bb;
        double fx = px - x0, fy = py - y0, wx[4], wy[4], acc[3] = {0, 0, 0};
        for (j = 0; j < 4; j++) {
            /* Catmull-Rom weights for taps -1..2 */
            double t = j - 1 - fx, at = fabs(t);
            wx[j] = at < 1 ? 1.5 * at * at * at - 2.5 * at * at + 1
                  : at < 2 ? -0.5 * at * at * at + 2.5 * at * at - 4 * at + 2 : 0;
            t = j - 1 - fy, at = fabs(t);
            wy[j] = at < 1 ? 1.5 * at * at * at - 2.5 * at * at + 1
                  : at < 2 ? -0.5 * at * at * at + 2.5 * at * at - 4 * at + 2 : 0;
        }
        for (bb = 0; bb < 4 && ok; bb++)
            for (a = 0; a < 4 && ok; a++) {
                int x = x0 - 1 + a, y = y0 - 1 + bb;
                if (x < 0 || y < 0 || x >= (int)c->w || y >= (int)c->h ||
                    ref_code(c, x, y) == 0xFFFF) {
                    ok = 0;
                    break;
                }
                for (k = 0; k < 3; k++)
                    acc[k] += wx[a] * wy[bb] * img[3 * ((size_t)y * c->w + (size_t)x) + k];
            }
        if (ok) {
            memcpy(out, acc, sizeof acc);
            return 1;
        }
    }
    for (k = 0; k < 3; k++) {
        double a = 0;
        for (j = 0; j < n; j++)
            a += wt[j] * img[3 * ((size_t)ys[j] * c->w + xs[j]) + k];
        out[k] = a / ws;
    }
    return 1;
}

static int sample(const ref_cam *c, const uint8_t *img, double px, double py,
                  double out[3])
{
    return sample_f(c, img, px, py, out, 0);
}

static void to8(const double c[3], uint8_t o[3])
{
    int k;
    for (k = 0; k < 3; k++)
        o[k] = (uint8_t)lround(fmin(255, fmax(0, c[k])));
}

/* view ray of pixel (x, y) (unit) for view vp */
static void view_ray(const view_params *v, const double f[3], const double r[3],
                     const double u[3], uint32_t x, uint32_t y, double d[3])
{
    double t = tan(v->fov_deg * M_PI / 360), n;
    double sx = (2.0 * x + 1 - v->width) / v->height * t;
    double sy = (v->height - 2.0 * y - 1) / v->height * t;
    int k;
    for (k = 0; k < 3; k++)
        d[k] = f[k] + sx * r[k] + sy * u[k];
    n = sqrt(ref_dot(d, d));
    for (k = 0; k < 3; k++)
        d[k] /= n;
}

/* Direction d (world) from camera c's centre to its image position. */
static int dir_to_image(const ref_cam *c, const double d[3], double *px, double *py)
{
    double x[3], dist;
    int k;
    for (k = 0; k < 3; k++)
        x[k] = c->pos[k] + d[k];
    return ref_project(c, x, px, py, &dist);
}

static double psnr(const budget_acc *a) { return budget_psnr(a); }

/* band: 1 within 2 px (square) of a pixel whose 4-neighbour differs in
 * mask ma or in mask mb (N x N, 1 on the object) */
static void band_of(const uint8_t *ma, const uint8_t *mb, uint32_t N, uint8_t *band)
{
    static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    uint32_t x, y;
    memset(band, 0, (size_t)N * N);
    for (y = 0; y < N; y++)
        for (x = 0; x < N; x++) {
            size_t q = (size_t)y * N + x;
            int edge = 0, j, ax, ay;
            for (j = 0; j < 4; j++) {
                int xx = (int)x + dx[j], yy = (int)y + dy[j];
                size_t qq;
                if (xx < 0 || yy < 0 || xx >= (int)N || yy >= (int)N)
                    continue;
                qq = (size_t)yy * N + (size_t)xx;
                if (ma[q] != ma[qq] || mb[q] != mb[qq])
                    edge = 1;
            }
            if (!edge)
                continue;
            for (ay = -2; ay <= 2; ay++)
                for (ax = -2; ax <= 2; ax++) {
                    int xx = (int)x + ax, yy = (int)y + ay;
                    if (xx >= 0 && yy >= 0 && xx < (int)N && yy < (int)N)
                        band[(size_t)yy * N + (size_t)xx] = 1;
                }
        }
}

/* truth | view | 4x error | the truth camera warped | 4x error, as
 * DIR/camera-C.png */
static void sheet_a(const char *dir, uint32_t c, uint32_t W, const uint8_t *gtv,
                    const uint8_t *ren, const uint8_t *warp)
{
    size_t px = (size_t)W * W, j;
    uint8_t *e1 = malloc(3 * px), *e2 = malloc(3 * px), *sheet = NULL;
    const uint8_t *tiles[5];
    uint32_t sw, shh;
    char path[512], err[256];
    if (!e1 || !e2)
        goto done;
    for (j = 0; j < px; j++) {
        int k, bg = !memcmp(gtv + 3 * j, MAG, 3), br = !memcmp(ren + 3 * j, MAG, 3),
               bw = !memcmp(warp + 3 * j, MAG, 3);
        for (k = 0; k < 3; k++) {
            int g = bg ? 0 : gtv[3 * j + k], a = 4 * abs((br ? 0 : ren[3 * j + k]) - g),
                b = 4 * abs((bw ? 0 : warp[3 * j + k]) - g);
            e1[3 * j + k] = (uint8_t)(a > 255 ? 255 : a);
            e2[3 * j + k] = (uint8_t)(b > 255 ? 255 : b);
        }
    }
    tiles[0] = gtv, tiles[1] = ren, tiles[2] = e1, tiles[3] = warp, tiles[4] = e2;
    sheet = contact_sheet(tiles, 5, W, W, 5, 4, 255, &sw, &shh);
    snprintf(path, sizeof path, "%s/camera-%u.png", dir, c);
    if (sheet && png_write_rgb(path, sheet, sw, shh, err, sizeof err) != 0)
        fprintf(stderr, "view_diag: %s\n", err);
done:
    free(sheet), free(e1), free(e2);
}

/* ---- part A ---- */
static int part_a(budget *b, rt *t, ref_scene *s, const dopt *o)
{
    uint32_t c, W = b->cfg.size;
    size_t px = (size_t)W * W;
    uint8_t *relit = malloc(3 * px), *gtc = malloc(3 * px), *gtv = malloc(3 * px),
            *ren = malloc(3 * px);
    float *dc = malloc(px * sizeof(float)), *dv = malloc(px * sizeof(float)),
          *pv = malloc(3 * px * sizeof(float));
    /* [shift][what]: 0 ren-truth, 1 warp relit-truth, 2 warp truth-truth,
     * 3 ren-warp relit, 4/5 the warps with Catmull-Rom, 6 relit nearest */
    budget_acc cam = {0, 0}, A[2][7][2];
    uint8_t *ma = malloc(px), *mb = malloc(px), *band = malloc(px);
    uint8_t *wdump = o->sheets ? malloc(3 * px) : NULL;
    int sh, l;
    memset(A, 0, sizeof A);
    if (!relit || !gtc || !gtv || !ren || !dc || !dv || !pv)
        return -1;
    for (c = 0; c < s->n; c += b->every) {
        const ref_cam *rc = &s->cam[c];
        double e = rc->e;
        for (l = 0; l < o->lights; l++) {
            double lw[3];
            size_t q;
            budget_test_light(b->cap, b->cap_deg, l, lw);
            if (gt_camera(b, c, lw, gtc, dc) != 0 || relight_cam(t, rc, c, lw, relit) != 0)
                return -1;
            for (q = 0; q < px; q++)
                if (dc[q] > 0 && ref_code(rc, (int)(q % W), (int)(q / W)) != 0xFFFF)
                    acc_px(&cam, relit + 3 * q, gtc + 3 * q);
            for (sh = 0; sh < 2; sh++) {
                view_params vp;
                double a = sh ? 2 * e / W : 0, f[3], r[3], u[3];
                uint32_t x, y;
                int k;
                view_params_default(&vp);
                for (k = 0; k < 3; k++) {
                    double fw = -cos(a) * rc->ax[2][k] + sin(a) * rc->ax[0][k];
                    vp.eye[k] = rc->pos[k] + rc->ax[2][k] * s->sphere * 0.0005;
                    vp.target[k] = vp.eye[k] + fw;
                    vp.up[k] = rc->ax[1][k];
                    vp.light[k] = lw[k];
                    vp.background[k] = MAG[k];
                }
                vp.fov_deg = 2 * atan(2 * e) * 180 / M_PI;
                vp.width = vp.height = W;
                if (gt_view(b, &vp, gtv, dv, pv) != 0 || rt_view(t, &vp, ren) != 0)
                    return -1;
                ref_view_frame(&vp, f, r, u);
                for (q = 0; q < px; q++) {
                    ma[q] = dv[q] > 0;
                    mb[q] = memcmp(ren + 3 * q, MAG, 3) != 0;
                }
                band_of(ma, mb, W, band);
                for (y = 0; y < W; y++)
                    for (x = 0; x < W; x++) {
                        double d[3], ix, iy, cr[3], ct[3], c2[3];
                        uint8_t wr[3], wt[3], w2[3];
                        int fl;
                        size_t qq = (size_t)y * W + x;
                        int rf = memcmp(ren + 3 * qq, MAG, 3) != 0, tf = dv[qq] > 0;
                        int okr = 0, okt = 0;
                        view_ray(&vp, f, r, u, x, y, d);
                        if (dir_to_image(rc, d, &ix, &iy)) {
                            okr = sample(rc, relit, ix, iy, cr);
                            okt = sample(rc, gtc, ix, iy, ct);
                        }
                        if (okr)
                            to8(cr, wr);
                        else
                            memcpy(wr, MAG, 3);
                        if (okt)
                            to8(ct, wt);
                        else
                            memcpy(wt, MAG, 3);
                        if (wdump)
                            memcpy(wdump + 3 * qq, wt, 3);
                        if (rf || tf)
                            acc_px(&A[sh][0][band[qq]], ren + 3 * qq, gtv + 3 * qq);
                        if (okr || tf)
                            acc_px(&A[sh][1][band[qq]], wr, gtv + 3 * qq);
                        if (okt || tf)
                            acc_px(&A[sh][2][band[qq]], wt, gtv + 3 * qq);
                        if (rf || okr)
                            acc_px(&A[sh][3][band[qq]], ren + 3 * qq, wr);
                        for (fl = 0; fl < 3; fl++) {
                            const uint8_t *im = fl == 1 ? gtc : relit;
                            int ok = okr && sample_f(rc, im, ix, iy, c2, fl == 2 ? 2 : 1);
                            if (ok)
                                to8(c2, w2);
                            else
                                memcpy(w2, MAG, 3);
                            if (ok || tf)
                                acc_px(&A[sh][fl == 0 ? 4 : fl == 1 ? 5 : 6][band[qq]], w2, gtv + 3 * qq);
                        }
                    }
                if (wdump && l == 0 && sh == 0)
                    sheet_a(o->sheets, c, W, gtv, ren, wdump);
            }
        }
    }
    printf("A. at acquisition cameras (every %u of %u, %d test lights), PSNR dB:\n",
           b->every, s->n, o->lights);
    printf("  camera relit vs its parabolic truth (ceiling)   %6.2f\n", psnr(&cam));
    printf("  against the perspective truth of the view; the camera warped "
           "into it bilinear (bil), Catmull-Rom (CR), nearest (nn); all pixels, "
           "then the interior (the 2 px band of the truth's and the view's "
           "outlines left out), the band, the band's share of the squared error\n");
    printf("  %-16s %10s %10s %10s %10s %10s %10s %13s\n", "view", "the view",
           "relit bil", "relit CR", "relit nn", "truth bil", "truth CR",
           "view-relit bil");
    for (sh = 0; sh < 2; sh++) {
        static const int col[7] = {0, 1, 4, 6, 2, 5, 3};
        int part, j;
        for (part = 0; part < 4; part++) {
            printf("  %-16s", part == 0 ? (sh ? "+1/2 px" : "view@cam")
                              : part == 1 ? "  interior" : part == 2 ? "  band"
                              : "  band SE share");
            for (j = 0; j < 7; j++) {
                budget_acc *x = A[sh][col[j]], t = x[0];
                t.se += x[1].se;
                t.n += x[1].n;
                if (part == 3)
                    printf(" %*.1f%%", j == 6 ? 12 : 9, 100 * x[1].se / t.se);
                else
                    printf(" %*.2f", j == 6 ? 13 : 10,
                           psnr(part == 0 ? &t : part == 1 ? &x[0] : &x[1]));
            }
            printf("\n");
        }
    }
    free(ma), free(mb), free(band), free(wdump);
    free(relit), free(gtc), free(gtv), free(ren), free(dc), free(dv), free(pv);
    return 0;
}

/* ---- part B ---- */

enum { C_BAND, C_AGREE, C_DIS, C_N };
enum { O_REN, O_EQ9, O_MAIN, O_BEST, O_ANG, O_ULR, O_N };

static int part_b(budget *b, rt *t, ref_scene *s, const dopt *o)
{
    static const char *cn[C_N] = {"band (2 px)", "agree", "disagree"};
    uint32_t N = (uint32_t)o->out, x, y, i, ncam = s->n;
    size_t px = (size_t)N * N, cpx = (size_t)s->cam[0].w * s->cam[0].h;
    uint8_t *gt = malloc(3 * px), *ren = malloc(3 * px), *orc = malloc(3 * px),
            *relit = malloc(3 * cpx * ncam), *band = malloc(px), *mt = malloc(px),
            *mr = malloc(px), *de = malloc(px), *dedge = malloc(px);
    float *dist = malloc(px * sizeof(float)), *pos = malloc(3 * px * sizeof(float));
    budget_acc all = {0, 0}, E[C_N][O_N], dren = {0, 0}, bs[3], DE[2][2];
    double cnt[C_N] = {0, 0, 0};
    double tol = s->object / 32 + 64 / 65536.0, fl = BLEND_FLOOR / 16384.0;
    int v, cat, m;
    memset(E, 0, sizeof E);
    memset(bs, 0, sizeof bs);
    memset(DE, 0, sizeof DE);
    if (!gt || !ren || !orc || !relit || !band || !dist || !pos || !mt || !mr || !de || !dedge)
        return -1;
    for (v = 0; v < o->views; v++) {
        view_params vp;
        double f[3], r[3], u[3];
        int k;
        { /* mesh_view_quality.sh's spirals */
            double z = 0.6 * (1 - 2 * (v + 0.5) / o->views), rr = sqrt(1 - z * z),
                   a = v * 2.39996323 + 0.3;
            view_params_default(&vp);
            vp.eye[0] = 4.2 * rr * cos(a);
            vp.eye[1] = 4.2 * z;
            vp.eye[2] = 4.2 * rr * sin(a);
            z = 1 - 2 * (v + 0.5) / o->views;
            rr = sqrt(1 - z * z);
            a = v * 2.39996323 + 1.9;
            vp.light[0] = rr * cos(a);
            vp.light[1] = z;
            vp.light[2] = rr * sin(a);
            /* as the script's printf("%.5f") */
            for (k = 0; k < 3; k++) {
                vp.eye[k] = round(vp.eye[k] * 1e5) / 1e5;
                vp.light[k] = round(vp.light[k] * 1e5) / 1e5;
                vp.target[k] = 0;
                vp.background[k] = MAG[k];
            }
            vp.up[0] = 0, vp.up[1] = 1, vp.up[2] = 0;
            vp.fov_deg = 30;
            vp.width = vp.height = N;
        }
        if (gt_view(b, &vp, gt, dist, pos) != 0 || rt_view(t, &vp, ren) != 0)
            return -1;
        {
            double lw[3], n = sqrt(ref_dot(vp.light, vp.light));
            for (k = 0; k < 3; k++)
                lw[k] = vp.light[k] / n;
            for (i = 0; i < ncam; i++)
                if (relight_cam(t, &s->cam[i], i, lw, relit + 3 * cpx * i) != 0)
                    return -1;
        }
        for (i = 0; i < px; i++) {
            mt[i] = dist[i] > 0;
            mr[i] = memcmp(ren + 3 * i, MAG, 3) != 0;
        }
        band_of(mt, mr, N, band);
        /* the truth's inner depth edges: a 4-neighbour on the object more
         * than 2% of the distance nearer or farther (self-occlusion),
         * dilated 2 px like the band */
        for (i = 0; i < px; i++) {
            uint32_t xx = (uint32_t)(i % N), yy = (uint32_t)(i / N);
            float dd = dist[i];
            de[i] = 0;
            if (!(dd > 0))
                continue;
            if ((xx + 1 < N && dist[i + 1] > 0 && fabsf(dist[i + 1] - dd) > 0.02f * dd) ||
                (yy + 1 < N && dist[i + N] > 0 && fabsf(dist[i + N] - dd) > 0.02f * dd))
                de[i] = 1;
        }
        band_of(de, de, N, dedge);
        ref_view_frame(&vp, f, r, u);
        for (y = 0; y < N; y++)
            for (x = 0; x < N; x++) {
                size_t q = (size_t)y * N + x;
                int rf = memcmp(ren + 3 * q, MAG, 3) != 0, tf = dist[q] > 0;
                double d[3], bw[3], X[3], col[3][3], acc[3] = {0, 0, 0}, ws = 0,
                       best = 1e30, cb[3] = {0, 0, 0}, lo[3], hi[3], af = 1e30;
                uint8_t o8[O_N][3];
                int tri, vis[3] = {0, 0, 0}, nvis = 0, mc = 0, bi = -1, ai = -1;
                double ang[3] = {9, 9, 9}, amin = 9;
                memcpy(orc + 3 * q, ren + 3 * q, 3); /* the band: the view's */
                if (!rf && !tf)
                    continue;
                acc_px(&all, ren + 3 * q, gt + 3 * q);
                if (band[q] || !rf || !tf) {
                    acc_px(&E[C_BAND][O_REN], ren + 3 * q, gt + 3 * q);
                    acc_px(&bs[!tf ? 1 : !rf ? 0 : 2], ren + 3 * q, gt + 3 * q);
                    cnt[C_BAND]++;
                    continue;
                }
                view_ray(&vp, f, r, u, x, y, d);
                tri = ref_find_triangle(s, vp.eye, d, bw);
                for (k = 0; k < 3; k++) {
                    X[k] = pos[(size_t)k * px + q]; /* 3 planes */
                    lo[k] = 1e9, hi[k] = -1e9;
                }
                if (tri >= 0) {
                    for (m = 1; m < 3; m++)
                        if (bw[m] > bw[mc])
                            mc = m;
                    for (m = 0; m < 3; m++) {
                        const ref_cam *c = &s->cam[s->tri[tri][m]];
                        double fo, ix, iy;
                        if (m != mc && bw[m] <= fl)
                            continue;
                        if (!ref_behind(c, X, &fo, &ix, &iy) ||
                            !sample(c, relit + 3 * cpx * s->tri[tri][m], ix, iy, col[m]))
                            continue;
                        if (fabs(fo) < af) {
                            af = fabs(fo);
                            memcpy(cb, col[m], sizeof cb);
                        }
                        if (fo > tol)
                            continue;
                        vis[m] = 1;
                        nvis++;
                        { /* the angle at X between the eye and the camera */
                            double a1[3], a2[3], n1, n2;
                            for (k = 0; k < 3; k++) {
                                a1[k] = vp.eye[k] - X[k];
                                a2[k] = c->pos[k] - X[k];
                            }
                            n1 = sqrt(ref_dot(a1, a1));
                            n2 = sqrt(ref_dot(a2, a2));
                            ang[m] = acos(fmin(1, fmax(-1, ref_dot(a1, a2) / (n1 * n2))));
                            if (ang[m] < amin)
                                amin = ang[m], ai = m;
                        }
                        {
                            double wb = bw[m] >= 2 * fl ? bw[m] : 2 * (bw[m] - fl), e = 0;
                            for (k = 0; k < 3; k++) {
                                acc[k] += wb * col[m][k];
                                lo[k] = fmin(lo[k], col[m][k]);
                                hi[k] = fmax(hi[k], col[m][k]);
                                e += (col[m][k] - gt[3 * q + k]) * (col[m][k] - gt[3 * q + k]);
                            }
                            ws += wb;
                            if (e < best)
                                best = e, bi = m;
                        }
                    }
                }
                cat = C_AGREE;
                for (k = 0; k < 3; k++)
                    if (nvis > 1 && hi[k] - lo[k] > o->agree)
                        cat = C_DIS;
                cnt[cat]++;
                memcpy(o8[O_REN], ren + 3 * q, 3);
                if (ws > 0) {
                    double c9[3];
                    for (k = 0; k < 3; k++)
                        c9[k] = acc[k] / ws;
                    to8(c9, o8[O_EQ9]);
                } else if (af < 1e30) {
                    to8(cb, o8[O_EQ9]);
                } else {
                    memcpy(o8[O_EQ9], ren + 3 * q, 3); /* no camera: the view */
                }
                if (tri >= 0 && vis[mc])
                    to8(col[mc], o8[O_MAIN]);
                else
                    memcpy(o8[O_MAIN], o8[O_EQ9], 3);
                if (bi >= 0)
                    to8(col[bi], o8[O_BEST]);
                else
                    memcpy(o8[O_BEST], o8[O_EQ9], 3);
                if (ai >= 0)
                    to8(col[ai], o8[O_ANG]);
                else
                    memcpy(o8[O_ANG], o8[O_EQ9], 3);
                { /* unstructured-lumigraph-like: (1 - a / a_max) over the
                   * visible cameras, a_max the largest of them (x1.01) */
                    double amax = 0, wsu = 0, cu[3] = {0, 0, 0};
                    for (m = 0; m < 3; m++)
                        if (vis[m])
                            amax = fmax(amax, ang[m]);
                    amax = amax * 1.01 + 1e-6;
                    for (m = 0; m < 3; m++)
                        if (vis[m]) {
                            double w = 1 - ang[m] / amax;
                            for (k = 0; k < 3; k++)
                                cu[k] += w * col[m][k];
                            wsu += w;
                        }
                    if (wsu > 0) {
                        for (k = 0; k < 3; k++)
                            cu[k] /= wsu;
                        to8(cu, o8[O_ULR]);
                    } else
                        memcpy(o8[O_ULR], o8[O_EQ9], 3);
                }
                for (m = 0; m < O_N; m++)
                    acc_px(&E[cat][m], o8[m], gt + 3 * q);
                acc_px(&dren, ren + 3 * q, o8[O_EQ9]);
                acc_px(&DE[dedge[q]][0], ren + 3 * q, gt + 3 * q);
                acc_px(&DE[dedge[q]][1], o8[O_EQ9], gt + 3 * q);
                memcpy(orc + 3 * q, o8[O_EQ9], 3);
            }
        if (o->sheets && v < 4) {
            const uint8_t *tiles[5];
            uint8_t *e1 = malloc(3 * px), *e2 = malloc(3 * px), *sheet;
            uint32_t sw, shh;
            char path[512], err[256];
            size_t j;
            for (j = 0; j < px; j++) {
                int kk, bg = !memcmp(gt + 3 * j, MAG, 3), br = !memcmp(ren + 3 * j, MAG, 3),
                        bo = !memcmp(orc + 3 * j, MAG, 3);
                for (kk = 0; kk < 3; kk++) {
                    int g = bg ? 0 : gt[3 * j + kk],
                        a = 4 * abs((br ? 0 : ren[3 * j + kk]) - g),
                        c2 = 4 * abs((bo ? 0 : orc[3 * j + kk]) - g);
                    e1[3 * j + kk] = (uint8_t)(a > 255 ? 255 : a);
                    e2[3 * j + kk] = (uint8_t)(c2 > 255 ? 255 : c2);
                }
            }
            tiles[0] = gt, tiles[1] = ren, tiles[2] = e1, tiles[3] = orc, tiles[4] = e2;
            sheet = contact_sheet(tiles, 5, N, N, 5, 4, 255, &sw, &shh);
            snprintf(path, sizeof path, "%s/view-%d.png", o->sheets, v);
            if (sheet && png_write_rgb(path, sheet, sw, shh, err, sizeof err) != 0)
                fprintf(stderr, "view_diag: %s\n", err);
            free(sheet), free(e1), free(e2);
        }
    }
    {
        double tot = 0;
        for (cat = 0; cat < C_N; cat++)
            tot += E[cat][O_REN].se;
        printf("B. %d novel views %ux%u: the view %.2f dB over %.0f px (either shows the object); "
               "cameras agree within %d levels\n",
               o->views, N, N, psnr(&all), all.n / 3, o->agree);
        printf("  %-12s %8s %7s %10s %10s %10s %10s %10s %10s\n", "pixels", "share px",
               "share SE", "view dB", "Eq9@true", "main@true", "best@true", "angle@true",
               "ULR@true");
        for (cat = 0; cat < C_N; cat++) {
            printf("  %-12s %7.1f%% %6.1f%% %10.2f", cn[cat], 100 * cnt[cat] * 3 / all.n,
                   100 * E[cat][O_REN].se / tot, psnr(&E[cat][O_REN]));
            if (cat == C_BAND)
                printf(" %10s %10s %10s %10s %10s\n", "-", "-", "-", "-", "-");
            else
                printf(" %10.2f %10.2f %10.2f %10.2f %10.2f\n", psnr(&E[cat][O_EQ9]),
                       psnr(&E[cat][O_MAIN]), psnr(&E[cat][O_BEST]),
                       psnr(&E[cat][O_ANG]), psnr(&E[cat][O_ULR]));
        }
        printf("  band: lost (truth only) %.0f px %.1f%% of the SE, halo (view only) %.0f px "
               "%.1f%%, both %.0f px %.1f%% (%.2f dB)\n", bs[0].n / 3, 100 * bs[0].se / tot,
               bs[1].n / 3, 100 * bs[1].se / tot, bs[2].n / 3, 100 * bs[2].se / tot,
               psnr(&bs[2]));
        {
            budget_acc in = {0, 0}, in9 = {0, 0};
            in.se = E[C_AGREE][O_REN].se + E[C_DIS][O_REN].se;
            in.n = E[C_AGREE][O_REN].n + E[C_DIS][O_REN].n;
            in9.se = E[C_AGREE][O_EQ9].se + E[C_DIS][O_EQ9].se;
            in9.n = in.n;
            printf("  interior: view %.2f dB, Eq.9 at the true point %.2f dB; view vs that "
                   "oracle %.2f dB (the depth search's share)\n",
                   psnr(&in), psnr(&in9), psnr(&dren));
            {
                budget_acc w = all;
                w.se = E[C_BAND][O_REN].se + in9.se;
                printf("  the view with the interior's colours from the oracle: %.2f dB\n",
                       psnr(&w));
            printf("  interior within 2 px of the truth's inner depth edges (2%% of the "
                   "distance): %.1f%% of the interior, view %.2f dB, Eq.9 at the true "
                   "point %.2f; elsewhere view %.2f, Eq.9 at the true point %.2f\n",
                   100 * DE[1][0].n / (DE[0][0].n + DE[1][0].n), psnr(&DE[1][0]),
                   psnr(&DE[1][1]), psnr(&DE[0][0]), psnr(&DE[0][1]));
            }
        }
    }
    free(gt), free(ren), free(orc), free(relit), free(band), free(dist), free(pos);
    free(mt), free(mr), free(de), free(dedge);
    return 0;
}

int main(int argc, char **argv)
{
    budget b;
    dopt o = {NULL, NULL, 20, 256, 4, 12, 2048};
    rt t;
    ref_scene s;
    if (budget_args(&b, "view_diag", argc, argv, extra, &o,
                    " --lf FILE [--views V] [--out N] [--test-lights L] [--agree T] "
                    "[--sheets DIR]") != 0 || !o.lf)
        return 2;
    if (b.every == 1)
        b.every = 6;
    if (rt_open(&t, o.lf) != 0) {
        fprintf(stderr, "view_diag: %s: cannot open as a light field\n", o.lf);
        return 1;
    }
    if (ref_load(&s, &t.dec) != 0)
        return 1;
    b.cfg.cameras = s.n;
    b.cfg.size = s.cam[0].w;
    /* the truth's shadow maps: render-mesh's 2048 unless told (the
     * acquisition's are the camera size, 256 at least) */
    b.cfg.gl.shadow_size = (uint32_t)o.shadow;
    if (budget_setup(&b) != 0 || budget_render_init(&b) != 0)
        return 1;
    { /* the rig must be the file's */
        uint32_t c;
        int k;
        double worst = 0;
        for (c = 0; c < s.n; c++)
            for (k = 0; k < 3; k++)
                worst = fmax(worst, fabs(b.rig.cams[c].position_q16[k] / 65536.0 - s.cam[c].pos[k]));
        if (worst > 1e-3) {
            fprintf(stderr, "view_diag: the rig of --cameras %u --size %u is not the file's (%g)\n",
                    s.n, b.cfg.size, worst);
            return 1;
        }
    }
    printf("view_diag %s: %s, %u cameras %ux%u\n",
           b.src.mesh_path ? b.src.mesh_path : "builtin", o.lf, s.n, s.cam[0].w, s.cam[0].h);
    if (o.lights > 0 && part_a(&b, &t, &s, &o) != 0)
        return 1;
    if (o.views > 0 && part_b(&b, &t, &s, &o) != 0)
        return 1;
    ref_free(&s);
    budget_free(&b);
    return 0;
}
