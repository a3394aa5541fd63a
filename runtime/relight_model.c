/*
 * relight_model.c - the normative fixed-point relight of spec 1.1 §15.5:
 * profile 3's QUAD9 basis, the octahedral horizon cut and the visibility
 * bits on a triangulated direction set.
 *
 * Everything that depends on the light is folded once per camera and
 * light (ptlf_model_prepare): the nine weights with scales and biases, the
 * normalised light for the horizon test, the visibility triangle and its
 * three weights. Per pixel: a 9-term dot product of bytes, a 3-term
 * integer horizon test and three bit reads.
 *
 * Compiled in when PTLF_MODEL is 1 (default); a viewer that does not call
 * these functions links none of it (--gc-sections).
 */
#include "ptlf_internal.h"

#ifndef PTLF_MODEL
#define PTLF_MODEL 1
#endif

#if PTLF_MODEL

/* The exact triple product (p x q) . r of vectors with components below
 * 2^15 in magnitude: below 2^47, 64-bit. */
static int64_t det3(const int32_t p[3], const int32_t q[3], const int32_t r[3])
{
    return ((int64_t)p[1] * q[2] - (int64_t)p[2] * q[1]) * r[0] +
           ((int64_t)p[2] * q[0] - (int64_t)p[0] * q[2]) * r[1] +
           ((int64_t)p[0] * q[1] - (int64_t)p[1] * q[0]) * r[2];
}

static void vdir_at(const uint8_t *v, uint32_t i, int32_t out[3])
{
    const uint8_t *p = v + 8 + 8 * (size_t)i;
    out[0] = ptlf_lei16(p);
    out[1] = ptlf_lei16(p + 2);
    out[2] = ptlf_lei16(p + 4);
}

/* V1-V4 of spec §15.3 (R33) over the whole chunk. */
static ptlf_status check_vdir(const uint8_t *v, size_t len, uint32_t *dcount)
{
    uint32_t D, T, i, t;
    const uint8_t *tri;
    if (!v || len < 8)
        return PTLF_E_LIGHTS;
    D = ptlf_le32(v);
    T = ptlf_le32(v + 4);
    if (D < 4 || D > 2562 || T < 1 || T > 2 * D ||
        (uint64_t)len != 8 + 8 * (uint64_t)D + 6 * (uint64_t)T)
        return PTLF_E_LIGHTS; /* V1 */
    for (i = 0; i < D; i++) {
        int32_t d[3];
        int64_t n;
        vdir_at(v, i, d);
        n = (int64_t)d[0] * d[0] + (int64_t)d[1] * d[1] + (int64_t)d[2] * d[2] -
            ((int64_t)1 << 28);
        if (n > ((int64_t)1 << 18) || n < -((int64_t)1 << 18))
            return PTLF_E_LIGHTS; /* V2 */
        if (ptlf_le16(v + 8 + 8 * (size_t)i + 6) != 0)
            return PTLF_E_RESERVED;
    }
    tri = v + 8 + 8 * (size_t)D;
    for (t = 0; t < T; t++) {
        uint32_t a = ptlf_le16(tri + 6 * (size_t)t),
                 b = ptlf_le16(tri + 6 * (size_t)t + 2),
                 c = ptlf_le16(tri + 6 * (size_t)t + 4);
        int32_t pa[3], pb[3], pc[3];
        if (a >= D || b >= D || c >= D || a == b || b == c || a == c)
            return PTLF_E_LIGHTS; /* V3 */
        vdir_at(v, a, pa);
        vdir_at(v, b, pb);
        vdir_at(v, c, pc);
        if (det3(pa, pb, pc) <= 0)
            return PTLF_E_LIGHTS; /* V4 */
    }
    *dcount = D;
    return PTLF_OK;
}

/* floor(16384 * d / sum) for 0 <= d <= sum, sum > 0, d < 2^45. */
static uint16_t weight14(int64_t d, int64_t sum)
{
    return (uint16_t)ptlf_udiv64((uint64_t)d << 14, (uint64_t)sum);
}

ptlf_status ptlf_model_prepare(const ptlf_model_params *mp,
                               const int32_t light[3], ptlf_model_setup *s)
{
    ptlf_camera one;
    ptlf_relight_setup rs;
    const uint8_t *m;
    int32_t l[3], mono[PTLF_MODEL_K_MAX], lx, ly, lz;
    uint32_t kk = 0, j;
    ptlf_status st;
    if (!mp || !mp->modl || !mp->quan || !light || !s)
        return PTLF_E_ARGUMENT;
    m = mp->modl;
    if (m[0] != 1 || m[1] != 9 || m[2] > 1 || m[3] > 1)
        return PTLF_E_MODEL; /* P1-P4 */
    for (j = 4; j < 16; j++)
        if (m[j] != 0)
            return PTLF_E_RESERVED;
    s->coef_count = m[1];
    s->horizon = m[2];
    s->visibility = m[3];
    s->dir_count = 0;
    for (j = 0; j < s->coef_count; j++) {
        const uint8_t *q = mp->quan + 8 * (size_t)j;
        uint32_t sc = ptlf_le32(q);
        int32_t b = ptlf_lei16(q + 4);
        if (sc < 1 || (uint64_t)sc * (uint64_t)(255 + (b < 0 ? -b : b)) >
                          ((uint64_t)1 << 27))
            return PTLF_E_CAMERA; /* Q1 */
        if (ptlf_le16(q + 6) != 0)
            return PTLF_E_RESERVED;
    }
    if (s->visibility) {
        st = check_vdir(mp->vdir, mp->vdir_length, &s->dir_count);
        if (st != PTLF_OK)
            return st;
    }
    /* spec §9.1 through the paper relight's own normalisation: a camera
     * whose scales are all 0 folds nothing else */
    memset(&one, 0, sizeof one);
    st = ptlf_relight_prepare(&one, 0, 0, light, &rs);
    if (st != PTLF_OK)
        return st;
    lx = l[0] = rs.lx_q14;
    ly = l[1] = rs.ly_q14;
    lz = l[2] = rs.lz_q14;
    /* |lx|, |ly|, |lz| <= 2^14: every product below fits in 32 bits */
    mono[0] = 16384;
    mono[1] = lx;
    mono[2] = ly;
    mono[3] = lz;
    mono[4] = ptlf_asr32(lx * ly + 8192, 14);
    mono[5] = ptlf_asr32(ly * lz + 8192, 14);
    mono[6] = ptlf_asr32(lz * lx + 8192, 14);
    mono[7] = ptlf_asr32(lx * lx - ly * ly + 8192, 14);
    mono[8] = ptlf_asr32(3 * lz * lz - (1 << 28) + 16384, 15);
    for (j = 0; j < s->coef_count; j++) {
        const uint8_t *q = mp->quan + 8 * (size_t)j;
        int64_t w = ptlf_rshr64((int64_t)ptlf_le32(q) * mono[j], 14);
        s->w[j] = (int32_t)w; /* |w| <= scale < 2^27 */
        kk -= (uint32_t)s->w[j] * (uint32_t)(int32_t)ptlf_lei16(q + 4);
    }
    for (; j < PTLF_MODEL_K_MAX; j++)
        s->w[j] = 0;
    s->k = (int32_t)kk;
    s->l_q14[0] = (int16_t)lx;
    s->l_q14[1] = (int16_t)ly;
    s->l_q14[2] = (int16_t)lz;
    s->vis_all = 1;
    s->omega[0] = 16384;
    s->omega[1] = s->omega[2] = 0;
    s->dir[0] = s->dir[1] = s->dir[2] = 0;
    if (s->visibility) {
        const uint8_t *v = mp->vdir, *tri;
        uint32_t D = s->dir_count, T = ptlf_le32(v + 4), t;
        tri = v + 8 + 8 * (size_t)D;
        for (t = 0; t < T; t++) {
            int32_t a[3], b[3], c[3];
            uint16_t e[3];
            int64_t d0, d1, d2, sum;
            int i;
            for (i = 0; i < 3; i++)
                e[i] = ptlf_le16(tri + 6 * (size_t)t + 2 * (size_t)i);
            vdir_at(v, e[0], a);
            vdir_at(v, e[1], b);
            vdir_at(v, e[2], c);
            d0 = det3(l, b, c);
            d1 = det3(a, l, c);
            d2 = det3(a, b, l);
            if (d0 < 0 || d1 < 0 || d2 < 0)
                continue;
            sum = d0 + d1 + d2; /* > 0: a, b, c independent (V4) */
            s->omega[0] = weight14(d0, sum);
            s->omega[1] = weight14(d1, sum);
            s->omega[2] = (uint16_t)(16384 - s->omega[0] - s->omega[1]);
            for (i = 0; i < 3; i++)
                s->dir[i] = e[i];
            s->vis_all = 0;
            break;
        }
    }
    return PTLF_OK;
}

/* Horizon test of spec §15.5: 1 when the light is above the pixel's
 * octahedral normal (codes cu, cv). */
static int above_horizon(const ptlf_model_setup *s, uint32_t cu, uint32_t cv)
{
    int32_t U = (int32_t)(2 * cu) - 255, V = (int32_t)(2 * cv) - 255;
    int32_t au = U < 0 ? -U : U, av = V < 0 ? -V : V, nx, ny, nz = 255 - au - av;
    if (nz >= 0) {
        nx = U;
        ny = V;
    } else {
        nx = U < 0 ? av - 255 : 255 - av;
        ny = V < 0 ? au - 255 : 255 - au;
    }
    /* |n| components <= 255, |l| <= 2^14: below 2^24 */
    return nx * s->l_q14[0] + ny * s->l_q14[1] + nz * s->l_q14[2] > 0;
}

void ptlf_model_pixel(const ptlf_model_setup *s, const ptlf_model_planes *p,
                      size_t q, uint32_t out[3])
{
    size_t plane = (size_t)p->width * p->height;
    uint32_t acc = (uint32_t)s->k, y, v = 16384, j;
    int32_t L;
    for (j = 0; j < s->coef_count; j++)
        acc += (uint32_t)s->w[j] * p->lumq[(size_t)j * plane + q];
    /* |L| < 9 * 2^27 (Q1): two's complement back, then rshr(L, 10) */
    L = acc < 0x80000000u ? (int32_t)acc : -(int32_t)(~acc) - 1;
    L = ptlf_asr32(L + 512, 10);
    y = L < 0 ? 0u : (uint32_t)L;
    if (y > (1u << 17))
        y = 1u << 17;
    if (s->horizon && !above_horizon(s, p->hnrm[q], p->hnrm[plane + q]))
        y = 0;
    if (s->visibility && !s->vis_all) {
        size_t r = ((size_t)p->width + 7) / 8, i = q % p->width,
               row = q / p->width;
        int k;
        v = 0;
        for (k = 0; k < 3; k++) {
            const uint8_t *bp = p->visb + (size_t)s->dir[k] * r * p->height +
                                row * r + i / 8;
            v += ((uint32_t)(*bp >> (i % 8)) & 1u) * s->omega[k];
        }
    }
    y = (y * v + 8192u) >> 14; /* y * v <= 2^31 */
    for (j = 0; j < 3; j++) {
        uint32_t c = (y * p->chroma[(size_t)j * plane + q] + 8192u) >> 14;
        out[j] = c > 255u ? 255u : c;
    }
}

ptlf_status ptlf_model_rows(const ptlf_model_setup *s,
                            const ptlf_model_planes *p, uint32_t row0,
                            uint32_t rows, ptlf_pixel_format fmt, void *dst,
                            size_t stride)
{
    size_t bpp = fmt == PTLF_RGB565 ? 2u : 3u;
    uint32_t r, i, w;
    if (!s || !p || !dst || !p->lumq || !p->chroma ||
        (s->horizon && !p->hnrm) || (s->visibility && !p->visb) ||
        (fmt != PTLF_RGB888 && fmt != PTLF_RGB565))
        return PTLF_E_ARGUMENT;
    if (row0 > p->height || rows > p->height - row0)
        return PTLF_E_ARGUMENT;
    w = p->width;
    if (stride < (size_t)w * bpp)
        return PTLF_E_BUFFER;
    for (r = 0; r < rows; r++) {
        uint8_t *o = (uint8_t *)dst + (size_t)r * stride;
        size_t base = (size_t)(row0 + r) * w;
        for (i = 0; i < w; i++) {
            uint32_t c[3];
            ptlf_model_pixel(s, p, base + i, c);
            if (fmt == PTLF_RGB888) {
                o[3 * (size_t)i] = (uint8_t)c[0];
                o[3 * (size_t)i + 1] = (uint8_t)c[1];
                o[3 * (size_t)i + 2] = (uint8_t)c[2];
            } else {
                uint16_t v = (uint16_t)((c[0] >> 3) << 11 | (c[1] >> 2) << 5 |
                                        (c[2] >> 3));
                memcpy(o + 2 * (size_t)i, &v, 2);
            }
        }
    }
    return PTLF_OK;
}

#endif
