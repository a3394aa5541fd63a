/*
 * writer_stored.c - ptlfw_add_camera_stored (writer.h): a camera's chunks
 * copied byte for byte from another file, as `ptlf merge` joins the parts
 * of a sharded acquisition: checked against the camera's record and the
 * file's flags, their CRC-32C checked while they are copied.
 */
#include "writer_internal.h"
#include "diag.h"

#include <stdlib.h>
#include <string.h>

static uint32_t group_types(const ptlfw_writer *w, uint32_t t[5])
{
    uint32_t n = 0, flags = w->desc.flags;
    if (is_model(w)) {
        t[n++] = PTLF_CHUNK_CHRM;
        t[n++] = PTLF_CHUNK_DPTH;
        t[n++] = PTLF_CHUNK_LUMQ;
        if (w->model.horizon)
            t[n++] = PTLF_CHUNK_HNRM;
        if (w->model.visibility)
            t[n++] = PTLF_CHUNK_VISB;
        return n;
    }
    t[n++] = PTLF_CHUNK_LUMF;
    if (flags & PTLF_FLAG_HAS_BACK)
        t[n++] = PTLF_CHUNK_LUMB;
    t[n++] = PTLF_CHUNK_CHRM;
    if (flags & PTLF_FLAG_HAS_DEPTH)
        t[n++] = PTLF_CHUNK_DPTH;
    return n;
}

static const char *fourcc_name(uint32_t t, char s[5])
{
    int i;
    for (i = 0; i < 4; i++) {
        char ch = (char)(t >> (8 * i));
        s[i] = ch >= 0x21 && ch <= 0x7e ? ch : '?';
    }
    s[4] = 0;
    return s;
}

int ptlfw_add_camera_stored(ptlfw_writer *w, const ptlfw_stored *chunks,
                            uint32_t n, ptlfw_read_fn read, void *user,
                            char *err, size_t cap)
{
    enum { BLOCK = 1u << 20 };
    const ptlf_camera *c;
    uint32_t types[5], nt, k;
    uint64_t px;
    uint8_t *buf;
    char name[5];
    if (w->next_camera >= w->desc.camera_count) {
        msg(err, cap, "more cameras than declared (%u)", w->desc.camera_count);
        return -1;
    }
    c = &w->cameras[w->next_camera];
    px = (uint64_t)c->width * c->height;
    nt = group_types(w, types);
    if (n != nt) {
        msg(err, cap, "%u chunks, the file's flags need %u", n, nt);
        return -1;
    }
    for (k = 0; k < n; k++) {
        uint32_t t = chunks[k].type;
        uint64_t raw = t == PTLF_CHUNK_CHRM   ? 3 * px
                       : t == PTLF_CHUNK_DPTH ? 2 * px
                       : t == PTLF_CHUNK_LUMQ ? (uint64_t)w->model.coef_count * px
                       : t == PTLF_CHUNK_HNRM ? 2 * px
                       : t == PTLF_CHUNK_VISB
                           ? (uint64_t)w->model.dir_count *
                                 ((c->width + 7) / 8) * c->height
                           : 6 * px;
        if (t != types[k] || chunks[k].raw_length != raw ||
            chunks[k].stored_length < 1 || chunks[k].codec > 1 ||
            chunks[k].filter > 1 ||
            (t == PTLF_CHUNK_VISB && chunks[k].filter != 0)) {
            msg(err, cap, "chunk %s: not what camera %u's record and the "
                          "file's flags need", fourcc_name(t, name),
                w->next_camera);
            return -1;
        }
    }
    buf = malloc(BLOCK);
    if (!buf) {
        msg(err, cap, "out of memory");
        return -1;
    }
    for (k = 0; k < n; k++) {
        const ptlfw_stored *s = &chunks[k];
        uint64_t at = w->next_offset, done = 0;
        uint32_t crc = 0;
        if (w->next_chunk >= w->chunk_count) {
            msg(err, cap, "internal error: more chunks than planned");
            free(buf);
            return -1;
        }
        while (done < s->stored_length) {
            uint64_t left = s->stored_length - done;
            size_t len = left < BLOCK ? (size_t)left : BLOCK;
            if (read(user, s->src_offset + done, buf, len) != 0) {
                msg(err, cap, "chunk %s: cannot read its %llu stored bytes at "
                              "offset %llu (file truncated?)",
                    fourcc_name(s->type, name),
                    (unsigned long long)s->stored_length,
                    (unsigned long long)s->src_offset);
                free(buf);
                return -1;
            }
            crc = ptlf_crc32c(crc, buf, len);
            if (atomic_file_write_at(&w->out, at + done, buf, len, err, cap)) {
                free(buf);
                return -1;
            }
            done += len;
        }
        if (crc != s->crc) {
            msg(err, cap, "chunk %s: CRC-32C 0x%08x of its stored bytes, the "
                          "index says 0x%08x (corrupt)",
                fourcc_name(s->type, name), crc, s->crc);
            free(buf);
            return -1;
        }
        ptlfw_add_entry(w, s->type, w->next_camera, s->codec, s->filter, crc,
                        s->stored_length, s->raw_length);
    }
    free(buf);
    w->next_camera++;
    return 0;
}

