/*
 * gl_ptm.c - see gl_ptm.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "gl_ptm.h"
#include "vec3.h"
#include "diag.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "gl_ptm_internal.h"


void gl_ptm_options_default(gl_ptm_options *o)
{
    memset(o, 0, sizeof *o);
    o->shadows = 1;
    o->shadow_size = 2048;
    o->specular = 1;
    o->exponent = 32;
    o->uv_scale = 1;
    o->horizon_fade = 0.05;
    o->tess_tolerance = 0.02;
}

int gl_view_look_at(gl_view *v, const double eye[3], const double target[3],
                    const double up[3], double fov_deg, uint32_t width,
                    uint32_t height, double radius)
{
    double z[3], x[3], y[3], d;
    int k;
    memset(v, 0, sizeof *v);
    for (k = 0; k < 3; k++)
        z[k] = eye[k] - target[k];
    d = sqrt(dot3(z, z));
    if (!(d > 0) || !(fov_deg > 0 && fov_deg < 179) || !width || !height)
        return -1;
    normalize3(z);
    cross3(up, z, x);
    if (!(sqrt(dot3(x, x)) > 1e-9))
        return -1; /* up parallel to the view direction */
    normalize3(x);
    cross3(z, x, y);
    v->projection = GL_VIEW_PERSPECTIVE;
    for (k = 0; k < 3; k++) {
        v->centre[k] = eye[k];
        v->axis[0][k] = x[k];
        v->axis[1][k] = y[k];
        v->axis[2][k] = z[k];
    }
    v->tan_half_fov = tan(fov_deg * 3.14159265358979323846 / 360);
    {
        double de = sqrt(dot3(eye, eye));
        v->near = fmax(1e-3 * (de + radius), de - radius * 1.01);
        v->far = de + radius * 1.01;
    }
    v->width = width;
    v->height = height;
    return 0;
}

/* ---- Setup ---- */

static GLuint make_tex2d(GLenum ifmt, uint32_t w, uint32_t h)
{
    GLuint t;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glTexStorage2D(GL_TEXTURE_2D, 1, ifmt, (GLsizei)w, (GLsizei)h);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    return t;
}

/* Texture t of one material layer into buf, RGBA floats, rows bottom
 * first as GL has them (texture row y is material row h-1-y): 0 the
 * coefficients a0-a3; 1 a4, a5 and rho*ks; 2 the chroma; 3 the §4.2
 * normal and the per-texel exponent (0 without an exponent map). */
static void pack_texture(float *buf, int t, uint32_t w, uint32_t h,
                         const float *coef, const float *chroma,
                         const float *spec, const float *ex)
{
    size_t px = (size_t)w * h;
    uint32_t x, y;
    int k;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            size_t src = (size_t)(h - 1 - y) * w + x, dst = 4 * ((size_t)y * w + x);
            float v[4] = {0, 0, 0, 0};
            switch (t) {
            case 0:
                for (k = 0; k < 4; k++)
                    v[k] = coef[k * px + src];
                break;
            case 1:
                v[0] = coef[4 * px + src];
                v[1] = coef[5 * px + src];
                v[2] = spec[3 * px + src];
                break;
            case 2:
                for (k = 0; k < 3; k++)
                    v[k] = chroma[k * px + src];
                break;
            default:
                for (k = 0; k < 3; k++)
                    v[k] = spec[k * px + src];
                if (ex)
                    v[3] = ex[src];
            }
            memcpy(buf + dst, v, sizeof v);
        }
}

static int upload_material(gl_ptm *r, const material *mat, char *err,
                           size_t cap)
{
    uint32_t w = mat->width, h = mat->height, levels = 1, s;
    size_t px = (size_t)w * h;
    float *buf = malloc(4 * px * sizeof *buf);
    float *spec = NULL;
    int t, k;
    if (!buf) {
        msg(err, cap, "out of memory (texture upload)");
        return -1;
    }
    if (mat->spec && mat->exponent == r->opt.exponent) {
        spec = mat->spec;
    } else {
        spec = malloc(4 * px * sizeof *spec);
        if (!spec) {
            free(buf);
            msg(err, cap, "out of memory (texture upload)");
            return -1;
        }
        for (size_t i = 0; i < px; i++) {
            double a[6], n[3], rks;
            for (k = 0; k < 6; k++)
                a[k] = mat->coef[k * px + i];
            material_specular_texel(a, r->opt.exponent, n, &rks, NULL, NULL);
            for (k = 0; k < 3; k++)
                spec[k * px + i] = (float)n[k];
            spec[3 * px + i] = (float)rks;
        }
    }
    for (s = w > h ? w : h; s > 1; s >>= 1)
        levels++;
    glGenTextures(4, r->tex);
    for (t = 0; t < 4; t++) {
        pack_texture(buf, t, w, h, mat->coef, mat->chroma, spec, NULL);
        glBindTexture(GL_TEXTURE_2D, r->tex[t]);
        /* coefficients and colour in float, so that the renderer is exact
         * (the head-on tests agree to 85-99 dB), half floats (about 60 dB)
         * for textures over 2 Mtexels and for the §4.2 normal, to bound
         * the memory (56 bytes a texel in float, with mipmaps 75) */
        glTexStorage2D(GL_TEXTURE_2D, (GLsizei)levels,
                       t == 3 || px > ((size_t)1 << 21) ? GL_RGBA16F : GL_RGBA32F,
                       (GLsizei)w, (GLsizei)h);
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, (GLsizei)w, (GLsizei)h, GL_RGBA,
                        GL_FLOAT, buf);
        glGenerateMipmap(GL_TEXTURE_2D);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                        GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    }
    {
        double mx = 0;
        for (size_t i = 0; i < px; i++)
            mx = fmax(mx, spec[3 * px + i]);
        r->spec_on = r->opt.specular && mx > 1e-6;
    }
    if (spec != mat->spec)
        free(spec);
    free(buf);
    return gl_check("texture upload", err, cap);
}

/* An asset's materials: one array layer each, the §4.2 planes and the
 * per-texel exponent from the conversion (texture 3's w). */
static int upload_layers(gl_ptm *r, const material *mat, char *err, size_t cap)
{
    uint32_t w = mat->width, h = mat->height, levels = 1, s, L;
    size_t px = (size_t)w * h, i;
    float *buf = malloc(4 * px * sizeof *buf);
    double mx = 0;
    int t;
    if (!buf) {
        msg(err, cap, "out of memory (texture upload)");
        return -1;
    }
    for (s = w > h ? w : h; s > 1; s >>= 1)
        levels++;
    glGenTextures(4, r->tex);
    for (t = 0; t < 4; t++) {
        glBindTexture(GL_TEXTURE_2D_ARRAY, r->tex[t]);
        glTexStorage3D(GL_TEXTURE_2D_ARRAY, (GLsizei)levels,
                       t == 3 || px * mat->layers > ((size_t)1 << 21) ? GL_RGBA16F
                                                                      : GL_RGBA32F,
                       (GLsizei)w, (GLsizei)h, (GLsizei)mat->layers);
        for (L = 0; L < mat->layers; L++) {
            const float *coef = mat->coef + (size_t)L * 6 * px;
            const float *chroma = mat->chroma + (size_t)L * 3 * px;
            const float *spec = mat->spec + (size_t)L * 4 * px;
            const float *ex = mat->exp_map + (size_t)L * px;
            pack_texture(buf, t, w, h, coef, chroma, spec, ex);
            if (t == 1)
                for (i = 0; i < px; i++)
                    mx = fmax(mx, spec[3 * px + i]);
            glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, (GLint)L, (GLsizei)w,
                            (GLsizei)h, 1, GL_RGBA, GL_FLOAT, buf);
        }
        glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER,
                        GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
    }
    r->spec_on = r->opt.specular && mx > 1e-6;
    free(buf);
    return gl_check("texture upload", err, cap);
}

static int upload_mesh(gl_ptm *r, const mesh *m, char *err, size_t cap)
{
    const int stride = r->layered ? 13 : 12;
    float *v = malloc((size_t)m->vertex_count * (size_t)stride * sizeof *v);
    uint32_t i;
    if (!v) {
        msg(err, cap, "out of memory (mesh upload)");
        return -1;
    }
    r->radius = 0;
    for (i = 0; i < m->vertex_count; i++) {
        float *o = v + (size_t)stride * i;
        memcpy(o, m->pos[i], 3 * sizeof(float));
        memcpy(o + 3, m->nrm[i], 3 * sizeof(float));
        memcpy(o + 6, m->uv[i], 2 * sizeof(float));
        memcpy(o + 8, m->tan[i], 4 * sizeof(float));
        r->radius = fmax(r->radius, sqrt((double)o[0] * o[0] + (double)o[1] * o[1] +
                                         (double)o[2] * o[2]));
    }
    if (r->layered) /* the layer of every vertex from its triangles */
        for (i = 0; i < m->triangle_count; i++)
            for (int k = 0; k < 3; k++)
                v[(size_t)stride * m->tri[i][k] + 12] =
                    m->tri_mat ? (float)m->tri_mat[i] : 0.0f;
    glGenVertexArrays(1, &r->vao);
    glBindVertexArray(r->vao);
    glGenBuffers(1, &r->vbo);
    glBindBuffer(GL_ARRAY_BUFFER, r->vbo);
    glBufferData(GL_ARRAY_BUFFER,
                 (GLsizeiptr)((size_t)m->vertex_count * 4 * (size_t)stride), v,
                 GL_STATIC_DRAW);
    glGenBuffers(1, &r->ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, r->ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 (GLsizeiptr)((size_t)m->triangle_count * 12), m->tri,
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 4 * stride, (void *)0);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 4 * stride, (void *)12);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 4 * stride, (void *)24);
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, 4 * stride, (void *)32);
    if (r->layered) {
        glEnableVertexAttribArray(4);
        glVertexAttribPointer(4, 1, GL_FLOAT, GL_FALSE, 4 * stride, (void *)48);
    }
    glBindVertexArray(0);
    r->index_count = (GLsizei)(m->triangle_count * 3);
    free(v);
    glGenVertexArrays(1, &r->empty_vao);
    return gl_check("mesh upload", err, cap);
}

gl_ptm *gl_ptm_create(const mesh *m, const material *mat,
                      const gl_ptm_options *o, char *err, size_t cap)
{
    const gl_ptm_glsl *g = &gl_ptm_src;
    gl_ptm *r;
    char sub[2048];
    double t0 = now();
    if (!m->nrm || !m->uv || !m->tan || !m->triangle_count) {
        msg(err, cap, "internal: the mesh is not prepared");
        return NULL;
    }
    if ((uint64_t)m->triangle_count * 3 > 0x7FFFFFFF) {
        msg(err, cap, "mesh too large for one draw");
        return NULL;
    }
    r = calloc(1, sizeof *r);
    if (!r) {
        msg(err, cap, "out of memory");
        return NULL;
    }
    if (o)
        r->opt = *o;
    else
        gl_ptm_options_default(&r->opt);
    if (r->opt.shadow_size < 16 || r->opt.shadow_size > 8192) {
        msg(err, cap, "shadow map size %u: must be 16 .. 8192",
            r->opt.shadow_size);
        free(r);
        return NULL;
    }
    if (!(r->opt.horizon_fade > 0))
        r->opt.horizon_fade = 1e-6;
    if (!(r->opt.tess_tolerance > 0))
        r->opt.tess_tolerance = 0.02;
    r->layered = mat->layers > 0;
    if (r->layered && (!mat->spec || !mat->exp_map)) {
        msg(err, cap, "internal: a layered material without its §4.2 planes");
        free(r);
        return NULL;
    }
    if (r->layered && m->tri_mat && m->material_count > mat->layers) {
        msg(err, cap, "internal: the mesh has %u materials, the texture %u layers",
            m->material_count, mat->layers);
        free(r);
        return NULL;
    }
    r->prog_persp = gl_program(r->layered ? g->hdr_layers : g->hdr, g->vs_geom,
                               NULL, NULL, g->gs_persp, g->fs_geom, sub,
                               sizeof sub);
    if (r->prog_persp)
        r->prog_para = gl_program(r->layered ? g->hdr_layers : g->hdr,
                                  g->vs_geom, g->tcs_para, g->tes_para, NULL,
                                  g->fs_geom, sub, sizeof sub);
    if (r->prog_para)
        r->prog_shadow = gl_program(g->hdr, g->vs_shadow, NULL, NULL, NULL,
                                    g->fs_shadow, sub, sizeof sub);
    if (!r->prog_shadow) {
        msg(err, cap, "%s", sub);
        gl_ptm_destroy(r);
        return NULL;
    }
    if (upload_mesh(r, m, err, cap) != 0 ||
        (r->layered ? upload_layers(r, mat, err, cap)
                    : upload_material(r, mat, err, cap)) != 0) {
        gl_ptm_destroy(r);
        return NULL;
    }
    /* Shadow maps live in one atlas of tiles (see ensure_atlas). */
    {
        uint32_t fit = 16384 / r->opt.shadow_size;
        r->batch = fit * fit < GL_PTM_BATCH ? fit * fit : GL_PTM_BATCH;
        r->batch &= ~3u;
        if (!r->batch)
            r->batch = 1;
    }
    glGenFramebuffers(1, &r->shadow_fbo);
    if (gl_check("setup", err, cap) != 0) {
        gl_ptm_destroy(r);
        return NULL;
    }
    r->seconds += now() - t0;
    return r;
}

static void free_targets(gl_ptm *r)
{
    if (r->gfbo) {
        glDeleteFramebuffers(1, &r->gfbo);
        glDeleteTextures(GBUF, r->gtex);
        glDeleteRenderbuffers(1, &r->gdepth);
        glDeleteFramebuffers(1, &r->lfbo);
        glDeleteTextures(8, r->ltex);
    }
    r->gfbo = r->lfbo = r->gdepth = 0;
    memset(r->gtex, 0, sizeof r->gtex);
    memset(r->ltex, 0, sizeof r->ltex);
    free(r->readbuf);
    r->readbuf = NULL;
    r->w = r->h = 0;
}

void gl_ptm_destroy(gl_ptm *r)
{
    if (!r)
        return;
    free_targets(r);
    if (r->prog_persp)
        glDeleteProgram(r->prog_persp);
    if (r->prog_para)
        glDeleteProgram(r->prog_para);
    for (int k = 0; k < 9; k++) {
        if (r->prog_light[k])
            glDeleteProgram(r->prog_light[k]);
        if (r->prog_vis[k])
            glDeleteProgram(r->prog_vis[k]);
    }
    if (r->prog_shadow)
        glDeleteProgram(r->prog_shadow);
    if (r->tex[0])
        glDeleteTextures(4, r->tex);
    if (r->shadow_tex)
        glDeleteTextures(1, &r->shadow_tex);
    if (r->shadow_fbo)
        glDeleteFramebuffers(1, &r->shadow_fbo);
    if (r->vao)
        glDeleteVertexArrays(1, &r->vao);
    if (r->empty_vao)
        glDeleteVertexArrays(1, &r->empty_vao);
    if (r->vbo)
        glDeleteBuffers(1, &r->vbo);
    if (r->ibo)
        glDeleteBuffers(1, &r->ibo);
    free(r);
}

static int make_targets(gl_ptm *r, uint32_t w, uint32_t h, char *err,
                        size_t cap)
{
    static const GLenum bufs[8] = {
        GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
        GL_COLOR_ATTACHMENT3, GL_COLOR_ATTACHMENT4, GL_COLOR_ATTACHMENT5,
        GL_COLOR_ATTACHMENT6, GL_COLOR_ATTACHMENT7};
    int i;
    if (r->w == w && r->h == h && r->gfbo)
        return 0;
    free_targets(r);
    r->readbuf = malloc((size_t)w * h * 4 * sizeof(float));
    if (!r->readbuf) {
        msg(err, cap, "out of memory (%ux%u targets)", w, h);
        return -1;
    }
    glGenFramebuffers(1, &r->gfbo);
    glBindFramebuffer(GL_FRAMEBUFFER, r->gfbo);
    for (i = 0; i < GBUF; i++) {
        r->gtex[i] = make_tex2d(GL_RGBA32F, w, h);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + (GLenum)i,
                               GL_TEXTURE_2D, r->gtex[i], 0);
    }
    glGenRenderbuffers(1, &r->gdepth);
    glBindRenderbuffer(GL_RENDERBUFFER, r->gdepth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, (GLsizei)w,
                          (GLsizei)h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
                              GL_RENDERBUFFER, r->gdepth);
    glDrawBuffers(GBUF, bufs);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        msg(err, cap, "G-buffer framebuffer incomplete");
        return -1;
    }
    glGenFramebuffers(1, &r->lfbo);
    glBindFramebuffer(GL_FRAMEBUFFER, r->lfbo);
    for (i = 0; i < 8; i++) {
        r->ltex[i] = make_tex2d(GL_RGBA32F, w, h);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + (GLenum)i,
                               GL_TEXTURE_2D, r->ltex[i], 0);
    }
    /* The G-buffer's depth: the lighting pass runs only where a surface
     * was drawn (early depth test), since llvmpipe would otherwise shade
     * every background pixel too. */
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
                              GL_RENDERBUFFER, r->gdepth);
    glDrawBuffers(8, bufs);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        msg(err, cap, "light framebuffer incomplete");
        return -1;
    }
    r->w = w;
    r->h = h;
    return gl_check("render targets", err, cap);
}

void gl_ptm_set_view_uniforms(gl_ptm *r, GLuint p)
{
    const gl_view *v = &r->view;
    float m[16];
    int i, k;
    /* world -> camera: rows are the axes; column-major for GL */
    memset(m, 0, sizeof m);
    for (i = 0; i < 3; i++) {
        double t = 0;
        for (k = 0; k < 3; k++) {
            m[k * 4 + i] = (float)v->axis[i][k];
            t += v->axis[i][k] * v->centre[k];
        }
        m[12 + i] = (float)-t;
    }
    m[15] = 1;
    glUseProgram(p);
    glUniformMatrix4fv(glGetUniformLocation(p, "u_view"), 1, GL_FALSE, m);
    glUniform1i(glGetUniformLocation(p, "u_proj"), (GLint)v->projection);
    glUniform2f(glGetUniformLocation(p, "u_tan"),
                (float)(v->tan_half_fov * v->width / v->height),
                (float)v->tan_half_fov);
    glUniform1f(glGetUniformLocation(p, "u_extent"), (float)v->extent);
    glUniform1f(glGetUniformLocation(p, "u_near"), (float)v->near);
    glUniform1f(glGetUniformLocation(p, "u_far"), (float)v->far);
    glUniform2f(glGetUniformLocation(p, "u_size"), (float)v->width,
                (float)v->height);
    glUniform3f(glGetUniformLocation(p, "u_cam_pos"), (float)v->centre[0],
                (float)v->centre[1], (float)v->centre[2]);
}

int gl_ptm_set_view(gl_ptm *r, const gl_view *v, char *err, size_t cap)
{
    static const float zero[4] = {0, 0, 0, 0};
    GLuint p;
    int i;
    double t0 = now();
    if (!v->width || !v->height || v->width > 8192 || v->height > 8192 ||
        !(v->near > 0) || !(v->far > v->near) ||
        (v->projection == GL_VIEW_PARABOLIC && !(v->extent > 0 && v->extent <= 1)) ||
        (v->projection == GL_VIEW_PERSPECTIVE && !(v->tan_half_fov > 0))) {
        msg(err, cap, "internal: bad view");
        return -1;
    }
    if (make_targets(r, v->width, v->height, err, cap) != 0)
        return -1;
    r->view = *v;
    p = v->projection == GL_VIEW_PARABOLIC ? r->prog_para : r->prog_persp;
    gl_ptm_set_view_uniforms(r, p);
    glUniform1f(glGetUniformLocation(p, "u_uv_scale"), (float)r->opt.uv_scale);
    glUniform1f(glGetUniformLocation(p, "u_tess_tol"), (float)r->opt.tess_tolerance);
    for (i = 0; i < 4; i++) {
        char name[16];
        snprintf(name, sizeof name, "u_tex%d", i);
        glActiveTexture(GL_TEXTURE0 + (GLenum)i);
        glBindTexture(r->layered ? GL_TEXTURE_2D_ARRAY : GL_TEXTURE_2D, r->tex[i]);
        glUniform1i(glGetUniformLocation(p, name), i);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, r->gfbo);
    glViewport(0, 0, (GLsizei)v->width, (GLsizei)v->height);
    for (i = 0; i < GBUF; i++)
        glClearBufferfv(GL_COLOR, i, zero);
    glClearDepth(1.0);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glBindVertexArray(r->vao);
    if (v->projection == GL_VIEW_PARABOLIC) {
        glPatchParameteri(GL_PATCH_VERTICES, 3);
        glDrawElements(GL_PATCHES, r->index_count, GL_UNSIGNED_INT, 0);
    } else {
        glDrawElements(GL_TRIANGLES, r->index_count, GL_UNSIGNED_INT, 0);
    }
    glBindVertexArray(0);
    r->have_view = 1;
    r->seconds += now() - t0;
    return gl_check("geometry pass", err, cap);
}

/* Read target tex (RGBA32F, current read framebuffer attachment `att`)
 * into r->readbuf. */
void gl_ptm_read_att(gl_ptm *r, GLuint fbo, int att)
{
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0 + (GLenum)att);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, (GLsizei)r->w, (GLsizei)r->h, GL_RGBA, GL_FLOAT,
                 r->readbuf);
}

/* Channel c of the read buffer into plane out, rows top first. */
void gl_ptm_deinterleave(const gl_ptm *r, int c, float *out)
{
    uint32_t x, y;
    for (y = 0; y < r->h; y++) {
        const float *src = r->readbuf + 4 * (size_t)(r->h - 1 - y) * r->w + c;
        float *dst = out + (size_t)y * r->w;
        for (x = 0; x < r->w; x++)
            dst[x] = src[4 * (size_t)x];
    }
}

int gl_ptm_read_geometry(gl_ptm *r, float *dist, float *chroma, float *pos,
                         char *err, size_t cap)
{
    size_t px;
    double t0 = now();
    if (!r->have_view) {
        msg(err, cap, "internal: no view");
        return -1;
    }
    px = (size_t)r->w * r->h;
    if (dist || pos) {
        gl_ptm_read_att(r, r->gfbo, 0);
        if (dist)
            gl_ptm_deinterleave(r, 3, dist);
        if (pos) {
            gl_ptm_deinterleave(r, 0, pos);
            gl_ptm_deinterleave(r, 1, pos + px);
            gl_ptm_deinterleave(r, 2, pos + 2 * px);
        }
    }
    if (chroma) {
        gl_ptm_read_att(r, r->gfbo, 4);
        gl_ptm_deinterleave(r, 2, chroma);
        gl_ptm_deinterleave(r, 3, chroma + px);
        gl_ptm_read_att(r, r->gfbo, 5);
        gl_ptm_deinterleave(r, 0, chroma + 2 * px);
    }
    r->seconds += now() - t0;
    return gl_check("geometry readback", err, cap);
}

int gl_ptm_read_normal(gl_ptm *r, float *nrm, char *err, size_t cap)
{
    size_t px;
    double t0 = now();
    if (!r->have_view) {
        msg(err, cap, "internal: no view");
        return -1;
    }
    px = (size_t)r->w * r->h;
    gl_ptm_read_att(r, r->gfbo, 1);
    gl_ptm_deinterleave(r, 0, nrm);
    gl_ptm_deinterleave(r, 1, nrm + px);
    gl_ptm_deinterleave(r, 2, nrm + 2 * px);
    r->seconds += now() - t0;
    return gl_check("normal readback", err, cap);
}
