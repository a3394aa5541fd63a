/*
 * cmd_view.c - `ptlf view FILE --eye x,y,z --light x,y,z [--size WxH]
 * -o out.png`: a novel view rendered by the runtime; `--turntable N` and
 * `--light-orbit N` write frame sequences and a contact sheet.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli_args.h"
#include "diag.h"
#include "commands.h"
#include "open_container.h"
#include "gif_out.h"
#include "png_out.h"
#include "view_setup.h"


static int usage(void)
{
    fprintf(stderr,
            "usage: ptlf view FILE --eye X,Y,Z --light X,Y,Z -o OUT.png\n"
            "       [--target X,Y,Z] [--up X,Y,Z] [--fov DEG] [--size WxH]\n"
            "       [--background R,G,B]  (pixels that see no surface; default\n"
            "       40,40,40, the same as ptlf render-mesh)\n"
            "       [--turntable N | --light-orbit N]  (OUT gets -NNN.png frames and a\n"
            "       contact sheet OUT)  [--gif ANIM.gif] [--slots N]\n");
    return 2;
}

/* Frame name: "out.png" -> "out-007.png". */
static void frame_name(const char *out, unsigned k, char *buf, size_t cap)
{
    const char *dot = strrchr(out, '.');
    int n = dot ? (int)(dot - out) : (int)strlen(out);
    snprintf(buf, cap, "%.*s-%03u.png", n, out, k);
}

enum { O_HELP, O_OUTPUT, O_GIF, O_EYE, O_LIGHT, O_TARGET, O_UP,
       O_BACKGROUND, O_FOV, O_SIZE, O_TURNTABLE, O_LIGHT_ORBIT, O_SLOTS };
static const cli_opt view_opts[] = {
    {"--help", "-h", O_HELP, 0},           {"-o", NULL, O_OUTPUT, 1},
    {"--gif", NULL, O_GIF, 1},             {"--eye", NULL, O_EYE, 1},
    {"--light", NULL, O_LIGHT, 1},         {"--target", NULL, O_TARGET, 1},
    {"--up", NULL, O_UP, 1},               {"--background", NULL, O_BACKGROUND, 1},
    {"--fov", NULL, O_FOV, 1},             {"--size", NULL, O_SIZE, 1},
    {"--turntable", NULL, O_TURNTABLE, 1}, {"--light-orbit", NULL, O_LIGHT_ORBIT, 1},
    {"--slots", NULL, O_SLOTS, 1},         {NULL, NULL, 0, 0}};

int cmd_view(int argc, char **argv)
{
    const char *path = NULL, *out = NULL, *gif = NULL;
    view_params vp;
    unsigned long turn = 0, orbit = 0, slots = 6;
    int i, rc = 1;
    container c;
    ptlf_renderer r;
    void *ws = NULL;
    size_t wsn;
    char err[512];
    view_params_default(&vp);
    for (i = 0; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        const cli_opt *o = cli_find(view_opts, a);
        int id = o ? o->id : -1;
        char *end;
        if (id == O_HELP) {
            usage();
            return 0;
        }
        if (a[0] != '-') {
            if (path)
                return usage();
            path = a;
            continue;
        }
        if (cli_need_value("view", a, v))
            return 2;
        i++;
        if (id == O_OUTPUT)
            out = v;
        else if (id == O_GIF)
            gif = v;
        else if (id == O_EYE || id == O_LIGHT || id == O_TARGET || id == O_UP) {
            double t[3];
            if (parse_vec3(v, t) != 0) {
                fprintf(stderr, "ptlf view: %s takes X,Y,Z\n", a);
                return 2;
            }
            memcpy(id == O_EYE      ? vp.eye
                   : id == O_LIGHT  ? vp.light
                   : id == O_TARGET ? vp.target
                                    : vp.up,
                   t, sizeof t);
        } else if (id == O_BACKGROUND) {
            if (cli_parse_rgb("view", a, v, vp.background))
                return 2;
        } else if (id == O_FOV) {
            vp.fov_deg = strtod(v, &end);
            /* the runtime's range: tan(fov / 2) in [0.01, 100] */
            if (*end || !(vp.fov_deg >= 1.2 && vp.fov_deg <= 178.8)) {
                fprintf(stderr, "ptlf view: --fov takes 1.2..178.8 degrees\n");
                return 2;
            }
        } else if (id == O_SIZE) {
            unsigned long w, h;
            if (sscanf(v, "%lux%lu", &w, &h) != 2 || w < 1 || h < 1 ||
                w > PTLF_MAX_DIMENSION || h > PTLF_MAX_DIMENSION) {
                fprintf(stderr, "ptlf view: --size takes WxH, 1..%u\n",
                        PTLF_MAX_DIMENSION);
                return 2;
            }
            vp.width = (uint32_t)w;
            vp.height = (uint32_t)h;
        } else if (id == O_TURNTABLE || id == O_LIGHT_ORBIT) {
            unsigned long n = strtoul(v, &end, 10);
            if (*end || n < 1 || n > 720) {
                fprintf(stderr, "ptlf view: %s takes 1..720 frames\n", a);
                return 2;
            }
            if (id == O_TURNTABLE)
                turn = n;
            else
                orbit = n;
        } else if (id == O_SLOTS) {
            slots = strtoul(v, &end, 10);
            if (*end || slots < 3 || slots > 4096) {
                fprintf(stderr, "ptlf view: --slots takes 3..4096\n");
                return 2;
            }
        } else {
            fprintf(stderr, "ptlf view: unknown option '%s'\n", a);
            return 2;
        }
    }
    if (!path || !out)
        return usage();
    if (container_open(&c, path) != 0) {
        container_close(&c);
        return 1;
    }
    {
        /* Size the slot buffers by the file's cameras, not the format's
         * maximum: the limits passed to open decide the workspace. */
        ptlf_info in;
        ptlf_limits lim = c.dec.lim;
        uint32_t k, mw = 1, mh = 1;
        ptlf_get_info(&c.dec, &in);
        for (k = 0; k < in.camera_count; k++) {
            ptlf_camera cam;
            if (ptlf_get_camera(&c.dec, k, &cam) == PTLF_OK) {
                if (cam.width > mw)
                    mw = cam.width;
                if (cam.height > mh)
                    mh = cam.height;
            }
        }
        lim.max_width = mw;
        lim.max_height = mh;
        lim.max_cameras = in.camera_count < 3 ? 3 : in.camera_count;
        c.dec.lim = lim;
        wsn = ptlf_render_workspace_size_for(&c.dec, (uint32_t)slots, 0);
    }
    ws = wsn ? aligned_alloc(64, (wsn + 63) & ~(size_t)63) : NULL;
    if (!ws) {
        fprintf(stderr, "ptlf view: out of memory\n");
        goto done;
    }
    {
        ptlf_status s = ptlf_render_init(&r, &c.dec, ws, wsn, (uint32_t)slots, 0);
        if (s != PTLF_OK) {
            fprintf(stderr, "ptlf view: %s: %s (%s)\n", path,
                    s == PTLF_E_UNSUPPORTED
                        ? "not a light field with depth and topology"
                        : ptlf_status_message(s),
                    ptlf_status_name(s));
            goto done;
        }
    }
    {
        unsigned frames = (unsigned)(turn ? turn : orbit ? orbit : 1), k;
        size_t img = (size_t)vp.width * vp.height * 3;
        uint8_t **tiles = calloc(frames, sizeof *tiles);
        double t0 = now(), tsum = 0;
        int bad = !tiles;
        for (k = 0; !bad && k < frames; k++) {
            view_params f = vp;
            ptlf_view v;
            ptlf_status s;
            double t1;
            if (turn) /* eye around the vertical axis */
                view_rotate_y(f.eye, 2 * M_PI * k / frames, f.eye);
            if (orbit) /* light around the vertical axis */
                view_rotate_y(f.light, 2 * M_PI * k / frames, f.light);
            if (view_to_runtime(&f, &v, err, sizeof err) != 0) {
                fprintf(stderr, "ptlf view: %s\n", err);
                bad = 1;
                break;
            }
            tiles[k] = malloc(img);
            s = tiles[k] ? ptlf_render_set_view(&r, &v) : PTLF_E_BUFFER;
            t1 = now();
            if (s == PTLF_OK)
                s = ptlf_render_rows(&r, 0, v.height, PTLF_RGB888, tiles[k],
                                     (size_t)v.width * 3);
            tsum += now() - t1;
            if (s != PTLF_OK) {
                fprintf(stderr, "ptlf view: %s (%s)\n",
                        s == PTLF_E_UNSUPPORTED
                            ? "the eye must be outside the camera sphere"
                            : ptlf_status_message(s),
                        ptlf_status_name(s));
                bad = 1;
                break;
            }
            if (frames > 1) {
                char name[1024];
                frame_name(out, k, name, sizeof name);
                if (png_write_rgb(name, tiles[k], v.width, v.height, err,
                                  sizeof err) != 0) {
                    fprintf(stderr, "ptlf view: %s\n", err);
                    bad = 1;
                }
            }
        }
        if (!bad) {
            uint32_t sw = vp.width, sh = vp.height;
            uint8_t *sheet = tiles[0];
            if (frames > 1)
                sheet = contact_sheet((const uint8_t *const *)tiles, frames,
                                      vp.width, vp.height,
                                      contact_sheet_columns(frames), 4,
                                      255, &sw, &sh);
            if (!sheet ||
                png_write_rgb(out, sheet, sw, sh, err, sizeof err) != 0) {
                fprintf(stderr, "ptlf view: %s\n", sheet ? err : "out of memory");
                bad = 1;
            }
            if (frames > 1)
                free(sheet);
            if (!bad && gif &&
                gif_write_animation(gif, (const uint8_t *const *)tiles, frames,
                                    vp.width, vp.height, 8, err,
                                    sizeof err) != 0) {
                fprintf(stderr, "ptlf view: %s\n", err);
                bad = 1;
            }
            if (!bad)
                fprintf(stderr,
                        "ptlf view: %u frame(s) %ux%u, %.1f ms per frame "
                        "render, %u camera loads, %u refined / %u marched / %u "
                        "background pixels, %.2f s total\n",
                        frames, vp.width, vp.height, 1000 * tsum / frames,
                        r.loads, r.refined, r.marched, r.misses, now() - t0);
        }
        for (k = 0; tiles && k < frames; k++)
            free(tiles[k]);
        free(tiles);
        rc = bad;
    }
done:
    free(ws);
    container_close(&c);
    return rc;
}
