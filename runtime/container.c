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
    c->type = ptlf_load32(e);
    c->camera = ptlf_load32(e + 4);
    c->codec = e[8];
    c->filter = e[9];
    c->crc = ptlf_load32(e + 12);
    c->offset = ptlf_load64(e + 16);
    c->stored_length = ptlf_load64(e + 24);
    c->raw_length = ptlf_load64(e + 32);
}

unsigned ptlf_known_rank(uint32_t type, int global)
{
    static const uint32_t known[PTLF_GROUP_TYPES + PTLF_CAMERA_TYPES] = {
        PTLF_CHUNK_CAMS, PTLF_CHUNK_LGHT, PTLF_CHUNK_TOPO, PTLF_CHUNK_META,
#if PTLF_MODL_TYPES
        PTLF_CHUNK_MODL, PTLF_CHUNK_QUAN, PTLF_CHUNK_VDIR,
#endif
#if PTLF_IMAGE_MODEL
        PTLF_CHUNK_QLIN, PTLF_CHUNK_BTAB,
#endif
        PTLF_CHUNK_LUMF, PTLF_CHUNK_LUMB, PTLF_CHUNK_CHRM, PTLF_CHUNK_DPTH,
#if PTLF_MODL_TYPES
        PTLF_CHUNK_LUMQ, PTLF_CHUNK_HNRM, PTLF_CHUNK_VISB,
#endif
    };
    unsigned i, n = global ? PTLF_GROUP_TYPES : PTLF_CAMERA_TYPES;
    for (i = 0; i < n; i++)
        if (known[i + (global ? 0u : PTLF_GROUP_TYPES)] == type)
            return i;
    return PTLF_GROUP_TYPES;
}

uint64_t ptlf_type_rank(uint32_t type, int global)
{
    unsigned r = ptlf_known_rank(type, global);
    return r < PTLF_GROUP_TYPES ? r : PTLF_GROUP_TYPES + (uint64_t)type;
}

/* ---- phase A: header ---- */

static ptlf_status check_header(ptlf_decoder *d, uint64_t actual)
{
    uint8_t h[PTLF_HEADER_SIZE];
    ptlf_status s;
    uint32_t crc, cc, n, f;
    int lf, p2, p3, p4;

    if (actual < PTLF_HEADER_SIZE)
        return PTLF_E_TRUNCATED; /* R1 */
    s = ptlf_read(d, 0, h, sizeof h);
    if (s != PTLF_OK)
        return s;
    if (ptlf_bytecmp(h, ptlf_identifier, sizeof ptlf_identifier) != 0)
        return PTLF_E_SIGNATURE; /* R2 */
    d->version_major = ptlf_le16(h + 12);
    d->version_minor = ptlf_le16(h + 14);
    if (d->version_major != PTLF_VERSION_MAJOR)
        return PTLF_E_VERSION; /* R3 */
    if (ptlf_crc32c(0, h, 60) != ptlf_load32(h + 60))
        return PTLF_E_HEADER_CRC; /* R4 */
    d->profile = ptlf_load32(h + 20);
    d->flags = f = ptlf_load32(h + 24);
    d->camera_count = cc = ptlf_load32(h + 28);
    d->chunk_count = n = ptlf_load32(h + 32);
    d->file_size = ptlf_load64(h + 48);
    if (ptlf_load32(h + 36) != 0 || (f & ~3u) != 0)
        return PTLF_E_RESERVED; /* R5 */
    /* profile 3 is a light field without HAS_BACK (spec 1.1 §4) */
    p3 = d->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL;
    lf = d->profile == PTLF_PROFILE_LIGHT_FIELD || p3;
    /* profile 4 is one planar image like profile 2 (spec 1.2 §16); it
     * passes phase A in every build (R10a comes after it) */
    p4 = d->profile == PTLF_PROFILE_IMAGE_MODEL;
    p2 = d->profile == PTLF_PROFILE_PTM_2D || p4;
    /* header_size and index_offset (h + 16, h + 40) are both 64 */
    if (ptlf_load32(h + 16) != PTLF_HEADER_SIZE ||
        ptlf_load64(h + 40) != PTLF_HEADER_SIZE || !(lf || p2) || cc < 1 ||
        cc > PTLF_MAX_CAMERAS || n < 3 || n > PTLF_MAX_CHUNKS ||
        (lf && (cc < 3 || !(f & PTLF_FLAG_HAS_DEPTH))) ||
        (p3 && (f & PTLF_FLAG_HAS_BACK)) ||
        (p2 && (cc != 1 || f != 0)))
        return PTLF_E_HEADER; /* R6 */
    if (cc > d->lim.max_cameras || n > d->lim.max_chunks)
        return PTLF_E_LIMIT;
    if (actual < d->file_size)
        return PTLF_E_TRUNCATED; /* R7 */
    if (actual > d->file_size)
        return PTLF_E_FILE_SIZE; /* R8 */
    /* n <= 131072: the index ends below 2^23 */
    if (PTLF_HEADER_SIZE + PTLF_INDEX_ENTRY_SIZE * n > d->file_size)
        return PTLF_E_LAYOUT; /* R9 */
    s = ptlf_crc_range(d, PTLF_HEADER_SIZE, PTLF_INDEX_ENTRY_SIZE * n, &crc);
    if (s != PTLF_OK)
        return s;
    if (crc != ptlf_load32(h + 56))
        return PTLF_E_INDEX_CRC; /* R10 */
#if !PTLF_MODEL
    if (p3)
        return PTLF_E_UNSUPPORTED; /* R10a: built without profile 3 */
#endif
#if !PTLF_IMAGE_MODEL
    if (p4)
        return PTLF_E_UNSUPPORTED; /* R10a: built without profile 4 */
#else
    (void)p4;
#endif
    return PTLF_OK;
}

/* ---- phase B: index entries; phase C: completeness ---- */

/* Index entry i: its bytes into e, decoded into c. */
static ptlf_status read_entry(ptlf_decoder *d, uint32_t i, uint8_t *e,
                              ptlf_chunk *c)
{
    ptlf_status s = ptlf_read(
        d, PTLF_HEADER_SIZE + (uint64_t)i * PTLF_INDEX_ENTRY_SIZE, e,
        PTLF_INDEX_ENTRY_SIZE);
    if (s == PTLF_OK)
        ptlf_parse_entry(e, i, c);
    return s;
}

/* The known types (by rank, bit 1 << rank) a group must have (R17). */
static unsigned need_mask(const ptlf_decoder *d, int global)
{
#if PTLF_MODEL
    /* profile 3: CAMS LGHT TOPO MODL QUAN; CHRM DPTH LUMQ (VDIR, HNRM
     * and VISB as MODL names them: ptlf_check_model) */
    if (d->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL)
        return global ? 0x37u : 0x1cu;
#endif
#if PTLF_IMAGE_MODEL
    /* profile 4: CAMS LGHT MODL QLIN; LUMQ (BTAB and CHRM as MODL names
     * them: ptlf_check_image_modl) */
    if (d->profile == PTLF_PROFILE_IMAGE_MODEL)
        return global ? 0x93u : 0x10u;
#endif
    if (global) /* CAMS, LGHT, and TOPO for light fields */
        return d->profile == PTLF_PROFILE_LIGHT_FIELD ? 7u : 3u;
    /* LUMF, CHRM, and LUMB / DPTH as the flags say */
    return 5u | (d->flags & PTLF_FLAG_HAS_BACK ? 2u : 0u) |
           (d->flags & PTLF_FLAG_HAS_DEPTH ? 8u : 0u);
}

/* Those it may have (R12): the same, META in the global group, and in
 * profile 3 VDIR, HNRM, VISB. */
static unsigned may_mask(const ptlf_decoder *d, int global)
{
    unsigned m = need_mask(d, global) | (global ? 8u : 0u);
#if PTLF_MODEL
    if (d->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL)
        m |= global ? 1u << RANK_VDIR : 1u << RANK_HNRM | 1u << RANK_VISB;
#endif
#if PTLF_IMAGE_MODEL
    if (d->profile == PTLF_PROFILE_IMAGE_MODEL)
        m |= global ? 1u << RANK_BTAB : 1u << 2; /* BTAB, CHRM */
#endif
    return m;
}

/* R11-R16 for entry c (raw bytes e); the order and group state live in
 * *key (the smallest key the entry may have) and *group / *seen. */
typedef struct index_state {
    uint64_t next_key, expect_offset;
    uint32_t group; /* 0 global, camera + 1; ~0 before the first entry */
    unsigned seen;  /* known types seen in the group, 1 << rank */
    int missing;
} index_state;

static ptlf_status check_entry(ptlf_decoder *d, const ptlf_chunk *c,
                               const uint8_t *e, index_state *st)
{
    int global = c->camera == PTLF_GLOBAL;
    unsigned rg = ptlf_known_rank(c->type, 1), rc = ptlf_known_rank(c->type, 0);
    unsigned rank = global ? rg : rc;
    uint32_t g = global ? 0 : c->camera + 1u;
    uint64_t key = (uint64_t)g << 34 | ptlf_type_rank(c->type, global);
    uint8_t b0 = (uint8_t)(c->type & 0xffu);
    if (ptlf_le16(e + 10) != 0)
        return PTLF_E_RESERVED; /* R11 */
    /* R12: a letter; uppercase (critical) only if known; a camera that
     * exists; known types in their group, and allowed by profile/flags */
    if ((uint8_t)((b0 | 0x20u) - 'a') >= 26u ||
        ((uint8_t)(b0 - 'A') < 26u && rg >= PTLF_GROUP_TYPES &&
         rc >= PTLF_GROUP_TYPES) ||
        (!global && c->camera >= d->camera_count) ||
        (global ? rc < PTLF_GROUP_TYPES : rg < PTLF_GROUP_TYPES) ||
        (rank < PTLF_GROUP_TYPES && !(may_mask(d, global) >> rank & 1u)))
        return PTLF_E_CHUNK_UNKNOWN;
    /* R13: strictly increasing (group, rank) */
    if (key < st->next_key)
        return PTLF_E_CHUNK_ORDER;
    st->next_key = key + 1u;
    if (g != st->group) {
        /* Leaving a group (or skipping one) may leave chunks missing; that
         * is reported after the whole index (phase C). */
        unsigned need = need_mask(d, st->group == 0);
        if ((st->seen & need) != need || g != st->group + 1u)
            st->missing = 1;
        st->group = g;
        st->seen = 0;
    }
    if (rank < PTLF_GROUP_TYPES)
        st->seen |= 1u << rank;
    /* R14: codec and filter known; both 0 for globals (X2); VISB's bits
     * are not byte samples: filter NONE (§15.4) */
    if ((c->codec | c->filter) > (global ? 0u : 1u))
        return PTLF_E_CODEC;
#if PTLF_MODEL
    if (!global && rank == RANK_VISB && c->filter != PTLF_FILTER_NONE)
        return PTLF_E_CODEC;
#endif
    /* R15: lengths */
    if (c->stored_length == 0 ||
        (c->codec == PTLF_CODEC_RAW && c->stored_length != c->raw_length) ||
        (c->codec == PTLF_CODEC_ZSTD &&
         (c->raw_length > ((uint64_t)1 << 40) ||
          c->stored_length > c->raw_length + c->raw_length / 256u + 1024u)))
        return PTLF_E_CHUNK_LENGTH;
    /* R16: offset as §3 prescribes, inside the file */
    if (c->offset != st->expect_offset || c->stored_length > d->file_size ||
        c->offset > d->file_size - c->stored_length)
        return PTLF_E_LAYOUT;
    st->expect_offset = ptlf_align64(c->offset + c->stored_length);
    if (global) {
        if (rank == 0)
            d->cams_offset = c->offset;
        else if (rank == 1)
            d->lght_offset = c->offset;
        else if (rank == 2)
            d->topo_offset = c->offset;
        else if (rank == 3) {
            d->meta_offset = c->offset;
            d->meta_length = c->raw_length;
        }
#if PTLF_MODEL
        else if (rank == RANK_QUAN)
            d->quan_offset = c->offset;
        else if (rank == RANK_VDIR)
            d->vdir_offset = c->offset;
#endif
#if PTLF_IMAGE_MODEL
        else if (rank == RANK_QLIN)
            d->qlin_offset = c->offset;
        else if (rank == RANK_BTAB)
            d->btab_offset = c->offset;
#endif
    }
    return PTLF_OK;
}

static ptlf_status check_index(ptlf_decoder *d)
{
    uint8_t e[PTLF_INDEX_ENTRY_SIZE];
    ptlf_chunk c;
    index_state st;
    uint32_t i;
    unsigned need;

    st.next_key = 0;
    /* The index ends below 2^23 (check_header). */
    st.expect_offset =
        ptlf_align64(PTLF_HEADER_SIZE + PTLF_INDEX_ENTRY_SIZE * d->chunk_count);
    st.group = ~(uint32_t)0; /* the group "before" 0: complete */
    st.seen = 0x7fu;
    st.missing = 0;
    for (i = 0; i < d->chunk_count; i++) {
        ptlf_status s = read_entry(d, i, e, &c);
        if (s == PTLF_OK)
            s = check_entry(d, &c, e, &st);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
    }
    /* Phase C (the entries end at expect_offset rounded up to 64: their
     * end is file_size exactly when that rounding is none) */
    need = need_mask(d, st.group == 0);
    if ((st.seen & need) != need || st.group != d->camera_count || st.missing)
        return ptlf_fail(d, PTLF_E_CHUNK_MISSING, PTLF_GLOBAL); /* R17 */
    if (c.offset + c.stored_length != d->file_size)
        return ptlf_fail(d, PTLF_E_LAYOUT, d->chunk_count - 1); /* R18 */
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

ptlf_status ptlf_check_globals(ptlf_decoder *d); /* globals.c: R19-R26 */

static ptlf_status open_common(ptlf_decoder *d, uint64_t actual)
{
    ptlf_status s = check_header(d, actual);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, PTLF_GLOBAL);
    s = check_index(d);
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
    if (!d || !c)
        return PTLF_E_ARGUMENT;
    if (d->sticky != PTLF_OK)
        return d->sticky;
    /* Also used during open, before the state is set. */
    if (index >= d->chunk_count)
        return PTLF_E_ARGUMENT;
    return read_entry(d, index, e, c);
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
