/*
 * zstd_hook.c - ZSTD chunks (spec §7) through a decompressor the caller
 * supplies (ptlf_set_zstd_hook): a hardware decoder, the device's own
 * zstd, or JavaScript in a browser. The runtime checks the frame rules
 * itself, from the frame header and the block headers, without
 * decompressing, so that a file gets the same status whatever the hook
 * is; the hook only turns blocks into bytes. Compiled in with
 * PTLF_ZSTD_HOOK (ptlf_internal.h).
 */
#include "ptlf_internal.h"

#if PTLF_ZSTD_HOOK

#define ZSTD_MAGIC 0xFD2FB528u
#define ZSTD_WINDOW_MAX ((uint64_t)1 << 23) /* §7 */
#define ZSTD_BLOCK_MAX ((uint64_t)1 << 17)

/* The frame header (RFC 8878 §3.1.1.1) against §7: a zstd frame (not
 * skippable), the reserved bit clear, no dictionary, Frame_Content_Size
 * present and equal to raw_length, window <= 2^23. On success *head_len is
 * the header's length, *block_max the largest legal Block_Size and
 * *checksum whether a Content_Checksum follows the blocks. */
static ptlf_status frame_header(const uint8_t *f, size_t n,
                                uint64_t raw_length, size_t *head_len,
                                uint64_t *block_max, unsigned *checksum)
{
    unsigned fhd, single, dict_bytes, fcs_bytes, i;
    uint64_t window = 0, fcs = 0;
    size_t pos = 5;
    if (n < 5 || ptlf_le32(f) != ZSTD_MAGIC)
        return PTLF_E_ZSTD_FRAME;
    fhd = f[4];
    if (fhd & 0x08u) /* reserved bit */
        return PTLF_E_ZSTD_FRAME;
    single = fhd >> 5 & 1u;
    dict_bytes = (fhd & 3u) == 3u ? 4u : fhd & 3u;
    fcs_bytes = (fhd >> 6) == 0 ? single : 1u << (fhd >> 6);
    if (!single) {
        unsigned wd;
        if (n < 6)
            return PTLF_E_ZSTD_FRAME;
        wd = f[5];
        window = (uint64_t)1 << (10u + (wd >> 3));
        window += (window >> 3) * (wd & 7u);
        pos = 6;
    }
    if (n - pos < (size_t)dict_bytes + fcs_bytes || fcs_bytes == 0)
        return PTLF_E_ZSTD_FRAME; /* cut short, or no content size */
    for (i = 0; i < dict_bytes; i++)
        if (f[pos + i] != 0)
            return PTLF_E_ZSTD_FRAME; /* a dictionary */
    pos += dict_bytes;
    for (i = 0; i < fcs_bytes; i++)
        fcs |= (uint64_t)f[pos + i] << (8u * i);
    if (fcs_bytes == 2)
        fcs += 256u;
    pos += fcs_bytes;
    if (single)
        window = fcs;
    if (fcs != raw_length || window > ZSTD_WINDOW_MAX)
        return PTLF_E_ZSTD_FRAME;
    *head_len = pos;
    *block_max = window < ZSTD_BLOCK_MAX ? window : ZSTD_BLOCK_MAX;
    *checksum = fhd >> 2 & 1u;
    return PTLF_OK;
}

ptlf_status ptlf_zstd_hook_check_header(const uint8_t *head, size_t head_len,
                                        uint64_t raw_length)
{
    size_t hl;
    uint64_t bm;
    unsigned ck;
    return frame_header(head, head_len, raw_length, &hl, &bm, &ck);
}

/* The whole frame's extent and block headers: first R28 (the blocks and
 * the checksum end exactly at len), then R29 (no reserved block type, no
 * Block_Size over Block_Maximum_Size), the order spec §7 gives. */
static ptlf_status frame_walk(const uint8_t *f, size_t len,
                              uint64_t raw_length)
{
    size_t pos;
    uint64_t block_max;
    unsigned checksum, bad_block = 0;
    ptlf_status s = frame_header(f, len, raw_length, &pos, &block_max,
                                 &checksum);
    if (s != PTLF_OK)
        return s;
    for (;;) {
        uint32_t h, type, size, body;
        if (len - pos < 3)
            return PTLF_E_ZSTD_FRAME; /* cut short */
        h = (uint32_t)f[pos] | (uint32_t)f[pos + 1] << 8 |
            (uint32_t)f[pos + 2] << 16;
        pos += 3;
        type = h >> 1 & 3u;
        size = h >> 3;
        body = type == 1u ? 1u : size; /* RLE: one byte repeated */
        if (len - pos < body)
            return PTLF_E_ZSTD_FRAME;
        pos += body;
        if (type == 3u || size > block_max)
            bad_block = 1;
        if (h & 1u)
            break;
    }
    if (checksum) {
        if (len - pos < 4)
            return PTLF_E_ZSTD_FRAME;
        pos += 4;
    }
    if (pos != len)
        return PTLF_E_ZSTD_FRAME; /* more bytes after the frame */
    return bad_block ? PTLF_E_ZSTD_DATA : PTLF_OK;
}

ptlf_status ptlf_zstd_hook_decode(ptlf_decoder *d, const ptlf_chunk *c,
                                  uint8_t *dst, size_t dst_size)
{
    size_t len = (size_t)c->stored_length, raw = (size_t)c->raw_length;
    const uint8_t *f;
    ptlf_status s;
    if (d->mem) {
        f = d->mem + (size_t)c->offset;
    } else {
        /* Staged at the end of the caller's buffer, after the plane. */
        uint8_t *stage;
        if (dst_size - raw < len)
            return PTLF_E_BUFFER;
        stage = dst + (dst_size - len);
        s = ptlf_read(d, c->offset, stage, len);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, c->index);
        f = stage;
    }
    s = frame_walk(f, len, c->raw_length);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, c->index); /* R28, R29 */
    if (d->zstd_fn(d->zstd_user, f, len, dst, raw) != 0)
        return ptlf_fail(d, PTLF_E_ZSTD_DATA, c->index); /* R29 */
    return PTLF_OK;
}

#else

/* ISO C wants at least one declaration in a translation unit. */
typedef int ptlf_zstd_hook_compiled_out;

#endif
