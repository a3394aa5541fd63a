/*
 * mesh.h - triangle meshes for the 3D PTM renderer and the light field
 * acquisition (paper §4, §5.1).
 *
 * Loading goes through libdraco (mesh_draco.cc, the only C++ in the
 * encoder: a thin shim with this C API): .drc, .obj, .ply (and whatever
 * else draco::ReadMeshFromFile reads). A vertex is a draco *point*, i.e. a
 * unique (position, normal, uv) corner combination, so the arrays below can
 * be handed to GL as they are.
 *
 * UV convention (a .drc does not record it, see SOURCES.md of the test
 * meshes): u runs to the right of the texture image and v UP, (0, 0) is the
 * bottom-left corner of the image (the OBJ / OpenGL convention). The PTM
 * tangent frame follows: t = dP/du is the PTM's x (lu), b = dP/dv its y
 * (lv). glTF-derived data (car.drc) has v = 0 at the top: load it with
 * flip_v (`--flip-v`), else its relief is lit mirrored in y.
 *
 * mesh_prepare() is what every user calls after loading: it refuses
 * non-finite coordinates and meshes without area, drops zero-area
 * triangles, computes smooth normals when the file has none (area-weighted
 * face normals summed over all corners that share a position, so UV seams
 * do not crease the shading), normalises the mesh into the unit sphere
 * (centre of the bounding box to the origin, farthest vertex at distance
 * 1; the transform is kept so it can be recorded), generates UVs on
 * request, and computes per-vertex tangents from the UVs.
 */
#ifndef PTLF_MESH_H
#define PTLF_MESH_H

#include <stddef.h>
#include <stdint.h>

#include "material_src.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mesh {
    uint32_t vertex_count, triangle_count;
    float (*pos)[3];   /* vertex_count */
    float (*nrm)[3];   /* vertex_count, or NULL before mesh_prepare */
    float (*uv)[2];    /* vertex_count, or NULL: the mesh has no UVs */
    float (*tan)[4];   /* tangent xyz (unit, orthogonal to nrm) and handedness
                          w = +-1 with b = w * cross(n, t); from mesh_prepare */
    uint32_t (*tri)[3];
    /* Per triangle the index of its material (material_src.h, a layer of
     * the converted material), or NULL: one material. Vertices are never
     * shared by triangles of different materials. */
    uint32_t *tri_mat;
    uint32_t material_count; /* 0 when tri_mat is NULL */
    char units[8];           /* "m" for glTF; "" when the file has none */
    /* Normalisation of mesh_prepare: p_normalised = (p_file - centre) * scale */
    double centre[3], scale;
    uint32_t dropped_triangles; /* zero-area triangles mesh_prepare removed */
    int normals_from_file, uv_from_file;
    char uv_mode[16]; /* "file", "spherical", "cylindrical", "box" */
} mesh;

/* Read a mesh with draco. Returns 0, or -1 with a message (missing file,
 * not a mesh, no triangles). Positions only are required. draco runs in a
 * child process (mesh_isolated.c): libdraco 1.5.5 reads out of bounds on
 * some malformed files, and a crash there must be an error message here. */
int mesh_read_draco(const char *path, mesh *m, char *err, size_t cap);
/* The same with the asset's materials: a .gltf or .glb is read as a glTF
 * scene (every mesh instance flattened with its node transform, positions
 * in metres, m->tri_mat per primitive's material), an .obj with its
 * usemtl names (mats->items get only names; material_mtl.c reads the MTL
 * file). mats->count is 0 when the file declares no materials. */
int mesh_read_asset(const char *path, mesh *m, material_set_src *mats,
                    char *err, size_t cap);
/* The same in this process (mesh_draco.cc), for the child; mats NULL:
 * mesh_read_draco's reading. */
int mesh_read_draco_direct(const char *path, mesh *m, material_set_src *mats,
                           char *err, size_t cap);

typedef enum mesh_uv_mode {
    MESH_UV_FILE = 0,       /* use the file's UVs; error when there are none */
    MESH_UV_SPHERICAL = 1,  /* u = longitude about +y / pi (0..2), v = latitude
                               (0 at the south pole, 1 at the north) */
    MESH_UV_CYLINDRICAL = 2,/* u as spherical, v = (y - ymin) / pi */
    MESH_UV_BOX = 3         /* per face the dominant axis plane, (c + 1) / 2 */
} mesh_uv_mode;

/* Name ("spherical", ...) to mode; -1 when unknown. */
int mesh_uv_mode_parse(const char *name);

typedef struct mesh_prepare_options {
    mesh_uv_mode uv;   /* MESH_UV_FILE unless asked to generate */
    int force_uv;      /* generate even when the file has UVs */
    int flip_v;        /* v = 1 - v for file UVs (glTF origin) */
    int normalise;     /* 1: into the unit sphere (the default) */
} mesh_prepare_options;

void mesh_prepare_defaults(mesh_prepare_options *o);

/* See the top of this file. Returns 0, or -1 with a message (and m is
 * left as it was loaded, to be freed by the caller). */
int mesh_prepare(mesh *m, const mesh_prepare_options *o, char *err,
                 size_t cap);

/* Load and prepare. */
int mesh_load(const char *path, const mesh_prepare_options *o, mesh *m,
              char *err, size_t cap);

/* Generate UVs (mesh_uv.c): replaces m->uv, splitting vertices where a
 * triangle straddles the longitude seam or a box face changes. Needs
 * normals (for box). Returns 0 or -1 with a message. */
int mesh_generate_uv(mesh *m, mesh_uv_mode mode, char *err, size_t cap);
/* Per-vertex tangents from positions, normals and UVs (mesh_uv.c). */
int mesh_compute_tangents(mesh *m, char *err, size_t cap);

/* Built-in meshes, with normals and UVs, to be passed to mesh_prepare. */
/* A torus about the y axis, ring radius 1, tube radius `tube` (0 < tube
 * < 1), seg x sides quads, u around the ring (0..u_repeat), v around the
 * tube (0..v_repeat), right-handed tangent frames. */
int mesh_builtin_torus(mesh *m, uint32_t seg, uint32_t sides, double tube,
                       double u_repeat, double v_repeat, char *err,
                       size_t cap);
/* A flat square in the plane z = 0 (normal +z) spanning [-1,1]^2 as n x n
 * quads (2 n^2 triangles), uv = ((x+1)/2, (y+1)/2). */
int mesh_builtin_quad(mesh *m, uint32_t n, char *err, size_t cap);
/* The object `ptlf encode` uses without a mesh file, prepared: a torus
 * (128 x 64 quads, tube 0.45, the texture 4 x 2 times around) tilted 30
 * degrees about x, so it shades and shadows itself from every side. */
int mesh_builtin_scene(mesh *m, char *err, size_t cap);

/* Take ownership of caller arrays is not offered: mesh_alloc makes the
 * arrays (pos, tri, and nrm/uv when asked) zeroed. */
int mesh_alloc(mesh *m, uint32_t vertices, uint32_t triangles, int normals,
               int uvs);
void mesh_free(mesh *m);

/* Closest hit of the ray o + t d (t > 0) with the prepared mesh, brute
 * force (for tests and checks, not for rendering). Returns 1 and t, or 0. */
int mesh_ray_hit(const mesh *m, const double o[3], const double d[3],
                 double *t);

#ifdef __cplusplus
}
#endif
#endif
