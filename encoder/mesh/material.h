/*
 * material.h - the 2D PTM texture a mesh is rendered with (paper §4): any
 * HP .ptm the importer reads, a .ptlf PTM_2D container, or the built-in
 * procedural meso-structure (material_procedural.c).
 *
 * Units are ptlf's (spec §9.4): luminance 1.0 shows the chromaticity
 * unchanged, colour = L * chroma, chroma in 0..1 (the chromaticity bytes
 * over 255). Planes are stored rows top first, like the container; the GL
 * upload flips them so that v = 0 is the bottom row (mesh.h).
 *
 * The specular correction of paper §4.2 needs, per texel, the normal and
 * the Blinn-Phong weights that explain the PTM: material_estimate_specular
 * computes them once per texel on the CPU (they depend on the texel and
 * the exponent only, not on light or view):
 *   1. l_max, the light of maximum luminance, from Eq. 7 (the stationary
 *      point of the polynomial) when that is a maximum inside the unit
 *      disk, else the best point of a polar grid over the disk;
 *   2. kd and ks from Eq. 8: L_rot is the mean luminance with l_max turned
 *      by 60 degrees towards four azimuths, and kd = (L_rot / L_max) /
 *      ratio, ks = 1 - kd, where ratio is what L_rot / L_max is for a
 *      purely diffuse texel. Eq. 8 takes n.l_rot = cos 60 = 1/2, i.e.
 *      ratio = 1/2 (its text prints kd = L_rot / (2 L_max), which would
 *      even make a diffuse texel kd = 1/4); but a biquadratic fitted to a
 *      cosine gives about 0.4, so every diffuse texture would come out 20%
 *      specular. ratio is therefore measured on a Lambertian PTM fitted
 *      over the built-in texture's 49-light dome (material_lambert_ratio);
 *   3. the normal by bisection on beta in [0, alpha], alpha the angle
 *      between l_max and the halfway vector of l_max and the acquisition
 *      view (0, 0, 1): beta is the root of dL/dtheta of the model
 *      L = cos(beta) (kd + ks cos^n(alpha - beta)), i.e. the normal for
 *      which the model's maximum lies at l_max (diffuse: beta = 0, the
 *      normal is l_max; specular: beta = alpha, the normal is the halfway
 *      vector);
 *   4. an overall albedo rho so the model matches L_max at l_max.
 * The renderer then uses L = L_ptm - S(l, v_acq) + S(l, v) with
 * S(l, v) = rho ks (n.l)+ (n.h)+^n (Eq. 5, 6).
 */
#ifndef PTLF_MATERIAL_H
#define PTLF_MATERIAL_H

#include <stddef.h>
#include <stdint.h>

#include "ptm_convert.h"

typedef struct material {
    uint32_t width, height;
    float *coef;   /* 6 planes a0..a5 of width*height, rows top first */
    float *chroma; /* 3 planes R, G, B in 0..1 */
    float *spec;   /* 4 planes: normal x, y, z (texture frame), rho*ks;
                      NULL until material_estimate_specular */
    double exponent; /* the n spec was estimated for */
    char source[512]; /* where it came from, for metadata */
    /* Materials converted from an asset (material_convert.c): `layers`
     * materials of width x height each, every array above layer after
     * layer (layer L's coef at L*6*w*h, ...), spec set by the conversion
     * (not estimated) and a per-texel exponent. The mesh's tri_mat picks
     * the layer. 0 for the PTM materials above (one layer, spec estimated,
     * one exponent). */
    uint32_t layers;
    float *exp_map; /* layers planes: the §4.2 exponent per texel */
} material;

/* A ptm2d (imported .ptm or PTM_2D camera) as a material. */
int material_from_ptm2d(const ptm2d *p, material *m, char *err, size_t cap);

/* Load by content: an HP .ptm ("PTM_1." header) or a .ptlf whose profile
 * is PTM_2D. Anything else, a light-field container included, is refused
 * with a message that says what the file is. */
int material_load(const char *path, material *m, char *err, size_t cap);

/* The built-in meso-structure (material_procedural.c): see there. size is
 * the texture width and height (16 .. 2048). */
int material_procedural(uint32_t size, material *m, char *err, size_t cap);

/* The per-texel parameters of §4.2 for exponent n (1 .. 1000). */
int material_estimate_specular(material *m, double exponent, char *err,
                               size_t cap);

/* Per-texel estimate (exposed for tests): coefficients a[6] in, texture
 * frame normal n[3] and rho*ks out; kd/ks also reported when non-NULL. */
void material_specular_texel(const double a[6], double exponent, double n[3],
                             double *rho_ks, double *kd_out, double *ks_out);

/* The diffuse reference ratio of step 2 above (about 0.4). */
double material_lambert_ratio(void);
/* The 49-light dome the procedural texture and that ratio are fitted over
 * (upper hemisphere, rings at 15..75 degrees and the zenith, +z up): writes
 * 49 unit directions to l, returns 49. */
#define MATERIAL_DOME_LIGHTS 49
uint32_t material_dome(double (*l)[3]);

/* The material as a ptm2d (8-bit planes, per-plane quantisation), e.g. to
 * save the built-in texture as a PTM_2D container. */
int material_to_ptm2d(const material *m, ptm2d *out, char *err, size_t cap);

void material_free(material *m);

/* ---- material_convert.c: asset materials to 3D PTMs ---- */
#include "material_src.h"

/* Conversion settings: texture size limit, the light dome of the fit. */
typedef struct material_convert_stats {
    uint64_t texels;    /* converted (all layers) */
    double seconds;     /* decoding, resampling and fitting */
} material_convert_stats;

/* The mapping of README "Materials": glTF roughness r (perceptual) and
 * metalness m, base colour c (linear) to the §4.2 exponent, the diffuse
 * and specular luminance weights and the chroma. */
double material_exponent_of_roughness(double roughness);
void material_pbr_weights(const double c[3], double metallic, double exponent,
                          double *kd, double *ks, double chroma[3]);

/* The luminance PTM of one texel: the least-squares biquadratic over the
 * conversion's light dome of kd (n.l)+ + ks (n.l)+ (n.h0)+^e, h0 the
 * halfway vector of l and the acquisition view (0, 0, 1). */
void material_texel_ptm(const double n[3], double kd, double ks,
                        double exponent, double a[6]);

/* Every material of s as one layer of out (max_size: largest width and
 * height, larger textures are box-filtered down). Errors name the asset,
 * the material and the image. */
int material_convert(const material_set_src *s, uint32_t max_size,
                     material *out, material_convert_stats *st, char *err,
                     size_t cap);

/* The checks of a .gltf / .glb before Draco reads it (gltf_check.c):
 * extensionsRequired only of those ptlf supports (KHR_draco_mesh_compression,
 * KHR_texture_transform, KHR_mesh_quantization), external buffers present
 * and as long as declared, external images present and decodable, each
 * error naming the file and the material that uses the image. */
int gltf_check(const char *path, char *err, size_t cap);

/* MTL for an OBJ (material_mtl.c): fills s's items (which carry the names
 * draco reported) from the MTL file mtl_path. */
int material_mtl_read(const char *mtl_path, material_set_src *s, char *err,
                      size_t cap);

#endif
