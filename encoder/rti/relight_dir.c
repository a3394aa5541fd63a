/*
 * relight_dir.c - see relight_dir.h. info.json through cJSON; every field
 * is type-checked and range-checked, the arrays' lengths are checked
 * against nplanes before anything is copied, the plane files against the
 * JPEG count nplanes implies.
 */
#define _POSIX_C_SOURCE 200809L
#include "relight_dir.h"
#include "diag.h"
#include "relight_jpeg.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#define RELIGHT_MAX_FILE (256u << 20) /* one plane JPEG or materials.bin */

static const cJSON *field(const cJSON *o, const char *name)
{
    return cJSON_GetObjectItemCaseSensitive(o, name);
}

/* An integer field in lo..hi; absent: *v = dflt when dflt >= 0, else an
 * error. */
static int get_uint(const cJSON *o, const char *name, long lo, long hi,
                    long dflt, uint32_t *v, char *err, size_t cap)
{
    const cJSON *f = field(o, name);
    double d;
    if (!f) {
        if (dflt >= 0) {
            *v = (uint32_t)dflt;
            return 0;
        }
        msg(err, cap, "info.json: \"%s\" is missing", name);
        return -1;
    }
    if (!cJSON_IsNumber(f)) {
        msg(err, cap, "info.json: \"%s\" is not a number", name);
        return -1;
    }
    d = f->valuedouble;
    if (!isfinite(d) || d != floor(d) || d < (double)lo || d > (double)hi) {
        msg(err, cap, "info.json: \"%s\" = %g is not an integer in %ld..%ld",
            name, d, lo, hi);
        return -1;
    }
    *v = (uint32_t)d;
    return 0;
}

/* A number array of exactly n finite values (n == 0: any length up to
 * max, returned in *got) into a malloc'd double array. */
static int get_array(const cJSON *o, const char *name, const char *where,
                     uint32_t n, uint32_t max, double **out, uint32_t *got,
                     char *err, size_t cap)
{
    const cJSON *a = field(o, name), *e;
    int len;
    uint32_t i = 0;
    *out = NULL;
    if (!a) {
        msg(err, cap, "info.json: %s\"%s\" is missing", where, name);
        return -1;
    }
    if (!cJSON_IsArray(a)) {
        msg(err, cap, "info.json: %s\"%s\" is not an array", where, name);
        return -1;
    }
    len = cJSON_GetArraySize(a);
    if (n ? (uint32_t)len != n : (uint32_t)len > max) {
        if (n)
            msg(err, cap, "info.json: %s\"%s\" has %d values, nplanes "
                          "implies %u", where, name, len, n);
        else
            msg(err, cap, "info.json: %s\"%s\" has %d values (at most %u)",
                where, name, len, max);
        return -1;
    }
    *out = malloc(((size_t)len + 1) * sizeof **out);
    if (!*out) {
        msg(err, cap, "out of memory");
        return -1;
    }
    cJSON_ArrayForEach(e, a) {
        if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble) ||
            fabs(e->valuedouble) > 1e30) {
            msg(err, cap, "info.json: %s\"%s\"[%u] is not a finite number",
                where, name, i);
            free(*out);
            *out = NULL;
            return -1;
        }
        (*out)[i++] = e->valuedouble;
    }
    if (got)
        *got = (uint32_t)len;
    return 0;
}

static int name_index(const char *s, const char *const *names, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!strcmp(s, names[i]))
            return i;
    return -1;
}

int relight_basis_decode(rti_image *im, char *err, size_t cap)
{
    size_t n = ((size_t)im->nplanes + 1) * im->ndim * 3, row = (size_t)im->ndim * 3, i;
    free(im->basis_f);
    im->basis_f = malloc(n * sizeof *im->basis_f);
    if (!im->basis_f) {
        msg(err, cap, "out of memory for the basis");
        return -1;
    }
    for (i = 0; i < n; i++) {
        size_t p = i / row;
        im->basis_f[i] = p == 0 ? (float)(im->basis_u8[i] / 255.0)
                                : (float)((im->basis_u8[i] - 127.0) /
                                          im->range[p - 1]);
    }
    return 0;
}

static const char *const type_names[] = {"ptm", "hsh", "sh", "rbf",
                                         "bilinear"};
static const char *const colour_names[] = {"rgb", "lrgb", "ycc", "mrgb",
                                           "mycc"};

static int parse_root(const cJSON *root, rti_image *im, char *err, size_t cap)
{
    const cJSON *f, *mats, *m;
    int k;
    uint32_t nl = 0;
    if (!cJSON_IsObject(root)) {
        msg(err, cap, "info.json: not a JSON object");
        return -1;
    }
    if (get_uint(root, "width", 1, RTI_MAX_DIMENSION, -1, &im->width, err,
                 cap) ||
        get_uint(root, "height", 1, RTI_MAX_DIMENSION, -1, &im->height, err,
                 cap))
        return -1;
    f = field(root, "format");
    strcpy(im->relight.format, "jpg");
    if (f && (!cJSON_IsString(f) || strcmp(f->valuestring, "jpg"))) {
        msg(err, cap, "info.json: \"format\" %s%.16s%s: only jpg planes are "
                      "supported",
            cJSON_IsString(f) ? "'" : "", cJSON_IsString(f) ? f->valuestring : "(not a string)",
            cJSON_IsString(f) ? "'" : "");
        return -1;
    }
    f = field(root, "type");
    if (!cJSON_IsString(f)) {
        msg(err, cap, "info.json: \"type\" is missing or not a string");
        return -1;
    }
    if ((k = name_index(f->valuestring, type_names, 5)) < 0) {
        msg(err, cap, "info.json: \"type\" '%.32s' is not a supported basis "
                      "(ptm, hsh, sh, rbf, bilinear)", f->valuestring);
        return -1;
    }
    im->basis = (rti_basis)k;
    f = field(root, "colorspace");
    if (!cJSON_IsString(f)) {
        msg(err, cap, "info.json: \"colorspace\" is missing or not a string");
        return -1;
    }
    if ((k = name_index(f->valuestring, colour_names, 5)) < 0) {
        msg(err, cap, "info.json: \"colorspace\" '%.32s' is not one of rgb, "
                      "lrgb, ycc, mrgb, mycc", f->valuestring);
        return -1;
    }
    im->colour = (rti_colour)k;
    if (im->colour == RTI_COLOUR_MYCC || field(root, "yccplanes")) {
        double *y;
        uint32_t i;
        if (get_array(root, "yccplanes", "", 3, 3, &y, NULL, err, cap))
            return -1;
        for (i = 0; i < 3; i++) {
            if (y[i] < 0 || y[i] > RTI_MAX_PLANES || y[i] != floor(y[i])) {
                msg(err, cap, "info.json: \"yccplanes\"[%u] = %g is not a "
                              "plane count", i, y[i]);
                free(y);
                return -1;
            }
            im->yccplanes[i] = (uint32_t)y[i];
        }
        free(y);
    }
    if (im->colour == RTI_COLOUR_MYCC) {
        uint32_t n = im->yccplanes[0] + im->yccplanes[1] + im->yccplanes[2];
        if (get_uint(root, "nplanes", 1, RTI_MAX_PLANES, n, &im->nplanes, err,
                     cap))
            return -1;
        if (im->nplanes != n) {
            msg(err, cap, "info.json: \"nplanes\" %u disagrees with "
                          "\"yccplanes\" (%u)", im->nplanes, n);
            return -1;
        }
    } else if (get_uint(root, "nplanes", 1, RTI_MAX_PLANES, -1, &im->nplanes,
                        err, cap))
        return -1;
    switch (im->colour) {
    case RTI_COLOUR_RGB:
    case RTI_COLOUR_YCC:
        if (im->nplanes % 3) {
            msg(err, cap, "info.json: \"nplanes\" %u is not a multiple of 3 "
                          "(%s)", im->nplanes, rti_colour_name(im->colour));
            return -1;
        }
        im->nterms = im->nplanes / 3;
        break;
    case RTI_COLOUR_LRGB:
        if (im->nplanes <= 3) {
            msg(err, cap, "info.json: \"nplanes\" %u: lrgb needs 3 albedo "
                          "planes and luminance terms", im->nplanes);
            return -1;
        }
        im->nterms = im->nplanes - 3;
        break;
    default:
        im->nterms = im->nplanes;
    }
    {
        uint32_t q;
        if (get_uint(root, "quality", 0, 100, 0, &q, err, cap))
            return -1;
        im->relight.quality = (int)q;
    }
    if (field(root, "lights")) {
        if (get_array(root, "lights", "", 0, 3 * RTI_MAX_LIGHTS, &im->lights,
                      &nl, err, cap))
            return -1;
        if (nl % 3) {
            msg(err, cap, "info.json: \"lights\" has %u values, not x y z "
                          "triples", nl);
            return -1;
        }
        im->nlights = nl / 3;
    }
    if (im->basis == RTI_BASIS_RBF) {
        f = field(root, "sigma");
        if (!cJSON_IsNumber(f)) {
            msg(err, cap, "info.json: rbf needs a numeric \"sigma\"");
            return -1;
        }
        im->sigma = f->valuedouble;
        if (im->nlights < 1) {
            msg(err, cap, "info.json: rbf needs the capture \"lights\"");
            return -1;
        }
        im->ndim = im->nlights;
    } else if ((f = field(root, "sigma")) && cJSON_IsNumber(f))
        im->sigma = f->valuedouble;
    if (im->basis == RTI_BASIS_BILINEAR) {
        if (get_uint(root, "resolution", 2, RTI_MAX_RESOLUTION, -1,
                     &im->resolution, err, cap))
            return -1;
        im->ndim = im->resolution * im->resolution;
    }
    mats = field(root, "materials");
    if (!cJSON_IsArray(mats) || cJSON_GetArraySize(mats) != 1 ||
        !cJSON_IsObject(m = cJSON_GetArrayItem(mats, 0))) {
        msg(err, cap, "info.json: \"materials\" must be an array of one "
                      "object (scale, bias, range)");
        return -1;
    }
    if (get_array(m, "scale", "materials[0].", im->nplanes, 0, &im->scale,
                  NULL, err, cap) ||
        get_array(m, "bias", "materials[0].", im->nplanes, 0, &im->bias,
                  NULL, err, cap))
        return -1;
    if (field(m, "range") &&
        get_array(m, "range", "materials[0].", im->nplanes, 0, &im->range,
                  NULL, err, cap))
        return -1;
    im->quant = RTI_QUANT_RELIGHT;
    im->source = RTI_SOURCE_RELIGHT_DIR;
    if (rti_image_check_header(im, err, cap) != 0) {
        char sub[256];
        snprintf(sub, sizeof sub, "%s", err ? err : "");
        msg(err, cap, "info.json: %s", sub);
        return -1;
    }
    /* An inline basis (older relight): ints 0..255. */
    f = field(root, "basis");
    if (f && (im->colour == RTI_COLOUR_MRGB || im->colour == RTI_COLOUR_MYCC)) {
        size_t want = ((size_t)im->nplanes + 1) * im->ndim * 3, i = 0;
        const cJSON *e;
        if (!cJSON_IsArray(f) || (size_t)cJSON_GetArraySize(f) != want) {
            msg(err, cap, "info.json: \"basis\" must be %zu numbers "
                          "((nplanes + 1) x %u x 3)", want, im->ndim);
            return -1;
        }
        im->basis_u8 = malloc(want);
        if (!im->basis_u8) {
            msg(err, cap, "out of memory");
            return -1;
        }
        cJSON_ArrayForEach(e, f) {
            if (!cJSON_IsNumber(e) || e->valuedouble < 0 ||
                e->valuedouble > 255 || e->valuedouble != floor(e->valuedouble)) {
                msg(err, cap, "info.json: \"basis\"[%zu] is not a byte", i);
                return -1;
            }
            im->basis_u8[i++] = (uint8_t)e->valuedouble;
        }
        if (relight_basis_decode(im, err, cap) != 0)
            return -1;
    }
    return 0;
}

int relight_info_parse(const char *json, size_t n, rti_image *im, char *err,
                       size_t cap)
{
    cJSON *root;
    int rc;
    memset(im, 0, sizeof *im);
    if (n > RELIGHT_MAX_JSON) {
        msg(err, cap, "info.json: %zu bytes: too large", n);
        return -1;
    }
    root = cJSON_ParseWithLength(json, n);
    if (!root) {
        const char *at = cJSON_GetErrorPtr();
        long off = at && at >= json && at <= json + n ? (long)(at - json) : -1;
        msg(err, cap, "info.json: not valid JSON (near byte %ld)", off);
        return -1;
    }
    rc = parse_root(root, im, err, cap);
    cJSON_Delete(root);
    if (rc != 0) {
        rti_image_free(im);
        return -1;
    }
    im->relight.info_json = malloc(n + 1);
    if (im->relight.info_json) {
        memcpy(im->relight.info_json, json, n);
        im->relight.info_json[n] = 0;
        im->relight.info_json_len = n;
    }
    return 0;
}

int relight_dir_read(const char *dir, rti_image *im, char *err, size_t cap)
{
    char path[4096], sub[512];
    uint8_t *data = NULL, *rgb = NULL;
    size_t n = 0, plane;
    uint32_t j, njpegs;
    int missing;
    memset(im, 0, sizeof *im);
    snprintf(path, sizeof path, "%s/info.json", dir);
    if (!(data = rti_read_file(path, RELIGHT_MAX_JSON, &n, NULL, err, cap)))
        return -1;
    if (relight_info_parse((const char *)data, n, im, sub, sizeof sub) != 0) {
        msg(err, cap, "%s: %s", dir, sub);
        free(data);
        return -1;
    }
    free(data);
    data = NULL;
    /* materials.bin: the basis of mrgb/mycc; kept as found otherwise. */
    snprintf(path, sizeof path, "%s/materials.bin", dir);
    data = rti_read_file(path, RELIGHT_MAX_FILE, &n, &missing, sub, sizeof sub);
    if (data) {
        im->materials_bin = data;
        im->materials_bin_len = n;
        data = NULL;
    } else if (!missing) {
        msg(err, cap, "%s", sub);
        goto fail;
    }
    if ((im->colour == RTI_COLOUR_MRGB || im->colour == RTI_COLOUR_MYCC) &&
        !im->basis_u8) {
        size_t want = ((size_t)im->nplanes + 1) * im->ndim * 3;
        if (!im->materials_bin) {
            msg(err, cap, "%s: %s needs its basis: no \"basis\" in info.json "
                          "and no materials.bin", path,
                rti_colour_name(im->colour));
            goto fail;
        }
        if (im->materials_bin_len != want) {
            msg(err, cap, "%s: %zu bytes, but (nplanes %u + 1) x %u %s x 3 "
                          "is %zu", path, im->materials_bin_len, im->nplanes,
                im->ndim, im->basis == RTI_BASIS_RBF ? "lights" : "grid points",
                want);
            goto fail;
        }
        im->basis_u8 = malloc(want);
        if (!im->basis_u8) {
            msg(err, cap, "out of memory");
            goto fail;
        }
        memcpy(im->basis_u8, im->materials_bin, want);
        if (relight_basis_decode(im, err, cap) != 0)
            goto fail;
    }
    /* plane_0.jpg's size before anything image-sized is allocated: a
     * header that lies about width/height costs no memory */
    {
        uint32_t jw, jh;
        snprintf(path, sizeof path, "%s/plane_0.jpg", dir);
        if (!(data = rti_read_file(path, RELIGHT_MAX_FILE, &n, &missing, sub,
                           sizeof sub))) {
            if (missing)
                msg(err, cap, "%s: missing: info.json \"nplanes\" %u "
                              "implies %u plane JPEGs", path, im->nplanes,
                    (im->nplanes + 2) / 3);
            else
                msg(err, cap, "%s", sub);
            goto fail;
        }
        if (relight_jpeg_size(path, data, n, &jw, &jh, err, cap) != 0)
            goto fail;
        if (jw != im->width || jh != im->height) {
            msg(err, cap, "%s: JPEG is %ux%u, info.json width/height say "
                          "%ux%u", path, jw, jh, im->width, im->height);
            goto fail;
        }
        free(data);
        data = NULL;
    }
    if (rti_image_alloc(im, err, cap) != 0)
        goto fail;
    plane = rti_plane_size(im);
    njpegs = (im->nplanes + 2) / 3;
    rgb = malloc(plane * 3);
    if (!rgb) {
        msg(err, cap, "out of memory");
        goto fail;
    }
    for (j = 0; j < njpegs; j++) {
        uint32_t c;
        size_t i;
        snprintf(path, sizeof path, "%s/plane_%u.jpg", dir, j);
        if (!(data = rti_read_file(path, RELIGHT_MAX_FILE, &n, &missing, sub,
                           sizeof sub))) {
            if (missing)
                msg(err, cap, "%s: missing: info.json \"nplanes\" %u implies "
                              "%u plane JPEGs", path, im->nplanes, njpegs);
            else
                msg(err, cap, "%s", sub);
            goto fail;
        }
        if (relight_jpeg_decode(path, data, n, im->width, im->height, rgb,
                                err, cap) != 0)
            goto fail;
        free(data);
        data = NULL;
        for (c = 0; c < 3 && 3 * j + c < im->nplanes; c++) {
            uint8_t *dst = rti_plane(im, 3 * j + c);
            for (i = 0; i < plane; i++)
                dst[i] = rgb[3 * i + c];
        }
    }
    snprintf(path, sizeof path, "%s/plane_%u.jpg", dir, njpegs);
    if (access(path, F_OK) == 0) {
        msg(err, cap, "%s exists: info.json \"nplanes\" %u implies only %u "
                      "plane JPEGs (plane_0..plane_%u)", path, im->nplanes,
            njpegs, njpegs - 1);
        goto fail;
    }
    free(rgb);
    if (rti_image_check(im, sub, sizeof sub) != 0) {
        msg(err, cap, "%s: %s", dir, sub);
        rti_image_free(im);
        return -1;
    }
    return 0;
fail:
    free(data);
    free(rgb);
    rti_image_free(im);
    return -1;
}

/* ---- writer ---- */

static int write_file(const char *path, const void *buf, size_t n, char *err,
                      size_t cap)
{
    int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0644);
    const uint8_t *p = buf;
    if (fd < 0) {
        msg(err, cap, "%s: cannot create: %s", path, strerror(errno));
        return -1;
    }
    while (n) {
        ssize_t w = write(fd, p, n);
        if (w <= 0) {
            msg(err, cap, "%s: write failed: %s", path, strerror(errno));
            close(fd);
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    if (fsync(fd) != 0 || close(fd) != 0) {
        msg(err, cap, "%s: cannot finish: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

/* Remove the files this writer makes in dir, then dir. */
static void remove_tmp(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char p[4400];
    if (d) {
        while ((e = readdir(d)))
            if (e->d_name[0] != '.') {
                snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
                unlink(p);
            }
        closedir(d);
    }
    rmdir(dir);
}

static int dir_state(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    if (!d)
        return errno == ENOENT ? 0 : -1; /* 0 absent */
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            n++;
    closedir(d);
    return n ? 2 : 1; /* 1 empty, 2 not empty */
}

/* A number printed with the fewest of 15..17 significant digits that read
 * back to the same double (cJSON's own printing accepts 1 ulp off). */
static cJSON *num(double d)
{
    char b[40];
    int prec;
    for (prec = 15; prec <= 17; prec++) {
        snprintf(b, sizeof b, "%.*g", prec, d);
        if (strtod(b, NULL) == d)
            break;
    }
    return cJSON_CreateRaw(b);
}

static cJSON *nums(const double *v, uint32_t n)
{
    cJSON *a = cJSON_CreateArray();
    uint32_t i;
    for (i = 0; a && i < n; i++)
        cJSON_AddItemToArray(a, num(v[i]));
    return a;
}

static char *info_json(const rti_image *im, const double *scale,
                       const double *bias, int quality)
{
    cJSON *root = cJSON_CreateObject(), *mats, *m;
    char *s;
    if (!root)
        return NULL;
    cJSON_AddNumberToObject(root, "width", im->width);
    cJSON_AddNumberToObject(root, "height", im->height);
    cJSON_AddStringToObject(root, "format", "jpg");
    cJSON_AddStringToObject(root, "type", rti_basis_name(im->basis));
    cJSON_AddStringToObject(root, "colorspace", rti_colour_name(im->colour));
    if (im->basis == RTI_BASIS_RBF || im->sigma > 0)
        cJSON_AddItemToObject(root, "sigma", num(im->sigma));
    if (im->nlights)
        cJSON_AddItemToObject(root, "lights", nums(im->lights, 3 * im->nlights));
    cJSON_AddNumberToObject(root, "nplanes", im->nplanes);
    if (im->colour == RTI_COLOUR_MYCC || im->yccplanes[0] ||
        im->yccplanes[1] || im->yccplanes[2]) {
        int y[3] = {(int)im->yccplanes[0], (int)im->yccplanes[1],
                    (int)im->yccplanes[2]};
        cJSON_AddItemToObject(root, "yccplanes", cJSON_CreateIntArray(y, 3));
    }
    if (im->basis == RTI_BASIS_BILINEAR)
        cJSON_AddNumberToObject(root, "resolution", im->resolution);
    cJSON_AddNumberToObject(root, "quality", quality);
    /* The basis inline as well as in materials.bin: the openlime ShaderRTI
     * and relight Rti::loadJSON versions read take it from info.json
     * ("basis"), newer relight writes only materials.bin. */
    if (im->basis_u8) {
        size_t n = ((size_t)im->nplanes + 1) * im->ndim * 3, i;
        cJSON *b = cJSON_AddArrayToObject(root, "basis");
        for (i = 0; b && i < n; i++)
            cJSON_AddItemToArray(b, cJSON_CreateNumber(im->basis_u8[i]));
    }
    mats = cJSON_AddArrayToObject(root, "materials");
    m = cJSON_CreateObject();
    cJSON_AddItemToArray(mats, m);
    if (im->range)
        cJSON_AddItemToObject(m, "range", nums(im->range, im->nplanes));
    cJSON_AddItemToObject(m, "scale", nums(scale, im->nplanes));
    cJSON_AddItemToObject(m, "bias", nums(bias, im->nplanes));
    s = cJSON_PrintUnformatted(root);
    cJSON_Delete(root);
    return s;
}

char *relight_info_serialise(const rti_image *im, int quality, char *err,
                             size_t cap)
{
    double *scale, *bias;
    char *json = NULL;
    uint32_t p;
    if (rti_image_check_header(im, err, cap) != 0)
        return NULL;
    scale = malloc(im->nplanes * sizeof *scale);
    bias = malloc(im->nplanes * sizeof *bias);
    if (!scale || !bias) {
        msg(err, cap, "out of memory");
        goto done;
    }
    for (p = 0; p < im->nplanes; p++) {
        scale[p] = im->scale[p];
        bias[p] = im->bias[p];
        if (im->quant == RTI_QUANT_RTI) {
            if (im->scale[p] == 0) {
                msg(err, cap, "plane %u has scale 0: not expressible as "
                              "(c/255 - bias) * scale", p);
                goto done;
            }
            bias[p] = -im->bias[p] / im->scale[p];
        }
    }
    if (!(json = info_json(im, scale, bias, quality)))
        msg(err, cap, "out of memory");
done:
    free(scale);
    free(bias);
    return json;
}

int relight_dir_write(const char *dir, const rti_image *im, int quality,
                      char *err, size_t cap)
{
    char tmp[4096], path[4200], sub[512];
    uint8_t *rgb = NULL, *jpg = NULL;
    char *json = NULL;
    size_t plane, len, i;
    uint32_t j, njpegs;
    int st;
    if (rti_image_check(im, sub, sizeof sub) != 0) {
        msg(err, cap, "%s: %s", dir, sub);
        return -1;
    }
    if (quality == 0)
        quality = im->relight.quality ? im->relight.quality : 95;
    if (quality < 1 || quality > 100) {
        msg(err, cap, "%s: JPEG quality %d out of range (1..100)", dir,
            quality);
        return -1;
    }
    st = dir_state(dir);
    if (st < 0 || st == 2) {
        msg(err, cap, "%s: %s", dir, st < 0 ? "cannot be read" :
                                              "exists and is not empty");
        return -1;
    }
    if (!(json = relight_info_serialise(im, quality, sub, sizeof sub))) {
        msg(err, cap, "%s: %s", dir, sub);
        return -1;
    }
    plane = rti_plane_size(im);
    rgb = malloc(plane * 3);
    if (!rgb) {
        msg(err, cap, "out of memory");
        goto fail0;
    }
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", dir, (long)getpid());
    if (mkdir(tmp, 0755) != 0) {
        msg(err, cap, "%s: cannot create: %s", tmp, strerror(errno));
        goto fail0;
    }
    snprintf(path, sizeof path, "%s/info.json", tmp);
    if (write_file(path, json, strlen(json), err, cap) != 0)
        goto fail;
    njpegs = (im->nplanes + 2) / 3;
    for (j = 0; j < njpegs; j++) {
        uint32_t c;
        memset(rgb, 0, plane * 3);
        for (c = 0; c < 3 && 3 * j + c < im->nplanes; c++) {
            const uint8_t *src = rti_plane(im, 3 * j + c);
            for (i = 0; i < plane; i++)
                rgb[3 * i + c] = src[i];
        }
        if (relight_jpeg_encode(rgb, im->width, im->height, quality, &jpg,
                                &len, err, cap) != 0)
            goto fail;
        snprintf(path, sizeof path, "%s/plane_%u.jpg", tmp, j);
        if (write_file(path, jpg, len, err, cap) != 0)
            goto fail;
        free(jpg);
        jpg = NULL;
    }
    {
        const uint8_t *mb = im->materials_bin;
        size_t mn = im->materials_bin_len;
        if (im->basis_u8) {
            mb = im->basis_u8;
            mn = ((size_t)im->nplanes + 1) * im->ndim * 3;
        }
        snprintf(path, sizeof path, "%s/materials.bin", tmp);
        if (mb && write_file(path, mb, mn, err, cap) != 0)
            goto fail;
    }
    if (st == 1 && rmdir(dir) != 0) {
        msg(err, cap, "%s: cannot replace the empty folder: %s", dir,
            strerror(errno));
        goto fail;
    }
    if (rename(tmp, dir) != 0) {
        msg(err, cap, "%s: cannot rename %s into place: %s", dir, tmp,
            strerror(errno));
        goto fail;
    }
    { /* the rename itself made durable, as atomic_file does */
        char parent[4096], *slash;
        int fd;
        snprintf(parent, sizeof parent, "%s", dir);
        slash = strrchr(parent, '/');
        if (slash == parent)
            slash[1] = 0;
        else if (slash)
            *slash = 0;
        else
            strcpy(parent, ".");
        if ((fd = open(parent, O_RDONLY)) >= 0) {
            fsync(fd);
            close(fd);
        }
    }
    free(rgb);
    free(json);
    return 0;
fail:
    remove_tmp(tmp);
fail0:
    free(jpg);
    free(rgb);
    free(json);
    return -1;
}
