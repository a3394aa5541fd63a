/*
 * part_chunk.c - see part_chunk.h; the byte layout is spec §6.6.
 */
#include "part_chunk.h"
#include "diag.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}
static uint32_t get32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
           (uint32_t)p[3] << 24;
}

uint64_t part_hash64(uint64_t h, const void *data, size_t len)
{
    const uint8_t *p = data;
    size_t i;
    for (i = 0; i < len; i++) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

size_t part_chunk_encode(const part_info *p, uint8_t *buf, size_t cap)
{
    size_t le = strlen(p->encoder), lo = strlen(p->options);
    size_t n = PART_FIXED_SIZE + le + lo;
    if (le > PART_TEXT_MAX || lo > PART_TEXT_MAX || n > cap)
        return 0;
    memset(buf, 0, PART_FIXED_SIZE);
    put32(buf, PART_CHUNK_VERSION);
    put32(buf + 4, p->first);
    put32(buf + 8, p->end);
    put32(buf + 12, p->index);
    put32(buf + 16, p->count);
    put32(buf + 20, p->width);
    put32(buf + 24, p->height);
    put32(buf + 32, (uint32_t)p->mesh_hash);
    put32(buf + 36, (uint32_t)(p->mesh_hash >> 32));
    put32(buf + 40, (uint32_t)p->texture_hash);
    put32(buf + 44, (uint32_t)(p->texture_hash >> 32));
    buf[48] = (uint8_t)le;
    buf[49] = (uint8_t)(le >> 8);
    buf[50] = (uint8_t)lo;
    buf[51] = (uint8_t)(lo >> 8);
    memcpy(buf + PART_FIXED_SIZE, p->encoder, le);
    memcpy(buf + PART_FIXED_SIZE + le, p->options, lo);
    return n;
}

int part_chunk_decode(const uint8_t *b, size_t len, part_info *p, char *err,
                      size_t cap)
{
    size_t le, lo;
    memset(p, 0, sizeof *p);
    if (len < PART_FIXED_SIZE) {
        msg(err, cap, "part chunk: %zu bytes, at least %u", len,
            PART_FIXED_SIZE);
        return -1;
    }
    if (get32(b) != PART_CHUNK_VERSION) {
        msg(err, cap, "part chunk: part_version %u, this encoder reads %u",
            get32(b), PART_CHUNK_VERSION);
        return -1;
    }
    p->first = get32(b + 4);
    p->end = get32(b + 8);
    p->index = get32(b + 12);
    p->count = get32(b + 16);
    p->width = get32(b + 20);
    p->height = get32(b + 24);
    p->mesh_hash = get32(b + 32) | (uint64_t)get32(b + 36) << 32;
    p->texture_hash = get32(b + 40) | (uint64_t)get32(b + 44) << 32;
    le = (size_t)b[48] | (size_t)b[49] << 8;
    lo = (size_t)b[50] | (size_t)b[51] << 8;
    if (get32(b + 28) != 0) {
        msg(err, cap, "part chunk: reserved field not 0");
        return -1;
    }
    if (le > PART_TEXT_MAX || lo > PART_TEXT_MAX ||
        PART_FIXED_SIZE + le + lo != len) {
        msg(err, cap, "part chunk: encoder_length %zu and options_length %zu "
                      "do not fill its %zu bytes", le, lo, len);
        return -1;
    }
    if (p->first >= p->end) {
        msg(err, cap, "part chunk: camera_first %u not below camera_end %u",
            p->first, p->end);
        return -1;
    }
    if (p->index == PART_NO_INDEX ? p->count != 0
                                  : (p->count < 1 || p->index >= p->count)) {
        msg(err, cap, "part chunk: part_index %u of part_count %u", p->index,
            p->count);
        return -1;
    }
    memcpy(p->encoder, b + PART_FIXED_SIZE, le);
    memcpy(p->options, b + PART_FIXED_SIZE + le, lo);
    return 0;
}

/* The first space-separated word where the option strings differ. */
static void first_option(const char *a, const char *b, char *out, size_t cap)
{
    size_t i = 0, s = 0, e;
    while (a[i] && a[i] == b[i]) {
        if (a[i] == ' ')
            s = i + 1;
        i++;
    }
    for (e = s; a[e] && a[e] != ' '; e++)
        ;
    snprintf(out, cap, "%.*s", (int)(e - s), a + s);
    for (e = s; b[e] && b[e] != ' '; e++)
        ;
    snprintf(out + strlen(out), cap - strlen(out), "' against '%.*s",
             (int)(e - s), b + s);
}

int part_info_differs(const part_info *a, const part_info *b, char *what,
                      size_t cap)
{
    char o[600];
    if (strcmp(a->encoder, b->encoder)) {
        msg(what, cap, "encoder version: '%s' against '%s'", a->encoder,
            b->encoder);
        return 1;
    }
    if (a->mesh_hash != b->mesh_hash) {
        msg(what, cap, "mesh: hash %016" PRIx64 " against %016" PRIx64,
            a->mesh_hash, b->mesh_hash);
        return 1;
    }
    if (a->texture_hash != b->texture_hash) {
        msg(what, cap, "texture: hash %016" PRIx64 " against %016" PRIx64,
            a->texture_hash, b->texture_hash);
        return 1;
    }
    if (strcmp(a->options, b->options)) {
        first_option(a->options, b->options, o, sizeof o);
        msg(what, cap, "options: '%s'", o);
        return 1;
    }
    if (a->width != b->width || a->height != b->height) {
        msg(what, cap, "image size: %ux%u against %ux%u", a->width,
            a->height, b->width, b->height);
        return 1;
    }
    return 0;
}
