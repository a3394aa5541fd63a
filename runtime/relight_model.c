/*
 * relight_model.c - the light-dependent half of spec 1.1 §15.5, profile
 * 3's relight: QUAD9's monomials folded with the camera's QUAN records
 * into nine weights, the normalised light kept for the horizon test, and
 * the VDIR triangle that holds the light with its three weights. The
 * per-pixel half (a 9-term dot product of bytes, a 3-term integer horizon
 * test, three bit reads) is ptlf_model_y / ptlf_model_pixel in
 * ptlf_internal.h, run by relight.c's strip loop and the renderer; the
 * light normalisation (§9.1) is relight.c's, shared with §9.
 *
 * Compiled in when PTLF_MODEL is 1 (default).
 */
#include "ptlf_internal.h"

#if PTLF_MODEL

#ifdef __OPTIMIZE_SIZE__
void ptlf_model_pixel_small(const ptlf_relight_setup *s, const ptlf_planes *p,
                            size_t q, uint32_t out[3])
{
    ptlf_model_pixel(s, p, q, out);
}
#endif

/* floor(16384 * d / sum) for 0 <= d <= sum, sum > 0, d < 2^45. */
static uint16_t weight14(int64_t d, int64_t sum)
{
    return (uint16_t)ptlf_udiv64((uint64_t)d << 14, (uint64_t)sum);
}

/* The first VDIR triangle holding l (d0, d1, d2 >= 0) and its floor
 * weights; vis_all when none does. */
static ptlf_status find_triangle(ptlf_decoder *d, const int32_t l[3],
                                 ptlf_relight_setup *s)
{
    uint32_t t;
    s->vis_all = 1;
    for (t = 0; t < d->vdir_triangles; t++) {
        uint16_t e[3];
        int32_t v[3][3];
        int64_t d0, d1, d2, sum;
        ptlf_status st = ptlf_vdir_triangle(d, t, e, v);
        if (st != PTLF_OK)
            return st;
        d0 = ptlf_det3(l, v[1], v[2]);
        d1 = ptlf_det3(v[0], l, v[2]);
        d2 = ptlf_det3(v[0], v[1], l);
        if (d0 < 0 || d1 < 0 || d2 < 0)
            continue;
        sum = d0 + d1 + d2; /* > 0: the directions are independent (V4) */
        s->omega[0] = weight14(d0, sum);
        s->omega[1] = weight14(d1, sum);
        s->omega[2] = (uint16_t)(16384 - s->omega[0] - s->omega[1]);
        memcpy(s->dir, e, sizeof s->dir);
        s->vis_all = 0;
        break;
    }
    return PTLF_OK;
}

ptlf_status ptlf_model_prepare(ptlf_decoder *d, uint32_t camera,
                               const int32_t light[3], ptlf_relight_setup *s)
{
    uint8_t q[8 * PTLF_MODEL_K_MAX];
    int32_t l[3], mono[PTLF_MODEL_K_MAX], lx, ly, lz;
    uint32_t kk = 0;
    int j;
    ptlf_status st = ptlf_normalise_light(light, l);
    if (st != PTLF_OK)
        return st;
    /* QUAN passed Q1 at open (R32): |W_j| <= s_j < 2^27 */
    st = ptlf_read(d, d->quan_offset + (uint64_t)camera * sizeof q, q,
                   sizeof q);
    if (st != PTLF_OK)
        return ptlf_fail(d, st, PTLF_GLOBAL);
    memset(s, 0, PTLF_SETUP_CORE_SIZE); /* the renderer's slots hold no more */
    s->model = 1;
    s->horizon = d->model[2];
    s->visibility = d->model[3];
    lx = s->lx_q14 = (int16_t)l[0];
    ly = s->ly_q14 = (int16_t)l[1];
    lz = s->lz_q14 = (int16_t)l[2];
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
    for (j = 0; j < PTLF_MODEL_K_MAX; j++) {
        const uint8_t *r = q + 8 * j;
        s->w[j] = (int32_t)ptlf_rshr64((int64_t)ptlf_le32(r) * mono[j], 14);
        /* K = -sum W_j b_j, modulo 2^32 like the sums it starts */
        kk -= (uint32_t)s->w[j] * (uint32_t)(int32_t)ptlf_lei16(r + 4);
    }
    s->k = (int32_t)(kk < 0x80000000u ? (int32_t)kk : -(int32_t)(~kk) - 1);
    s->omega[0] = 16384;
    if (s->visibility) {
        st = find_triangle(d, l, s);
        if (st != PTLF_OK)
            return ptlf_fail(d, st, PTLF_GLOBAL);
    }
    return PTLF_OK;
}

#endif

ptlf_status ptlf_relight_prepare_camera(ptlf_decoder *d, uint32_t camera,
                                        const int32_t light[3],
                                        ptlf_relight_setup *s)
{
    ptlf_camera cam;
    ptlf_status st = ptlf_get_camera(d, camera, &cam);
    if (st != PTLF_OK)
        return st;
    if (!light || !s)
        return PTLF_E_ARGUMENT;
#if PTLF_MODEL
    if (d->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL)
        return ptlf_model_prepare(d, camera, light, s);
#endif
#if PTLF_IMAGE_MODEL
    if (d->profile == PTLF_PROFILE_IMAGE_MODEL)
        return ptlf_image_prepare(d, light, s);
#endif
    return ptlf_relight_prepare(&cam, d->flags & PTLF_FLAG_HAS_BACK,
                                d->tau_q14, light, s);
}
