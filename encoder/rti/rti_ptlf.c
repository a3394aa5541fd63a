/*
 * rti_ptlf.c - rti_image <-> profile 4 IMAGE_MODEL containers (spec 1.2
 * §16). See rti_ptlf.h; docs/rti-formats.md has the conventions.
 */
#include "rti_ptlf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "image_file.h"
#include "relight_dir.h"
#include "rti_file.h"

/* Term j of §16.5's table for a basis is factor times term `src` of the
 * source's own order. */
typedef struct term_map {
    uint32_t src;
    double factor;
} term_map;

/* PTM: relight's and openlime's 1, x, y, x^2, xy, y^2 into HP's x^2, y^2,
 * xy, x, y, 1 (§9.2). */
static const term_map ptm_map[6] = {{3, 1}, {5, 1}, {4, 1},
                                    {1, 1}, {2, 1}, {0, 1}};
/* SH: relight's orthonormal real SH (Y00, y, z, x, xy, yz, Y20, xz, Y22)
 * into the table's (openlime's) functions: the table's term 6 is twice
 * Y20 and its term 8 is -Y22, so their coefficients are half and minus
 * the source's (§16.5). */
static const term_map sh_map[9] = {{0, 1}, {3, 1}, {2, 1},   {1, 1},  {4, 1},
                                   {7, 1}, {6, 0.5}, {5, 1}, {8, -1}};

/* The spec's basis id and the term map of im's basis. */
static int basis_of(rti_basis b, uint32_t k, uint32_t *id, term_map *map,
                    char *err, size_t cap)
{
    uint32_t j;
    for (j = 0; j < k && j < 64; j++) {
        map[j].src = j;
        map[j].factor = 1;
    }
    switch (b) {
    case RTI_BASIS_PTM:
        *id = PTLF_BASIS_PTM6;
        memcpy(map, ptm_map, sizeof ptm_map);
        return k == 6 ? 0 : -1;
    case RTI_BASIS_HSH:
        *id = PTLF_BASIS_HSH;
        return 0;
    case RTI_BASIS_SH:
        *id = PTLF_BASIS_SH;
        if (k != 9) {
            msg(err, cap, "sh with %u terms: profile 4 takes 9 (or 4)", k);
            return -1;
        }
        memcpy(map, sh_map, sizeof sh_map);
        return 0;
    case RTI_BASIS_RBF: *id = PTLF_BASIS_RBF; return 0;
    case RTI_BASIS_BILINEAR: *id = PTLF_BASIS_BILINEAR; return 0;
    }
    msg(err, cap, "unknown basis %d", (int)b);
    return -1;
}

/* Source plane p's value of a code c is S c / 255 + O. */
static void plane_lin(const rti_image *im, uint32_t p, double *S, double *O)
{
    if (im->quant == RTI_QUANT_RTI) {
        *S = im->scale[p];
        *O = im->bias[p];
    } else {
        *S = im->scale[p];
        *O = -im->bias[p] * im->scale[p];
    }
}

int rti_image_write_ptlf(const rti_image *im, const char *path,
                         const ptlfw_options *opt, double min_elevation,
                         const char *source_name, char *err, size_t cap)
{
    ptlf_image_src s;
    term_map map[64];
    uint32_t k = im->nterms, P, q, nrec, id = 0;
    size_t wh = rti_plane_size(im), n;
    double *scale = NULL, *offset = NULL, *values = NULL;
    double(*lights)[3] = NULL;
    uint8_t *planes = NULL, *rti_bytes = NULL;
    size_t rti_len = 0;
    ptlfw_meta meta[3];
    char fmt[64];
    int rc = -1;

    if (rti_image_check(im, err, cap) != 0)
        return -1;
    memset(&s, 0, sizeof s);
    if (im->colour == RTI_COLOUR_YCC || im->colour == RTI_COLOUR_MYCC) {
        msg(err, cap, "colour layout %s: profile 4 has lum (lrgb), rgb and "
                      "mrgb, not relight's ycc layouts",
            rti_colour_name(im->colour));
        return -1;
    }
    if (k > 48 || (im->colour == RTI_COLOUR_RGB && 3 * k > 48)) {
        msg(err, cap, "%u terms: profile 4 holds at most 48 planes", k);
        return -1;
    }
    if (basis_of(im->basis, k, &id, map, err, cap) != 0) {
        if (!err[0])
            msg(err, cap, "%s with %u terms is not a profile 4 basis",
                rti_basis_name(im->basis), k);
        return -1;
    }
    s.basis = id;
    s.coef_count = k;
    s.layout = im->colour == RTI_COLOUR_RGB    ? PTLF_LAYOUT_RGB
               : im->colour == RTI_COLOUR_LRGB ? PTLF_LAYOUT_LUM
                                               : PTLF_LAYOUT_MRGB;
    P = s.layout == PTLF_LAYOUT_RGB ? 3 * k : k;
    nrec = P + (s.layout == PTLF_LAYOUT_LUM ? 3u : 0u);
    if (im->basis == RTI_BASIS_HSH) {
        double e = min_elevation >= 0 ? min_elevation
                   : im->source == RTI_SOURCE_RTI_FILE
                       ? RTI_HSH_MIN_ELEVATION_RTIVIEWER
                       : RTI_HSH_MIN_ELEVATION_OPENLIME;
        s.min_lz = sin(e);
    }
    s.width = im->width;
    s.height = im->height;
    if (rti_mul_size(wh, P, &n) != 0) {
        msg(err, cap, "%u planes of %ux%u: too large", P, im->width,
            im->height);
        return -1;
    }
    scale = calloc(nrec, sizeof *scale);
    offset = calloc(nrec, sizeof *offset);
    planes = malloc(n);
    if (!scale || !offset || !planes) {
        msg(err, cap, "out of memory for %zu plane bytes", n);
        goto out;
    }
    for (q = 0; q < P; q++) {
        uint32_t src, j = s.layout == PTLF_LAYOUT_RGB ? q % k : q;
        double S, O, f = map[j].factor;
        if (s.layout == PTLF_LAYOUT_RGB)
            src = 3 * map[j].src + q / k;
        else if (s.layout == PTLF_LAYOUT_LUM)
            src = 3 + map[j].src;
        else
            src = q;
        memcpy(planes + (size_t)q * wh, rti_plane(im, src), wh);
        plane_lin(im, src, &S, &O);
        scale[q] = f * S / 255.0;
        offset[q] = f * O;
    }
    s.planes = planes;
    if (s.layout == PTLF_LAYOUT_LUM) {
        /* relight's renderer multiplies the luminance by the albedo's raw
         * byte (rti.cpp Rti::render, LRGB); openlime's shader dequantises
         * it first, which makes its image brighter than the rgb fit of the
         * same photographs (docs/rti-formats.md). */
        for (q = 0; q < 3; q++) {
            scale[P + q] = 1.0 / 255.0;
            offset[P + q] = 0;
        }
        s.chroma = im->planes; /* planes 0..2, contiguous */
    }
    s.scale = scale;
    s.offset = offset;
    if (im->nlights) {
        uint32_t i;
        lights = malloc(im->nlights * sizeof *lights);
        if (!lights) {
            msg(err, cap, "out of memory");
            goto out;
        }
        for (i = 0; i < im->nlights; i++) {
            lights[i][0] = im->lights[3 * i];
            lights[i][1] = im->lights[3 * i + 1];
            lights[i][2] = im->lights[3 * i + 2];
        }
        s.light_count = im->nlights;
        s.lights = (const double(*)[3])lights;
    }
    if (s.layout == PTLF_LAYOUT_MRGB) {
        size_t nv = (size_t)3 * (k + 1) * im->ndim, i;
        values = malloc(nv * sizeof *values);
        if (!values) {
            msg(err, cap, "out of memory");
            goto out;
        }
        for (i = 0; i < nv; i++)
            values[i] = im->basis_f[i];
        s.values = values;
        s.sample_count = im->ndim;
        if (im->basis == RTI_BASIS_RBF) {
            s.rbf_sigma = im->sigma;
            s.samples = (const double(*)[3])lights;
        } else
            s.grid = im->resolution;
    }
    /* srcf: what the container does not otherwise hold of the source. */
    if (im->source == RTI_SOURCE_RTI_FILE) {
        size_t codes = 0;
        if (rti_file_serialise(im, &rti_bytes, &rti_len, err, cap) != 0)
            goto out;
        if (rti_mul_size(wh, im->nplanes, &codes) != 0 || codes > rti_len) {
            msg(err, cap, "the .rti header does not fit its serialisation");
            goto out;
        }
        s.srcf_format = 1;
        s.srcf = rti_bytes;
        s.srcf_len = rti_len - codes;
    } else if (im->source == RTI_SOURCE_RELIGHT_DIR && im->relight.info_json) {
        s.srcf_format = 2;
        s.srcf = (const uint8_t *)im->relight.info_json;
        s.srcf_len = im->relight.info_json_len;
    }
    snprintf(fmt, sizeof fmt, "%s %s %s",
             im->source == RTI_SOURCE_RTI_FILE ? "rti" : "relight",
             rti_basis_name(im->basis), rti_colour_name(im->colour));
    meta[0].key = "producer";
    meta[0].value = (const uint8_t *)"ptlf import";
    meta[0].value_len = strlen("ptlf import");
    meta[1].key = "source";
    meta[1].value = (const uint8_t *)(source_name ? source_name : "");
    meta[1].value_len = source_name ? strlen(source_name) : 0;
    meta[2].key = "x-source-format";
    meta[2].value = (const uint8_t *)fmt;
    meta[2].value_len = strlen(fmt);
    s.meta = meta;
    s.meta_count = 3;
    rc = ptlf_image_write(path, &s, opt, err, cap);
out:
    free(scale);
    free(offset);
    free(planes);
    free(lights);
    free(values);
    free(rti_bytes);
    return rc;
}

/* ---- out of the container ------------------------------------------ */

static int status_msg(ptlf_status st, const char *what, char *err,
                      size_t cap)
{
    msg(err, cap, "%s: %s", what, ptlf_status_message(st));
    return -1;
}

/* A plane chunk of camera 0, decoded into a new buffer of want bytes. */
static uint8_t *decode_plane(ptlf_decoder *d, uint32_t type, size_t want,
                             const char *name, char *err, size_t cap)
{
    ptlf_chunk c;
    uint8_t *buf;
    ptlf_status st = ptlf_find_chunk(d, 0, type, &c);
    if (st != PTLF_OK) {
        status_msg(st, name, err, cap);
        return NULL;
    }
    if (c.raw_length != want) {
        msg(err, cap, "%s: %llu bytes, %zu expected", name,
            (unsigned long long)c.raw_length, want);
        return NULL;
    }
    buf = malloc(want + (size_t)c.stored_length);
    if (!buf) {
        msg(err, cap, "%s: out of memory", name);
        return NULL;
    }
    st = ptlf_decode_chunk(d, &c, buf, want + (size_t)c.stored_length, 0);
    if (st != PTLF_OK) {
        free(buf);
        status_msg(st, name, err, cap);
        return NULL;
    }
    return buf;
}

/* The raw bytes of a global RAW chunk, in place; NULL when absent. */
static const uint8_t *global_bytes(ptlf_decoder *d, uint32_t type,
                                   size_t *len)
{
    ptlf_chunk c;
    const uint8_t *p;
    if (ptlf_find_chunk(d, PTLF_GLOBAL, type, &c) != PTLF_OK ||
        ptlf_chunk_in_place(d, &c, &p, 0) != PTLF_OK)
        return NULL;
    *len = (size_t)c.raw_length;
    return p;
}

static int32_t le32(const uint8_t *p)
{
    return (int32_t)((uint32_t)p[0] | (uint32_t)p[1] << 8 |
                     (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24);
}

int rti_image_from_ptlf(ptlf_decoder *d, rti_quant qv, rti_image *im,
                        char *err, size_t cap)
{
    ptlf_info info;
    ptlf_model_info m;
    ptlf_camera cam;
    term_map map[64];
    rti_basis b;
    uint32_t k, P, q, i, id;
    size_t wh, n;
    uint8_t *lumq = NULL, *chrm = NULL;
    const uint8_t *src = NULL;
    size_t srclen = 0;
    rti_image js;
    int have_js = 0;
    ptlf_status st;

    memset(im, 0, sizeof *im);
    memset(&js, 0, sizeof js);
    if ((st = ptlf_get_info(d, &info)) != PTLF_OK)
        return status_msg(st, "header", err, cap);
    if (info.profile != 4) {
        msg(err, cap, "profile %u: only profile 4 IMAGE_MODEL files (an "
                      "imported .rti or relight folder) export to these "
                      "formats", info.profile);
        return -1;
    }
    if ((st = ptlf_get_model(d, &m)) != PTLF_OK)
        return status_msg(st, "MODL", err, cap);
    if ((st = ptlf_get_camera(d, 0, &cam)) != PTLF_OK)
        return status_msg(st, "CAMS", err, cap);
    switch (m.basis) {
    case PTLF_BASIS_PTM6: b = RTI_BASIS_PTM; break;
    case PTLF_BASIS_HSH: b = RTI_BASIS_HSH; break;
    case PTLF_BASIS_SH: b = RTI_BASIS_SH; break;
    case PTLF_BASIS_RBF: b = RTI_BASIS_RBF; break;
    case PTLF_BASIS_BILINEAR: b = RTI_BASIS_BILINEAR; break;
    default:
        msg(err, cap, "MODL basis %u (QUAD9) has no counterpart in .rti or "
                      "relight folders", m.basis);
        return -1;
    }
    k = m.coef_count;
    if (b == RTI_BASIS_SH && k != 9) {
        msg(err, cap, "MODL: sh with %u terms; relight writes 9", k);
        return -1;
    }
    if (basis_of(b, k, &id, map, err, cap) != 0)
        return -1;
    P = m.plane_count;
    im->width = cam.width;
    im->height = cam.height;
    im->basis = b;
    im->nterms = k;
    im->quant = qv;
    im->colour = m.layout == PTLF_LAYOUT_RGB   ? RTI_COLOUR_RGB
                 : m.layout == PTLF_LAYOUT_LUM ? RTI_COLOUR_LRGB
                                               : RTI_COLOUR_MRGB;
    im->nplanes = m.layout == PTLF_LAYOUT_LUM ? k + 3 : P;
    wh = rti_plane_size(im);
    if (rti_mul_size(wh, P, &n) != 0) {
        msg(err, cap, "LUMQ: %u planes of %ux%u too large", P, cam.width,
            cam.height);
        return -1;
    }
    if (rti_image_alloc(im, err, cap) != 0)
        return -1;
    if (!(lumq = decode_plane(d, PTLF_CHUNK_LUMQ, n, "LUMQ", err, cap)))
        goto fail;
    if (m.layout == PTLF_LAYOUT_LUM &&
        !(chrm = decode_plane(d, PTLF_CHUNK_CHRM, 3 * wh, "CHRM", err, cap)))
        goto fail;
    /* relight's own info.json (srcf format 2) keeps what the q20 basis
     * and the rounded K do not: the basis ranges, sigma, quality. */
    src = global_bytes(d, PTLF_CHUNK_SRCF, &srclen);
    if (src && srclen > 8 && le32(src) == 2 &&
        relight_info_parse((const char *)src + 8, srclen - 8, &js, err,
                           cap) == 0)
        have_js = 1;
    err[0] = 0;
    for (q = 0; q < P; q++) {
        uint32_t dst, j = m.layout == PTLF_LAYOUT_RGB ? q % k : q;
        int32_t s24, o24;
        double f = map[j].factor, S, O;
        if ((st = ptlf_get_qlin(d, q, &s24, &o24)) != PTLF_OK) {
            status_msg(st, "QLIN", err, cap);
            goto fail;
        }
        if (m.layout == PTLF_LAYOUT_RGB)
            dst = 3 * map[j].src + q / k;
        else if (m.layout == PTLF_LAYOUT_LUM)
            dst = 3 + map[j].src;
        else
            dst = q;
        memcpy(rti_plane(im, dst), lumq + (size_t)q * wh, wh);
        /* value = (s c + o) / 2^24 of the table's term = f x the source's */
        S = 255.0 * s24 / 16777216.0 / f;
        O = o24 / 16777216.0 / f;
        im->scale[dst] = S;
        im->bias[dst] = qv == RTI_QUANT_RTI ? O : (S != 0 ? -O / S : 0);
    }
    if (m.layout == PTLF_LAYOUT_LUM) {
        memcpy(im->planes, chrm, 3 * wh);
        for (q = 0; q < 3; q++) {
            int32_t s24, o24;
            double S, O;
            if ((st = ptlf_get_qlin(d, P + q, &s24, &o24)) != PTLF_OK) {
                status_msg(st, "QLIN", err, cap);
                goto fail;
            }
            S = 255.0 * s24 / 16777216.0;
            O = o24 / 16777216.0;
            if (fabs(S - 1) < 1e-6 && O == 0)
                S = 1; /* 1/255 in q24: the raw byte */
            im->scale[q] = S;
            im->bias[q] = qv == RTI_QUANT_RTI ? O : (S != 0 ? -O / S : 0);
        }
    }
    if (info.light_count) {
        im->nlights = info.light_count;
        im->lights = malloc((size_t)3 * im->nlights * sizeof *im->lights);
        if (!im->lights) {
            msg(err, cap, "out of memory");
            goto fail;
        }
        for (i = 0; i < im->nlights; i++) {
            int16_t l[3];
            uint8_t use;
            if ((st = ptlf_get_light(d, i, l, &use)) != PTLF_OK) {
                status_msg(st, "LGHT", err, cap);
                goto fail;
            }
            im->lights[3 * i] = l[0] / 16384.0;
            im->lights[3 * i + 1] = l[1] / 16384.0;
            im->lights[3 * i + 2] = l[2] / 16384.0;
        }
    }
    if (m.layout == PTLF_LAYOUT_MRGB) {
        size_t len = 0, nv, off;
        const uint8_t *bt = global_bytes(d, PTLF_CHUNK_BTAB, &len);
        uint32_t N = m.sample_count, p;
        nv = (size_t)3 * (k + 1) * N;
        off = 16 + (m.basis == PTLF_BASIS_RBF ? 8 * (size_t)N : 0);
        if (!bt || len != off + 4 * nv) {
            msg(err, cap, "BTAB: not readable in place (%zu bytes)", len);
            goto fail;
        }
        im->ndim = N;
        im->basis_f = malloc(nv * sizeof *im->basis_f);
        im->basis_u8 = malloc(nv);
        im->range = calloc(k, sizeof *im->range);
        if (!im->basis_f || !im->basis_u8 || !im->range) {
            msg(err, cap, "out of memory");
            goto fail;
        }
        for (i = 0; i < nv; i++)
            im->basis_f[i] = (float)(le32(bt + off + 4 * i) / 1048576.0);
        if (m.basis == PTLF_BASIS_RBF) {
            /* the samples are the capture lights (relight's basis
             * dimension); K = 2^16 / sigma^2 */
            free(im->lights);
            im->nlights = N;
            im->lights = malloc((size_t)3 * N * sizeof *im->lights);
            if (!im->lights) {
                msg(err, cap, "out of memory");
                goto fail;
            }
            for (i = 0; i < 3 * N; i++) {
                const uint8_t *r = bt + 16 + 8 * (i / 3) + 2 * (i % 3);
                im->lights[i] = (int16_t)(r[0] | r[1] << 8) / 16384.0;
            }
            im->sigma = have_js ? js.sigma : sqrt(65536.0 / m.rbf_k_q16);
        } else
            im->resolution = m.grid;
        /* materials.bin: row 0 byte/255, row p + 1 (byte - 127) / range */
        for (p = 0; p < k; p++) {
            double mx = 0;
            size_t o = (size_t)(p + 1) * N * 3;
            if (have_js && js.range && js.nplanes == k) {
                im->range[p] = js.range[p];
            } else {
                for (i = 0; i < 3 * N; i++)
                    mx = fmax(mx, fabs(im->basis_f[o + i]));
                im->range[p] = mx > 0 ? 127.0 / mx : 1;
            }
            for (i = 0; i < 3 * N; i++) {
                long v = lround(im->basis_f[o + i] * im->range[p] + 127);
                im->basis_u8[o + i] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
            }
        }
        for (i = 0; i < 3 * N; i++) {
            long v = lround(im->basis_f[i] * 255);
            im->basis_u8[i] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
        }
    }
    if (have_js)
        im->relight.quality = js.relight.quality;
    im->source = RTI_SOURCE_NONE;
    free(lumq);
    free(chrm);
    rti_image_free(&js);
    if (rti_image_check(im, err, cap) != 0) {
        rti_image_free(im);
        return -1;
    }
    return 0;
fail:
    free(lumq);
    free(chrm);
    rti_image_free(&js);
    rti_image_free(im);
    return -1;
}

int rti_file_bytes_from_ptlf(ptlf_decoder *d, uint8_t **data, size_t *size,
                             char *err, size_t cap)
{
    rti_image im, back;
    const uint8_t *src;
    size_t srclen = 0, wh, codes, x;
    uint32_t t, c, T;
    uint8_t *buf, *o;
    int rc;

    if (rti_image_from_ptlf(d, RTI_QUANT_RTI, &im, err, cap) != 0)
        return -1;
    if (im.basis != RTI_BASIS_HSH || im.colour != RTI_COLOUR_RGB) {
        msg(err, cap, ".rti holds HSH in RGB (what RTIViewer reads); this "
                      "file is %s %s: export it to a relight folder",
            rti_basis_name(im.basis), rti_colour_name(im.colour));
        rti_image_free(&im);
        return -1;
    }
    src = global_bytes(d, PTLF_CHUNK_SRCF, &srclen);
    if (!src || srclen <= 8 || le32(src) != 1) {
        /* not from a .rti: a new header from the scales (relight's form) */
        rc = rti_file_serialise(&im, data, size, err, cap);
        rti_image_free(&im);
        return rc;
    }
    /* The source's header and float arrays as they were, then per pixel
     * R's terms, G's, B's (docs/rti-formats.md). */
    wh = rti_plane_size(&im);
    T = im.nterms;
    codes = wh * im.nplanes;
    buf = malloc(srclen - 8 + codes);
    if (!buf) {
        msg(err, cap, "out of memory");
        rti_image_free(&im);
        return -1;
    }
    memcpy(buf, src + 8, srclen - 8);
    o = buf + srclen - 8;
    for (x = 0; x < wh; x++)
        for (c = 0; c < 3; c++)
            for (t = 0; t < T; t++)
                *o++ = rti_plane(&im, 3 * t + c)[x];
    rti_image_free(&im);
    /* what we emit must read back as the same model */
    memset(&back, 0, sizeof back);
    if (rti_file_parse(buf, srclen - 8 + codes, &back, err, cap) != 0) {
        free(buf);
        return -1;
    }
    rti_image_free(&back);
    *data = buf;
    *size = srclen - 8 + codes;
    return 0;
}
