/*
 * acquire_spool.h - `ptlf encode`'s spool (acquire.c, internal): finished
 * cameras' planes, zstd level 1, in an unlinked temporary file beside the
 * destination, kept until the writer takes them in camera order.
 */
#ifndef PTLF_ACQUIRE_SPOOL_H
#define PTLF_ACQUIRE_SPOOL_H

#include <stddef.h>
#include <stdint.h>

#include <zstd.h>

typedef struct spool {
    int fd;
    uint64_t end;
    uint64_t (*at)[2]; /* per camera offset, compressed size */
    ZSTD_CCtx *cc;
    ZSTD_DCtx *dc;
    uint8_t *buf;
    size_t buf_cap;
} spool;

/* Open a spool for cameras records of raw bytes each in folder dir; on
 * failure -1 with the message in err (spool_close still frees it). */
int spool_open(spool *s, const char *dir, uint32_t cameras, size_t raw,
               char *err, size_t cap);
void spool_close(spool *s);
/* Camera c's record: raw[0..len-1] in, or back out. 0, or -1 and err. */
int spool_put(spool *s, uint32_t c, const uint8_t *raw, size_t len,
              char *err, size_t cap);
int spool_get(spool *s, uint32_t c, uint8_t *raw, size_t len, char *err,
              size_t cap);

#endif
