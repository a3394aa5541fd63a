/*
 * fuzz_container.c - libFuzzer target over every runtime entry point that
 * reads untrusted bytes.
 *
 * Input: a .ptlf container, optionally followed by a parameter trailer
 * (fuzz_common.h, fz_split; layout in parse_params below). The same bytes
 * are opened twice, with ptlf_open_memory and with ptlf_open_reader, and
 * every result of the two decoders must agree (status, error chunk, info,
 * cameras, lights, triangles, metadata, chunks, decoded bytes, planes,
 * relit pixels, verify). Beyond the differential checks, files the runtime
 * accepts are checked against the spec by independent oracles: layout and
 * index rules, camera/light/topology/metadata rules, chunk decoding (zstd
 * one-shot decompression + reference unfilter) and a reference §9 relight.
 * Any disagreement, unknown status, canary hit or out-of-file read aborts.
 *
 * This file holds the entry point, the trailer and the two decoders; the
 * checks are in fuzz_container_*.c by what they check (fuzz_container.h).
 */
#include "fuzz_container.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void parse_params(const uint8_t *t, size_t n, params *p)
{
    fz_src s;
    uint16_t cams, w, h;
    uint32_t chunks, io;
    uint8_t inval;
    fz_src_init(&s, t, n);
    p->mode = fz_u8(&s);         /* 0 */
    p->trunc = fz_u8(&s);        /* 1 */
    p->fault_at = fz_u16(&s);    /* 2 */
    p->limit_bits = fz_u8(&s);   /* 4 */
    cams = fz_u16(&s);           /* 5 */
    w = fz_u16(&s);              /* 7 */
    h = fz_u16(&s);              /* 9 */
    chunks = fz_u32(&s);         /* 11 */
    io = fz_u32(&s);             /* 15 */
    p->ws_mode = fz_u8(&s);      /* 19 */
    p->light[0] = fz_i32(&s);    /* 20 */
    p->light[1] = fz_i32(&s);    /* 24 */
    p->light[2] = fz_i32(&s);    /* 28 */
    p->tau = fz_u16(&s);         /* 32 */
    p->relight_bits = fz_u8(&s); /* 34 */
    p->fmt = fz_u8(&s);          /* 35 */
    p->row0 = fz_u16(&s);        /* 36 */
    p->rows = fz_u16(&s);        /* 38 */
    p->stride_slack = fz_u8(&s); /* 40 */
    p->dst_slack = fz_u8(&s);    /* 41 */
    p->key_cap = fz_u16(&s);     /* 42 */
    p->value_cap = fz_u16(&s);   /* 44 */
    p->extra_camera = fz_u32(&s); /* 46 */
    p->cambuf_shrink = fz_u32(&s); /* 50 */
    inval = fz_u8(&s);           /* 54 */
    {
        uint8_t mode_bits = fz_u8(&s); /* 55 */
        uint16_t gain = fz_u16(&s);    /* 56 */
        uint16_t kd = fz_u16(&s);      /* 58 */
        uint16_t ks = fz_u16(&s);      /* 60 */
        uint16_t ex = fz_u16(&s);      /* 62 */
        ptlf_mode_defaults(&p->mp);
        p->mp.mode = mode_bits & 3u;
        if (mode_bits & 0x80u) { /* raw values, often invalid */
            p->mp.mode = mode_bits & 7u;
            p->mp.gain_q8 = gain;
            p->mp.kd_q14 = kd;
            p->mp.ks_q14 = ks;
            p->mp.exponent = ex;
        } else if (mode_bits & 0x40u) { /* valid values */
            p->mp.gain_q8 = 256u + gain % 2305u;
            p->mp.kd_q14 = kd % 16385u;
            p->mp.ks_q14 = ks % 16385u;
            p->mp.exponent = 1u + ex % 1000u;
        }
    }

    ptlf_limits_default(&p->lim);
    p->lim_valid = 1;
    if (!(p->mode & M_LIMITS)) {
        p->limit_bits = 0;
        p->ws_mode = 0;
        return;
    }
    if (p->limit_bits & L_CAMERAS)
        p->lim.max_cameras = 1u + cams % PTLF_MAX_CAMERAS;
    if (p->limit_bits & L_DIMS) {
        p->lim.max_width = 1u + w % PTLF_MAX_DIMENSION;
        p->lim.max_height = 1u + h % PTLF_MAX_DIMENSION;
    }
    if (p->limit_bits & L_CHUNKS)
        p->lim.max_chunks = 3u + chunks % (PTLF_MAX_CHUNKS - 2u);
    if (p->limit_bits & L_IO_BLOCK)
        p->lim.io_block = (p->limit_bits & L_IO_ANY)
                              ? 512u + io % ((1u << 20) - 511u)
                              : 512u + (io & 0x1fffu);
    if (p->limit_bits & L_NO_ZSTD)
        p->lim.use_zstd = 0;
    if (p->limit_bits & L_INVALID) {
        p->lim_valid = 0;
        switch (inval % 7u) {
        case 0: p->lim.max_cameras = inval & 1u ? 0u : PTLF_MAX_CAMERAS + 1u; break;
        case 1: p->lim.max_width = inval & 1u ? 0u : PTLF_MAX_DIMENSION + 1u; break;
        case 2: p->lim.max_height = inval & 1u ? 0u : PTLF_MAX_DIMENSION + 1u; break;
        case 3: p->lim.max_chunks = inval & 1u ? 2u : PTLF_MAX_CHUNKS + 1u; break;
        case 4: p->lim.io_block = inval & 1u ? 511u : (1u << 20) + 1u; break;
        case 5: p->lim.use_zstd = 2u + inval; break;
        default: p->lim_valid = 1; break; /* valid after all */
        }
    }
    if (!(p->limit_bits & L_WORKSPACE))
        p->ws_mode = 0;
}


static ptlf_status open_both(ctx *c)
{
    ptlf_status sm, sr;
    c->rd.data = c->file;
    c->rd.size = c->size;
    c->rd.calls = 0;
    c->rd.fail_at = 0;
    c->rd.failed = 0;
    sm = fz_status(ptlf_open_memory(&c->dm, c->file, c->size, &c->p.lim,
                                    c->wsm, c->ws_size),
                   "ptlf_open_memory");
    sr = fz_status(ptlf_open_reader(&c->dr, fz_read, &c->rd, c->size, &c->p.lim,
                                    c->wsr, c->ws_size),
                   "ptlf_open_reader");
    FZ_ASSERT(sm == sr, "open: memory gives %s, reader gives %s",
              ptlf_status_name(sm), ptlf_status_name(sr));
    FZ_ASSERT(ptlf_error_chunk(&c->dm) == ptlf_error_chunk(&c->dr),
              "open %s: error chunk %u (memory) vs %u (reader)",
              ptlf_status_name(sm), ptlf_error_chunk(&c->dm),
              ptlf_error_chunk(&c->dr));
    return sm;
}

/* Both decoders usable again (after a sticky error), within the cap.
 * strict: both must be in the same state (they ran the same calls). */
int healthy_as(ctx *c, int strict)
{
    ptlf_info a, b;
    ptlf_status sm = fz_status(ptlf_get_info(&c->dm, &a), "ptlf_get_info");
    ptlf_status sr = fz_status(ptlf_get_info(&c->dr, &b), "ptlf_get_info");
    FZ_ASSERT(!strict || sm == sr, "get_info: memory %s, reader %s",
              ptlf_status_name(sm), ptlf_status_name(sr));
    if (sm == PTLF_OK && sr == PTLF_OK)
        return 1;
    if (c->reopens >= CAP_REOPENS)
        return 0;
    c->reopens++;
    sm = open_both(c);
    FZ_ASSERT(sm == PTLF_OK, "reopen of a file that opened gives %s",
              ptlf_status_name(sm));
    return 1;
}

/* A call that failed with a file error must have made it sticky. */
void check_sticky(ptlf_decoder *d, ptlf_status s, const char *what)
{
    ptlf_info info;
    if (fz_is_file_error(s)) {
        ptlf_status t = fz_status(ptlf_get_info(d, &info), "ptlf_get_info");
        FZ_ASSERT(t == s, "%s failed with %s but the decoder then says %s",
                  what, ptlf_status_name(s), ptlf_status_name(t));
    }
}

/* ------------------------------------------------------------------ */

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ctx c;
    fz_input in;
    size_t need;

    check_static_api();
    memset(&c, 0, sizeof c);
    fz_split(data, size, &in);
    parse_params(in.trailer, in.trailer_size, &c.p);
    if (c.p.mode & M_KEEP_TRAILER) {
        free(in.file);
        in.file = fz_dup(data, size);
        in.file_size = size;
    }
    fz_fix_crcs(in.file, in.file_size, c.p.mode & M_FIXUPS);
    if ((c.p.mode & M_TRUNCATE) && c.p.trunc) {
        size_t cut = c.p.trunc < in.file_size ? c.p.trunc : in.file_size;
        uint8_t *t = fz_dup(in.file, in.file_size - cut); /* exact size again */
        free(in.file);
        in.file = t;
        in.file_size -= cut;
    }
    c.file = in.file;
    c.size = in.file_size;
    c.flags = (c.p.mode & M_NO_CRC) ? PTLF_DECODE_NO_CRC : 0u;

    check_prepare_any(size > 64 ? data + 64 : data, size > 64 ? size - 64 : size,
                      &c.p);

    need = ptlf_workspace_size(&c.p.lim);
    FZ_ASSERT((need == 0) == !c.p.lim_valid, "workspace_size %zu for %s limits",
              need, c.p.lim_valid ? "valid" : "invalid");
    c.ws_size = need ? need : 4096u;
    if (c.p.ws_mode % 3u == 1u)
        c.ws_size = c.ws_size > 8 ? c.ws_size - 8u : 0u; /* too small */
    else if (c.p.ws_mode % 3u == 2u)
        c.ws_size += 64u * (c.p.ws_mode & 0x3fu) + 8u; /* more than needed */
    c.wsm = (uint8_t *)fz_xmalloc(c.ws_size);
    c.wsr = (uint8_t *)fz_xmalloc(c.ws_size);

    c.open_status = open_both(&c);
    {
        static int debug = -1;
        if (debug < 0)
            debug = getenv("PTLF_FUZZ_DEBUG") != NULL;
        if (debug)
            fprintf(stderr, "fuzz: %zu+%zu bytes, mode %02x limits %02x: open "
                            "%s (chunk %u)\n",
                    c.size, in.trailer_size, c.p.mode, c.p.limit_bits,
                    ptlf_status_name(c.open_status), ptlf_error_chunk(&c.dm));
    }
    if (!c.p.lim_valid)
        FZ_ASSERT(c.open_status == PTLF_E_ARGUMENT, "invalid limits: %s",
                  ptlf_status_name(c.open_status));
    else if (c.p.ws_mode % 3u == 1u)
        FZ_ASSERT(c.open_status == PTLF_E_WORKSPACE, "small workspace: %s",
                  ptlf_status_name(c.open_status));
    if (c.p.ws_mode % 3u == 0u && c.p.lim_valid && (c.p.ws_mode & 0x40u) &&
        c.ws_size > 8) {
        /* Misaligned workspace. */
        ptlf_decoder d;
        ptlf_status s = fz_status(ptlf_open_memory(&d, c.file, c.size, &c.p.lim,
                                                   c.wsm + 4, c.ws_size - 4u),
                                  "ptlf_open_memory (misaligned)");
        FZ_ASSERT(s == PTLF_E_WORKSPACE, "misaligned workspace: %s",
                  ptlf_status_name(s));
    }

    if (c.open_status != PTLF_OK) {
        /* A failed decoder refuses everything, the same way twice. */
        ptlf_info i1;
        ptlf_camera cam;
        ptlf_chunk ch;
        ptlf_status s1 = fz_status(ptlf_get_info(&c.dm, &i1), "ptlf_get_info");
        FZ_ASSERT(s1 != PTLF_OK, "get_info OK after open failed with %s",
                  ptlf_status_name(c.open_status));
        if (fz_is_file_error(c.open_status))
            FZ_ASSERT(s1 == c.open_status, "open %s, then get_info %s",
                      ptlf_status_name(c.open_status), ptlf_status_name(s1));
        FZ_ASSERT(fz_status(ptlf_get_camera(&c.dr, 0, &cam), "ptlf_get_camera") !=
                      PTLF_OK,
                  "get_camera after failed open");
        FZ_ASSERT(fz_status(ptlf_verify(&c.dr), "ptlf_verify") != PTLF_OK,
                  "verify after failed open");
        FZ_ASSERT(fz_status(ptlf_find_chunk(&c.dm, 0, PTLF_CHUNK_LUMF, &ch),
                            "ptlf_find_chunk") != PTLF_OK,
                  "find_chunk after failed open");
        if (fz_status(ptlf_get_chunk(&c.dm, 0, &ch), "ptlf_get_chunk") ==
            PTLF_OK) {
            uint8_t b[64];
            FZ_ASSERT(fz_status(ptlf_decode_chunk(&c.dm, &ch, b, sizeof b, 0),
                                "ptlf_decode_chunk") != PTLF_OK,
                      "decode_chunk after failed open");
        }
        if ((c.p.mode & M_FAULTS) && c.p.lim_valid && c.p.ws_mode % 3u != 1u)
            check_faults(&c);
    } else {
        FZ_ASSERT(ptlf_get_info(&c.dm, &c.info) == PTLF_OK, "get_info");
        {
            ptlf_info b;
            memset(&b, 0, sizeof b);
            FZ_ASSERT(ptlf_get_info(&c.dr, &b) == PTLF_OK, "get_info");
            FZ_ASSERT(b.version_major == c.info.version_major &&
                          b.version_minor == c.info.version_minor &&
                          b.profile == c.info.profile &&
                          b.flags == c.info.flags &&
                          b.camera_count == c.info.camera_count &&
                          b.chunk_count == c.info.chunk_count &&
                          b.file_size == c.info.file_size &&
                          b.tau_q14 == c.info.tau_q14 &&
                          b.light_count == c.info.light_count &&
                          b.triangle_count == c.info.triangle_count &&
                          b.meta_count == c.info.meta_count,
                      "info differs between memory and reader");
        }
        check_accessors(&c);
        check_chunks(&c);
        check_cameras(&c);
        check_in_place(&c);
        check_verify(&c);
        if (c.p.mode & M_FAULTS)
            check_faults(&c);
    }
    free(c.wsm);
    free(c.wsr);
    free(in.file);
    return 0;
}
