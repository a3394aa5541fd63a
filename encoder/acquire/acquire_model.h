/*
 * acquire_model.h - `ptlf encode --model quad9` (spec 1.1 §15, profile 3):
 * what acquire.c does per camera besides the profile 1 path.
 *
 * Render (the GL thread): the normal pass (gl_ptm_read_normal: the
 * shading normal, the one the renderer cuts the PTM at) and the
 * visibility passes (gl_ptm_visibility: the lighting's own shadow test,
 * one depth-only shadow map per direction) at the acquisition lights
 * (which samples are lit, and by how much: with the luminance, on the
 * same shadow maps) and at the VDIR directions
 * (the bits), both double-buffered like the luminances so the next
 * camera renders while this one is fitted. The VDIR visibilities are
 * kept as bytes (0..255): at 512x512 and 642 directions floats would
 * take 670 MB a buffer.
 *
 * CPU (the camera's job thread, rows over threads): per pixel the fit,
 * the octahedral normal and the bits (model_camera.h), then the camera's
 * quantisation and its planes to the writer.
 */
#ifndef PTLF_ACQUIRE_MODEL_H
#define PTLF_ACQUIRE_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "acquire.h"
#include "model_camera.h"
#include "writer.h"

typedef struct acq_model {
    const model_config *cfg;
    model_fit fit;
    model_vdir vdir;        /* count 0 without a visibility */
    model_camera mc;
    size_t px;
    float *nrm[2];          /* world normals, 3 planes */
    float *vis_l[2];        /* visibility at the lights, light-major */
    uint8_t *vis_d[2];      /* at the VDIR directions, direction-major */
    float *scratch;         /* one batch of direction visibilities */
    double (*dw)[3];        /* world directions of a camera */
    ptlfw_model desc;       /* for the writer */
} acq_model;

int acq_model_init(acq_model *am, const model_config *cfg, const acq_rig *r,
                   char *err, size_t cap);
void acq_model_free(acq_model *am);

/* Camera c's normal pass and the VDIR directions' visibility passes into
 * buffer b, after its geometry and gl_ptm_luminance_visibility at its
 * lights (lw, world) into vis_l[b] (the lights' shadow maps serve both).
 * *t_vis += GL seconds of the directions' passes. */
int acq_model_render(gl_ptm *g, acq_model *am, int b, const acq_rig *r,
                     uint32_t c, const double (*lw)[3], double *t_vis,
                     char *err, size_t cap);

/* Foreground pixel q of camera c (buffer b) with its luminances lum[l]
 * (lum has light_count more entries of work space). *ef += the squared
 * error of the fitted model at the lights when measure. */
void acq_model_pixel(acq_model *am, int b, const acq_rig *r, uint32_t c,
                     size_t q, double *lum, double *ef, int measure);

/* After model_camera_quantise: *eq += the squared error of the quantised
 * model at the lights of pixel q (luminances lum). */
void acq_model_measure(const acq_model *am, int b, const acq_rig *r,
                       uint32_t c, size_t q, const double *lum, double *eq);

/* After model_camera_quantise: QUAN records and planes to the writer. */
int acq_model_write(acq_model *am, ptlfw_writer *wr, uint32_t c,
                    const uint8_t *chroma, const uint16_t *depth, char *err,
                    size_t cap);

/* A camera outside the part (spec §6.6): one background pixel. */
int acq_model_placeholder(const acq_model *am, ptlfw_writer *wr, char *err,
                          size_t cap);

/* The model's luminance at camera-frame light l for coefficients a,
 * cut at normal nrm (NULL: none), times visibility v: spec §15.5 in
 * reals, clamped at 0 like the relight. */
double acq_q9_lum(const double a[MODEL_K], const double l[3],
                     const double nrm[3], double v);

#endif
