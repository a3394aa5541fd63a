/*
 * gif_out.h - animated GIFs of RGB frames (giflib), written atomically:
 * a fixed 6x7x6 colour cube with ordered dithering, so every frame shares
 * one palette and the output is deterministic.
 */
#ifndef PTLF_GIF_OUT_H
#define PTLF_GIF_OUT_H

#include <stddef.h>
#include <stdint.h>

/* frames[i]: width*height*3 RGB bytes; delay in 1/100 s; loops forever.
 * Returns 0 or -1 with a message. */
int gif_write_animation(const char *path, const uint8_t *const *frames,
                        uint32_t n, uint32_t width, uint32_t height,
                        uint32_t delay_cs, char *err, size_t cap);

#endif
