/*
 * rti_file.c - see rti_file.h. The header is read line by line (each line
 * ends with LF, optionally CR LF) because its bytes are kept verbatim for
 * the writer; every count is checked, and every size product is checked
 * for overflow, before anything is allocated; the payload must be exactly
 * as long as the header says.
 */
#define _POSIX_C_SOURCE 200809L
#include "rti_file.h"
#include "atomic_file.h"
#include "diag.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RTI_MAX_HEADER 4096   /* comment lines included */
#define RTI_MAX_LINE 256
#define RTI_MAX_FILE (1ull << 33)

typedef struct cursor {
    const uint8_t *p;
    size_t n, pos;
} cursor;

/* The next line into buf (without its CR LF / LF); -1 at the end of the
 * data, on a line longer than RTI_MAX_LINE, a NUL or other control byte,
 * or past RTI_MAX_HEADER. */
static int next_line(cursor *c, char *buf, size_t cap, const char **why)
{
    size_t len = 0;
    while (c->pos < c->n && c->p[c->pos] != '\n') {
        uint8_t b = c->p[c->pos];
        if (c->pos >= RTI_MAX_HEADER) {
            *why = "header longer than 4096 bytes";
            return -1;
        }
        if (b == '\r' && c->pos + 1 < c->n && c->p[c->pos + 1] == '\n') {
            c->pos++;
            continue;
        }
        if ((b < 0x20 && b != '\t') || b == 0x7f) {
            *why = "control byte in a header line";
            return -1;
        }
        if (len + 1 >= cap) {
            *why = "header line too long";
            return -1;
        }
        buf[len++] = (char)b;
        c->pos++;
    }
    if (c->pos >= c->n) {
        *why = "file ends inside the header";
        return -1;
    }
    c->pos++; /* the LF */
    buf[len] = 0;
    return 0;
}

/* Exactly n unsigned decimal integers separated by spaces or tabs, each at
 * most max. */
static int parse_uints(const char *s, uint32_t *v, int n, uint32_t max)
{
    int k;
    for (k = 0; k < n; k++) {
        unsigned long long x = 0;
        int digits = 0;
        while (*s == ' ' || *s == '\t')
            s++;
        while (*s >= '0' && *s <= '9') {
            x = x * 10 + (unsigned)(*s++ - '0');
            if (x > max)
                return -1;
            digits++;
        }
        if (!digits || (*s && *s != ' ' && *s != '\t'))
            return -1;
        v[k] = (uint32_t)x;
    }
    while (*s == ' ' || *s == '\t')
        s++;
    return *s ? -1 : 0;
}

static float get_f32(const uint8_t *b)
{
    uint32_t u = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 |
                 (uint32_t)b[3] << 24;
    float f;
    memcpy(&f, &u, 4);
    return f;
}

static void put_f32(uint8_t *b, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    b[0] = (uint8_t)u;
    b[1] = (uint8_t)(u >> 8);
    b[2] = (uint8_t)(u >> 16);
    b[3] = (uint8_t)(u >> 24);
}

static const char *type_name(uint32_t t)
{
    switch (t) {
    case 0: return "reserved";
    case 1: return "PTM";
    case 2: return "SH";
    case 3: return "HSH";
    case 4: return "adaptive basis";
    }
    return "unknown";
}

int rti_file_parse(const uint8_t *data, size_t size, rti_image *im,
                   char *err, size_t cap)
{
    cursor c = {data, size, 0};
    char line[RTI_MAX_LINE + 1];
    const char *why = "";
    uint32_t type, dims[3], basis[3], t, b;
    size_t plane, need, i, tail;
    int lines = 0;
    memset(im, 0, sizeof *im);
    if (size < 1 || data[0] != '#') {
        msg(err, cap, "not a .rti file (the first line is not a '#' line "
                      "such as #HSH1.2)");
        return -1;
    }
    for (;;) {
        size_t start = c.pos;
        if (next_line(&c, line, sizeof line, &why) != 0) {
            msg(err, cap, "header line %d: %s", lines + 1, why);
            return -1;
        }
        lines++;
        if (line[0] != '#') {
            c.pos = start;
            break;
        }
    }
    if (next_line(&c, line, sizeof line, &why) != 0 ||
        parse_uints(line, &type, 1, 1000) != 0) {
        msg(err, cap, "header line %d (RTI type): %s", lines + 1,
            *why ? why : "not one unsigned integer");
        return -1;
    }
    if (type != 3) {
        msg(err, cap, "RTI type %u (%s): only type 3, hemispherical "
                      "harmonics, has a payload layout RTIViewer and "
                      "relight read", type, type_name(type));
        return -1;
    }
    if (next_line(&c, line, sizeof line, &why) != 0 ||
        parse_uints(line, dims, 3, 0xffffffffu) != 0) {
        msg(err, cap, "header line %d (width height bands): %s", lines + 2,
            *why ? why : "not three unsigned integers");
        return -1;
    }
    if (next_line(&c, line, sizeof line, &why) != 0 ||
        parse_uints(line, basis, 3, 0xffffffffu) != 0) {
        msg(err, cap, "header line %d (terms basis-type element-size): %s",
            lines + 3, *why ? why : "not three unsigned integers");
        return -1;
    }
    if (dims[0] < 1 || dims[1] < 1 || dims[0] > RTI_MAX_DIMENSION ||
        dims[1] > RTI_MAX_DIMENSION) {
        msg(err, cap, "width/height %ux%u out of range (1..%u)", dims[0],
            dims[1], RTI_MAX_DIMENSION);
        return -1;
    }
    if (dims[2] != 3) {
        msg(err, cap, "%u colour bands: only 3 (RGB) are defined for HSH "
                      ".rti files", dims[2]);
        return -1;
    }
    if (basis[0] != 4 && basis[0] != 9 && basis[0] != 16) {
        msg(err, cap, "%u basis terms: HSH has 4, 9 or 16 (orders 2-4)",
            basis[0]);
        return -1;
    }
    if (basis[1] != 2) {
        msg(err, cap, "basis type %u: only 2 (RGB bands fitted separately) "
                      "is defined for HSH", basis[1]);
        return -1;
    }
    if (basis[2] != 1) {
        msg(err, cap, "element size %u: only 1 byte per term is defined",
            basis[2]);
        return -1;
    }
    t = basis[0];
    b = dims[2];
    im->width = dims[0];
    im->height = dims[1];
    im->basis = RTI_BASIS_HSH;
    im->colour = RTI_COLOUR_RGB;
    im->nterms = t;
    im->nplanes = t * b;
    im->quant = RTI_QUANT_RTI;
    im->source = RTI_SOURCE_RTI_FILE;
    im->rti.rti_type = type;
    im->rti.bands = b;
    im->rti.basis_type = basis[1];
    im->rti.elem_size = basis[2];
    plane = rti_plane_size(im);
    if (rti_mul_size(plane, im->nplanes, &need) != 0) {
        msg(err, cap, "%ux%u x %u planes: too large", im->width, im->height,
            im->nplanes);
        return -1;
    }
    tail = size - c.pos;
    if (tail < (size_t)8 * t) {
        msg(err, cap, "truncated: %zu bytes after the header, the %u scales "
                      "and %u biases need %u",
            tail, t, t, 8 * t);
        return -1;
    }
    if (tail - (size_t)8 * t != need) {
        msg(err, cap, "payload %s: %zu bytes, but %ux%u x %u bands x %u "
                      "terms x 1 byte is %zu",
            tail - (size_t)8 * t < need ? "truncated" : "too long",
            tail - (size_t)8 * t, im->width, im->height, b, t, need);
        return -1;
    }
    if (rti_image_alloc(im, err, cap) != 0)
        goto fail;
    im->rti.header = malloc(c.pos + 1);
    if (!im->rti.header) {
        msg(err, cap, "out of memory");
        goto fail;
    }
    memcpy(im->rti.header, data, c.pos);
    im->rti.header[c.pos] = 0;
    im->rti.header_len = c.pos;
    for (i = 0; i < t; i++) {
        float s = get_f32(data + c.pos + 4 * i),
              o = get_f32(data + c.pos + 4 * (t + i));
        uint32_t ch;
        if (!isfinite(s) || !isfinite(o)) {
            msg(err, cap, "term %zu: %s %g is not finite", i,
                isfinite(s) ? "bias" : "scale", isfinite(s) ? o : s);
            goto fail;
        }
        for (ch = 0; ch < b; ch++) {
            im->scale[3 * i + ch] = s;
            im->bias[3 * i + ch] = o;
        }
    }
    {
        const uint8_t *src = data + c.pos + (size_t)8 * t;
        uint32_t k, ch;
        size_t px;
        for (px = 0; px < plane; px++)
            for (ch = 0; ch < b; ch++)
                for (k = 0; k < t; k++)
                    im->planes[(size_t)(3 * k + ch) * plane + px] = *src++;
    }
    if (rti_image_check(im, err, cap) != 0)
        goto fail;
    return 0;
fail:
    rti_image_free(im);
    return -1;
}

int rti_file_read(const char *path, rti_image *out, char *err, size_t cap)
{
    char sub[512];
    size_t n = 0;
    uint8_t *buf;
    int rc;
    memset(out, 0, sizeof *out);
    if (!(buf = rti_read_file(path, RTI_MAX_FILE, &n, NULL, err, cap)))
        return -1;
    rc = rti_file_parse(buf, n, out, sub, sizeof sub);
    if (rc != 0)
        msg(err, cap, "%s: %s", path, sub);
    free(buf);
    return rc;
}

/* The header the source had, if it still describes the image. */
static int source_header_fits(const rti_image *im)
{
    const char *s, *end;
    uint32_t v[3], lineno = 0, w = 0, h = 0, t = 0;
    if (im->source != RTI_SOURCE_RTI_FILE || !im->rti.header)
        return 0;
    s = im->rti.header;
    end = s + im->rti.header_len;
    /* the three numeric lines after the comments */
    while (s < end) {
        const char *nl = memchr(s, '\n', (size_t)(end - s));
        char buf[RTI_MAX_LINE + 1];
        size_t len;
        if (!nl)
            return 0;
        len = (size_t)(nl - s);
        if (len && s[len - 1] == '\r')
            len--;
        if (len > RTI_MAX_LINE)
            return 0;
        memcpy(buf, s, len);
        buf[len] = 0;
        s = nl + 1;
        if (buf[0] == '#')
            continue;
        lineno++;
        if (lineno == 2 && parse_uints(buf, v, 3, 0xffffffffu) == 0)
            w = v[0], h = v[1];
        if (lineno == 3 && parse_uints(buf, v, 3, 0xffffffffu) == 0)
            t = v[0];
    }
    return lineno == 3 && w == im->width && h == im->height &&
           t == im->nterms;
}

int rti_file_serialise(const rti_image *im, uint8_t **data, size_t *size,
                       char *err, size_t cap)
{
    char head[256];
    const char *h;
    size_t hl, plane, need, total, px;
    uint32_t t, k, ch;
    uint8_t *out, *dst;
    *data = NULL;
    *size = 0;
    if (rti_image_check(im, err, cap) != 0)
        return -1;
    if (im->basis != RTI_BASIS_HSH || im->colour != RTI_COLOUR_RGB) {
        msg(err, cap, "a .rti holds HSH RGB; this image is %s %s",
            rti_basis_name(im->basis), rti_colour_name(im->colour));
        return -1;
    }
    t = im->nterms;
    for (k = 0; k < t; k++)
        for (ch = 1; ch < 3; ch++)
            if (im->scale[3 * k + ch] != im->scale[3 * k] ||
                im->bias[3 * k + ch] != im->bias[3 * k]) {
                msg(err, cap, "term %u: channels have different scale/bias "
                              "(%g/%g vs %g/%g); a .rti has one pair per "
                              "term", k, im->scale[3 * k], im->bias[3 * k],
                    im->scale[3 * k + ch], im->bias[3 * k + ch]);
                return -1;
            }
    if (source_header_fits(im)) {
        h = im->rti.header;
        hl = im->rti.header_len;
    } else {
        int n = snprintf(head, sizeof head, "#HSH1.2\n3\n%u %u 3\n%u 2 1\n",
                         im->width, im->height, t);
        h = head;
        hl = (size_t)n;
    }
    plane = rti_plane_size(im);
    if (rti_mul_size(plane, im->nplanes, &need) != 0 ||
        need > SIZE_MAX - hl - 8 * (size_t)t) {
        msg(err, cap, "too large");
        return -1;
    }
    total = hl + 8 * (size_t)t + need;
    out = malloc(total);
    if (!out) {
        msg(err, cap, "out of memory for %zu bytes", total);
        return -1;
    }
    memcpy(out, h, hl);
    for (k = 0; k < t; k++) {
        double s = im->scale[3 * k], b = im->bias[3 * k];
        if (im->quant == RTI_QUANT_RELIGHT)
            b = -b * s; /* (c/255 - b) s = c/255 s + (-b s) */
        if (!isfinite((float)s) || !isfinite((float)b)) {
            msg(err, cap, "term %u: scale/bias do not fit a float32", k);
            free(out);
            return -1;
        }
        put_f32(out + hl + 4 * k, (float)s);
        put_f32(out + hl + 4 * (t + k), (float)b);
    }
    dst = out + hl + 8 * (size_t)t;
    for (px = 0; px < plane; px++)
        for (ch = 0; ch < 3; ch++)
            for (k = 0; k < t; k++)
                *dst++ = im->planes[(size_t)(3 * k + ch) * plane + px];
    *data = out;
    *size = total;
    return 0;
}

int rti_file_write(const char *path, const rti_image *im, char *err,
                   size_t cap)
{
    uint8_t *data;
    size_t n;
    int rc;
    char sub[512];
    if (rti_file_serialise(im, &data, &n, sub, sizeof sub) != 0) {
        msg(err, cap, "%s: %s", path, sub);
        return -1;
    }
    rc = atomic_file_write_all(path, data, n, err, cap);
    free(data);
    return rc;
}
