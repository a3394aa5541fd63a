/*
 * gl_ptm_light.c - the 3D PTM renderer's lighting (gl_ptm.h): shadow maps
 * in an atlas, the deferred lighting passes over the G-buffer, and the
 * luminance and colour read-backs.
 */
#define _POSIX_C_SOURCE 200809L
#include "gl_ptm_internal.h"
#include "vec3.h"
#include "diag.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* World -> shadow texture coordinates for a light towards l. */
static void shadow_matrix(const gl_ptm *r, const double l[3], float tex[16],
                          float ndc[16])
{
    double z[3] = {l[0], l[1], l[2]}, x[3], y[3], up[3] = {0, 1, 0};
    double R = r->radius * 1.02 + 1e-6;
    int k;
    normalize3(z);
    if (fabs(z[1]) > 0.9) {
        up[1] = 0;
        up[0] = 1;
    }
    cross3(up, z, x);
    normalize3(x);
    cross3(z, x, y);
    memset(ndc, 0, 16 * sizeof *ndc);
    for (k = 0; k < 3; k++) {
        ndc[k * 4 + 0] = (float)(x[k] / R);
        ndc[k * 4 + 1] = (float)(y[k] / R);
        ndc[k * 4 + 2] = (float)(-z[k] / R);
    }
    ndc[15] = 1;
    for (k = 0; k < 16; k++)
        tex[k] = ndc[k];
    for (k = 0; k < 3; k++) { /* 0.5 * ndc + 0.5 */
        tex[k * 4 + 0] = 0.5f * ndc[k * 4 + 0];
        tex[k * 4 + 1] = 0.5f * ndc[k * 4 + 1];
        tex[k * 4 + 2] = 0.5f * ndc[k * 4 + 2];
    }
    tex[12] = tex[13] = tex[14] = 0.5f;
}

/* A depth atlas with room for n shadow maps: cols x rows tiles of
 * shadow_size, at most 16384 texels a side. One framebuffer and one clear
 * for a whole batch let llvmpipe bin all the maps' draws as one scene;
 * a layered texture, re-attached per light, was about 3x slower. */
static int ensure_atlas(gl_ptm *r, uint32_t n, char *err, size_t cap)
{
    uint32_t S = r->opt.shadow_size, cols, rows;
    cols = n < 8 ? n : 8;
    if (cols * S > 16384)
        cols = 16384 / S;
    rows = (n + cols - 1) / cols;
    if (r->atlas_cols && r->atlas_cols * r->atlas_rows >= n)
        return 0;
    if (rows * S > 16384) {
        msg(err, cap, "internal: shadow atlas too large");
        return -1;
    }
    if (r->shadow_tex)
        glDeleteTextures(1, &r->shadow_tex);
    glGenTextures(1, &r->shadow_tex);
    glBindTexture(GL_TEXTURE_2D, r->shadow_tex);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT32F, (GLsizei)(cols * S),
                   (GLsizei)(rows * S));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE,
                    GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glBindFramebuffer(GL_FRAMEBUFFER, r->shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D,
                           r->shadow_tex, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        msg(err, cap, "shadow framebuffer incomplete");
        return -1;
    }
    r->atlas_cols = cols;
    r->atlas_rows = rows;
    return gl_check("shadow atlas", err, cap);
}

/* Shadow maps for n <= r->batch lights and the lighting pass; vis: the
 * visibility pass instead (colour 0); reuse: the atlas already holds
 * these lights' maps (the pass just before had the same lights). */
static int light_pass(gl_ptm *r, const double (*light)[3], uint32_t n,
                      int colour, int vis, int reuse, char *err, size_t cap)
{
    float smat[GL_PTM_BATCH][16], lv[GL_PTM_BATCH][3];
    double texel = 2 * (r->radius * 1.02) / r->opt.shadow_size;
    double tprof = now();
    uint32_t i;
    int variant = colour ? 0 : (int)(n + 3) / 4;
    GLuint p, *prog = vis ? r->prog_vis : r->prog_light;
    if (!prog[variant]) {
        char src[16384], sub[2048];
        gl_ptm_light_source(variant, r->opt.shadows, r->spec_on, vis, src,
                            sizeof src);
        prog[variant] =
            gl_program(r->layered ? gl_ptm_src.hdr_layers : gl_ptm_src.hdr,
                       gl_ptm_src.vs_full, NULL, NULL, NULL,
                       src, sub, sizeof sub);
        if (!prog[variant]) {
            msg(err, cap, "%s", sub);
            return -1;
        }
    }
    p = prog[variant];
    if (r->opt.shadows && !reuse) {
        if (ensure_atlas(r, n, err, cap) != 0)
            return -1;
        glBindFramebuffer(GL_FRAMEBUFFER, r->shadow_fbo);
        glDisable(GL_SCISSOR_TEST);
        glClearDepth(1.0);
        glClear(GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(2.0f, 4.0f);
        glUseProgram(r->prog_shadow);
        glBindVertexArray(r->vao);
    }
    for (i = 0; i < n; i++) {
        float ndc[16];
        double l[3] = {light[i][0], light[i][1], light[i][2]};
        uint32_t tx = r->opt.shadows ? i % r->atlas_cols : 0,
                 ty = r->opt.shadows ? i / r->atlas_cols : 0;
        normalize3(l);
        shadow_matrix(r, l, smat[i], ndc);
        if (r->opt.shadows) {
            /* texture coordinates of tile (tx, ty) of the atlas */
            double sx = 1.0 / r->atlas_cols, sy = 1.0 / r->atlas_rows;
            int k;
            for (k = 0; k < 4; k++) {
                smat[i][k * 4 + 0] = (float)(smat[i][k * 4 + 0] * sx);
                smat[i][k * 4 + 1] = (float)(smat[i][k * 4 + 1] * sy);
            }
            smat[i][12] += (float)(tx * sx);
            smat[i][13] += (float)(ty * sy);
        }
        lv[i][0] = (float)l[0];
        lv[i][1] = (float)l[1];
        lv[i][2] = (float)l[2];
        if (r->opt.shadows && !reuse) {
            glUniformMatrix4fv(glGetUniformLocation(r->prog_shadow, "u_mvp"), 1,
                               GL_FALSE, ndc);
            glViewport((GLint)(tx * r->opt.shadow_size),
                       (GLint)(ty * r->opt.shadow_size),
                       (GLsizei)r->opt.shadow_size, (GLsizei)r->opt.shadow_size);
            glDrawElements(GL_TRIANGLES, r->index_count, GL_UNSIGNED_INT, 0);
        }
    }
    if (r->opt.shadows && !reuse)
        glDisable(GL_POLYGON_OFFSET_FILL);
    if (getenv("PTLF_GL_PROFILE")) {
        glFinish();
        fprintf(stderr, "shadow maps %u: %.3f\n", n, now() - tprof);
        tprof = now();
    }
    gl_ptm_set_view_uniforms(r, p);
    glUniform1i(glGetUniformLocation(p, "u_nl"), (GLint)n);
    glUniform3fv(glGetUniformLocation(p, "u_light"), (GLsizei)n, &lv[0][0]);
    glUniformMatrix4fv(glGetUniformLocation(p, "u_smat"), (GLsizei)n, GL_FALSE,
                       &smat[0][0]);
    glUniform1f(glGetUniformLocation(p, "u_exp"), (float)r->opt.exponent);
    glUniform1f(glGetUniformLocation(p, "u_fade"), (float)r->opt.horizon_fade);
    glUniform1f(glGetUniformLocation(p, "u_offset"), (float)(1.5 * texel));
    glUniform1f(glGetUniformLocation(p, "u_bias"),
                (float)(0.5 * texel / (2 * r->radius * 1.02)));
    for (i = 0; i < GBUF; i++) {
        char name[8];
        snprintf(name, sizeof name, "u_g%u", i);
        glActiveTexture(GL_TEXTURE0 + i);
        glBindTexture(GL_TEXTURE_2D, r->gtex[i]);
        glUniform1i(glGetUniformLocation(p, name), (GLint)i);
    }
    glActiveTexture(GL_TEXTURE0 + GBUF);
    glBindTexture(GL_TEXTURE_2D, r->shadow_tex);
    glUniform1i(glGetUniformLocation(p, "u_shadow"), GBUF);
    glBindFramebuffer(GL_FRAMEBUFFER, r->lfbo);
    {
        static const GLenum bufs[8] = {
            GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
            GL_COLOR_ATTACHMENT3, GL_COLOR_ATTACHMENT4, GL_COLOR_ATTACHMENT5,
            GL_COLOR_ATTACHMENT6, GL_COLOR_ATTACHMENT7};
        glDrawBuffers(variant ? variant : 1, bufs);
    }
    glViewport(0, 0, (GLsizei)r->w, (GLsizei)r->h);
    {
        static const float zero[4] = {0, 0, 0, 0};
        for (i = 0; i < (uint32_t)(variant ? variant : 1); i++)
            glClearBufferfv(GL_COLOR, (GLint)i, zero);
    }
    /* the full-screen triangle lies at depth 1: it passes only where the
     * geometry pass stored a nearer surface */
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GREATER);
    glDepthMask(GL_FALSE);
    glBindVertexArray(r->empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glBindVertexArray(0);
    if (getenv("PTLF_GL_PROFILE")) {
        glFinish();
        fprintf(stderr, "lighting %u: %.3f\n", n, now() - tprof);
    }
    return gl_check("lighting pass", err, cap);
}

/* Read the n <= 32 planes of the last pass into out (light-major). */
static void read_planes(gl_ptm *r, uint32_t n, float *out)
{
    size_t px = (size_t)r->w * r->h;
    uint32_t i, c;
    for (i = 0; i < (n + 3) / 4; i++) {
        gl_ptm_read_att(r, r->lfbo, (int)i);
        for (c = 0; c < 4 && 4 * i + c < n; c++)
            gl_ptm_deinterleave(r, (int)c, out + (size_t)(4 * i + c) * px);
    }
}

/* Luminance (lum) and/or visibility (vis) planes; with both, each batch's
 * shadow maps serve both passes. */
static int passes(gl_ptm *r, const double (*light)[3], uint32_t n,
                  float *lum, float *vis, char *err, size_t cap)
{
    uint32_t b;
    size_t px;
    double t0 = now();
    if (!r->have_view) {
        msg(err, cap, "internal: no view");
        return -1;
    }
    px = (size_t)r->w * r->h;
    for (b = 0; b < n; b += r->batch) {
        uint32_t m = n - b < r->batch ? n - b : r->batch;
        if (lum) {
            if (light_pass(r, light + b, m, 0, 0, 0, err, cap) != 0)
                return -1;
            read_planes(r, m, lum + (size_t)b * px);
        }
        if (vis) {
            if (light_pass(r, light + b, m, 0, 1, lum != NULL, err, cap) != 0)
                return -1;
            read_planes(r, m, vis + (size_t)b * px);
        }
    }
    r->seconds += now() - t0;
    return gl_check("luminance readback", err, cap);
}

int gl_ptm_luminance(gl_ptm *r, const double (*light)[3], uint32_t n,
                     float *lum, char *err, size_t cap)
{
    return passes(r, light, n, lum, NULL, err, cap);
}

int gl_ptm_luminance_visibility(gl_ptm *r, const double (*light)[3],
                                uint32_t n, float *lum, float *vis, char *err,
                                size_t cap)
{
    return passes(r, light, n, lum, vis, err, cap);
}

int gl_ptm_visibility(gl_ptm *r, const double (*dir)[3], uint32_t n,
                      float *vis, char *err, size_t cap)
{
    return passes(r, dir, n, NULL, vis, err, cap);
}

int gl_ptm_colour(gl_ptm *r, const double light[3], float *rgb, char *err,
                  size_t cap)
{
    uint32_t x, y;
    double t0 = now();
    if (!r->have_view) {
        msg(err, cap, "internal: no view");
        return -1;
    }
    if (light_pass(r, (const double(*)[3])light, 1, 1, 0, 0, err, cap) != 0)
        return -1;
    gl_ptm_read_att(r, r->lfbo, 0);
    for (y = 0; y < r->h; y++)
        for (x = 0; x < r->w; x++) {
            const float *s = r->readbuf + 4 * ((size_t)(r->h - 1 - y) * r->w + x);
            float *d = rgb + 3 * ((size_t)y * r->w + x);
            d[0] = s[0];
            d[1] = s[1];
            d[2] = s[2];
        }
    r->seconds += now() - t0;
    return gl_check("colour readback", err, cap);
}

double gl_ptm_seconds(const gl_ptm *r) { return r->seconds; }
