/*
 * relight_jpeg.c - see relight_jpeg.h.
 */
#include "relight_jpeg.h"
#include "diag.h"

#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jpeg_err.h"

/* Read a JPEG's header and, when rgb is given, its pixels, which must be
 * *w x *h; without rgb only the size is read into *w, *h. One function for
 * both so that libjpeg's error exit (a longjmp) always lands in the frame
 * that set it. */
static int jpeg_read(const char *name, const uint8_t *data, size_t size,
                     uint32_t *w, uint32_t *h, uint8_t *rgb, char *err,
                     size_t cap)
{
    struct jpeg_decompress_struct ci;
    jerr e;
    char text[JMSG_LENGTH_MAX];
    memset(&ci, 0, sizeof ci);
    if (size < 4 || data[0] != 0xFF || data[1] != 0xD8) {
        msg(err, cap, "%s: not a JPEG file", name);
        return -1;
    }
    ci.err = jerr_init(&e);
    if (setjmp(e.jump)) {
        (*ci.err->format_message)((j_common_ptr)&ci, text);
        msg(err, cap, "%s: corrupt JPEG: %s", name, text);
        jpeg_destroy_decompress(&ci);
        return -1;
    }
    jpeg_create_decompress(&ci);
    jpeg_mem_src(&ci, data, (unsigned long)size);
    jpeg_read_header(&ci, TRUE);
    if (!rgb) {
        *w = ci.image_width;
        *h = ci.image_height;
        jpeg_destroy_decompress(&ci);
        return 0;
    }
    if (ci.image_width != *w || ci.image_height != *h) {
        msg(err, cap, "%s: JPEG is %ux%u, info.json width/height say %ux%u",
            name, ci.image_width, ci.image_height, *w, *h);
        jpeg_destroy_decompress(&ci);
        return -1;
    }
    if (ci.num_components != 3 && ci.num_components != 1) {
        msg(err, cap, "%s: JPEG has %d components (RGB or greyscale "
                      "expected)", name, ci.num_components);
        jpeg_destroy_decompress(&ci);
        return -1;
    }
    ci.out_color_space = JCS_RGB;
    jpeg_start_decompress(&ci);
    while (ci.output_scanline < ci.output_height) {
        JSAMPROW row = rgb + (size_t)ci.output_scanline * *w * 3;
        if (jpeg_read_scanlines(&ci, &row, 1) != 1)
            break;
    }
    if (ci.output_scanline < ci.output_height) {
        msg(err, cap, "%s: JPEG data ends at row %u of %u", name,
            ci.output_scanline, *h);
        jpeg_destroy_decompress(&ci);
        return -1;
    }
    jpeg_finish_decompress(&ci);
    jpeg_destroy_decompress(&ci);
    if (e.warnings) {
        msg(err, cap, "%s: truncated or corrupt JPEG (libjpeg: %d "
                      "warning(s))", name, e.warnings);
        return -1;
    }
    return 0;
}

int relight_jpeg_decode(const char *name, const uint8_t *data, size_t size,
                        uint32_t w, uint32_t h, uint8_t *rgb, char *err,
                        size_t cap)
{
    if (!rgb) {
        msg(err, cap, "%s: no pixel buffer", name);
        return -1;
    }
    return jpeg_read(name, data, size, &w, &h, rgb, err, cap);
}

int relight_jpeg_size(const char *name, const uint8_t *data, size_t size,
                      uint32_t *w, uint32_t *h, char *err, size_t cap)
{
    return jpeg_read(name, data, size, w, h, NULL, err, cap);
}

int relight_jpeg_encode(const uint8_t *rgb, uint32_t w, uint32_t h,
                        int quality, uint8_t **out, size_t *size, char *err,
                        size_t cap)
{
    struct jpeg_compress_struct ci;
    jerr e;
    unsigned char *buf = NULL;
    unsigned long len = 0;
    char text[JMSG_LENGTH_MAX];
    int k;
    memset(&ci, 0, sizeof ci);
    *out = NULL;
    *size = 0;
    ci.err = jerr_init(&e);
    if (setjmp(e.jump)) {
        (*ci.err->format_message)((j_common_ptr)&ci, text);
        msg(err, cap, "JPEG encoder: %s", text);
        jpeg_destroy_compress(&ci);
        free(buf);
        return -1;
    }
    jpeg_create_compress(&ci);
    jpeg_mem_dest(&ci, &buf, &len);
    ci.image_width = w;
    ci.image_height = h;
    ci.input_components = 3;
    ci.in_color_space = JCS_RGB;
    jpeg_set_defaults(&ci);
    jpeg_set_quality(&ci, quality, TRUE);
    for (k = 0; k < ci.num_components; k++)
        ci.comp_info[k].h_samp_factor = ci.comp_info[k].v_samp_factor = 1;
    jpeg_start_compress(&ci, TRUE);
    while (ci.next_scanline < h) {
        JSAMPROW row = (JSAMPROW)(rgb + (size_t)ci.next_scanline * w * 3);
        jpeg_write_scanlines(&ci, &row, 1);
    }
    jpeg_finish_compress(&ci);
    jpeg_destroy_compress(&ci);
    *out = buf;
    *size = len;
    return 0;
}
