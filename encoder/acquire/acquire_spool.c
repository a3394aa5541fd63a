/*
 * acquire_spool.c - see acquire_spool.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "acquire_spool.h"
#include "diag.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int spool_open(spool *s, const char *dir, uint32_t cameras,
               size_t raw, char *err, size_t cap)
{
    char path[4200];
    memset(s, 0, sizeof *s);
    s->fd = -1;
    snprintf(path, sizeof path, "%s/.ptlf-spool-XXXXXX", dir);
    s->fd = mkstemp(path);
    if (s->fd < 0) {
        msg(err, cap, "cannot create a temporary file in %s: %s", dir,
            strerror(errno));
        return -1;
    }
    unlink(path); /* nothing stays behind, whatever happens */
    s->at = calloc(cameras, sizeof *s->at);
    s->cc = ZSTD_createCCtx();
    s->dc = ZSTD_createDCtx();
    s->buf_cap = ZSTD_compressBound(raw);
    s->buf = malloc(s->buf_cap);
    if (!s->at || !s->cc || !s->dc || !s->buf) {
        msg(err, cap, "out of memory (spool)");
        return -1;
    }
    return 0;
}

void spool_close(spool *s)
{
    if (s->fd >= 0)
        close(s->fd);
    free(s->at);
    ZSTD_freeCCtx(s->cc);
    ZSTD_freeDCtx(s->dc);
    free(s->buf);
    memset(s, 0, sizeof *s);
    s->fd = -1;
}

int spool_put(spool *s, uint32_t c, const uint8_t *raw, size_t len,
              char *err, size_t cap)
{
    size_t z = ZSTD_compressCCtx(s->cc, s->buf, s->buf_cap, raw, len, 1), done = 0;
    if (ZSTD_isError(z)) {
        msg(err, cap, "spool compression failed");
        return -1;
    }
    while (done < z) {
        ssize_t k = pwrite(s->fd, s->buf + done, z - done,
                           (off_t)(s->end + done));
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0) {
            msg(err, cap, "writing the temporary spool failed: %s",
                k < 0 ? strerror(errno) : "short write");
            return -1;
        }
        done += (size_t)k;
    }
    s->at[c][0] = s->end;
    s->at[c][1] = z;
    s->end += z;
    return 0;
}

int spool_get(spool *s, uint32_t c, uint8_t *raw, size_t len, char *err,
              size_t cap)
{
    size_t z = (size_t)s->at[c][1], done = 0, d;
    while (done < z) {
        ssize_t k = pread(s->fd, s->buf + done, z - done,
                          (off_t)(s->at[c][0] + done));
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0) {
            msg(err, cap, "reading the temporary spool failed: %s",
                k < 0 ? strerror(errno) : "short read");
            return -1;
        }
        done += (size_t)k;
    }
    d = ZSTD_decompressDCtx(s->dc, raw, len, s->buf, z);
    if (ZSTD_isError(d) || d != len) {
        msg(err, cap, "the temporary spool is corrupt");
        return -1;
    }
    return 0;
}
