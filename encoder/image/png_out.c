/*
 * png_out.c - see png_out.h.
 */
#include "png_out.h"

#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"

typedef struct membuf {
    uint8_t *p;
    size_t n, cap;
    int failed;
} membuf;

static void mem_write(png_structp png, png_bytep data, png_size_t len)
{
    membuf *m = png_get_io_ptr(png);
    if (m->failed)
        return;
    if (m->n + len > m->cap) {
        size_t cap = (m->cap ? m->cap * 2 : 65536) + len;
        uint8_t *q = realloc(m->p, cap);
        if (!q) {
            m->failed = 1;
            return;
        }
        m->p = q;
        m->cap = cap;
    }
    memcpy(m->p + m->n, data, len);
    m->n += len;
}

static void mem_flush(png_structp png) { (void)png; }

int png_write_rgb(const char *path, const uint8_t *rgb, uint32_t width,
                  uint32_t height, char *err, size_t cap)
{
    png_structp png;
    png_infop info;
    membuf m = {NULL, 0, 0, 0};
    uint32_t y;
    int rc;
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        snprintf(err, cap, "out of memory");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(m.p);
        snprintf(err, cap, "PNG encoding failed for '%s'", path);
        return -1;
    }
    png_set_write_fn(png, &m, mem_write, mem_flush);
    png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (y = 0; y < height; y++)
        png_write_row(png, (png_const_bytep)(rgb + (size_t)y * width * 3));
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    if (m.failed) {
        free(m.p);
        snprintf(err, cap, "out of memory");
        return -1;
    }
    rc = atomic_file_write_all(path, m.p, m.n, err, cap);
    free(m.p);
    return rc;
}

uint8_t *contact_sheet(const uint8_t *const *tiles, uint32_t n, uint32_t tw,
                       uint32_t th, uint32_t cols, uint32_t gap, uint8_t bg,
                       uint32_t *width, uint32_t *height)
{
    uint32_t rows, i, y;
    uint8_t *img;
    if (n == 0 || cols == 0)
        return NULL;
    rows = (n + cols - 1) / cols;
    *width = cols * tw + (cols + 1) * gap;
    *height = rows * th + (rows + 1) * gap;
    img = malloc((size_t)*width * *height * 3);
    if (!img)
        return NULL;
    memset(img, bg, (size_t)*width * *height * 3);
    for (i = 0; i < n; i++) {
        uint32_t x0 = gap + (i % cols) * (tw + gap);
        uint32_t y0 = gap + (i / cols) * (th + gap);
        for (y = 0; y < th; y++)
            memcpy(img + ((size_t)(y0 + y) * *width + x0) * 3,
                   tiles[i] + (size_t)y * tw * 3, (size_t)tw * 3);
    }
    return img;
}

uint32_t contact_sheet_columns(uint32_t n)
{
    uint32_t c, r = 1;
    while (r * r < n)
        r++;
    for (c = r; c <= 2 * r && c <= n; c++)
        if (n % c == 0)
            return c;
    return r ? r : 1;
}
