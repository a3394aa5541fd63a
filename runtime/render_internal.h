/*
 * render_internal.h - what the novel-view renderer's files share
 * (render.c, render_depth.c, render_rows.c; overview in render.c): its
 * tuning constants, the layouts of its workspace, the probe of a camera
 * at a ray point, and the fixed-point helpers. Internal: not installed.
 */
#ifndef PTLF_RENDER_INTERNAL_H
#define PTLF_RENDER_INTERNAL_H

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
#define ALWAYS_INLINE __attribute__((always_inline))
#else
#define OUT_OF_LINE
#define ALWAYS_INLINE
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
#if PTLF_IMAGE_MODEL
    /* the light prepared for this camera: PTLF_SETUP_CORE_SIZE bytes of
     * the workspace after the slot array, the part of a ptlf_relight_setup
     * that profiles 1-3 use (profile 4's weights would fill the rest) */
    ptlf_relight_setup *setup;
#else
    ptlf_relight_setup setup_in; /* the light prepared for this camera */
#endif
    ptlf_camera cam;
    rcache *cache;
    uint8_t *buf;
} rslot;

/* A slot's prepared light, and the workspace bytes it takes beyond the
 * slot array. */
#if PTLF_IMAGE_MODEL
#define SLOT_SETUP(s) ((s)->setup)
#define SLOT_SETUP_BYTES PTLF_SETUP_CORE_SIZE
#else
#define SLOT_SETUP(s) (&(s)->setup_in)
#define SLOT_SETUP_BYTES 0u
#endif

/* Dot products of 32-bit vectors (64-bit sums), and the q30 one: a q30
 * direction or rotation row against another (q30) or a position (q16
 * stays q16). */
static inline int64_t dot_32(const int32_t a[3], const int32_t b[3])
{
    return (int64_t)a[0] * b[0] + (int64_t)a[1] * b[1] + (int64_t)a[2] * b[2];
}

static inline int64_t dot_q30(const int32_t a[3], const int32_t b[3])
{
    return ptlf_asr64(dot_32(a, b), 30);
}

/* Number of bits of v (0 for 0). */
static inline int bit_length(uint64_t v)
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
ALWAYS_INLINE static inline uint64_t rsqrt_norm_inl(uint64_t v, uint64_t *xo, int *ko)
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
static inline uint64_t sqrt_from_rsqrt(uint64_t x, uint64_t y, int k)
{
    uint64_t s = (x * y) >> 30; /* 2^30 sqrt(x / 2^30) = 2^15 sqrt(x) */
    return k >= 15 ? s << (k - 15) : s >> (15 - k);
}

static inline uint64_t fast_sqrt_inl(uint64_t v)
{
    uint64_t x, y;
    int k;
    if (v == 0)
        return 0;
    y = rsqrt_norm_inl(v, &x, &k);
    return sqrt_from_rsqrt(x, y, k);
}

/* The same, out of line (render.c); builds for size call these, fast
 * builds inline the hot paths' (FAST_SQRT, RSQRT_NORM: the same code,
 * the same results, without the calls). */
uint64_t ptlf_rsqrt_norm(uint64_t v, uint64_t *xo, int *ko);
uint64_t ptlf_fast_sqrt(uint64_t v);
#if PTLF_RENDER_FAST
#define FAST_SQRT fast_sqrt_inl
#define RSQRT_NORM rsqrt_norm_inl
#else
#define FAST_SQRT ptlf_fast_sqrt
#define RSQRT_NORM ptlf_rsqrt_norm
#endif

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

/* The depth search (render_depth.c); the probe out of line in builds
 * for size only. */
#if !PTLF_RENDER_FAST
int ptlf_probe_at(const rcam *c, const ptlf_planes *p, const int32_t dc[3],
                  int64_t t, probe *pr);
#endif
int ptlf_ray_is_free(const pix *P, int64_t t, probe *pm, int *pm_ok);
int ptlf_refine_hit(const pix *P, int64_t t0, int64_t lo, int64_t hi,
                    int64_t *t, probe *pm);

#endif
