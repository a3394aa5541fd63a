/*
 * bench_views.h - the novel views the view benchmarks render: eyes on a
 * sphere of radius 3 around the built-in scene (a golden-angle spiral in
 * azimuth, seven elevations), lights on another spiral, 30 degree field of
 * view. None of them is an acquisition camera or light. Shared by
 * view_quality.c (quality against ground truth) and view_speed.c (speed),
 * so that both measure the same frames.
 */
#ifndef PTLF_BENCH_VIEWS_H
#define PTLF_BENCH_VIEWS_H

#include <math.h>
#include <stdint.h>

#include "view_setup.h"

static inline void bench_view(uint32_t v, uint32_t size, view_params *vp)
{
    double az = 0.7 + 2.39996 * v, el = -0.5 + 1.0 * (v % 7) / 6,
           laz = 2.0 + 1.7 * v, lel = -0.3 + 0.9 * (v % 5) / 4;
    view_params_default(vp);
    vp->width = vp->height = size;
    vp->eye[0] = 3.0 * cos(el) * sin(az);
    vp->eye[1] = 3.0 * sin(el);
    vp->eye[2] = 3.0 * cos(el) * cos(az);
    vp->light[0] = cos(lel) * sin(laz);
    vp->light[1] = sin(lel);
    vp->light[2] = cos(lel) * cos(laz);
    vp->fov_deg = 30;
    vp->background[0] = vp->background[1] = vp->background[2] = 0;
}

#endif
