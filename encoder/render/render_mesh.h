/*
 * render_mesh.h - ground-truth renders of a PTM-textured mesh (paper §4)
 * from any viewpoint and light: `ptlf render-mesh`, and the library entry
 * point later quality benchmarks call to compare novel views with.
 *
 * Coordinates are those of the prepared mesh (mesh.h): normalised into the
 * unit sphere about the origin. The camera is perspective, at `eye`,
 * looking at `target` (the origin by default) with `up` (0, 1, 0) and a
 * vertical field of view `fov_deg`; its frame follows spec §8.1 (x right,
 * y up, z from the target to the eye). The light is directional, white,
 * intensity 1, given as the world direction towards it. Pixels are
 * linear (no gamma): byte = round(255 * clamp(colour, 0, 1)), background
 * black.
 */
#ifndef PTLF_RENDER_MESH_H
#define PTLF_RENDER_MESH_H

#include <stddef.h>
#include <stdint.h>

#include "gl_context.h"
#include "gl_ptm.h"
#include "material.h"
#include "mesh.h"

/* Where a scene comes from: a mesh file (or NULL / "builtin" for the
 * built-in torus), a texture file (NULL: the built-in brick relief of
 * builtin_texture_size texels), and how to prepare the mesh. */
typedef struct scene_source {
    const char *mesh_path;
    const char *ptm_path;
    mesh_prepare_options prep;
    uint32_t builtin_texture_size; /* default 256 */
    /* Materials (material_convert.c). A .gltf / .glb / .obj with materials
     * is drawn with its own unless ptm_path or base_color_path /
     * normal_map_path is set; those two texture a mesh as one material of
     * metallic / roughness (default 0 and 1). */
    const char *base_color_path, *normal_map_path;
    double metallic, roughness;
    uint32_t material_size;        /* largest converted texture side (1024) */
    material_convert_stats *stats; /* NULL, or filled by the conversion */
} scene_source;

void scene_source_default(scene_source *s);
/* Load mesh and material. Returns 0, or -1 with a message. The mesh keeps
 * tri_mat only when the material is an asset's (layered). */
int scene_load(const scene_source *s, mesh *m, material *mat, char *err,
               size_t cap);

typedef struct render_mesh_params {
    double eye[3], target[3], up[3];
    double fov_deg;
    uint32_t width, height;
    double light[3];
    gl_ptm_options gl;
    int threads; /* llvmpipe threads for the first context (0: default) */
    /* 1: pixels that see no surface get `background` (else black, which
     * cannot be told from a shadow); the defaults set it, with the grey
     * of `ptlf view` (VIEW_BACKGROUND_DEFAULT) */
    int has_background;
    uint8_t background[3];
} render_mesh_params;

/* eye (0, 0, 3), target 0, up (0, 1, 0), fov 40, 512x512, light (1, 1, 1),
 * background VIEW_BACKGROUND_DEFAULT grey, gl_ptm_options_default. */
void render_mesh_defaults(render_mesh_params *p);

/* A context with mesh and material uploaded, for many renders. */
typedef struct render_session {
    gl_context ctx;
    gl_ptm *gl;
} render_session;

int render_session_init(render_session *s, const mesh *m,
                        const material *mat, const gl_ptm_options *o,
                        int threads, char *err, size_t cap);
void render_session_free(render_session *s);

/* Render a view (perspective or parabolic) under a world light into
 * rgb (width*height*3 floats, linear, rows top first). */
int render_session_view(render_session *s, const gl_view *v,
                        const double light[3], float *rgb, char *err,
                        size_t cap);

/* Render p's view: rgb8 gets width*height*3 bytes (NULL: skip), rgbf the
 * float colour (NULL: skip). The one-call form of the session. */
int render_mesh(const mesh *m, const material *mat, const render_mesh_params *p,
                uint8_t *rgb8, float *rgbf, char *err, size_t cap);
int render_session_perspective(render_session *s, const render_mesh_params *p,
                               uint8_t *rgb8, float *rgbf, char *err,
                               size_t cap);

/* Float colour to bytes: round(255 * clamp(c, 0, 1)). */
void render_to_rgb8(const float *rgb, size_t pixels, uint8_t *out);

#endif
