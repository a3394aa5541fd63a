/*
 * cmd_render_mesh.c - `ptlf render-mesh`: the 3D PTM renderer (paper §4)
 * on any view and light, the ground truth novel views are measured
 * against (render_mesh.h).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_args.h"
#include "commands.h"
#include "scene_args.h"
#include "png_out.h"
#include "render_mesh.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: ptlf render-mesh MESH [--ptm TEX] --eye X,Y,Z --light X,Y,Z\n"
            "                        [options] -o OUT.png\n"
            "\n"
            "Render MESH (.drc, .obj, .ply; `builtin` for the built-in torus)\n"
            "textured with a 2D PTM, with a perspective camera, one white\n"
            "directional light, macro self-shadowing and the specular\n"
            "correction of the paper (§4.2). Coordinates are those of the\n"
            "normalised mesh: bounding-box centre at the origin, farthest\n"
            "vertex at distance 1.\n"
            "\n"
            "  --ptm TEX           .ptm or PTM_2D .ptlf (default: built-in brick relief)\n"
            "  --eye X,Y,Z         camera centre (default 0,0,3)\n"
            "  --target X,Y,Z      look-at point (default 0,0,0)\n"
            "  --up X,Y,Z          up vector (default 0,1,0)\n"
            "  --fov DEG           vertical field of view (default 40)\n"
            "  --light X,Y,Z       direction towards the light (default 1,1,1)\n"
            "  --size WxH | N      image size (default 512x512)\n"
            "  --background R,G,B  colour of pixels that see no surface\n"
            "                      (default 40,40,40, the same as ptlf view)\n"
            "  --uv MODE           generate UVs: spherical, cylindrical, box\n"
            "                      (needed for meshes without UVs)\n"
            "  --force-uv          generate UVs even if the mesh has some\n"
            "  --flip-v            v = 1 - v (glTF-origin UVs, e.g. car.drc)\n"
            "  --ptm-scale S       texture repeats per UV unit (default 1)\n"
            "  --no-shadows        no shadow maps\n"
            "  --shadow-size N     shadow map size (default 2048)\n"
            "  --no-specular       no view-dependent specular correction\n"
            "  --exponent N        specular exponent of the correction (default 32)\n"
            "  --texture-size N    size of the built-in texture (default 256)\n"
            "  --base-color IMG    PNG/JPEG base colour (sRGB) for a mesh without\n"
            "                      materials (.drc, .ply), or instead of the asset's\n"
            "  --normal-map IMG    tangent-space normal map (with or without --base-color)\n"
            "  --metallic M        metalness of that material, 0..1 (default 0)\n"
            "  --roughness R       roughness of that material, 0..1 (default 1)\n"
            "  --material-size N   largest converted material texture (default 1024)\n"
            "  --threads N         llvmpipe threads (default: all CPUs)\n"
            "  -o, --output FILE   PNG to write (atomically)\n");
}

static int parse_vec(const char *opt, const char *s, double v[3])
{
    char *end;
    const char *p = s;
    int i;
    for (i = 0; i < 3; i++) {
        errno = 0;
        v[i] = strtod(p, &end);
        if (errno || end == p || !isfinite(v[i]))
            goto bad;
        p = end;
        if (i < 2) {
            if (*p != ',')
                goto bad;
            p++;
        }
    }
    if (*p)
        goto bad;
    return 0;
bad:
    fprintf(stderr, "ptlf render-mesh: %s '%s': expected X,Y,Z\n", opt, s);
    return -1;
}

static int parse_num(const char *opt, const char *s, double lo, double hi,
                     double *out)
{
    return cli_parse_num("render-mesh", opt, s, lo, hi, out);
}

static int parse_size(const char *s, uint32_t *w, uint32_t *h)
{
    unsigned long a, b;
    char *end;
    errno = 0;
    a = strtoul(s, &end, 10);
    if (errno || end == s)
        goto bad;
    if (*end == 'x' || *end == 'X') {
        const char *p = end + 1;
        b = strtoul(p, &end, 10);
        if (errno || end == p || *end)
            goto bad;
    } else if (*end) {
        goto bad;
    } else {
        b = a;
    }
    if (a < 1 || b < 1 || a > 8192 || b > 8192)
        goto bad;
    *w = (uint32_t)a;
    *h = (uint32_t)b;
    return 0;
bad:
    fprintf(stderr, "ptlf render-mesh: --size '%s': expected WxH or N, "
                    "1..8192\n", s);
    return -1;
}

enum { O_HELP, O_OUTPUT, O_EYE, O_TARGET, O_UP, O_FOV, O_LIGHT, O_SIZE,
       O_THREADS, O_BACKGROUND };
/* and the scene options (scene_args.h) */
static const cli_opt render_mesh_opts[] = {
    {"--help", "-h", O_HELP, 0},         {"--output", "-o", O_OUTPUT, 1},
    {"--eye", NULL, O_EYE, 1},           {"--target", NULL, O_TARGET, 1},
    {"--up", NULL, O_UP, 1},             {"--fov", NULL, O_FOV, 1},
    {"--light", NULL, O_LIGHT, 1},       {"--size", NULL, O_SIZE, 1},
    {"--threads", NULL, O_THREADS, 1},   {"--background", NULL, O_BACKGROUND, 1},
    {NULL, NULL, 0, 0}};

int cmd_render_mesh(int argc, char **argv)
{
    render_mesh_params p;
    scene_source src;
    mesh m;
    material mat;
    const char *out = NULL;
    uint8_t *rgb;
    char err[2048];
    int i, rc;
    double v;
    render_mesh_defaults(&p);
    scene_source_default(&src);
    for (i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        const cli_opt *o = cli_find(render_mesh_opts, a);
        if (o && o->id == O_HELP) {
            usage(stdout);
            return 0;
        }
        switch (scene_arg("render-mesh", argc, argv, &i, o != NULL, 1, &src, &p.gl)) {
        case SCENE_ARG_TAKEN:
            continue;
        case SCENE_ARG_UNKNOWN:
            usage(stderr);
            return 2;
        case SCENE_ARG_BAD:
            return 2;
        case SCENE_ARG_OWN:
            break;
        }
        if (o->id == O_OUTPUT) {
            out = val;
        } else if (o->id == O_EYE) {
            if (parse_vec(a, val, p.eye))
                return 2;
        } else if (o->id == O_TARGET) {
            if (parse_vec(a, val, p.target))
                return 2;
        } else if (o->id == O_UP) {
            if (parse_vec(a, val, p.up))
                return 2;
        } else if (o->id == O_LIGHT) {
            if (parse_vec(a, val, p.light))
                return 2;
        } else if (o->id == O_FOV) {
            if (parse_num(a, val, 0.01, 179, &p.fov_deg))
                return 2;
        } else if (o->id == O_SIZE) {
            if (parse_size(val, &p.width, &p.height))
                return 2;
        } else if (o->id == O_BACKGROUND) {
            if (cli_parse_rgb("render-mesh", a, val, p.background))
                return 2;
            p.has_background = 1;
        } else {
            if (parse_num(a, val, 1, 64, &v))
                return 2;
            p.threads = (int)v;
        }
    }
    if (!src.mesh_path) {
        fprintf(stderr, "ptlf render-mesh: no mesh given (a file, or "
                        "`builtin`)\n");
        usage(stderr);
        return 2;
    }
    if (!out) {
        fprintf(stderr, "ptlf render-mesh: no output file (-o OUT.png)\n");
        return 2;
    }
    if (!(p.light[0] || p.light[1] || p.light[2])) {
        fprintf(stderr, "ptlf render-mesh: --light must not be 0,0,0\n");
        return 2;
    }
    if (scene_load(&src, &m, &mat, err, sizeof err) != 0) {
        fprintf(stderr, "ptlf render-mesh: %s\n", err);
        return 1;
    }
    rgb = malloc((size_t)p.width * p.height * 3);
    if (!rgb) {
        fprintf(stderr, "ptlf render-mesh: out of memory\n");
        mesh_free(&m);
        material_free(&mat);
        return 1;
    }
    rc = render_mesh(&m, &mat, &p, rgb, NULL, err, sizeof err);
    if (rc == 0)
        rc = png_write_rgb(out, rgb, p.width, p.height, err, sizeof err);
    if (rc != 0)
        fprintf(stderr, "ptlf render-mesh: %s\n", err);
    free(rgb);
    mesh_free(&m);
    material_free(&mat);
    return rc ? 1 : 0;
}
