/*
 * cmd_relight.c - `ptlf relight FILE --light x,y,z [--camera N]
 * [--mode MODE] -o out.png` and `--light-sweep N`: one camera of a
 * container (or the 2D PTM) relit by the runtime, as PNG.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_args.h"
#include "commands.h"
#include "image_modes.h"
#include "open_container.h"
#include "png_out.h"


/* A direction as the runtime's integer light: unit length times 2^24. */
/* The light for the runtime: integer components of at most 2^24 as they
 * are (spec §9.1 normalises any scale, so `--light 1000,-2000,-60000`
 * relights exactly as a conformance vector's light of those integers),
 * anything else scaled to length 2^24. */
static int to_light(const double v[3], int exact, int32_t l[3])
{
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    int i;
    if (!(n > 1e-12))
        return -1;
    if (exact) {
        for (i = 0; i < 3; i++)
            if (v[i] != floor(v[i]) || fabs(v[i]) > 16777216.0)
                break;
        if (i == 3) {
            for (i = 0; i < 3; i++)
                l[i] = (int32_t)v[i];
            return 0;
        }
    }
    for (i = 0; i < 3; i++)
        l[i] = (int32_t)lround(v[i] / n * 16777216.0);
    return 0;
}

typedef struct relight_job {
    ptlf_decoder *dec;      /* the open file and the camera relit */
    uint32_t camera;
    ptlf_camera cam;
    ptlf_planes planes;
    ptlf_mode_params mode;
    ptlf_info info;
    int world;
    int mask;               /* --background given */
    uint8_t background[3];  /* for pixels whose depth is the sentinel */
    image_modes *im;        /* profile 4 in a mode other than default */
} relight_job;

/* Relight into rgb (w*h*3): exactly the bytes of spec §9, in which depth
 * plays no part, so every conformance CRC can be reproduced from the PNG.
 * With --background, pixels of a camera with depth that see no surface
 * (depth 0xFFFF) are painted over. */
static int render(relight_job *j, const double light[3], uint8_t *rgb)
{
    ptlf_relight_setup s;
    int32_t l[3], lc[3];
    ptlf_status st;
    size_t px = (size_t)j->cam.width * j->cam.height, i;
    if (to_light(light, !j->world, l) != 0)
        return -1;
    if (j->im) {
        if (image_modes_render(j->im, &j->mode, light, rgb) != 0) {
            fprintf(stderr, "ptlf relight: %s\n", j->im->err);
            return -1;
        }
        return 0;
    }
    if (j->world) {
        int32_t q16[3] = {l[0] >> 8, l[1] >> 8, l[2] >> 8};
        ptlf_world_to_camera(&j->cam, q16, lc);
    } else {
        memcpy(lc, l, sizeof lc);
    }
    /* any profile: §9 with the record's quantisation, or profile 3's
     * §15.5 with its QUAN records and VDIR (spec 1.1) */
    st = ptlf_relight_prepare_camera(j->dec, j->camera, lc, &s);
    if (st == PTLF_OK)
        st = ptlf_relight_rows_mode(&s, &j->cam, &j->planes, &j->mode, 0,
                                    j->cam.height, PTLF_RGB888, rgb,
                                    (size_t)j->cam.width * 3);
    if (st != PTLF_OK) {
        fprintf(stderr, "ptlf relight: %s\n", ptlf_status_message(st));
        return -1;
    }
    if (j->mask && j->planes.depth_le)
        for (i = 0; i < px; i++)
            if (j->planes.depth_le[2 * i] == 0xff &&
                j->planes.depth_le[2 * i + 1] == 0xff)
                memcpy(rgb + 3 * i, j->background, 3);
    return 0;
}

static int usage(void)
{
    fprintf(stderr,
            "usage: ptlf relight FILE (--light X,Y,Z | --light-sweep N) -o OUT.png\n"
            "       [--camera N] [--world] [--mode default|diffuse-gain|specular|normals]\n"
            "       [--gain G] [--kd KD] [--ks KS] [--exponent E]\n"
            "       [--normals three-light|analytic] [--background R,G,B]\n"
            "Writes the relit pixels exactly as spec section 9 defines them; a\n"
            "light field's background pixels (depth 0xFFFF) are relit like any\n"
            "other unless --background paints them in that colour.\n"
            "Profile 4 files: normals and specular for every basis, the\n"
            "normal by openlime's three-light estimate (or --normals analytic:\n"
            "PTM6, HSH, SH); diffuse-gain for PTM6 only.\n");
    return 2;
}

enum { O_HELP, O_WORLD, O_OUTPUT, O_LIGHT, O_LIGHT_SWEEP, O_CAMERA, O_MODE,
       O_GAIN, O_KD, O_KS, O_EXPONENT, O_BACKGROUND, O_NORMALS };
static const cli_opt relight_opts[] = {
    {"--help", "-h", O_HELP, 0},             {"--world", NULL, O_WORLD, 0},
    {"-o", NULL, O_OUTPUT, 1},               {"--light", NULL, O_LIGHT, 1},
    {"--light-sweep", NULL, O_LIGHT_SWEEP, 1}, {"--camera", NULL, O_CAMERA, 1},
    {"--mode", NULL, O_MODE, 1},             {"--gain", NULL, O_GAIN, 1},
    {"--kd", NULL, O_KD, 1},                 {"--ks", NULL, O_KS, 1},
    {"--exponent", NULL, O_EXPONENT, 1},     {"--background", NULL, O_BACKGROUND, 1},
    {"--normals", NULL, O_NORMALS, 1},
    {NULL, NULL, 0, 0}};

int cmd_relight(int argc, char **argv)
{
    const char *path = NULL, *out = NULL, *mode_name = "default";
    double light[3] = {0, 0, 1};
    int have_light = 0, rc = 1, i;
    unsigned long camera = 0, sweep = 0;
    relight_job j;
    image_modes im;
    image_normals method = IMAGE_NORMALS_THREE_LIGHT;
    int have_method = 0;
    container c;
    uint8_t *buf = NULL;
    size_t need;
    char err[512];
    memset(&j, 0, sizeof j);
    ptlf_mode_defaults(&j.mode);
    for (i = 0; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        const cli_opt *o = cli_find(relight_opts, a);
        int id = o ? o->id : -1;
        char *end = NULL;
        if (id == O_HELP) {
            usage();
            return 0;
        } else if (id == O_WORLD) {
            j.world = 1;
            continue;
        }
        if (a[0] != '-') {
            if (path)
                return usage();
            path = a;
            continue;
        }
        if (cli_need_value("relight", a, v))
            return 2;
        i++;
        if (id == O_OUTPUT)
            out = v;
        else if (id == O_NORMALS) {
            if (!strcmp(v, "three-light"))
                method = IMAGE_NORMALS_THREE_LIGHT;
            else if (!strcmp(v, "analytic"))
                method = IMAGE_NORMALS_ANALYTIC;
            else {
                fprintf(stderr, "ptlf relight: --normals takes three-light "
                                "or analytic\n");
                return 2;
            }
            have_method = 1;
        }
        else if (id == O_BACKGROUND) {
            if (cli_parse_rgb("relight", a, v, j.background))
                return 2;
            j.mask = 1;
        } else if (id == O_LIGHT) {
            if (parse_vec3(v, light) != 0 ||
                sqrt(light[0] * light[0] + light[1] * light[1] +
                     light[2] * light[2]) < 1e-9) {
                fprintf(stderr, "ptlf relight: --light takes a non-zero "
                                "X,Y,Z\n");
                return 2;
            }
            have_light = 1;
        } else if (id == O_LIGHT_SWEEP) {
            sweep = strtoul(v, &end, 10);
            if (*end || sweep < 1 || sweep > 256) {
                fprintf(stderr, "ptlf relight: --light-sweep takes 1..256\n");
                return 2;
            }
        } else if (id == O_CAMERA) {
            camera = strtoul(v, &end, 10);
            if (*end) {
                fprintf(stderr, "ptlf relight: --camera takes a number\n");
                return 2;
            }
        } else if (id == O_MODE) {
            mode_name = v;
            if (!strcmp(v, "default"))
                j.mode.mode = PTLF_MODE_DEFAULT;
            else if (!strcmp(v, "diffuse-gain"))
                j.mode.mode = PTLF_MODE_DIFFUSE_GAIN;
            else if (!strcmp(v, "specular"))
                j.mode.mode = PTLF_MODE_SPECULAR;
            else if (!strcmp(v, "normals"))
                j.mode.mode = PTLF_MODE_NORMALS;
            else {
                fprintf(stderr, "ptlf relight: unknown mode '%s'\n", v);
                return 2;
            }
        } else if (id == O_GAIN || id == O_KD || id == O_KS ||
                   id == O_EXPONENT) {
            double x = strtod(v, &end);
            if (*end || !isfinite(x)) {
                fprintf(stderr, "ptlf relight: %s takes a number\n", a);
                return 2;
            }
            if (id == O_GAIN && x >= 1 && x <= 10)
                j.mode.gain_q8 = (uint32_t)lround(x * 256);
            else if (id == O_KD && x >= 0 && x <= 1)
                j.mode.kd_q14 = (uint32_t)lround(x * 16384);
            else if (id == O_KS && x >= 0 && x <= 1)
                j.mode.ks_q14 = (uint32_t)lround(x * 16384);
            else if (id == O_EXPONENT && x >= 1 && x <= 1000)
                j.mode.exponent = (uint32_t)lround(x);
            else {
                fprintf(stderr, "ptlf relight: %s out of range (gain 1..10, "
                                "kd and ks 0..1, exponent 1..1000)\n", a);
                return 2;
            }
        } else {
            fprintf(stderr, "ptlf relight: unknown option '%s'\n", a);
            return 2;
        }
    }
    if (!path || !out || (!have_light && !sweep))
        return usage();
    if (container_open(&c, path) != 0) {
        container_close(&c);
        return 1;
    }
    ptlf_get_info(&c.dec, &j.info);
    memset(&im, 0, sizeof im);
    if (j.mode.mode != PTLF_MODE_DEFAULT &&
        j.info.profile == PTLF_PROFILE_LIGHT_FIELD_MODEL) {
        /* the RTI viewer modes are defined on the paper's biquadratics */
        fprintf(stderr, "ptlf relight: %s: --mode %s is defined for the "
                        "paper's PTMs (profiles 1 and 2) and profile 4; this "
                        "file is profile %u (QUAD9): use --mode default\n",
                path, mode_name, j.info.profile);
        goto done;
    }
    if (have_method && j.info.profile != PTLF_PROFILE_IMAGE_MODEL) {
        fprintf(stderr, "ptlf relight: %s: --normals applies to profile 4 "
                        "files; the paper's PTMs use the polynomial's "
                        "maximum\n", path);
        goto done;
    }
    if (j.mode.mode != PTLF_MODE_DEFAULT &&
        j.info.profile == PTLF_PROFILE_IMAGE_MODEL) {
        ptlf_model_info m;
        const char *why;
        if (ptlf_get_model(&c.dec, &m) != PTLF_OK)
            goto done;
        why = image_modes_refusal(&m, j.mode.mode, method);
        if (why) {
            fprintf(stderr, "ptlf relight: %s: %s\n", path, why);
            goto done;
        }
    }
    if (camera >= j.info.camera_count) {
        fprintf(stderr, "ptlf relight: %s has %u cameras; no camera %lu\n",
                path, j.info.camera_count, camera);
        goto done;
    }
    j.dec = &c.dec;
    j.camera = (uint32_t)camera;
    if (ptlf_get_camera(&c.dec, (uint32_t)camera, &j.cam) != PTLF_OK ||
        ptlf_camera_buffer_size(&c.dec, (uint32_t)camera, &need) != PTLF_OK)
        goto done;
    buf = malloc(need ? need : 1);
    if (!buf) {
        fprintf(stderr, "ptlf relight: out of memory\n");
        goto done;
    }
    {
        ptlf_status st = ptlf_decode_camera(&c.dec, (uint32_t)camera,
                                            &j.planes, buf, need, 0);
        if (st != PTLF_OK) {
            report_status(&c, "cannot decode", st);
            goto done;
        }
    }
    if (j.mode.mode != PTLF_MODE_DEFAULT &&
        j.info.profile == PTLF_PROFILE_IMAGE_MODEL) {
        if (image_modes_init(&im, &c.dec, &j.planes, method) != 0) {
            fprintf(stderr, "ptlf relight: %s: %s\n", path, im.err);
            goto done;
        }
        j.im = &im;
    }
    if (!sweep) {
        uint8_t *rgb = malloc((size_t)j.cam.width * j.cam.height * 3);
        if (!rgb || render(&j, light, rgb) != 0) {
            free(rgb);
            goto done;
        }
        if (png_write_rgb(out, rgb, j.cam.width, j.cam.height, err,
                          sizeof err) != 0) {
            fprintf(stderr, "ptlf relight: %s\n", err);
            free(rgb);
            goto done;
        }
        free(rgb);
    } else {
        /* N lights around the camera's axis at 35 degrees of elevation
         * (for a light field: and then the back hemisphere too). */
        size_t px3 = (size_t)j.cam.width * j.cam.height * 3;
        uint8_t **tiles = calloc(sweep, sizeof *tiles), *sheet;
        uint32_t k, sw, sh, cols = contact_sheet_columns((uint32_t)sweep);
        int bad = !tiles;
        for (k = 0; !bad && k < sweep; k++) {
            double az = 2 * M_PI * k / (double)sweep, el = 35 * M_PI / 180;
            double l[3];
            if (j.info.flags & PTLF_FLAG_HAS_BACK)
                el = (k % 2 ? -35.0 : 35.0) * M_PI / 180;
            l[0] = cos(el) * cos(az);
            l[1] = cos(el) * sin(az);
            l[2] = sin(el);
            tiles[k] = malloc(px3);
            bad = !tiles[k] || render(&j, l, tiles[k]) != 0;
        }
        sheet = bad ? NULL
                    : contact_sheet((const uint8_t *const *)tiles,
                                    (uint32_t)sweep, j.cam.width,
                                    j.cam.height, cols, 4, 255, &sw, &sh);
        if (sheet && png_write_rgb(out, sheet, sw, sh, err, sizeof err) != 0) {
            fprintf(stderr, "ptlf relight: %s\n", err);
            bad = 1;
        }
        for (k = 0; tiles && k < sweep; k++)
            free(tiles[k]);
        free(tiles);
        free(sheet);
        if (bad || !sheet)
            goto done;
    }
    rc = 0;
done:
    image_modes_free(&im);
    free(buf);
    container_close(&c);
    return rc;
}
