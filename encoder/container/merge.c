/*
 * merge.c - see merge.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "merge.h"
#include "diag.h"
#include "part_file.h"
#include "writer.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double seconds_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* A global RAW chunk's bytes (malloc'ed; *len); NULL when f has none. */
static uint8_t *global_bytes(part_file *f, uint32_t type, size_t *len)
{
    ptlf_chunk c;
    uint8_t *b;
    *len = 0;
    if (ptlf_find_chunk(&f->dec, PTLF_GLOBAL, type, &c) != PTLF_OK)
        return NULL;
    b = malloc(c.raw_length ? (size_t)c.raw_length : 1);
    if (b && ptlf_decode_chunk(&f->dec, &c, b, (size_t)c.raw_length, 0) !=
                 PTLF_OK) {
        free(b);
        return NULL;
    }
    *len = (size_t)c.raw_length;
    return b;
}

static int same_global(part_file *a, part_file *b, uint32_t type)
{
    size_t la, lb;
    uint8_t *x = global_bytes(a, type, &la), *y = global_bytes(b, type, &lb);
    int same = la == lb && (la == 0 || (x && y && !memcmp(x, y, la)));
    free(x);
    free(y);
    return same;
}

/* The rig's part of a record: everything but size, scales and biases. */
static int same_geometry(const ptlf_camera *a, const ptlf_camera *b)
{
    return a->projection == b->projection && a->extent_q16 == b->extent_q16 &&
           !memcmp(a->position_q16, b->position_q16, sizeof a->position_q16) &&
           !memcmp(a->axis_q30, b->axis_q30, sizeof a->axis_q30) &&
           a->depth_near_q16 == b->depth_near_q16 &&
           a->depth_far_q16 == b->depth_far_q16;
}

static const char *part_name(const part_file *f, char *buf, size_t cap)
{
    if (f->part.index == PART_NO_INDEX)
        snprintf(buf, cap, "cameras %u..%u", f->part.first, f->part.end - 1);
    else
        snprintf(buf, cap, "part %u/%u, cameras %u..%u", f->part.index,
                 f->part.count, f->part.first, f->part.end - 1);
    return buf;
}

/* f against the reference part ref: 0, or -1 with the reason. */
static int check_against(part_file *ref, part_file *f, char *err, size_t cap)
{
    char d[1200];
    uint32_t c;
    static const uint32_t globals[5] = {PTLF_CHUNK_LGHT, PTLF_CHUNK_TOPO,
                                        PTLF_CHUNK_META, PTLF_CHUNK_MODL,
                                        PTLF_CHUNK_VDIR};
    static const char *const gname[5] = {"lights (LGHT)",
                                         "camera triangles (TOPO)",
                                         "metadata (META)",
                                         "per-pixel model (MODL)",
                                         "visibility directions (VDIR)"};
    int k;
    if (part_info_differs(&ref->part, &f->part, d, sizeof d)) {
        msg(err, cap, "%s: not from the same encode as %s (%s)", f->path,
            ref->path, d);
        return -1;
    }
    if (f->info.camera_count != ref->info.camera_count ||
        f->info.profile != ref->info.profile ||
        f->info.flags != ref->info.flags ||
        f->info.tau_q14 != ref->info.tau_q14 ||
        f->info.version_minor != ref->info.version_minor) {
        msg(err, cap, "%s: not from the same encode as %s: its camera count, "
                      "profile, flags, tau or format version differ", f->path,
            ref->path);
        return -1;
    }
    for (k = 0; k < 5; k++)
        if (!same_global(ref, f, globals[k])) {
            msg(err, cap, "%s: not from the same encode as %s: its %s differ",
                f->path, ref->path, gname[k]);
            return -1;
        }
    for (c = 0; c < f->info.camera_count; c++) {
        ptlf_camera a, b;
        if (ptlf_get_camera(&ref->dec, c, &a) != PTLF_OK ||
            ptlf_get_camera(&f->dec, c, &b) != PTLF_OK ||
            !same_geometry(&a, &b)) {
            msg(err, cap, "%s: camera %u: its position, frame, extent or "
                          "depth bracket differ from %s's (another rig)",
                f->path, c, ref->path);
            return -1;
        }
    }
    return 0;
}

/* Each part's own consistency: its cameras have its image size, the
 * others are placeholders. */
static int check_self(part_file *f, char *err, size_t cap)
{
    uint32_t c;
    for (c = 0; c < f->info.camera_count; c++) {
        ptlf_camera cam;
        int in = c >= f->part.first && c < f->part.end;
        ptlf_get_camera(&f->dec, c, &cam);
        if (in ? (cam.width != f->part.width || cam.height != f->part.height)
               : (cam.width != 1 || cam.height != 1)) {
            msg(err, cap, "%s: camera %u is %ux%u, the part chunk says %s",
                f->path, c, cam.width, cam.height,
                in ? "a camera of the part" : "a 1x1 placeholder");
            return -1;
        }
    }
    return 0;
}

/* owner[c]: the part holding camera c, or -1. 0, or -1 with the
 * duplicate or the first missing run named. */
static int coverage(part_file *p, uint32_t n, int32_t *owner, char *err,
                    size_t cap)
{
    uint32_t cams = p[0].info.camera_count, i, c;
    char a[96], b[96];
    for (c = 0; c < cams; c++)
        owner[c] = -1;
    for (i = 0; i < n; i++)
        for (c = p[i].part.first; c < p[i].part.end; c++) {
            if (owner[c] >= 0) {
                part_file *o = &p[owner[c]];
                if (!strcmp(o->path, p[i].path)) {
                    msg(err, cap, "%s given twice", o->path);
                    return -1;
                }
                msg(err, cap, "camera %u is in two parts: %s (%s) and %s (%s)",
                    c, o->path, part_name(o, a, sizeof a), p[i].path,
                    part_name(&p[i], b, sizeof b));
                return -1;
            }
            owner[c] = (int32_t)i;
        }
    for (c = 0; c < cams; c++)
        if (owner[c] < 0) {
            uint32_t e = c, k, cnt = p[0].part.count;
            char parts[200] = "";
            while (e + 1 < cams && owner[e + 1] < 0)
                e++;
            for (k = 0; cnt && k < cnt; k++) {
                uint32_t f0 = (uint32_t)((uint64_t)k * cams / cnt);
                uint32_t f1 = (uint32_t)((uint64_t)(k + 1) * cams / cnt);
                if (f0 <= e && f1 > c && strlen(parts) < 150)
                    snprintf(parts + strlen(parts), sizeof parts - strlen(parts),
                             "%s%u/%u", parts[0] ? ", " : " (part ", k, cnt);
            }
            if (parts[0])
                strcat(parts, " missing)");
            if (e > c)
                msg(err, cap, "cameras %u..%u are in no part given%s", c, e,
                    parts);
            else
                msg(err, cap, "camera %u is in no part given%s", c, parts);
            return -1;
        }
    return 0;
}

static void close_all(part_file *p, uint32_t n)
{
    uint32_t i;
    for (i = 0; i < n; i++)
        part_file_close(&p[i]);
    free(p);
}

static int open_all(const char *const *paths, uint32_t n, part_file **out,
                    char *err, size_t cap)
{
    part_file *p = calloc(n ? n : 1, sizeof *p);
    uint32_t i;
    if (!p) {
        msg(err, cap, "out of memory");
        return -1;
    }
    for (i = 0; i < n; i++)
        p[i].fd = -1;
    for (i = 0; i < n; i++)
        if (part_file_open(&p[i], paths[i], err, cap) != 0 ||
            check_self(&p[i], err, cap) != 0 ||
            (i > 0 && check_against(&p[0], &p[i], err, cap) != 0)) {
            close_all(p, n);
            return -1;
        }
    *out = p;
    return 0;
}

/* Profile 3: the model of part f (MODL, VDIR) into m, its arrays
 * malloc'ed in *dirs, *tri. 0, or -1 with a message. */
static int model_of(part_file *f, ptlfw_model *m, int16_t (**dirs)[3],
                    uint16_t (**tri)[3], char *err, size_t cap)
{
    size_t len, i;
    uint8_t *b = global_bytes(f, PTLF_CHUNK_MODL, &len);
    memset(m, 0, sizeof *m);
    if (!b || len != 16) {
        free(b);
        msg(err, cap, "%s: no MODL chunk", f->path);
        return -1;
    }
    m->basis = b[0];
    m->coef_count = b[1];
    m->horizon = b[2];
    m->visibility = b[3];
    free(b);
    if (!m->visibility)
        return 0;
    b = global_bytes(f, PTLF_CHUNK_VDIR, &len);
    if (!b || len < 8) {
        free(b);
        msg(err, cap, "%s: no VDIR chunk", f->path);
        return -1;
    }
    m->dir_count = (uint32_t)b[0] | (uint32_t)b[1] << 8 |
                   (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
    m->dir_triangle_count = (uint32_t)b[4] | (uint32_t)b[5] << 8 |
                            (uint32_t)b[6] << 16 | (uint32_t)b[7] << 24;
    *dirs = malloc((m->dir_count ? m->dir_count : 1) * sizeof **dirs);
    *tri = malloc((m->dir_triangle_count ? m->dir_triangle_count : 1) * sizeof **tri);
    if (!*dirs || !*tri ||
        len != 8 + 8 * (size_t)m->dir_count + 6 * (size_t)m->dir_triangle_count) {
        free(b);
        msg(err, cap, "%s: VDIR unreadable", f->path);
        return -1;
    }
    for (i = 0; i < m->dir_count; i++) {
        const uint8_t *d = b + 8 + 8 * i;
        int k;
        for (k = 0; k < 3; k++)
            (*dirs)[i][k] = (int16_t)(d[2 * k] | d[2 * k + 1] << 8);
    }
    for (i = 0; i < m->dir_triangle_count; i++) {
        const uint8_t *t = b + 8 + 8 * (size_t)m->dir_count + 6 * i;
        int k;
        for (k = 0; k < 3; k++)
            (*tri)[i][k] = (uint16_t)(t[2 * k] | t[2 * k + 1] << 8);
    }
    m->dirs = (const int16_t(*)[3]) * dirs;
    m->dir_triangles = (const uint16_t(*)[3]) * tri;
    free(b);
    return 0;
}

/* Camera c's k QUAN records in part f into q. 0, or -1 with a message. */
static int quan_of(part_file *f, uint32_t c, uint32_t k, ptlfw_quan *q,
                   char *err, size_t cap)
{
    size_t len, j;
    uint8_t *b = global_bytes(f, PTLF_CHUNK_QUAN, &len);
    if (!b || len < 8 * (size_t)k * (c + 1)) {
        free(b);
        msg(err, cap, "%s: no QUAN records of camera %u", f->path, c);
        return -1;
    }
    for (j = 0; j < k; j++) {
        const uint8_t *r = b + 8 * ((size_t)k * c + j);
        q[j].scale_q24 = (uint32_t)r[0] | (uint32_t)r[1] << 8 |
                         (uint32_t)r[2] << 16 | (uint32_t)r[3] << 24;
        q[j].bias = (int16_t)(r[4] | r[5] << 8);
    }
    free(b);
    return 0;
}

int ptlf_merge(const char *const *paths, uint32_t n, const char *out,
               merge_stats *st, char *err, size_t cap)
{
    static const uint32_t types1[4] = {PTLF_CHUNK_LUMF, PTLF_CHUNK_LUMB,
                                       PTLF_CHUNK_CHRM, PTLF_CHUNK_DPTH};
    static const uint32_t types3[5] = {PTLF_CHUNK_CHRM, PTLF_CHUNK_DPTH,
                                       PTLF_CHUNK_LUMQ, PTLF_CHUNK_HNRM,
                                       PTLF_CHUNK_VISB};
    const uint32_t *types = types1;
    uint32_t ntypes = 4;
    ptlfw_model model;
    ptlfw_quan *quan = NULL;
    int16_t (*vdirs)[3] = NULL;
    uint16_t (*vtri)[3] = NULL;
    part_file *p = NULL;
    int32_t *owner = NULL;
    ptlf_camera *cams = NULL;
    ptlfw_light *lights = NULL;
    uint16_t (*tri)[3] = NULL;
    ptlfw_meta *meta = NULL;
    char (*keys)[256] = NULL;
    uint8_t **values = NULL;
    ptlfw_desc desc;
    ptlfw_options opt;
    ptlfw_writer *w = NULL;
    ptlf_info *info;
    uint32_t c, i;
    char e2[2048];
    double t0 = seconds_now();
    int rc = -1;
    memset(st, 0, sizeof *st);
    memset(&model, 0, sizeof model);
    if (n == 0) {
        msg(err, cap, "no part files");
        return -1;
    }
    for (i = 0; i < n; i++)
        if (!strcmp(paths[i], out)) {
            msg(err, cap, "%s: the output is one of the parts", out);
            return -1;
        }
    if (open_all(paths, n, &p, err, cap) != 0)
        return -1;
    info = &p[0].info;
    owner = malloc(info->camera_count * sizeof *owner);
    cams = malloc(info->camera_count * sizeof *cams);
    lights = malloc((info->light_count ? info->light_count : 1) * sizeof *lights);
    tri = malloc((info->triangle_count ? info->triangle_count : 1) * sizeof *tri);
    meta = calloc(info->meta_count ? info->meta_count : 1, sizeof *meta);
    keys = calloc(info->meta_count ? info->meta_count : 1, sizeof *keys);
    values = calloc(info->meta_count ? info->meta_count : 1, sizeof *values);
    if (!owner || !cams || !lights || !tri || !meta || !keys || !values) {
        msg(err, cap, "out of memory");
        goto out;
    }
    if (coverage(p, n, owner, err, cap) != 0)
        goto out;
    for (c = 0; c < info->camera_count; c++)
        ptlf_get_camera(&p[owner[c]].dec, c, &cams[c]);
    for (i = 0; i < info->light_count; i++)
        ptlf_get_light(&p[0].dec, i, lights[i].dir_q14, &lights[i].use);
    for (i = 0; i < info->triangle_count; i++)
        ptlf_get_triangle(&p[0].dec, i, tri[i]);
    for (i = 0; i < info->meta_count; i++) {
        uint32_t kl, vl;
        ptlf_get_meta(&p[0].dec, i, keys[i], sizeof keys[i], NULL, 0, &kl, &vl);
        values[i] = malloc(vl ? vl : 1);
        if (!values[i] ||
            ptlf_get_meta(&p[0].dec, i, keys[i], sizeof keys[i], values[i], vl,
                          &kl, &vl) != PTLF_OK) {
            msg(err, cap, "%s: cannot read metadata entry %u", p[0].path, i);
            goto out;
        }
        meta[i].key = keys[i];
        meta[i].value = values[i];
        meta[i].value_len = vl;
    }
    memset(&desc, 0, sizeof desc);
    desc.profile = info->profile;
    desc.flags = info->flags;
    desc.camera_count = info->camera_count;
    desc.cameras = cams;
    desc.tau_q14 = info->tau_q14;
    desc.light_count = info->light_count;
    desc.lights = lights;
    desc.triangle_count = info->triangle_count;
    desc.triangles = (const uint16_t(*)[3])tri;
    desc.meta_count = info->meta_count;
    desc.meta = meta;
    if (info->profile == PTLF_PROFILE_LIGHT_FIELD_MODEL) {
        /* the model of the parts (checked equal) and each camera's QUAN
         * records from the part that holds it */
        if (model_of(&p[0], &model, &vdirs, &vtri, err, cap) != 0)
            goto out;
        quan = malloc((size_t)info->camera_count * model.coef_count *
                      sizeof *quan);
        if (!quan) {
            msg(err, cap, "out of memory");
            goto out;
        }
        for (c = 0; c < info->camera_count; c++)
            if (quan_of(&p[owner[c]], c, model.coef_count,
                        quan + (size_t)c * model.coef_count, err, cap) != 0)
                goto out;
        desc.model = &model;
        desc.quan = quan;
        types = types3;
        ntypes = 5;
    }
    memset(&opt, 0, sizeof opt);
    opt.version_minor = info->version_minor;
    w = ptlfw_open(out, &desc, &opt, err, cap);
    if (!w)
        goto out;
    for (c = 0; c < info->camera_count; c++) {
        part_file *f = &p[owner[c]];
        ptlfw_stored s[5];
        uint32_t k, m = 0;
        for (k = 0; k < ntypes; k++) {
            ptlf_chunk ch;
            if ((types[k] == PTLF_CHUNK_LUMB &&
                 !(info->flags & PTLF_FLAG_HAS_BACK)) ||
                (types[k] == PTLF_CHUNK_DPTH &&
                 !(info->flags & PTLF_FLAG_HAS_DEPTH)) ||
                (types[k] == PTLF_CHUNK_HNRM && !model.horizon) ||
                (types[k] == PTLF_CHUNK_VISB && !model.visibility))
                continue;
            if (ptlf_find_chunk(&f->dec, c, types[k], &ch) != PTLF_OK) {
                msg(err, cap, "%s: camera %u: a plane is missing", f->path, c);
                goto out;
            }
            s[m].type = ch.type;
            s[m].codec = ch.codec;
            s[m].filter = ch.filter;
            s[m].crc = ch.crc;
            s[m].stored_length = ch.stored_length;
            s[m].raw_length = ch.raw_length;
            s[m].src_offset = ch.offset;
            st->copied += ch.stored_length;
            m++;
        }
        if (ptlfw_add_camera_stored(w, s, m, part_file_read, f, e2,
                                    sizeof e2) != 0) {
            msg(err, cap, "%s: camera %u: %s", f->path, c, e2);
            goto out;
        }
    }
    st->bytes = ptlfw_bytes_written(w);
    rc = ptlfw_finish(w, err, cap);
    w = NULL;
    st->parts = n;
    st->cameras = info->camera_count;
    st->seconds = seconds_now() - t0;
out:
    if (w)
        ptlfw_abort(w);
    if (values)
        for (i = 0; i < info->meta_count; i++)
            free(values[i]);
    free(values);
    free(quan);
    free(vdirs);
    free(vtri);
    free(keys);
    free(meta);
    free(tri);
    free(lights);
    free(cams);
    free(owner);
    close_all(p, n);
    return rc;
}

int ptlf_merge_status(const char *const *paths, uint32_t n, FILE *out)
{
    part_file *p = calloc(n ? n : 1, sizeof *p);
    uint8_t *done = NULL;
    uint32_t i, c, cams = 0, have = 0, ref = n;
    int ok = 1;
    char err[2048], name[96];
    if (!p)
        return 1;
    for (i = 0; i < n; i++) {
        p[i].fd = -1;
        if (access(paths[i], F_OK) != 0) {
            fprintf(out, "%s: missing\n", paths[i]);
            ok = 0;
            continue;
        }
        if (part_file_open(&p[i], paths[i], err, sizeof err) != 0 ||
            check_self(&p[i], err, sizeof err) != 0 ||
            (ref < n && check_against(&p[ref], &p[i], err, sizeof err) != 0)) {
            fprintf(out, "%s: not usable: %s\n", paths[i], err);
            part_file_close(&p[i]);
            ok = 0;
            continue;
        }
        if (ref == n) {
            ref = i;
            cams = p[i].info.camera_count;
            done = calloc(cams, 1);
        }
        fprintf(out, "%s: %s (%u cameras, %ux%u), %llu bytes\n", paths[i],
                part_name(&p[i], name, sizeof name),
                p[i].part.end - p[i].part.first, p[i].part.width,
                p[i].part.height, (unsigned long long)p[i].size);
        for (c = p[i].part.first; done && c < p[i].part.end; c++) {
            if (done[c]) {
                fprintf(out, "%s: camera %u is also in an earlier part\n",
                        paths[i], c);
                ok = 0;
            }
            done[c] = 1;
        }
    }
    if (ref == n) {
        fprintf(out, "no usable part: no camera is done\n");
        free(p);
        return 1;
    }
    for (c = 0; c < cams; c++)
        have += done[c];
    fprintf(out, "cameras done: %u of %u", have, cams);
    if (have < cams) {
        const char *sep = "; missing: ";
        ok = 0;
        for (c = 0; c < cams; c++) {
            uint32_t e = c;
            if (done[c])
                continue;
            while (e + 1 < cams && !done[e + 1])
                e++;
            if (e > c)
                fprintf(out, "%s%u..%u", sep, c, e);
            else
                fprintf(out, "%s%u", sep, c);
            sep = ", ";
            c = e;
        }
    }
    fprintf(out, "%s\n", ok ? " (complete: ready to merge)" : "");
    for (i = 0; i < n; i++)
        part_file_close(&p[i]);
    free(done);
    free(p);
    return ok ? 0 : 1;
}
