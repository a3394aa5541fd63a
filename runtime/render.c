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
 */
#include "ptlf_internal.h"

#define COORD_LIMIT ((int32_t)1 << 22) /* 64 world units */
/* Steps across the bounding sphere's diameter of the fallback march: 30
 * measured as good as 40 on the built-in scene, the torus and the bust
 * (within 0.1 dB either way) at 2.5% fewer instructions; 20 lost 0.16 dB
 * on the bust. */
#ifndef MARCH_STEPS
#define MARCH_STEPS 30
#endif
#define BISECT_STEPS 7
#define REFINE_STEPS 6
#define NO_SURFACE INT64_MAX
/* Eq. 9's weights (q14) below BLEND_FLOOR are dropped without a probe,
 * and those up to twice it ramp up from 0, so the colour does not step
 * where a camera drops out. 1536 (under 1/10) measured 0.01-0.03 dB below
 * 1024 on the built-in scene, the torus and the bust, at 2.3% fewer
 * instructions; 2048 lost 0.06 dB. */
#ifndef BLEND_FLOOR
#define BLEND_FLOOR 1536
#endif
#define SILHOUETTE_Q16 36864 /* taps(): 9/16 */
#define EDGE_SLACK ((int64_t)1 << 33) /* find_triangle */

/* Kept out of line where the compiler allows it: its locals then do not
 * add to the frame that is live while a camera is decoded (the stack
 * bound of ptlf_render_rows). */
#if defined(__GNUC__)
#define OUT_OF_LINE __attribute__((noinline))
#else
#define OUT_OF_LINE
#endif

/* Per-camera geometry, decoded once at init. */
typedef struct rcam {
    int32_t pos[3];   /* q16 */
    int32_t ax[3][3]; /* q30 */
    uint32_t w, h;
    int32_t near_q16;  /* depth: near + (far - near) * code / 65534 */
    int64_t kx, ky;    /* image q8 per unit parabolic coordinate: W/(2e) */
    int64_t depth_k;   /* (far - near) 2^24 / 65534: distance of a q8 code */
    int32_t eye_c[3];  /* the view's eye in the camera's frame, q16 */
    int32_t conv;      /* refinement tolerance: 1/8 of a pixel at near */
} rcam;

/* A camera-sphere triangle: its cameras, and the view's Moller-Trumbore
 * terms folded into three vectors (set_view): for a ray direction d,
 * det = n[0..2].d, u det = n[3..5].d and v det = n[6..8].d, to one
 * scale, below 2^30 per component. A ray leaves the eye through the
 * triangle when 0 < det, 0 <= u det, 0 <= v det and u det + v det <= det,
 * and the triangle's plane lies in front of the eye (ahead, per view). */
typedef struct rtri {
    int32_t n[9];
    uint16_t cam[3];
    uint16_t ahead;
} rtri;

/* A relit camera pixel, remembered: views magnify the cameras (a camera
 * pixel is under several view pixels, and four view pixels' bilinear
 * footprints share each), so most taps were relit for a neighbour. */
typedef struct rcache {
    uint32_t q; /* pixel index; CACHE_EMPTY when the entry holds nothing */
    uint8_t rgb[3];
    uint8_t pad;
} rcache;

#define CACHE_EMPTY 0xffffffffu
/* The paths that only save time, with results identical to the ones
 * without: the relit-pixel cache, and culling pixels whose ray clearly
 * misses the object's bounding sphere before the ray is built. Builds for
 * size leave them out: on the small devices they are for, the cache's 2
 * entries per camera column per slot are most of the renderer's RAM, and
 * their code would overshoot the Cortex-M4 budget. (The cross tests
 * compare the two builds' frames bit for bit.) */
#ifndef PTLF_RENDER_FAST
#ifdef __OPTIMIZE_SIZE__
#define PTLF_RENDER_FAST 0
#else
#define PTLF_RENDER_FAST 1
#endif
#endif
#define CACHE_HALF_MAX_BITS 9 /* at most 2 x 512 entries (8 KiB) a slot */

/* A resident camera: its planes, the light prepared for its frame, and
 * its relit pixels of this frame: entry (y & 1) 2^bits + (x mod 2^bits),
 * so that the four taps of a bilinear footprint never collide. */
typedef struct rslot {
    uint32_t camera; /* PTLF_GLOBAL when empty */
    uint32_t stamp;  /* last use, for least-recently-used eviction */
    uint32_t frame;  /* view the setup belongs to */
    uint32_t cache_bits;
    ptlf_planes planes;
    ptlf_relight_setup setup;
    ptlf_camera cam;
    rcache *cache;
    uint8_t *buf;
} rslot;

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

size_t ptlf_render_workspace_size(const ptlf_limits *lim, uint32_t slots,
                                  uint32_t in_place_only)
{
    size_t n;
    if (!lim || slots < 3 || slots > 4096 || lim->max_cameras < 3 ||
        lim->max_cameras > PTLF_MAX_CAMERAS || lim->max_width < 1 ||
        lim->max_width > PTLF_MAX_DIMENSION || lim->max_height < 1 ||
        lim->max_height > PTLF_MAX_DIMENSION)
        return 0;
    n = a64(sizeof(rcam) * lim->max_cameras) +
        a64(sizeof(rtri) * 2u * lim->max_cameras) +
        a64(sizeof(rslot) * slots) + cache_size(lim) * slots;
    if (!in_place_only) {
        size_t b = slot_buffer_size(lim);
        if (b > ((size_t)-1 - n) / slots)
            return 0; /* does not fit this address space */
        n += b * slots;
    }
    return n;
}

/* Dot products of 32-bit vectors (64-bit sums), and the q30 one: a q30
 * direction or rotation row against another (q30) or a position (q16
 * stays q16). */
static int64_t dot_32(const int32_t a[3], const int32_t b[3])
{
    return (int64_t)a[0] * b[0] + (int64_t)a[1] * b[1] + (int64_t)a[2] * b[2];
}

static int64_t dot_q30(const int32_t a[3], const int32_t b[3])
{
    return ptlf_asr64(dot_32(a, b), 30);
}

/* 2^15 / sqrt((i + 1/2) / 16) for i = 16 .. 63, midpoints of [1, 4) in
 * sixteenths: the start of the Newton iteration in rsqrt_norm (six
 * correct bits are all it needs, so 16-bit entries do). */
static const uint16_t rsqrt_q15[48] = {
    32268, 31332, 30474, 29682, 28949, 28268, 27632, 27038,
    26481, 25956, 25462, 24994, 24552, 24132, 23733, 23354,
    22992, 22646, 22315, 21999, 21695, 21404, 21124, 20855,
    20596, 20346, 20106, 19873, 19649, 19431, 19221, 19018,
    18821, 18630, 18444, 18264, 18090, 17920, 17755, 17594,
    17438, 17285, 17137, 16992, 16851, 16714, 16579, 16448};

/* v = x 4^k with x in [2^30, 2^32); returns y ~ 2^45 / sqrt(x) (q30 of
 * 1 / sqrt(x / 2^30)) by table and Newton steps, multiplications only. */
static uint64_t rsqrt_norm(uint64_t v, uint64_t *xo, int *ko)
{
    uint64_t x = v, y;
    int k = 0, i;
#if defined(__GNUC__)
    {
        /* one shift to put the top bit at 30 or 31 (an even shift) */
        int top = 63 - __builtin_clzll(v), sh = (top - 30) & ~1;
        if (sh > 0)
            x = v >> sh;
        else if (sh < 0)
            x = v << -sh;
        k = sh / 2;
    }
#else
    while (x >= ((uint64_t)1 << 40)) {
        x >>= 10;
        k += 5;
    }
    while (x >= ((uint64_t)1 << 32)) {
        x >>= 2;
        k++;
    }
    while (x < ((uint64_t)1 << 20)) {
        x <<= 10;
        k -= 5;
    }
    while (x < ((uint64_t)1 << 30)) {
        x <<= 2;
        k--;
    }
#endif
    /* 6 correct bits from the table, 12 after one Newton step, 24 after
     * two: a relative 2^-24 is far below a depth step. */
    y = (uint64_t)rsqrt_q15[(x >> 26) - 16] << 15;
    for (i = 0; i < 2; i++) {
        uint64_t y2 = (y * y) >> 30;
        uint64_t xy2 = (x * y2) >> 30;
        y = (y * (((uint64_t)3 << 30) - xy2)) >> 31;
    }
    *xo = x;
    *ko = k;
    return y;
}

/* sqrt(v) for 0 < v < 2^62 to a relative 2^-24: the geometry's hot path
 * takes a square root per camera projection, and an exact bit-by-bit root
 * or a division-based Newton step costs several times more. (The
 * normative relight of §9 uses the exact isqrt.) */
static uint64_t fast_sqrt(uint64_t v)
{
    uint64_t x, y, s;
    int k;
    if (v == 0)
        return 0;
    y = rsqrt_norm(v, &x, &k);
    s = (x * y) >> 30; /* 2^30 sqrt(x / 2^30) = 2^15 sqrt(x) */
    return k >= 15 ? s << (k - 15) : s >> (15 - k);
}


/* Number of bits of v (0 for 0). */
static int bit_length(uint64_t v)
{
#if defined(__GNUC__)
    return v ? 64 - __builtin_clzll(v) : 0;
#else
    int n = 0;
    for (; v; v >>= 1)
        n++;
    return n;
#endif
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
    n = (int64_t)fast_sqrt((uint64_t)dot_32(w, w));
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
    size_t need, off = 0;
    uint8_t *w = (uint8_t *)ws;
    rcam *cams;
    rtri *tris;
    rslot *sl;
    uint8_t *caches;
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
    if (in.profile != PTLF_PROFILE_LIGHT_FIELD || in.triangle_count == 0 ||
        !(in.flags & PTLF_FLAG_HAS_DEPTH))
        return PTLF_E_UNSUPPORTED; /* no depth or topology: no novel views */
    need = ptlf_render_workspace_size(&d->lim, slots, in_place_only);
    if (need == 0)
        return PTLF_E_ARGUMENT;
    if (!ws || ws_size < need || ((uintptr_t)ws & 63u) != 0)
        return PTLF_E_WORKSPACE;
    cams = (rcam *)(void *)w;
    off = a64(sizeof(rcam) * d->lim.max_cameras);
    tris = (rtri *)(void *)(w + off);
    off += a64(sizeof(rtri) * 2u * d->lim.max_cameras);
    sl = (rslot *)(void *)(w + off);
    off += a64(sizeof(rslot) * slots);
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
        len = (int64_t)fast_sqrt((uint64_t)((int64_t)c.position_q16[0] *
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
        sl[i].cache = (rcache *)(void *)(caches + (size_t)i * cache_size(&d->lim));
        sl[i].buf = in_place_only
                        ? 0
                        : w + off + (size_t)i * slot_buffer_size(&d->lim);
    }
    r->dec = d;
    r->cams = cams;
    r->tris = tris;
    r->slots = sl;
    r->slot_count = slots;
    r->in_place_only = in_place_only;
    r->slot_buffer = in_place_only ? 0 : slot_buffer_size(&d->lim);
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

/* The view's terms of culled(): the unit eye vector along fwd, right and
 * up (q12), and cos^2 of the angle a sphere 1/32 larger than the object's
 * subtends (q24); 0 turns culling off. */
static void view_cull(ptlf_renderer *r, int64_t e2)
{
    int64_t len = (int64_t)fast_sqrt((uint64_t)e2), es, rs;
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
        s = ptlf_relight_prepare(&victim->cam, r->has_back, r->tau_q14, lc,
                                 &victim->setup);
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

static uint32_t depth_at(const ptlf_planes *p, size_t q)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    uint16_t v; /* one load where the plane's byte order is the CPU's */
    memcpy(&v, p->depth_le + 2 * q, 2);
    return v;
#else
    return (uint32_t)p->depth_le[2 * q] | (uint32_t)p->depth_le[2 * q + 1] << 8;
#endif
}

/* What one camera sees of one point of the view ray: the point in the
 * camera's frame, its distance, the bilinear taps of its image position,
 * and f, the distance of the point behind the camera's depth surface
 * (q16: < 0 in free space before it, > 0 behind it; NO_SURFACE when the
 * point projects onto background, i.e. past the silhouette). */
typedef struct probe {
    int64_t f, dist;
    int32_t vc[3]; /* |eye_c| < 2^23 and t < 2^23: below 2^24 */
    uint32_t x[2], y[2]; /* tap i is pixel (x[i & 1], y[i >> 1]) */
    uint32_t w[4], wsum;
} probe;

/* The four bilinear taps around image position (q8), clamped to the
 * image: pixels and weights (q16, summing to 65536) into pr, background
 * taps with weight 0, and their depth codes. Returns the weight sum, or 0
 * outside the silhouette (below): leaving background out of the blend
 * must not grow the object beyond it. */
static uint32_t taps(const rcam *c, const ptlf_planes *p, int64_t px,
                     int64_t py, probe *pr, uint32_t code[4])
{
    uint32_t fx, fy, wsum = 0, *w = pr->w, x0, y0;
    size_t q0, dx, dy;
    int i;
    if (px < 0)
        px = 0;
    if (py < 0)
        py = 0;
    /* probe_at keeps positions below (w - 1/2) 256: the casts are safe */
    pr->x[0] = x0 = (uint32_t)(px >> 8);
    pr->y[0] = y0 = (uint32_t)(py >> 8);
    fx = (uint32_t)px & 255u;
    fy = (uint32_t)py & 255u;
    dx = x0 + 1 < c->w;
    dy = y0 + 1 < c->h ? c->w : 0;
    pr->x[1] = x0 + (uint32_t)dx;
    pr->y[1] = y0 + (dy != 0);
    q0 = (size_t)y0 * c->w + x0;
    code[0] = depth_at(p, q0);
    code[1] = depth_at(p, q0 + dx);
    code[2] = depth_at(p, q0 + dy);
    code[3] = depth_at(p, q0 + dy + dx);
    w[0] = (256 - fx) * (256 - fy);
    w[1] = fx * (256 - fy);
    w[2] = (256 - fx) * fy;
    w[3] = fx * fy;
    if (code[0] != PTLF_DEPTH_NONE && code[1] != PTLF_DEPTH_NONE &&
        code[2] != PTLF_DEPTH_NONE && code[3] != PTLF_DEPTH_NONE)
        return 65536; /* inside the silhouette: the common case */
    for (i = 0; i < 4; i++) {
        if (code[i] == PTLF_DEPTH_NONE)
            w[i] = 0;
        wsum += w[i];
    }
    /* The silhouette is where 9/16 of the bilinear weight is on the
     * object. (With the nearest tap deciding, the object is the union of
     * its pixels' squares, whose corners stick out; rays grazing it find
     * those, and views of the torus and the bust grew by about half a
     * pixel all round. 9/16 measured best of 1/2 .. 3/4, 0.1-0.2 dB over
     * the nearest tap on the built-in scene, the torus and the bust.) */
    return wsum >= SILHOUETTE_Q16 ? wsum : 0;
}

/* Probe camera c at ray parameter t, the ray given in the camera's frame
 * (eye_c + t dc). Returns 0 when the point is outside the camera's image
 * (the camera knows nothing about it). */
static int probe_at(const rcam *c, const ptlf_planes *p, const int32_t dc[3],
                    int64_t t, probe *pr)
{
    int64_t den, r, inv, u, w, px, py, acc = 0;
    uint32_t code[4];
    int k;
    for (k = 0; k < 3; k++)
        pr->vc[k] = c->eye_c[k] + (int32_t)ptlf_asr64(t * dc[k], 30);
    r = (int64_t)fast_sqrt((uint64_t)((int64_t)pr->vc[0] * pr->vc[0] +
                                      (int64_t)pr->vc[1] * pr->vc[1] +
                                      (int64_t)pr->vc[2] * pr->vc[2]));
    den = r - pr->vc[2]; /* r (1 - cos) with the camera looking along -z */
    if (r < 64 || den * 4 < r)
        return 0;
    /* u = vx / (r - vz) in q30, through one reciprocal: |vx| <= r, so
     * vx * inv stays below 2^55. */
    inv = ptlf_sdiv64((int64_t)1 << 52, den);
    /* |u|, |w| <= |v| / den <= 4: below 2^32 */
    u = ptlf_asr64(pr->vc[0] * inv, 22);
    w = ptlf_asr64(pr->vc[1] * inv, 22);
    /* i = u W / (2e) + W/2 - 1/2, rows running down; inside the image
     * when -128 < px < 256 W - 128 (one unsigned comparison) */
    px = ptlf_asr64(u * c->kx, 30) + ((int64_t)c->w << 7) - 128;
    py = -ptlf_asr64(w * c->ky, 30) + ((int64_t)c->h << 7) - 128;
    if ((uint64_t)(px + 127) >= ((uint64_t)c->w << 8) - 1 ||
        (uint64_t)(py + 127) >= ((uint64_t)c->h << 8) - 1)
        return 0;
    pr->dist = r;
    pr->f = NO_SURFACE;
    pr->wsum = taps(c, p, px, py, pr, code);
    if (pr->wsum == 0)
        return 1;
    for (k = 0; k < 4; k++) /* background taps have weight 0 */
        acc += (int64_t)pr->w[k] * code[k];
    /* near + span * code / 65534: the weights sum to 2^16 unless a sample
     * was background (at silhouettes only) */
    acc = pr->wsum == 65536 ? acc >> 8
                            : (int64_t)ptlf_udiv64((uint64_t)acc << 8, pr->wsum);
    pr->f = r - c->near_q16 - ptlf_asr64(acc * c->depth_k, 32);
    return 1;
}

/* The triangle the ray enters through, with q14 barycentric weights:
 * three dot products per triangle tried (the terms set_view folded). */
OUT_OF_LINE static int find_triangle(ptlf_renderer *r, const int32_t dir[3],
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
/* Camera pixel q, cache entry e of slot s: its colour, relit now when the
 * entry holds another pixel (or none). */
static const uint8_t *relit(const rslot *s, uint32_t q, uint32_t e)
{
    rcache *c = &s->cache[e];
    if (c->q != q) {
        uint32_t o[3];
        PTLF_RELIGHT_PIXEL(&s->setup, &s->planes, q, o);
        c->q = q;
        c->rgb[0] = (uint8_t)o[0];
        c->rgb[1] = (uint8_t)o[1];
        c->rgb[2] = (uint8_t)o[2];
    }
    return c->rgb;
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
        PTLF_RELIGHT_PIXEL(&s->setup, &s->planes,
                           (size_t)pr->y[i >> 1] * s->planes.width + pr->x[i & 1], o);
        for (k = 0; k < 3; k++)
            acc[k] += pr->w[i] * o[k];
    }
#endif
    for (k = 0; k < 3; k++) /* all four taps foreground: a shift */
        rgb[k] = pr->wsum == 65536 ? (acc[k] + 32768) >> 16
                                   : (acc[k] + pr->wsum / 2) / pr->wsum;
}

/* The cameras of one pixel's triangle: their geometry, resident planes,
 * the view ray in each camera's frame, and the main (largest weight) one. */
typedef struct pix {
    const rcam *c[3];
    rslot *sl[3];
    int32_t dc[3][3]; /* view direction in each camera's frame, q30 */
    int32_t w[3];     /* q14 weights */
    int main_cam;
    int64_t tol;      /* depth disagreement that counts as free space */
} pix;

/* Is the ray point at t in free space? The main camera decides where it
 * sees the point in front of its surface (or past its silhouette, or not
 * at all); where it sees the point behind its surface, the point may be
 * hidden from it by a nearer part of the object, and then the other
 * cameras seeing it clearly in front of their surfaces make it free.
 * *pm: the main camera's probe, *pm_ok whether it saw the point. */
static int is_free(const pix *P, int64_t t, probe *pm, int *pm_ok)
{
    int m = P->main_cam, o;
    *pm_ok = probe_at(P->c[m], &P->sl[m]->planes, P->dc[m], t, pm);
    if (!*pm_ok || pm->f == NO_SURFACE || pm->f < 0)
        return 1;
    for (o = 0; o < 3; o++) {
        probe po;
        /* past another camera's silhouette is free space too, when that
         * camera counts (its weight is not negligible) */
        if (o != m && probe_at(P->c[o], &P->sl[o]->planes, P->dc[o], t, &po) &&
            (po.f == NO_SURFACE ? P->w[o] >= 256 : po.f < -P->tol))
            return 1;
    }
    return 0;
}

/* Iterative refinement with the main camera from ray parameter t0: project
 * the ray point into the camera, read its depth, take the surface point on
 * the camera ray and put it back onto the view ray (t -> g(t)), with
 * secant steps on g(t) - t once two points are known (plain steps
 * converge slowly where the view and camera rays meet at a wide angle).
 * Returns 1 with *t = g(t) and *pm the main camera's probe when
 * |g(t) - t| is below 1/8 of the camera's pixel inside [lo, hi]; 0 when the camera sees no
 * surface there or the iteration leaves the interval or does not
 * converge. */
static int refine(const pix *P, int64_t t0, int64_t lo, int64_t hi,
                  int64_t *t, probe *pm)
{
    const rcam *c = P->c[P->main_cam];
    const int32_t *dc = P->dc[P->main_cam];
    int64_t tt = t0, tp = 0, hp = 0;
    int it, k;
    for (it = 0; it < REFINE_STEPS; it++) {
        int64_t ratio, nt = 0, h, next;
        if (!probe_at(c, &P->sl[P->main_cam]->planes, dc, tt, pm) ||
            pm->f == NO_SURFACE)
            return 0;
        /* (S - E) . dir in the camera's frame, S = C + (X - C) depth /
         * dist: one division per step */
        ratio = ptlf_sdiv64((pm->dist - pm->f) * ((int64_t)1 << 30), pm->dist);
        for (k = 0; k < 3; k++)
            nt += ptlf_asr64(
                dc[k] * (ptlf_asr64(pm->vc[k] * ratio, 30) - c->eye_c[k]), 30);
        h = nt - tt;
        if (nt < lo || nt > hi)
            return 0;
        if (h > -c->conv && h < c->conv) {
            *t = nt;
            return 1;
        }
        next = nt;
        if (it > 0 && h != hp) {
            /* the zero of the line through (tp, hp) and (tt, h) */
            int64_t sc = tt - ptlf_sdiv64(h * (tt - tp), h - hp);
            if (sc > lo && sc < hi)
                next = sc;
        }
        tp = tt;
        hp = h;
        tt = next;
    }
    return 0;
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
    yr = (int32_t)rsqrt_norm(q, &xn, &kk);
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
    disc = (int64_t)fast_sqrt((uint64_t)disc); /* 2^-24: a bound, not an answer */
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
        found = refine(&P, t0, t_in, t_out, &t, &pm);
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
            if (is_free(&P, hi, &pm, &pm_ok)) {
                if (hi >= t_out)
                    break;
                lo = hi;
                hi = t_out - hi > step ? hi + step : t_out;
                continue;
            }
            found = 2;
            r->marched++;
            t = hi;
            if (hi == t_in || refine(&P, hi, lo, hi, &t, &pm))
                break;
            for (j = 0; j < BISECT_STEPS; j++) {
                int64_t mid = lo + ((hi - lo) >> 1); /* hi > lo */
                if (is_free(&P, mid, &pm, &pm_ok)) {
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
                else if (!probe_at(P.c[m], &P.sl[m]->planes, P.dc[m], t, pr))
                    continue;
            } else if (P.w[m] <= BLEND_FLOOR ||
                       !probe_at(P.c[m], &P.sl[m]->planes, P.dc[m], t, pr)) {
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
