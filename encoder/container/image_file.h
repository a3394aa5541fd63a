/*
 * image_file.h - a profile 4 IMAGE_MODEL file (spec 1.2 §16) from plain
 * arrays: the importers of .rti files and relight folders build one of
 * these from their in-memory model and call ptlf_image_write.
 */
#ifndef PTLF_IMAGE_FILE_H
#define PTLF_IMAGE_FILE_H

#include <stddef.h>
#include <stdint.h>
#include "writer.h"

typedef struct ptlf_image_src {
    uint32_t basis;      /* PTLF_BASIS_QUAD9, _PTM6, _HSH, _SH, _RBF, _BILINEAR */
    uint32_t coef_count; /* k (§16.1's table) */
    uint32_t layout;     /* PTLF_LAYOUT_LUM, _RGB, _MRGB */
    double min_lz;       /* HSH: the lowest light elevation as a z component
                          * (0..1; RTIViewer: sin 0.04); 0 otherwise */
    uint32_t width, height;
    /* Per plane p (P = k, or 3 k for RGB; then for LUM 3 more, the CHRM
     * planes R, G, B): the value of code c is scale[p] * c + offset[p]
     * (a code of 0..255, values in output units where 1.0 is full scale).
     * Stored in QLIN rounded to nearest: s = round(scale 2^24), o =
     * round(offset 2^24) (spec §16.2). */
    const double *scale, *offset;
    /* P planes of width * height codes, plane p at p * width * height,
     * rows top to bottom; RGB: R's k planes, then G's, then B's. */
    const uint8_t *planes;
    const uint8_t *chroma; /* LUM: 3 planes of CHRM codes R, G, B */
    /* The capture lights (image frame: x right, y up, z towards the
     * viewer; any length, normalised here), informative. */
    uint32_t light_count;
    const double (*lights)[3];
    /* RBF: N sample directions (normalised here) and the width sigma
     * (K = round(2^16 / sigma^2)); BILINEAR: the grid side G (N = G^2).
     * values: 3 (k + 1) N numbers, value t(p, n, c) at (p N + n) 3 + c,
     * p = 0 the mean, stored as round(t 2^20) (|t| <= 16). */
    uint32_t sample_count, grid;
    double rbf_sigma;
    const double (*samples)[3];
    const double *values;
    /* Optional META entries, and the ancillary srcf chunk (§16.9):
     * srcf_format 1 (.rti) or 2 (relight info.json), 0 for none. */
    uint32_t meta_count;
    const ptlfw_meta *meta;
    uint32_t srcf_format;
    const uint8_t *srcf;
    size_t srcf_len;
} ptlf_image_src;

/* Write src to path (atomically, as ptlfw_open). opt may be NULL (raw
 * planes). Returns 0, or -1 with the message in err. */
int ptlf_image_write(const char *path, const ptlf_image_src *src,
                     const ptlfw_options *opt, char *err, size_t err_cap);

/* The QLIN value of a real scale or offset: round(v 2^24), clamped to
 * int32 (writer checks rule Q3). */
int32_t ptlf_image_q24(double v);

#endif
