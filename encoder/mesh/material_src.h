/*
 * material_src.h - the materials an asset declares, as read from the file
 * (glTF 2.0 metallic-roughness through Draco's scene reader in
 * mesh_draco.cc, MTL for OBJ in material_mtl.c, or the --base-color and
 * --normal-map options): factors and texture images, not yet converted.
 * material_convert.c turns them into the 3D PTM the renderer draws.
 *
 * The UVs a material's textures use are already applied to the mesh: the
 * reader picks the material's UV set (TEXCOORD_n) and applies its
 * KHR_texture_transform, so every texture of a material is sampled with
 * the mesh's one UV per vertex.
 */
#ifndef PTLF_MATERIAL_SRC_H
#define PTLF_MATERIAL_SRC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One texture image: encoded bytes (PNG or JPEG) in data, or a file to
 * read (path, data NULL). name is what messages and metadata say: the
 * file name, or "ASSET#image N" for an image embedded in the asset. */
typedef struct material_image {
    char name[256];
    char path[1024];
    uint8_t *data;
    size_t size;
} material_image;

typedef struct material_src {
    char name[128];          /* the material's name in the asset */
    double base_factor[3];   /* linear RGB multiplier of the base colour */
    double metallic, roughness;
    double normal_scale;     /* glTF normalTexture.scale (1) */
    int has_base, has_normal, has_mr; /* which images are set */
    material_image base;     /* sRGB base colour */
    material_image normal;   /* tangent-space normal map (RGB = xyz) */
    material_image mr;       /* metallic-roughness: G roughness, B metal */
} material_src;

typedef struct material_set_src {
    uint32_t count;
    material_src *items;
    char origin[32];   /* "glTF", "MTL", "options" */
    char asset[256];   /* file name of the asset (or of the MTL file) */
} material_set_src;

void material_set_src_free(material_set_src *s);

/* The defaults of glTF 2.0 (white, metallic 1, roughness 1, no images). */
void material_src_default(material_src *m);

#ifdef __cplusplus
}
#endif
#endif
