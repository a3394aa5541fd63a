/*
 * material_mtl.c - an OBJ's MTL file as material_src (material.h): Kd
 * (linear base colour), map_Kd (sRGB base colour image), norm / map_Kn /
 * map_Bump / bump (a tangent-space normal map, as Blender writes it), Pr
 * and Pm (roughness and metalness of the PBR extension of MTL), and Ns
 * (a Phong exponent, turned into the roughness of the same exponent when
 * Pr is absent). Image paths are relative to the MTL file; options of a
 * map line (-bm 1.0, ...) are skipped, -bm is the normal scale.
 */
#define _POSIX_C_SOURCE 200809L
#include "material.h"
#include "diag.h"
#include "file_name.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *trim(char *s)
{
    char *e;
    while (*s == ' ' || *s == '\t')
        s++;
    e = s + strlen(s);
    while (e > s && (e[-1] == '\n' || e[-1] == '\r' || e[-1] == ' ' || e[-1] == '\t'))
        *--e = 0;
    return s;
}

/* The file of a map line ("-bm 0.5 dir/n.png"): the last word. */
static void map_file(const char *dir, char *args, material_image *im, double *bm)
{
    char *p = args, *last = args;
    while (*p) {
        char *w = p;
        while (*p && *p != ' ' && *p != '\t')
            p++;
        if (*p)
            *p++ = 0;
        while (*p == ' ' || *p == '\t')
            p++;
        if (bm && !strcmp(w, "-bm") && *p)
            *bm = strtod(p, NULL);
        last = w;
    }
    memset(im, 0, sizeof *im);
    snprintf(im->name, sizeof im->name, "%s", file_name_of(last));
    if (last[0] == '/')
        snprintf(im->path, sizeof im->path, "%s", last);
    else
        snprintf(im->path, sizeof im->path, "%s%s", dir, last);
}

int material_mtl_read(const char *mtl_path, material_set_src *s, char *err,
                      size_t cap)
{
    char dir[1024], line[2048];
    const char *slash = strrchr(mtl_path, '/');
    FILE *f = fopen(mtl_path, "r");
    material_src *cur = NULL;
    unsigned lineno = 0;
    uint32_t i;
    int *seen;
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - mtl_path + 1) : 0,
             mtl_path);
    if (!f) {
        msg(err, cap, "%s: cannot open the OBJ's material library: %s",
            mtl_path, strerror(errno));
        return -1;
    }
    seen = calloc(s->count + 1, sizeof *seen);
    if (!seen) {
        fclose(f);
        msg(err, cap, "out of memory");
        return -1;
    }
    snprintf(s->asset, sizeof s->asset, "%s", file_name_of(mtl_path));
    snprintf(s->origin, sizeof s->origin, "MTL");
    /* OBJ/MTL defaults: a dielectric */
    for (i = 0; i < s->count; i++) {
        s->items[i].metallic = 0;
        s->items[i].roughness = -1; /* unset: from Ns, else 1 */
    }
    while (fgets(line, sizeof line, f)) {
        char *t = trim(line), *arg;
        lineno++;
        if (!*t || *t == '#')
            continue;
        arg = t;
        while (*arg && *arg != ' ' && *arg != '\t')
            arg++;
        if (*arg)
            *arg++ = 0;
        arg = trim(arg);
        if (!strcmp(t, "newmtl")) {
            cur = NULL;
            for (i = 0; i < s->count; i++)
                if (!strcmp(s->items[i].name, arg)) {
                    cur = &s->items[i];
                    seen[i] = 1;
                }
            continue;
        }
        if (!cur)
            continue; /* a material no face uses */
        if (!strcmp(t, "Kd")) {
            double v[3];
            if (sscanf(arg, "%lf %lf %lf", &v[0], &v[1], &v[2]) != 3 ||
                !isfinite(v[0] + v[1] + v[2])) {
                msg(err, cap, "%s:%u: material '%s': Kd needs three numbers",
                    mtl_path, lineno, cur->name);
                goto fail;
            }
            memcpy(cur->base_factor, v, sizeof v);
        } else if (!strcmp(t, "map_Kd") && *arg) {
            map_file(dir, arg, &cur->base, NULL);
            cur->has_base = 1;
        } else if ((!strcmp(t, "norm") || !strcmp(t, "map_Kn") ||
                    !strcmp(t, "map_Bump") || !strcmp(t, "bump")) && *arg) {
            map_file(dir, arg, &cur->normal, &cur->normal_scale);
            cur->has_normal = 1;
        } else if (!strcmp(t, "Pr") || !strcmp(t, "Pm") || !strcmp(t, "Ns")) {
            char *e;
            double v = strtod(arg, &e);
            if (e == arg || !isfinite(v) || v < 0) {
                msg(err, cap, "%s:%u: material '%s': %s needs a number >= 0",
                    mtl_path, lineno, cur->name, t);
                goto fail;
            }
            if (t[1] == 'r')
                cur->roughness = fmin(1, v);
            else if (t[1] == 'm')
                cur->metallic = fmin(1, v);
            else if (cur->roughness < 0) /* Ns: e = 2 / r^4 - 2 inverted */
                cur->roughness = v > 0 ? pow(2 / (v + 2), 0.25) : 1;
        }
    }
    fclose(f);
    for (i = 0; i < s->count; i++) {
        if (s->items[i].roughness < 0)
            s->items[i].roughness = 1;
        if (!seen[i]) {
            msg(err, cap, "%s: the OBJ uses material '%s', which the MTL file "
                          "does not define", mtl_path, s->items[i].name);
            free(seen);
            return -1;
        }
    }
    free(seen);
    return 0;
fail:
    fclose(f);
    free(seen);
    return -1;
}
