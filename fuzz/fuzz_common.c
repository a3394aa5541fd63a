/*
 * fuzz_common.c - see fuzz_common.h.
 */
#include "fuzz_common.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *fz_current_input = NULL;

void fz_fail(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "\n==ptlf-fuzz== FAILURE: ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n==ptlf-fuzz== input: %s\n",
            fz_current_input ? fz_current_input : "(libFuzzer input)");
    fflush(stderr);
    abort();
}

ptlf_status fz_status_at(ptlf_status s, const char *what, int line)
{
    /* Not strcmp: libFuzzer would feed "PTLF_E_..." into its dictionary.
     * The runtime returns one string for every unknown value. */
    static const char *unknown = NULL;
    const char *n = ptlf_status_name(s);
    if (!unknown) {
        unknown = ptlf_status_name((ptlf_status)-1);
        if (strcmp(unknown, "PTLF_E_?") != 0)
            fz_fail("ptlf_status_name(-1) is %s, not PTLF_E_?", unknown);
    }
    if (n == unknown || !n || (n[0] == 'P' && n[7] == '?' && n[8] == 0))
        fz_fail("%s (harness line %d) returned unknown status %d", what,
                line, (int)s);
    return s;
}

void fz_src_init(fz_src *s, const uint8_t *p, size_t n)
{
    s->p = p;
    s->n = n;
    s->pos = 0;
}

uint8_t fz_u8(fz_src *s)
{
    return s->pos < s->n ? s->p[s->pos++] : 0;
}

uint16_t fz_u16(fz_src *s)
{
    uint16_t lo = fz_u8(s);
    return (uint16_t)(lo | (uint16_t)(fz_u8(s) << 8));
}

uint32_t fz_u32(fz_src *s)
{
    uint32_t lo = fz_u16(s);
    return lo | (uint32_t)fz_u16(s) << 16;
}

void *fz_xmalloc(size_t size)
{
    void *p = malloc(size ? size : 1);
    if (!p) {
        fprintf(stderr, "fuzz: out of memory (%zu bytes)\n", size);
        abort();
    }
    return p;
}

void fz_buf_init(fz_buf *b, size_t size, size_t slack)
{
    size_t total = FZ_CANARY + size + slack + FZ_CANARY;
    b->base = (uint8_t *)fz_xmalloc(total);
    memset(b->base, FZ_CANARY_BYTE, total);
    b->data = b->base + FZ_CANARY;
    b->size = size;
    b->slack = slack;
}

void fz_buf_check_at(const fz_buf *b, const char *what, int line)
{
    size_t i, total = FZ_CANARY + b->size + b->slack + FZ_CANARY;
    for (i = 0; i < FZ_CANARY; i++)
        if (b->base[i] != FZ_CANARY_BYTE)
            fz_fail("%s (line %d): wrote %zu bytes before its output buffer",
                    what, line, FZ_CANARY - i);
    for (i = FZ_CANARY + b->size; i < total; i++)
        if (b->base[i] != FZ_CANARY_BYTE)
            fz_fail("%s (line %d): wrote byte %zu of a %zu-byte output "
                    "(slack %zu)",
                    what, line, i - FZ_CANARY, b->size, b->slack);
}

void fz_buf_free(fz_buf *b)
{
    free(b->base);
    b->base = b->data = NULL;
}

uint8_t *fz_dup(const uint8_t *data, size_t size)
{
    uint8_t *p;
    if (size == 0)
        return NULL;
    p = (uint8_t *)fz_xmalloc(size);
    memcpy(p, data, size);
    return p;
}

int fz_read(void *user, uint64_t offset, void *dst, size_t len)
{
    fz_reader *r = (fz_reader *)user;
    r->calls++;
    if (!dst)
        fz_fail("read callback: NULL destination (offset %llu, len %zu)",
                (unsigned long long)offset, len);
    if (offset > r->size || len > r->size - offset)
        fz_fail("read callback: runtime asked for bytes [%llu, +%zu) of a "
                "%llu-byte file",
                (unsigned long long)offset, len, (unsigned long long)r->size);
    if (r->fail_at && r->calls == r->fail_at) {
        r->failed = 1;
        memset(dst, 0x5A, len); /* garbage a failing device might leave */
        return -1;
    }
    memcpy(dst, r->data + offset, len);
    return 0;
}

void fz_split(const uint8_t *data, size_t size, fz_input *in)
{
    size_t file_size = size;
    if (size >= PTLF_HEADER_SIZE) {
        uint64_t fs = fz_le64(data + 48);
        if (fs >= PTLF_HEADER_SIZE && fs < (uint64_t)size)
            file_size = (size_t)fs;
    }
    in->file = fz_dup(data, file_size);
    in->file_size = file_size;
    in->trailer = data + file_size;
    in->trailer_size = size - file_size;
}

void fz_fix_crcs(uint8_t *file, size_t size, unsigned which)
{
    uint64_t count, i;
    if (size < PTLF_HEADER_SIZE)
        return;
    count = fz_le32(file + 32);
    if (count > (size - PTLF_HEADER_SIZE) / PTLF_INDEX_ENTRY_SIZE)
        count = (size - PTLF_HEADER_SIZE) / PTLF_INDEX_ENTRY_SIZE;
    if (which & FZ_FIX_CHUNK_CRC) {
        for (i = 0; i < count; i++) {
            uint8_t *e = file + PTLF_HEADER_SIZE + i * PTLF_INDEX_ENTRY_SIZE;
            uint64_t off = fz_le64(e + 16), len = fz_le64(e + 24);
            if (off <= size && len <= size - off)
                fz_put32(e + 12,
                         ptlf_crc32c(0, file + (size_t)off, (size_t)len));
        }
    }
    if (which & FZ_FIX_INDEX_CRC) {
        /* Over the header's chunk_count entries, as the decoder reads it. */
        uint64_t n = fz_le32(file + 32);
        if (n <= (size - PTLF_HEADER_SIZE) / PTLF_INDEX_ENTRY_SIZE)
            fz_put32(file + 56,
                     ptlf_crc32c(0, file + PTLF_HEADER_SIZE,
                                 (size_t)n * PTLF_INDEX_ENTRY_SIZE));
    }
    if (which & FZ_FIX_HEADER_CRC)
        fz_put32(file + 60, ptlf_crc32c(0, file, 60));
}
