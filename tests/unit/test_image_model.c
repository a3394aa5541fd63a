/*
 * test_image_model.c - spec 1.2 §16 (profile 4 IMAGE_MODEL) through the
 * public API, on files made in memory (p4_file.h):
 *
 * - a double-precision reference written from the spec's real-valued
 *   definitions, not from the runtime's integers: the unit light, the
 *   function columns of §16.5's tables (PTM6 and QUAD9 as their
 *   monomials), HSH with θ limited to min_lz and φ = atan2(ly, lx), RBF
 *   with exp() and openlime's 0.001 drop and renormalisation, BILINEAR
 *   as the octahedral grid turned by 45° interpolated bilinearly, the
 *   dequantised codes a_p = (s_p c + o_p) / 2^24, 255 x the value
 *   clamped (LUM: 255 Y C with Y <= 2048/255 and C <= 8). For random
 *   planes, scales and lights in every basis and layout the runtime must
 *   be within 1 LSB of round(reference) on >= 99.9 % of samples and never
 *   more than 2 LSB off; the figures are printed;
 * - §16.10's worked example exactly (e = 18, the three W, out_R = 247);
 * - strips and RGB565 against the whole image, a file read through a
 *   callback against the same file in memory;
 * - every new rule (R6, R12, R17, R26, R35 with the BTAB / CHRM presence
 *   rule, R36, R37) with its status;
 * - the encoder's ptlf_image_write (image_file.h): its file opens,
 *   verifies, and relights as the same model made by hand.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <unistd.h>

#include <cmocka.h>

#include "p4_image_src.h"
#include "image_file.h"

/* ---- the reference ---- */

static double clampd(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

/* The analytic basis functions at the unit light l (§16.5's function
 * columns; QUAD9 §15.5's, PTM6 §9.2's). */
static void ref_analytic(const p4_model *m, const double l[3], double f[16])
{
    double x = l[0], y = l[1], z = l[2], pi = acos(-1.0);
    switch (m->basis) {
    case PTLF_BASIS_QUAD9: {
        double v[9] = {1, x, y, z, x * y, y * z, z * x, x * x - y * y,
                       (3 * z * z - 1) / 2};
        memcpy(f, v, sizeof v);
        return;
    }
    case PTLF_BASIS_PTM6: {
        double v[6] = {x * x, y * y, x * y, x, y, 1};
        memcpy(f, v, sizeof v);
        return;
    }
    case PTLF_BASIS_SH: {
        double a = 1 / (2 * sqrt(pi));
        f[0] = a;
        f[1] = sqrt(3.0) * a * x;
        f[2] = sqrt(3.0) * a * z;
        f[3] = sqrt(3.0) * a * y;
        f[4] = sqrt(15.0) * a * x * y;
        f[5] = sqrt(15.0) * a * x * z;
        f[6] = sqrt(5.0) * a * (3 * z * z - 1);
        f[7] = sqrt(15.0) * a * y * z;
        f[8] = sqrt(15.0) / (4 * sqrt(pi)) * (y * y - x * x);
        return;
    }
    default: { /* HSH */
        double ct = z > m->minlz / 16384.0 ? z : m->minlz / 16384.0;
        double ph = (x == 0 && y == 0) ? 0 : atan2(y, x);
        double q = ct - ct * ct, sq = sqrt(q > 0 ? q : 0), d = 2 * ct - 1;
        double g = 5 * ct * ct - 5 * ct + 1;
        f[0] = 1 / sqrt(2 * pi);
        f[1] = sqrt(6 / pi) * cos(ph) * sq;
        f[2] = sqrt(3 / (2 * pi)) * d;
        f[3] = sqrt(6 / pi) * sin(ph) * sq;
        f[4] = sqrt(30 / pi) * cos(2 * ph) * (ct * ct - ct);
        f[5] = sqrt(30 / pi) * cos(ph) * d * sq;
        f[6] = sqrt(5 / (2 * pi)) * (6 * ct * ct - 6 * ct + 1);
        f[7] = sqrt(30 / pi) * sin(ph) * d * sq;
        f[8] = sqrt(30 / pi) * sin(2 * ph) * (ct * ct - ct);
        f[9] = 2 * sqrt(35 / pi) * cos(3 * ph) * pow(sq, 3);
        f[10] = sqrt(210 / pi) * cos(2 * ph) * d * (ct * ct - ct);
        f[11] = 2 * sqrt(21 / pi) * cos(ph) * sq * g;
        f[12] = sqrt(7 / (2 * pi)) *
                (20 * ct * ct * ct - 30 * ct * ct + 12 * ct - 1);
        f[13] = 2 * sqrt(21 / pi) * sin(ph) * sq * g;
        f[14] = sqrt(210 / pi) * sin(2 * ph) * d * (ct * ct - ct);
        f[15] = 2 * sqrt(35 / pi) * sin(3 * ph) * pow(sq, 3);
        return;
    }
    }
}

static double tval(const p4_model *m, uint32_t p, uint32_t n, uint32_t c)
{
    return m->vals[((size_t)p * m->N + n) * 3 + c] / 1048576.0;
}

/* The sampled bases: beta[p][c] for p = 0..k (0 the mean). */
static void ref_sampled(const p4_model *m, const double l[3],
                        double beta[49][3])
{
    uint32_t p, c, n;
    memset(beta, 0, 49 * sizeof beta[0]);
    if (m->basis == PTLF_BASIS_RBF) {
        /* sigma^2 = 2^16 / K, the width the file stores */
        double s2 = 65536.0 / m->K, x0 = INFINITY, S = 0, S2 = 0;
        double *w = malloc(m->N * sizeof *w);
        for (n = 0; n < m->N; n++) {
            double dx = l[0] - m->dirs[n][0] / 16384.0,
                   dy = l[1] - m->dirs[n][1] / 16384.0,
                   dz = l[2] - m->dirs[n][2] / 16384.0;
            w[n] = (dx * dx + dy * dy + dz * dz) / s2;
            if (w[n] < x0)
                x0 = w[n];
        }
        for (n = 0; n < m->N; n++) {
            w[n] = exp(-(w[n] - x0));
            S += w[n];
        }
        for (n = 0; n < m->N; n++) {
            if (w[n] > S / 1000)
                S2 += w[n];
            else
                w[n] = 0;
        }
        for (n = 0; n < m->N; n++)
            for (p = 0; p <= m->k; p++)
                for (c = 0; c < 3; c++)
                    beta[p][c] += w[n] / S2 * tval(m, p, n, c);
        free(w);
    } else {
        double a = fabs(l[0]) + fabs(l[1]) + fabs(l[2]), G1 = m->G - 1.0;
        double X = (l[0] + l[1] + a) * G1 / (2 * a),
               Y = (l[1] - l[0] + a) * G1 / (2 * a);
        uint32_t sx = (uint32_t)floor(X), sy = (uint32_t)floor(Y);
        double fx, fy;
        if (sx > m->G - 2)
            sx = m->G - 2;
        if (sy > m->G - 2)
            sy = m->G - 2;
        fx = X - sx;
        fy = Y - sy;
        for (p = 0; p <= m->k; p++)
            for (c = 0; c < 3; c++)
                beta[p][c] =
                    (1 - fx) * (1 - fy) * tval(m, p, sx + m->G * sy, c) +
                    fx * (1 - fy) * tval(m, p, sx + 1 + m->G * sy, c) +
                    (1 - fx) * fy * tval(m, p, sx + m->G * (sy + 1), c) +
                    fx * fy * tval(m, p, sx + 1 + m->G * (sy + 1), c);
    }
}

/* out[q][c] for every pixel, the unrounded reference. */
static void ref_image(const p4_model *m, const int32_t light[3], double *out)
{
    double n = sqrt((double)light[0] * light[0] +
                    (double)light[1] * light[1] +
                    (double)light[2] * light[2]);
    double l[3] = {light[0] / n, light[1] / n, light[2] / n}, f[16];
    double beta[49][3];
    size_t px = (size_t)m->w * m->h, q;
    uint32_t p, c;
    if (m->basis >= PTLF_BASIS_RBF)
        ref_sampled(m, l, beta);
    else
        ref_analytic(m, l, f);
    for (q = 0; q < px; q++) {
        double a[48];
        for (p = 0; p < m->P; p++)
            a[p] = (m->qs[p] * (double)m->lumq[p * px + q] + m->qo[p]) /
                   16777216.0;
        if (m->layout == PTLF_LAYOUT_LUM) {
            double lum = 0, Y;
            for (p = 0; p < m->P; p++)
                lum += f[p] * a[p];
            Y = clampd(255 * lum, 0, 2048);
            for (c = 0; c < 3; c++) {
                double C = clampd((m->qs[m->P + c] *
                                       (double)m->chroma[c * px + q] +
                                   m->qo[m->P + c]) / 16777216.0,
                                  0, 8);
                out[3 * q + c] = clampd(Y * C, 0, 255);
            }
        } else {
            for (c = 0; c < 3; c++) {
                double v = 0;
                if (m->layout == PTLF_LAYOUT_RGB) {
                    for (p = 0; p < m->k; p++)
                        v += f[p] * a[c * m->k + p];
                } else {
                    v = beta[0][c];
                    for (p = 0; p < m->P; p++)
                        v += beta[p + 1][c] * a[p];
                }
                out[3 * q + c] = clampd(255 * v, 0, 255);
            }
        }
    }
}

/* ---- the runtime through the public API ---- */

static void *open_mem(ptlf_decoder *d, const uint8_t *f, size_t size,
                      ptlf_status *st)
{
    void *ws;
    *st = p3_open(d, f, size, &ws);
    return ws;
}

static ptlf_status relight(ptlf_decoder *d, const int32_t light[3],
                           uint8_t *rgb, ptlf_relight_setup *s)
{
    ptlf_planes pl;
    ptlf_status st = ptlf_decode_camera(d, 0, &pl, NULL, 0, 0);
    if (st != PTLF_OK)
        return st;
    st = ptlf_relight_prepare_camera(d, 0, light, s);
    if (st != PTLF_OK)
        return st;
    return ptlf_relight_rows(s, &pl, 0, pl.height, PTLF_RGB888, rgb,
                             3 * (size_t)pl.width);
}

static void random_light(uint64_t *st, int32_t l[3], int lower)
{
    double v[3], n;
    do {
        v[0] = p4_uniform(st, -1, 1);
        v[1] = p4_uniform(st, -1, 1);
        v[2] = p4_uniform(st, lower ? -1 : 0, 1);
        n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    } while (n < 0.1 || n > 1);
    l[0] = (int32_t)lround(v[0] / n * 65536);
    l[1] = (int32_t)lround(v[1] / n * 65536);
    l[2] = (int32_t)lround(v[2] / n * 65536);
}

/* ---- §16.10 ---- */

static void test_worked_example(void **state)
{
    p4_model m;
    uint64_t st = 1;
    ptlf_decoder d;
    ptlf_relight_setup s;
    uint8_t *f, rgb[3];
    size_t size;
    int32_t light[3] = {0, 0, 1};
    void *ws;
    ptlf_status r;
    uint32_t i;
    (void)state;
    p4_random(&m, PTLF_BASIS_HSH, 9, PTLF_LAYOUT_RGB, 1, 1, 0, &st);
    m.minlz = 655;
    for (i = 0; i < 27; i++) {
        m.qs[i] = 65793;
        m.qo[i] = 0;
    }
    memset(m.lumq, 0, 27);
    for (i = 0; i < 3; i++) { /* G and B have R's codes */
        m.lumq[9 * i + 0] = 255;
        m.lumq[9 * i + 2] = 128;
        m.lumq[9 * i + 6] = 64;
    }
    p4_bytes(&m);
    f = p4_make(&m, &size);
    ws = open_mem(&d, f, size, &r);
    assert_int_equal(r, PTLF_OK);
    assert_int_equal(relight(&d, light, rgb, &s), PTLF_OK);
    assert_int_equal(s.shift_e, 18);
    assert_int_equal(s.ik[0], 0);
    assert_int_equal(s.iw[0], 1673280);
    assert_int_equal(s.iw[2], 2898240);
    assert_int_equal(s.iw[6], 3741568);
    assert_int_equal(s.iw[1], 0);
    assert_int_equal(rgb[0], 247);
    assert_int_equal(rgb[1], 247);
    assert_int_equal(rgb[2], 247);
    free(ws);
    free(f);
    p4_free(&m);
}

/* ---- the reference, every basis and layout ---- */

typedef struct acc_stats {
    uint64_t n, within1, over2, exact, inside;
    int maxd;
} acc_stats;

static void compare(const char *name, uint8_t basis, uint8_t k,
                    uint8_t layout, uint32_t nsamp, int lights, uint64_t seed,
                    acc_stats *all)
{
    acc_stats a = {0, 0, 0, 0, 0, 0};
    uint64_t st = seed;
    int t;
    for (t = 0; t < lights; t++) {
        p4_model m;
        ptlf_decoder d;
        ptlf_relight_setup s;
        uint8_t *f, *rgb;
        double *ref;
        size_t size, q, px;
        int32_t light[3];
        void *ws;
        ptlf_status r;
        p4_random(&m, basis, k, layout, 23, 7, nsamp, &st);
        px = (size_t)m.w * m.h;
        f = p4_make(&m, &size);
        ws = open_mem(&d, f, size, &r);
        assert_int_equal(r, PTLF_OK);
        random_light(&st, light,
                     basis == PTLF_BASIS_SH || basis == PTLF_BASIS_QUAD9 ||
                         basis == PTLF_BASIS_BILINEAR);
        rgb = malloc(3 * px);
        ref = malloc(3 * px * sizeof *ref);
        assert_int_equal(relight(&d, light, rgb, &s), PTLF_OK);
        ref_image(&m, light, ref);
        for (q = 0; q < 3 * px; q++) {
            int dlt = abs((int)rgb[q] - (int)lround(ref[q]));
            a.n++;
            a.within1 += dlt <= 1;
            a.over2 += dlt > 2;
            a.exact += dlt == 0;
            a.inside += ref[q] > 0.5 && ref[q] < 254.5; /* not clamped */
            if (dlt > a.maxd)
                a.maxd = dlt;
        }
        free(rgb);
        free(ref);
        free(ws);
        free(f);
        p4_free(&m);
    }
    printf("  %-23s %7llu samples (%.1f%% unclamped): %.2f%% exact, "
           "%.4f%% within 1 LSB, max %d LSB\n",
           name, (unsigned long long)a.n, 100.0 * (double)a.inside / (double)a.n,
           100.0 * (double)a.exact / (double)a.n,
           100.0 * (double)a.within1 / (double)a.n, a.maxd);
    all->n += a.n;
    all->exact += a.exact;
    all->inside += a.inside;
    all->within1 += a.within1;
    all->over2 += a.over2;
    if (a.maxd > all->maxd)
        all->maxd = a.maxd;
    assert_true((double)a.within1 >= 0.999 * (double)a.n);
    assert_true(a.over2 == 0);
}

static void test_against_reference(void **state)
{
    acc_stats all = {0, 0, 0, 0, 0, 0};
    (void)state;
    printf("profile 4 relight against the double-precision reference:\n");
    compare("QUAD9 LUM", PTLF_BASIS_QUAD9, 9, PTLF_LAYOUT_LUM, 0, 60, 11, &all);
    compare("QUAD9 RGB", PTLF_BASIS_QUAD9, 9, PTLF_LAYOUT_RGB, 0, 60, 12, &all);
    compare("PTM6 LUM", PTLF_BASIS_PTM6, 6, PTLF_LAYOUT_LUM, 0, 60, 13, &all);
    compare("PTM6 RGB", PTLF_BASIS_PTM6, 6, PTLF_LAYOUT_RGB, 0, 60, 14, &all);
    compare("HSH4 LUM", PTLF_BASIS_HSH, 4, PTLF_LAYOUT_LUM, 0, 60, 15, &all);
    compare("HSH4 RGB", PTLF_BASIS_HSH, 4, PTLF_LAYOUT_RGB, 0, 60, 16, &all);
    compare("HSH9 LUM", PTLF_BASIS_HSH, 9, PTLF_LAYOUT_LUM, 0, 60, 17, &all);
    compare("HSH9 RGB", PTLF_BASIS_HSH, 9, PTLF_LAYOUT_RGB, 0, 60, 18, &all);
    compare("HSH16 LUM", PTLF_BASIS_HSH, 16, PTLF_LAYOUT_LUM, 0, 60, 19, &all);
    compare("HSH16 RGB", PTLF_BASIS_HSH, 16, PTLF_LAYOUT_RGB, 0, 60, 20, &all);
    compare("SH4 LUM", PTLF_BASIS_SH, 4, PTLF_LAYOUT_LUM, 0, 60, 21, &all);
    compare("SH4 RGB", PTLF_BASIS_SH, 4, PTLF_LAYOUT_RGB, 0, 60, 22, &all);
    compare("SH9 LUM", PTLF_BASIS_SH, 9, PTLF_LAYOUT_LUM, 0, 60, 23, &all);
    compare("SH9 RGB", PTLF_BASIS_SH, 9, PTLF_LAYOUT_RGB, 0, 60, 24, &all);
    compare("RBF MRGB k=9 N=40", PTLF_BASIS_RBF, 9, PTLF_LAYOUT_MRGB, 40, 60,
            25, &all);
    compare("RBF MRGB k=27 N=60", PTLF_BASIS_RBF, 27, PTLF_LAYOUT_MRGB, 60, 40,
            26, &all);
    compare("RBF MRGB k=48 N=20", PTLF_BASIS_RBF, 48, PTLF_LAYOUT_MRGB, 20, 30,
            27, &all);
    compare("BILINEAR MRGB k=9 G=8", PTLF_BASIS_BILINEAR, 9, PTLF_LAYOUT_MRGB,
            8, 60, 28, &all);
    compare("BILINEAR MRGB k=1 G=2", PTLF_BASIS_BILINEAR, 1, PTLF_LAYOUT_MRGB,
            2, 60, 29, &all);
    compare("BILINEAR MRGB k=27 G=16", PTLF_BASIS_BILINEAR, 27,
            PTLF_LAYOUT_MRGB, 16, 40, 30, &all);
    printf("  %-23s %7llu samples (%.1f%% unclamped): %.2f%% exact, "
           "%.4f%% within 1 LSB, max %d LSB\n",
           "all", (unsigned long long)all.n,
           100.0 * (double)all.inside / (double)all.n,
           100.0 * (double)all.exact / (double)all.n,
           100.0 * (double)all.within1 / (double)all.n, all.maxd);
}

/* ---- strips, RGB565, a file read through a callback ---- */

typedef struct mem_src {
    const uint8_t *f;
    size_t n;
} mem_src;

static int mem_read(void *user, uint64_t off, void *dst, size_t len)
{
    const mem_src *m = user;
    if (off > m->n || len > m->n - off)
        return -1;
    memcpy(dst, m->f + off, len);
    return 0;
}

static void test_strips_565_reader(void **state)
{
    static const uint8_t bases[6][3] = {
        {PTLF_BASIS_HSH, 9, PTLF_LAYOUT_RGB}, {PTLF_BASIS_PTM6, 6, PTLF_LAYOUT_LUM},
        {PTLF_BASIS_SH, 9, PTLF_LAYOUT_RGB},  {PTLF_BASIS_RBF, 27, PTLF_LAYOUT_MRGB},
        {PTLF_BASIS_BILINEAR, 5, PTLF_LAYOUT_MRGB}, {PTLF_BASIS_QUAD9, 9, PTLF_LAYOUT_LUM}};
    uint64_t st = 99;
    int b;
    (void)state;
    for (b = 0; b < 6; b++) {
        p4_model m;
        ptlf_decoder d, d2;
        ptlf_relight_setup s, s2;
        ptlf_planes pl, pl2;
        ptlf_limits lim;
        uint8_t *f, *whole, *strip, *rd, *buf;
        uint16_t *v565;
        size_t size, px, q, bufn;
        uint32_t r0;
        int32_t light[3];
        void *ws, *ws2;
        mem_src src;
        ptlf_status r;
        p4_random(&m, bases[b][0], bases[b][1], bases[b][2], 70, 9,
                  bases[b][0] == PTLF_BASIS_RBF ? 33 : 5, &st);
        px = (size_t)m.w * m.h;
        f = p4_make(&m, &size);
        ws = open_mem(&d, f, size, &r);
        assert_int_equal(r, PTLF_OK);
        random_light(&st, light, 0);
        whole = malloc(3 * px);
        strip = malloc(3 * px);
        rd = malloc(3 * px);
        v565 = malloc(2 * px);
        assert_int_equal(relight(&d, light, whole, &s), PTLF_OK);
        assert_int_equal(ptlf_decode_camera(&d, 0, &pl, NULL, 0, 0), PTLF_OK);
        for (r0 = 0; r0 < m.h; r0 += 2) {
            uint32_t n = m.h - r0 < 2 ? m.h - r0 : 2;
            assert_int_equal(ptlf_relight_rows(&s, &pl, r0, n, PTLF_RGB888,
                                               strip + 3 * (size_t)r0 * m.w,
                                               3 * (size_t)m.w),
                             PTLF_OK);
        }
        assert_memory_equal(whole, strip, 3 * px);
        assert_int_equal(ptlf_relight_rows(&s, &pl, 0, m.h, PTLF_RGB565, v565,
                                           2 * (size_t)m.w),
                         PTLF_OK);
        for (q = 0; q < px; q++)
            assert_int_equal(v565[q],
                             (whole[3 * q] >> 3) << 11 |
                                 (whole[3 * q + 1] >> 2) << 5 |
                                 (whole[3 * q + 2] >> 3));
        /* the same file through a read callback */
        src.f = f;
        src.n = size;
        ptlf_limits_default(&lim);
        lim.use_zstd = 0;
        ws2 = aligned_alloc(64, (ptlf_workspace_size(&lim) + 63) & ~(size_t)63);
        assert_int_equal(ptlf_open_reader(&d2, mem_read, &src, size, &lim, ws2,
                                          ptlf_workspace_size(&lim)),
                         PTLF_OK);
        assert_int_equal(ptlf_camera_buffer_size(&d2, 0, &bufn), PTLF_OK);
        buf = malloc(bufn);
        assert_int_equal(ptlf_decode_camera(&d2, 0, &pl2, buf, bufn, 0),
                         PTLF_OK);
        assert_int_equal(ptlf_relight_prepare_camera(&d2, 0, light, &s2),
                         PTLF_OK);
        assert_memory_equal(&s, &s2, sizeof s);
        assert_int_equal(ptlf_relight_rows(&s2, &pl2, 0, m.h, PTLF_RGB888, rd,
                                           3 * (size_t)m.w),
                         PTLF_OK);
        assert_memory_equal(whole, rd, 3 * px);
        assert_int_equal(ptlf_verify(&d2), PTLF_OK);
        /* modes other than the default are the paper's */
        {
            ptlf_mode_params mp;
            ptlf_camera cam;
            ptlf_mode_defaults(&mp);
            mp.mode = PTLF_MODE_NORMALS;
            assert_int_equal(ptlf_get_camera(&d, 0, &cam), PTLF_OK);
            assert_int_equal(ptlf_relight_rows_mode(&s, &cam, &pl, &mp, 0, 1,
                                                    PTLF_RGB888, strip,
                                                    3 * (size_t)m.w),
                             PTLF_E_UNSUPPORTED);
        }
        free(buf);
        free(ws2);
        free(whole);
        free(strip);
        free(rd);
        free(v565);
        free(ws);
        free(f);
        p4_free(&m);
    }
}

/* ---- rules ---- */

typedef void (*mutate_fn)(p4_model *m, p4_list *l);

static ptlf_status open_mutated(uint8_t basis, uint8_t k, uint8_t layout,
                                mutate_fn fn)
{
    p4_model m;
    p4_list l;
    ptlf_decoder d;
    uint8_t *f;
    size_t size;
    uint64_t st = 5;
    void *ws;
    ptlf_status r;
    p4_random(&m, basis, k, layout, 4, 3, basis == PTLF_BASIS_RBF ? 6 : 3, &st);
    p4_list_of(&m, &l);
    if (fn)
        fn(&m, &l);
    f = p4_build_list(&l, &size);
    ws = open_mem(&d, f, size, &r);
    free(ws);
    free(f);
    p4_free(&m);
    return r;
}

static size_t find(const p4_list *l, uint32_t type)
{
    size_t i;
    for (i = 0; i < l->n; i++)
        if (l->ch[i].type == type)
            return i;
    return l->n;
}

static void drop(p4_list *l, uint32_t type)
{
    size_t i = find(l, type);
    memmove(l->ch + i, l->ch + i + 1, (l->n - i - 1) * sizeof l->ch[0]);
    l->n--;
}

static void insert(p4_list *l, size_t at, uint32_t type, uint32_t cam,
                   const uint8_t *data, size_t len)
{
    memmove(l->ch + at + 1, l->ch + at, (l->n - at) * sizeof l->ch[0]);
    l->ch[at].type = type;
    l->ch[at].camera = cam;
    l->ch[at].data = data;
    l->ch[at].len = len;
    l->n++;
}

static uint8_t scratch[4096];

static void m_flags(p4_model *m, p4_list *l) { (void)m; l->flags = 2; }
static void m_cams2(p4_model *m, p4_list *l) { (void)m; l->cameras = 2; }
static void m_topo(p4_model *m, p4_list *l)
{
    static uint8_t topo[10];
    (void)m;
    insert(l, 2, PTLF_CHUNK_TOPO, PTLF_GLOBAL, topo, sizeof topo);
}
static void m_quan(p4_model *m, p4_list *l)
{
    (void)m;
    insert(l, 3, PTLF_CHUNK_QUAN, PTLF_GLOBAL, scratch, 8);
}
static void m_no_qlin(p4_model *m, p4_list *l) { (void)m; drop(l, PTLF_CHUNK_QLIN); }
static void m_no_modl(p4_model *m, p4_list *l) { (void)m; drop(l, PTLF_CHUNK_MODL); }
static void m_no_lumq(p4_model *m, p4_list *l) { (void)m; drop(l, PTLF_CHUNK_LUMQ); }
static void m_no_btab(p4_model *m, p4_list *l) { (void)m; drop(l, PTLF_CHUNK_BTAB); }
static void m_no_chrm(p4_model *m, p4_list *l) { (void)m; drop(l, PTLF_CHUNK_CHRM); }
static void m_btab_extra(p4_model *m, p4_list *l)
{
    (void)m;
    memset(scratch, 0, 64);
    insert(l, find(l, PTLF_CHUNK_QLIN) + 1, PTLF_CHUNK_BTAB, PTLF_GLOBAL,
           scratch, 64);
}
static void m_chrm_extra(p4_model *m, p4_list *l)
{
    insert(l, find(l, PTLF_CHUNK_LUMQ), PTLF_CHUNK_CHRM, 0, m->lumq,
           3 * (size_t)m->w * m->h);
}
static void m_dpth(p4_model *m, p4_list *l)
{
    insert(l, find(l, PTLF_CHUNK_LUMQ), PTLF_CHUNK_DPTH, 0, m->lumq,
           2 * (size_t)m->w * m->h);
}
static void m_lumq_len(p4_model *m, p4_list *l)
{
    (void)m;
    l->ch[find(l, PTLF_CHUNK_LUMQ)].len--;
}
/* MODL edits: the modl bytes are the chunk's data */
static void m_modl_len(p4_model *m, p4_list *l)
{
    (void)m;
    l->ch[find(l, PTLF_CHUNK_MODL)].len = 15;
}
static void m_basis5(p4_model *m, p4_list *l) { (void)l; m->modl[0] = 5; }
static void m_basis0(p4_model *m, p4_list *l) { (void)l; m->modl[0] = 0; }
static void m_k(p4_model *m, p4_list *l) { (void)l; m->modl[1] = 8; }
static void m_k0(p4_model *m, p4_list *l) { (void)l; m->modl[1] = 0; }
static void m_k49(p4_model *m, p4_list *l) { (void)l; m->modl[1] = 49; }
static void m_horizon(p4_model *m, p4_list *l) { (void)l; m->modl[2] = 1; }
static void m_visib(p4_model *m, p4_list *l) { (void)l; m->modl[3] = 1; }
static void m_layout2(p4_model *m, p4_list *l) { (void)l; m->modl[4] = 2; }
static void m_layout0(p4_model *m, p4_list *l) { (void)l; m->modl[4] = 0; }
static void m_layout3(p4_model *m, p4_list *l) { (void)l; m->modl[4] = 3; }
static void m_minlz_big(p4_model *m, p4_list *l)
{
    (void)l;
    p3_put16(m->modl + 5, 16385);
}
static void m_minlz_one(p4_model *m, p4_list *l)
{
    (void)l;
    p3_put16(m->modl + 5, 1);
}
static void m_modl_res(p4_model *m, p4_list *l) { (void)l; m->modl[9] = 1; }
static void m_qlin_len(p4_model *m, p4_list *l)
{
    (void)m;
    l->ch[find(l, PTLF_CHUNK_QLIN)].len -= 8;
}
static void m_qlin_s(p4_model *m, p4_list *l)
{
    (void)l;
    p3_put32(m->qlin + 8, (1u << 27) + 1);
}
static void m_qlin_s_neg(p4_model *m, p4_list *l)
{
    (void)l;
    p3_put32(m->qlin, (uint32_t)-(1 << 27) - 1u);
}
static void m_qlin_o(p4_model *m, p4_list *l)
{
    (void)l;
    p3_put32(m->qlin + 8 * (m->P - 1) + 4, (uint32_t)-(1 << 28) - 1u);
}
static void m_qlin_chrm(p4_model *m, p4_list *l) /* a CHRM record (LUM) */
{
    (void)l;
    p3_put32(m->qlin + 8 * (m->P + 2) + 4, (1u << 28) + 1);
}
static void m_btab_short(p4_model *m, p4_list *l)
{
    (void)m;
    l->ch[find(l, PTLF_CHUNK_BTAB)].len = 15;
}
static void m_btab_len(p4_model *m, p4_list *l)
{
    (void)m;
    l->ch[find(l, PTLF_CHUNK_BTAB)].len -= 4;
}
static void m_n0(p4_model *m, p4_list *l) { (void)l; p3_put32(m->btab, 0); }
static void m_n4097(p4_model *m, p4_list *l) { (void)l; p3_put32(m->btab, 4097); }
static void m_grid1(p4_model *m, p4_list *l) { (void)l; p3_put32(m->btab + 4, 1); }
static void m_grid65(p4_model *m, p4_list *l) { (void)l; p3_put32(m->btab + 4, 65); }
static void m_k0q(p4_model *m, p4_list *l) { (void)l; p3_put32(m->btab + 8, 0); }
static void m_kbig(p4_model *m, p4_list *l)
{
    (void)l;
    p3_put32(m->btab + 8, (1u << 26) + 1);
}
static void m_kone(p4_model *m, p4_list *l) { (void)l; p3_put32(m->btab + 8, 1); }
static void m_nsq(p4_model *m, p4_list *l) { (void)l; p3_put32(m->btab, 8); }
static void m_btab_res(p4_model *m, p4_list *l) { (void)l; m->btab[12] = 1; }
static void m_dir(p4_model *m, p4_list *l)
{
    (void)l;
    p3_put16(m->btab + 16 + 8 * 2, 0); /* sample 2: (0, y, z) no longer unit */
    p3_put16(m->btab + 18 + 8 * 2, 0);
    p3_put16(m->btab + 20 + 8 * 2, 15000);
}
static void m_dir_res(p4_model *m, p4_list *l) { (void)l; m->btab[16 + 8 * 3 + 6] = 1; }
static void m_value(p4_model *m, p4_list *l)
{
    (void)l;
    p3_put32(m->btab + m->btab_len - 4, (1u << 24) + 1);
}
static void m_value_ok(p4_model *m, p4_list *l)
{
    (void)l;
    p3_put32(m->btab + m->btab_len - 4, (uint32_t)-(1 << 24));
}

static void test_rules(void **state)
{
    const uint8_t H = PTLF_BASIS_HSH, S = PTLF_BASIS_SH, R = PTLF_BASIS_RBF,
                  B = PTLF_BASIS_BILINEAR, LUM = PTLF_LAYOUT_LUM,
                  RGB = PTLF_LAYOUT_RGB, MRGB = PTLF_LAYOUT_MRGB;
    (void)state;
    /* valid ones */
    assert_int_equal(open_mutated(H, 9, RGB, NULL), PTLF_OK);
    assert_int_equal(open_mutated(H, 16, LUM, NULL), PTLF_OK);
    assert_int_equal(open_mutated(R, 48, MRGB, NULL), PTLF_OK);
    assert_int_equal(open_mutated(B, 3, MRGB, NULL), PTLF_OK);
    assert_int_equal(open_mutated(B, 3, MRGB, m_value_ok), PTLF_OK);
    /* R6 */
    assert_int_equal(open_mutated(H, 9, RGB, m_flags), PTLF_E_HEADER);
    assert_int_equal(open_mutated(H, 9, RGB, m_cams2), PTLF_E_HEADER);
    /* R12: a type the profile forbids; R17 */
    assert_int_equal(open_mutated(H, 9, RGB, m_topo), PTLF_E_CHUNK_UNKNOWN);
    assert_int_equal(open_mutated(H, 9, RGB, m_quan), PTLF_E_CHUNK_UNKNOWN);
    assert_int_equal(open_mutated(H, 9, RGB, m_dpth), PTLF_E_CHUNK_UNKNOWN);
    assert_int_equal(open_mutated(H, 9, RGB, m_no_qlin), PTLF_E_CHUNK_MISSING);
    assert_int_equal(open_mutated(H, 9, RGB, m_no_modl), PTLF_E_CHUNK_MISSING);
    assert_int_equal(open_mutated(H, 9, RGB, m_no_lumq), PTLF_E_CHUNK_MISSING);
    /* the BTAB / CHRM presence rule after R35 */
    assert_int_equal(open_mutated(R, 4, MRGB, m_no_btab), PTLF_E_CHUNK_MISSING);
    assert_int_equal(open_mutated(H, 9, RGB, m_btab_extra), PTLF_E_CHUNK_UNKNOWN);
    assert_int_equal(open_mutated(S, 9, LUM, m_no_chrm), PTLF_E_CHUNK_MISSING);
    assert_int_equal(open_mutated(S, 9, RGB, m_chrm_extra), PTLF_E_CHUNK_UNKNOWN);
    /* R26 with P */
    assert_int_equal(open_mutated(H, 9, RGB, m_lumq_len), PTLF_E_CHUNK_LENGTH);
    assert_int_equal(open_mutated(R, 5, MRGB, m_lumq_len), PTLF_E_CHUNK_LENGTH);
    /* R35: P5-P9, then the reserved bytes */
    assert_int_equal(open_mutated(H, 9, RGB, m_modl_len), PTLF_E_MODEL);
    assert_int_equal(open_mutated(H, 9, RGB, m_basis5), PTLF_E_MODEL);
    assert_int_equal(open_mutated(H, 9, RGB, m_basis0), PTLF_E_MODEL);
    assert_int_equal(open_mutated(H, 9, RGB, m_k), PTLF_E_MODEL);
    assert_int_equal(open_mutated(R, 9, MRGB, m_k0), PTLF_E_MODEL);
    assert_int_equal(open_mutated(R, 9, MRGB, m_k49), PTLF_E_MODEL);
    assert_int_equal(open_mutated(H, 9, RGB, m_horizon), PTLF_E_MODEL);
    assert_int_equal(open_mutated(H, 9, RGB, m_visib), PTLF_E_MODEL);
    assert_int_equal(open_mutated(H, 9, RGB, m_layout2), PTLF_E_MODEL);
    assert_int_equal(open_mutated(R, 9, MRGB, m_layout0), PTLF_E_MODEL);
    assert_int_equal(open_mutated(S, 9, RGB, m_layout3), PTLF_E_MODEL);
    assert_int_equal(open_mutated(H, 9, RGB, m_minlz_big), PTLF_E_MODEL);
    assert_int_equal(open_mutated(S, 9, RGB, m_minlz_one), PTLF_E_MODEL);
    assert_int_equal(open_mutated(H, 9, RGB, m_modl_res), PTLF_E_RESERVED);
    /* R36 */
    assert_int_equal(open_mutated(H, 9, RGB, m_qlin_len), PTLF_E_CHUNK_LENGTH);
    assert_int_equal(open_mutated(H, 9, LUM, m_qlin_len), PTLF_E_CHUNK_LENGTH);
    assert_int_equal(open_mutated(H, 9, RGB, m_qlin_s), PTLF_E_MODEL);
    assert_int_equal(open_mutated(H, 9, RGB, m_qlin_s_neg), PTLF_E_MODEL);
    assert_int_equal(open_mutated(R, 7, MRGB, m_qlin_o), PTLF_E_MODEL);
    assert_int_equal(open_mutated(S, 4, LUM, m_qlin_chrm), PTLF_E_MODEL);
    /* R37 */
    assert_int_equal(open_mutated(R, 4, MRGB, m_btab_short), PTLF_E_CHUNK_LENGTH);
    assert_int_equal(open_mutated(R, 4, MRGB, m_btab_len), PTLF_E_CHUNK_LENGTH);
    assert_int_equal(open_mutated(B, 4, MRGB, m_btab_len), PTLF_E_CHUNK_LENGTH);
    assert_int_equal(open_mutated(R, 4, MRGB, m_n0), PTLF_E_MODEL);
    assert_int_equal(open_mutated(R, 4, MRGB, m_n4097), PTLF_E_MODEL);
    assert_int_equal(open_mutated(R, 4, MRGB, m_grid1), PTLF_E_MODEL);
    assert_int_equal(open_mutated(R, 4, MRGB, m_k0q), PTLF_E_MODEL);
    assert_int_equal(open_mutated(R, 4, MRGB, m_kbig), PTLF_E_MODEL);
    assert_int_equal(open_mutated(B, 4, MRGB, m_grid1), PTLF_E_MODEL);
    assert_int_equal(open_mutated(B, 4, MRGB, m_grid65), PTLF_E_MODEL);
    assert_int_equal(open_mutated(B, 4, MRGB, m_nsq), PTLF_E_MODEL);
    assert_int_equal(open_mutated(B, 4, MRGB, m_kone), PTLF_E_MODEL);
    assert_int_equal(open_mutated(R, 4, MRGB, m_btab_res), PTLF_E_RESERVED);
    assert_int_equal(open_mutated(B, 4, MRGB, m_btab_res), PTLF_E_RESERVED);
    assert_int_equal(open_mutated(R, 4, MRGB, m_dir), PTLF_E_MODEL);
    assert_int_equal(open_mutated(R, 4, MRGB, m_dir_res), PTLF_E_RESERVED);
    assert_int_equal(open_mutated(R, 4, MRGB, m_value), PTLF_E_MODEL);
    assert_int_equal(open_mutated(B, 4, MRGB, m_value), PTLF_E_MODEL);
}

/* QLIN and BTAB are forbidden in profiles 1-3 (R12); profile 3 keeps
 * MODL bytes 4-6 reserved. */
static void test_other_profiles(void **state)
{
    static uint8_t cams[144], lght[8], lumf[6], chrm[3], qlin[8];
    p3_chunk ch[5];
    ptlf_decoder d;
    uint8_t *f;
    size_t size;
    void *ws;
    ptlf_status r;
    (void)state;
    memset(cams, 0, sizeof cams);
    p3_put32(cams, 1);
    p3_put32(cams + 4, 1);
    p3_put32(cams + 12, 65536);
    p3_put32(cams + 28, 1u << 30);
    p3_put32(cams + 44, 1u << 30);
    p3_put32(cams + 60, 1u << 30);
    {
        int k;
        for (k = 0; k < 6; k++)
            p3_put32(cams + 72 + 4 * k, 1);
    }
    memset(lght, 0, sizeof lght);
    ch[0] = (p3_chunk){PTLF_CHUNK_CAMS, PTLF_GLOBAL, cams, sizeof cams};
    ch[1] = (p3_chunk){PTLF_CHUNK_LGHT, PTLF_GLOBAL, lght, sizeof lght};
    ch[2] = (p3_chunk){PTLF_CHUNK_LUMF, 0, lumf, sizeof lumf};
    ch[3] = (p3_chunk){PTLF_CHUNK_CHRM, 0, chrm, sizeof chrm};
    f = p3_build(PTLF_PROFILE_PTM_2D, 0, 1, ch, 4, &size);
    ws = open_mem(&d, f, size, &r);
    assert_int_equal(r, PTLF_OK);
    free(ws);
    free(f);
    memmove(ch + 3, ch + 2, 2 * sizeof ch[0]);
    ch[2] = (p3_chunk){PTLF_CHUNK_QLIN, PTLF_GLOBAL, qlin, sizeof qlin};
    f = p3_build(PTLF_PROFILE_PTM_2D, 0, 1, ch, 5, &size);
    ws = open_mem(&d, f, size, &r);
    assert_int_equal(r, PTLF_E_CHUNK_UNKNOWN);
    free(ws);
    free(f);
    ch[2].type = PTLF_CHUNK_BTAB;
    f = p3_build(PTLF_PROFILE_PTM_2D, 0, 1, ch, 5, &size);
    ws = open_mem(&d, f, size, &r);
    assert_int_equal(r, PTLF_E_CHUNK_UNKNOWN);
    free(ws);
    free(f);
    /* profile 3: MODL byte 4 (profile 4's layout) is reserved there */
    {
        uint8_t modl[16] = {1, 9, 0, 0, 1}, q[72], lq[9 * 4], chroma[12];
        p3_parts pp;
        int j;
        memset(q, 0, sizeof q);
        for (j = 0; j < 9; j++)
            p3_put32(q + 8 * j, 1);
        memset(&pp, 0, sizeof pp);
        pp.w = 2;
        pp.h = 2;
        pp.modl = modl;
        pp.quan = q;
        memset(lq, 0, sizeof lq);
        memset(chroma, 0, sizeof chroma);
        pp.lumq = lq;
        pp.chroma = chroma;
        for (j = 4; j <= 6; j++) {
            memset(modl + 4, 0, 3);
            modl[j] = 1;
            f = p3_make(&pp, &size);
            ws = open_mem(&d, f, size, &r);
            assert_int_equal(r, PTLF_E_RESERVED);
            free(ws);
            free(f);
        }
    }
}

static void test_model_info(void **state)
{
    p4_model m;
    ptlf_decoder d;
    ptlf_model_info mi;
    uint8_t *f;
    size_t size;
    uint64_t st = 3;
    int32_t s, o;
    void *ws;
    ptlf_status r;
    (void)state;
    p4_random(&m, PTLF_BASIS_RBF, 7, PTLF_LAYOUT_MRGB, 3, 2, 11, &st);
    f = p4_make(&m, &size);
    ws = open_mem(&d, f, size, &r);
    assert_int_equal(r, PTLF_OK);
    assert_int_equal(ptlf_get_model(&d, &mi), PTLF_OK);
    assert_int_equal(mi.basis, PTLF_BASIS_RBF);
    assert_int_equal(mi.coef_count, 7);
    assert_int_equal(mi.layout, PTLF_LAYOUT_MRGB);
    assert_int_equal(mi.plane_count, 7);
    assert_int_equal(mi.sample_count, 11);
    assert_int_equal(mi.rbf_k_q16, m.K);
    assert_int_equal(ptlf_get_qlin(&d, 6, &s, &o), PTLF_OK);
    assert_int_equal(s, m.qs[6]);
    assert_int_equal(o, m.qo[6]);
    assert_int_equal(ptlf_get_qlin(&d, 7, &s, &o), PTLF_E_ARGUMENT);
    assert_int_equal(ptlf_verify(&d), PTLF_OK);
    free(ws);
    free(f);
    p4_free(&m);
}

/* ptlf_image_write's file relights as the same model made by hand. */
static void test_image_write(void **state)
{
    static const uint8_t cases[4][3] = {
        {PTLF_BASIS_HSH, 9, PTLF_LAYOUT_RGB}, {PTLF_BASIS_PTM6, 6, PTLF_LAYOUT_LUM},
        {PTLF_BASIS_RBF, 5, PTLF_LAYOUT_MRGB}, {PTLF_BASIS_BILINEAR, 4, PTLF_LAYOUT_MRGB}};
    char path[] = "/tmp/ptlf_p4_XXXXXX";
    int fd = mkstemp(path), c;
    uint64_t st = 77;
    (void)state;
    assert_true(fd >= 0);
    close(fd);
    for (c = 0; c < 4; c++) {
        p4_model m;
        p4_src ps;
        ptlfw_options opt;
        ptlfw_meta meta = {"source", (const uint8_t *)"test.rti", 8};
        double (*lights)[3];
        char err[256];
        uint8_t *f, *f2, rgb1[3 * 40 * 6], rgb2[3 * 40 * 6];
        size_t size, size2;
        ptlf_decoder d1, d2;
        ptlf_relight_setup s1, s2;
        ptlf_planes pl;
        int32_t light[3];
        void *ws1, *ws2;
        ptlf_status r;
        FILE *fp;
        p4_random(&m, cases[c][0], cases[c][1], cases[c][2], 40, 6,
                  cases[c][0] == PTLF_BASIS_RBF ? 9 : 4, &st);
        p4_image_src(&m, &ps);
        lights = malloc(2 * sizeof *lights);
        lights[0][0] = 0;
        lights[0][1] = 0;
        lights[0][2] = 2;
        lights[1][0] = 1;
        lights[1][1] = 0;
        lights[1][2] = 1;
        ps.src.light_count = 2;
        ps.src.lights = (const double(*)[3])lights;
        ps.src.meta_count = 1;
        ps.src.meta = &meta;
        ps.src.srcf_format = 1;
        ps.src.srcf = (const uint8_t *)"header";
        ps.src.srcf_len = 6;
        memset(&opt, 0, sizeof opt);
        opt.zstd_level = c % 2 ? 3 : 0;
        assert_int_equal(ptlf_image_write(path, &ps.src, &opt, err, sizeof err), 0);
        fp = fopen(path, "rb");
        assert_non_null(fp);
        fseek(fp, 0, SEEK_END);
        size2 = (size_t)ftell(fp);
        fseek(fp, 0, SEEK_SET);
        f2 = malloc(size2);
        assert_int_equal(fread(f2, 1, size2, fp), size2);
        fclose(fp);
        assert_int_equal(f2[14], 2); /* version 1.2 */
        f = p4_make(&m, &size);
        ws1 = open_mem(&d1, f, size, &r);
        assert_int_equal(r, PTLF_OK);
        {
            ptlf_limits lim;
            size_t n;
            ptlf_limits_default(&lim);
            n = ptlf_workspace_size(&lim);
            ws2 = aligned_alloc(64, (n + 63) & ~(size_t)63);
            assert_int_equal(ptlf_open_memory(&d2, f2, size2, &lim, ws2, n),
                             PTLF_OK);
        }
        assert_int_equal(ptlf_verify(&d2), PTLF_OK);
        random_light(&st, light, 0);
        assert_int_equal(relight(&d1, light, rgb1, &s1), PTLF_OK);
        {
            size_t bn;
            uint8_t *buf;
            assert_int_equal(ptlf_camera_buffer_size(&d2, 0, &bn), PTLF_OK);
            buf = malloc(bn);
            assert_int_equal(ptlf_decode_camera(&d2, 0, &pl, buf, bn, 0),
                             PTLF_OK);
            assert_int_equal(ptlf_relight_prepare_camera(&d2, 0, light, &s2),
                             PTLF_OK);
            assert_int_equal(ptlf_relight_rows(&s2, &pl, 0, m.h, PTLF_RGB888,
                                               rgb2, 3 * (size_t)m.w),
                             PTLF_OK);
            free(buf);
        }
        assert_memory_equal(rgb1, rgb2, 3 * (size_t)m.w * m.h);
        {
            ptlf_chunk ch;
            assert_int_equal(ptlf_find_chunk(&d2, PTLF_GLOBAL, PTLF_CHUNK_SRCF,
                                             &ch),
                             PTLF_OK);
            assert_int_equal(ch.raw_length, 14);
        }
        free(ws1);
        free(ws2);
        free(f);
        free(f2);
        free(lights);
        p4_src_free(&ps);
        p4_free(&m);
    }
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_worked_example),
        cmocka_unit_test(test_against_reference),
        cmocka_unit_test(test_strips_565_reader),
        cmocka_unit_test(test_rules),
        cmocka_unit_test(test_other_profiles),
        cmocka_unit_test(test_model_info),
        cmocka_unit_test(test_image_write),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
