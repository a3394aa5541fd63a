/*
 * globals.c - the global chunks CAMS, LGHT, TOPO, META (spec §6.1-6.4):
 * their validation at open (rules R20-R26) and their accessors.
 */
#include "ptlf_internal.h"

void ptlf_parse_camera(const uint8_t *r, ptlf_camera *cam)
{
    int i, j;
    cam->width = ptlf_le32(r);
    cam->height = ptlf_le32(r + 4);
    cam->projection = r[8];
    cam->extent_q16 = ptlf_le32(r + 12);
    for (i = 0; i < 3; i++)
        cam->position_q16[i] = ptlf_lei32(r + 16 + 4 * i);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            cam->axis_q30[i][j] = ptlf_lei32(r + 28 + 12 * i + 4 * j);
    cam->depth_near_q16 = ptlf_lei32(r + 64);
    cam->depth_far_q16 = ptlf_lei32(r + 68);
    for (i = 0; i < 6; i++) {
        cam->scale_q24[0][i] = ptlf_le32(r + 72 + 4 * i);
        cam->scale_q24[1][i] = ptlf_le32(r + 96 + 4 * i);
        cam->bias[0][i] = ptlf_lei16(r + 120 + 2 * i);
        cam->bias[1][i] = ptlf_lei16(r + 132 + 2 * i);
    }
}

static int64_t dot3(const int32_t *a, const int32_t *b)
{
    return (int64_t)a[0] * b[0] + (int64_t)a[1] * b[1] + (int64_t)a[2] * b[2];
}

static uint64_t abs64(int64_t v)
{
    return v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
}

/* Rule C3. Each dot product of q30 vectors is < 3 * 2^62 in magnitude only
 * for vectors near unit length, so lengths are bounded first (every
 * component of a unit vector is <= 2^30 + tolerance). */
static int frame_valid(const int32_t ax[3][3])
{
    const int64_t one = (int64_t)1 << 60, tol = (int64_t)1 << 50;
    int64_t cx[3];
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            if (ax[i][j] > (1 << 30) + (1 << 21) ||
                ax[i][j] < -((1 << 30) + (1 << 21)))
                return 0;
    for (i = 0; i < 3; i++) {
        int64_t d = dot3(ax[i], ax[i]);
        if (abs64(d - one) > (uint64_t)tol)
            return 0;
    }
    if (abs64(dot3(ax[0], ax[1])) > (uint64_t)tol ||
        abs64(dot3(ax[1], ax[2])) > (uint64_t)tol ||
        abs64(dot3(ax[2], ax[0])) > (uint64_t)tol)
        return 0;
    /* x cross y, each component shifted right by 30 (spec C3 allows it):
     * for frames that passed the tests above it is z within 2^-9, so the
     * sign of its dot with z is that of the exact determinant. */
    cx[0] = ptlf_asr64((int64_t)ax[0][1] * ax[1][2] -
                           (int64_t)ax[0][2] * ax[1][1], 30);
    cx[1] = ptlf_asr64((int64_t)ax[0][2] * ax[1][0] -
                           (int64_t)ax[0][0] * ax[1][2], 30);
    cx[2] = ptlf_asr64((int64_t)ax[0][0] * ax[1][1] -
                           (int64_t)ax[0][1] * ax[1][0], 30);
    return cx[0] * ax[2][0] + cx[1] * ax[2][1] + cx[2] * ax[2][2] > 0;
}

/* C1-C6 for one record. */
static ptlf_status check_camera(ptlf_decoder *d, const uint8_t *r)
{
    ptlf_camera cam;
    int lf = d->profile == PTLF_PROFILE_LIGHT_FIELD;
    int back = (d->flags & PTLF_FLAG_HAS_BACK) != 0;
    int h, k;
    ptlf_parse_camera(r, &cam);
    if (r[9] || r[10] || r[11])
        return PTLF_E_RESERVED;
    if (cam.width < 1 || cam.width > PTLF_MAX_DIMENSION || cam.height < 1 ||
        cam.height > PTLF_MAX_DIMENSION)
        return PTLF_E_CAMERA; /* C1 */
    if (cam.projection != (lf ? PTLF_PROJ_PARABOLIC : PTLF_PROJ_PLANAR))
        return PTLF_E_CAMERA;
    if (cam.extent_q16 < 1 || cam.extent_q16 > 65536u ||
        (!lf && cam.extent_q16 != 65536u))
        return PTLF_E_CAMERA; /* C2 */
    if (!frame_valid((const int32_t(*)[3])cam.axis_q30))
        return PTLF_E_CAMERA; /* C3 */
    if (lf) { /* C4 */
        if (cam.depth_near_q16 < 0 || cam.depth_near_q16 >= cam.depth_far_q16)
            return PTLF_E_CAMERA;
    } else {
        int i, j;
        if (cam.depth_near_q16 != 0 || cam.depth_far_q16 != 0)
            return PTLF_E_CAMERA;
        for (i = 0; i < 3; i++) {
            if (cam.position_q16[i] != 0)
                return PTLF_E_CAMERA;
            for (j = 0; j < 3; j++)
                if (cam.axis_q30[i][j] != (i == j ? (1 << 30) : 0))
                    return PTLF_E_CAMERA;
        }
    }
    for (h = 0; h < 2; h++) { /* C5, C6 */
        for (k = 0; k < 6; k++) {
            uint32_t sc = cam.scale_q24[h][k];
            int32_t b = cam.bias[h][k];
            uint64_t mag = 255u + (uint64_t)(b < 0 ? -b : b);
            if (h == 1 && !back) {
                if (sc != 0 || b != 0)
                    return PTLF_E_RESERVED;
                continue;
            }
            if (sc < 1 || (uint64_t)sc * mag > ((uint64_t)1 << 27))
                return PTLF_E_CAMERA;
        }
    }
    if (cam.width > d->lim.max_width || cam.height > d->lim.max_height)
        return PTLF_E_LIMIT;
    return PTLF_OK;
}

static ptlf_status check_cams(ptlf_decoder *d)
{
    ptlf_chunk c;
    uint8_t r[PTLF_CAMERA_RECORD_SIZE];
    uint32_t i;
    ptlf_status s = ptlf_get_chunk(d, 0, &c); /* CAMS is always first */
    if (s != PTLF_OK)
        return ptlf_fail(d, s, 0);
    if (c.raw_length != (uint64_t)PTLF_CAMERA_RECORD_SIZE * d->camera_count)
        return ptlf_fail(d, PTLF_E_CHUNK_LENGTH, 0); /* R20 */
    for (i = 0; i < d->camera_count; i++) {
        s = ptlf_read(d, c.offset + (uint64_t)i * PTLF_CAMERA_RECORD_SIZE, r,
                      sizeof r);
        if (s == PTLF_OK)
            s = check_camera(d, r); /* R21, R22 */
        if (s != PTLF_OK)
            return ptlf_fail(d, s, 0);
    }
    return PTLF_OK;
}

static ptlf_status check_lght(ptlf_decoder *d, const ptlf_chunk *c)
{
    uint8_t h[8];
    uint32_t i;
    ptlf_status s = PTLF_OK;
    if (c->raw_length < 8)
        return ptlf_fail(d, PTLF_E_LIGHTS, c->index);
    s = ptlf_read(d, c->offset, h, 8);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, c->index);
    d->tau_q14 = ptlf_le16(h);
    d->light_count = ptlf_le32(h + 4);
    if (d->light_count > 65536u ||
        c->raw_length != 8u + 8u * (uint64_t)d->light_count)
        return ptlf_fail(d, PTLF_E_LIGHTS, c->index); /* R23 */
    if (ptlf_le16(h + 2) != 0)
        return ptlf_fail(d, PTLF_E_RESERVED, c->index);
    if (d->tau_q14 >= 16384u ||
        (d->profile == PTLF_PROFILE_PTM_2D && d->tau_q14 != 0))
        return ptlf_fail(d, PTLF_E_LIGHTS, c->index); /* L1 */
    for (i = 0; i < d->light_count; i++) {
        uint8_t l[8];
        int64_t x, y, z, n2, dev;
        s = ptlf_read(d, c->offset + 8u + 8u * (uint64_t)i, l, 8);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, c->index);
        if (l[7] != 0 || (l[6] & 0xfcu) != 0)
            return ptlf_fail(d, PTLF_E_RESERVED, c->index);
        x = ptlf_lei16(l);
        y = ptlf_lei16(l + 2);
        z = ptlf_lei16(l + 4);
        n2 = x * x + y * y + z * z;
        dev = n2 - ((int64_t)1 << 28);
        if (dev > ((int64_t)1 << 18) || dev < -((int64_t)1 << 18))
            return ptlf_fail(d, PTLF_E_LIGHTS, c->index); /* L2 */
        if (l[6] == 0 ||
            ((l[6] & 2u) && !(d->flags & PTLF_FLAG_HAS_BACK)))
            return ptlf_fail(d, PTLF_E_LIGHTS, c->index); /* L3 */
    }
    return PTLF_OK;
}

static ptlf_status check_topo(ptlf_decoder *d, const ptlf_chunk *c)
{
    uint8_t h[6];
    uint32_t i;
    ptlf_status s;
    if (c->raw_length < 4)
        return ptlf_fail(d, PTLF_E_TOPOLOGY, c->index);
    s = ptlf_read(d, c->offset, h, 4);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, c->index);
    d->triangle_count = ptlf_le32(h);
    if (d->triangle_count < 1 ||
        d->triangle_count > 2u * d->camera_count ||
        c->raw_length != 4u + 6u * (uint64_t)d->triangle_count)
        return ptlf_fail(d, PTLF_E_TOPOLOGY, c->index); /* T1 */
    for (i = 0; i < d->triangle_count; i++) {
        uint32_t a, b, e;
        s = ptlf_read(d, c->offset + 4u + 6u * (uint64_t)i, h, 6);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, c->index);
        a = ptlf_le16(h);
        b = ptlf_le16(h + 2);
        e = ptlf_le16(h + 4);
        if (a >= d->camera_count || b >= d->camera_count ||
            e >= d->camera_count || a == b || b == e || a == e)
            return ptlf_fail(d, PTLF_E_TOPOLOGY, c->index); /* T2, T3 */
    }
    return PTLF_OK;
}

/* Unsigned byte-wise lexicographic comparison, shorter prefix first. */
static int key_less(const uint8_t *a, uint32_t al, const uint8_t *b,
                    uint32_t bl)
{
    uint32_t n = al < bl ? al : bl;
    int c = ptlf_bytecmp(a, b, n);
    return c < 0 || (c == 0 && al < bl);
}

static ptlf_status check_meta(ptlf_decoder *d, const ptlf_chunk *c)
{
    /* Keys are compared through two 256-byte halves of the staging block
     * (io_block >= 512), so this works the same for both open modes. */
    uint8_t *prev = d->ws, *cur = d->ws + 256;
    uint32_t prev_len = 0, i;
    uint64_t pos = 4;
    uint8_t h[4];
    ptlf_status s;
    if (c->raw_length < 4 || c->raw_length > 1048576u)
        return ptlf_fail(d, PTLF_E_METADATA, c->index);
    s = ptlf_read(d, c->offset, h, 4);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, c->index);
    d->meta_count = ptlf_le32(h);
    if (d->meta_count < 1 || d->meta_count > 256u)
        return ptlf_fail(d, PTLF_E_METADATA, c->index);
    for (i = 0; i < d->meta_count; i++) {
        uint32_t kl, vl, j;
        uint8_t *t;
        if (c->raw_length - pos < 4)
            return ptlf_fail(d, PTLF_E_METADATA, c->index);
        s = ptlf_read(d, c->offset + pos, h, 4);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, c->index);
        kl = ptlf_le16(h);
        vl = ptlf_le16(h + 2);
        pos += 4;
        if (kl < 1 || kl > 255u || c->raw_length - pos < (uint64_t)kl + vl)
            return ptlf_fail(d, PTLF_E_METADATA, c->index); /* M1 */
        s = ptlf_read(d, c->offset + pos, cur, kl);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, c->index);
        for (j = 0; j < kl; j++)
            if (cur[j] < 0x21u || cur[j] > 0x7eu)
                return ptlf_fail(d, PTLF_E_METADATA, c->index); /* M2 */
        if (i > 0 && !key_less(prev, prev_len, cur, kl))
            return ptlf_fail(d, PTLF_E_METADATA, c->index); /* M3 */
        pos += (uint64_t)kl + vl;
        t = prev;
        prev = cur;
        cur = t;
        prev_len = kl;
    }
    if (pos != c->raw_length)
        return ptlf_fail(d, PTLF_E_METADATA, c->index); /* M1 */
    return PTLF_OK;
}

/* R26: per-camera chunk lengths against their camera's dimensions. */
static ptlf_status check_plane_lengths(ptlf_decoder *d)
{
    uint32_t i, cam = PTLF_GLOBAL;
    uint64_t pixels = 0, width = 0;
    for (i = 0; i < d->chunk_count; i++) {
        ptlf_chunk c;
        uint64_t want = 0;
        ptlf_status s = ptlf_get_chunk(d, i, &c);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        if (c.camera == PTLF_GLOBAL)
            continue;
        if (c.camera != cam) {
            uint8_t wh[8];
            s = ptlf_read(d, d->cams_offset +
                                 (uint64_t)c.camera * PTLF_CAMERA_RECORD_SIZE,
                          wh, 8);
            if (s != PTLF_OK)
                return ptlf_fail(d, s, i);
            cam = c.camera;
            width = ptlf_le32(wh);
            pixels = width * ptlf_le32(wh + 4);
        }
        if (c.type == PTLF_CHUNK_LUMF || c.type == PTLF_CHUNK_LUMB)
            want = 6u * pixels;
        else if (c.type == PTLF_CHUNK_CHRM)
            want = 3u * pixels;
        else if (c.type == PTLF_CHUNK_DPTH)
            want = 2u * pixels;
        else if (c.filter == PTLF_FILTER_ROW_DELTA && c.raw_length % width)
            return ptlf_fail(d, PTLF_E_CHUNK_LENGTH, i); /* §7 ancillary */
        if (want && c.raw_length != want)
            return ptlf_fail(d, PTLF_E_CHUNK_LENGTH, i);
    }
    return PTLF_OK;
}

ptlf_status ptlf_check_globals(ptlf_decoder *d)
{
    ptlf_status s = check_cams(d);
    uint32_t i;
    for (i = 1; s == PTLF_OK && i < d->chunk_count; i++) {
        ptlf_chunk c;
        s = ptlf_get_chunk(d, i, &c);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, i);
        if (c.camera != PTLF_GLOBAL)
            break;
        if (c.type == PTLF_CHUNK_LGHT)
            s = check_lght(d, &c);
        else if (c.type == PTLF_CHUNK_TOPO)
            s = check_topo(d, &c);
        else if (c.type == PTLF_CHUNK_META)
            s = check_meta(d, &c);
    }
    if (s == PTLF_OK)
        s = check_plane_lengths(d);
    return s;
}

/* ---- accessors ---- */

ptlf_status ptlf_get_info(ptlf_decoder *d, ptlf_info *info)
{
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!info)
        return PTLF_E_ARGUMENT;
    info->version_major = d->version_major;
    info->version_minor = d->version_minor;
    info->profile = d->profile;
    info->flags = d->flags;
    info->camera_count = d->camera_count;
    info->chunk_count = d->chunk_count;
    info->file_size = d->file_size;
    info->tau_q14 = d->tau_q14;
    info->light_count = d->light_count;
    info->triangle_count = d->triangle_count;
    info->meta_count = d->meta_count;
    return PTLF_OK;
}

ptlf_status ptlf_get_camera(ptlf_decoder *d, uint32_t camera, ptlf_camera *cam)
{
    uint8_t r[PTLF_CAMERA_RECORD_SIZE];
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!cam || camera >= d->camera_count)
        return PTLF_E_ARGUMENT;
    s = ptlf_read(d, d->cams_offset + (uint64_t)camera * PTLF_CAMERA_RECORD_SIZE,
                  r, sizeof r);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, 0);
    ptlf_parse_camera(r, cam);
    return PTLF_OK;
}

ptlf_status ptlf_get_light(ptlf_decoder *d, uint32_t i, int16_t dir_q14[3],
                           uint8_t *use)
{
    uint8_t l[8];
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!dir_q14 || i >= d->light_count)
        return PTLF_E_ARGUMENT;
    s = ptlf_read(d, d->lght_offset + 8u + 8u * (uint64_t)i, l, 8);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, PTLF_GLOBAL);
    dir_q14[0] = ptlf_lei16(l);
    dir_q14[1] = ptlf_lei16(l + 2);
    dir_q14[2] = ptlf_lei16(l + 4);
    if (use)
        *use = l[6];
    return PTLF_OK;
}

ptlf_status ptlf_get_triangle(ptlf_decoder *d, uint32_t i, uint16_t cams[3])
{
    uint8_t t[6];
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (!cams || i >= d->triangle_count)
        return PTLF_E_ARGUMENT;
    s = ptlf_read(d, d->topo_offset + 4u + 6u * (uint64_t)i, t, 6);
    if (s != PTLF_OK)
        return ptlf_fail(d, s, PTLF_GLOBAL);
    cams[0] = ptlf_le16(t);
    cams[1] = ptlf_le16(t + 2);
    cams[2] = ptlf_le16(t + 4);
    return PTLF_OK;
}

ptlf_status ptlf_get_meta(ptlf_decoder *d, uint32_t i, char *key,
                          size_t key_cap, uint8_t *value, size_t value_cap,
                          uint32_t *key_len, uint32_t *value_len)
{
    uint64_t pos = 4;
    uint32_t j, kl = 0, vl = 0;
    uint8_t h[4];
    ptlf_status s = ptlf_check_open(d);
    if (s != PTLF_OK)
        return s;
    if (i >= d->meta_count)
        return PTLF_E_ARGUMENT;
    /* Entries are variable-length: walk from the first (at most 256). */
    for (j = 0; j <= i; j++) {
        s = ptlf_read(d, d->meta_offset + pos, h, 4);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, PTLF_GLOBAL);
        kl = ptlf_le16(h);
        vl = ptlf_le16(h + 2);
        if (j < i)
            pos += 4u + (uint64_t)kl + vl;
    }
    pos += 4;
    if (key_len)
        *key_len = kl;
    if (value_len)
        *value_len = vl;
    if ((key && key_cap < (size_t)kl + 1u) || (value && value_cap < vl))
        return PTLF_E_BUFFER;
    if (key) {
        s = ptlf_read(d, d->meta_offset + pos, key, kl);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, PTLF_GLOBAL);
        key[kl] = '\0';
    }
    if (value) {
        s = ptlf_read(d, d->meta_offset + pos + kl, value, vl);
        if (s != PTLF_OK)
            return ptlf_fail(d, s, PTLF_GLOBAL);
    }
    return PTLF_OK;
}
