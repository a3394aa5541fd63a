/*
 * fuzz_container_decode.c - the container fuzz target's chunk decoding, against
 * one-shot zstd and a reference unfilter
 * (fuzz_container.h).
 */
#include "fuzz_container.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef PTLF_NO_ZSTD
#define ZSTD_STATIC_LINKING_ONLY
#include <zstd.h>
#endif

/* ------------------------------------------------------------------ */
/* Chunk decoding, with a reference decoder.                           */

/* REF_FRAME: §7 step 1 (header, block walk) fails: exactly
 * PTLF_E_ZSTD_FRAME. REF_DATA: step 2 (the blocks) fails: exactly
 * PTLF_E_ZSTD_DATA. REF_MAYBE: libzstd decoded the frame whole, but it has
 * a compressed block in a frame whose Block_Maximum_Size is under 128 KiB,
 * and a whole-frame decode cannot see whether that block's output exceeds
 * it: PTLF_OK (with the reference's bytes) or PTLF_E_ZSTD_DATA. */
typedef enum ref_result { REF_OK, REF_FRAME, REF_DATA, REF_MAYBE, REF_SKIP } ref_result;

#ifndef PTLF_NO_ZSTD
/* Step 1's walk over the block headers and step 2's block-header faults,
 * as §7 words them (written from the spec, not from zstd_frame.c). */
static ref_result ref_walk(const uint8_t *f, uint64_t n, uint64_t pos,
                           uint64_t block_max, int checksum, int *compressed)
{
    int data = 0, last = 0;
    *compressed = 0;
    while (!last) {
        uint32_t h, type, size;
        uint64_t len;
        if (n - pos < 3)
            return REF_FRAME;
        h = f[pos] | (uint32_t)f[pos + 1] << 8 | (uint32_t)f[pos + 2] << 16;
        last = (int)(h & 1u);
        type = (h >> 1) & 3u;
        size = h >> 3;
        len = type == 1 ? 1 : size;
        if (n - pos - 3 < len)
            return REF_FRAME;
        if (type == 3 || size > block_max || (type == 2 && size == 131072u))
            data = 1;
        if (type == 2)
            *compressed = 1;
        pos += 3 + len;
    }
    if (checksum) {
        if (n - pos < 4)
            return REF_FRAME;
        pos += 4;
    }
    if (pos != n)
        return REF_FRAME;
    return data ? REF_DATA : REF_OK;
}
#endif

/* Decode chunk ch from the file bytes as the spec says (§7), into out. */
static ref_result ref_decode(const ctx *c, const ptlf_chunk *ch, uint8_t *out)
{
    const uint8_t *src = c->file + ch->offset;
    ref_result rr = REF_OK;
    if (ch->codec == PTLF_CODEC_RAW) {
        memcpy(out, src, (size_t)ch->raw_length);
    } else {
#ifdef PTLF_NO_ZSTD
        return REF_SKIP;
#else
        ZSTD_frameHeader fh;
        size_t r = ZSTD_getFrameHeader(&fh, src, (size_t)ch->stored_length);
        uint64_t block_max;
        int compressed;
        if (ZSTD_isError(r) || r != 0 || fh.frameType != ZSTD_frame ||
            fh.dictID != 0 || fh.frameContentSize != ch->raw_length ||
            fh.windowSize > ((unsigned long long)1 << 23))
            return REF_FRAME;
        block_max = fh.windowSize < 131072u ? fh.windowSize : 131072u;
        rr = ref_walk(src, ch->stored_length, fh.headerSize, block_max,
                      (int)fh.checksumFlag, &compressed);
        if (rr != REF_OK)
            return rr;
        r = ZSTD_decompress(out, (size_t)ch->raw_length, src,
                            (size_t)ch->stored_length);
        if (ZSTD_isError(r) || r != ch->raw_length)
            return REF_DATA;
        if (compressed && block_max < 131072u)
            rr = REF_MAYBE;
#endif
    }
    if (ch->filter == PTLF_FILTER_ROW_DELTA) {
        uint64_t w, h, sample = ch->type == PTLF_CHUNK_DPTH ? 2u : 1u, row, i;
        uint64_t row_bytes;
        file_dims(c, ch->camera, &w, &h);
        row_bytes = w * sample;
        for (row = 0; row + row_bytes <= ch->raw_length; row += row_bytes) {
            uint8_t *p = out + row;
            for (i = 1; i < w; i++) {
                if (sample == 1) {
                    p[i] = (uint8_t)(p[i] + p[i - 1]);
                } else {
                    unsigned v = (unsigned)(p[2 * i] | p[2 * i + 1] << 8) +
                                 (unsigned)(p[2 * i - 2] | p[2 * i - 1] << 8);
                    p[2 * i] = (uint8_t)v;
                    p[2 * i + 1] = (uint8_t)(v >> 8);
                }
            }
        }
    }
    return rr;
}

static void check_decode_one(ctx *c, const ptlf_chunk *ch)
{
    fz_buf bm, br;
    ptlf_status sm, sr;
    size_t raw = (size_t)ch->raw_length, slack = c->p.dst_slack;
    uint8_t small[1];
    ptlf_chunk bad;

    /* Too small a buffer, a forged entry: refused without harm. */
    if (raw > 0) {
        sm = fz_status(ptlf_decode_chunk(&c->dm, ch, small, raw - 1u, c->flags),
                       "ptlf_decode_chunk");
        FZ_ASSERT(sm == PTLF_E_BUFFER, "decode_chunk %u into %zu of %zu bytes: %s",
                  ch->index, raw - 1u, raw, ptlf_status_name(sm));
    }
    bad = *ch;
    bad.raw_length = 1;
    bad.stored_length = 1;
    bad.offset = 0;
    if (bad.raw_length != ch->raw_length || bad.offset != ch->offset) {
        sm = fz_status(ptlf_decode_chunk(&c->dr, &bad, small, 1, c->flags),
                       "ptlf_decode_chunk");
        FZ_ASSERT(sm == PTLF_E_ARGUMENT, "decode_chunk of a forged entry: %s",
                  ptlf_status_name(sm));
    }
    bad = *ch;
    bad.index = c->info.chunk_count;
    sm = fz_status(ptlf_decode_chunk(&c->dm, &bad, small, 1, c->flags),
                   "ptlf_decode_chunk");
    FZ_ASSERT(sm == PTLF_E_ARGUMENT, "decode_chunk of entry chunk_count: %s",
              ptlf_status_name(sm));

    if (raw > CAP_CHUNK_RAW || c->decoded + raw > CAP_DECODE_TOTAL)
        return;
    c->decoded += raw;
    fz_buf_init(&bm, raw, slack);
    fz_buf_init(&br, raw, slack);
    sm = fz_status(ptlf_decode_chunk(&c->dm, ch, bm.data, raw + slack, c->flags),
                   "ptlf_decode_chunk");
    sr = fz_status(ptlf_decode_chunk(&c->dr, ch, br.data, raw + slack, c->flags),
                   "ptlf_decode_chunk");
    fz_buf_check(&bm, "ptlf_decode_chunk (memory)");
    fz_buf_check(&br, "ptlf_decode_chunk (reader)");
    FZ_ASSERT(sm == sr, "decode_chunk %u: memory %s, reader %s", ch->index,
              ptlf_status_name(sm), ptlf_status_name(sr));
    FZ_ASSERT(ptlf_error_chunk(&c->dm) == ptlf_error_chunk(&c->dr),
              "decode_chunk %u: error chunks differ", ch->index);
    check_sticky(&c->dm, sm, "ptlf_decode_chunk");
    check_sticky(&c->dr, sr, "ptlf_decode_chunk");
    if (sm == PTLF_OK)
        FZ_ASSERT(memcmp(bm.data, br.data, raw) == 0,
                  "decode_chunk %u: memory and reader bytes differ", ch->index);

    /* The reference: expected status and bytes. */
    {
        uint8_t *ref = (uint8_t *)fz_xmalloc(raw);
        uint32_t crc = ptlf_crc32c(0, c->file + ch->offset,
                                   (size_t)ch->stored_length);
        ptlf_status want;
        ref_result rr = REF_SKIP;
        if (ch->codec == PTLF_CODEC_ZSTD && !c->p.lim.use_zstd)
            want = PTLF_E_UNSUPPORTED;
        else if (!(c->flags & PTLF_DECODE_NO_CRC) && crc != ch->crc)
            want = PTLF_E_CHUNK_CRC;
        else {
            rr = ref_decode(c, ch, ref);
            want = rr == REF_OK || rr == REF_MAYBE ? PTLF_OK
                   : rr == REF_FRAME               ? PTLF_E_ZSTD_FRAME
                                                   : PTLF_E_ZSTD_DATA;
        }
        if (rr == REF_MAYBE)
            FZ_ASSERT(sm == PTLF_OK || sm == PTLF_E_ZSTD_DATA,
                      "decode_chunk %u: small-window frame gives %s", ch->index,
                      ptlf_status_name(sm));
        else if (rr != REF_SKIP || want != PTLF_OK)
            FZ_ASSERT(sm == want, "decode_chunk %u (codec %u filter %u): %s, "
                                  "reference says %s",
                      ch->index, ch->codec, ch->filter, ptlf_status_name(sm),
                      ptlf_status_name(want));
        if (sm == PTLF_OK && (rr == REF_OK || rr == REF_MAYBE))
            FZ_ASSERT(memcmp(bm.data, ref, raw) == 0,
                      "decode_chunk %u: bytes differ from the reference",
                      ch->index);
        free(ref);
    }
    fz_buf_free(&bm);
    fz_buf_free(&br);
}

void check_chunks(ctx *c)
{
    uint32_t i, n = c->info.chunk_count < CAP_CHUNKS ? c->info.chunk_count
                                                      : CAP_CHUNKS;
    for (i = 0; i < n; i++) {
        ptlf_chunk a, b, f;
        ptlf_status sm, sr;
        if (!healthy(c))
            return;
        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        sm = fz_status(ptlf_get_chunk(&c->dm, i, &a), "ptlf_get_chunk");
        sr = fz_status(ptlf_get_chunk(&c->dr, i, &b), "ptlf_get_chunk");
        FZ_ASSERT(sm == PTLF_OK && sr == PTLF_OK, "get_chunk(%u)", i);
        FZ_ASSERT(memcmp(&a, &b, sizeof a) == 0 && a.index == i,
                  "chunk %u differs", i);
        /* find_chunk must find exactly this entry (no duplicates). */
        memset(&f, 0, sizeof f);
        sm = fz_status(ptlf_find_chunk(&c->dr, a.camera, a.type, &f),
                       "ptlf_find_chunk");
        FZ_ASSERT(sm == PTLF_OK && memcmp(&f, &a, sizeof f) == 0,
                  "find_chunk(%u, %08x) for entry %u: %s, entry %u", a.camera,
                  a.type, i, ptlf_status_name(sm), f.index);
        check_decode_one(c, &a);
    }
    if (healthy(c)) {
        ptlf_chunk a;
        FZ_ASSERT(ptlf_get_chunk(&c->dm, c->info.chunk_count, &a) ==
                      PTLF_E_ARGUMENT,
                  "get_chunk(chunk_count)");
        FZ_ASSERT(ptlf_find_chunk(&c->dm, c->info.camera_count,
                                  PTLF_CHUNK_LUMF, &a) == PTLF_E_ARGUMENT,
                  "find_chunk(camera_count)");
        {
            /* A type that no group holds. */
            ptlf_status s = fz_status(
                ptlf_find_chunk(&c->dm, PTLF_GLOBAL, PTLF_CHUNK_LUMF, &a),
                "ptlf_find_chunk");
            FZ_ASSERT(s == PTLF_E_ARGUMENT, "find_chunk(global, LUMF): %s",
                      ptlf_status_name(s));
        }
    }
}
