/*
 * zstd_glue.c - ZSTD chunks (spec §7) through a static zstd context in the
 * caller's workspace: no allocation. Decompression writes straight into
 * the caller's plane buffer (ZSTD_d_stableOutBuffer), so no window buffer
 * is needed, only zstd's block input buffer. Define PTLF_NO_ZSTD to build
 * without zstd.
 */
#include "ptlf_internal.h"

#ifdef PTLF_NO_ZSTD

size_t ptlf_zstd_workspace_size(void) { return 0; }

ptlf_status ptlf_zstd_check_header(const uint8_t *head, size_t head_len,
                                   uint64_t raw_length)
{
    (void)head;
    (void)head_len;
    (void)raw_length;
    return PTLF_E_UNSUPPORTED;
}

ptlf_status ptlf_zstd_decode(ptlf_decoder *d, const ptlf_chunk *c,
                             uint8_t *dst)
{
    (void)d;
    (void)c;
    (void)dst;
    return PTLF_E_UNSUPPORTED;
}

#else

#define ZSTD_STATIC_LINKING_ONLY
#include <zstd.h>
#include <zstd_errors.h>

#define PTLF_ZSTD_WINDOW_LOG 23

size_t ptlf_zstd_workspace_size(void)
{
    /* The context plus zstd's input block buffer; the output buffer is the
     * caller's (stable), so the window costs nothing here. */
    return ZSTD_estimateDCtxSize() + ZSTD_BLOCKSIZE_MAX + 1024u;
}

ptlf_status ptlf_zstd_check_header(const uint8_t *head, size_t head_len,
                                   uint64_t raw_length)
{
    ZSTD_frameHeader fh;
    size_t r = ZSTD_getFrameHeader(&fh, head, head_len);
    if (ZSTD_isError(r) || r != 0)
        return PTLF_E_ZSTD_FRAME; /* not a frame, or header cut short */
    if (fh.frameType != ZSTD_frame || fh.dictID != 0 ||
        fh.frameContentSize == ZSTD_CONTENTSIZE_UNKNOWN ||
        fh.frameContentSize != raw_length ||
        fh.windowSize > ((unsigned long long)1 << PTLF_ZSTD_WINDOW_LOG))
        return PTLF_E_ZSTD_FRAME;
    return PTLF_OK;
}

ptlf_status ptlf_zstd_decode(ptlf_decoder *d, const ptlf_chunk *c,
                             uint8_t *dst)
{
    uint8_t head[ZSTD_FRAMEHEADERSIZE_MAX];
    uint8_t *zws = d->ws + ptlf_ws_zstd_offset(&d->lim);
    size_t zsize = d->ws_size - ptlf_ws_zstd_offset(&d->lim);
    ZSTD_DCtx *z;
    ZSTD_outBuffer out;
    ZSTD_inBuffer in;
    uint64_t pos = 0;
    size_t n = c->stored_length < sizeof head ? (size_t)c->stored_length
                                              : sizeof head;
    ptlf_status s = ptlf_read(d, c->offset, head, n);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, c->index);
    s = ptlf_zstd_check_header(head, n, c->raw_length);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, c->index); /* R28 */
    z = ZSTD_initStaticDStream(zws, zsize);
    if (!z)
        return PTLF_E_WORKSPACE;
    if (ZSTD_isError(ZSTD_DCtx_setParameter(z, ZSTD_d_windowLogMax,
                                            PTLF_ZSTD_WINDOW_LOG)) ||
        ZSTD_isError(ZSTD_DCtx_setParameter(z, ZSTD_d_stableOutBuffer, 1)))
        return PTLF_E_WORKSPACE;
    out.dst = dst;
    out.size = (size_t)c->raw_length;
    out.pos = 0;
    for (;;) {
        size_t r;
        if (d->mem) {
            /* The whole frame at once: zstd decodes blocks in place. */
            in.src = d->mem + (size_t)c->offset;
            in.size = (size_t)c->stored_length;
            in.pos = (size_t)pos;
        } else {
            uint64_t left = c->stored_length - pos;
            size_t m = left < d->lim.io_block ? (size_t)left : d->lim.io_block;
            if (m == 0) /* the frame goes on past stored_length */
                return ptlf_fail(d, PTLF_E_ZSTD_FRAME, c->index); /* R28 */
            s = ptlf_read(d, c->offset + pos, d->ws, m);
            if (s != PTLF_OK)
                return ptlf_fail(d, s, c->index);
            in.src = d->ws;
            in.size = m;
            in.pos = 0;
        }
        {
            size_t before = in.pos;
            r = ZSTD_decompressStream(z, &out, &in);
            if (d->mem)
                pos = in.pos;
            else
                pos += in.pos - before;
            if (ZSTD_isError(r)) {
                if (ZSTD_getErrorCode(r) == ZSTD_error_memory_allocation)
                    return PTLF_E_WORKSPACE;
                return ptlf_fail(d, PTLF_E_ZSTD_DATA, c->index); /* R29 */
            }
        }
        if (r == 0) {
            /* Frame complete: it must fill the chunk and the plane. */
            if (pos != c->stored_length ||
                (!d->mem && in.pos != in.size))
                return ptlf_fail(d, PTLF_E_ZSTD_FRAME, c->index); /* R28 */
            if (out.pos != out.size)
                return ptlf_fail(d, PTLF_E_ZSTD_DATA, c->index);
            return PTLF_OK;
        }
        if (d->mem && pos == c->stored_length) /* frame cut short */
            return ptlf_fail(d, PTLF_E_ZSTD_FRAME, c->index); /* R28 */
    }
}

#endif
