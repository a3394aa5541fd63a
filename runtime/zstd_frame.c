/*
 * zstd_frame.c - the first step of checking a ZSTD chunk (spec §7, R28):
 * the frame header rules and the walk over the block headers (W1-W5), and
 * the block-header faults of the second step (R29: reserved block type,
 * Block_Size over Block_Maximum_Size, a compressed block of 128 KiB) found
 * on the way.
 *
 * It reads only headers, never block contents, and needs no zstd library:
 * `verify` checks R28 for every chunk before it decodes any (spec §10), a
 * build without zstd still checks it, and the decoder (libzstd or a
 * caller's own) only ever sees frames whose extent and block sizes are
 * known good. libzstd 1.5 does not check raw and RLE blocks against the
 * window's Block_Maximum_Size itself.
 */
#include "ptlf_internal.h"

#define ZSTD_MAGIC 0xFD2FB528u
#define ZSTD_BLOCK_ABS_MAX 131072u   /* RFC 8878 §3.1.1.2.3: 128 KiB */
#define PTLF_WINDOW_MAX (1u << 23)   /* spec §7 */

ptlf_status ptlf_zstd_parse_header(const uint8_t *head, size_t head_len,
                                   uint64_t stored_length, uint64_t raw_length,
                                   ptlf_zstd_frame *f)
{
    static const uint8_t did_bytes[4] = {0, 1, 2, 4};
    uint8_t fhd, fcs_flag, single;
    uint32_t did_size, fcs_size, size, i, n;
    uint64_t window, fcs = 0, did = 0;

    if (head_len < 5 || stored_length < 5)
        return PTLF_E_ZSTD_FRAME; /* no room for magic and descriptor */
    if (ptlf_load32(head) != ZSTD_MAGIC)
        return PTLF_E_ZSTD_FRAME; /* skippable frames fail here too */
    fhd = head[4];
    fcs_flag = (uint8_t)(fhd >> 6);
    single = (uint8_t)(fhd >> 5 & 1u);
    /* bit 4 is unused: not interpreted (RFC 8878 §3.1.1.1.1.4) */
    if (fhd & 0x08u)
        return PTLF_E_ZSTD_FRAME; /* reserved bit */
    did_size = did_bytes[fhd & 3u];
    fcs_size = fcs_flag == 0 ? (uint32_t)single : 1u << fcs_flag;
    size = 5u + (single ? 0u : 1u) + did_size + fcs_size; /* <= 18 */
    if ((uint64_t)size > stored_length || size > head_len)
        return PTLF_E_ZSTD_FRAME; /* header cut short */
    i = 5;
    window = 0;
    if (!single) {
        uint8_t wd = head[i++];
        uint32_t log = 10u + (uint32_t)(wd >> 3);
        /* windowLog 10..41: 64-bit, and anything past 2^23 is refused */
        uint64_t base = (uint64_t)1 << log;
        window = base + (base >> 3) * (uint64_t)(wd & 7u);
    }
    /* Little-endian fields: accumulate from the last byte down. */
    for (n = did_size; n > 0; n--)
        did = did << 8 | head[i + n - 1];
    i += did_size;
    for (n = fcs_size; n > 0; n--)
        fcs = fcs << 8 | head[i + n - 1];
    if (fcs_flag == 1)
        fcs += 256u; /* the 2-byte field is offset by 256 */
    if (single)
        window = fcs;
    if (window > PTLF_WINDOW_MAX || did != 0 ||
        (fcs_flag == 0 && !single) || fcs != raw_length)
        return PTLF_E_ZSTD_FRAME;
    f->header_size = size;
    f->block_max = window < ZSTD_BLOCK_ABS_MAX ? (uint32_t)window
                                               : ZSTD_BLOCK_ABS_MAX;
    f->checksum = (uint8_t)(fhd >> 2 & 1u);
    return PTLF_OK;
}

ptlf_status ptlf_zstd_walk(ptlf_decoder *d, const ptlf_chunk *c,
                           ptlf_zstd_frame *f, ptlf_status *block_fault)
{
    uint8_t head[18];
    uint64_t stored = c->stored_length, p;
    size_t n = stored < sizeof head ? (size_t)stored : sizeof head;
    ptlf_status s = ptlf_read(d, c->offset, head, n);
    if (s != PTLF_OK)
        return s;
    s = ptlf_zstd_parse_header(head, n, stored, c->raw_length, f);
    if (s != PTLF_OK)
        return s;
    *block_fault = PTLF_OK;
    for (p = f->header_size;;) {
        uint8_t b[3];
        uint32_t bh, type, bsize, len;
        if (stored - p < 3)
            return PTLF_E_ZSTD_FRAME; /* W1 */
        s = ptlf_read(d, c->offset + p, b, 3);
        if (s != PTLF_OK)
            return s;
        bh = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16;
        type = bh >> 1 & 3u;
        bsize = bh >> 3;
        len = type == 1 ? 1u : bsize; /* W2: RLE stores one byte */
        if (stored - p - 3 < len)
            return PTLF_E_ZSTD_FRAME; /* W2: the block runs past the chunk */
        /* Step 2's header faults wait until the walk has passed (§7). */
        if (*block_fault == PTLF_OK &&
            (type == 3 || bsize > f->block_max ||
             (type == 2 && bsize >= ZSTD_BLOCK_ABS_MAX)))
            *block_fault = PTLF_E_ZSTD_DATA;
        p += 3u + len; /* W3 */
        if (bh & 1u)
            break;
    }
    if (f->checksum) {
        if (stored - p < 4)
            return PTLF_E_ZSTD_FRAME; /* W4 */
        p += 4;
    }
    return p == stored ? PTLF_OK : PTLF_E_ZSTD_FRAME; /* W5 */
}
