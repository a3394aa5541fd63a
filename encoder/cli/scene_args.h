/*
 * scene_args.h - the options that pick and texture the mesh, shared by
 * `ptlf encode` and `ptlf render-mesh` (the ground truth must be rendered
 * from exactly what was acquired, so both take the same spelling).
 */
#ifndef PTLF_SCENE_ARGS_H
#define PTLF_SCENE_ARGS_H

#include "render_mesh.h"

/* --no-shadows, --no-specular, --force-uv, --flip-v: 1 when a is one of
 * them (applied), else 0. */
int scene_flag(const char *a, scene_source *src, gl_ptm_options *gl);

/* 1 when a is a scene option that takes a value: --ptm, --uv,
 * --ptm-scale, --shadow-size, --exponent, --texture-size, --base-color,
 * --normal-map, --metallic, --roughness, --material-size. */
int scene_takes_value(const char *a);

/* Apply one of those; -1 with a message (prefixed "ptlf CMD:") when the
 * value is bad. allow_file_uv: whether `--uv file` is accepted. */
int scene_value(const char *cmd, const char *a, const char *val,
                int allow_file_uv, scene_source *src, gl_ptm_options *gl);

#endif
