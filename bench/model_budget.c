/*
 * model_budget.c - issue 14's split of the remaining error at the
 * acquisition cameras: per-pixel models beyond the paper's, in double
 * precision (no quantisation), relit at novel lights against the 3D PTM
 * renderer's own render of that very parabolic camera (what
 * `ptlf render-mesh` draws), so the choice of model is measured.
 *
 * Per camera the renderer gives, besides the luminance under the
 * acquisition lights (the fit's samples): the shading normal (the horizon)
 * and the luminance with and without shadow maps under a dense icosphere
 * of world directions (642 by default) and under the test lights. Their
 * ratio is the cast-shadow visibility of the renderer itself (its shadow
 * map with 2x2 PCF); where the unshadowed luminance is ~0 it is undefined
 * (the output is 0 there anyway).
 *
 * Models (rows):
 *   paper        the runtime relighting `ptlf encode`'s file (quantised)
 *   q9 sphere    9-term quadratic (SH bands 0-2) on all samples, no cut
 *   q9 horizon   the same on the samples with n.l > 0, cut at n.l <= 0
 *   q9 lit ...   fitted on the lit samples only (n.l > 0 and visible at
 *                that acquisition light), cut at the horizon, times a
 *                visibility held as
 *       x true       the renderer's visibility at the test light (bound)
 *       x bits162    1 bit per level-2 icosphere direction (162 bits),
 *                    interpolated over its triangle
 *       x horizon16  elevation threshold per 16 azimuth sectors about
 *                    the normal, interpolated between sector centres
 *       x poly9/16   sign of a polynomial of 9 (SH 0-2) or 16 (SH 0-3)
 *                    terms in the light direction, least squares on
 *                    2v - 1 over the dense directions; "soft" is
 *                    clamp(0.5 + p/2), "hard" is p > 0
 *   q9 noshadow  q9 horizon fitted to and scored against the render
 *                without shadows: what is left without cast shadows
 *                (horizon fade, highlights)
 *
 * PSNR of RGB bytes over the foreground (the renderer's distance) at the
 * 20 test lights of bench-mesh-budget. Usage as mesh_budget (the options
 * and set-up of budget_common.h), plus --dense-level L (2..4, default 3).
 * The quadratic fits are the encoder's (model_fit.h: the QUAD9 basis, the
 * lit samples, its ridge); `bench-mesh-budget` scores the quad9 file the
 * encoder writes from them.
 */
#include <lapacke.h>

#include "budget_common.h"
#include "gl_ptm.h"
#include "icosphere.h"
#include "model_fit.h"

#define NTEST BUDGET_NTEST
#define KMAX 16
#define SECT 16

enum {
    M_PAPER,
    M_Q9S,
    M_Q9H,
    M_TRUE,
    M_BITS,
    M_BITSD,
    M_HOR,
    M_P9S,
    M_P9H,
    M_P16S,
    M_P16H,
    M_NOSH,
    M_C16T,
    M_C16B,
    M_HALF,
    M_QUART,
    M_COUNT
};
static const char *mname[M_COUNT] = {
    "paper (runtime, quantised)", "q9 sphere",           "q9 horizon",
    "q9 lit x true visibility",   "q9 lit x bits162",    "q9 lit x bits (dense set)", "q9 lit x horizon16",
    "q9 lit x poly9 soft",        "q9 lit x poly9 hard", "q9 lit x poly16 soft",
    "q9 lit x poly16 hard",       "q9 noshadow (no cast shadows)",
    "c16 lit x true visibility",  "c16 lit x bits (dense set)",
    "q9 lit x dense bits, 2x2 px", "q9 lit x dense bits, 4x4 px"};

typedef budget_acc acc;
#define psnr budget_psnr

/* Real spherical-harmonic polynomials (unnormalised) of bands 0..3 at a
 * unit direction: 9 terms for bands 0-2 (the encoder's QUAD9), 16 for
 * 0-3. */
static void sh_basis(const double l[3], int k, double *b)
{
    double x = l[0], y = l[1], z = l[2];
    model_quad9(l, b);
    if (k > 9) {
        b[9] = y * (3 * x * x - y * y);
        b[10] = x * y * z;
        b[11] = y * (5 * z * z - 1);
        b[12] = z * (5 * z * z - 3);
        b[13] = x * (5 * z * z - 1);
        b[14] = z * (x * x - y * y);
        b[15] = x * (x * x - 3 * y * y);
    }
}

typedef struct lsq {
    int k;
    double g[KMAX][KMAX], r[KMAX];
    double m;
} lsq;

static void lsq_init(lsq *q, int k)
{
    memset(q, 0, sizeof *q);
    q->k = k;
}

static void lsq_add(lsq *q, const double *b, double y)
{
    int i, j;
    for (i = 0; i < q->k; i++) {
        for (j = i; j < q->k; j++)
            q->g[i][j] += b[i] * b[j];
        q->r[i] += b[i] * y;
    }
    q->m += 1;
}

/* Solve (G + ridge) c = r (LAPACKE, Cholesky); 0 or -1. */
static int lsq_solve(lsq *q, double ridge, double *c)
{
    double a[KMAX * KMAX];
    int i, j, k = q->k;
    double tr = 0;
    for (i = 0; i < k; i++)
        tr += q->g[i][i];
    ridge *= tr > 0 ? tr / k : 1;
    for (i = 0; i < k; i++) {
        c[i] = q->r[i];
        for (j = 0; j < k; j++) /* upper triangle, column-major */
            a[i + j * k] = j >= i ? q->g[i][j] + (i == j ? ridge + 1e-12 : 0) : 0;
    }
    return LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', k, 1, a, k, c, k) == 0 ? 0 : -1;
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The encoder's fit of one pixel (model_fit.h) with luminances y at the
 * fit's lights, visibilities vis (NULL: all 1), normal n (NULL: none). */
static void q9_fit(const model_fit *f, const double *y, const float *vis,
                   const double *n, double *c)
{
    if (model_fit_pixel(f, y, vis, n, c) < 0)
        memset(c, 0, MODEL_K * sizeof *c);
}

static double eval(const double *c, int k, const double l[3])
{
    double b[KMAX], s = 0;
    int i;
    sh_basis(l, k, b);
    for (i = 0; i < k; i++)
        s += c[i] * b[i];
    return s;
}

/* The renderer's visibility from shadowed / unshadowed luminance; -1 where
 * undefined. */
static double visib(float ls, float ln)
{
    double v;
    if (ln < 1e-3f)
        return -1;
    v = (double)ls / ln;
    return v < 0 ? 0 : (v > 1 ? 1 : v);
}

static uint8_t to8(double v)
{
    v = 255 * v;
    return (uint8_t)(v <= 0 ? 0 : (v >= 255 ? 255 : floor(v + 0.5)));
}

/* Tangent frame about n: azimuth and elevation of l. */
static void az_el(const double n[3], const double l[3], double *az, double *el)
{
    double a[3] = {0, 1, 0}, t[3], b[3], s, ln = dot3(l, n);
    if (fabs(n[1]) > 0.9) {
        a[0] = 1;
        a[1] = 0;
    }
    t[0] = a[1] * n[2] - a[2] * n[1];
    t[1] = a[2] * n[0] - a[0] * n[2];
    t[2] = a[0] * n[1] - a[1] * n[0];
    s = sqrt(dot3(t, t));
    t[0] /= s;
    t[1] /= s;
    t[2] /= s;
    b[0] = n[1] * t[2] - n[2] * t[1];
    b[1] = n[2] * t[0] - n[0] * t[2];
    b[2] = n[0] * t[1] - n[1] * t[0];
    *az = atan2(dot3(l, b), dot3(l, t));
    if (*az < 0)
        *az += 2 * M_PI;
    *el = asin(ln > 1 ? 1 : (ln < -1 ? -1 : ln));
}

/* Spherical barycentric weights of l in the icosphere triangle holding it
 * (the first whose three planar weights are all >= 0). */
static void ico_weights(const icosphere *s, const double l[3], int v[3], double w[3])
{
    uint32_t t;
    for (t = 0; t < s->triangle_count; t++) {
        const double *a = s->v[s->tri[t][0]], *b = s->v[s->tri[t][1]],
                     *c = s->v[s->tri[t][2]];
        double m[3][3], det, x[3];
        int i;
        /* solve [a b c] x = l */
        for (i = 0; i < 3; i++) {
            m[i][0] = a[i];
            m[i][1] = b[i];
            m[i][2] = c[i];
        }
        det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
              m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
              m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        x[0] = (l[0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                m[0][1] * (l[1] * m[2][2] - m[1][2] * l[2]) +
                m[0][2] * (l[1] * m[2][1] - m[1][1] * l[2])) / det;
        x[1] = (m[0][0] * (l[1] * m[2][2] - m[1][2] * l[2]) -
                l[0] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                m[0][2] * (m[1][0] * l[2] - l[1] * m[2][0])) / det;
        x[2] = (m[0][0] * (m[1][1] * l[2] - l[1] * m[2][1]) -
                m[0][1] * (m[1][0] * l[2] - l[1] * m[2][0]) +
                l[0] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) / det;
        if (x[0] >= -1e-12 && x[1] >= -1e-12 && x[2] >= -1e-12) {
            double sum = x[0] + x[1] + x[2];
            for (i = 0; i < 3; i++) {
                v[i] = s->tri[t][i];
                w[i] = x[i] / sum;
            }
            return;
        }
    }
    v[0] = v[1] = v[2] = 0;
    w[0] = 1;
    w[1] = w[2] = 0;
}

/* The bit of direction e (world) shared by the s x s pixel block holding
 * pixel p: the majority of the block's foreground pixels that have e
 * above their own horizon (world normals nrm) and a defined visibility;
 * 1 (lit) when there are none, as a pixel's own bits below its horizon.
 * What a VISB plane at 1/s of the camera's resolution would hold. */
static double block_bit(const float *ls, const float *ln, const float *dist,
                        const float *nrm, size_t px, uint32_t w, uint32_t h,
                        size_t p, uint32_t j, const double e[3], int s)
{
    uint32_t x0 = (uint32_t)(p % w) / (uint32_t)s * (uint32_t)s,
             y0 = (uint32_t)(p / w) / (uint32_t)s * (uint32_t)s, x, y;
    int lit = 0, tot = 0;
    for (y = y0; y < y0 + (uint32_t)s && y < h; y++)
        for (x = x0; x < x0 + (uint32_t)s && x < w; x++) {
            size_t q = (size_t)y * w + x;
            double vv, nd;
            if (dist[q] <= 0)
                continue;
            nd = nrm[q] * e[0] + nrm[px + q] * e[1] + nrm[2 * px + q] * e[2];
            vv = visib(ls[(size_t)j * px + q], ln[(size_t)j * px + q]);
            if (vv < 0 || nd <= 0)
                continue;
            tot++;
            lit += vv > 0.5;
        }
    return tot == 0 || 2 * lit >= tot ? 1 : 0;
}

static void die(const char *what)
{
    fprintf(stderr, "model_budget: %s\n", what);
    exit(1);
}

static int dense_level = 3;

static int extra(int argc, char **argv, int *a, void *user)
{
    (void)user;
    if (*a + 1 < argc && !strcmp(argv[*a], "--dense-level")) {
        dense_level = atoi(argv[++*a]);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    budget bg;
    budget_lf lf;
    model_config paper;
    gl_ptm_options gon;
    gl_ptm *gn;
    model_fit fit;
    icosphere dense, bits;
    char err[2048];
    uint8_t *relit;
    float *dist, *chroma, *nrm, *ls, *ln;
    size_t px;
    acc res[M_COUNT], res_front[M_COUNT], res_back[M_COUNT];
    uint32_t c, nl, nd, ntot, i;
    int dl, mi;
    double (*lw)[3], (*lc)[3], *ysamp, *nsamp;
    float *vsamp;
    acq_rig rig;
    acquire_config cfg;

    if (budget_args(&bg, "model_budget", argc, argv, extra, NULL,
                    " [--dense-level L]") != 0)
        return 2;
    dl = dense_level;
    if (dl < 2 || dl > 4 || icosphere_build(dl, &dense) != 0 ||
        icosphere_build(2, &bits) != 0)
        die("--dense-level: 2..4");
    if (budget_setup(&bg) != 0)
        return 1;
    model_config_default(&paper);
    paper.kind = MODEL_PAPER;
    if (budget_lf_make(&bg, &paper, &lf) != 0 || budget_render_init(&bg) != 0)
        return 1;
    rig = bg.rig;
    cfg = bg.cfg;
    if (model_fit_init(&fit, (const double(*)[3])rig.light, rig.light_count, err,
                       sizeof err) != 0)
        die(err);
    gon = bg.go;
    gon.shadows = 0;
    if (!(gn = gl_ptm_create(&bg.m, &bg.mat, &gon, err, sizeof err)))
        die(err);
    px = bg.px;
    nl = rig.light_count;
    nd = dense.vertex_count;
    ntot = nl + NTEST + nd; /* train, test, dense */
    relit = malloc(3 * px);
    dist = malloc(px * sizeof *dist);
    chroma = malloc(3 * px * sizeof *chroma);
    nrm = malloc(3 * px * sizeof *nrm);
    ls = malloc(ntot * px * sizeof *ls);
    ln = malloc(ntot * px * sizeof *ln);
    lw = malloc(ntot * sizeof *lw);
    lc = malloc(ntot * sizeof *lc);
    ysamp = malloc(nl * sizeof *ysamp);
    nsamp = malloc(nl * sizeof *nsamp);
    vsamp = malloc(nl * sizeof *vsamp);
    if (!relit || !dist || !chroma || !nrm || !ls || !ln || !lw || !lc ||
        !ysamp || !nsamp || !vsamp)
        die("out of memory");
    memset(res, 0, sizeof res);
    memset(res_front, 0, sizeof res_front);
    memset(res_back, 0, sizeof res_back);
    printf("model budget of %s (%s%s): %u cameras %ux%u (every %u), %u lights, "
           "%u dense directions\n",
           bg.src.mesh_path ? bg.src.mesh_path : "builtin",
           cfg.gl.shadows ? "shadows" : "no shadows",
           cfg.gl.specular ? ", specular" : ", no specular", cfg.cameras, cfg.size,
           cfg.size, bg.every, nl, nd);
    fflush(stdout);
    for (c = 0; c < rig.camera_count; c += bg.every) {
        gl_view v;
        uint32_t l, p;
        int k, tvi[NTEST][3], tdi[NTEST][3];
        double tvw[NTEST][3], tdw[NTEST][3];
        for (l = 0; l < ntot; l++) {
            if (l < nl)
                acq_rig_light_world(&rig, c, l, lw[l]);
            else if (l < nl + NTEST)
                budget_test_light(bg.cap, bg.cap_deg, (int)(l - nl), lw[l]);
            else
                memcpy(lw[l], dense.v[l - nl - NTEST], sizeof lw[l]);
            for (k = 0; k < 3; k++)
                lc[l][k] = dot3(lw[l], rig.frame[c][k + 1]);
        }
        for (l = 0; l < NTEST; l++)
            ico_weights(&bits, lw[nl + l], tvi[l], tvw[l]), ico_weights(&dense, lw[nl + l], tdi[l], tdw[l]);
        acq_rig_view(&rig, c, &v);
        if (gl_ptm_set_view(bg.rs.gl, &v, err, sizeof err) != 0 ||
            gl_ptm_read_geometry(bg.rs.gl, dist, chroma, NULL, err, sizeof err) != 0 ||
            gl_ptm_read_normal(bg.rs.gl, nrm, err, sizeof err) != 0 ||
            gl_ptm_luminance(bg.rs.gl, (const double(*)[3])lw, ntot, ls, err, sizeof err) != 0 ||
            gl_ptm_set_view(gn, &v, err, sizeof err) != 0 ||
            gl_ptm_luminance(gn, (const double(*)[3])lw, ntot, ln, err, sizeof err) != 0)
            die(err);
        /* the paper model through the runtime */
        for (l = nl; l < nl + NTEST; l++) {
            const uint8_t *depth;
            if (budget_lf_relight(&lf, c, lc[l], relit, &depth) != 0)
                die("relight fails");
            for (p = 0; p < px; p++) {
                acc *fb = lc[l][2] > 0 ? res_front : res_back;
                if (dist[p] <= 0)
                    continue;
                for (k = 0; k < 3; k++) {
                    double e = (double)relit[3 * p + k] -
                               to8((double)ls[l * px + p] * chroma[k * px + p]);
                    res[M_PAPER].se += e * e;
                    fb[M_PAPER].se += e * e;
                }
                res[M_PAPER].n += 3;
                fb[M_PAPER].n += 3;
            }
        }
        for (p = 0; p < px; p++) {
            double n[3], cs[KMAX], ch[KMAX], cl[KMAX], cn[KMAX], c9[KMAX], c16[KMAX], c16l[KMAX];
            double thr[SECT], bitv[200];
            lsq q9, q16;
            double b[KMAX], nn;
            int s;
            if (dist[p] <= 0)
                continue;
            for (k = 0; k < 3; k++)
                n[k] = nrm[0 * px + p] * rig.frame[c][k + 1][0] +
                       nrm[1 * px + p] * rig.frame[c][k + 1][1] +
                       nrm[2 * px + p] * rig.frame[c][k + 1][2];
            nn = sqrt(dot3(n, n));
            for (k = 0; k < 3; k++)
                n[k] /= nn > 0 ? nn : 1;
            for (l = 0; l < nl; l++) {
                double vv = visib(ls[l * px + p], ln[l * px + p]);
                ysamp[l] = ls[l * px + p];
                nsamp[l] = ln[l * px + p];
                vsamp[l] = vv < 0 ? 1.0f : (float)vv; /* undefined: dark anyway */
            }
            q9_fit(&fit, ysamp, NULL, NULL, cs);
            q9_fit(&fit, ysamp, NULL, n, ch);
            q9_fit(&fit, ysamp, vsamp, n, cl);
            q9_fit(&fit, nsamp, NULL, n, cn);
            {
                /* SH bands 0-3 on the lit samples (as model_fit: above the
                 * horizon, visibility > 1/2, divided by it) */
                lsq q;
                double bb[KMAX];
                lsq_init(&q, 16);
                for (l = 0; l < nl; l++) {
                    if (dot3(n, lc[l]) <= 0 || vsamp[l] <= 0.5f)
                        continue;
                    sh_basis(lc[l], 16, bb);
                    lsq_add(&q, bb, ysamp[l] / vsamp[l]);
                }
                memset(c16l, 0, sizeof c16l);
                if (q.m > 0 && lsq_solve(&q, q.m >= 24 ? 1e-3 : 0.1, c16l) != 0)
                    memset(c16l, 0, sizeof c16l);
            }
            /* visibility from the dense directions above the horizon */
            lsq_init(&q9, 9);
            lsq_init(&q16, 16);
            {
                double el[SECT][64], vs[SECT][64];
                int cnt[SECT];
                memset(cnt, 0, sizeof cnt);
                for (l = nl + NTEST; l < ntot; l++) {
                    double vv = visib(ls[l * px + p], ln[l * px + p]), az, e;
                    if (vv < 0 || dot3(n, lc[l]) <= 0)
                        continue;
                    sh_basis(lc[l], 16, b);
                    lsq_add(&q9, b, 2 * vv - 1);
                    lsq_add(&q16, b, 2 * vv - 1);
                    az_el(n, lc[l], &az, &e);
                    s = (int)(az / (2 * M_PI / SECT)) % SECT;
                    if (cnt[s] < 64) {
                        el[s][cnt[s]] = e;
                        vs[s][cnt[s]++] = vv;
                    }
                }
                for (s = 0; s < SECT; s++) {
                    /* threshold minimising sum |[e > t] - v| */
                    double best = 1e30, bt = 0;
                    int j, q;
                    for (j = -1; j < cnt[s]; j++) {
                        double t = j < 0 ? 0 : el[s][j], cost = 0;
                        for (q = 0; q < cnt[s]; q++)
                            cost += fabs((el[s][q] > t ? 1.0 : 0.0) - vs[s][q]);
                        if (cost < best - 1e-12) {
                            best = cost;
                            bt = t;
                        }
                    }
                    thr[s] = bt;
                }
            }
            memset(c9, 0, sizeof c9);
            memset(c16, 0, sizeof c16);
            c9[0] = c16[0] = 1;
            if (q9.m > 0) {
                lsq_solve(&q9, 1e-3, c9);
                lsq_solve(&q16, 1e-3, c16);
            }
            for (i = 0; i < bits.vertex_count; i++) {
                /* the bit of direction i (world; into the camera frame) */
                double d[3], vv;
                uint32_t bestj;
                for (k = 0; k < 3; k++)
                    d[k] = dot3(bits.v[i], rig.frame[c][k + 1]);
                /* level 2's vertices are level L's first (icosphere.h) */
                bestj = i;
                vv = visib(ls[(nl + NTEST + bestj) * px + p], ln[(nl + NTEST + bestj) * px + p]);
                bitv[i] = vv < 0 || dot3(n, d) <= 0 ? 1 : (vv > 0.5 ? 1 : 0);
            }
            for (l = nl; l < nl + NTEST; l++) {
                double pred[M_COUNT], nl_ = dot3(n, lc[l]), vt, az, e, vq;
                double truth = ls[l * px + p], truth_n = ln[l * px + p];
                int vi[3];
                double vw[3];
                vt = visib(ls[l * px + p], ln[l * px + p]);
                if (vt < 0)
                    vt = 1;
                pred[M_Q9S] = eval(cs, 9, lc[l]);
                pred[M_Q9H] = nl_ > 0 ? eval(ch, 9, lc[l]) : 0;
                pred[M_NOSH] = nl_ > 0 ? eval(cn, 9, lc[l]) : 0;
                {
                    double q = nl_ > 0 ? eval(cl, 9, lc[l]) : 0, t, f;
                    pred[M_TRUE] = q * vt;
                    memcpy(vi, tvi[l - nl], sizeof vi);
                    memcpy(vw, tvw[l - nl], sizeof vw);
                    pred[M_BITS] = q * (vw[0] * bitv[vi[0]] + vw[1] * bitv[vi[1]] +
                                        vw[2] * bitv[vi[2]]);
                    {
                        double sum = 0;
                        for (k = 0; k < 3; k++) {
                            uint32_t j = nl + NTEST + (uint32_t)tdi[l - nl][k];
                            double vv = visib(ls[j * px + p], ln[j * px + p]);
                            sum += tdw[l - nl][k] *
                                   (vv < 0 || dot3(n, lc[j]) <= 0 ? 1 : (vv > 0.5 ? 1 : 0));
                        }
                        pred[M_BITSD] = q * sum;
                        {
                            double sh = 0, sq = 0;
                            for (k = 0; k < 3; k++) {
                                uint32_t j = nl + NTEST + (uint32_t)tdi[l - nl][k];
                                const double *e = dense.v[tdi[l - nl][k]];
                                sh += tdw[l - nl][k] * block_bit(ls, ln, dist, nrm, px, cfg.size, cfg.size, p, j, e, 2);
                                sq += tdw[l - nl][k] * block_bit(ls, ln, dist, nrm, px, cfg.size, cfg.size, p, j, e, 4);
                            }
                            pred[M_HALF] = q * sh;
                            pred[M_QUART] = q * sq;
                        }
                        double q16 = nl_ > 0 ? eval(c16l, 16, lc[l]) : 0;
                        pred[M_C16B] = q16 * sum;
                        pred[M_C16T] = q16 * vt;
                    }
                    az_el(n, lc[l], &az, &e);
                    t = az / (2 * M_PI / SECT) - 0.5;
                    s = (int)floor(t);
                    f = t - s;
                    t = (1 - f) * thr[(s + SECT) % SECT] + f * thr[(s + 1) % SECT];
                    pred[M_HOR] = e > t ? q : 0;
                    vq = eval(c9, 9, lc[l]);
                    pred[M_P9S] = q * fmin(1, fmax(0, 0.5 + 0.5 * vq));
                    pred[M_P9H] = vq > 0 ? q : 0;
                    vq = eval(c16, 16, lc[l]);
                    pred[M_P16S] = q * fmin(1, fmax(0, 0.5 + 0.5 * vq));
                    pred[M_P16H] = vq > 0 ? q : 0;
                }
                for (mi = 1; mi < M_COUNT; mi++) {
                    acc *fb = lc[l][2] > 0 ? res_front : res_back;
                    double tr = mi == M_NOSH ? truth_n : truth;
                    for (k = 0; k < 3; k++) {
                        double ch_ = chroma[k * px + p],
                               e2 = (double)to8(pred[mi] * ch_) - to8(tr * ch_);
                        res[mi].se += e2 * e2;
                        fb[mi].se += e2 * e2;
                    }
                    res[mi].n += 3;
                    fb[mi].n += 3;
                }
            }
        }
        fprintf(stderr, "camera %u done\n", c);
    }
    printf("  %-32s %10s %10s %10s\n", "model (test lights)", "all", "front", "back");
    for (mi = 0; mi < M_COUNT; mi++)
        printf("  %-32s %7.2f dB %7.2f dB %7.2f dB\n", mname[mi], psnr(&res[mi]),
               psnr(&res_front[mi]), psnr(&res_back[mi]));
    gl_ptm_destroy(gn);
    icosphere_free(&dense);
    icosphere_free(&bits);
    model_fit_free(&fit);
    budget_lf_free(&lf);
    free(ysamp);
    free(nsamp);
    free(vsamp);
    free(relit);
    free(dist);
    free(chroma);
    free(nrm);
    free(ls);
    free(ln);
    free(lw);
    free(lc);
    budget_free(&bg);
    return 0;
}
