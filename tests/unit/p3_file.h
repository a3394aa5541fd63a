/*
 * p3_file.h - a spec 1.1 profile 3 file made in memory from its parts
 * (RAW chunks, written by the test from §3-§6 and §15, not by the
 * encoder): three cameras on the x, y, z axes, camera 0 of w x h pixels
 * with the caller's planes, cameras 1 and 2 of 1 x 1 with zero planes;
 * one light, one camera-sphere triangle. So the runtime's kernel is
 * tested through the public API exactly as a file reaches it.
 */
#ifndef P3_FILE_H
#define P3_FILE_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ptlf.h"

typedef struct p3_parts {
    uint32_t w, h;
    const uint8_t *modl;   /* 16 bytes */
    const uint8_t *quan;   /* camera 0's 9 records (72 bytes); the others copy them */
    const uint8_t *vdir;   /* NULL: no VDIR chunk */
    size_t vdir_len;
    const uint8_t *lumq, *hnrm, *visb, *chroma; /* camera 0; hnrm, visb may be NULL */
    size_t visb_len;       /* camera 0's VISB bytes (D ceil(w/8) h) */
    uint32_t d_count;      /* D, for the 1 x 1 cameras' VISB */
    int hnrm_always;       /* HNRM planes even when MODL names no horizon */
} p3_parts;

typedef struct p3_chunk {
    uint32_t type, camera;
    const uint8_t *data;
    size_t len;
} p3_chunk;

static inline void p3_put16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}
static inline void p3_put32(uint8_t *p, uint32_t v)
{
    p3_put16(p, v & 0xffff);
    p3_put16(p + 2, v >> 16);
}
static inline void p3_put64(uint8_t *p, uint64_t v)
{
    p3_put32(p, (uint32_t)v);
    p3_put32(p + 4, (uint32_t)(v >> 32));
}

/* The VDIR chunk of the octahedron (spec 1.1 §15.6's example): the 6
 * axis directions +x, +y, +z, -x, -y, -z (q14) numbered 0-5 and its 8
 * triangles, counter-clockwise from outside. */
#define P3_OCTA_VDIR_LEN (8 + 6 * 8 + 8 * 6)
static inline void p3_vdir_octahedron(uint8_t v[P3_OCTA_VDIR_LEN])
{
    static const int32_t ax[6][3] = {{16384, 0, 0}, {0, 16384, 0}, {0, 0, 16384},
                                     {-16384, 0, 0}, {0, -16384, 0}, {0, 0, -16384}};
    static const int oct[8][3] = {{0, 1, 2}, {1, 3, 2}, {3, 4, 2}, {4, 0, 2},
                                  {1, 0, 5}, {3, 1, 5}, {4, 3, 5}, {0, 4, 5}};
    int j, k;
    memset(v, 0, P3_OCTA_VDIR_LEN);
    p3_put32(v, 6);
    p3_put32(v + 4, 8);
    for (j = 0; j < 6; j++)
        for (k = 0; k < 3; k++)
            p3_put16(v + 8 + 8 * j + 2 * k, (uint32_t)(ax[j][k] & 0xffff));
    for (j = 0; j < 8; j++)
        for (k = 0; k < 3; k++)
            p3_put16(v + 56 + 6 * j + 2 * k, (uint32_t)oct[j][k]);
}

/* A camera at 2 on axis `axis` looking at the origin: its frame the
 * identity's rows cyclically permuted so that z is that axis (exact, C3). */
static inline void p3_camera(uint8_t *r, uint32_t w, uint32_t h, int axis)
{
    int i;
    memset(r, 0, 144);
    p3_put32(r, w);
    p3_put32(r + 4, h);
    r[8] = PTLF_PROJ_PARABOLIC;
    p3_put32(r + 12, 40000);
    p3_put32(r + 16 + 4 * axis, 2 * 65536);
    for (i = 0; i < 3; i++) /* axis i of the frame is world axis axis+1+i */
        p3_put32(r + 28 + 12 * i + 4 * ((axis + 1 + i) % 3), 1u << 30);
    p3_put32(r + 64, 65536);     /* depth near 1.0 */
    p3_put32(r + 68, 3 * 65536); /* far 3.0; scales and biases reserved */
}

/* A file of these chunks, RAW/NONE, in this order (the caller's: §5),
 * laid out by §3 with every CRC (malloc'ed; version 1.1). */
static inline uint8_t *p3_build(uint32_t profile, uint32_t flags,
                                uint32_t cameras, const p3_chunk *ch, size_t n,
                                size_t *size)
{
    uint8_t *f;
    size_t i, off, pad;
    off = (64 + 40 * n + 63) & ~(size_t)63;
    for (i = 0; i < n; i++)
        off = ((off + ch[i].len + 63) & ~(size_t)63);
    *size = off - ((64 - ch[n - 1].len % 64) % 64); /* no pad after the last */
    f = calloc(1, off);
    off = (64 + 40 * n + 63) & ~(size_t)63;
    for (i = 0; i < n; i++) {
        uint8_t *e = f + 64 + 40 * i;
        p3_put32(e, ch[i].type);
        p3_put32(e + 4, ch[i].camera);
        p3_put32(e + 12, ptlf_crc32c(0, ch[i].data, ch[i].len));
        p3_put64(e + 16, off);
        p3_put64(e + 24, ch[i].len);
        p3_put64(e + 32, ch[i].len);
        memcpy(f + off, ch[i].data, ch[i].len);
        pad = (64 - ch[i].len % 64) % 64;
        off += ch[i].len + pad;
    }
    memcpy(f, "\xab" "PTLF 1\xbb\r\n\x1a\n", 12);
    p3_put16(f + 12, 1);
    p3_put16(f + 14, 1);
    p3_put32(f + 16, 64);
    p3_put32(f + 20, profile);
    p3_put32(f + 24, flags);
    p3_put32(f + 28, cameras);
    p3_put32(f + 32, (uint32_t)n);
    p3_put64(f + 40, 64);
    p3_put64(f + 48, *size);
    p3_put32(f + 56, ptlf_crc32c(0, f + 64, 40 * n));
    p3_put32(f + 60, ptlf_crc32c(0, f, 60));
    return f;
}

/* The file (malloc'ed) and its size. */
static inline uint8_t *p3_make(const p3_parts *pp, size_t *size)
{
    static uint8_t cams[3 * 144], lght[16], topo[10], quan[3 * 72];
    static uint8_t zero[3 * 2 * 1], dpth0[2], small_visb[2562];
    p3_chunk ch[32];
    uint8_t *f, *dp;
    size_t n = 0;
    uint32_t c;
    int horizon = pp->modl[2] == 1 || pp->hnrm_always, vis = pp->vdir != NULL;
    p3_camera(cams, pp->w, pp->h, 2);
    p3_camera(cams + 144, 1, 1, 0);
    p3_camera(cams + 288, 1, 1, 1);
    memset(lght, 0, sizeof lght);
    p3_put32(lght + 4, 1);
    p3_put16(lght + 12, 16384); /* (0, 0, 1), use 1 */
    lght[14] = 1;
    p3_put32(topo, 1);
    p3_put16(topo + 4, 0);
    p3_put16(topo + 6, 1);
    p3_put16(topo + 8, 2);
    for (c = 0; c < 3; c++)
        memcpy(quan + 72 * c, pp->quan, 72);
    dp = malloc(2 * (size_t)pp->w * pp->h);
    memset(dp, 0xff, 2 * (size_t)pp->w * pp->h); /* depth: background */
    memset(dpth0, 0xff, sizeof dpth0);
    memset(zero, 0, sizeof zero);
    memset(small_visb, 0, sizeof small_visb);
#define ADD(t, cam, p, l)                                                      \
    do {                                                                       \
        ch[n].type = (t);                                                      \
        ch[n].camera = (cam);                                                  \
        ch[n].data = (p);                                                      \
        ch[n].len = (l);                                                       \
        n++;                                                                   \
    } while (0)
    ADD(PTLF_CHUNK_CAMS, PTLF_GLOBAL, cams, sizeof cams);
    ADD(PTLF_CHUNK_LGHT, PTLF_GLOBAL, lght, sizeof lght);
    ADD(PTLF_CHUNK_TOPO, PTLF_GLOBAL, topo, sizeof topo);
    ADD(PTLF_CHUNK_MODL, PTLF_GLOBAL, pp->modl, 16);
    ADD(PTLF_CHUNK_QUAN, PTLF_GLOBAL, quan, sizeof quan);
    if (vis)
        ADD(PTLF_CHUNK_VDIR, PTLF_GLOBAL, pp->vdir, pp->vdir_len);
    for (c = 0; c < 3; c++) {
        size_t px = c ? 1 : (size_t)pp->w * pp->h;
        static uint8_t lq[9], hn[2] = {128, 128};
        memset(lq, 0, sizeof lq);
        ADD(PTLF_CHUNK_CHRM, c, c ? zero : pp->chroma, 3 * px);
        ADD(PTLF_CHUNK_DPTH, c, c ? dpth0 : dp, 2 * px);
        ADD(PTLF_CHUNK_LUMQ, c, c ? lq : pp->lumq, 9 * px);
        if (horizon)
            ADD(PTLF_CHUNK_HNRM, c, c ? hn : pp->hnrm, 2 * px);
        if (vis)
            ADD(PTLF_CHUNK_VISB, c, c ? small_visb : pp->visb,
                c ? pp->d_count : pp->visb_len);
    }
#undef ADD
    f = p3_build(PTLF_PROFILE_LIGHT_FIELD_MODEL, PTLF_FLAG_HAS_DEPTH, 3, ch, n,
                 size);
    free(dp);
    return f;
}

/* Open it from memory; the decoder keeps pointers into f and ws. */
static inline ptlf_status p3_open(ptlf_decoder *d, const uint8_t *f,
                                  size_t size, void **ws)
{
    ptlf_limits lim;
    size_t n;
    ptlf_limits_default(&lim);
    lim.use_zstd = 0;
    n = ptlf_workspace_size(&lim);
    *ws = aligned_alloc(64, (n + 63) & ~(size_t)63);
    return ptlf_open_memory(d, f, size, &lim, *ws, n);
}

#endif
