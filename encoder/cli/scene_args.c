/*
 * scene_args.c - see scene_args.h.
 */
#include "scene_args.h"

#include <stdio.h>
#include <string.h>

#include "cli_args.h"

int scene_flag(const char *a, scene_source *src, gl_ptm_options *gl)
{
    if (!strcmp(a, "--no-shadows"))
        gl->shadows = 0;
    else if (!strcmp(a, "--no-specular"))
        gl->specular = 0;
    else if (!strcmp(a, "--force-uv"))
        src->prep.force_uv = 1;
    else if (!strcmp(a, "--flip-v"))
        src->prep.flip_v = 1;
    else
        return 0;
    return 1;
}

int scene_takes_value(const char *a)
{
    static const char *const names[] = {"--ptm",         "--uv",
                                        "--ptm-scale",   "--shadow-size",
                                        "--exponent",    "--texture-size",
                                        "--base-color",  "--normal-map",
                                        "--metallic",    "--roughness",
                                        "--material-size"};
    size_t i;
    for (i = 0; i < sizeof names / sizeof names[0]; i++)
        if (!strcmp(a, names[i]))
            return 1;
    return 0;
}

int scene_value(const char *cmd, const char *a, const char *val,
                int allow_file_uv, scene_source *src, gl_ptm_options *gl)
{
    double v;
    if (!strcmp(a, "--ptm")) {
        src->ptm_path = val;
    } else if (!strcmp(a, "--uv")) {
        int mode = mesh_uv_mode_parse(val);
        if (mode < 0 || (mode == MESH_UV_FILE && !allow_file_uv)) {
            fprintf(stderr, "ptlf %s: --uv '%s': expected spherical, "
                            "cylindrical or box\n", cmd, val);
            return -1;
        }
        src->prep.uv = (mesh_uv_mode)mode;
    } else if (!strcmp(a, "--ptm-scale")) {
        return cli_parse_num(cmd, a, val, 1e-3, 1e3, &gl->uv_scale);
    } else if (!strcmp(a, "--shadow-size")) {
        if (cli_parse_num(cmd, a, val, 16, 8192, &v))
            return -1;
        gl->shadow_size = (uint32_t)v;
    } else if (!strcmp(a, "--exponent")) {
        return cli_parse_num(cmd, a, val, 1, 1000, &gl->exponent);
    } else if (!strcmp(a, "--base-color")) {
        src->base_color_path = val;
    } else if (!strcmp(a, "--normal-map")) {
        src->normal_map_path = val;
    } else if (!strcmp(a, "--metallic")) {
        return cli_parse_num(cmd, a, val, 0, 1, &src->metallic);
    } else if (!strcmp(a, "--roughness")) {
        return cli_parse_num(cmd, a, val, 0, 1, &src->roughness);
    } else if (!strcmp(a, "--material-size")) {
        if (cli_parse_num(cmd, a, val, 1, 4096, &v))
            return -1;
        src->material_size = (uint32_t)v;
    } else if (!strcmp(a, "--texture-size")) {
        if (cli_parse_num(cmd, a, val, 16, 2048, &v))
            return -1;
        src->builtin_texture_size = (uint32_t)v;
    }
    return 0;
}

scene_arg_result scene_arg(const char *cmd, int argc, char **argv, int *i,
                           int own, int allow_file_uv, scene_source *src,
                           gl_ptm_options *gl)
{
    const char *a = argv[*i], *val = *i + 1 < argc ? argv[*i + 1] : NULL;
    if (scene_flag(a, src, gl))
        return SCENE_ARG_TAKEN;
    if (a[0] != '-') {
        if (src->mesh_path) {
            fprintf(stderr, "ptlf %s: more than one mesh ('%s', '%s')\n", cmd,
                    src->mesh_path, a);
            return SCENE_ARG_BAD;
        }
        src->mesh_path = a;
        return SCENE_ARG_TAKEN;
    }
    if (!scene_takes_value(a) && !own) {
        fprintf(stderr, "ptlf %s: unknown option '%s'\n", cmd, a);
        return SCENE_ARG_UNKNOWN;
    }
    if (cli_need_value(cmd, a, val))
        return SCENE_ARG_BAD;
    ++*i;
    if (!scene_takes_value(a))
        return SCENE_ARG_OWN;
    return scene_value(cmd, a, val, allow_file_uv, src, gl) ? SCENE_ARG_BAD
                                                            : SCENE_ARG_TAKEN;
}
