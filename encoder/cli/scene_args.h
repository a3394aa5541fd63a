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

/* One argument of a mesh command, argv[*i], read the way both commands
 * read it: a scene flag, the mesh path (a word without a dash, once), or
 * a scene option with its value. own: argv[*i] is an option of the
 * command's own table (its value-less options already handled).
 *  SCENE_ARG_TAKEN   applied; *i is on the last word it used
 *  SCENE_ARG_OWN     the command's option: *i moved onto its value
 *  SCENE_ARG_UNKNOWN not an option anybody knows (message printed; the
 *                    caller shows its usage)
 *  SCENE_ARG_BAD     a second mesh, a missing or bad value (message
 *                    printed, prefixed "ptlf CMD:") */
typedef enum scene_arg_result {
    SCENE_ARG_TAKEN,
    SCENE_ARG_OWN,
    SCENE_ARG_UNKNOWN,
    SCENE_ARG_BAD
} scene_arg_result;
scene_arg_result scene_arg(const char *cmd, int argc, char **argv, int *i,
                           int own, int allow_file_uv, scene_source *src,
                           gl_ptm_options *gl);

#endif
