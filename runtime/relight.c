/*
 * relight.c - the normative fixed-point relight of spec §9.
 *
 * Everything that depends only on the light is folded into per-light
 * weights once (ptlf_relight_prepare), so the per-pixel work is 6 (12 in
 * the blend band) byte x int32 multiply-adds over planar streams, which
 * compilers vectorise.
 */
#include "ptlf_internal.h"


/* rdiv of spec §9.1: round half away from zero, b > 0. */
static int32_t rdiv(int64_t a, uint64_t b)
{
    uint64_t m = a < 0 ? (uint64_t)0 - (uint64_t)a : (uint64_t)a;
    uint64_t q = (2u * m + b) / (2u * b);
    return a < 0 ? -(int32_t)q : (int32_t)q;
}

static void weights(const uint32_t scale[6], const int32_t m[6], int64_t w[6])
{
    int k;
    for (k = 0; k < 6; k++)
        w[k] = ptlf_rshr64((int64_t)scale[k] * m[k], 14);
}

ptlf_status ptlf_relight_prepare(const ptlf_camera *cam, uint32_t has_back,
                                 uint16_t tau_q14, const int32_t light[3],
                                 ptlf_relight_setup *s)
{
    const int32_t lim = 1 << 24;
    int64_t wf[6], wb[6], k = 0;
    int32_t m[6], lx, ly, lz, tau = tau_q14;
    uint64_t n;
    int i;
    if (!cam || !light || !s || tau_q14 >= 16384u)
        return PTLF_E_ARGUMENT;
    int64_t L[3], mag = 0;
    for (i = 0; i < 3; i++) {
        if (light[i] > lim || light[i] < -lim)
            return PTLF_E_ARGUMENT;
        L[i] = light[i];
        if ((L[i] < 0 ? -L[i] : L[i]) > mag)
            mag = L[i] < 0 ? -L[i] : L[i];
    }
    if (mag == 0)
        return PTLF_E_ARGUMENT;
    /* Scale up until the largest component is in (2^23, 2^24]: the result
     * then does not depend on the caller's scale (spec §9.1). */
    while (mag * 2 <= lim) {
        mag *= 2;
        for (i = 0; i < 3; i++)
            L[i] *= 2;
    }
    n = ptlf_isqrt64((uint64_t)(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]));
    lx = rdiv(L[0] * 16384, n);
    ly = rdiv(L[1] * 16384, n);
    lz = rdiv(L[2] * 16384, n);
    m[0] = (int32_t)ptlf_rshr64((int64_t)lx * lx, 14);
    m[1] = (int32_t)ptlf_rshr64((int64_t)ly * ly, 14);
    m[2] = (int32_t)ptlf_rshr64((int64_t)lx * ly, 14);
    m[3] = lx;
    m[4] = ly;
    m[5] = 16384;
    weights(cam->scale_q24[0], m, wf);
    weights(cam->scale_q24[1], m, wb);
    s->use_front = 1;
    s->use_back = 0;
    s->alpha_q14 = 0;
    if (has_back && ((tau > 0 && lz < tau) || (tau == 0 && lz < 0))) {
        if ((tau > 0 && lz <= -tau) || tau == 0) {
            s->use_front = 0; /* back hemisphere alone */
            s->use_back = 1;
            s->alpha_q14 = 16384;
        } else { /* blend band, spec Eq. 10 */
            int64_t alpha = ((int64_t)(tau - lz) * 16384 + tau) / (2 * tau);
            s->alpha_q14 = (uint16_t)alpha;
            for (i = 0; i < 6; i++) {
                wf[i] = ptlf_rshr64(wf[i] * (16384 - alpha), 14);
                wb[i] = ptlf_rshr64(wb[i] * alpha, 14);
            }
            s->use_back = 1;
        }
    }
    for (i = 0; i < 6; i++) {
        if (!s->use_front)
            wf[i] = 0;
        if (!s->use_back)
            wb[i] = 0;
        s->wf[i] = (int32_t)wf[i];
        s->wb[i] = (int32_t)wb[i];
        k -= wf[i] * cam->bias[0][i] + wb[i] * cam->bias[1][i];
    }
    s->k = (int32_t)k;
    s->lx_q14 = (int16_t)lx;
    s->ly_q14 = (int16_t)ly;
    s->lz_q14 = (int16_t)lz;
    return PTLF_OK;
}

/* Pixels per block of the row loop: small enough for the stack (under
 * 512 bytes of locals), large enough for the compiler to vectorise the
 * fixed-length inner loops. */
#define BLOCK 64

/* acc[j] += w[k] * plane_k[j] for the six coefficient planes. */
static void accumulate(int32_t *acc, const int32_t w[6], const uint8_t *c,
                       size_t plane, uint32_t n)
{
    int k;
    uint32_t j;
    for (k = 0; k < 6; k++) {
        const uint8_t *p = c + (size_t)k * plane;
        int32_t wk = w[k];
        if (n == BLOCK)
            for (j = 0; j < BLOCK; j++)
                acc[j] += wk * (int32_t)p[j];
        else
            for (j = 0; j < n; j++)
                acc[j] += wk * (int32_t)p[j];
    }
}

/* spec §9.4: out = min(255, rshr(max(0, rshr(L, 10)) * c, 14)). */
static void to_bytes(const int32_t *acc, const uint8_t *ch, uint8_t *out,
                     uint32_t n)
{
    uint32_t j;
    for (j = 0; j < n; j++) {
        int32_t t = acc[j] + 512;
        uint32_t y = t < 0 ? 0u : (uint32_t)t >> 10;
        uint32_t v = (y * ch[j] + 8192u) >> 14;
        out[j] = (uint8_t)(v > 255u ? 255u : v);
    }
}

ptlf_status ptlf_relight_rows(const ptlf_relight_setup *s,
                              const ptlf_planes *p, uint32_t row0,
                              uint32_t rows, ptlf_pixel_format fmt, void *dst,
                              size_t stride)
{
    size_t plane, bpp = fmt == PTLF_RGB565 ? 2u : 3u;
    uint32_t r, i0, j, w;
    if (!s || !p || !dst || !p->lum_front || !p->chroma ||
        (s->use_back && !p->lum_back) ||
        (fmt != PTLF_RGB888 && fmt != PTLF_RGB565))
        return PTLF_E_ARGUMENT;
    if (row0 > p->height || rows > p->height - row0)
        return PTLF_E_ARGUMENT;
    w = p->width;
    if (stride < (size_t)w * bpp)
        return PTLF_E_BUFFER;
    plane = (size_t)w * p->height;
    for (r = 0; r < rows; r++) {
        uint8_t *o = (uint8_t *)dst + (size_t)r * stride;
        size_t base = (size_t)(row0 + r) * w;
        for (i0 = 0; i0 < w; i0 += BLOCK) {
            int32_t acc[BLOCK];
            uint8_t rgb[3][BLOCK];
            uint32_t n = w - i0 < BLOCK ? w - i0 : BLOCK;
            size_t q = base + i0;
            int c;
            for (j = 0; j < n; j++)
                acc[j] = s->k;
            if (s->use_front)
                accumulate(acc, s->wf, p->lum_front + q, plane, n);
            if (s->use_back)
                accumulate(acc, s->wb, p->lum_back + q, plane, n);
            for (c = 0; c < 3; c++)
                to_bytes(acc, p->chroma + (size_t)c * plane + q, rgb[c], n);
            if (fmt == PTLF_RGB888) {
                uint8_t *d = o + 3 * (size_t)i0;
                for (j = 0; j < n; j++) {
                    d[3 * j] = rgb[0][j];
                    d[3 * j + 1] = rgb[1][j];
                    d[3 * j + 2] = rgb[2][j];
                }
            } else {
                for (j = 0; j < n; j++) {
                    uint16_t v = (uint16_t)((rgb[0][j] >> 3) << 11 |
                                            (rgb[1][j] >> 2) << 5 |
                                            (rgb[2][j] >> 3));
                    memcpy(o + 2 * ((size_t)i0 + j), &v, 2);
                }
            }
        }
    }
    return PTLF_OK;
}

void ptlf_world_to_camera(const ptlf_camera *cam, const int32_t world_q16[3],
                          int32_t cam_q16[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        int64_t acc = (int64_t)world_q16[0] * cam->axis_q30[i][0] +
                      (int64_t)world_q16[1] * cam->axis_q30[i][1] +
                      (int64_t)world_q16[2] * cam->axis_q30[i][2];
        cam_q16[i] = (int32_t)ptlf_rshr64(acc, 30);
    }
}
