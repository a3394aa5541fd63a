/*
 * render_mesh.c - see render_mesh.h.
 */
#include "render_mesh.h"
#include "diag.h"
#include "view_setup.h"
#include "file_name.h"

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
    s->metallic = 0;
    s->roughness = 1;
    s->material_size = 1024;
}

static int path_has_suffix(const char *p, const char *suf)
{
    size_t n = strlen(p), k = strlen(suf), i;
    if (n < k)
        return 0;
    for (i = 0; i < k; i++) {
        char c = p[n - k + i];
        if (c >= 'A' && c <= 'Z')
            c = (char)(c - 'A' + 'a');
        if (c != suf[i])
            return 0;
    }
    return 1;
}

/* The --base-color / --normal-map material. */
static int options_material(const scene_source *s, material_set_src *set,
                            char *err, size_t cap)
{
    material_src *m;
    memset(set, 0, sizeof *set);
    if (!(set->items = calloc(1, sizeof *set->items))) {
        msg(err, cap, "out of memory");
        return -1;
    }
    set->count = 1;
    m = &set->items[0];
    material_src_default(m);
    snprintf(m->name, sizeof m->name, "options");
    snprintf(set->origin, sizeof set->origin, "options");
    snprintf(set->asset, sizeof set->asset, "%s",
             s->mesh_path ? file_name_of(s->mesh_path) : "builtin");
    m->metallic = s->metallic;
    m->roughness = s->roughness;
    if (s->base_color_path) {
        m->has_base = 1;
        snprintf(m->base.path, sizeof m->base.path, "%s", s->base_color_path);
        snprintf(m->base.name, sizeof m->base.name, "%s",
                 file_name_of(s->base_color_path));
    }
    if (s->normal_map_path) {
        m->has_normal = 1;
        snprintf(m->normal.path, sizeof m->normal.path, "%s", s->normal_map_path);
        snprintf(m->normal.name, sizeof m->normal.name, "%s",
                 file_name_of(s->normal_map_path));
    }
    return 0;
}

static int load_asset_mesh(const scene_source *s, mesh *m,
                           material_set_src *mats, char *err, size_t cap)
{
    char sub[768];
    if ((path_has_suffix(s->mesh_path, ".gltf") ||
         path_has_suffix(s->mesh_path, ".glb")) &&
        gltf_check(s->mesh_path, err, cap) != 0)
        return -1;
    if (mesh_read_asset(s->mesh_path, m, mats, err, cap) != 0)
        return -1;
    if (mats->count && !strcmp(mats->origin, "MTL")) {
        /* draco names the MTL file as the OBJ's mtllib line does */
        char path[1536];
        const char *slash = strrchr(s->mesh_path, '/');
        if (mats->asset[0] == '/')
            snprintf(path, sizeof path, "%s", mats->asset);
        else
            snprintf(path, sizeof path, "%.*s%s",
                     slash ? (int)(slash - s->mesh_path + 1) : 0, s->mesh_path,
                     mats->asset);
        if (!mats->asset[0]) {
            msg(err, cap, "%s: the OBJ uses materials (usemtl) but names no "
                          "material library (mtllib)", s->mesh_path);
            goto fail;
        }
        if (material_mtl_read(path, mats, err, cap) != 0)
            goto fail;
    }
    if (mesh_prepare(m, &s->prep, sub, sizeof sub) != 0) {
        msg(err, cap, "%s: %s", s->mesh_path, sub);
        goto fail;
    }
    return 0;
fail:
    mesh_free(m);
    material_set_src_free(mats);
    return -1;
}

int scene_load(const scene_source *s, mesh *m, material *mat, char *err,
               size_t cap)
{
    material_set_src mats;
    int asset = 0, own = s->base_color_path || s->normal_map_path;
    memset(m, 0, sizeof *m);
    memset(mat, 0, sizeof *mat);
    memset(&mats, 0, sizeof mats);
    if (s->mesh_path && strcmp(s->mesh_path, "builtin"))
        asset = path_has_suffix(s->mesh_path, ".gltf") ||
                path_has_suffix(s->mesh_path, ".glb") ||
                (!s->ptm_path && !own && path_has_suffix(s->mesh_path, ".obj"));
    if (!s->mesh_path || !strcmp(s->mesh_path, "builtin")) {
        if (mesh_builtin_scene(m, err, cap) != 0)
            return -1;
    } else if (asset) {
        if (load_asset_mesh(s, m, &mats, err, cap) != 0)
            return -1;
    } else if (mesh_load(s->mesh_path, &s->prep, m, err, cap) != 0) {
        return -1;
    }
    if (!s->ptm_path && (own || mats.count)) {
        char sub[1024];
        if (own) {
            material_set_src_free(&mats);
            if (options_material(s, &mats, err, cap) != 0) {
                mesh_free(m);
                return -1;
            }
        }
        if (material_convert(&mats, s->material_size, mat, s->stats, sub,
                             sizeof sub) != 0) {
            msg(err, cap, "%s", sub);
            material_set_src_free(&mats);
            mesh_free(m);
            return -1;
        }
        if (own) { /* one material for every triangle */
            free(m->tri_mat);
            m->tri_mat = NULL;
            m->material_count = 0;
        }
        material_set_src_free(&mats);
        return 0;
    }
    material_set_src_free(&mats);
    free(m->tri_mat); /* a PTM (or the built-in relief) textures every triangle */
    m->tri_mat = NULL;
    m->material_count = 0;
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
