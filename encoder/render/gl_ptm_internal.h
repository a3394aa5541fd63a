/*
 * gl_ptm_internal.h - what the 3D PTM renderer's files share (gl_ptm.c:
 * setup, views and geometry passes; gl_ptm_light.c: shadows and lighting;
 * gl_ptm_shaders.c: the GLSL). Internal to encoder/render.
 */
#ifndef PTLF_GL_PTM_INTERNAL_H
#define PTLF_GL_PTM_INTERNAL_H

#include <stddef.h>

#include "gl_context.h"
#include "gl_ptm.h"

#define GBUF 6

struct gl_ptm {
    gl_ptm_options opt;
    GLuint vao, vbo, ibo, empty_vao;
    GLsizei index_count;
    GLuint prog_persp, prog_para, prog_light[9], prog_vis[9], prog_shadow;
    GLuint tex[4];
    GLuint shadow_tex, shadow_fbo;
    uint32_t atlas_cols, atlas_rows; /* shadow atlas tiles, 0: none yet */
    uint32_t batch;                  /* lights per lighting pass */
    GLuint gfbo, gtex[GBUF], gdepth;
    GLuint lfbo, ltex[8];
    uint32_t w, h;  /* size of the G-buffer and light targets */
    int have_view;
    int spec_on;    /* the correction is on and some texel has ks > 0 */
    int layered;    /* an asset's materials: array textures (LAYERS 1) */
    gl_view view;
    double radius;  /* of the mesh about the origin */
    float *readbuf; /* 4 * w * h */
    double seconds;
};

/* The shader sources (gl_ptm_shaders.c). */
typedef struct gl_ptm_glsl {
    const char *hdr, *hdr_layers, *vs_geom, *gs_persp, *tcs_para, *tes_para, *fs_geom,
        *vs_full, *vs_shadow, *fs_shadow;
} gl_ptm_glsl;
extern const gl_ptm_glsl gl_ptm_src;

/* Fragment source of lighting variant k into buf; vis: the visibility
 * pass (the shadow test alone, gl_ptm_visibility). */
void gl_ptm_light_source(int k, int shadows, int spec, int vis, char *buf,
                         size_t cap);

/* gl_ptm.c's helpers the lighting uses: the view's uniforms of program
 * p, read attachment att of fbo into readbuf, channel c of readbuf. */
void gl_ptm_set_view_uniforms(gl_ptm *r, GLuint p);
void gl_ptm_read_att(gl_ptm *r, GLuint fbo, int att);
void gl_ptm_deinterleave(const gl_ptm *r, int c, float *out);

#endif
