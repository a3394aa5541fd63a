/*
 * gif_out.c - see gif_out.h.
 */
#include "gif_out.h"

#include <gif_lib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"

typedef struct gbuf {
    uint8_t *p;
    size_t n, cap;
    int failed;
} gbuf;

static int gif_sink(GifFileType *g, const GifByteType *data, int len)
{
    gbuf *b = g->UserData;
    if (len <= 0 || b->failed)
        return len;
    if (b->n + (size_t)len > b->cap) {
        size_t cap = b->cap * 2 + (size_t)len + 65536;
        uint8_t *q = realloc(b->p, cap);
        if (!q) {
            b->failed = 1;
            return 0;
        }
        b->p = q;
        b->cap = cap;
    }
    memcpy(b->p + b->n, data, (size_t)len);
    b->n += (size_t)len;
    return len;
}

/* 4x4 Bayer thresholds, in sixteenths. */
static const uint8_t bayer[4][4] = {
    {0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};

static uint8_t level(uint8_t v, int steps, int t)
{
    /* v in 0..255 onto 0..steps-1 with a dither threshold t/16 */
    int s = (v * (steps - 1) * 16 + t * 255 + 127) / (255 * 16);
    return (uint8_t)(s > steps - 1 ? steps - 1 : s);
}

int gif_write_animation(const char *path, const uint8_t *const *frames,
                        uint32_t n, uint32_t width, uint32_t height,
                        uint32_t delay_cs, char *err, size_t cap)
{
    GifColorType colors[256];
    ColorMapObject *map;
    GifFileType *g;
    gbuf b = {NULL, 0, 0, 0};
    GifByteType *line;
    uint32_t i, x, y;
    int e = 0, rc;
    memset(colors, 0, sizeof colors);
    for (i = 0; i < 252; i++) { /* r 6 x g 7 x b 6 */
        colors[i].Red = (GifByteType)((i / 42) * 255 / 5);
        colors[i].Green = (GifByteType)(((i / 6) % 7) * 255 / 6);
        colors[i].Blue = (GifByteType)((i % 6) * 255 / 5);
    }
    map = GifMakeMapObject(256, colors);
    g = map ? EGifOpen(&b, gif_sink, &e) : NULL;
    line = malloc(width);
    if (!g || !line || width > 65535 || height > 65535) {
        snprintf(err, cap, "cannot start GIF '%s'", path);
        GifFreeMapObject(map);
        free(line);
        if (g)
            EGifCloseFile(g, &e);
        free(b.p);
        return -1;
    }
    EGifSetGifVersion(g, true);
    rc = EGifPutScreenDesc(g, (int)width, (int)height, 8, 0, map);
    if (rc == GIF_OK) {
        /* NETSCAPE2.0: loop forever */
        unsigned char app[] = "NETSCAPE2.0", loop[3] = {1, 0, 0};
        rc = EGifPutExtensionLeader(g, APPLICATION_EXT_FUNC_CODE);
        if (rc == GIF_OK)
            rc = EGifPutExtensionBlock(g, 11, app);
        if (rc == GIF_OK)
            rc = EGifPutExtensionBlock(g, 3, loop);
        if (rc == GIF_OK)
            rc = EGifPutExtensionTrailer(g);
    }
    for (i = 0; rc == GIF_OK && i < n; i++) {
        GraphicsControlBlock gcb = {0, false, (int)delay_cs, NO_TRANSPARENT_COLOR};
        GifByteType ext[4];
        EGifGCBToExtension(&gcb, ext);
        rc = EGifPutExtension(g, GRAPHICS_EXT_FUNC_CODE, 4, ext);
        if (rc == GIF_OK)
            rc = EGifPutImageDesc(g, 0, 0, (int)width, (int)height, false, NULL);
        for (y = 0; rc == GIF_OK && y < height; y++) {
            const uint8_t *p = frames[i] + (size_t)y * width * 3;
            for (x = 0; x < width; x++) {
                int t = bayer[y & 3][x & 3];
                line[x] = (GifByteType)(level(p[3 * x], 6, t) * 42 +
                                        level(p[3 * x + 1], 7, t) * 6 +
                                        level(p[3 * x + 2], 6, t));
            }
            rc = EGifPutLine(g, line, (int)width);
        }
    }
    if (EGifCloseFile(g, &e) != GIF_OK)
        rc = GIF_ERROR;
    GifFreeMapObject(map);
    free(line);
    if (rc != GIF_OK || b.failed) {
        snprintf(err, cap, "GIF encoding failed for '%s'", path);
        free(b.p);
        return -1;
    }
    rc = atomic_file_write_all(path, b.p, b.n, err, cap);
    free(b.p);
    return rc;
}
