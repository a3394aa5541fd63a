/*
 * fuzz_container_io.c - the container fuzz target's zero-copy planes, verify
 * and failing readers
 * (fuzz_container.h).
 */
#include "fuzz_container.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ */
/* Zero copy (memory decoder only), verify.                            */

void check_in_place(ctx *c)
{
    uint32_t i, n = c->info.chunk_count < CAP_CHUNKS ? c->info.chunk_count
                                                      : CAP_CHUNKS;
    for (i = 0; i < n; i++) {
        ptlf_chunk ch;
        const uint8_t *p = NULL;
        ptlf_status s, want;
        if (!healthy_as(c, 0)) /* only the memory decoder ran the last call */
            return;
        FZ_ASSERT(ptlf_get_chunk(&c->dm, i, &ch) == PTLF_OK, "get_chunk");
        s = fz_status(ptlf_chunk_in_place(&c->dm, &ch, &p, c->flags),
                      "ptlf_chunk_in_place");
        if (ch.codec != PTLF_CODEC_RAW || ch.filter != PTLF_FILTER_NONE)
            want = PTLF_E_UNSUPPORTED;
        else if (!(c->flags & PTLF_DECODE_NO_CRC) &&
                 ptlf_crc32c(0, c->file + ch.offset, (size_t)ch.stored_length) !=
                     ch.crc)
            want = PTLF_E_CHUNK_CRC;
        else
            want = PTLF_OK;
        FZ_ASSERT(s == want, "chunk_in_place(%u): %s, expected %s", i,
                  ptlf_status_name(s), ptlf_status_name(want));
        check_sticky(&c->dm, s, "ptlf_chunk_in_place");
        if (s == PTLF_OK)
            FZ_ASSERT(p == c->file + ch.offset, "chunk_in_place(%u): pointer",
                      i);
        s = fz_status(ptlf_chunk_in_place(&c->dr, &ch, &p, c->flags),
                      "ptlf_chunk_in_place");
        FZ_ASSERT(s == PTLF_E_UNSUPPORTED, "chunk_in_place on a reader: %s",
                  ptlf_status_name(s));
    }
}

void check_verify(ctx *c)
{
    ptlf_status sm, sr;
    if (!healthy_as(c, 0)) /* after check_in_place */
        return;
    sm = fz_status(ptlf_verify(&c->dm), "ptlf_verify");
    sr = fz_status(ptlf_verify(&c->dr), "ptlf_verify");
    FZ_ASSERT(sm == sr && ptlf_error_chunk(&c->dm) == ptlf_error_chunk(&c->dr),
              "verify: memory %s (chunk %u), reader %s (chunk %u)",
              ptlf_status_name(sm), ptlf_error_chunk(&c->dm),
              ptlf_status_name(sr), ptlf_error_chunk(&c->dr));
    check_sticky(&c->dm, sm, "ptlf_verify");
    if (sm == PTLF_OK) {
        /* Oracle: every CRC matches and every padding byte is zero. */
        uint64_t pos = 64u + 40u * (uint64_t)c->info.chunk_count, i;
        for (i = 0; i < c->info.chunk_count; i++) {
            const uint8_t *e = c->file + 64 + 40 * i;
            uint64_t off = fz_le64(e + 16), len = fz_le64(e + 24);
            FZ_ASSERT(ptlf_crc32c(0, c->file + off, (size_t)len) ==
                          fz_le32(e + 12),
                      "verify passed a bad CRC in chunk %llu",
                      (unsigned long long)i);
            for (; pos < off; pos++)
                FZ_ASSERT(c->file[pos] == 0,
                          "verify passed padding byte %llu = %02x",
                          (unsigned long long)pos, c->file[pos]);
            pos = off + len;
        }
    }
}

/* A reader whose n-th call fails: the failing call must say PTLF_E_IO. */
typedef struct fault_run {
    ptlf_decoder d;
    fz_reader r;
    int stop;
} fault_run;

/* After one call: if its read failed, it must have said PTLF_E_IO; stop at
 * the first failure of either kind. */
static void fault_step(fault_run *f, int failed_before, ptlf_status s,
                       const char *what)
{
    fz_status(s, what);
    if (!failed_before && f->r.failed) {
        FZ_ASSERT(s == PTLF_E_IO, "%s: read %llu failed, it says %s", what,
                  (unsigned long long)f->r.fail_at, ptlf_status_name(s));
        f->stop = 1;
    }
    if (s != PTLF_OK && s != PTLF_E_ARGUMENT && s != PTLF_E_BUFFER)
        f->stop = 1;
}

#define FAULT_STEP(f, call, what)                                              \
    do {                                                                       \
        int fb_ = (f)->r.failed;                                               \
        if (!(f)->stop)                                                        \
            fault_step((f), fb_, (call), (what));                              \
    } while (0)

void check_faults(ctx *c)
{
    fault_run f;
    ptlf_status s;
    uint32_t i;
    uint8_t *ws = (uint8_t *)fz_xmalloc(c->ws_size);
    memset(&f, 0, sizeof f);
    f.r.data = c->file;
    f.r.size = c->size;
    f.r.fail_at = 1u + c->p.fault_at;
    s = fz_status(ptlf_open_reader(&f.d, fz_read, &f.r, c->size, &c->p.lim, ws,
                                   c->ws_size),
                  "ptlf_open_reader (faulty)");
    if (f.r.failed)
        FZ_ASSERT(s == PTLF_E_IO, "open: read %llu failed, open says %s",
                  (unsigned long long)f.r.fail_at, ptlf_status_name(s));
    else
        FZ_ASSERT(s == c->open_status, "open: no read failed, but %s vs %s",
                  ptlf_status_name(s), ptlf_status_name(c->open_status));
    f.stop = s != PTLF_OK;
    if (!f.stop) {
        ptlf_info info;
        ptlf_camera cam;
        ptlf_chunk ch;
        int16_t dir[3];
        uint16_t tri[3];
        char key[256];
        uint8_t value[64];
        size_t need = 0;
        FAULT_STEP(&f, ptlf_get_info(&f.d, &info), "get_info (faulty)");
        for (i = 0; i < c->info.camera_count && i < 4u; i++)
            FAULT_STEP(&f, ptlf_get_camera(&f.d, i, &cam), "get_camera (faulty)");
        if (c->info.light_count)
            FAULT_STEP(&f, ptlf_get_light(&f.d, c->info.light_count - 1u, dir,
                                          NULL),
                       "get_light (faulty)");
        if (c->info.triangle_count)
            FAULT_STEP(&f, ptlf_get_triangle(&f.d, 0, tri),
                       "get_triangle (faulty)");
        if (c->info.meta_count)
            FAULT_STEP(&f, ptlf_get_meta(&f.d, c->info.meta_count - 1u, key,
                                         sizeof key, value, sizeof value, NULL,
                                         NULL),
                       "get_meta (faulty)");
        FAULT_STEP(&f, ptlf_find_chunk(&f.d, 0, PTLF_CHUNK_CHRM, &ch),
                   "find_chunk (faulty)");
        FAULT_STEP(&f, ptlf_camera_buffer_size(&f.d, 0, &need),
                   "camera_buffer_size (faulty)");
        if (!f.stop && need <= CAP_CAMERA_BUF) {
            ptlf_planes pl;
            uint8_t *buf = (uint8_t *)fz_xmalloc(need);
            FAULT_STEP(&f, ptlf_decode_camera(&f.d, 0, &pl, buf, need, c->flags),
                       "decode_camera (faulty)");
            free(buf);
        }
        for (i = 0; !f.stop && i < c->info.chunk_count && i < 16u; i++) {
            FAULT_STEP(&f, ptlf_get_chunk(&f.d, i, &ch), "get_chunk (faulty)");
            if (!f.stop && ch.raw_length <= CAP_CHUNK_RAW &&
                c->decoded + ch.raw_length <= CAP_DECODE_TOTAL) {
                uint8_t *buf = (uint8_t *)fz_xmalloc((size_t)ch.raw_length);
                c->decoded += ch.raw_length;
                FAULT_STEP(&f, ptlf_decode_chunk(&f.d, &ch, buf,
                                                 (size_t)ch.raw_length,
                                                 c->flags),
                           "decode_chunk (faulty)");
                free(buf);
            }
        }
        FAULT_STEP(&f, ptlf_verify(&f.d), "verify (faulty)");
    }
    free(ws);
}
