/*
 * memory_source.h - what the conformance runner and the cross runtime
 * check share: a whole file read into memory, and a ptlf read callback
 * over such a buffer (so that the reader path is run on the same bytes as
 * the memory path). Header-only: each is one program for several targets.
 */
#ifndef PTLF_MEMORY_SOURCE_H
#define PTLF_MEMORY_SOURCE_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct src {
    const uint8_t *p;
    size_t n;
} src;

/* ptlf_read_fn over a src: -1 for reads past its end. */
static int read_cb(void *user, uint64_t off, void *dst, size_t len)
{
    src *s = user;
    if (off > s->n || len > s->n - off)
        return -1;
    memcpy(dst, s->p + off, len);
    return 0;
}

/* The file's bytes (one spare byte allocated, so an empty file is not a
 * NULL buffer), *n its size; NULL when it cannot be read. */
static uint8_t *read_all(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    uint8_t *b = NULL;
    long len;
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (len = ftell(f)) >= 0) {
        rewind(f);
        b = malloc((size_t)len + 1);
        if (b && fread(b, 1, (size_t)len, f) != (size_t)len) {
            free(b);
            b = NULL;
        }
        *n = (size_t)len;
    }
    fclose(f);
    return b;
}

#endif
