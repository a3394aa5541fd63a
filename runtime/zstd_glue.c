/*
 * zstd_glue.c - ZSTD chunks (spec §7) through libzstd's block-by-block
 * ("buffer-less") decoder with a static context in the caller's workspace:
 * no allocation. Blocks decode straight into the caller's plane buffer,
 * which holds the whole content, so no window buffer is needed; the
 * workspace holds the context and, for files read through a callback, one
 * block of input (at most 128 KiB, as the walk has checked).
 *
 * Block by block because §7 step 2 judges each block: libzstd does not
 * check a compressed block's output against Block_Maximum_Size when it
 * writes into a buffer of the whole content. The header and the walk (step 1) are
 * zstd_frame.c's and have passed before this runs. Define PTLF_NO_ZSTD to
 * build without zstd.
 */
#include "ptlf_internal.h"

#ifdef PTLF_NO_ZSTD

size_t ptlf_zstd_workspace_size(void) { return 0; }

ptlf_status ptlf_zstd_decode(ptlf_decoder *d, const ptlf_chunk *c,
                             const ptlf_zstd_frame *f, uint8_t *dst)
{
    (void)d;
    (void)c;
    (void)f;
    (void)dst;
    return PTLF_E_UNSUPPORTED;
}

#else

#define ZSTD_STATIC_LINKING_ONLY
#include <zstd.h>
#include <zstd_errors.h>

/* The context, then one block of input (64-byte aligned). */
static size_t dctx_bytes(void)
{
    return (ZSTD_estimateDCtxSize() + 63u) & ~(size_t)63u;
}

size_t ptlf_zstd_workspace_size(void)
{
    return dctx_bytes() + ZSTD_BLOCKSIZE_MAX;
}

ptlf_status ptlf_zstd_decode(ptlf_decoder *d, const ptlf_chunk *c,
                             const ptlf_zstd_frame *f, uint8_t *dst)
{
    uint8_t *zws = d->ws + ptlf_ws_zstd_offset(&d->lim);
    size_t zsize = d->ws_size - ptlf_ws_zstd_offset(&d->lim);
    uint8_t *stage = zws + dctx_bytes();
    size_t out = 0, raw = (size_t)c->raw_length;
    uint64_t pos = 0;
    uint32_t block_type = 0;
    ZSTD_DCtx *z;

    if (zsize < ptlf_zstd_workspace_size())
        return PTLF_E_WORKSPACE;
    z = ZSTD_initStaticDCtx(zws, dctx_bytes());
    if (!z || ZSTD_isError(ZSTD_decompressBegin(z)))
        return PTLF_E_WORKSPACE;
    for (;;) {
        size_t n = ZSTD_nextSrcSizeToDecompress(z), r;
        ZSTD_nextInputType_e t = ZSTD_nextInputType(z);
        const uint8_t *src;
        if (n == 0)
            break; /* frame complete */
        /* The walk proved the frame ends at stored_length and no block
         * stores more than Block_Maximum_Size (<= 128 KiB). */
        if (n > c->stored_length - pos || n > ZSTD_BLOCKSIZE_MAX)
            return PTLF_E_ZSTD_FRAME;
        if (d->mem) {
            src = d->mem + (size_t)(c->offset + pos);
        } else {
            ptlf_status s = ptlf_read(d, c->offset + pos, stage, n);
            if (s != PTLF_OK)
                return s;
            src = stage;
        }
        if (t == ZSTDnit_blockHeader && n == 3)
            block_type = (uint32_t)src[0] >> 1 & 3u;
        r = ZSTD_decompressContinue(z, dst + out, raw - out, src, n);
        if (ZSTD_isError(r))
            return PTLF_E_ZSTD_DATA; /* R29 */
        if ((t == ZSTDnit_block || t == ZSTDnit_lastBlock) &&
            block_type == 2 && r > f->block_max)
            return PTLF_E_ZSTD_DATA; /* R29 */
        out += r;
        pos += n;
    }
    if (pos != c->stored_length)
        return PTLF_E_ZSTD_FRAME;
    if (out != raw)
        return PTLF_E_ZSTD_DATA; /* R29 */
    return PTLF_OK;
}

#endif
