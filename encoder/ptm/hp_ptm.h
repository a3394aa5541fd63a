/*
 * hp_ptm.h - HP Polynomial Texture Map files (.ptm, Malzbender & Gelb,
 * HPL-2001-104 v1.2): reading PTM_1.2 LRGB and RGB, PTM_1.1 LRGB,
 * PTM_FORMAT_JPEG_LRGB and JPEG_RGB; writing PTM_1.2 LRGB the way
 * RTIViewer's loader expects it.
 *
 * In memory the planes are planar and top row first (the file's rows run
 * bottom to top); the importer flips them.
 */
#ifndef PTLF_HP_PTM_H
#define PTLF_HP_PTM_H

#include <stddef.h>
#include <stdint.h>

#define HP_PTM_MAX_DIMENSION 8192u /* ptlf's limit (spec §6.1) */

typedef struct hp_ptm {
    uint32_t width, height;
    int rgb;            /* 0: LRGB, planes a0..a5, R, G, B (9);
                           1: RGB, planes a0..a5 of R, then G, then B (18) */
    char version[16];   /* "PTM_1.2" or "PTM_1.1" */
    char format[32];    /* e.g. "PTM_FORMAT_LRGB" */
    double scale[6];    /* a_k = (c_k - bias_k) * scale_k, L in 0..255 */
    double bias[6];
    uint8_t *planes;    /* (rgb ? 18 : 9) planes of width*height bytes */
} hp_ptm;

/* Parse a whole file held in memory. Returns 0, or -1 with a message. */
int hp_ptm_parse(const uint8_t *data, size_t size, hp_ptm *out, char *err,
                 size_t cap);
/* Read and parse a file. */
int hp_ptm_read(const char *path, hp_ptm *out, char *err, size_t cap);
/* Serialise as PTM_1.2 PTM_FORMAT_LRGB (the ptm must be LRGB) into a
 * malloc'd buffer. */
int hp_ptm_serialise_lrgb(const hp_ptm *p, uint8_t **data, size_t *size,
                          char *err, size_t cap);
/* Write PTM_1.2 LRGB atomically. */
int hp_ptm_write_lrgb(const char *path, const hp_ptm *p, char *err,
                      size_t cap);
void hp_ptm_free(hp_ptm *p);

#endif
