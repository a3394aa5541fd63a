/*
 * rti_image.c - see rti_image.h: names, size arithmetic, the consistency
 * check every reader runs before it returns and every writer before it
 * writes, allocation.
 */
#include "rti_image.h"
#include "diag.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *rti_basis_name(rti_basis b)
{
    switch (b) {
    case RTI_BASIS_PTM: return "ptm";
    case RTI_BASIS_HSH: return "hsh";
    case RTI_BASIS_SH: return "sh";
    case RTI_BASIS_RBF: return "rbf";
    case RTI_BASIS_BILINEAR: return "bilinear";
    }
    return "?";
}

const char *rti_colour_name(rti_colour c)
{
    switch (c) {
    case RTI_COLOUR_RGB: return "rgb";
    case RTI_COLOUR_LRGB: return "lrgb";
    case RTI_COLOUR_YCC: return "ycc";
    case RTI_COLOUR_MRGB: return "mrgb";
    case RTI_COLOUR_MYCC: return "mycc";
    }
    return "?";
}

const char *rti_quant_name(rti_quant q)
{
    return q == RTI_QUANT_RTI ? "c/255*scale+bias" : "(c/255-bias)*scale";
}

int rti_mul_size(size_t a, size_t b, size_t *out)
{
    if (a != 0 && b > SIZE_MAX / a)
        return -1;
    if ((unsigned long long)(a * b) > RTI_MAX_PLANE_BYTES)
        return -1;
    *out = a * b;
    return 0;
}

double rti_dequant(const rti_image *im, uint32_t p, uint8_t code)
{
    double c = code / 255.0;
    if (im->quant == RTI_QUANT_RTI)
        return c * im->scale[p] + im->bias[p];
    return (c - im->bias[p]) * im->scale[p];
}

static int terms_ok(rti_basis b, uint32_t n)
{
    switch (b) {
    case RTI_BASIS_PTM: return n == 6;
    case RTI_BASIS_HSH: return n == 4 || n == 9 || n == 16;
    case RTI_BASIS_SH: return n == 9;
    case RTI_BASIS_RBF:
    case RTI_BASIS_BILINEAR: return n >= 1 && n <= RTI_MAX_PLANES;
    }
    return 0;
}

static int check(const rti_image *im, int full, char *err, size_t cap)
{
    uint32_t p, want;
    size_t n;
    int pca = im->basis == RTI_BASIS_RBF || im->basis == RTI_BASIS_BILINEAR;
    if (im->width < 1 || im->height < 1 || im->width > RTI_MAX_DIMENSION ||
        im->height > RTI_MAX_DIMENSION) {
        msg(err, cap, "size %ux%u out of range (1..%u)", im->width,
            im->height, RTI_MAX_DIMENSION);
        return -1;
    }
    if (im->nplanes < 1 || im->nplanes > RTI_MAX_PLANES ||
        rti_mul_size(rti_plane_size(im), im->nplanes, &n) != 0) {
        msg(err, cap, "%u planes of %ux%u: out of range", im->nplanes,
            im->width, im->height);
        return -1;
    }
    if (pca != (im->colour == RTI_COLOUR_MRGB || im->colour == RTI_COLOUR_MYCC)) {
        msg(err, cap, "basis %s cannot have colour layout %s (rbf and "
                      "bilinear go with mrgb/mycc, the polynomials with "
                      "rgb/lrgb/ycc)",
            rti_basis_name(im->basis), rti_colour_name(im->colour));
        return -1;
    }
    if (!terms_ok(im->basis, im->nterms)) {
        msg(err, cap, "%u terms is not a %s basis", im->nterms,
            rti_basis_name(im->basis));
        return -1;
    }
    switch (im->colour) {
    case RTI_COLOUR_RGB:
    case RTI_COLOUR_YCC: want = 3 * im->nterms; break;
    case RTI_COLOUR_LRGB: want = 3 + im->nterms; break;
    case RTI_COLOUR_MRGB: want = im->nterms; break;
    case RTI_COLOUR_MYCC:
        want = im->yccplanes[0] + im->yccplanes[1] + im->yccplanes[2];
        if (im->yccplanes[1] != im->yccplanes[2] ||
            im->yccplanes[1] > im->yccplanes[0]) {
            msg(err, cap, "yccplanes %u %u %u: the chroma counts must be "
                          "equal and at most the luma count",
                im->yccplanes[0], im->yccplanes[1], im->yccplanes[2]);
            return -1;
        }
        break;
    default:
        msg(err, cap, "unknown colour layout %d", (int)im->colour);
        return -1;
    }
    if (want != im->nplanes) {
        msg(err, cap, "%s %s with %u terms needs %u planes, not %u",
            rti_basis_name(im->basis), rti_colour_name(im->colour),
            im->nterms, want, im->nplanes);
        return -1;
    }
    if ((full && !im->planes) || !im->scale || !im->bias) {
        msg(err, cap, "planes, scale or bias missing");
        return -1;
    }
    for (p = 0; p < im->nplanes; p++)
        if (!isfinite(im->scale[p]) || !isfinite(im->bias[p]) ||
            fabs(im->scale[p]) > 1e30 || fabs(im->bias[p]) > 1e30) {
            msg(err, cap, "plane %u: scale %g / bias %g not finite", p,
                im->scale[p], im->bias[p]);
            return -1;
        }
    if (im->nlights > RTI_MAX_LIGHTS || (im->nlights && !im->lights)) {
        msg(err, cap, "%u lights: out of range (0..%u)", im->nlights,
            RTI_MAX_LIGHTS);
        return -1;
    }
    for (p = 0; p < 3 * im->nlights; p++)
        if (!isfinite(im->lights[p]) || fabs(im->lights[p]) > 2) {
            msg(err, cap, "light %u: component %g is not a direction", p / 3,
                im->lights[p]);
            return -1;
        }
    if (pca) {
        if (im->basis == RTI_BASIS_RBF) {
            if (im->nlights < 1 || im->ndim != im->nlights) {
                msg(err, cap, "rbf needs the capture lights (%u) as its "
                              "basis dimension (%u)", im->nlights, im->ndim);
                return -1;
            }
            if (!isfinite(im->sigma) || im->sigma <= 0 || im->sigma > 100) {
                msg(err, cap, "rbf sigma %g is not a positive width",
                    im->sigma);
                return -1;
            }
        } else if (im->resolution < 2 ||
                   im->resolution > RTI_MAX_RESOLUTION ||
                   im->ndim != im->resolution * im->resolution) {
            msg(err, cap, "bilinear resolution %u out of range (2..%u)",
                im->resolution, RTI_MAX_RESOLUTION);
            return -1;
        }
        if ((full && (!im->basis_u8 || !im->basis_f)) || !im->range) {
            msg(err, cap, "%s %s needs its basis table and ranges",
                rti_basis_name(im->basis), rti_colour_name(im->colour));
            return -1;
        }
        for (p = 0; p < im->nplanes; p++)
            if (!isfinite(im->range[p]) || im->range[p] == 0 ||
                fabs(im->range[p]) > 1e30) {
                msg(err, cap, "plane %u: basis range %g is not a finite "
                              "non-zero number", p, im->range[p]);
                return -1;
            }
    }
    return 0;
}

int rti_image_check(const rti_image *im, char *err, size_t cap)
{
    return check(im, 1, err, cap);
}

int rti_image_check_header(const rti_image *im, char *err, size_t cap)
{
    return check(im, 0, err, cap);
}

int rti_image_alloc(rti_image *im, char *err, size_t cap)
{
    size_t n;
    if (rti_mul_size(rti_plane_size(im), im->nplanes, &n) != 0 ||
        im->nplanes > RTI_MAX_PLANES) {
        msg(err, cap, "%u planes of %ux%u: too large", im->nplanes,
            im->width, im->height);
        return -1;
    }
    if (!im->planes)
        im->planes = malloc(n ? n : 1);
    if (!im->scale)
        im->scale = calloc(im->nplanes ? im->nplanes : 1, sizeof *im->scale);
    if (!im->bias)
        im->bias = calloc(im->nplanes ? im->nplanes : 1, sizeof *im->bias);
    if (!im->planes || !im->scale || !im->bias) {
        msg(err, cap, "out of memory for %u planes of %ux%u", im->nplanes,
            im->width, im->height);
        return -1;
    }
    return 0;
}

void rti_image_free(rti_image *im)
{
    free(im->scale);
    free(im->bias);
    free(im->planes);
    free(im->lights);
    free(im->basis_u8);
    free(im->basis_f);
    free(im->range);
    free(im->materials_bin);
    free(im->rti.header);
    free(im->relight.info_json);
    memset(im, 0, sizeof *im);
}

uint8_t *rti_read_file(const char *path, unsigned long long max, size_t *n,
                       int *missing, char *err, size_t cap)
{
    FILE *f = fopen(path, "rb");
    uint8_t *buf;
    long len;
    if (missing)
        *missing = 0;
    if (!f) {
        if (missing)
            *missing = errno == ENOENT;
        msg(err, cap, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 ||
        fseek(f, 0, SEEK_SET) != 0) {
        msg(err, cap, "%s: not a regular file", path);
        fclose(f);
        return NULL;
    }
    if ((unsigned long long)len > max) {
        msg(err, cap, "%s: %ld bytes: too large (over %llu)", path, len,
            max);
        fclose(f);
        return NULL;
    }
    buf = malloc(len > 0 ? (size_t)len : 1);
    if (!buf || fread(buf, 1, (size_t)len, f) != (size_t)len) {
        msg(err, cap, "%s: cannot read", path);
        free(buf);
        fclose(f);
        return NULL;
    }
    fclose(f);
    *n = (size_t)len;
    return buf;
}
