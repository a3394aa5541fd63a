/*
 * render_rows.c - the novel-view renderer's per-pixel work and its loop
 * (render.c, steps 1 and 4): the view ray and the camera-sphere triangle
 * it enters through, the resident cameras, the surface search of
 * render_depth.c, the relight and blend of the taps, the caller's strips.
 */
#include "render_probe.h"

/* Resident camera c, loading it into the least recently used slot. */
static ptlf_status get_slot(ptlf_renderer *r, uint32_t c, rslot **out)
{
    rslot *sl = (rslot *)r->slots, *victim = 0;
    uint32_t i;
    ptlf_status s;
    r->clock++;
    for (i = 0; i < r->slot_count; i++) {
        if (sl[i].camera == c) {
            victim = &sl[i];
            break;
        }
        if (!victim || sl[i].stamp < victim->stamp)
            victim = &sl[i];
    }
    if (victim->camera != c) {
        victim->camera = PTLF_GLOBAL;
        s = ptlf_get_camera(r->dec, c, &victim->cam);
        if (s == PTLF_OK)
            s = ptlf_decode_camera(r->dec, c, &victim->planes, victim->buf,
                                   r->slot_buffer, PTLF_DECODE_NO_CRC);
        if (s == PTLF_E_BUFFER && r->in_place_only)
            s = PTLF_E_UNSUPPORTED; /* compressed planes need buffers */
        if (s != PTLF_OK)
            return s;
        victim->camera = c;
        victim->frame = 0;
        r->loads++;
    }
    if (victim->frame != r->frame) {
        int32_t lc[3];
        ptlf_world_to_camera(&victim->cam, r->light_q16, lc);
        if (lc[0] == 0 && lc[1] == 0 && lc[2] == 0)
            lc[2] = 1;
#if PTLF_MODEL
        /* profile 3: §15.5's weights, light and visibility triangle, once
         * per camera and view */
        if (r->dec->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL)
            s = ptlf_model_prepare(r->dec, c, lc, SLOT_SETUP(victim));
        else
#endif
        s = ptlf_relight_prepare(&victim->cam, r->has_back, r->tau_q14, lc,
                                 SLOT_SETUP(victim));
        if (s != PTLF_OK)
            return s;
        victim->frame = r->frame;
#if PTLF_RENDER_FAST
        /* a new light: nothing relit yet */
        for (i = 0; i < (uint32_t)2 << victim->cache_bits; i++)
            victim->cache[i].q = CACHE_EMPTY;
#endif
    }
    victim->stamp = r->clock;
    *out = victim;
    return PTLF_OK;
}

/* The triangle the ray enters through, with q14 barycentric weights:
 * three dot products per triangle tried (the terms set_view folded). */
#if PTLF_RENDER_FAST
#define TRI_INLINE static inline /* the stack is not tight there */
#else
#define TRI_INLINE OUT_OF_LINE static
#endif
TRI_INLINE int find_triangle(ptlf_renderer *r, const int32_t dir[3],
                                     uint32_t *tri, int32_t w[3])
{
    const rtri *tr = (const rtri *)r->tris;
    uint32_t n = r->triangle_count, i, k;
    for (k = 0; k < n; k++) {
        /* n[] below 2^30 per component, dir q30: sums below 2^62 */
        int64_t det, uu, vv, inv;
        int sh;
        /* Coherent rays: try the previous pixel's triangle first. */
        i = k == 0 ? r->last_tri : (k <= r->last_tri ? k - 1 : k);
        if (i >= n || !tr[i].ahead)
            continue;
        det = dot_32(tr[i].n, dir); /* <= 0: back face, or edge-on */
        if (det <= 0)
            continue;
        /* The folded terms are rounded (each dot product by under 3 2^30),
         * so the edge tests take a little more than that: neighbouring
         * triangles overlap by a hair instead of leaving gaps. */
        uu = dot_32(tr[i].n + 3, dir);
        if (uu < -EDGE_SLACK)
            continue;
        vv = dot_32(tr[i].n + 6, dir);
        if (vv < -EDGE_SLACK || uu + vv > det + EDGE_SLACK)
            continue;
        if (uu < 0)
            uu = 0;
        if (vv < 0)
            vv = 0;
        if (uu > det)
            uu = det;
        /* Barycentrics in q14 through one reciprocal, the operands
         * shifted (floors, all >= 0) until det < 2^40 and the products
         * fit. */
        sh = bit_length((uint64_t)det) - 40;
        if (sh > 0) {
            det >>= sh;
            uu >>= sh;
            vv >>= sh;
        }
        inv = ptlf_sdiv64((int64_t)16384 << 40, det);
        w[1] = (int32_t)((uu * inv) >> 40);
        w[2] = (int32_t)((vv * inv) >> 40);
        if (w[1] + w[2] > 16384)
            w[2] = 16384 - w[1];
        w[0] = 16384 - w[1] - w[2];
        r->last_tri = *tri = i;
        return 1; /* the camera sphere is convex: the first front face hit */
    }
    return 0;
}

#if PTLF_RENDER_FAST
/* Cache entry c of slot s relit for camera pixel q. Out of line: only a
 * miss pays for the call (most taps are hits). */
OUT_OF_LINE static const uint8_t *relit_miss(const rslot *s, uint32_t q,
                                             rcache *c)
{
    uint32_t o[3];
    PTLF_PIXEL(SLOT_SETUP(s), &s->planes, q, o);
    c->q = q;
    c->rgb[0] = (uint8_t)o[0];
    c->rgb[1] = (uint8_t)o[1];
    c->rgb[2] = (uint8_t)o[2];
    return c->rgb;
}

/* Camera pixel q, cache entry e of slot s: its colour, relit now when the
 * entry holds another pixel (or none). */
static inline const uint8_t *relit(const rslot *s, uint32_t q, uint32_t e)
{
    rcache *c = &s->cache[e];
    return c->q == q ? c->rgb : relit_miss(s, q, c);
}
#endif

/* Bilinear relight of a probe's taps in camera slot s (wsum > 0): each
 * tap from the slot's cache of this frame's relit pixels when it is
 * there (builds for size relight every tap). */
static void relight_taps(const rslot *s, const probe *pr, uint32_t rgb[3])
{
    uint32_t acc[3] = {0, 0, 0};
    int i, k;
#if PTLF_RENDER_FAST
    uint32_t half = (uint32_t)1 << s->cache_bits, m = half - 1;
    uint32_t w = s->planes.width; /* q below 2^26 */
    uint32_t x0 = pr->x[0], x1 = pr->x[1], y0 = pr->y[0], y1 = pr->y[1];
    uint32_t e0 = (y0 & 1) * half, e1 = (y1 & 1) * half;
    if (pr->wsum == 65536) {
        /* all four taps foreground: no weight is zero, a shift at the end
         * (one loop for both cases through a shared tap helper measured
         * 4% more instructions per pixel) */
        const uint8_t *c0 = relit(s, y0 * w + x0, e0 + (x0 & m));
        const uint8_t *c1 = relit(s, y0 * w + x1, e0 + (x1 & m));
        const uint8_t *c2 = relit(s, y1 * w + x0, e1 + (x0 & m));
        const uint8_t *c3 = relit(s, y1 * w + x1, e1 + (x1 & m));
        for (k = 0; k < 3; k++)
            rgb[k] = (pr->w[0] * c0[k] + pr->w[1] * c1[k] + pr->w[2] * c2[k] +
                      pr->w[3] * c3[k] + 32768) >> 16;
        return;
    }
    for (i = 0; i < 4; i++) {
        uint32_t x = i & 1 ? x1 : x0, y = i >> 1 ? y1 : y0;
        const uint8_t *c;
        if (!pr->w[i])
            continue;
        c = relit(s, y * w + x, (i >> 1 ? e1 : e0) + (x & m));
        for (k = 0; k < 3; k++)
            acc[k] += pr->w[i] * c[k];
    }
#else
    for (i = 0; i < 4; i++) {
        uint32_t o[3];
        if (!pr->w[i])
            continue;
        PTLF_PIXEL(SLOT_SETUP(s), &s->planes,
                   (size_t)pr->y[i >> 1] * s->planes.width + pr->x[i & 1], o);
        for (k = 0; k < 3; k++)
            acc[k] += pr->w[i] * o[k];
    }
#endif
    for (k = 0; k < 3; k++) /* all four taps foreground: a shift */
        rgb[k] = pr->wsum == 65536 ? (acc[k] + 32768) >> 16
                                   : (acc[k] + pr->wsum / 2) / pr->wsum;
}


/* What a row carries from pixel to pixel: the previous pixel's triangle
 * and its cameras' slots (valid while no camera was loaded since), and
 * how the hit distance changed from the pixel before. */
typedef struct row_state {
    rslot *sl[3];
    uint32_t tri, loads;
    int valid;
    int64_t dt;
} row_state;

#if PTLF_RENDER_FAST
/* Does the ray through (sx, sy) clearly miss the object's bounding
 * sphere? Its angle to the sphere's centre is then over the angle the
 * (slightly enlarged) sphere subtends: with g = -e.d for e the unit eye
 * vector, g <= 0 or g^2 < cos^2 |d|^2 (view_cull). In q12, which the
 * enlargement leaves room for; image-plane offsets of 4 and more are
 * left to the exact test. */
static int culled(const ptlf_renderer *r, int32_t sx, int32_t sy)
{
    int64_t g, d2;
    int32_t x12, y12;
    if (r->cull_c2_q24 <= 0 || sx >= (1 << 18) || sx <= -(1 << 18) ||
        sy >= (1 << 18) || sy <= -(1 << 18))
        return 0;
    x12 = ptlf_asr32(sx, 4);
    y12 = ptlf_asr32(sy, 4);
    /* g below 2^28, d2 below 2^30: g^2 and c2 d2 below 2^56 */
    g = -((int64_t)r->cull_q12[0] * 4096 + (int64_t)x12 * r->cull_q12[1] +
          (int64_t)y12 * r->cull_q12[2]);
    if (g <= 0)
        return 1;
    d2 = ((int64_t)1 << 24) + (int64_t)x12 * x12 + (int64_t)y12 * y12;
    return g * g < r->cull_c2_q24 * d2;
}
#endif

/* The view ray through the pixel centre at (sx, sy) (q16) on the image
 * plane, a q30 unit vector. The plane sits at distance 1 along fwd, and
 * right and up are orthonormal, so |d|^2 = 1 + sx^2 + sy^2: one
 * reciprocal square root, no search for the vector's magnitude. */
static void ray_dir(const ptlf_renderer *r, int32_t sx, int32_t sy,
                    int32_t dir[3])
{
    int32_t yr;
    uint64_t q, xn;
    int k, kk;
    q = ((uint64_t)1 << 32) + (uint64_t)((int64_t)sx * sx) +
        (uint64_t)((int64_t)sy * sy);
    /* q = x 4^kk, yr ~ 2^45 / sqrt(x) in (2^29, 2^30]: |d| = sqrt(x)
     * 2^kk / 2^16 */
    yr = (int32_t)RSQRT_NORM(q, &xn, &kk);
    for (k = 0; k < 3; k++) {
        /* the unnormalised direction in q23 (below 2^31), then scaled by
         * 1/|d|: q23 * 2^23 y / (2^45 2^kk) is q30 */
        int32_t d23 = (int32_t)ptlf_asr64((int64_t)r->fwd[k] * 65536 +
                                              (int64_t)sx * r->right[k] +
                                              (int64_t)sy * r->up[k],
                                          23);
        int64_t c = ptlf_asr64((int64_t)d23 * yr, (unsigned)(22 + kk));
        dir[k] = (int32_t)(c > (1 << 30) ? (1 << 30)
                           : c < -(1 << 30) ? -(1 << 30) : c);
    }
}

/* One pixel: returns 1 and its colour, or 0 for background. */
static ptlf_status shade_pixel(ptlf_renderer *r, row_state *st, uint32_t x,
                               uint32_t y, uint8_t out[3], int *hit)
{
    const rcam *cams = (const rcam *)r->cams;
    const rtri *tr = (const rtri *)r->tris;
    int64_t t_in, t_out, b, cc, disc, t = 0;
    int32_t dir[3], sx, sy;
    uint32_t tri, k;
    pix P;
    probe pm;
    int found = 0, pm_ok = 0, m, same;
    ptlf_status s;
    *hit = 0;
    /* (2x + 1 - W) tan / H, through the per-view step tan / H in q32;
     * set_view keeps both half angles' tangents at most 100, so |sx|,
     * |sy| < 2^23 (q16) */
    sx = (int32_t)ptlf_asr64(((int64_t)(2 * x + 1) - (int64_t)r->width) *
                                 r->pixel_step_q32,
                             16);
    sy = (int32_t)ptlf_asr64(((int64_t)r->height - (int64_t)(2 * y + 1)) *
                                 r->pixel_step_q32,
                             16);
#if PTLF_RENDER_FAST
    if (culled(r, sx, sy))
        return PTLF_OK;
#endif
    ray_dir(r, sx, sy, dir);
    /* Chord through the object's bounding sphere (q16 distances). */
    b = dot_q30(r->eye, dir);
    cc = 0;
    for (k = 0; k < 3; k++)
        cc += (int64_t)r->eye[k] * r->eye[k];
    cc -= (int64_t)r->object_q16 * r->object_q16;
    disc = b * b - cc;
    if (disc <= 0)
        return PTLF_OK;
    disc = (int64_t)FAST_SQRT((uint64_t)disc); /* 2^-24: a bound, not an answer */
    t_in = -b - disc;
    t_out = -b + disc;
    if (t_out <= 0)
        return PTLF_OK;
    if (t_in < 0)
        t_in = 0;
    if (!find_triangle(r, dir, &tri, P.w))
        return PTLF_OK;
    P.main_cam = 0;
    P.tol = r->object_q16 / 32 + 64;
    same = st->valid && st->tri == tri && st->loads == r->loads;
    for (m = 0; m < 3; m++) {
        const rcam *c = &cams[tr[tri].cam[m]];
        if (same) {
            /* same triangle, same slots: only keep them fresh for LRU */
            P.sl[m] = st->sl[m];
            P.sl[m]->stamp = ++r->clock;
        } else {
            s = get_slot(r, tr[tri].cam[m], &P.sl[m]);
            if (s != PTLF_OK)
                return s;
        }
        P.c[m] = c;
        for (k = 0; k < 3; k++)
            P.dc[m][k] = (int32_t)dot_q30(c->ax[k], dir);
        if (P.w[m] > P.w[P.main_cam])
            P.main_cam = m;
    }
    memcpy(st->sl, P.sl, sizeof st->sl);
    st->tri = tri;
    st->loads = r->loads;
    st->valid = 1;
    /* Iterative refinement from the neighbour's hit when there is one;
     * else, or when it fails, ray marching. */
    {
        /* start where the row's last two hits point to */
        int64_t t0 = r->prev_hit ? r->prev_t + st->dt : t_in;
        if (t0 <= t_in || t0 >= t_out)
            t0 = r->prev_hit && r->prev_t > t_in && r->prev_t < t_out
                     ? r->prev_t
                     : t_in;
        found = ptlf_refine_hit(&P, t0, t_in, t_out, &t, &pm);
    }
    pm_ok = found;
    if (!found) {
        /* Ray march to the first point that is not free space, in steps
         * of 1/30 of the bounding sphere's diameter (rays grazing it take
         * few); then the refinement inside the bracket, or bisection when
         * that fails. */
        int64_t step = 2 * r->object_q16 / MARCH_STEPS, lo = t_in,
                hi = t_in;
        int j;
        if (step < 1)
            step = 1;
        for (;;) {
            if (ptlf_ray_is_free(&P, hi, &pm, &pm_ok)) {
                if (hi >= t_out)
                    break;
                lo = hi;
                hi = t_out - hi > step ? hi + step : t_out;
                continue;
            }
            found = 2;
            r->marched++;
            t = hi;
            if (hi == t_in || ptlf_refine_hit(&P, hi, lo, hi, &t, &pm))
                break;
            for (j = 0; j < BISECT_STEPS; j++) {
                int64_t mid = lo + ((hi - lo) >> 1); /* hi > lo */
                if (ptlf_ray_is_free(&P, mid, &pm, &pm_ok)) {
                    lo = mid;
                    pm_ok = 0; /* pm is not at hi: shading looks again */
                } else {
                    hi = mid;
                }
            }
            t = hi;
            break;
        }
    }
    if (found == 1)
        r->refined++;
    st->dt = r->prev_hit && found ? t - r->prev_t : 0;
    r->prev_hit = found;
    r->prev_t = t;
    if (!found)
        return PTLF_OK;
    /* Visibility, then Eq. 9 over the cameras that see the point. */
    {
        uint32_t acc[3] = {0, 0, 0}, wsum = 0, rgb_best[3] = {0, 0, 0};
        int64_t best_f = INT64_MAX;
        for (m = 0; m < 3; m++) {
            probe po, *pr = &po;
            uint32_t rgb[3];
            int64_t af;
            /* A camera at the blend floor has no weight left: skip its
             * projection and relight (the main camera has at least a
             * third). */
            if (m == P.main_cam) {
                if (pm_ok)
                    pr = &pm; /* the search's last look at the point */
                else if (!PROBE_AT(P.c[m], &P.sl[m]->planes, P.dc[m], t, pr))
                    continue;
            } else if (P.w[m] <= BLEND_FLOOR ||
                       !PROBE_AT(P.c[m], &P.sl[m]->planes, P.dc[m], t, pr)) {
                continue;
            }
            if (pr->f == NO_SURFACE)
                continue;
            af = pr->f < 0 ? -pr->f : pr->f;
            relight_taps(P.sl[m], pr, rgb);
            if (af < best_f) {
                best_f = af;
                memcpy(rgb_best, rgb, sizeof rgb);
            }
            if (pr->f > P.tol)
                continue; /* an occluder in front of the point */
            {
                /* 0 at the floor, the weight itself from twice the floor
                 * (cameras at or under it were skipped above; the main
                 * camera has at least a third) */
                uint32_t wb = P.w[m] >= 2 * BLEND_FLOOR
                                  ? (uint32_t)P.w[m]
                                  : 2 * (uint32_t)(P.w[m] - BLEND_FLOOR);
                for (k = 0; k < 3; k++)
                    acc[k] += wb * rgb[k];
                wsum += wb;
            }
        }
        if (best_f == INT64_MAX)
            return PTLF_OK;
        for (k = 0; k < 3; k++)
            out[k] = (uint8_t)(wsum == 16384 ? (acc[k] + 8192) >> 14
                               : wsum ? (acc[k] + wsum / 2) / wsum
                                      : rgb_best[k]);
        *hit = 1;
    }
    return PTLF_OK;
}

ptlf_status ptlf_render_rows(ptlf_renderer *r, uint32_t row0, uint32_t rows,
                             ptlf_pixel_format fmt, void *dst, size_t stride)
{
    size_t bpp = fmt == PTLF_RGB565 ? 2u : 3u;
    uint32_t y, x;
    row_state st;
    if (!r || r->state != PTLF_STATE_OPEN || r->frame == 0 || !dst ||
        (fmt != PTLF_RGB888 && fmt != PTLF_RGB565))
        return PTLF_E_ARGUMENT;
    if (r->sticky != PTLF_OK)
        return r->sticky;
    if (row0 > r->height || rows > r->height - row0)
        return PTLF_E_ARGUMENT;
    if (stride < (size_t)r->width * bpp)
        return PTLF_E_BUFFER;
    memset(&st, 0, sizeof st);
    for (y = 0; y < rows; y++) {
        uint8_t *o = (uint8_t *)dst + (size_t)y * stride;
        r->prev_hit = 0;
        st.dt = 0;
        for (x = 0; x < r->width; x++) {
            uint8_t rgb[3];
            int hit;
            ptlf_status s = shade_pixel(r, &st, x, row0 + y, rgb, &hit);
            if (s != PTLF_OK) {
                r->sticky = s;
                return s;
            }
            if (!hit) {
                rgb[0] = r->background[0];
                rgb[1] = r->background[1];
                rgb[2] = r->background[2];
                r->misses++;
            }
            if (fmt == PTLF_RGB888) {
                o[3 * x] = rgb[0];
                o[3 * x + 1] = rgb[1];
                o[3 * x + 2] = rgb[2];
            } else {
                uint16_t v = (uint16_t)((rgb[0] >> 3) << 11 |
                                        (rgb[1] >> 2) << 5 | (rgb[2] >> 3));
                memcpy(o + 2 * x, &v, 2);
            }
        }
    }
    return PTLF_OK;
}
