/*
 * render.c - novel views of a spherical PTM light field (paper §5.2,
 * Eq. 9-10), integer only, into caller strips.
 *
 * Per pixel:
 *  1. the view ray; the camera-sphere triangle it enters through (the
 *     front faces of the camera sphere, as the paper rasterises them) and
 *     its barycentric weights: the three cameras and Eq. 9's w_i;
 *  2. the surface point: iterative refinement with the triangle's main
 *     camera (project the ray point into the camera, read its depth,
 *     rebuild the surface point, project it back onto the ray; secant
 *     steps), started where the row's last hits point to; when that does
 *     not converge, ray marching through the object's bounding sphere to
 *     the first point no camera sees as free space (in front of its
 *     surface or past its silhouette), then the refinement inside that
 *     bracket, or bisection;
 *  3. visibility: a camera whose depth map shows something clearly nearer
 *     than the surface point sees an occluder and is dropped, the weights
 *     renormalised;
 *  4. each remaining camera relit at the point (bilinear over its four
 *     nearest pixels, each by the normative per-pixel arithmetic of spec
 *     §9 with the light in that camera's frame, and kept in the slot's
 *     cache for the neighbours that share it), blended by the weights.
 *
 * Formats: world coordinates q16 in int32 (|x| < 2^22), directions q30,
 * image coordinates q8 (pixel centres at integers), weights q14.
 *
 * The stages, one file each (types and shared helpers in
 * render_internal.h): render.c the workspace, init and the view's setup
 * (the camera-sphere triangles' ray terms, culling) with the fixed-point
 * square roots; render_probe.h what a camera sees at a point of the ray
 * (inlined where fast builds probe); render_depth.c steps 2-3, the search
 * for the surface; render_rows.c step 1 and 4
 * and the loop: each pixel's ray and triangle, the resident cameras, the
 * relight and blend of the taps, the strips.
 */
#include "render_internal.h"

static size_t a64(size_t x) { return (x + 63u) & ~(size_t)63u; }

/* log2 of half the relit-pixel cache's entries: a camera row, up to 512 */
static uint32_t cache_bits(const ptlf_limits *lim)
{
    uint32_t b = 0;
    while (b < CACHE_HALF_MAX_BITS && ((uint32_t)1 << b) < lim->max_width)
        b++;
    return b;
}

static size_t cache_size(const ptlf_limits *lim)
{
    return PTLF_RENDER_FAST ? a64(sizeof(rcache) << (cache_bits(lim) + 1)) : 0;
}

static size_t slot_buffer_size(const ptlf_limits *lim)
{
    size_t px = (size_t)lim->max_width * lim->max_height;
    return a64(6 * px) * 2 + a64(3 * px) + a64(2 * px);
}

#if PTLF_MODEL
/* A slot's plane buffer for this file: the limits' profile 1 need (17
 * bytes a pixel), or the largest camera's when a profile 3 file carries
 * more (16 bytes a pixel plus its visibility bit planes); 0 on error. */
static size_t slot_size(ptlf_decoder *d)
{
    size_t b = slot_buffer_size(&d->lim), need;
    uint32_t c;
    if (d->profile != PTLF_PROFILE_LIGHT_FIELD_MODEL)
        return b;
    for (c = 0; c < d->camera_count; c++) {
        if (ptlf_camera_buffer_size(d, c, &need) != PTLF_OK ||
            need > (size_t)-1 - 64)
            return 0;
        if (a64(need) > b)
            b = a64(need);
    }
    return b;
}
#else
#define slot_size(d) slot_buffer_size(&(d)->lim)
#endif

static size_t workspace_size(const ptlf_limits *lim, uint32_t slots,
                             uint32_t in_place_only, size_t slot_bytes)
{
    size_t n;
    if (!lim || slots < 3 || slots > 4096 || lim->max_cameras < 3 ||
        lim->max_cameras > PTLF_MAX_CAMERAS || lim->max_width < 1 ||
        lim->max_width > PTLF_MAX_DIMENSION || lim->max_height < 1 ||
        lim->max_height > PTLF_MAX_DIMENSION)
        return 0;
    n = a64(sizeof(rcam) * lim->max_cameras) +
        a64(sizeof(rtri) * 2u * lim->max_cameras) +
        a64((sizeof(rslot) + SLOT_SETUP_BYTES) * slots) +
        cache_size(lim) * slots;
    if (!in_place_only) {
        size_t b = slot_bytes;
        if (b == 0 || b > ((size_t)-1 - n) / slots)
            return 0; /* does not fit this address space */
        n += b * slots;
    }
    return n;
}

size_t ptlf_render_workspace_size(const ptlf_limits *lim, uint32_t slots,
                                  uint32_t in_place_only)
{
    return lim ? workspace_size(lim, slots, in_place_only, slot_buffer_size(lim)) : 0;
}

size_t ptlf_render_workspace_size_for(ptlf_decoder *d, uint32_t slots,
                                      uint32_t in_place_only)
{
    if (ptlf_check_open(d) != PTLF_OK)
        return 0;
    return workspace_size(&d->lim, slots, in_place_only,
                          in_place_only ? 1 : slot_size(d));
}

/* The fixed-point square roots (the code: render_internal.h), out of
 * line for the builds for size and the per-view callers. */
uint64_t ptlf_rsqrt_norm(uint64_t v, uint64_t *xo, int *ko)
{
    return rsqrt_norm_inl(v, xo, ko);
}

uint64_t ptlf_fast_sqrt(uint64_t v)
{
    uint64_t x, y;
    int k;
    if (v == 0)
        return 0;
    y = ptlf_rsqrt_norm(v, &x, &k); /* one copy of it where size counts */
    return sqrt_from_rsqrt(x, y, k);
}

/* Unit vector (q30) of v; 0 when v is zero. Once per view (set_view). */
static int normalise_q30(const int64_t v[3], int32_t out[3])
{
    int32_t w[3];
    uint64_t m = 0;
    int64_t n;
    int i, sh;
    for (i = 0; i < 3; i++)
        m |= v[i] < 0 ? 0u - (uint64_t)v[i] : (uint64_t)v[i];
    if (m == 0)
        return 0;
    /* the largest component into [2^28, 2^29) by one shift */
    sh = bit_length(m) - 29;
    for (i = 0; i < 3; i++)
        w[i] = (int32_t)(sh > 0 ? ptlf_asr64(v[i], (unsigned)sh)
                                : v[i] * ((int64_t)1 << -sh));
    /* |w|^2 is in [2^56, 3 2^58): |w| to a relative 2^-24 (once per view,
     * so a division per component costs nothing) */
    n = (int64_t)ptlf_fast_sqrt((uint64_t)dot_32(w, w));
    for (i = 0; i < 3; i++) {
        int64_t c = ptlf_sdiv64((int64_t)w[i] * ((int64_t)1 << 30), n);
        out[i] = (int32_t)(c > (1 << 30) ? (1 << 30)
                           : c < -(1 << 30) ? -(1 << 30) : c);
    }
    return 1;
}

static void cross_32(const int32_t a[3], const int32_t b[3], int64_t o[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        int j = i == 2 ? 0 : i + 1, k = j == 2 ? 0 : j + 1;
        o[i] = (int64_t)a[j] * b[k] - (int64_t)a[k] * b[j];
    }
}

ptlf_status ptlf_render_init(ptlf_renderer *r, ptlf_decoder *d, void *ws,
                             size_t ws_size, uint32_t slots,
                             uint32_t in_place_only)
{
    ptlf_info in;
    size_t need, off = 0, slot_bytes;
    uint8_t *w = (uint8_t *)ws;
    rcam *cams;
    rtri *tris;
    rslot *sl;
    uint8_t *caches;
#if PTLF_IMAGE_MODEL
    uint8_t *setups;
#endif
    uint32_t i, k;
    int64_t radius = 0;
    int32_t min_near = INT32_MAX;
    ptlf_status s;
    if (!r)
        return PTLF_E_ARGUMENT;
    memset(r, 0, sizeof *r);
    s = ptlf_get_info(d, &in);
    if (s != PTLF_OK)
        return s;
    /* light fields: profile 1, and profile 3 (opened only with the model) */
    if (in.profile == PTLF_PROFILE_PTM_2D || in.triangle_count == 0 ||
        !(in.flags & PTLF_FLAG_HAS_DEPTH))
        return PTLF_E_UNSUPPORTED; /* no depth or topology: no novel views */
    slot_bytes = in_place_only ? 0 : slot_size(d);
    need = workspace_size(&d->lim, slots, in_place_only, slot_bytes);
    if (need == 0)
        return PTLF_E_ARGUMENT;
    if (!ws || ws_size < need || ((uintptr_t)ws & 63u) != 0)
        return PTLF_E_WORKSPACE;
    cams = (rcam *)(void *)w;
    off = a64(sizeof(rcam) * d->lim.max_cameras);
    tris = (rtri *)(void *)(w + off);
    off += a64(sizeof(rtri) * 2u * d->lim.max_cameras);
    sl = (rslot *)(void *)(w + off);
#if PTLF_IMAGE_MODEL
    setups = w + off + sizeof(rslot) * slots; /* 4-byte aligned at least */
#endif
    off += a64((sizeof(rslot) + SLOT_SETUP_BYTES) * slots);
    caches = w + off;
    off += cache_size(&d->lim) * slots;
    for (i = 0; i < in.camera_count; i++) {
        ptlf_camera c;
        int64_t len;
        s = ptlf_get_camera(d, i, &c);
        if (s != PTLF_OK)
            return s;
        for (k = 0; k < 3; k++) {
            if (c.position_q16[k] >= COORD_LIMIT ||
                c.position_q16[k] <= -COORD_LIMIT)
                return PTLF_E_LIMIT; /* camera sphere beyond 64 units */
            cams[i].pos[k] = c.position_q16[k];
            cams[i].ax[0][k] = c.axis_q30[0][k];
            cams[i].ax[1][k] = c.axis_q30[1][k];
            cams[i].ax[2][k] = c.axis_q30[2][k];
        }
        cams[i].w = c.width;
        cams[i].h = c.height;
        cams[i].near_q16 = c.depth_near_q16;
        cams[i].kx = ptlf_sdiv64((int64_t)c.width << 23, c.extent_q16);
        cams[i].ky = ptlf_sdiv64((int64_t)c.height << 23, c.extent_q16);
        /* probe_at's |u| stays below 2^32 (q30), so kx, ky below 2^31
         * keep u kx in range: extents of at least W/256 (q16), a field
         * of view far below any real camera's otherwise */
        if (cams[i].kx >= ((int64_t)1 << 31) || cams[i].ky >= ((int64_t)1 << 31))
            return PTLF_E_UNSUPPORTED;
        cams[i].depth_k = ptlf_sdiv64(
            ((int64_t)c.depth_far_q16 - c.depth_near_q16) * (1 << 24), 65534);
        /* a pixel spans about 4e/W radians (u = tan(theta/2)) */
        cams[i].conv = (int32_t)ptlf_sdiv64((int64_t)c.depth_near_q16 * c.extent_q16,
                                   (int64_t)c.width << 17);
        if (cams[i].conv < 16)
            cams[i].conv = 16;
        len = (int64_t)ptlf_fast_sqrt((uint64_t)((int64_t)c.position_q16[0] *
                                                c.position_q16[0] +
                                            (int64_t)c.position_q16[1] *
                                                c.position_q16[1] +
                                            (int64_t)c.position_q16[2] *
                                                c.position_q16[2]));
        if (len > radius)
            radius = len;
        if (c.depth_near_q16 < min_near)
            min_near = c.depth_near_q16;
    }
    for (i = 0; i < in.triangle_count; i++) {
        uint16_t t[3];
        s = ptlf_get_triangle(d, i, t);
        if (s != PTLF_OK)
            return s;
        for (k = 0; k < 3; k++)
            tris[i].cam[k] = t[k];
        tris[i].ahead = 0; /* until a view is set */
    }
    for (i = 0; i < slots; i++) {
        memset(&sl[i], 0, sizeof sl[i]);
        sl[i].camera = PTLF_GLOBAL;
        sl[i].cache_bits = cache_bits(&d->lim);
#if PTLF_IMAGE_MODEL
        sl[i].setup = (ptlf_relight_setup *)(void *)(setups +
                                                     (size_t)i * PTLF_SETUP_CORE_SIZE);
#endif
        sl[i].cache = (rcache *)(void *)(caches + (size_t)i * cache_size(&d->lim));
        sl[i].buf = in_place_only
                        ? 0
                        : w + off + (size_t)i * slot_bytes;
    }
    r->dec = d;
    r->cams = cams;
    r->tris = tris;
    r->slots = sl;
    r->slot_count = slots;
    r->in_place_only = in_place_only;
    r->slot_buffer = slot_bytes;
    r->camera_count = in.camera_count;
    r->triangle_count = in.triangle_count;
    r->has_back = in.flags & PTLF_FLAG_HAS_BACK;
    r->tau_q14 = in.tau_q14;
    r->sphere_q16 = (int32_t)radius;
    /* The object lies inside every camera's near distance. */
    r->object_q16 = (int32_t)(radius - (min_near > 0 ? min_near : 0));
    if (r->object_q16 <= 0)
        r->object_q16 = (int32_t)radius;
    r->state = PTLF_STATE_OPEN;
    return PTLF_OK;
}

/* Moller-Trumbore for the eye and triangle t, folded for a view: with a
 * the first vertex, edges e1, e2 and s = eye - a, det = e1.(d x e2) =
 * d.(e2 x e1), u det = s.(d x e2) = d.(e2 x s), v det = d.(s x e1), and
 * t det = e2.(s x e1) does not depend on d. Positions and edges are
 * below 2^23 (q16), so the cross products stay below 2^47; all three are
 * shifted by one amount to below 2^30, which keeps their ratios. */
static void view_triangle(const rcam *cams, const int32_t eye[3], rtri *t)
{
    const int32_t *a = cams[t->cam[0]].pos;
    int32_t e1[3], e2[3], sv[3];
    int64_t f[9];
    uint64_t m = 0;
    int k, sh;
    for (k = 0; k < 3; k++) {
        e1[k] = cams[t->cam[1]].pos[k] - a[k];
        e2[k] = cams[t->cam[2]].pos[k] - a[k];
        sv[k] = eye[k] - a[k];
    }
    cross_32(e2, e1, f);
    cross_32(e2, sv, f + 3);
    cross_32(sv, e1, f + 6);
    for (k = 0; k < 9; k++)
        m |= f[k] < 0 ? 0u - (uint64_t)f[k] : (uint64_t)f[k];
    sh = bit_length(m) - 30;
    if (sh < 0)
        sh = 0;
    for (k = 0; k < 9; k++)
        t->n[k] = (int32_t)ptlf_asr64(f[k], (unsigned)sh);
    /* t det > 0: the plane is ahead of the eye (e2 below 2^23) */
    t->ahead = dot_32(e2, t->n + 6) > 0;
}

#if PTLF_RENDER_FAST
/* The view's terms of culled() (render_rows.c): the unit eye vector
 * along fwd, right and up (q12), and cos^2 of the angle a sphere 1/32
 * larger than the object's subtends (q24); 0 turns culling off. */
static void view_cull(ptlf_renderer *r, int64_t e2)
{
    int64_t len = (int64_t)ptlf_fast_sqrt((uint64_t)e2), es, rs;
    int64_t rho = (int64_t)r->object_q16 + r->object_q16 / 32 + 64;
    const int32_t *basis[3];
    int k;
    r->cull_c2_q24 = 0;
    es = e2 >> 20;
    rs = (rho * rho) >> 20;
    if (len <= rho || es < 4096 || es <= rs)
        return;
    basis[0] = r->fwd;
    basis[1] = r->right;
    basis[2] = r->up;
    for (k = 0; k < 3; k++) /* |e . axis| <= len, so within q12's 4096 */
        r->cull_q12[k] = (int32_t)ptlf_sdiv64(dot_q30(basis[k], r->eye) * 4096, len);
    r->cull_c2_q24 = ptlf_sdiv64((es - rs) * ((int64_t)1 << 24), es);
}
#endif

ptlf_status ptlf_render_set_view(ptlf_renderer *r, const ptlf_view *v)
{
    int64_t f[3], rt[3], u[3], e2 = 0;
    int32_t fn[3], rn[3], un[3];
    int k;
    if (!r || r->state != PTLF_STATE_OPEN || !v)
        return PTLF_E_ARGUMENT;
    if (v->width < 1 || v->width > PTLF_MAX_DIMENSION || v->height < 1 ||
        v->height > PTLF_MAX_DIMENSION || v->tan_half_fov_q16 < 656 ||
        v->tan_half_fov_q16 > 6553600 ||
        (uint64_t)v->tan_half_fov_q16 * v->width > (uint64_t)6553600 * v->height)
        return PTLF_E_ARGUMENT; /* tan of either half angle over 100 */
    for (k = 0; k < 3; k++) {
        if (v->eye_q16[k] >= COORD_LIMIT || v->eye_q16[k] <= -COORD_LIMIT ||
            v->target_q16[k] >= COORD_LIMIT ||
            v->target_q16[k] <= -COORD_LIMIT || v->up_q16[k] >= COORD_LIMIT ||
            v->up_q16[k] <= -COORD_LIMIT || v->light_q16[k] > (1 << 24) ||
            v->light_q16[k] < -(1 << 24))
            return PTLF_E_ARGUMENT;
        f[k] = (int64_t)v->target_q16[k] - v->eye_q16[k];
        e2 += (int64_t)v->eye_q16[k] * v->eye_q16[k];
    }
    /* The eye must be outside the camera sphere: inside, the rays leave
     * through back faces and the cameras see the wrong side. */
    if (e2 <= (int64_t)r->sphere_q16 * r->sphere_q16)
        return PTLF_E_UNSUPPORTED;
    if (!normalise_q30(f, fn))
        return PTLF_E_ARGUMENT; /* eye == target */
    cross_32(fn, v->up_q16, rt);
    if (!normalise_q30(rt, rn))
        return PTLF_E_ARGUMENT; /* up parallel to the view direction or 0 */
    cross_32(rn, fn, u);
    if (!normalise_q30(u, un))
        return PTLF_E_ARGUMENT;
    {
        int32_t lw[3];
        int64_t lv[3] = {v->light_q16[0], v->light_q16[1], v->light_q16[2]};
        if (!normalise_q30(lv, lw))
            return PTLF_E_ARGUMENT; /* zero light */
        for (k = 0; k < 3; k++)
            r->light_q16[k] = ptlf_asr32(lw[k], 14);
    }
    for (k = 0; k < 3; k++) {
        r->eye[k] = v->eye_q16[k];
        r->fwd[k] = fn[k];
        r->right[k] = rn[k];
        r->up[k] = un[k];
        r->background[k] = v->background[k];
    }
    r->width = v->width;
    r->height = v->height;
    r->tan_q16 = v->tan_half_fov_q16;
    r->pixel_step_q32 = ptlf_sdiv64((int64_t)v->tan_half_fov_q16 << 16, v->height);
    {
        /* The eye in every camera's frame: probes then follow the view ray
         * with three multiplications instead of a rotation. */
        rcam *cams = (rcam *)r->cams;
        uint32_t i;
        for (i = 0; i < r->camera_count; i++) {
            int32_t ev[3]; /* both below 2^22 in magnitude */
            for (k = 0; k < 3; k++)
                ev[k] = v->eye_q16[k] - cams[i].pos[k];
            for (k = 0; k < 3; k++)
                cams[i].eye_c[k] = (int32_t)dot_q30(cams[i].ax[k], ev);
        }
        for (i = 0; i < r->triangle_count; i++)
            view_triangle(cams, v->eye_q16, &((rtri *)r->tris)[i]);
    }
#if PTLF_RENDER_FAST
    view_cull(r, e2);
#endif
    r->frame++;
    r->last_tri = 0;
    return PTLF_OK;
}
