/*
 * view_setup.h - views in real numbers (tools, tests, benchmarks) and
 * their conversion to the runtime's integer ptlf_view; a camera relit
 * under a light in real numbers.
 */
#ifndef PTLF_VIEW_SETUP_H
#define PTLF_VIEW_SETUP_H

#include <stddef.h>
#include "ptlf.h"

/* The one default background of `ptlf view` and `ptlf render-mesh`, and
 * so of every light field view and its ground truth: dark grey, so that the
 * two compare pixel for pixel as they are, and black shadows stay apart
 * from the background. */
#define VIEW_BACKGROUND_DEFAULT 40

typedef struct view_params {
    double eye[3], target[3], up[3], light[3];
    double fov_deg;
    uint32_t width, height;
    uint8_t background[3];
} view_params;

/* eye (0, 0.4, 3.2) looking at the origin, light (0.4, 0.6, 0.7), 40
 * degrees, 256x256, background VIEW_BACKGROUND_DEFAULT grey. */
void view_params_default(view_params *v);
/* Rotate p about the y axis by angle (radians) into out. */
void view_rotate_y(const double p[3], double angle, double out[3]);
/* 0, or -1 with a message (coordinates out of the runtime's range). */
int view_to_runtime(const view_params *in, ptlf_view *out, char *err,
                    size_t cap);
/* The runtime's relight of decoded camera cam (planes pl) under the
 * camera-frame light l (any scale; rounded to q16) into rgb, RGB888 rows
 * of 3 * width bytes; has_back and tau_q14 as ptlf_relight_prepare takes
 * them. 0, or -1 when the runtime refuses. */
int view_relight_camera(const ptlf_camera *cam, const ptlf_planes *pl,
                        int has_back, uint16_t tau_q14, const double l[3],
                        uint8_t *rgb);

#endif
