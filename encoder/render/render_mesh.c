/*
 * render_mesh.c - see render_mesh.h.
 */
#include "render_mesh.h"
#include "diag.h"
#include "view_setup.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void scene_source_default(scene_source *s)
{
    memset(s, 0, sizeof *s);
    mesh_prepare_defaults(&s->prep);
    s->builtin_texture_size = 256;
}

int scene_load(const scene_source *s, mesh *m, material *mat, char *err,
               size_t cap)
{
    memset(m, 0, sizeof *m);
    memset(mat, 0, sizeof *mat);
    if (!s->mesh_path || !strcmp(s->mesh_path, "builtin")) {
        if (mesh_builtin_scene(m, err, cap) != 0)
            return -1;
    } else if (mesh_load(s->mesh_path, &s->prep, m, err, cap) != 0) {
        return -1;
    }
    if (s->ptm_path) {
        if (material_load(s->ptm_path, mat, err, cap) != 0) {
            mesh_free(m);
            return -1;
        }
    } else if (material_procedural(s->builtin_texture_size ? s->builtin_texture_size
                                                           : 256,
                                   mat, err, cap) != 0) {
        mesh_free(m);
        return -1;
    }
    return 0;
}

void render_mesh_defaults(render_mesh_params *p)
{
    memset(p, 0, sizeof *p);
    p->eye[2] = 3;
    p->up[1] = 1;
    p->fov_deg = 40;
    p->width = p->height = 512;
    p->light[0] = p->light[1] = p->light[2] = 1;
    p->has_background = 1; /* the same background as `ptlf view` */
    p->background[0] = p->background[1] = p->background[2] =
        VIEW_BACKGROUND_DEFAULT;
    gl_ptm_options_default(&p->gl);
}

int render_session_init(render_session *s, const mesh *m,
                        const material *mat, const gl_ptm_options *o,
                        int threads, char *err, size_t cap)
{
    memset(s, 0, sizeof *s);
    if (gl_context_init(&s->ctx, threads, err, cap) != 0)
        return -1;
    s->gl = gl_ptm_create(m, mat, o, err, cap);
    if (!s->gl) {
        gl_context_free(&s->ctx);
        return -1;
    }
    return 0;
}

void render_session_free(render_session *s)
{
    if (s->gl)
        gl_ptm_destroy(s->gl);
    s->gl = NULL;
    gl_context_free(&s->ctx);
}

int render_session_view(render_session *s, const gl_view *v,
                        const double light[3], float *rgb, char *err,
                        size_t cap)
{
    double l = sqrt(light[0] * light[0] + light[1] * light[1] +
                    light[2] * light[2]);
    if (!(l > 0) || !isfinite(l)) {
        msg(err, cap, "the light direction must be a non-zero vector");
        return -1;
    }
    if (gl_ptm_set_view(s->gl, v, err, cap) != 0)
        return -1;
    return gl_ptm_colour(s->gl, light, rgb, err, cap);
}

void render_to_rgb8(const float *rgb, size_t pixels, uint8_t *out)
{
    size_t i;
    for (i = 0; i < 3 * pixels; i++) {
        double v = floor(rgb[i] * 255.0 + 0.5);
        out[i] = (uint8_t)(v < 0 || v != v ? 0 : (v > 255 ? 255 : v));
    }
}

int render_session_perspective(render_session *s, const render_mesh_params *p,
                               uint8_t *rgb8, float *rgbf, char *err,
                               size_t cap)
{
    gl_view v;
    float *buf = rgbf;
    size_t px = (size_t)p->width * p->height;
    int rc;
    if (!p->width || !p->height || p->width > 8192 || p->height > 8192) {
        msg(err, cap, "image size %ux%u: must be 1..8192 each", p->width,
            p->height);
        return -1;
    }
    if (gl_view_look_at(&v, p->eye, p->target, p->up, p->fov_deg, p->width,
                        p->height, 1.0) != 0) {
        msg(err, cap, "bad camera: the eye must differ from the target, the "
                      "up vector must not be parallel to the view direction "
                      "and the field of view must be in (0, 179) degrees");
        return -1;
    }
    if (!buf && !(buf = malloc(3 * px * sizeof *buf))) {
        msg(err, cap, "out of memory");
        return -1;
    }
    rc = render_session_view(s, &v, p->light, buf, err, cap);
    if (rc == 0 && rgb8)
        render_to_rgb8(buf, px, rgb8);
    if (rc == 0 && rgb8 && p->has_background) {
        /* coverage from the geometry pass: distance > 0 where a surface is */
        float *dist = malloc(px * sizeof *dist);
        size_t i;
        if (!dist) {
            msg(err, cap, "out of memory");
            rc = -1;
        } else if ((rc = gl_ptm_read_geometry(s->gl, dist, NULL, NULL, err,
                                              cap)) == 0) {
            for (i = 0; i < px; i++)
                if (!(dist[i] > 0))
                    memcpy(rgb8 + 3 * i, p->background, 3);
        }
        free(dist);
    }
    if (buf != rgbf)
        free(buf);
    return rc;
}

int render_mesh(const mesh *m, const material *mat, const render_mesh_params *p,
                uint8_t *rgb8, float *rgbf, char *err, size_t cap)
{
    render_session s;
    int rc;
    if (render_session_init(&s, m, mat, &p->gl, p->threads, err, cap) != 0)
        return -1;
    rc = render_session_perspective(&s, p, rgb8, rgbf, err, cap);
    render_session_free(&s);
    return rc;
}
