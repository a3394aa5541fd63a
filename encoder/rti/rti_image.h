/*
 * rti_image.h - one relightable image with a named per-pixel basis, in
 * memory: what the source-format readers (.rti: rti_file.h; relight
 * folders: relight_dir.h) produce and their writers consume.
 *
 * Conventions (docs/rti-formats.md has the sources):
 *
 * - planes: nplanes planes of width*height u8 codes, plane-major, rows TOP
 *   to bottom, columns left to right (src_rows_bottom_up records whether
 *   the source stored them the other way; no reader here has to flip).
 * - plane order: relight's. RGB: plane 3*t + c is term t of channel c
 *   (c = 0 R, 1 G, 2 B). LRGB: planes 0..2 the RGB albedo, plane 3 + t
 *   luminance term t. MRGB (RBF, bilinear): plane p is PCA coefficient p;
 *   its colour comes from basis row p + 1. YCC: like RGB, channel 0 is Y.
 *   MYCC: the first 3*yccplanes[1] planes interleave Y, Cb, Cr (plane
 *   3*t + c), the rest are Y only (relight's rti.cpp render, openlime's
 *   MYCC shader).
 * - term order per basis: PTM 1, x, y, x^2, xy, y^2 (relight, openlime;
 *   HP's .ptm is x^2, y^2, xy, x, y, 1); HSH 4/9/16 as RTIViewer's and
 *   openlime's; SH 9 as the source (relight and openlime differ; see the
 *   doc). Light directions as the source states them: x right, y up
 *   (towards row 0), z towards the camera (measured, see the doc).
 * - scale/bias exactly as the source states them, per plane, with the
 *   convention they belong to (quant): a value is never re-derived unless
 *   a writer of the other convention is asked for it.
 */
#ifndef PTLF_RTI_IMAGE_H
#define PTLF_RTI_IMAGE_H

#include <stddef.h>
#include <stdint.h>

#define RTI_MAX_DIMENSION 32768u
#define RTI_MAX_PLANES 192u       /* 64 terms x 3 channels */
#define RTI_MAX_LIGHTS 4096u
#define RTI_MAX_RESOLUTION 256u   /* bilinear basis grid side */
#define RTI_MAX_PLANE_BYTES (1ull << 32) /* nplanes*width*height, 4 GiB */

typedef enum rti_basis {
    RTI_BASIS_PTM = 0, /* biquadratic polynomial, 6 terms */
    RTI_BASIS_HSH,     /* hemispherical harmonics, 4, 9 or 16 terms */
    RTI_BASIS_SH,      /* spherical harmonics, 9 terms */
    RTI_BASIS_RBF,     /* PCA basis over the capture lights + Gaussian RBF */
    RTI_BASIS_BILINEAR /* PCA basis on a resolution^2 octahedral grid */
} rti_basis;

typedef enum rti_colour {
    RTI_COLOUR_RGB = 0, /* a term set per channel */
    RTI_COLOUR_LRGB,    /* luminance terms + an RGB albedo */
    RTI_COLOUR_YCC,     /* like RGB, channels Y Cb Cr */
    RTI_COLOUR_MRGB,    /* shared coefficients, per-channel basis */
    RTI_COLOUR_MYCC     /* MRGB in YCC with yccplanes[] planes per channel */
} rti_colour;

typedef enum rti_quant {
    RTI_QUANT_RTI = 0, /* .rti:    v = c/255 * scale + bias */
    RTI_QUANT_RELIGHT  /* relight: v = (c/255 - bias) * scale */
} rti_quant;

typedef enum rti_source {
    RTI_SOURCE_NONE = 0, /* built in memory */
    RTI_SOURCE_RTI_FILE,
    RTI_SOURCE_RELIGHT_DIR
} rti_source;

/* What a .rti writer needs to reproduce the file byte for byte. */
typedef struct rti_file_meta {
    char *header;        /* every byte before the scales, verbatim */
    size_t header_len;
    uint32_t rti_type;   /* 3: HSH */
    uint32_t bands;      /* 3 */
    uint32_t basis_type; /* 2: RGB channels separate */
    uint32_t elem_size;  /* 1 byte per term */
} rti_file_meta;

/* What a relight writer keeps from the source folder. */
typedef struct relight_meta {
    int quality;         /* info.json "quality", 0 when absent */
    char format[8];      /* "jpg" */
    char *info_json;     /* the source info.json, verbatim (NUL-terminated) */
    size_t info_json_len;
} relight_meta;

typedef struct rti_image {
    uint32_t width, height;
    rti_basis basis;
    rti_colour colour;
    uint32_t nterms;  /* basis terms per channel (PTM 6, HSH 4/9/16, SH 9);
                         for MRGB/MYCC the number of PCA coefficients */
    uint32_t nplanes; /* u8 planes */
    rti_quant quant;
    double *scale, *bias; /* nplanes each */
    uint8_t *planes;      /* nplanes * width * height */
    int src_rows_bottom_up; /* 0: the source stores rows top first */

    uint32_t nlights;
    double *lights; /* 3 * nlights, x y z per light, as the source states */

    /* RBF / BILINEAR (MRGB, MYCC): the basis of (nplanes + 1) rows of
     * ndim x 3 values; row 0 the mean (byte/255), row p + 1 plane p's
     * (byte - 127) / range[p]. */
    uint32_t ndim;       /* nlights (RBF) or resolution^2 (BILINEAR) */
    uint8_t *basis_u8;   /* (nplanes + 1) * ndim * 3 bytes, as stored */
    float *basis_f;      /* the same, decoded */
    double *range;       /* nplanes, NULL when the source has none */
    double sigma;        /* RBF: Gaussian width (0 when not stated) */
    uint32_t resolution; /* BILINEAR grid side */
    uint32_t yccplanes[3];

    /* materials.bin as found (relight writes one for every type; only
     * MRGB/MYCC read it), so a writer can reproduce it. */
    uint8_t *materials_bin;
    size_t materials_bin_len;

    rti_source source;
    rti_file_meta rti;
    relight_meta relight;
} rti_image;

const char *rti_basis_name(rti_basis b);   /* "ptm", "hsh", ... */
const char *rti_colour_name(rti_colour c); /* "rgb", "lrgb", ... */
const char *rti_quant_name(rti_quant q);

/* a*b (and *c) into *out, -1 on overflow of size_t or > RTI_MAX_PLANE_BYTES. */
int rti_mul_size(size_t a, size_t b, size_t *out);

/* Bytes of one plane and of all planes. */
static inline size_t rti_plane_size(const rti_image *im)
{
    return (size_t)im->width * im->height;
}
static inline uint8_t *rti_plane(const rti_image *im, uint32_t p)
{
    return im->planes + (size_t)p * rti_plane_size(im);
}

/* Check the model is self-consistent (counts, layout for its basis and
 * colour, finite scale/bias, basis table sizes). 0, or -1 with a message. */
int rti_image_check(const rti_image *im, char *err, size_t cap);
/* The same without requiring planes and the basis table (a parsed header
 * whose data is still to be read). */
int rti_image_check_header(const rti_image *im, char *err, size_t cap);

/* The real coefficient a code stands for, in the image's own convention. */
double rti_dequant(const rti_image *im, uint32_t plane, uint8_t code);

/* Allocate whichever of planes, scale, bias (zeroed) is still NULL, for
 * the counts already set;
 * 0 or -1 with a message (sizes are checked for overflow first). */
int rti_image_alloc(rti_image *im, char *err, size_t cap);
void rti_image_free(rti_image *im);

/* The whole of a source file (a .rti, an info.json, a plane JPEG), at most
 * max bytes, into a new buffer of *n bytes. NULL with a message naming the
 * file on failure; *missing (when given) says the file does not exist. */
uint8_t *rti_read_file(const char *path, unsigned long long max, size_t *n,
                       int *missing, char *err, size_t cap);

#endif
