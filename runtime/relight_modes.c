/*
 * relight_modes.c - the RTI viewer's enhancement modes in fixed point:
 * diffuse gain, specular enhancement and the normals view (formulas of
 * RTIViewer, shared/notes/ptm-format.md). They are informative, not part
 * of the bit-exact relight of spec §9, and cost a division and a square
 * root per pixel for the normal of the polynomial's maximum.
 *
 * Units: coefficients a_k in q24 luminance (as in §9), directions in q14.
 */
#include "ptlf_internal.h"

/* cos and sin of 2*pi*i/32 in q14: the unit circle, searched for the
 * luminance maximum when the polynomial has none inside the disk. */
static const int16_t circle_q14[32][2] = {
    {16384, 0},      {16069, 3196},   {15137, 6270},   {13623, 9102},
    {11585, 11585},  {9102, 13623},   {6270, 15137},   {3196, 16069},
    {0, 16384},      {-3196, 16069},  {-6270, 15137},  {-9102, 13623},
    {-11585, 11585}, {-13623, 9102},  {-15137, 6270},  {-16069, 3196},
    {-16384, 0},     {-16069, -3196}, {-15137, -6270}, {-13623, -9102},
    {-11585, -11585}, {-9102, -13623}, {-6270, -15137}, {-3196, -16069},
    {0, -16384},     {3196, -16069},  {6270, -15137},  {9102, -13623},
    {11585, -11585}, {13623, -9102},  {15137, -6270},  {16069, -3196}};


/* Luminance (q24) of coefficients a at (x, y) in q14. */
static int64_t eval_q24(const int64_t a[6], int32_t x, int32_t y)
{
    int64_t m0 = ptlf_rshr64((int64_t)x * x, 14);
    int64_t m1 = ptlf_rshr64((int64_t)y * y, 14);
    int64_t m2 = ptlf_rshr64((int64_t)x * y, 14);
    return ptlf_rshr64(a[0] * m0 + a[1] * m1 + a[2] * m2 + a[3] * x +
                           a[4] * y + a[5] * 16384,
                       14);
}

/* Direction (q14) of maximum luminance: the stationary point where it is a
 * maximum inside the unit disk, else the best of 32 points on the circle. */
static void max_direction(const int64_t a[6], int32_t n[3])
{
    int64_t den = 4 * a[0] * a[1] - a[2] * a[2]; /* q48 */
    if (den > 0 && a[0] < 0) {
        int64_t nu = a[2] * a[4] - 2 * a[1] * a[3]; /* q48 */
        int64_t nv = a[2] * a[3] - 2 * a[0] * a[4];
        int64_t d = ptlf_asr64(den, 20); /* q28: room for the << 14 */
        if (d > 0) {
            int64_t u = ptlf_sdiv64(ptlf_asr64(nu, 20) * 16384, d);
            int64_t v = ptlf_sdiv64(ptlf_asr64(nv, 20) * 16384, d);
            if (u >= -16384 && u <= 16384 && v >= -16384 && v <= 16384) {
                int64_t r2 = u * u + v * v; /* q28 */
                if (r2 <= ((int64_t)1 << 28)) {
                    n[0] = (int32_t)u;
                    n[1] = (int32_t)v;
                    n[2] = (int32_t)ptlf_isqrt64(
                        (uint64_t)(((int64_t)1 << 28) - r2));
                    return;
                }
            }
        }
    }
    {
        int i, best = 0;
        int64_t lbest = eval_q24(a, circle_q14[0][0], circle_q14[0][1]);
        for (i = 1; i < 32; i++) {
            int64_t l = eval_q24(a, circle_q14[i][0], circle_q14[i][1]);
            if (l > lbest) {
                lbest = l;
                best = i;
            }
        }
        n[0] = circle_q14[best][0];
        n[1] = circle_q14[best][1];
        n[2] = 0;
    }
}

static uint8_t clamp_byte(int64_t v)
{
    return (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
}

/* Luminance q24 and a q14 chroma weight -> byte: min(255, L * w). */
static uint8_t shade(int64_t l_q24, int64_t w_q14)
{
    int64_t y = l_q24 > 0 ? ptlf_rshr64(l_q24, 10) : 0; /* q14 */
    return clamp_byte(ptlf_rshr64(y * w_q14, 28));
}

void ptlf_mode_defaults(ptlf_mode_params *mp)
{
    if (!mp)
        return;
    mp->mode = PTLF_MODE_DEFAULT;
    mp->gain_q8 = 512;    /* 2.0 */
    mp->kd_q14 = 6554;    /* 0.4 */
    mp->ks_q14 = 11469;   /* 0.7 */
    mp->exponent = 75;
}

ptlf_status ptlf_relight_rows_mode(const ptlf_relight_setup *s,
                                   const ptlf_camera *cam,
                                   const ptlf_planes *p,
                                   const ptlf_mode_params *mp, uint32_t row0,
                                   uint32_t rows, ptlf_pixel_format fmt,
                                   void *dst, size_t stride)
{
    size_t plane, bpp = fmt == PTLF_RGB565 ? 2u : 3u;
    uint32_t r, i, w;
    int32_t h[3] = {0, 0, 0};
    int64_t gain, one_minus_g;
#if PTLF_MODEL
    /* Profile 3: §15.5 is its default; the enhancements are defined on
     * the paper's biquadratic (the normal of its maximum), which QUAD9
     * with its horizon cut and visibility has no counterpart of. */
    if (s && s->model && mp && mp->mode != PTLF_MODE_DEFAULT)
        return mp->mode > PTLF_MODE_NORMALS ? PTLF_E_ARGUMENT
                                            : PTLF_E_UNSUPPORTED;
    if (s && s->model && mp && cam)
        return ptlf_relight_rows(s, p, row0, rows, fmt, dst, stride);
#endif
    if (!s || !cam || !p || !mp || !dst || !p->lum_front || !p->chroma ||
        (s->use_back && !p->lum_back) ||
        (fmt != PTLF_RGB888 && fmt != PTLF_RGB565) ||
        mp->mode > PTLF_MODE_NORMALS || mp->gain_q8 < 256 ||
        mp->gain_q8 > 2560 || mp->kd_q14 > 16384 || mp->ks_q14 > 16384 ||
        mp->exponent < 1 || mp->exponent > 1000)
        return PTLF_E_ARGUMENT;
    if (mp->mode == PTLF_MODE_DEFAULT)
        return ptlf_relight_rows(s, p, row0, rows, fmt, dst, stride);
    if (row0 > p->height || rows > p->height - row0)
        return PTLF_E_ARGUMENT;
    w = p->width;
    if (stride < (size_t)w * bpp)
        return PTLF_E_BUFFER;
    plane = (size_t)w * p->height;
    gain = mp->gain_q8;
    one_minus_g = 256 - gain; /* q8 */
    if (mp->mode == PTLF_MODE_SPECULAR) {
        /* Half vector between the light and the viewer (0, 0, 1). */
        int64_t hx = s->lx_q14, hy = s->ly_q14, hz = (int64_t)s->lz_q14 + 16384;
        uint32_t len = (uint32_t)ptlf_isqrt64((uint64_t)(hx * hx + hy * hy + hz * hz));
        if (len == 0)
            len = 1;
        /* |h| <= 2^15 q14: 32-bit quotients */
        h[0] = (int32_t)(hx * 16384) / (int32_t)len;
        h[1] = (int32_t)(hy * 16384) / (int32_t)len;
        h[2] = (int32_t)(hz * 16384) / (int32_t)len;
    }
    for (r = 0; r < rows; r++) {
        uint8_t *o = (uint8_t *)dst + (size_t)r * stride;
        size_t base = (size_t)(row0 + r) * w;
        for (i = 0; i < w; i++) {
            size_t q = base + i;
            int64_t a[6], l;
            int32_t n[3];
            uint8_t rgb[3];
            int k, c;
            /* The blended coefficient vector of paper Eq. 10. */
            for (k = 0; k < 6; k++) {
                int64_t af = 0, ab = 0;
                if (s->use_front)
                    af = (int64_t)cam->scale_q24[0][k] *
                         ((int32_t)p->lum_front[(size_t)k * plane + q] -
                          cam->bias[0][k]);
                if (s->use_back)
                    ab = (int64_t)cam->scale_q24[1][k] *
                         ((int32_t)p->lum_back[(size_t)k * plane + q] -
                          cam->bias[1][k]);
                a[k] = ptlf_rshr64(af * (16384 - s->alpha_q14) +
                                       ab * s->alpha_q14,
                                   14);
            }
            max_direction(a, n);
            if (mp->mode == PTLF_MODE_NORMALS) {
                for (c = 0; c < 3; c++)
                    rgb[c] = clamp_byte(
                        ((int64_t)(n[c] + 16384) * 255 + 16384) >> 15);
            } else if (mp->mode == PTLF_MODE_DIFFUSE_GAIN) {
                int64_t nu = n[0], nv = n[1], b[6];
                b[0] = ptlf_rshr64(a[0] * gain, 8);
                b[1] = ptlf_rshr64(a[1] * gain, 8);
                b[2] = ptlf_rshr64(a[2] * gain, 8);
                b[3] = ptlf_rshr64(
                           ptlf_rshr64(2 * a[0] * nu + a[2] * nv, 14) *
                               one_minus_g,
                           8) +
                       a[3];
                b[4] = ptlf_rshr64(
                           ptlf_rshr64(2 * a[1] * nv + a[2] * nu, 14) *
                               one_minus_g,
                           8) +
                       a[4];
                b[5] = ptlf_rshr64(
                           ptlf_rshr64(
                               ptlf_rshr64(a[0] * nu, 14) * nu +
                                   ptlf_rshr64(a[1] * nv, 14) * nv +
                                   ptlf_rshr64(a[2] * nu, 14) * nv,
                               14) *
                               one_minus_g,
                           8) +
                       ptlf_rshr64((a[3] - b[3]) * nu + (a[4] - b[4]) * nv,
                                   14) +
                       a[5];
                l = eval_q24(b, s->lx_q14, s->ly_q14);
                for (c = 0; c < 3; c++)
                    rgb[c] = shade(l, (int64_t)p->chroma[(size_t)c * plane + q]
                                          << 14);
            } else { /* PTLF_MODE_SPECULAR */
                int64_t d = ptlf_asr64((int64_t)n[0] * h[0] +
                                           (int64_t)n[1] * h[1] +
                                           (int64_t)n[2] * h[2],
                                       14);
                int64_t sp = d < 0 ? 0 : d > 16384 ? 16384 : d, acc = 16384;
                uint32_t e = mp->exponent;
                while (e) { /* clamp(n.h)^exponent, q14 */
                    if (e & 1u)
                        acc = (acc * sp + 8192) >> 14;
                    sp = (sp * sp + 8192) >> 14;
                    e >>= 1;
                }
                l = eval_q24(a, s->lx_q14, s->ly_q14);
                for (c = 0; c < 3; c++) {
                    int64_t wgt =
                        (int64_t)mp->kd_q14 * p->chroma[(size_t)c * plane + q] +
                        (((int64_t)mp->ks_q14 * 255 * acc + 8192) >> 14);
                    rgb[c] = shade(l, wgt);
                }
            }
            if (fmt == PTLF_RGB888) {
                o[3 * i] = rgb[0];
                o[3 * i + 1] = rgb[1];
                o[3 * i + 2] = rgb[2];
            } else {
                uint16_t v = (uint16_t)((rgb[0] >> 3) << 11 |
                                        (rgb[1] >> 2) << 5 | (rgb[2] >> 3));
                memcpy(o + 2 * i, &v, 2);
            }
        }
    }
    return PTLF_OK;
}
