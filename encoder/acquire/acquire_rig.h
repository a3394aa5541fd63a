/*
 * acquire_rig.h - the camera and light rig of a spherical PTM light field
 * acquisition (paper §5.1) in the conventions of the container (spec §6.1,
 * §6.2, §8): camera frames, parabolic view rays, extent, depth bracket and
 * depth codes, light lists in the camera frame.
 *
 * These are the conventions `ptlf synth` (scene_builtin.c) uses too; they
 * live here, free of any renderer, so that every acquisition can share
 * them:
 *   - camera c sits at D * z_c, z_c an icosphere vertex (icosphere.h);
 *     its frame is x = unit(up x z), y = z x x with up = world +y, or
 *     world +z when |z_y| > 0.9 (spec §8.1: x right, y up, z from the
 *     object towards the camera);
 *   - positions q16, axes q30, rounded to nearest; everything downstream
 *     (view rays, light directions in the world) is computed from the
 *     stored integers, so the file says exactly what was rendered;
 *   - extent e = tan(asin(rb / D) / 2) / fill, rounded to q16: the object's
 *     bounding sphere of radius rb fills `fill` of the image half-width;
 *   - depth bracket near = floor((D - rb) q16), far = ceil((D + rb) q16):
 *     every point of the bounding sphere is within it;
 *     code = clamp(round((t - near) / (far - near) * 65534), 0, 65534);
 *   - lights: unit vectors in the camera frame, stored q14 (rounded); the
 *     fit uses the stored directions normalised again.
 */
#ifndef PTLF_ACQUIRE_RIG_H
#define PTLF_ACQUIRE_RIG_H

#include <stddef.h>
#include <stdint.h>

#include "icosphere.h"
#include "quantize.h"
#include "ptlf.h"
#include "writer.h"

#define RIG_FILL 0.92

void rig_camera_frame(const double z[3], double x[3], double y[3]);

/* Extent for a bounding radius rb seen from distance D (q16-exact). */
double rig_extent(double rb, double D, double fill);

/* The record of a parabolic camera at unit direction z, distance D, with
 * the given extent, square size and depth bracket. frame (may be NULL)
 * gets the stored centre and axes back as doubles: [0] centre, [1] x,
 * [2] y, [3] z. */
void rig_camera_record(ptlf_camera *k, const double z[3], double D,
                       double extent, uint32_t size, double near, double far,
                       double frame[4][3]);

/* Camera-frame view ray of pixel (i, j) of a parabolic camera (spec
 * §8.2). Returns 0 (and d zero) for pixels with r^2 >= 1. */
int rig_parabolic_ray(double extent, uint32_t width, uint32_t height,
                      uint32_t i, uint32_t j, double d[3]);

/* Depth bracket of a bounding sphere rb seen from D, q16-exact. */
void rig_depth_bracket(double rb, double D, double *near, double *far);
uint16_t rig_depth_code(double t, double near, double far);
double rig_depth_distance(uint16_t code, double near, double far);

/* A camera-frame direction into the world with a stored frame. */
void rig_to_world(const double frame[4][3], const double in[3],
                  double out[3]);

/* Lights: n unit camera-frame directions into q14 records (use left 0) and
 * the normalised stored directions. Returns 0, or -1 for a zero vector. */
int rig_lights_q14(const double (*in)[3], uint32_t n, ptlfw_light *rec,
                   double (*dir)[3]);

/* A light list file: one direction per line, "x y z" or "x,y,z" (any
 * length, normalised), '#' starts a comment. *dir is malloc'd. Returns the
 * count (>= 1), or -1 with a message. */
int rig_read_lights_file(const char *path, double (**dir)[3], char *err,
                         size_t cap);

/* Pixel q of a camera's planes (px pixels each), as synth and encode
 * store it: background gets zero coefficients and chroma and the depth
 * sentinel (spec §6.5); a foreground pixel's front and back coefficients
 * are quantised with qp[0..11], the decoded values left in qf, qb. */
void rig_background_pixel(uint8_t *lumf, uint8_t *lumb, uint8_t *chroma,
                          uint16_t *depth, size_t px, size_t q);
void rig_quantise_pixel(const double cf[6], const double cb[6],
                        const quant_param qp[12], uint8_t *lumf,
                        uint8_t *lumb, size_t px, size_t q, double qf[6],
                        double qb[6]);

#endif
