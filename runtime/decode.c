/*
 * decode.c - per-camera chunks: CRC check, decompression, unfiltering
 * (spec §7, rules R27-R29), zero-copy access and whole-camera decoding.
 */
#include "ptlf_internal.h"

/* Undo ROW_DELTA in place: a running sum along each row (spec §7), of
 * bytes (sample 1) or little-endian 16-bit values (sample 2), modulo 2^8
 * or 2^16. n is a multiple of the row length (R26). */
static void unfilter_rows(uint8_t *p, size_t n, uint32_t width,
                          unsigned sample)
{
    size_t row = (size_t)width * sample, i;
    for (; n >= row; n -= row, p += row) {
        unsigned acc = 0;
        for (i = 0; i < row; i += sample) {
            acc += p[i] + (sample == 2 ? (unsigned)p[i + 1] << 8 : 0u);
            p[i] = (uint8_t)(acc & 0xffu);
            if (sample == 2)
                p[i + 1] = (uint8_t)(acc >> 8 & 0xffu);
        }
    }
}

static ptlf_status camera_width(ptlf_decoder *d, uint32_t camera,
                                uint32_t *width)
{
    uint8_t w[4];
    ptlf_status s = ptlf_read(
        d, d->cams_offset + (uint64_t)camera * PTLF_CAMERA_RECORD_SIZE, w, 4);
    *width = ptlf_load32(w);
    return s;
}

#if PTLF_ZSTD_HOOK
#define ZSTD_HOOKED(d) ((d)->zstd_fn != 0)
#else
#define ZSTD_HOOKED(d) 0
#endif

ptlf_status ptlf_set_zstd_hook(ptlf_decoder *d, ptlf_zstd_fn fn, void *user)
{
#if PTLF_ZSTD_HOOK
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    d->zstd_fn = fn;
    d->zstd_user = user;
    return PTLF_OK;
#else
    (void)d;
    (void)fn;
    (void)user;
    return PTLF_E_UNSUPPORTED;
#endif
}

typedef char ptlf_chunk_has_no_padding[sizeof(ptlf_chunk) == 6 * 4 + 3 * 8 ? 1 : -1];

static ptlf_status check_chunk_arg(ptlf_decoder *d, const ptlf_chunk *c)
{
    ptlf_chunk real;
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!c)
        return PTLF_E_ARGUMENT;
    /* The caller's copy of the entry is not trusted: re-read it, so that
     * every range used below is one the open checks validated. */
    s = ptlf_get_chunk(d, c->index, &real);
    if (s != PTLF_OK)
        return s;
    /* Field by field: ptlf_chunk has no padding (six 32-bit fields, then
     * three 64-bit ones), and get_chunk set real.index = c->index. */
    if (ptlf_bytecmp((const uint8_t *)&real, (const uint8_t *)c,
                     sizeof real) != 0)
        return PTLF_E_ARGUMENT;
    return PTLF_OK;
}

ptlf_status ptlf_decode_chunk(ptlf_decoder *d, const ptlf_chunk *c, void *dst,
                              size_t dst_size, uint32_t flags)
{
    ptlf_status s = check_chunk_arg(d, c);
    uint8_t *out = (uint8_t *)dst;
    if (s != PTLF_OK)
        return s;
    if (!dst || (uint64_t)dst_size < c->raw_length)
        return PTLF_E_BUFFER;
    if (c->codec == PTLF_CODEC_ZSTD && !d->lim.use_zstd && !ZSTD_HOOKED(d))
        return PTLF_E_UNSUPPORTED;
    if (!(flags & PTLF_DECODE_NO_CRC)) {
        uint32_t crc;
        s = ptlf_crc_range(d, c->offset, c->stored_length, &crc);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, c->index);
        if (crc != c->crc)
            return ptlf_fail(d, PTLF_E_CHUNK_CRC, c->index); /* R27 */
    }
    if (c->codec == PTLF_CODEC_RAW) {
        s = ptlf_read(d, c->offset, out, (size_t)c->raw_length);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, c->index);
    } else {
#if defined(PTLF_NO_ZSTD) && !PTLF_ZSTD_HOOK
        return PTLF_E_UNSUPPORTED; /* not reached: use_zstd is 0 */
#else
        /* §7: the header and the walk (R28), the block headers (R29),
         * then the blocks themselves, by libzstd or the caller's hook. */
        ptlf_zstd_frame f;
        ptlf_status fault;
        s = ptlf_zstd_walk(d, c, &f, &fault);
        if (s == PTLF_OK)
            s = fault;
#if PTLF_ZSTD_HOOK
        if (s == PTLF_OK && d->zstd_fn)
            s = ptlf_zstd_hook_decode(d, c, out, dst_size);
        else
#endif
        if (s == PTLF_OK)
            s = ptlf_zstd_decode(d, c, &f, out);
        if (s == PTLF_E_WORKSPACE || s == PTLF_E_BUFFER)
            return s; /* the caller's, not the file's: not sticky */
        if (s != PTLF_OK)
            return ptlf_fail(d, s, c->index);
#endif
    }
    if (c->filter == PTLF_FILTER_ROW_DELTA) {
        uint32_t width;
        s = camera_width(d, c->camera, &width);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, c->index);
        unfilter_rows(out, (size_t)c->raw_length, width,
                      c->type == PTLF_CHUNK_DPTH ? 2u : 1u);
    }
    return PTLF_OK;
}

ptlf_status ptlf_chunk_in_place(ptlf_decoder *d, const ptlf_chunk *c,
                                const uint8_t **data, uint32_t flags)
{
    ptlf_status s = check_chunk_arg(d, c);
    if (s != PTLF_OK)
        return s;
    if (!data)
        return PTLF_E_ARGUMENT;
    if (!d->mem || c->codec != PTLF_CODEC_RAW ||
        c->filter != PTLF_FILTER_NONE)
        return PTLF_E_UNSUPPORTED;
    if (!(flags & PTLF_DECODE_NO_CRC) &&
        ptlf_crc32c(0, d->mem + (size_t)c->offset, (size_t)c->stored_length) !=
            c->crc)
        return ptlf_fail(d, PTLF_E_CHUNK_CRC, c->index); /* R27 */
    *data = d->mem + (size_t)c->offset;
    return PTLF_OK;
}

/* The camera's plane types, in index order, and whether each is needed:
 * LUMF (not in profile 3), LUMB (HAS_BACK), CHRM, DPTH (HAS_DEPTH), and
 * profile 3's LUMQ, HNRM and VISB (as MODL names them). */
static const uint32_t plane_types[PTLF_CAMERA_TYPES] = {
    PTLF_CHUNK_LUMF, PTLF_CHUNK_LUMB, PTLF_CHUNK_CHRM, PTLF_CHUNK_DPTH,
#if PTLF_MODL_TYPES
    PTLF_CHUNK_LUMQ, PTLF_CHUNK_HNRM, PTLF_CHUNK_VISB,
#endif
};

static int plane_present(const ptlf_decoder *d, int i)
{
#if PTLF_IMAGE_MODEL
    /* profile 4: LUMQ, and CHRM for layout LUM (flags are 0) */
    if (d->profile == PTLF_PROFILE_IMAGE_MODEL)
        return i == 4 || (i == 2 && d->layout == PTLF_LAYOUT_LUM);
#endif
#if PTLF_MODL_TYPES
    int p3 = d->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL;
    if (i == 0 || i == 4)
        return p3 == (i == 4);
    if (i > 4)
        return d->model[i - 3] != 0; /* MODL's horizon, visibility */
#endif
    if (i == 1)
        return (d->flags & PTLF_FLAG_HAS_BACK) != 0;
    if (i == 3)
        return (d->flags & PTLF_FLAG_HAS_DEPTH) != 0;
    return 1;
}

ptlf_status ptlf_camera_buffer_size(ptlf_decoder *d, uint32_t camera,
                                    size_t *size)
{
    uint64_t total = 0;
    int i;
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!size || camera >= d->camera_count)
        return PTLF_E_ARGUMENT;
    for (i = 0; i < (int)PTLF_CAMERA_TYPES; i++) {
        ptlf_chunk c;
        if (!plane_present(d, i))
            continue;
        s = ptlf_find_chunk(d, camera, plane_types[i], &c);
        if (s != PTLF_OK)
            return s;
        /* Keep every plane 64-byte aligned inside the buffer. */
        total += ptlf_align64(c.raw_length);
        /* A hooked reader-opened file stages the frame in the buffer. */
        if (ZSTD_HOOKED(d) && !d->mem && c.codec == PTLF_CODEC_ZSTD)
            total += ptlf_align64(c.stored_length);
    }
    if (total > (uint64_t)(size_t)-1)
        return PTLF_E_LIMIT;
    *size = (size_t)total;
    return PTLF_OK;
}

ptlf_status ptlf_decode_camera(ptlf_decoder *d, uint32_t camera,
                               ptlf_planes *planes, uint8_t *buf,
                               size_t buf_size, uint32_t flags)
{
    const uint8_t *ptr[PTLF_CAMERA_TYPES] = {0};
    ptlf_camera cam;
    size_t used = 0;
    int i;
    ptlf_status s = ptlf_get_camera(d, camera, &cam);
    if (s != PTLF_OK)
        return s;
    if (!planes)
        return PTLF_E_ARGUMENT;
    for (i = 0; i < (int)PTLF_CAMERA_TYPES; i++) {
        ptlf_chunk c;
        if (!plane_present(d, i))
            continue;
        s = ptlf_find_chunk(d, camera, plane_types[i], &c);
        if (s != PTLF_OK)
            return s;
        s = ptlf_chunk_in_place(d, &c, &ptr[i], flags);
        if (s == PTLF_E_UNSUPPORTED) {
            size_t need = (size_t)ptlf_align64(c.raw_length);
            if (!buf || used > buf_size || buf_size - used < c.raw_length)
                return PTLF_E_BUFFER;
            s = ptlf_decode_chunk(d, &c, buf + used, buf_size - used, flags);
            ptr[i] = buf + used;
            used = need > buf_size - used ? buf_size : used + need;
        }
        if (s != PTLF_OK)
            return s;
    }
    planes->width = cam.width;
    planes->height = cam.height;
    planes->lum_front = ptr[0];
    planes->lum_back = ptr[1];
    planes->chroma = ptr[2];
    planes->depth_le = ptr[3];
#if PTLF_MODL_TYPES
    planes->lum_model = ptr[4];
    planes->horizon = ptr[5];
    planes->visibility = ptr[6];
#else
    /* no profile 3 without the model: nothing to point at */
    planes->lum_model = planes->horizon = planes->visibility = 0;
#endif
    return PTLF_OK;
}

ptlf_status ptlf_verify(ptlf_decoder *d)
{
    uint32_t i;
    uint64_t pos;
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    for (i = 0; i < d->chunk_count; i++) { /* R27, R28 */
        ptlf_chunk c;
        uint32_t crc;
        s = ptlf_get_chunk(d, i, &c);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        s = ptlf_crc_range(d, c.offset, c.stored_length, &crc);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        if (crc != c.crc)
            return ptlf_fail(d, PTLF_E_CHUNK_CRC, i);
        if (c.codec == PTLF_CODEC_ZSTD) {
            /* Step 1 of §7 only: block faults are R29, the third pass. */
            ptlf_zstd_frame f;
            ptlf_status fault;
            s = ptlf_zstd_walk(d, &c, &f, &fault);
            if (s != PTLF_OK)
                return ptlf_fail(d, s, i);
        }
    }
    /* R30: the padding after the index and after every chunk but the last. */
    pos = PTLF_HEADER_SIZE + (uint64_t)PTLF_INDEX_ENTRY_SIZE * d->chunk_count;
    for (i = 0; i < d->chunk_count; i++) {
        ptlf_chunk c;
        uint8_t pad[64];
        size_t n, j;
        s = ptlf_get_chunk(d, i, &c);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        n = (size_t)(c.offset - pos); /* < 64 by the layout rule */
        s = ptlf_read(d, pos, pad, n);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        for (j = 0; j < n; j++)
            if (pad[j] != 0)
                return ptlf_fail(d, PTLF_E_PADDING, i);
        pos = c.offset + c.stored_length;
    }
    return PTLF_OK;
}
