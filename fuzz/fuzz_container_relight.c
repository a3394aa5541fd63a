/*
 * fuzz_container_relight.c - the container fuzz target's cameras, planes and
 * relight, against a reference relight written from spec §9
 * (fuzz_container.h).
 */
#include "fuzz_container.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ */
/* Reference relight (spec §9), 64-bit, written from the spec alone.    */

static int64_t floor_div(int64_t a, int64_t b) /* b > 0 */
{
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

int64_t fz_rshr(int64_t x, unsigned n)
{
    return n == 0 ? x : floor_div(x + ((int64_t)1 << (n - 1)), (int64_t)1 << n);
}

static int64_t rdiv(int64_t a, int64_t b)
{
    int64_t m = a < 0 ? -a : a, q = (2 * m + b) / (2 * b);
    return a < 0 ? -q : q;
}

static uint64_t isqrt(uint64_t s)
{
    uint64_t lo = 0, hi = (uint64_t)1 << 32;
    while (hi - lo > 1) { /* invariant lo^2 <= s < hi^2 */
        uint64_t mid = lo + (hi - lo) / 2;
        if (mid * mid <= s)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

typedef struct ref_light {
    int64_t lx, ly, lz;
    int64_t F[6], B[6];
} ref_light;

/* §9.1 for a valid light (|component| <= 2^24, not all 0). */
void ref_light_q14(const int32_t L[3], int64_t l[3])
{
    /* scale up by 2^s, the largest s with max|L| * 2^s <= 2^24 */
    int64_t Lp[3], mx = 0, S, n;
    int k, sh = 0;
    for (k = 0; k < 3; k++)
        if ((L[k] < 0 ? -(int64_t)L[k] : L[k]) > mx)
            mx = L[k] < 0 ? -(int64_t)L[k] : L[k];
    while ((mx << (sh + 1)) <= ((int64_t)1 << 24))
        sh++;
    for (k = 0; k < 3; k++)
        Lp[k] = (int64_t)L[k] * ((int64_t)1 << sh);
    S = Lp[0] * Lp[0] + Lp[1] * Lp[1] + Lp[2] * Lp[2];
    n = (int64_t)isqrt((uint64_t)S);
    for (k = 0; k < 3; k++)
        l[k] = rdiv(Lp[k] * 16384, n);
}

static void ref_prepare(const ptlf_camera *cam, int has_back, int64_t tau,
                        const int32_t L[3], ref_light *r)
{
    int64_t m[6], wf[6], wb[6], l[3];
    int k, front, back;
    ref_light_q14(L, l);
    r->lx = l[0];
    r->ly = l[1];
    r->lz = l[2];
    m[0] = fz_rshr(r->lx * r->lx, 14);
    m[1] = fz_rshr(r->ly * r->ly, 14);
    m[2] = fz_rshr(r->lx * r->ly, 14);
    m[3] = r->lx;
    m[4] = r->ly;
    m[5] = 16384;
    for (k = 0; k < 6; k++) {
        wf[k] = fz_rshr((int64_t)cam->scale_q24[0][k] * m[k], 14);
        wb[k] = fz_rshr((int64_t)cam->scale_q24[1][k] * m[k], 14);
    }
    front = !has_back || (tau > 0 && r->lz >= tau) || (tau == 0 && r->lz >= 0);
    back = !front && ((tau > 0 && r->lz <= -tau) || (tau == 0 && r->lz < 0));
    for (k = 0; k < 6; k++) {
        if (front) {
            r->F[k] = wf[k];
            r->B[k] = 0;
        } else if (back) {
            r->F[k] = 0;
            r->B[k] = wb[k];
        } else {
            int64_t alpha = floor_div((tau - r->lz) * 16384 + tau, 2 * tau);
            r->F[k] = fz_rshr(wf[k] * (16384 - alpha), 14);
            r->B[k] = fz_rshr(wb[k] * alpha, 14);
        }
    }
}

/* RGB888 of pixel q. */
static void ref_pixel(const ptlf_camera *cam, const ref_light *r,
                      const ptlf_planes *p, size_t q, uint8_t rgb[3])
{
    size_t plane = (size_t)p->width * p->height;
    int64_t L = 0, Y;
    int k;
    for (k = 0; k < 6; k++) {
        if (r->F[k])
            L += r->F[k] * ((int64_t)p->lum_front[(size_t)k * plane + q] -
                            cam->bias[0][k]);
        if (r->B[k])
            L += r->B[k] * ((int64_t)p->lum_back[(size_t)k * plane + q] -
                            cam->bias[1][k]);
    }
    FZ_ASSERT(L < ((int64_t)1 << 31) && L > -((int64_t)1 << 31),
              "§9.4: |L| = %lld >= 2^31 for an accepted camera", (long long)L);
    Y = fz_rshr(L, 10);
    if (Y < 0)
        Y = 0;
    for (k = 0; k < 3; k++) {
        int64_t v = fz_rshr(Y * p->chroma[(size_t)k * plane + q], 14);
        rgb[k] = (uint8_t)(v > 255 ? 255 : v);
    }
}

static int light_valid(const int32_t L[3])
{
    int i;
    for (i = 0; i < 3; i++)
        if (L[i] > (1 << 24) || L[i] < -(1 << 24))
            return 0;
    return L[0] || L[1] || L[2];
}

static int mode_params_valid(const ptlf_mode_params *mp)
{
    return mp->mode <= PTLF_MODE_NORMALS && mp->gain_q8 >= 256 &&
           mp->gain_q8 <= 2560 && mp->kd_q14 <= 16384 &&
           mp->ks_q14 <= 16384 && mp->exponent >= 1 && mp->exponent <= 1000;
}

/* ptlf_relight_rows_mode (informative, not bit-exact): exact statuses, no
 * writes outside the rows, memory and reader planes alike, and the
 * DEFAULT mode the same bytes as ptlf_relight_rows (plain, when given). */
/* The status ptlf_relight_rows (mode_ok 1) or ptlf_relight_rows_mode
 * (mode_ok: its parameters are valid) must give rows row0.. of planes pm
 * (height h, width w) in format fmt at stride, in the order the runtime
 * checks them. */
static ptlf_status want_rows(ptlf_pixel_format fmt, int use_back,
                             const ptlf_planes *pm, int mode_ok,
                             uint32_t row0, uint32_t rows, uint32_t h,
                             uint32_t w, size_t bpp, size_t stride)
{
    if (fmt != PTLF_RGB888 && fmt != PTLF_RGB565)
        return PTLF_E_ARGUMENT;
    if (use_back && !pm->lum_back)
        return PTLF_E_ARGUMENT;
    if (!mode_ok)
        return PTLF_E_ARGUMENT;
    if (row0 > h || rows > h - row0)
        return PTLF_E_ARGUMENT;
    if (stride < (size_t)w * bpp)
        return PTLF_E_BUFFER;
    return PTLF_OK;
}

static void check_modes(ctx *c, const ptlf_relight_setup *s,
                        const ptlf_camera *cam, const ptlf_planes *pm,
                        const ptlf_planes *pr, uint32_t row0, uint32_t rows,
                        ptlf_pixel_format fmt, size_t stride,
                        const uint8_t *plain)
{
    ptlf_mode_params list[4];
    uint32_t k, n = 1, y, x, h = pm->height, w = pm->width;
    size_t bpp = fmt == PTLF_RGB565 ? 2u : 3u;
    list[0] = c->p.mp;
    if (c->relit + 3u * (size_t)w * rows <= CAP_RELIT_PIXELS) {
        for (k = 1; k <= 3; k++) { /* every mode with the trailer's values */
            list[n] = c->p.mp;
            list[n++].mode = (c->p.mp.mode + k) % 4u;
        }
        c->relit += 3u * (size_t)w * rows;
    }
    for (k = 0; k < n; k++) {
        const ptlf_mode_params *mp = &list[k];
        ptlf_status st, sr, want;
        fz_buf a, b;
        size_t nrows;
        want = want_rows(fmt, s->use_back, pm, mode_params_valid(mp), row0,
                         rows, h, w, bpp, stride);
        nrows = want == PTLF_OK ? rows : 1u;
        fz_buf_init(&a, stride * nrows, 0);
        fz_buf_init(&b, stride * nrows, 0);
        st = fz_status(ptlf_relight_rows_mode(s, cam, pm, mp, row0, rows, fmt,
                                              a.data, stride),
                       "ptlf_relight_rows_mode");
        FZ_ASSERT(st == want, "relight_rows_mode(mode %u gain %u kd %u ks %u "
                              "exp %u, rows %u+%u of %u, fmt %d, stride %zu): "
                              "%s, expected %s",
                  mp->mode, mp->gain_q8, mp->kd_q14, mp->ks_q14, mp->exponent,
                  row0, rows, h, (int)fmt, stride, ptlf_status_name(st),
                  ptlf_status_name(want));
        fz_buf_check(&a, "ptlf_relight_rows_mode");
        if (st == PTLF_OK) {
            sr = fz_status(ptlf_relight_rows_mode(s, cam, pr, mp, row0, rows,
                                                  fmt, b.data, stride),
                           "ptlf_relight_rows_mode");
            FZ_ASSERT(sr == PTLF_OK, "relight_rows_mode on reader planes");
            for (y = 0; y < rows; y++) {
                const uint8_t *ra = a.data + (size_t)y * stride;
                FZ_ASSERT(memcmp(ra, b.data + (size_t)y * stride, w * bpp) == 0,
                          "relight_rows_mode %u: memory and reader planes "
                          "give other pixels",
                          mp->mode);
                for (x = (uint32_t)(w * bpp); x < stride; x++)
                    FZ_ASSERT(ra[x] == FZ_CANARY_BYTE,
                              "relight_rows_mode wrote into the stride gap");
                if (mp->mode == PTLF_MODE_DEFAULT && plain)
                    FZ_ASSERT(memcmp(ra, plain + (size_t)y * stride, w * bpp) ==
                                  0,
                              "relight_rows_mode DEFAULT differs from "
                              "ptlf_relight_rows");
            }
        }
        fz_buf_free(&a);
        fz_buf_free(&b);
    }
    /* NULL camera or params. */
    {
        uint8_t px[4];
        FZ_ASSERT(ptlf_relight_rows_mode(s, NULL, pm, &list[0], 0, 0,
                                         PTLF_RGB888, px, sizeof px) ==
                          PTLF_E_ARGUMENT &&
                      ptlf_relight_rows_mode(s, cam, pm, NULL, 0, 0,
                                             PTLF_RGB888, px, sizeof px) ==
                          PTLF_E_ARGUMENT,
                  "relight_rows_mode with NULL arguments");
    }
}

/* Relight the whole camera (RGB888 and RGB565) and compare with the
 * reference; then the trailer's row range, format and stride. */
static void relight_camera(ctx *c, uint32_t ci, const ptlf_camera *cam,
                           const ptlf_planes *pm, const ptlf_planes *pr,
                           const int32_t L[3], uint16_t tau, int has_back,
                           int param_run)
{
    ptlf_relight_setup s;
    ref_light r;
    ptlf_status st, want;
    uint32_t w = pm->width, h = pm->height, y, x;
    size_t stride, pixels = (size_t)w * h;
    fz_buf out, out565, outr;

    memset(&s, 0, sizeof s);
    st = fz_status(ptlf_relight_prepare(cam, (uint32_t)has_back, tau, L, &s),
                   "ptlf_relight_prepare");
    want = tau < 16384u && light_valid(L) ? PTLF_OK : PTLF_E_ARGUMENT;
    FZ_ASSERT(st == want, "relight_prepare(light %d %d %d, tau %u): %s",
              (int)L[0], (int)L[1], (int)L[2], tau, ptlf_status_name(st));
    if (st != PTLF_OK)
        return;
    ref_prepare(cam, has_back, tau, L, &r);
    FZ_ASSERT(s.lx_q14 == r.lx && s.ly_q14 == r.ly && s.lz_q14 == r.lz,
              "relight_prepare(%d %d %d): light (%d %d %d), spec (%lld %lld "
              "%lld)",
              (int)L[0], (int)L[1], (int)L[2], s.lx_q14, s.ly_q14, s.lz_q14,
              (long long)r.lx, (long long)r.ly, (long long)r.lz);
    if (c->relit + pixels > CAP_RELIT_PIXELS)
        return;
    c->relit += pixels;

    if (!param_run) {
        uint8_t rgb[3];
        int need_back = 0, k;
        for (k = 0; k < 6; k++)
            need_back |= r.B[k] != 0;
        stride = (size_t)w * 3u + (c->p.stride_slack & 15u);
        fz_buf_init(&out, stride * h, 0);
        fz_buf_init(&outr, stride * h, 0);
        fz_buf_init(&out565, (size_t)w * 2u * h, 0);
        st = fz_status(ptlf_relight_rows(&s, pm, 0, h, PTLF_RGB888, out.data,
                                         stride),
                       "ptlf_relight_rows");
        if (need_back && !pm->lum_back) {
            FZ_ASSERT(st == PTLF_E_ARGUMENT, "relight without LUMB: %s",
                      ptlf_status_name(st));
            goto done;
        }
        FZ_ASSERT(st == PTLF_OK || (!pm->lum_back && s.use_back),
                  "relight_rows(camera %u, all rows): %s", ci,
                  ptlf_status_name(st));
        if (st != PTLF_OK)
            goto done;
        fz_buf_check(&out, "ptlf_relight_rows");
        st = fz_status(ptlf_relight_rows(&s, pm, 0, h, PTLF_RGB565,
                                         out565.data, (size_t)w * 2u),
                       "ptlf_relight_rows");
        FZ_ASSERT(st == PTLF_OK, "relight_rows RGB565: %s",
                  ptlf_status_name(st));
        fz_buf_check(&out565, "ptlf_relight_rows RGB565");
        st = fz_status(ptlf_relight_rows(&s, pr, 0, h, PTLF_RGB888, outr.data,
                                         stride),
                       "ptlf_relight_rows");
        FZ_ASSERT(st == PTLF_OK, "relight_rows on reader planes: %s",
                  ptlf_status_name(st));
        for (y = 0; y < h; y++) {
            const uint8_t *row = out.data + (size_t)y * stride;
            FZ_ASSERT(memcmp(row, outr.data + (size_t)y * stride,
                             (size_t)w * 3u) == 0,
                      "relight: memory and reader planes give other pixels");
            for (x = w * 3u; x < stride; x++)
                FZ_ASSERT(row[x] == FZ_CANARY_BYTE,
                          "relight_rows wrote between rows (byte %u of a "
                          "%zu-byte stride)",
                          x, stride);
            for (x = 0; x < w; x++) {
                uint16_t v, e;
                ref_pixel(cam, &r, pm, (size_t)y * w + x, rgb);
                FZ_ASSERT(memcmp(row + 3u * x, rgb, 3) == 0,
                          "camera %u pixel (%u,%u), light (%d %d %d) tau %u "
                          "back %d: relit %u %u %u, spec %u %u %u",
                          ci, x, y, (int)L[0], (int)L[1], (int)L[2], tau,
                          has_back, row[3 * x], row[3 * x + 1], row[3 * x + 2],
                          rgb[0], rgb[1], rgb[2]);
                e = (uint16_t)((rgb[0] >> 3) << 11 | (rgb[1] >> 2) << 5 |
                               (rgb[2] >> 3));
                memcpy(&v, out565.data + ((size_t)y * w + x) * 2u, 2);
                FZ_ASSERT(v == e, "RGB565 pixel (%u,%u): %04x, spec %04x", x,
                          y, v, e);
            }
        }
    done:
        fz_buf_free(&out);
        fz_buf_free(&outr);
        fz_buf_free(&out565);
        return;
    }

    /* The trailer's rows, format and stride: exact status expected. */
    {
        uint32_t row0 = (uint32_t)(c->p.row0 % (h + 2u));
        uint32_t rows = (uint32_t)(c->p.rows % (h + 2u));
        ptlf_pixel_format fmt = (c->p.relight_bits & R_BAD_FORMAT)
                                    ? (ptlf_pixel_format)(2 + c->p.fmt)
                                    : (ptlf_pixel_format)(c->p.fmt & 1u);
        size_t bpp = fmt == PTLF_RGB565 ? 2u : 3u, nrows;
        stride = (size_t)w * bpp + c->p.stride_slack;
        if ((c->p.relight_bits & R_SHORT_STRIDE) && stride > 0)
            stride = (size_t)w * bpp - 1u;
        want = want_rows(fmt, s.use_back, pm, 1, row0, rows, h, w, bpp,
                         stride);
        nrows = want == PTLF_OK ? rows : 1u;
        fz_buf_init(&out, stride * nrows, 0);
        st = fz_status(ptlf_relight_rows(&s, pm, row0, rows, fmt, out.data,
                                         stride),
                       "ptlf_relight_rows");
        FZ_ASSERT(st == want, "relight_rows(row0 %u, rows %u of %u, fmt %d, "
                              "stride %zu): %s, expected %s",
                  row0, rows, h, (int)fmt, stride, ptlf_status_name(st),
                  ptlf_status_name(want));
        fz_buf_check(&out, "ptlf_relight_rows");
        check_modes(c, &s, cam, pm, pr, row0, rows, fmt, stride,
                    st == PTLF_OK ? out.data : NULL);
        if (st == PTLF_OK) {
            uint8_t rgb[3];
            for (y = 0; y < rows; y++) {
                const uint8_t *row = out.data + (size_t)y * stride;
                for (x = (uint32_t)(w * bpp); x < stride; x++)
                    FZ_ASSERT(row[x] == FZ_CANARY_BYTE,
                              "relight_rows wrote into the stride gap");
                for (x = 0; x < w; x++) {
                    ref_pixel(cam, &r, pm, (size_t)(row0 + y) * w + x, rgb);
                    if (fmt == PTLF_RGB888) {
                        FZ_ASSERT(memcmp(row + 3u * x, rgb, 3) == 0,
                                  "camera %u pixel (%u,%u): relit differs "
                                  "from the spec",
                                  ci, x, row0 + y);
                    } else {
                        uint16_t v, e = (uint16_t)((rgb[0] >> 3) << 11 |
                                                   (rgb[1] >> 2) << 5 |
                                                   (rgb[2] >> 3));
                        memcpy(&v, row + 2u * x, 2);
                        FZ_ASSERT(v == e, "RGB565 pixel differs from spec");
                    }
                }
            }
        }
        fz_buf_free(&out);
    }
}

/* Do [p, p+n) lie inside [base, base+size)? */
static int inside(const uint8_t *p, size_t n, const uint8_t *base, size_t size)
{
    return base && p >= base && (size_t)(p - base) <= size &&
           n <= size - (size_t)(p - base);
}

static void check_plane_ptr(const ctx *c, const uint8_t *p, size_t n,
                            const fz_buf *buf, size_t buf_size, int mem,
                            const char *which)
{
    FZ_ASSERT(inside(p, n, buf->data, buf_size) ||
                  (mem && inside(p, n, c->file, c->size)),
              "decode_camera: %s plane of %zu bytes outside the file and the "
              "buffer",
              which, n);
}

void check_cameras(ctx *c)
{
    static const int32_t lights[][3] = {
        {0, 0, 65536},        {65536, 0, 0},       {0, -65536, 0},
        {30000, -20000, 50000}, {0, 0, -65536},    {1000, 2000, -300},
        {-16777216, 16777216, 16777216},           {1, 0, 0},
        {0, 0, 0},            {0, 0, 16777217},    {-16777217, 5, 5},
        {INT32_MIN, INT32_MIN, INT32_MIN}, {12, -3, 1},
    };
    uint32_t n = c->info.camera_count < CAP_RELIT_CAMERAS ? c->info.camera_count
                                                           : CAP_RELIT_CAMERAS;
    uint32_t k, ci;
    int file_back = (c->info.flags & PTLF_FLAG_HAS_BACK) != 0;
    for (k = 0; k <= n; k++) {
        size_t need_m = 0, need_r = 0, bufsize;
        ptlf_status sm, sr;
        ptlf_planes pm, pr;
        ptlf_camera cam;
        fz_buf bm, br;
        size_t i, pixels;
        ci = k < n ? k : (uint32_t)(c->p.extra_camera % c->info.camera_count);
        /* Not strict: with a short buffer the memory decoder can fail on
         * an in-place plane's CRC where the reader stops at PTLF_E_BUFFER. */
        if (!healthy_as(c, 0))
            return;
        sm = fz_status(ptlf_camera_buffer_size(&c->dm, ci, &need_m),
                       "ptlf_camera_buffer_size");
        sr = fz_status(ptlf_camera_buffer_size(&c->dr, ci, &need_r),
                       "ptlf_camera_buffer_size");
        FZ_ASSERT(sm == PTLF_OK && sr == PTLF_OK && need_m == need_r,
                  "camera_buffer_size(%u): %s / %s", ci, ptlf_status_name(sm),
                  ptlf_status_name(sr));
        FZ_ASSERT(ptlf_camera_buffer_size(&c->dm, c->info.camera_count,
                                          &need_m) == PTLF_E_ARGUMENT,
                  "camera_buffer_size(camera_count)");
        if (need_r > CAP_CAMERA_BUF)
            continue;
        bufsize = need_r;
        if (c->p.cambuf_shrink & 0x80000000u)
            bufsize = (c->p.cambuf_shrink & 0x7fffffffu) % (need_r + 1u);
        fz_buf_init(&bm, bufsize, 0);
        fz_buf_init(&br, bufsize, 0);
        memset(&pm, 0, sizeof pm);
        memset(&pr, 0, sizeof pr);
        sm = fz_status(ptlf_decode_camera(&c->dm, ci, &pm, bm.data, bufsize,
                                          c->flags),
                       "ptlf_decode_camera");
        sr = fz_status(ptlf_decode_camera(&c->dr, ci, &pr, br.data, bufsize,
                                          c->flags),
                       "ptlf_decode_camera");
        fz_buf_check(&bm, "ptlf_decode_camera (memory)");
        fz_buf_check(&br, "ptlf_decode_camera (reader)");
        check_sticky(&c->dm, sm, "ptlf_decode_camera");
        check_sticky(&c->dr, sr, "ptlf_decode_camera");
        /* The memory decoder uses raw planes in place: with a short buffer
         * it can succeed where the reader cannot. */
        FZ_ASSERT(sm == sr || (bufsize < need_r && sr == PTLF_E_BUFFER),
                  "decode_camera(%u, buffer %zu of %zu): memory %s, reader %s",
                  ci, bufsize, need_r, ptlf_status_name(sm),
                  ptlf_status_name(sr));
        if (sm != PTLF_OK || sr != PTLF_OK) {
            fz_buf_free(&bm);
            fz_buf_free(&br);
            continue;
        }
        FZ_ASSERT(ptlf_get_camera(&c->dm, ci, &cam) == PTLF_OK, "get_camera");
        FZ_ASSERT(pm.width == cam.width && pm.height == cam.height &&
                      pr.width == cam.width && pr.height == cam.height,
                  "decode_camera(%u): planes %ux%u / %ux%u, camera %ux%u", ci,
                  pm.width, pm.height, pr.width, pr.height, cam.width,
                  cam.height);
        pixels = (size_t)cam.width * cam.height;
        if (c->info.profile == PTLF_PROFILE_IMAGE_MODEL) {
            /* spec 1.2 §16.8 */
            check_image_camera(c, ci, &pm, &pr);
            fz_buf_free(&bm);
            fz_buf_free(&br);
            continue;
        }
        if (c->info.profile == PTLF_PROFILE_LIGHT_FIELD_MODEL) {
            /* spec 1.1 §15.5: its own planes and relight */
            check_model_camera(c, ci, &pm, &pr);
            fz_buf_free(&bm);
            fz_buf_free(&br);
            continue;
        }
        FZ_ASSERT(pm.lum_front && pm.chroma && pr.lum_front && pr.chroma &&
                      !pm.lum_back == !file_back && !pr.lum_back == !file_back &&
                      !pm.depth_le == !(c->info.flags & PTLF_FLAG_HAS_DEPTH) &&
                      !pr.depth_le == !(c->info.flags & PTLF_FLAG_HAS_DEPTH),
                  "decode_camera(%u): wrong set of planes", ci);
        check_plane_ptr(c, pm.lum_front, 6 * pixels, &bm, bufsize, 1, "LUMF");
        check_plane_ptr(c, pr.lum_front, 6 * pixels, &br, bufsize, 0, "LUMF");
        check_plane_ptr(c, pm.chroma, 3 * pixels, &bm, bufsize, 1, "CHRM");
        check_plane_ptr(c, pr.chroma, 3 * pixels, &br, bufsize, 0, "CHRM");
        FZ_ASSERT(memcmp(pm.lum_front, pr.lum_front, 6 * pixels) == 0 &&
                      memcmp(pm.chroma, pr.chroma, 3 * pixels) == 0,
                  "decode_camera(%u): planes differ", ci);
        if (file_back) {
            check_plane_ptr(c, pm.lum_back, 6 * pixels, &bm, bufsize, 1, "LUMB");
            check_plane_ptr(c, pr.lum_back, 6 * pixels, &br, bufsize, 0, "LUMB");
            FZ_ASSERT(memcmp(pm.lum_back, pr.lum_back, 6 * pixels) == 0,
                      "decode_camera(%u): LUMB differs", ci);
        }
        if (pm.depth_le) {
            check_plane_ptr(c, pm.depth_le, 2 * pixels, &bm, bufsize, 1, "DPTH");
            check_plane_ptr(c, pr.depth_le, 2 * pixels, &br, bufsize, 0, "DPTH");
            FZ_ASSERT(memcmp(pm.depth_le, pr.depth_le, 2 * pixels) == 0,
                      "decode_camera(%u): DPTH differs", ci);
        }
        /* World to camera with a validated frame: no overflow. */
        {
            int32_t wv[3] = {c->p.light[0], c->p.light[1], c->p.light[2]}, cv[3];
            ptlf_world_to_camera(&cam, wv, cv);
        }
        for (i = 0; i < sizeof lights / sizeof lights[0]; i++)
            relight_camera(c, ci, &cam, &pm, &pr, lights[i],
                           c->info.tau_q14, file_back, 0);
        /* Blend band lights at tau, and the trailer's light. */
        {
            int32_t band[3] = {9000, 0, (int32_t)c->info.tau_q14 / 2};
            relight_camera(c, ci, &cam, &pm, &pr, band, c->info.tau_q14,
                           file_back, 0);
            band[2] = -band[2];
            relight_camera(c, ci, &cam, &pm, &pr, band, c->info.tau_q14,
                           file_back, 0);
        }
        relight_camera(c, ci, &cam, &pm, &pr, c->p.light,
                       (c->p.relight_bits & R_PARAM_TAU) ? c->p.tau
                                                         : c->info.tau_q14,
                       (c->p.relight_bits & R_FLIP_BACK) ? !file_back
                                                         : file_back,
                       0);
        relight_camera(c, ci, &cam, &pm, &pr, c->p.light,
                       (c->p.relight_bits & R_PARAM_TAU) ? c->p.tau
                                                         : c->info.tau_q14,
                       (c->p.relight_bits & R_FLIP_BACK) ? !file_back
                                                         : file_back,
                       1);
        fz_buf_free(&bm);
        fz_buf_free(&br);
    }
}

/* relight_prepare with an arbitrary camera record: OK or ARGUMENT, no UB. */
void check_prepare_any(const uint8_t *data, size_t size, const params *p)
{
    ptlf_camera cam;
    ptlf_relight_setup s;
    ptlf_status st, want;
    memset(&cam, 0, sizeof cam);
    memcpy(&cam, data, size < sizeof cam ? size : sizeof cam);
    want = p->tau < 16384u && light_valid(p->light) ? PTLF_OK : PTLF_E_ARGUMENT;
    st = fz_status(ptlf_relight_prepare(&cam, 1, p->tau, p->light, &s),
                   "ptlf_relight_prepare");
    FZ_ASSERT(st == want, "relight_prepare(any camera): %s",
              ptlf_status_name(st));
    st = fz_status(ptlf_relight_prepare(&cam, 0, 0, p->light, NULL),
                   "ptlf_relight_prepare");
    FZ_ASSERT(st == PTLF_E_ARGUMENT, "relight_prepare(NULL setup)");
}

void check_relit_rows(ctx *c, const char *what, uint32_t ci,
                      const ptlf_relight_setup *s, const ptlf_planes *pm,
                      const ptlf_planes *pr, const int32_t L[3],
                      fz_ref_pixel ref, const void *arg)
{
    fz_buf a, b, d565;
    uint32_t w = pm->width, h = pm->height, x, y;
    size_t stride = (size_t)w * 3u + (c->p.stride_slack & 7u);
    fz_buf_init(&a, stride * h, 0);
    fz_buf_init(&b, stride * h, 0);
    fz_buf_init(&d565, (size_t)w * 2u * h, 0);
    FZ_ASSERT(ptlf_relight_rows(s, pm, 0, h, PTLF_RGB888, a.data, stride) ==
                      PTLF_OK &&
                  ptlf_relight_rows(s, pr, 0, h, PTLF_RGB888, b.data, stride) ==
                      PTLF_OK &&
                  ptlf_relight_rows(s, pm, 0, h, PTLF_RGB565, d565.data,
                                    (size_t)w * 2u) == PTLF_OK,
              "relight_rows of a %s camera %u", what, ci);
    fz_buf_check(&a, "ptlf_relight_rows");
    fz_buf_check(&b, "ptlf_relight_rows (reader)");
    fz_buf_check(&d565, "ptlf_relight_rows (RGB565)");
    for (y = 0; y < h; y++) {
        const uint8_t *row = a.data + (size_t)y * stride;
        FZ_ASSERT(memcmp(row, b.data + (size_t)y * stride, (size_t)w * 3u) == 0,
                  "%s relight: memory and reader planes differ", what);
        for (x = 0; x < w; x++) {
            uint8_t rgb[3];
            uint16_t v, e;
            ref(arg, (size_t)y * w + x, rgb);
            FZ_ASSERT(memcmp(row + 3u * x, rgb, 3) == 0,
                      "%s camera %u pixel (%u,%u), light (%d %d %d): relit "
                      "%u %u %u, spec %u %u %u",
                      what, ci, x, y, (int)L[0], (int)L[1], (int)L[2],
                      row[3 * x], row[3 * x + 1], row[3 * x + 2], rgb[0],
                      rgb[1], rgb[2]);
            e = (uint16_t)((rgb[0] >> 3) << 11 | (rgb[1] >> 2) << 5 | (rgb[2] >> 3));
            memcpy(&v, d565.data + ((size_t)y * w + x) * 2u, 2);
            FZ_ASSERT(v == e, "%s RGB565 pixel (%u,%u)", what, x, y);
        }
    }
    /* a strip in the trailer's place: the same rows */
    if (h > 0) {
        uint32_t row0 = (uint32_t)(c->p.row0 % h),
                 rows = 1u + (uint32_t)(c->p.rows % (h - row0));
        fz_buf sb;
        fz_buf_init(&sb, stride * rows, 0);
        FZ_ASSERT(ptlf_relight_rows(s, pm, row0, rows, PTLF_RGB888, sb.data,
                                    stride) == PTLF_OK,
                  "%s strip", what);
        for (y = 0; y < rows; y++)
            FZ_ASSERT(memcmp(sb.data + (size_t)y * stride,
                             a.data + (size_t)(row0 + y) * stride,
                             (size_t)w * 3u) == 0,
                      "%s strip row %u differs", what, row0 + y);
        fz_buf_check(&sb, "ptlf_relight_rows (strip)");
        fz_buf_free(&sb);
    }
    fz_buf_free(&a);
    fz_buf_free(&b);
    fz_buf_free(&d565);
}
