/*
 * render_probe.h - what one camera sees at a point of the view ray (the
 * probe of render_internal.h): included by render_depth.c, which defines
 * ptlf_probe_at from it, and in fast builds inlined at the search's and
 * the shading's call sites too (PROBE_AT): about half a million probes a
 * 512x512 frame, each of which then saves its call, its register saves
 * and the round trip of its arguments. The same code, the same results.
 * Internal: not installed.
 */
#ifndef PTLF_RENDER_PROBE_H
#define PTLF_RENDER_PROBE_H

#include "render_internal.h"

static inline uint32_t depth_at(const ptlf_planes *p, size_t q)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    uint16_t v; /* one load where the plane's byte order is the CPU's */
    memcpy(&v, p->depth_le + 2 * q, 2);
    return v;
#else
    return (uint32_t)p->depth_le[2 * q] | (uint32_t)p->depth_le[2 * q + 1] << 8;
#endif
}


/* The four bilinear taps around image position (q8), clamped to the
 * image: pixels and weights (q16, summing to 65536) into pr, background
 * taps with weight 0, and their depth codes. Returns the weight sum, or 0
 * outside the silhouette (below): leaving background out of the blend
 * must not grow the object beyond it. */
ALWAYS_INLINE static inline uint32_t taps(const rcam *c, const ptlf_planes *p, int64_t px,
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
ALWAYS_INLINE static inline int probe_at_inl(const rcam *c, const ptlf_planes *p,
                                             const int32_t dc[3], int64_t t,
                                             probe *pr)
{
    int64_t den, r, inv, u, w, px, py, acc = 0;
    uint32_t code[4];
    int k;
    for (k = 0; k < 3; k++)
        pr->vc[k] = c->eye_c[k] + (int32_t)ptlf_asr64(t * dc[k], 30);
    r = (int64_t)FAST_SQRT((uint64_t)((int64_t)pr->vc[0] * pr->vc[0] +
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

#if PTLF_RENDER_FAST
#define PROBE_AT probe_at_inl
#else
#define PROBE_AT ptlf_probe_at
#endif

#endif
