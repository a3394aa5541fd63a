/*
 * image_io.h - reading capture images (PNG with libpng, JPEG with
 * libjpeg-turbo) as 8-bit RGB, rows top first.
 */
#ifndef PTLF_IMAGE_IO_H
#define PTLF_IMAGE_IO_H

#include <stddef.h>
#include <stdint.h>

typedef struct rgb_image {
    uint32_t width, height;
    uint8_t *rgb; /* width*height*3 */
} rgb_image;

/* By content (PNG or JPEG signature), not by file name, decoded as
 * image_decode below (alpha dropped; truncated data refused). Images larger
 * than max_pixels are refused. Returns 0, or -1 with a message. */
int image_read(const char *path, uint64_t max_pixels, rgb_image *img,
               char *err, size_t cap);
/* The same from encoded bytes in memory (name for messages); alpha is
 * dropped, not composited (glTF's opaque base colour). A file whose data
 * ends before the size its header declares is refused. */
int image_decode(const char *name, const uint8_t *data, size_t size,
                 uint64_t max_pixels, rgb_image *img, char *err, size_t cap);
void image_free(rgb_image *img);

#endif
