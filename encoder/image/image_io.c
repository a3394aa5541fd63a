/*
 * image_io.c - see image_io.h.
 */
#include "image_io.h"

#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jpeglib.h>

#include "jpeg_err.h"

#define IMAGE_FILE_MAX (1ul << 30) /* bytes of one encoded image file */

static int decode_png(const char *name, const uint8_t *data, size_t size,
                      uint64_t max_pixels, rgb_image *img, char *err,
                      size_t cap)
{
    png_image im;
    uint8_t *rgba;
    size_t i, px;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&im, data, size)) {
        snprintf(err, cap, "%s: PNG: %s", name, im.message);
        return -1;
    }
    if ((uint64_t)im.width * im.height > max_pixels) {
        snprintf(err, cap, "%s: %ux%u is too large", name, im.width,
                 im.height);
        png_image_free(&im);
        return -1;
    }
    im.format = PNG_FORMAT_RGBA;
    px = (size_t)im.width * im.height;
    rgba = malloc(PNG_IMAGE_SIZE(im));
    img->rgb = malloc(3 * px);
    if (!rgba || !img->rgb) {
        free(rgba);
        image_free(img);
        png_image_free(&im);
        snprintf(err, cap, "%s: out of memory", name);
        return -1;
    }
    if (!png_image_finish_read(&im, NULL, rgba, 0, NULL)) {
        snprintf(err, cap, "%s: PNG: %s (the image data does not hold the "
                           "%ux%u its header declares)", name, im.message,
                 im.width, im.height);
        free(rgba);
        image_free(img);
        png_image_free(&im);
        return -1;
    }
    for (i = 0; i < px; i++)
        memcpy(img->rgb + 3 * i, rgba + 4 * i, 3);
    free(rgba);
    img->width = im.width;
    img->height = im.height;
    return 0;
}


static int decode_jpeg(const char *name, const uint8_t *data, size_t size,
                       uint64_t max_pixels, rgb_image *img, char *err,
                       size_t cap)
{
    struct jpeg_decompress_struct ci;
    jerr e;
    char text[JMSG_LENGTH_MAX];
    memset(&ci, 0, sizeof ci);
    ci.err = jerr_init(&e);
    if (setjmp(e.jump)) {
        (*ci.err->format_message)((j_common_ptr)&ci, text);
        snprintf(err, cap, "%s: JPEG: %s", name, text);
        jpeg_destroy_decompress(&ci);
        image_free(img);
        return -1;
    }
    jpeg_create_decompress(&ci);
    jpeg_mem_src(&ci, data, (unsigned long)size);
    jpeg_read_header(&ci, TRUE);
    if ((uint64_t)ci.image_width * ci.image_height > max_pixels) {
        snprintf(err, cap, "%s: %ux%u is too large", name, ci.image_width,
                 ci.image_height);
        jpeg_destroy_decompress(&ci);
        return -1;
    }
    ci.out_color_space = JCS_RGB;
    jpeg_start_decompress(&ci);
    img->width = ci.output_width;
    img->height = ci.output_height;
    img->rgb = malloc((size_t)img->width * img->height * 3);
    if (!img->rgb) {
        snprintf(err, cap, "%s: out of memory", name);
        jpeg_destroy_decompress(&ci);
        return -1;
    }
    while (ci.output_scanline < ci.output_height) {
        JSAMPROW row = img->rgb + (size_t)ci.output_scanline * img->width * 3;
        jpeg_read_scanlines(&ci, &row, 1);
    }
    jpeg_finish_decompress(&ci);
    jpeg_destroy_decompress(&ci);
    if (e.warnings) { /* libjpeg pads a truncated file with grey */
        snprintf(err, cap, "%s: JPEG: the data ends before the %ux%u its "
                           "header declares (or is corrupt)", name,
                 img->width, img->height);
        image_free(img);
        return -1;
    }
    return 0;
}

int image_decode(const char *name, const uint8_t *data, size_t size,
                 uint64_t max_pixels, rgb_image *img, char *err, size_t cap)
{
    memset(img, 0, sizeof *img);
    if (size >= 8 && !png_sig_cmp(data, 0, 8))
        return decode_png(name, data, size, max_pixels, img, err, cap);
    if (size >= 3 && data[0] == 0xFF && data[1] == 0xD8)
        return decode_jpeg(name, data, size, max_pixels, img, err, cap);
    snprintf(err, cap, "%s: not a PNG or JPEG image", name);
    return -1;
}

/* Files are decoded from memory, by the same code as embedded images, so a
 * truncated capture photo is refused like a truncated glTF image (libjpeg
 * alone would pad it with grey). Capture images are a few MiB. */
int image_read(const char *path, uint64_t max_pixels, rgb_image *img,
               char *err, size_t cap)
{
    FILE *f = fopen(path, "rb");
    uint8_t *data = NULL;
    long size;
    int rc = -1;
    memset(img, 0, sizeof *img);
    if (!f) {
        snprintf(err, cap, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (size = ftell(f)) < 0 ||
        fseek(f, 0, SEEK_SET) != 0) {
        snprintf(err, cap, "%s: cannot read: %s", path, strerror(errno));
    } else if ((unsigned long)size > IMAGE_FILE_MAX) {
        snprintf(err, cap, "%s: %ld bytes: larger than an image file may be "
                           "(%lu)", path, size, (unsigned long)IMAGE_FILE_MAX);
    } else if (size < 8) {
        snprintf(err, cap, "%s: not a PNG or JPEG image (too short)", path);
    } else if (!(data = malloc((size_t)size))) {
        snprintf(err, cap, "%s: out of memory", path);
    } else if (fread(data, 1, (size_t)size, f) != (size_t)size) {
        snprintf(err, cap, "%s: cannot read: %s", path,
                 ferror(f) ? strerror(errno) : "shorter than its size");
    } else {
        rc = image_decode(path, data, (size_t)size, max_pixels, img, err, cap);
    }
    free(data);
    fclose(f);
    return rc;
}

void image_free(rgb_image *img)
{
    free(img->rgb);
    img->rgb = NULL;
}
