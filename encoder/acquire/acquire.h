/*
 * acquire.h - acquisition of a PTM-textured mesh as a spherical PTM light
 * field (paper §5.1, §5.3): `ptlf encode`.
 *
 * Rig (acquire_rig.h): cameras at the vertices of an icosphere (12, 42,
 * 162, 642) at distance `camera_radius` (3) from the origin, the prepared
 * mesh inside the unit sphere; parabolic images with the bounding sphere
 * at 92% of the half-width; the same lights around every camera, defined
 * in the camera frame (icosphere 12, 42, 162, or a list), so one fitting
 * set-up (ptm_relit_fit: front and back PTMs fitted together for the
 * blended, clamped model the relight evaluates, censored where the pixel
 * is black, lights with |lz| <= seam margin 0.2 also in each hemisphere
 * alone at a low weight; ptm_hemi_fit checks the light geometry) serves
 * every pixel of every camera.
 *
 * Per camera: the 3D PTM renderer (gl_ptm.h) renders the parabolic view
 * once for geometry (distance along each view ray, chromaticity) and then
 * the luminance under every light (32 per pass). Per pixel the
 * chromaticity is scaled to a peak of 255 and the luminances measured
 * against it (spec §9.4), then fitted front and back (CPU threads).
 * Background: depth 0xFFFF, every other byte 0.
 *
 * Quantisation is per camera and plane, from the camera's own coefficient
 * range (quant_choose: the smallest scale that holds the whole range), so
 * a camera's bytes are final as soon as it is fitted: its planes go to the
 * writer at once and its record (scales and biases) with them; the writer
 * writes the camera records last (writer.h). One render per camera, no
 * temporary copy of the planes; memory is that of one camera whatever the
 * count.
 *
 * With model QUAD9 (acquire_config.model, `--model quad9`) the file is
 * spec 1.1 §15's profile 3 instead: per camera also the normal and
 * visibility passes, the QUAD9 fit on the lit samples, the horizon and
 * the bits (acquire_model.h), in the same single pass.
 *
 * A part (acquire_config.part, `ptlf encode --part K/N`): only cameras
 * first .. end-1 are rendered; the file is a container of the whole rig
 * with a `part` chunk (part_chunk.h, spec §6.6), the other cameras 1x1
 * placeholders, so that `ptlf merge` (merge.h) can check parts against
 * each other and copy their cameras into the file one run would make.
 */
#ifndef PTLF_ACQUIRE_H
#define PTLF_ACQUIRE_H

#include <stddef.h>
#include <stdint.h>

#include "acquire_rig.h"
#include "gl_ptm.h"
#include "material.h"
#include "mesh.h"
#include "ptm_fit.h"
#include "ptm_fit_relit.h"
#include "part_chunk.h"
#include "model_config.h"

#define ACQ_CAMERA_RADIUS 3.0
#define ACQ_TAU 0.15

typedef struct acquire_config {
    uint32_t cameras;  /* 12, 42, 162, 642 */
    uint32_t lights;   /* 12, 42, 162: icosphere lights (ignored with a list) */
    const double (*light_list)[3]; /* camera-frame directions, or NULL */
    uint32_t light_list_count;
    uint32_t size;     /* image width = height, 8 .. 4096 */
    int zstd_level;    /* 0 raw .. 22 (default 3) */
    int threads;       /* CPU fit threads and llvmpipe threads (>= 1) */
    /* A part of a sharded acquisition: part_end > 0 selects cameras
     * part_first .. part_end-1; part_index, part_count are K and N of
     * --part K/N (PART_NO_INDEX, 0 for a camera range). */
    uint32_t part_first, part_end, part_index, part_count;
    int resume;        /* with a part: keep a destination that already is
                          this part and verifies (acquire_stats.skipped) */
    double camera_radius;
    double tau, seam_margin;
    gl_ptm_options gl; /* shadow_size 0: the image size (256 .. 2048) */
    model_config model; /* the per-pixel model (model_config.h): paper =
                           profile 1, quad9 = profile 3 (acquire_model.h) */
    /* Called after each camera (pass 1; done cameras of the part, of
     * cameras in the part). */
    void (*progress)(void *user, int pass, uint32_t camera, uint32_t cameras);
    void *user;
    /* For the metadata. */
    const char *object;       /* e.g. the mesh file */
    const char *source;       /* mesh and texture description */
} acquire_config;

/* 12 cameras, 42 lights, 256x256, zstd 3, 1 thread, radius 3, tau 0.15,
 * seam margin 0.2, gl_ptm_options_default with shadow_size 0. */
void acquire_config_default(acquire_config *c);

typedef struct acquire_stats {
    uint32_t cameras, lights, size;
    uint64_t file_size, pixels, foreground;
    double rms_fit;    /* float fit vs renders, luminance bytes (1.0 = 255),
                          over a lattice of a quarter of the pixels */
    double rms_quant;  /* after quantisation, same unit, relight's rule */
    uint32_t clamped_planes;
    /* seconds: GL (render), CPU fit, quantisation (+ depth codes),
     * writer (zstd + pwrite), finish (records, header, fsync, rename).
     * The CPU stages of a camera run while the next camera renders, so
     * they overlap t_render. */
    double t_render, t_fit, t_quant, t_writer, t_finish, t_setup, seconds;
    double t_visibility;       /* profile 3: GL seconds of the visibility
                                  passes (part of t_render) */
    uint64_t raw_bytes;        /* bytes of planes handed to the writer */
    int skipped;               /* resume: the part existed and verified */
    char note[2048];           /* resume: why an existing destination was
                                  made again, or empty */
} acquire_stats;

/* The rig of a configuration, for the acquisition and for tests that
 * render a camera directly. */
typedef struct acq_rig {
    uint32_t camera_count, light_count, size;
    icosphere cam_sphere;
    ptlf_camera *cams;
    double (*frame)[4][3];
    double (*light)[3];   /* camera frame, from q14 */
    ptlfw_light *lght;
    ptm_hemi_fit fit;      /* geometry checks of the light set */
    ptm_relit_fit relit;   /* the fit (ptm_fit_relit.h) */
    uint16_t tau_q14;
    double tau, extent, near, far, camera_radius, object_radius;
} acq_rig;

/* The bounding radius acquire_run gives the rig for mesh m: its farthest
 * vertex from the origin, a hair larger. */
double acq_object_radius(const mesh *m);
/* The 3D PTM renderer's options acquire_run renders with: c->gl, with a
 * shadow map of the image size (256 .. 2048) where it says 0. */
gl_ptm_options acq_render_options(const acquire_config *c);

int acq_rig_init(acq_rig *r, const acquire_config *c, double object_radius,
                 char *err, size_t cap);
void acq_rig_free(acq_rig *r);
/* The parabolic view of camera c as the renderer takes it. */
void acq_rig_view(const acq_rig *r, uint32_t c, gl_view *v);
/* Light i of camera c as a world direction. */
void acq_rig_light_world(const acq_rig *r, uint32_t c, uint32_t i,
                         double w[3]);
/* A pixel's luminance under camera-frame light (lx, ly, lz) with the
 * relight's hemisphere rule (spec §9.3 in reals), clamped at 0. */
double acq_model_lum(double tau, double lx, double ly, double lz,
                     const double front[6], const double back[6]);

/* The identity of the acquisition of m, mat with c on the renderer
 * `renderer` (encoder version, hashes, options; part_chunk.h), without
 * the camera range and part numbers. */
void acq_part_identity(const mesh *m, const material *mat,
                       const acquire_config *c, const char *renderer,
                       part_info *p);

/* Acquire mesh m with material mat into path (atomically). Returns 0, or
 * -1 with a message (no file is left behind). */
int acquire_run(const mesh *m, const material *mat, const acquire_config *c,
                const char *path, acquire_stats *st, char *err, size_t cap);

#endif
