/*
 * zstd_hook.c - ZSTD chunks (spec §7) through a decompressor the caller
 * supplies (ptlf_set_zstd_hook): a hardware decoder, the device's own
 * zstd, or JavaScript in a browser. The runtime has checked the frame's
 * header, its block walk and its block headers (zstd_frame.c) before the
 * hook runs, so a file gets the same status whatever the hook is; the hook
 * turns the blocks into bytes and refuses what it cannot decode. Compiled
 * in with PTLF_ZSTD_HOOK (ptlf_internal.h).
 */
#include "ptlf_internal.h"

#if PTLF_ZSTD_HOOK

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
            return s;
        f = stage;
    }
    if (d->zstd_fn(d->zstd_user, f, len, dst, raw) != 0)
        return PTLF_E_ZSTD_DATA; /* R29 */
    return PTLF_OK;
}

#else

/* ISO C wants at least one declaration in a translation unit. */
typedef int ptlf_zstd_hook_compiled_out;

#endif
