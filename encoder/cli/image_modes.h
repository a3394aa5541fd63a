/*
 * image_modes.h - `ptlf relight --mode diffuse-gain|specular|normals` on
 * profile 4 IMAGE_MODEL files (spec 1.2 §16), in floating point on top of
 * the runtime's own relight (project issue 16). Informative, like
 * runtime/relight_modes.c for profiles 1 and 2.
 *
 * Normals, for every basis: openlime's and RTIViewer's three-light
 * photometric-stereo estimate (ShaderRTI.js; RTIViewer's HSH
 * calculateNormals): the image at the lights of elevation 45 degrees and
 * azimuths 30, 150, 270 degrees, per pixel the luminance R + G + B at each,
 * n = normalize(T (y1, y2, y3)) with T the inverse of the lights' matrix.
 * The values are the runtime's §16.8 sums A / 2^F before its final clamp
 * (the weights come from ptlf_relight_prepare_camera, so nothing here
 * knows a basis), so saturated pixels keep their direction.
 * Analytic normals (image_normals_analytic): PTM6 the maximum of the
 * luminance biquadratic (RTIViewer's calculateNormal), HSH the maximum of
 * the luminance's first four terms (closed form), SH the direction of the
 * band-1 coefficients (exact for a Lambertian fit).
 */
#ifndef PTLF_IMAGE_MODES_H
#define PTLF_IMAGE_MODES_H

#include "ptlf.h"

typedef enum image_normals {
    IMAGE_NORMALS_THREE_LIGHT = 0,
    IMAGE_NORMALS_ANALYTIC = 1
} image_normals;

typedef struct image_modes {
    ptlf_decoder *dec;
    const ptlf_planes *planes;
    ptlf_model_info model;
    uint32_t width, height;
    int32_t qs[51], qo[51]; /* QLIN */
    double *normals;        /* 3 per pixel, made on first use */
    image_normals method;
    char err[256];
} image_modes;

/* NULL when the mode applies to the file's basis; else why not (a
 * sentence naming the basis). method: how normals are found. */
const char *image_modes_refusal(const ptlf_model_info *m, uint32_t mode,
                                image_normals method);

/* 0 on success; err set otherwise. */
int image_modes_init(image_modes *im, ptlf_decoder *dec,
                     const ptlf_planes *planes, image_normals method);
/* The mode's image at light l (any length, image frame) into rgb
 * (w * h * 3 bytes). */
int image_modes_render(image_modes *im, const ptlf_mode_params *mp,
                       const double l[3], uint8_t *rgb);
void image_modes_free(image_modes *im);

const char *image_basis_name(uint32_t basis);

#endif
