/*
 * relight_jpeg.h - the plane_k.jpg images of a relight folder: three
 * coefficient planes per RGB JPEG (libjpeg-turbo), rows top first.
 */
#ifndef PTLF_RELIGHT_JPEG_H
#define PTLF_RELIGHT_JPEG_H

#include <stddef.h>
#include <stdint.h>

/* Decode a JPEG that must be exactly w x h (checked before decoding) into
 * rgb (w*h*3 bytes, RGB; a greyscale JPEG gives R = G = B). A truncated or
 * corrupt stream is refused (libjpeg would pad it with grey). name is for
 * messages. 0, or -1 with a message. */
int relight_jpeg_decode(const char *name, const uint8_t *data, size_t size,
                        uint32_t w, uint32_t h, uint8_t *rgb, char *err,
                        size_t cap);

/* The size a JPEG declares, from its header alone (before anything the
 * size of the image is allocated). 0, or -1 with a message. */
int relight_jpeg_size(const char *name, const uint8_t *data, size_t size,
                      uint32_t *w, uint32_t *h, char *err, size_t cap);

/* Encode w x h RGB at quality (1..100), no chroma subsampling (4:4:4:
 * every channel is a plane of its own), into a malloc'd buffer. */
int relight_jpeg_encode(const uint8_t *rgb, uint32_t w, uint32_t h,
                        int quality, uint8_t **out, size_t *size, char *err,
                        size_t cap);

#endif
