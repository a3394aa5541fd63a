/*
 * model_camera.h - one camera of a profile 3 acquisition (spec 1.1 §15):
 * its fitted coefficient planes, and the LUMQ, HNRM and VISB planes with
 * the camera's QUAN records, as `ptlf encode` (acquire.c) and `ptlf
 * synth` (synth.c) make them.
 *
 * Pixels are done by model_camera_pixel from any thread as long as no
 * two threads share a row (a VISB byte holds 8 pixels of one row); then
 * model_camera_quantise chooses the camera's nine QUAN records
 * (model_quant.h) from its foreground pixels and codes LUMQ.
 */
#ifndef PTLF_MODEL_CAMERA_H
#define PTLF_MODEL_CAMERA_H

#include <stddef.h>
#include <stdint.h>

#include "model_basis.h"
#include "model_config.h"
#include "model_fit.h"
#include "model_vdir.h"
#include "quantize.h"

typedef struct model_camera {
    const model_config *cfg;
    const model_fit *fit;
    const model_vdir *vdir; /* NULL without a visibility */
    uint32_t w, h;
    size_t px;
    float *coef;      /* MODEL_K planes of px */
    uint8_t *fg;      /* 1 for a fitted (foreground) pixel */
    uint8_t *lumq;    /* MODEL_K planes */
    uint8_t *hnrm;    /* 2 planes, or NULL */
    uint8_t *visb;    /* model_visb_size bytes, or NULL */
    size_t visb_size;
    quant_param qp[MODEL_K];
    uint64_t few_lit; /* pixels fitted on fewer than MODEL_FIT_FEW samples */
} model_camera;

int model_camera_init(model_camera *m, const model_config *cfg,
                      const model_fit *fit, const model_vdir *vdir,
                      uint32_t w, uint32_t h, char *err, size_t cap);
void model_camera_free(model_camera *m);

/* Start a camera: every pixel background (zero codes and bits). */
void model_camera_clear(model_camera *m);

/* Foreground pixel q: luminances lum[l] and visibilities vis_light[l] at
 * the fit's lights (vis_light NULL: all visible), the camera-frame unit
 * normal nrm, the visibility of VDIR direction d at vis_dir[d * stride]
 * (NULL without a visibility). Returns the lit sample count. */
int model_camera_pixel(model_camera *m, size_t q, const double *lum,
                       const float *vis_light, const double nrm[3],
                       const float *vis_dir, size_t stride);

/* Coefficient j of the fitted pixel q (before quantisation). */
static inline double model_camera_coef(const model_camera *m, size_t q, int j)
{
    return m->coef[(size_t)j * m->px + q];
}

/* The dequantised coefficients of pixel q (after model_camera_quantise). */
void model_camera_dequant(const model_camera *m, size_t q, double a[MODEL_K]);

/* QUAN records and LUMQ codes; *saturated (may be NULL) gets the planes
 * with saturated values. 0, or -1 with a message. */
int model_camera_quantise(model_camera *m, uint32_t *saturated, char *err,
                          size_t cap);

#endif
