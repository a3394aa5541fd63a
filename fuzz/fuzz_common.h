/*
 * fuzz_common.h - helpers shared by the ptlf fuzz harnesses.
 *
 * - fz_fail / FZ_ASSERT: report a harness-detected bug and abort().
 * - fz_status: abort on a status value ptlf_status_name does not know.
 * - fz_src: parameters taken from the trailing bytes of an input
 *   (FuzzedDataProvider style: reads past the end give zeros, so an input
 *   without a trailer runs with the all-default parameters).
 * - fz_buf: heap buffers of an exact size with canary bytes around them
 *   (ASan catches reads or writes past the allocation; the canaries catch
 *   writes into the slack a function was given but must not touch).
 * - fz_reader: a ptlf_read_fn over a memory buffer that aborts on a read
 *   outside the file (the runtime promises never to ask for one) and can
 *   be told to fail the n-th call (PTLF_E_IO paths).
 * - fz_split: turn an input into the container bytes and the trailer.
 */
#ifndef FUZZ_COMMON_H
#define FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include "ptlf.h"

#if defined(__GNUC__) || defined(__clang__)
#define FZ_NORETURN __attribute__((noreturn))
#define FZ_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define FZ_NORETURN
#define FZ_PRINTF(a, b)
#endif

/* Name of the input being run (set by replay_main, for messages). */
extern const char *fz_current_input;

FZ_NORETURN FZ_PRINTF(1, 2) void fz_fail(const char *fmt, ...);

#define FZ_ASSERT(cond, ...)                                                   \
    do {                                                                       \
        if (!(cond))                                                           \
            fz_fail(__VA_ARGS__);                                              \
    } while (0)

/* Every status the runtime returns must be a known one. Returns s. */
ptlf_status fz_status_at(ptlf_status s, const char *what, int line);
#define fz_status(s, what) fz_status_at((s), (what), __LINE__)

/* "Errors caused by the file" (ptlf.h): the sticky ones, values >= 10. */
static inline int fz_is_file_error(ptlf_status s) { return (int)s >= 10; }

/* ---- parameters from trailing bytes ---- */
typedef struct fz_src {
    const uint8_t *p;
    size_t n, pos;
} fz_src;

void fz_src_init(fz_src *s, const uint8_t *p, size_t n);
uint8_t fz_u8(fz_src *s);
uint16_t fz_u16(fz_src *s);
uint32_t fz_u32(fz_src *s);
static inline int32_t fz_i32(fz_src *s)
{
    uint32_t u = fz_u32(s);
    return u < 0x80000000u ? (int32_t)u : -(int32_t)(~u) - 1;
}

/* ---- canary-guarded buffers ---- */
#define FZ_CANARY 32u       /* guard bytes on each side */
#define FZ_CANARY_BYTE 0xA5u

typedef struct fz_buf {
    uint8_t *base;  /* allocation: canary | size + slack | canary */
    uint8_t *data;  /* base + FZ_CANARY */
    size_t size;    /* bytes the callee may write */
    size_t slack;   /* extra bytes handed over that it must not write */
} fz_buf;

/* All bytes (data and guards) are set to FZ_CANARY_BYTE. */
void fz_buf_init(fz_buf *b, size_t size, size_t slack);
/* Abort if any guard byte, or any slack byte beyond size, changed. */
void fz_buf_check_at(const fz_buf *b, const char *what, int line);
#define fz_buf_check(b, what) fz_buf_check_at((b), (what), __LINE__)
void fz_buf_free(fz_buf *b);

/* An exactly-sized heap copy (NULL for size 0). */
uint8_t *fz_dup(const uint8_t *data, size_t size);
void *fz_xmalloc(size_t size);

/* ---- reader callback ---- */
typedef struct fz_reader {
    const uint8_t *data;
    uint64_t size;
    uint64_t calls;
    uint64_t fail_at; /* fail the call with this number (1-based); 0: never */
    int failed;
} fz_reader;

int fz_read(void *user, uint64_t offset, void *dst, size_t len);

/* ---- input layout ----
 * An input is a container followed by an optional parameter trailer. The
 * split point is the file_size field of the header (bytes 48..55, read
 * whether or not the header is valid): bytes past it are the trailer. A
 * conformance vector as it is thus runs with the default parameters. */
typedef struct fz_input {
    uint8_t *file;      /* exactly-sized heap copy of the container */
    size_t file_size;
    const uint8_t *trailer;
    size_t trailer_size;
} fz_input;

void fz_split(const uint8_t *data, size_t size, fz_input *in);

/* Harness CRC fixups (so mutations get past the checksums): rewrite every
 * index entry's chunk CRC whose range lies in the buffer, the index CRC,
 * the header CRC. Each only when its flag is set. */
#define FZ_FIX_CHUNK_CRC 1u
#define FZ_FIX_INDEX_CRC 2u
#define FZ_FIX_HEADER_CRC 4u
void fz_fix_crcs(uint8_t *file, size_t size, unsigned which);

/* Little-endian helpers. */
static inline uint32_t fz_le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
           (uint32_t)p[3] << 24;
}
static inline uint64_t fz_le64(const uint8_t *p)
{
    return (uint64_t)fz_le32(p) | (uint64_t)fz_le32(p + 4) << 32;
}
static inline void fz_put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

#endif
