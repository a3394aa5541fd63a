/*
 * ptm_convert.h - between HP .ptm files and .ptlf cameras.
 *
 * A ptm2d is one camera's LRGB PTM in ptlf's terms (spec §6.1, §9): integer
 * q24 scales and biases, six planar coefficient planes and three planar
 * chromaticity planes, rows top first.
 *
 * HP's luminance runs 0..255 with colour = RGB*L/255; ptlf's runs 0..1
 * with colour = chroma*L, so scale_q24 = scale_hp * 2^24 / 255 and the bias
 * is the same integer. An LRGB file whose scales and biases fit rule C5
 * and whose biases are integers converts both ways without touching a
 * coefficient or colour byte. Others (non-integer biases, too large
 * coefficients, RGB files) are requantised, and the conversion says so.
 */
#ifndef PTLF_PTM_CONVERT_H
#define PTLF_PTM_CONVERT_H

#include <stddef.h>
#include <stdint.h>

#include "hp_ptm.h"
#include "ptlf.h"
#include "writer.h"

typedef struct ptm2d {
    ptlf_camera cam; /* width, height, front scale/bias; PLANAR */
    uint8_t *lum;    /* 6 * w * h */
    uint8_t *chroma; /* 3 * w * h */
} ptm2d;

/* note (may be NULL) receives a description of any requantisation. */
int ptm2d_from_hp(const hp_ptm *hp, ptm2d *out, char *note, size_t note_cap,
                  char *err, size_t cap);
int ptm2d_to_hp(const ptm2d *in, hp_ptm *out, char *err, size_t cap);

/* A PTM_2D container from a ptm2d (meta may be NULL). */
int ptm2d_write_ptlf(const char *path, const ptm2d *p, const ptlfw_meta *meta,
                     uint32_t meta_count, const ptlfw_options *opt, char *err,
                     size_t cap);
/* Camera `camera` of any container, front hemisphere, as a ptm2d. */
int ptm2d_read_ptlf(const char *path, uint32_t camera, ptm2d *out, char *err,
                    size_t cap);

void ptm2d_free(ptm2d *p);

#endif
