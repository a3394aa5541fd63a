/*
 * scene_builtin.h - the built-in demo scene and its acquisition as a PTM
 * light field (`ptlf synth`), from parts later work reuses: the analytic
 * object, the camera/light rig of paper §5.1, a float reference renderer
 * and the two-pass fit-quantise-write pipeline.
 *
 * The object: a sphere of radius 0.6 (world units) centred at the origin,
 * whose radius is displaced by a meso-scale relief h(n) (a sum of four
 * sine waves over the unit direction n, |h| <= 0.03), with a procedural
 * albedo (terracotta and slate blue, mixed by a smooth pattern, darkened a
 * little in the valleys). Shading for one white directional light of
 * intensity 1: Lambert (kd 0.85) plus Blinn-Phong (ks 0.25, exponent 32,
 * white, times N.L), times a self-shadowing factor from the relief's horizon: at
 * every surface point the horizon elevation is measured by marching the
 * true displaced surface along 8 azimuths up to 0.14 world units; a light
 * below the (interpolated) horizon is shadowed, with a soft edge 0.08 wide
 * in sine of elevation.
 *
 * Modelled: exact ray-surface intersection of the displaced sphere (ray
 * march then bisection, no mesh), exact normals of the displaced surface,
 * attached shadows, relief self-shadowing within 0.14 units (which on a
 * convex sphere is all the cast shadowing there is beyond the curvature),
 * depth. Not modelled: inter-reflections, ambient light, sub-surface
 * scattering, anti-aliasing (one ray through each pixel centre), and
 * relief thinner than the march step at grazing silhouettes; the colour of
 * a specular highlight is the pixel's chromaticity (PTM's LRGB model,
 * paper Eq. 2) in the container, while the reference renderer draws it
 * white.
 *
 * Acquisition (paper §5.1): cameras at the vertices of an icosphere of
 * radius 2 looking at the origin (spec §8.1), parabolic images (spec §8.2)
 * with the extent that puts the bounding sphere's silhouette at 92% of the
 * image half-width, depth bracketed by the bounding sphere (spec §8.3);
 * the same lights (icosphere vertices, q14) around every camera, in the
 * camera frame, so the fitting matrix is computed once; front and back
 * PTMs per pixel (paper §5.3), blend threshold tau 0.4, fitted together
 * for the blended and clamped model the relight evaluates
 * (ptm_fit_relit.h: censored where the pixel is black, lights of |lz| <=
 * 0.2 also in each hemisphere alone at weight 0.1).
 *
 * scene_builtin.c holds the object, synth.c the rig, the renders and the
 * acquisition.
 */
#ifndef PTLF_SCENE_BUILTIN_H
#define PTLF_SCENE_BUILTIN_H

#include <stddef.h>
#include <stdint.h>

#include "icosphere.h"
#include "ptlf.h"
#include "ptm_fit.h"
#include "ptm_fit_relit.h"
#include "writer.h"
#include "model_config.h"

/* ---- The object ---- */

#define SCENE_RADIUS 0.6
#define SCENE_RELIEF 0.03 /* max |h| */
#define SCENE_HORIZON_DIRS 8
/* the shading of scene_shade: Lambert kd + Blinn-Phong ks, exponent n */
#define SCENE_KD 0.85
#define SCENE_KS 0.25
#define SCENE_SHININESS 32.0

typedef struct scene_hit {
    double t;                          /* distance along the ray */
    double p[3];                       /* surface point (world) */
    double n0[3];                      /* radial direction p/|p| */
    double n[3];                       /* shading normal of the displaced surface */
    double e1[3], e2[3];               /* tangent frame at n0 (horizon azimuths) */
    double albedo[3];                  /* linear RGB, 0..1 */
    double horizon[SCENE_HORIZON_DIRS]; /* sin of horizon elevation per azimuth */
} scene_hit;

/* Relief height at unit direction n, and optionally its gradient in n. */
double scene_height(const double n[3], double grad[3]);
/* Radius of a sphere containing the object. */
double scene_bound_radius(void);
/* First surface point along o + t d (d unit), with normal, albedo and
 * horizon. Returns 1 on a hit, 0 when the ray misses the object. */
int scene_intersect(const double o[3], const double d[3], scene_hit *h);
/* Outgoing RGB (unclamped, white light of intensity 1) towards the unit
 * direction v (surface to viewer) for the unit light direction l (surface
 * to light), world coordinates. */
void scene_shade(const scene_hit *h, const double l[3], const double v[3],
                 double rgb[3]);
/* The self-shadowing factor scene_shade multiplies by (0..1: the relief's
 * horizon with its soft edge), at any elevation: the scene's cast-shadow
 * visibility of unit world direction l (spec 1.1 §15's VISB). */
double scene_visibility(const scene_hit *h, const double l[3]);

/* ---- The acquisition rig ---- */

typedef struct synth_config {
    uint32_t cameras;  /* 12, 42, 162, 642 */
    uint32_t lights;   /* 12, 42, 162 */
    uint32_t size;     /* image width = height, 4 .. 4096 */
    int zstd_level;    /* 0: raw planes; 1..22 */
    int threads;       /* >= 1 */
    model_config model; /* paper (profile 1) or quad9 (profile 3, one
                           pass: synth_model.c) */
    /* Called from the calling thread after each camera of each pass. */
    void (*progress)(void *user, int pass, uint32_t camera, uint32_t cameras);
    void *user;
} synth_config;

/* The defaults of `ptlf synth`: 12 cameras, 42 lights, 64x64, zstd 3, 1
 * thread, no progress. */
void synth_config_default(synth_config *c);

#define SYNTH_CAMERA_RADIUS 2.0
#define SYNTH_TAU 0.4 /* blend band |lz| < 0.4: see synth_rig_init */
#define SYNTH_FILL 0.92 /* silhouette radius over image half-width */

typedef struct synth_rig {
    synth_config cfg;
    icosphere cam_sphere, light_sphere;
    uint32_t camera_count, light_count, size;
    ptlf_camera *cams;          /* records; scales and biases filled by pass 1 */
    double (*frame)[4][3];      /* per camera: centre, x, y, z axes (world), from the records */
    double (*light)[3];         /* camera-frame unit light directions (from q14) */
    ptlfw_light *lght;          /* the LGHT records */
    uint16_t tau_q14;
    double tau;
    double extent;              /* e of spec §8.2, as stored (q16) */
    double near, far;           /* depth bracket, as stored (q16) */
    ptm_hemi_fit fit;
    ptm_relit_fit relit;        /* the fit (ptm_fit_relit.h); fit: geometry checks */
    double (*ray)[3];           /* per pixel camera-frame view ray (spec §8.2) */
    uint8_t *ray_ok;            /* 0 where r^2 >= 1: always background */
} synth_rig;

/* Build the rig of a configuration (records without scales). Returns 0 or
 * -1 with a message. */
int synth_rig_init(synth_rig *r, const synth_config *cfg, char *err,
                   size_t err_cap);
void synth_rig_free(synth_rig *r);

/* The four metadata entries of a `ptlf synth` file (spec §7: producer,
 * object, units, acquisition) into meta, the acquisition text into
 * acq[cap]: the rig and the scene, then fit (how the pixels were fitted,
 * which the paper and quad9 passes say differently). */
void synth_metadata(const synth_rig *r, const char *fit, char *acq, size_t cap,
                    ptlfw_meta meta[4]);

/* World direction of a camera-frame direction of camera c. */
void synth_camera_to_world(const synth_rig *r, uint32_t c, const double in[3],
                           double out[3]);

/* Float reference: camera c, pixel (i, j) under the camera-frame light l
 * (unit). rgb gets the rendered colour (unclamped) or 0 for background.
 * Returns 1 for a surface pixel, 0 for background. */
int synth_render_pixel(const synth_rig *r, uint32_t c, uint32_t i, uint32_t j,
                       const double l[3], double rgb[3]);
/* The same for n lights at once (one ray, n shadings): rgb[k] for l[k]. */
int synth_render_lights(const synth_rig *r, uint32_t c, uint32_t i,
                        uint32_t j, const double (*l)[3], uint32_t n,
                        double (*rgb)[3]);
/* The whole image as RGB888 (rounded, clamped) and a foreground mask. */
void synth_render_image(const synth_rig *r, uint32_t c, const double l[3],
                        uint8_t *rgb, uint8_t *mask);

/* One pixel of the acquisition: its luminance under every acquisition
 * light (lum, light_count entries; 1.0 = the chromaticity bytes unchanged),
 * the fitted front and back PTMs, the chromaticity bytes and the distance
 * along the view ray. Returns 1, or 0 for background (nothing written). */
int synth_fit_pixel(const synth_rig *r, uint32_t c, uint32_t i, uint32_t j,
                    double *lum, double front[6], double back[6],
                    uint8_t chroma[3], double *t);
/* A pixel's luminance for the camera-frame light (lx, ly, lz) under the
 * relight's hemisphere rule (spec §9.3 in real numbers, tau of the rig),
 * clamped at 0 like spec §9.4. */
double synth_model_lum(const synth_rig *r, double lx, double ly, double lz,
                       const double front[6], const double back[6]);

typedef struct synth_stats {
    uint32_t cameras, lights, size;
    uint64_t file_size;
    uint64_t pixels, foreground;
    double rms_fit;       /* float PTM fit vs rendering, luminance bytes (1.0 = 255) */
    double rms_quant;     /* quantised PTMs with the relight's hemisphere rule, same unit */
    double max_coef;      /* largest |coefficient| before quantisation */
    uint32_t clamped_planes; /* coefficient planes whose range had to be clamped (C5) */
    double seconds;
} synth_stats;

/* Acquire the light field into path (atomically, through the writer).
 * Two passes over the cameras: the first fits every camera to find each
 * plane's coefficient range (the writer needs all camera records, scales
 * included, before the first plane), the second fits again, quantises and
 * hands each camera's planes to the writer, so memory does not grow with
 * the number of cameras. Returns 0, or -1 with a message. */
int synth_run(const synth_config *cfg, const char *path, synth_stats *st,
              char *err, size_t err_cap);

/* synth_run for cfg->model QUAD9 (spec 1.1 §15): per camera and pixel the
 * luminances at the lights, the analytic normal (the horizon) and
 * scene_visibility at the lights and the VDIR directions; the fit, the
 * bits and the quantisation of model_camera.h; one pass. */
int synth_run_model(const synth_config *cfg, const char *path,
                    synth_stats *st, char *err, size_t err_cap);

/* The end of synth_run and synth_run_model: ptlfw_finish, then st's
 * sizes, fit errors and time since t0. 0, or -1 with a message. */
struct ptlfw_writer;
int synth_finish(struct ptlfw_writer *w, const synth_rig *r, uint32_t size,
                 double sum_f, double sum_q, double t0, synth_stats *st,
                 char *err, size_t cap);

/* Trace pixel q of camera c: 1 and the hit (d the world ray), or 0. */
int synth_trace(const synth_rig *r, uint32_t c, size_t q, scene_hit *h,
                double d[3]);
/* Per light the luminance reproducing rgb best as L * chroma bytes. */
void synth_project_lum(const double (*rgb)[3], uint32_t n,
                       const uint8_t ch[3], double *lum);

#endif
