/*
 * container.c - opening a .ptlf file: header, index and global chunks
 * (spec §10 phases A-C), in the order the spec lists the checks so that a
 * file with several faults gives the status the spec names.
 */
#include "ptlf_internal.h"

static const uint8_t ptlf_identifier[12] = {0xAB, 0x50, 0x54, 0x4C,
                                            0x46, 0x20, 0x31, 0xBB,
                                            0x0D, 0x0A, 0x1A, 0x0A};

void ptlf_limits_default(ptlf_limits *lim)
{
    if (!lim)
        return;
    lim->max_cameras = PTLF_MAX_CAMERAS;
    lim->max_width = PTLF_MAX_DIMENSION;
    lim->max_height = PTLF_MAX_DIMENSION;
    lim->max_chunks = PTLF_MAX_CHUNKS;
    lim->io_block = 4096;
#ifdef PTLF_NO_ZSTD
    lim->use_zstd = 0;
#else
    lim->use_zstd = 1;
#endif
}

static int limits_valid(const ptlf_limits *lim)
{
    return lim && lim->max_cameras >= 1 &&
           lim->max_cameras <= PTLF_MAX_CAMERAS && lim->max_width >= 1 &&
           lim->max_width <= PTLF_MAX_DIMENSION && lim->max_height >= 1 &&
           lim->max_height <= PTLF_MAX_DIMENSION && lim->max_chunks >= 3 &&
           lim->max_chunks <= PTLF_MAX_CHUNKS && lim->io_block >= 512 &&
           lim->io_block <= (1u << 20) && lim->use_zstd <= 1;
}

size_t ptlf_workspace_size(const ptlf_limits *lim)
{
    size_t z;
    if (!limits_valid(lim))
        return 0;
    z = lim->use_zstd ? ptlf_zstd_workspace_size() : 0;
    if (lim->use_zstd && z == 0)
        return 0; /* zstd requested but compiled out */
    return ptlf_ws_zstd_offset(lim) + z;
}

ptlf_status ptlf_check_open(const ptlf_decoder *d)
{
    if (!d)
        return PTLF_E_ARGUMENT;
    if (d->sticky != PTLF_OK)
        return d->sticky;
    if (d->state != PTLF_STATE_OPEN)
        return PTLF_E_STATE;
    return PTLF_OK;
}

uint32_t ptlf_error_chunk(const ptlf_decoder *d)
{
    return d ? d->err_chunk : PTLF_GLOBAL;
}

ptlf_status ptlf_read(ptlf_decoder *d, uint64_t offset, void *dst, size_t len)
{
    if (len == 0)
        return PTLF_OK;
    if (d->mem) {
        if (offset > d->mem_size || len > d->mem_size - offset)
            return PTLF_E_TRUNCATED;
        memcpy(dst, d->mem + (size_t)offset, len);
        return PTLF_OK;
    }
    return d->read(d->user, offset, dst, len) == 0 ? PTLF_OK : PTLF_E_IO;
}

ptlf_status ptlf_crc_range(ptlf_decoder *d, uint64_t offset, uint64_t len,
                           uint32_t *crc)
{
    uint32_t c = 0;
    if (d->mem) {
        if (offset > d->mem_size || len > d->mem_size - offset)
            return PTLF_E_TRUNCATED;
        *crc = ptlf_crc32c(0, d->mem + (size_t)offset, (size_t)len);
        return PTLF_OK;
    }
    while (len > 0) {
        size_t n = len < d->lim.io_block ? (size_t)len : d->lim.io_block;
        ptlf_status s = ptlf_read(d, offset, d->ws, n);
        if (s != PTLF_OK)
            return s;
        c = ptlf_crc32c(c, d->ws, n);
        offset += n;
        len -= n;
    }
    *crc = c;
    return PTLF_OK;
}

void ptlf_parse_entry(const uint8_t *e, uint32_t index, ptlf_chunk *c)
{
    c->index = index;
    c->type = ptlf_le32(e);
    c->camera = ptlf_le32(e + 4);
    c->codec = e[8];
    c->filter = e[9];
    c->crc = ptlf_le32(e + 12);
    c->offset = ptlf_le64(e + 16);
    c->stored_length = ptlf_le64(e + 24);
    c->raw_length = ptlf_le64(e + 32);
}

static int is_upper(uint8_t b) { return b >= 'A' && b <= 'Z'; }
static int is_lower(uint8_t b) { return b >= 'a' && b <= 'z'; }

uint64_t ptlf_type_rank(uint32_t type, int global)
{
    static const uint32_t global_types[4] = {PTLF_CHUNK_CAMS, PTLF_CHUNK_LGHT,
                                             PTLF_CHUNK_TOPO, PTLF_CHUNK_META};
    static const uint32_t camera_types[4] = {PTLF_CHUNK_LUMF, PTLF_CHUNK_LUMB,
                                             PTLF_CHUNK_CHRM, PTLF_CHUNK_DPTH};
    const uint32_t *t = global ? global_types : camera_types;
    uint64_t i;
    for (i = 0; i < 4; i++)
        if (t[i] == type)
            return i;
    return 4u + (uint64_t)type;
}

/* Known critical type: returns 1 for a global type, 2 for a camera type,
 * 0 for none. */
static int known_type(uint32_t type)
{
    if (type == PTLF_CHUNK_CAMS || type == PTLF_CHUNK_LGHT ||
        type == PTLF_CHUNK_TOPO || type == PTLF_CHUNK_META)
        return 1;
    if (type == PTLF_CHUNK_LUMF || type == PTLF_CHUNK_LUMB ||
        type == PTLF_CHUNK_CHRM || type == PTLF_CHUNK_DPTH)
        return 2;
    return 0;
}

/* ---- phase A: header ---- */

static ptlf_status check_header(ptlf_decoder *d, uint64_t actual)
{
    uint8_t h[PTLF_HEADER_SIZE];
    ptlf_status s;
    uint32_t header_size, reserved, index_crc, crc;
    uint64_t index_offset;
    int lf, p2;

    if (actual < PTLF_HEADER_SIZE)
        return ptlf_fail(d, PTLF_E_TRUNCATED, PTLF_GLOBAL); /* R1 */
    s = ptlf_read(d, 0, h, sizeof h);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, PTLF_GLOBAL);
    if (ptlf_bytecmp(h, ptlf_identifier, sizeof ptlf_identifier) != 0)
        return ptlf_fail(d, PTLF_E_SIGNATURE, PTLF_GLOBAL); /* R2 */
    d->version_major = ptlf_le16(h + 12);
    d->version_minor = ptlf_le16(h + 14);
    if (d->version_major != PTLF_VERSION_MAJOR)
        return ptlf_fail(d, PTLF_E_VERSION, PTLF_GLOBAL); /* R3 */
    if (ptlf_crc32c(0, h, 60) != ptlf_le32(h + 60))
        return ptlf_fail(d, PTLF_E_HEADER_CRC, PTLF_GLOBAL); /* R4 */
    header_size = ptlf_le32(h + 16);
    d->profile = ptlf_le32(h + 20);
    d->flags = ptlf_le32(h + 24);
    d->camera_count = ptlf_le32(h + 28);
    d->chunk_count = ptlf_le32(h + 32);
    reserved = ptlf_le32(h + 36);
    index_offset = ptlf_le64(h + 40);
    d->file_size = ptlf_le64(h + 48);
    index_crc = ptlf_le32(h + 56);
    if (reserved != 0 || (d->flags & ~3u) != 0)
        return ptlf_fail(d, PTLF_E_RESERVED, PTLF_GLOBAL); /* R5 */
    lf = d->profile == PTLF_PROFILE_LIGHT_FIELD;
    p2 = d->profile == PTLF_PROFILE_PTM_2D;
    if (header_size != PTLF_HEADER_SIZE || index_offset != PTLF_HEADER_SIZE ||
        !(lf || p2) || d->camera_count < 1 ||
        d->camera_count > PTLF_MAX_CAMERAS || d->chunk_count < 3 ||
        d->chunk_count > PTLF_MAX_CHUNKS ||
        (lf && (d->camera_count < 3 || !(d->flags & PTLF_FLAG_HAS_DEPTH))) ||
        (p2 && (d->camera_count != 1 || d->flags != 0)))
        return ptlf_fail(d, PTLF_E_HEADER, PTLF_GLOBAL); /* R6 */
    if (d->camera_count > d->lim.max_cameras ||
        d->chunk_count > d->lim.max_chunks)
        return ptlf_fail(d, PTLF_E_LIMIT, PTLF_GLOBAL);
    if (actual < d->file_size)
        return ptlf_fail(d, PTLF_E_TRUNCATED, PTLF_GLOBAL); /* R7 */
    if (actual > d->file_size)
        return ptlf_fail(d, PTLF_E_FILE_SIZE, PTLF_GLOBAL); /* R8 */
    if (PTLF_HEADER_SIZE + (uint64_t)PTLF_INDEX_ENTRY_SIZE * d->chunk_count >
        d->file_size)
        return ptlf_fail(d, PTLF_E_LAYOUT, PTLF_GLOBAL); /* R9 */
    s = ptlf_crc_range(d, PTLF_HEADER_SIZE,
                       (uint64_t)PTLF_INDEX_ENTRY_SIZE * d->chunk_count, &crc);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, PTLF_GLOBAL);
    if (crc != index_crc)
        return ptlf_fail(d, PTLF_E_INDEX_CRC, PTLF_GLOBAL); /* R10 */
    return PTLF_OK;
}

/* ---- phase B: index entries; phase C: completeness ---- */

/* Bits of the known types seen in the current group. */
#define SEEN_0 1u /* CAMS or LUMF */
#define SEEN_1 2u /* LGHT or LUMB */
#define SEEN_2 4u /* TOPO or CHRM */
#define SEEN_3 8u /* META or DPTH */

static int group_complete(const ptlf_decoder *d, uint64_t group,
                          unsigned seen)
{
    unsigned need;
    if (group == 0) {
        need = SEEN_0 | SEEN_1;
        if (d->profile == PTLF_PROFILE_LIGHT_FIELD)
            need |= SEEN_2;
    } else {
        need = SEEN_0 | SEEN_2;
        if (d->flags & PTLF_FLAG_HAS_BACK)
            need |= SEEN_1;
        if (d->flags & PTLF_FLAG_HAS_DEPTH)
            need |= SEEN_3;
    }
    return (seen & need) == need;
}

static ptlf_status check_index(ptlf_decoder *d)
{
    uint8_t e[PTLF_INDEX_ENTRY_SIZE];
    ptlf_chunk c;
    uint64_t expect_offset, prev_key = 0, group = 0, end = 0;
    unsigned seen = 0;
    int missing = 0, first = 1;
    uint32_t i;
    ptlf_status s;

    expect_offset = ptlf_align64(
        PTLF_HEADER_SIZE + (uint64_t)PTLF_INDEX_ENTRY_SIZE * d->chunk_count);
    d->cams_offset = d->lght_offset = d->topo_offset = d->meta_offset = 0;
    d->meta_length = 0;
    for (i = 0; i < d->chunk_count; i++) {
        uint64_t g, key, rank;
        int known, global;
        s = ptlf_read(d, PTLF_HEADER_SIZE + (uint64_t)i * PTLF_INDEX_ENTRY_SIZE,
                      e, sizeof e);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        ptlf_parse_entry(e, i, &c);
        if (ptlf_le16(e + 10) != 0)
            return ptlf_fail(d, PTLF_E_RESERVED, i); /* R11 */
        /* R12: type and group */
        known = known_type(c.type);
        global = c.camera == PTLF_GLOBAL;
        {
            uint8_t b0 = (uint8_t)(c.type & 0xffu);
            if (!is_upper(b0) && !is_lower(b0))
                return ptlf_fail(d, PTLF_E_CHUNK_UNKNOWN, i);
            if (is_upper(b0) && !known)
                return ptlf_fail(d, PTLF_E_CHUNK_UNKNOWN, i);
        }
        if (!global && c.camera >= d->camera_count)
            return ptlf_fail(d, PTLF_E_CHUNK_UNKNOWN, i);
        if ((known == 1 && !global) || (known == 2 && global))
            return ptlf_fail(d, PTLF_E_CHUNK_UNKNOWN, i);
        if ((c.type == PTLF_CHUNK_TOPO &&
             d->profile != PTLF_PROFILE_LIGHT_FIELD) ||
            (c.type == PTLF_CHUNK_LUMB && !(d->flags & PTLF_FLAG_HAS_BACK)) ||
            (c.type == PTLF_CHUNK_DPTH && !(d->flags & PTLF_FLAG_HAS_DEPTH)))
            return ptlf_fail(d, PTLF_E_CHUNK_UNKNOWN, i);
        /* R13: strictly increasing (group, rank) */
        g = global ? 0 : (uint64_t)c.camera + 1u;
        rank = ptlf_type_rank(c.type, global);
        key = (g << 34) | rank;
        if (!first && key <= prev_key)
            return ptlf_fail(d, PTLF_E_CHUNK_ORDER, i);
        if (first || g != group) {
            /* Leaving a group (or skipping one) may leave chunks missing;
             * that is reported after the whole index (phase C). */
            if (!first && !group_complete(d, group, seen))
                missing = 1;
            if ((first && g != 0) || (!first && g != group + 1))
                missing = 1;
            group = g;
            seen = 0;
        }
        first = 0;
        prev_key = key;
        if (rank < 4)
            seen |= 1u << rank;
        /* R14: codec and filter */
        if (c.codec > PTLF_CODEC_ZSTD || c.filter > PTLF_FILTER_ROW_DELTA)
            return ptlf_fail(d, PTLF_E_CODEC, i);
        if (global && (c.filter != PTLF_FILTER_NONE ||
                       c.codec != PTLF_CODEC_RAW)) /* X2 */
            return ptlf_fail(d, PTLF_E_CODEC, i);
        /* R15: lengths */
        if (c.stored_length == 0 ||
            (c.codec == PTLF_CODEC_RAW && c.stored_length != c.raw_length) ||
            (c.codec == PTLF_CODEC_ZSTD &&
             (c.raw_length > ((uint64_t)1 << 40) ||
              c.stored_length > c.raw_length + c.raw_length / 256u + 1024u)))
            return ptlf_fail(d, PTLF_E_CHUNK_LENGTH, i);
        /* R16: offset as §3 prescribes, inside the file */
        if (c.offset != expect_offset || c.stored_length > d->file_size ||
            c.offset > d->file_size - c.stored_length)
            return ptlf_fail(d, PTLF_E_LAYOUT, i);
        end = c.offset + c.stored_length;
        expect_offset = ptlf_align64(end);
        if (global) {
            if (c.type == PTLF_CHUNK_CAMS)
                d->cams_offset = c.offset;
            else if (c.type == PTLF_CHUNK_LGHT)
                d->lght_offset = c.offset;
            else if (c.type == PTLF_CHUNK_TOPO)
                d->topo_offset = c.offset;
            else if (c.type == PTLF_CHUNK_META) {
                d->meta_offset = c.offset;
                d->meta_length = c.raw_length;
            }
        }
    }
    /* Phase C */
    if (!group_complete(d, group, seen) || group != d->camera_count ||
        missing)
        return ptlf_fail(d, PTLF_E_CHUNK_MISSING, PTLF_GLOBAL); /* R17 */
    if (end != d->file_size)
        return ptlf_fail(d, PTLF_E_LAYOUT, d->chunk_count - 1); /* R18 */
    return PTLF_OK;
}

/* R19 for every global chunk (they are the first entries). */
static ptlf_status check_global_crcs(ptlf_decoder *d)
{
    uint32_t i;
    for (i = 0; i < d->chunk_count; i++) {
        ptlf_chunk c;
        uint32_t crc;
        ptlf_status s = ptlf_get_chunk(d, i, &c);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        if (c.camera != PTLF_GLOBAL)
            break;
        s = ptlf_crc_range(d, c.offset, c.stored_length, &crc);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        if (crc != c.crc)
            return ptlf_fail(d, PTLF_E_CHUNK_CRC, i);
    }
    return PTLF_OK;
}

static ptlf_status check_open_args(ptlf_decoder *d, const ptlf_limits *lim,
                                   void *ws, size_t ws_size)
{
    size_t need;
    if (!d)
        return PTLF_E_ARGUMENT;
    memset(d, 0, sizeof *d);
    d->err_chunk = PTLF_GLOBAL;
    if (!limits_valid(lim))
        return PTLF_E_ARGUMENT;
    need = ptlf_workspace_size(lim);
    if (need == 0)
        return PTLF_E_UNSUPPORTED;
    if (!ws || ws_size < need || ((uintptr_t)ws & 7u) != 0)
        return PTLF_E_WORKSPACE;
    d->lim = *lim;
    d->ws = (uint8_t *)ws;
    d->ws_size = ws_size;
    return PTLF_OK;
}

ptlf_status ptlf_check_globals(ptlf_decoder *d); /* globals.c */

static ptlf_status open_common(ptlf_decoder *d, uint64_t actual)
{
    ptlf_status s = check_header(d, actual);
    if (s == PTLF_OK)
        s = check_index(d);
    if (s == PTLF_OK)
        s = check_global_crcs(d);
    if (s == PTLF_OK)
        s = ptlf_check_globals(d);
    if (s == PTLF_OK)
        d->state = PTLF_STATE_OPEN;
    return s;
}

ptlf_status ptlf_open_memory(ptlf_decoder *d, const uint8_t *data, size_t size,
                             const ptlf_limits *lim, void *ws, size_t ws_size)
{
    ptlf_status s = check_open_args(d, lim, ws, ws_size);
    if (s != PTLF_OK)
        return s;
    if (!data && size != 0)
        return PTLF_E_ARGUMENT;
    d->mem = data;
    d->mem_size = size;
    return open_common(d, (uint64_t)size);
}

ptlf_status ptlf_open_reader(ptlf_decoder *d, ptlf_read_fn read, void *user,
                             uint64_t size, const ptlf_limits *lim, void *ws,
                             size_t ws_size)
{
    ptlf_status s = check_open_args(d, lim, ws, ws_size);
    if (s != PTLF_OK)
        return s;
    if (!read)
        return PTLF_E_ARGUMENT;
    d->read = read;
    d->user = user;
    return open_common(d, size);
}

ptlf_status ptlf_get_chunk(ptlf_decoder *d, uint32_t index, ptlf_chunk *c)
{
    uint8_t e[PTLF_INDEX_ENTRY_SIZE];
    ptlf_status s;
    if (!d || !c)
        return PTLF_E_ARGUMENT;
    if (d->sticky != PTLF_OK)
        return d->sticky;
    /* Also used during open, before the state is set. */
    if (index >= d->chunk_count)
        return PTLF_E_ARGUMENT;
    s = ptlf_read(d, PTLF_HEADER_SIZE + (uint64_t)index * PTLF_INDEX_ENTRY_SIZE,
                  e, sizeof e);
    if (s != PTLF_OK)
        return s;
    ptlf_parse_entry(e, index, c);
    return PTLF_OK;
}

ptlf_status ptlf_find_chunk(ptlf_decoder *d, uint32_t camera, uint32_t type,
                            ptlf_chunk *c)
{
    uint32_t lo = 0, hi;
    int global = camera == PTLF_GLOBAL;
    uint64_t want;
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!c || (!global && camera >= d->camera_count))
        return PTLF_E_ARGUMENT;
    want = ((global ? 0 : (uint64_t)camera + 1u) << 34) |
           ptlf_type_rank(type, global);
    hi = d->chunk_count;
    /* The index is sorted by (group, rank): binary search. */
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        uint64_t key;
        s = ptlf_get_chunk(d, mid, c);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, mid);
        key = ((c->camera == PTLF_GLOBAL ? 0 : (uint64_t)c->camera + 1u)
               << 34) |
              ptlf_type_rank(c->type, c->camera == PTLF_GLOBAL);
        if (key == want)
            return PTLF_OK;
        if (key < want)
            lo = mid + 1u;
        else
            hi = mid;
    }
    return PTLF_E_ARGUMENT;
}
