/*
 * part_file.c - see part_file.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "part_file.h"
#include "diag.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int part_file_read(void *user, uint64_t offset, void *dst, size_t len)
{
    part_file *f = user;
    uint8_t *p = dst;
    while (len > 0) {
        ssize_t k = pread(f->fd, p, len, (off_t)offset);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return -1;
        p += k;
        len -= (size_t)k;
        offset += (uint64_t)k;
    }
    return 0;
}

static void fourcc(uint32_t t, char s[5])
{
    int i;
    for (i = 0; i < 4; i++) {
        char ch = (char)(t >> (8 * i));
        s[i] = ch >= 0x21 && ch <= 0x7e ? ch : '?';
    }
    s[4] = 0;
}

const char *part_file_chunk_label(part_file *f, uint32_t i, char *buf,
                                  size_t cap)
{
    ptlf_chunk c;
    char t[5];
    if (i == PTLF_GLOBAL || ptlf_get_chunk(&f->dec, i, &c) != PTLF_OK) {
        snprintf(buf, cap, "%s", i == PTLF_GLOBAL ? "header or index"
                                                  : "an index entry");
        return buf;
    }
    fourcc(c.type, t);
    if (c.camera == PTLF_GLOBAL)
        snprintf(buf, cap, "chunk %s", t);
    else
        snprintf(buf, cap, "chunk %s of camera %u", t, c.camera);
    return buf;
}

void part_file_close(part_file *f)
{
    if (f->fd >= 0)
        close(f->fd);
    f->fd = -1;
    free(f->ws);
    f->ws = NULL;
}

static uint64_t get64(const uint8_t *p)
{
    uint64_t v = 0;
    int i;
    for (i = 7; i >= 0; i--)
        v = v << 8 | p[i];
    return v;
}

/* For a file shorter than its header says: which camera's chunk is the
 * first one cut off, into where; 0 when that cannot be told. */
static int truncated_where(part_file *f, char *where, size_t cap)
{
    uint8_t h[64], e[40];
    uint64_t want, i, n;
    if (f->size < 64 || part_file_read(f, 0, h, sizeof h) != 0)
        return 0;
    want = get64(h + 48);
    n = (uint64_t)h[32] | (uint64_t)h[33] << 8 | (uint64_t)h[34] << 16 |
        (uint64_t)h[35] << 24;
    if (want <= f->size || n > PTLF_MAX_CHUNKS || 64 + 40 * n > f->size)
        return 0;
    for (i = 0; i < n; i++) {
        uint32_t cam;
        char t[5];
        if (part_file_read(f, 64 + 40 * i, e, sizeof e) != 0)
            return 0;
        if (get64(e + 16) + get64(e + 24) <= f->size)
            continue;
        cam = (uint32_t)get64(e + 4);
        fourcc((uint32_t)get64(e), t);
        if (cam == PTLF_GLOBAL)
            snprintf(where, cap, "truncated: %llu of its %llu bytes, cut in "
                     "chunk %s", (unsigned long long)f->size,
                     (unsigned long long)want, t);
        else
            snprintf(where, cap, "truncated: %llu of its %llu bytes, cut in "
                     "camera %u (chunk %s) and all later cameras",
                     (unsigned long long)f->size, (unsigned long long)want,
                     cam, t);
        return 1;
    }
    return 0;
}

int part_file_open(part_file *f, const char *path, char *err, size_t cap)
{
    ptlf_limits lim;
    ptlf_status s;
    ptlf_chunk c;
    struct stat sb;
    uint8_t *buf;
    char where[256];
    memset(f, 0, sizeof *f);
    f->path = path;
    f->fd = open(path, O_RDONLY);
    if (f->fd < 0) {
        msg(err, cap, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    if (fstat(f->fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        msg(err, cap, "%s: not a regular file", path);
        part_file_close(f);
        return -1;
    }
    f->size = (uint64_t)sb.st_size;
    ptlf_limits_default(&lim);
    lim.use_zstd = 0; /* the merge copies stored bytes; nothing is decoded */
    lim.io_block = 1u << 16; /* fewer reads for verify */
    f->ws = malloc(ptlf_workspace_size(&lim));
    if (!f->ws) {
        msg(err, cap, "out of memory");
        part_file_close(f);
        return -1;
    }
    s = ptlf_open_reader(&f->dec, part_file_read, f, f->size, &lim, f->ws,
                         ptlf_workspace_size(&lim));
    if (s != PTLF_OK && truncated_where(f, where, sizeof where)) {
        msg(err, cap, "%s: %s (%s)", path, where, ptlf_status_name(s));
        part_file_close(f);
        return -1;
    }
    if (s != PTLF_OK) {
        msg(err, cap, "%s: not a valid container (%s, in the %s): %s", path,
            ptlf_status_name(s),
            part_file_chunk_label(f, ptlf_error_chunk(&f->dec), where,
                                  sizeof where),
            ptlf_status_message(s));
        part_file_close(f);
        return -1;
    }
    ptlf_get_info(&f->dec, &f->info);
    if ((f->info.profile != PTLF_PROFILE_LIGHT_FIELD &&
         f->info.profile != PTLF_PROFILE_LIGHT_FIELD_MODEL) ||
        ptlf_find_chunk(&f->dec, PTLF_GLOBAL, PTLF_CHUNK_PART, &c) != PTLF_OK) {
        msg(err, cap, "%s: not a part file (a container without a `part` "
                      "chunk: ptlf merge takes the files of `ptlf encode "
                      "--part K/N`)", path);
        part_file_close(f);
        return -1;
    }
    buf = malloc(c.raw_length ? (size_t)c.raw_length : 1);
    if (!buf) {
        msg(err, cap, "out of memory");
        part_file_close(f);
        return -1;
    }
    s = ptlf_decode_chunk(&f->dec, &c, buf, (size_t)c.raw_length, 0);
    if (s != PTLF_OK) {
        msg(err, cap, "%s: its part chunk: %s", path, ptlf_status_message(s));
        free(buf);
        part_file_close(f);
        return -1;
    }
    if (part_chunk_decode(buf, (size_t)c.raw_length, &f->part, where,
                          sizeof where) != 0) {
        msg(err, cap, "%s: %s", path, where);
        free(buf);
        part_file_close(f);
        return -1;
    }
    free(buf);
    if (f->part.end > f->info.camera_count) {
        msg(err, cap, "%s: part chunk: cameras %u..%u, the file has %u", path,
            f->part.first, f->part.end - 1, f->info.camera_count);
        part_file_close(f);
        return -1;
    }
    return 0;
}

int part_file_verify(part_file *f, char *err, size_t cap)
{
    ptlf_status s = ptlf_verify(&f->dec);
    char where[64];
    if (s == PTLF_OK)
        return 0;
    msg(err, cap, "%s: %s in the %s: %s", f->path, ptlf_status_name(s),
        part_file_chunk_label(f, ptlf_error_chunk(&f->dec), where,
                              sizeof where),
        ptlf_status_message(s));
    return -1;
}
