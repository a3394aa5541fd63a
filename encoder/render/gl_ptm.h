/*
 * gl_ptm.h - the 3D PTM renderer (paper §4) on OpenGL 4.5 core (OSMesa):
 * a mesh textured with a 2D PTM, lit by directional white lights of
 * intensity 1, seen by a perspective or a parabolic camera (spec §8.2).
 *
 * Deferred: one geometry pass fills a G-buffer, then each lighting pass
 * evaluates up to 32 lights per pixel (eight RGBA32F targets), so an
 * acquisition rasterises the mesh once per camera whatever the light
 * count.
 *
 * Geometry pass. Every fragment intersects its own pixel's exact view ray
 * with the flat triangle it belongs to (the triangle's three vertices and
 * attributes are passed flat), so position, distance along the ray, UV,
 * normal and tangent are exact per pixel for both projections. Straight
 * triangles are curves under the parabolic mapping: that projection runs
 * through the tessellation stages, which split each edge until its chord
 * is within `tess_tolerance` pixels of the true curve (the subdivision
 * only decides which pixels a triangle covers; the values come from the
 * ray). Perspective triangles need no splitting.
 *
 * Shading of one pixel for a world light l (paper §4.1, §4.2):
 *   frame  t, b, n: the interpolated vertex normal n, the tangent made
 *          orthogonal to it, b = w n x t (mesh.h); seen from its back
 *          side (the face normal, oriented like n, points away from the
 *          viewer) n is flipped;
 *   local  l_loc = (t.l, b.l, n.l), v_loc likewise for the direction to
 *          the camera centre;
 *   PTM    L = a0 lu^2 + a1 lv^2 + a2 lu lv + a3 lu + a4 lv + a5 with
 *          (lu, lv) = l_loc.xy, the coefficients sampled trilinearly
 *          (mipmapped, GL_REPEAT, UV times uv_scale);
 *   §4.2   L += S(l_loc, v_loc) - S(l_loc, (0,0,1)) with the per-texel
 *          normal and rho*ks of material.h and exponent n (option);
 *   horizon L = max(L, 0) * clamp(lz / horizon_fade, 0, 1): the PTM only
 *          describes lights above the surface, so its luminance fades to 0
 *          over the last `horizon_fade` of lz (0.05, about 3 degrees);
 *   shadow L *= visibility from an orthographic shadow map along l
 *          (hardware 2x2 PCF, normal offset), unless shadows are off;
 *   colour = L * chroma.
 *
 * Textures: coefficients and chromaticity as RGBA32F (half floats beyond
 * 2 Mtexels, and for the §4.2 normal always), trilinear. Shadow maps: one
 * DEPTH32F atlas per lighting pass (up to 32 tiles of shadow_size), an
 * orthographic view of the object's bounding sphere along each light.
 * Setting PTLF_GL_PROFILE in the environment prints the time of the
 * shadow-map and lighting passes (with a glFinish each) to stderr.
 */
#ifndef PTLF_GL_PTM_H
#define PTLF_GL_PTM_H

#include <stddef.h>
#include <stdint.h>

#include "material.h"
#include "mesh.h"

#define GL_PTM_BATCH 32 /* lights per lighting pass */

typedef struct gl_ptm_options {
    int shadows;           /* 1 (default): macro self-shadowing */
    uint32_t shadow_size;  /* shadow map width = height (default 2048) */
    int specular;          /* 1 (default): the §4.2 correction */
    double exponent;       /* its Blinn-Phong exponent n (default 32) */
    double uv_scale;       /* texture repeats per UV unit (default 1) */
    double horizon_fade;   /* default 0.05 */
    double tess_tolerance; /* parabolic chord error in pixels (0.02) */
} gl_ptm_options;

void gl_ptm_options_default(gl_ptm_options *o);

#define GL_VIEW_PERSPECTIVE 0u
#define GL_VIEW_PARABOLIC 1u

typedef struct gl_view {
    uint32_t projection;
    double centre[3];     /* camera centre, world */
    double axis[3][3];    /* x (right), y (up), z (backwards) axes, world */
    double tan_half_fov;  /* perspective: vertical; horizontal by aspect */
    double extent;        /* parabolic e (spec §8.2) */
    double near, far;     /* distances bracketing the object */
    uint32_t width, height;
} gl_view;

/* A perspective view from eye looking at target with up (the frame rule of
 * spec §8.1: z = unit(eye - target), x = unit(up x z), y = z x x), near
 * and far bracketing a sphere of radius `radius` about the origin. */
int gl_view_look_at(gl_view *v, const double eye[3], const double target[3],
                    const double up[3], double fov_deg, uint32_t width,
                    uint32_t height, double radius);

typedef struct gl_ptm gl_ptm;

/* Upload mesh (prepared: normals, UVs, tangents) and material; a context
 * must be current. Returns NULL with a message. */
gl_ptm *gl_ptm_create(const mesh *m, const material *mat,
                      const gl_ptm_options *o, char *err, size_t cap);
void gl_ptm_destroy(gl_ptm *r);

/* The geometry pass for a view. Returns 0 or -1 with a message. */
int gl_ptm_set_view(gl_ptm *r, const gl_view *v, char *err, size_t cap);

/* After set_view: per pixel (rows top first) the distance along the view
 * ray (0: background), the chromaticity (3 planes, 0..1) and the world
 * position (3 planes); any output may be NULL. */
int gl_ptm_read_geometry(gl_ptm *r, float *dist, float *chroma, float *pos,
                         char *err, size_t cap);

/* After set_view: the shading normal of every pixel (world, unit; flipped
 * like the shading's when the surface is seen from its back side;
 * undefined where the distance is 0), 3 planes of width*height floats, rows top first. */
int gl_ptm_read_normal(gl_ptm *r, float *nrm, char *err, size_t cap);

/* Luminance (colour = L * chroma) of every pixel under each of n world
 * light directions (towards the light, unit): lum gets n planes of
 * width*height floats, rows top first, light-major. */
int gl_ptm_luminance(gl_ptm *r, const double (*light)[3], uint32_t n,
                     float *lum, char *err, size_t cap);

/* The cast-shadow visibility (0..1) of every pixel for each of n world
 * directions: the lighting's own shadow test (the same shadow maps,
 * normal offset, bias and 2x2 PCF) without the shading, at any elevation
 * (1 everywhere with shadows off; 0 on background). Planes as
 * gl_ptm_luminance's. A depth-only shadow-map pass per direction and a
 * cheap full-screen pass per 32 directions. */
int gl_ptm_visibility(gl_ptm *r, const double (*dir)[3], uint32_t n,
                      float *vis, char *err, size_t cap);

/* Both at once for the same n lights: each batch's shadow maps serve its
 * lighting and its visibility pass. */
int gl_ptm_luminance_visibility(gl_ptm *r, const double (*light)[3],
                                uint32_t n, float *lum, float *vis, char *err,
                                size_t cap);

/* Linear RGB (unclamped) under one world light: width*height*3 floats,
 * rows top first, interleaved. */
int gl_ptm_colour(gl_ptm *r, const double light[3], float *rgb, char *err,
                  size_t cap);

/* Seconds spent in GL calls so far (shadow maps, geometry, lighting,
 * readback together). */
double gl_ptm_seconds(const gl_ptm *r);

#endif
