/*
 * model_vdir.h - the visibility directions of spec 1.1 §15.3 (VDIR) and
 * the VISB bit planes of §15.4.
 *
 * The directions are an icosphere's vertices (42, 162, 642 or 2562) taken in
 * the camera frame, like the acquisition lights, stored q14; the
 * triangles are the icosphere's (counter-clockwise from outside, checked
 * on the stored integers as rule V4 does). A camera's direction d is the
 * world direction rig_to_world(frame, dir[d]).
 *
 * Bits of directions below a pixel's horizon do not change its output
 * when the light is there (H = 0), but enter the interpolation of lights
 * just above the horizon in a triangle reaching below it, and the size
 * of the plane after zstd. MODEL_BELOW_* says what the encoder stores
 * there (chosen on bench-mesh-budget: README).
 */
#ifndef PTLF_MODEL_VDIR_H
#define PTLF_MODEL_VDIR_H

#include <stddef.h>
#include <stdint.h>

typedef enum model_below {
    MODEL_BELOW_LIT = 0,    /* 1: the interpolation is not darkened */
    MODEL_BELOW_SHADOW = 1, /* 0: fades the last triangle towards the horizon */
    MODEL_BELOW_TEST = 2    /* the shadow test's own answer */
} model_below;

typedef struct model_vdir {
    uint32_t count, tri_count;
    int16_t (*q14)[3];   /* as stored */
    double (*dir)[3];    /* the stored directions, normalised */
    uint16_t (*tri)[3];
} model_vdir;

/* count 42, 162, 642 or 2562. 0, or -1 with a message naming --vis-dirs. */
int model_vdir_init(model_vdir *v, uint32_t count, char *err, size_t cap);
void model_vdir_free(model_vdir *v);

/* Bytes of a camera's VISB plane: count * ceil(w / 8) * h. */
size_t model_visb_size(uint32_t count, uint32_t w, uint32_t h);

/* Set the bit of pixel (i, j) in plane d (the plane starts zeroed). */
void model_visb_set(uint8_t *visb, uint32_t w, uint32_t h, uint32_t d,
                    uint32_t i, uint32_t j);

/* The bit the encoder stores for a pixel with camera-frame normal nrm
 * (NULL: no horizon) and shadow-test visibility vis (0..1) of direction
 * dir: vis > 1/2 above the horizon, `below`'s choice under it. */
int model_vis_bit(const double nrm[3], const double dir[3], float vis,
                  model_below below);

#endif
