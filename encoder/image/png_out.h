/*
 * png_out.h - RGB images to PNG files (libpng), written atomically.
 */
#ifndef PTLF_PNG_OUT_H
#define PTLF_PNG_OUT_H

#include <stddef.h>
#include <stdint.h>

/* rgb: width*height*3 bytes, rows top first. Returns 0 or -1 with err. */
int png_write_rgb(const char *path, const uint8_t *rgb, uint32_t width,
                  uint32_t height, char *err, size_t cap);

/* A contact sheet: n tiles of tw x th RGB pixels laid out in cols columns
 * with a gap of `gap` pixels of colour bg. Returns a malloc'd image and its
 * size, or NULL. */
uint8_t *contact_sheet(const uint8_t *const *tiles, uint32_t n, uint32_t tw,
                       uint32_t th, uint32_t cols, uint32_t gap, uint8_t bg,
                       uint32_t *width, uint32_t *height);

/* Columns for a sheet of n tiles: the smallest divisor of n from sqrt(n)
 * up to 2 sqrt(n) (no empty slots), else ceil(sqrt(n)). */
uint32_t contact_sheet_columns(uint32_t n);

#endif
