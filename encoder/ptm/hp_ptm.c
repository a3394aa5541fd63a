/*
 * hp_ptm.c - see hp_ptm.h. The header is tokenised rather than read line
 * by line: writers disagree on whether width and height, or the six scales,
 * share a line (shared/notes/ptm-format.md). Every count and size in the
 * header is checked against the bytes actually present before use.
 */
#define _POSIX_C_SOURCE 200809L
#include "hp_ptm.h"
#include "diag.h"

#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jpeglib.h>

#include "atomic_file.h"

#define MAX_HEADER 65536 /* a real header is ~100 bytes; JPEG adds 8 lines */

typedef struct cursor {
    const uint8_t *p;
    size_t n, pos;
} cursor;

static int is_space(uint8_t c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' ||
           c == '\v';
}

/* Next whitespace-separated token into buf; 0 or -1 at end / too long. */
static int token(cursor *c, char *buf, size_t cap)
{
    size_t len = 0;
    while (c->pos < c->n && c->pos < MAX_HEADER && is_space(c->p[c->pos]))
        c->pos++;
    if (c->pos >= c->n || c->pos >= MAX_HEADER)
        return -1;
    while (c->pos < c->n && !is_space(c->p[c->pos])) {
        if (len + 1 >= cap || c->p[c->pos] < 0x20 || c->p[c->pos] > 0x7e)
            return -1;
        buf[len++] = (char)c->p[c->pos++];
    }
    buf[len] = 0;
    return 0;
}

/* After the last header token: the rest of its line, then the newline. */
static int end_of_line(cursor *c)
{
    while (c->pos < c->n && (c->p[c->pos] == ' ' || c->p[c->pos] == '\t' ||
                             c->p[c->pos] == '\r'))
        c->pos++;
    if (c->pos >= c->n || c->p[c->pos] != '\n')
        return -1;
    c->pos++;
    return 0;
}

static int read_double(cursor *c, double *v)
{
    char t[64], *end;
    if (token(c, t, sizeof t) != 0)
        return -1;
    errno = 0;
    *v = strtod(t, &end);
    return (*end || errno || !isfinite(*v)) ? -1 : 0;
}

static int read_long(cursor *c, long *v)
{
    char t[32], *end;
    if (token(c, t, sizeof t) != 0)
        return -1;
    errno = 0;
    *v = strtol(t, &end, 10);
    return (*end || errno) ? -1 : 0;
}

/* File rows run bottom to top: flip a plane in place. */
static void flip_rows(uint8_t *p, uint32_t w, uint32_t h)
{
    uint32_t y;
    uint8_t *tmp = malloc(w);
    if (!tmp)
        return;
    for (y = 0; y < h / 2; y++) {
        uint8_t *a = p + (size_t)y * w, *b = p + (size_t)(h - 1 - y) * w;
        memcpy(tmp, a, w);
        memcpy(a, b, w);
        memcpy(b, tmp, w);
    }
    free(tmp);
}

/* ---- JPEG planes (libjpeg-turbo) ---- */

typedef struct jerr {
    struct jpeg_error_mgr mgr;
    jmp_buf jump;
    char text[JMSG_LENGTH_MAX];
} jerr;

static void jpeg_fail(j_common_ptr cinfo)
{
    jerr *e = (jerr *)cinfo->err;
    (*cinfo->err->format_message)(cinfo, e->text);
    longjmp(e->jump, 1);
}

static void jpeg_quiet(j_common_ptr cinfo, int level)
{
    (void)cinfo;
    (void)level;
}

/* Decode one greyscale JFIF stream of exactly w x h into dst. */
static int decode_jpeg_plane(const uint8_t *src, size_t n, uint8_t *dst,
                             uint32_t w, uint32_t h, char *err, size_t cap)
{
    struct jpeg_decompress_struct ci;
    jerr e;
    JSAMPROW row;
    memset(&ci, 0, sizeof ci);
    ci.err = jpeg_std_error(&e.mgr);
    e.mgr.error_exit = jpeg_fail;
    e.mgr.emit_message = jpeg_quiet;
    if (setjmp(e.jump)) {
        msg(err, cap, "JPEG plane: %s", e.text);
        jpeg_destroy_decompress(&ci);
        return -1;
    }
    jpeg_create_decompress(&ci);
    jpeg_mem_src(&ci, src, (unsigned long)n);
    jpeg_read_header(&ci, TRUE);
    ci.out_color_space = JCS_GRAYSCALE;
    if (ci.image_width != w || ci.image_height != h) {
        msg(err, cap, "JPEG plane is %ux%u, the header says %ux%u",
            ci.image_width, ci.image_height, w, h);
        jpeg_destroy_decompress(&ci);
        return -1;
    }
    jpeg_start_decompress(&ci);
    if (ci.output_components != 1) {
        msg(err, cap, "JPEG plane is not greyscale");
        jpeg_destroy_decompress(&ci);
        return -1;
    }
    while (ci.output_scanline < ci.output_height) {
        row = dst + (size_t)ci.output_scanline * w;
        jpeg_read_scanlines(&ci, &row, 1);
    }
    jpeg_finish_decompress(&ci);
    jpeg_destroy_decompress(&ci);
    return 0;
}

static int read_ints(cursor *c, long *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (read_long(c, &v[i]) != 0)
            return -1;
    return 0;
}

static int parse_jpeg_payload(cursor *c, hp_ptm *p, int nplanes, char *err,
                              size_t cap)
{
    long quality, transform[18], mx[18], my[18], order[18], ref[18],
        sizes[18], side[18];
    size_t plane = (size_t)p->width * p->height, pos[19];
    int k, seq[18], done[18];
    if (read_long(c, &quality) != 0 || read_ints(c, transform, nplanes) ||
        read_ints(c, mx, nplanes) || read_ints(c, my, nplanes) ||
        read_ints(c, order, nplanes) || read_ints(c, ref, nplanes) ||
        read_ints(c, sizes, nplanes) || read_ints(c, side, nplanes) ||
        end_of_line(c) != 0) {
        msg(err, cap, "malformed JPEG header (quality, transforms, motion "
                      "vectors, order, references, sizes, side info)");
        return -1;
    }
    for (k = 0; k < nplanes; k++)
        seq[k] = -1, done[k] = 0;
    pos[0] = c->pos;
    for (k = 0; k < nplanes; k++) {
        if (transform[k] < 0 || transform[k] > 1 || mx[k] || my[k]) {
            msg(err, cap, "JPEG plane %d: transform %ld / motion vector "
                          "(%ld, %ld) not supported",
                k, transform[k], mx[k], my[k]);
            return -1;
        }
        if (order[k] < 0 || order[k] >= nplanes || seq[order[k]] != -1 ||
            ref[k] < -1 || ref[k] >= nplanes || ref[k] == k) {
            msg(err, cap, "JPEG plane %d: bad order %ld or reference %ld", k,
                order[k], ref[k]);
            return -1;
        }
        seq[order[k]] = k;
        if (sizes[k] <= 0 || side[k] < 0 || side[k] % 5 ||
            (size_t)sizes[k] > c->n || (size_t)side[k] > c->n ||
            pos[k] > c->n - (size_t)sizes[k] - (size_t)side[k]) {
            msg(err, cap, "JPEG plane %d: sizes %ld + %ld run past the end "
                          "of the file",
                k, sizes[k], side[k]);
            return -1;
        }
        pos[k + 1] = pos[k] + (size_t)sizes[k] + (size_t)side[k];
    }
    if (pos[nplanes] != c->n) {
        msg(err, cap, "JPEG payload too long: %zu bytes, but the header's "
                      "plane and side-info sizes add up to %zu",
            c->n - pos[0], pos[nplanes] - pos[0]);
        return -1;
    }
    for (k = 0; k < nplanes; k++) {
        int s = seq[k];
        uint8_t *dst = p->planes + (size_t)s * plane;
        long i;
        if (decode_jpeg_plane(c->p + pos[s], (size_t)sizes[s], dst, p->width,
                              p->height, err, cap) != 0)
            return -1;
        if (ref[s] >= 0) {
            const uint8_t *r = p->planes + (size_t)ref[s] * plane;
            size_t j;
            if (!done[ref[s]]) {
                msg(err, cap, "JPEG plane %d refers to plane %ld, decoded "
                              "later", s, ref[s]);
                return -1;
            }
            for (j = 0; j < plane; j++) {
                int v = transform[s] & 1 ? 255 - r[j] : r[j];
                dst[j] = (uint8_t)(dst[j] + v - 128);
            }
        }
        for (i = 0; i < side[s]; i += 5) {
            const uint8_t *o = c->p + pos[s] + sizes[s] + i;
            uint32_t at = (uint32_t)o[0] << 24 | (uint32_t)o[1] << 16 |
                          (uint32_t)o[2] << 8 | o[3];
            if (at >= plane) {
                msg(err, cap, "JPEG plane %d: side info points outside the "
                              "image", s);
                return -1;
            }
            dst[at] = o[4];
        }
        done[s] = 1;
    }
    return 0;
}

int hp_ptm_parse(const uint8_t *data, size_t size, hp_ptm *p, char *err,
                 size_t cap)
{
    cursor c = {data, size, 0};
    long w, h;
    int k, nplanes, jpeg = 0, v11;
    size_t plane, need;
    memset(p, 0, sizeof *p);
    if (token(&c, p->version, sizeof p->version) != 0 ||
        (strcmp(p->version, "PTM_1.2") && strcmp(p->version, "PTM_1.1"))) {
        msg(err, cap, "not an HP PTM file (no PTM_1.2 or PTM_1.1 header)");
        return -1;
    }
    v11 = !strcmp(p->version, "PTM_1.1");
    if (token(&c, p->format, sizeof p->format) != 0) {
        msg(err, cap, "missing format line");
        return -1;
    }
    if (!strcmp(p->format, "PTM_FORMAT_LRGB"))
        p->rgb = 0;
    else if (!strcmp(p->format, "PTM_FORMAT_RGB"))
        p->rgb = 1;
    else if (!strcmp(p->format, "PTM_FORMAT_JPEG_LRGB"))
        p->rgb = 0, jpeg = 1;
    else if (!strcmp(p->format, "PTM_FORMAT_JPEG_RGB"))
        p->rgb = 1, jpeg = 1;
    else {
        msg(err, cap, "PTM format '%s' is not supported (LRGB, RGB, "
                      "JPEG_LRGB and JPEG_RGB are)",
            p->format);
        return -1;
    }
    if (read_long(&c, &w) != 0 || read_long(&c, &h) != 0) {
        msg(err, cap, "malformed width/height");
        return -1;
    }
    if (w < 1 || h < 1 || w > (long)HP_PTM_MAX_DIMENSION ||
        h > (long)HP_PTM_MAX_DIMENSION) {
        msg(err, cap, "image size %ldx%ld out of range (1..%u)", w, h,
            HP_PTM_MAX_DIMENSION);
        return -1;
    }
    p->width = (uint32_t)w;
    p->height = (uint32_t)h;
    for (k = 0; k < 6; k++)
        if (read_double(&c, &p->scale[k]) != 0 || p->scale[k] <= 0 ||
            p->scale[k] > 1e6) {
            msg(err, cap, "scale %d is missing, not a number, zero or "
                          "negative", k);
            return -1;
        }
    for (k = 0; k < 6; k++)
        if (read_double(&c, &p->bias[k]) != 0 || fabs(p->bias[k]) > 1e6) {
            msg(err, cap, "bias %d is missing or not a number", k);
            return -1;
        }
    nplanes = p->rgb ? 18 : 9;
    plane = (size_t)p->width * p->height;
    p->planes = malloc(plane * (size_t)nplanes);
    if (!p->planes) {
        msg(err, cap, "out of memory for %ux%u", p->width, p->height);
        return -1;
    }
    if (jpeg) {
        if (parse_jpeg_payload(&c, p, nplanes, err, cap) != 0)
            goto fail;
    } else {
        const uint8_t *s;
        size_t i;
        int j;
        if (end_of_line(&c) != 0) {
            msg(err, cap, "header does not end with a newline after the "
                          "biases");
            goto fail;
        }
        need = plane * (size_t)nplanes;
        /* Exactly: a header whose size disagrees with its payload (an
         * edited width, a file cut or glued to another) would otherwise
         * import as a sheared image. */
        if (c.n - c.pos != need) {
            msg(err, cap, "payload %s: %zu bytes, but the header's %ux%u "
                          "%s implies %zu (%u bytes per pixel)",
                c.n - c.pos < need ? "truncated" : "too long", c.n - c.pos,
                p->width, p->height, p->format, need, (unsigned)nplanes);
            goto fail;
        }
        s = c.p + c.pos;
        if (!p->rgb && !v11) { /* a0..a5 interleaved, then R G B */
            for (i = 0; i < plane; i++)
                for (j = 0; j < 6; j++)
                    p->planes[(size_t)j * plane + i] = s[6 * i + (size_t)j];
            for (i = 0; i < plane; i++)
                for (j = 0; j < 3; j++)
                    p->planes[(size_t)(6 + j) * plane + i] =
                        s[6 * plane + 3 * i + (size_t)j];
        } else if (!p->rgb) { /* PTM_1.1: 9 bytes per pixel */
            for (i = 0; i < plane; i++)
                for (j = 0; j < 9; j++)
                    p->planes[(size_t)j * plane + i] = s[9 * i + (size_t)j];
        } else { /* RGB: per channel, a0..a5 interleaved */
            int ch;
            for (ch = 0; ch < 3; ch++)
                for (i = 0; i < plane; i++)
                    for (j = 0; j < 6; j++)
                        p->planes[(size_t)(6 * ch + j) * plane + i] =
                            s[(size_t)ch * 6 * plane + 6 * i + (size_t)j];
        }
    }
    for (k = 0; k < nplanes; k++)
        flip_rows(p->planes + (size_t)k * plane, p->width, p->height);
    return 0;
fail:
    hp_ptm_free(p);
    return -1;
}

int hp_ptm_read(const char *path, hp_ptm *out, char *err, size_t cap)
{
    FILE *f = fopen(path, "rb");
    uint8_t *buf;
    long n;
    int rc;
    char sub[512];
    memset(out, 0, sizeof *out);
    if (!f) {
        msg(err, cap, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 ||
        fseek(f, 0, SEEK_SET) != 0) {
        msg(err, cap, "%s: not a regular file", path);
        fclose(f);
        return -1;
    }
    buf = malloc(n > 0 ? (size_t)n : 1);
    if (!buf || fread(buf, 1, (size_t)n, f) != (size_t)n) {
        msg(err, cap, "%s: cannot read", path);
        free(buf);
        fclose(f);
        return -1;
    }
    fclose(f);
    rc = hp_ptm_parse(buf, (size_t)n, out, sub, sizeof sub);
    if (rc != 0)
        msg(err, cap, "%s: %s", path, sub);
    free(buf);
    return rc;
}

int hp_ptm_serialise_lrgb(const hp_ptm *p, uint8_t **data, size_t *size,
                          char *err, size_t cap)
{
    char head[512];
    int n, k;
    size_t plane = (size_t)p->width * p->height, i, y;
    uint8_t *out, *body;
    if (p->rgb) {
        msg(err, cap, "only LRGB PTMs can be written");
        return -1;
    }
    /* One item per line, scales and biases with a trailing space before
     * the newline, as HP's PTMfitter writes them. */
    n = snprintf(head, sizeof head, "PTM_1.2\nPTM_FORMAT_LRGB\n%u\n%u\n",
                 p->width, p->height);
    for (k = 0; k < 6; k++)
        n += snprintf(head + n, sizeof head - (size_t)n, "%.6f ", p->scale[k]);
    n += snprintf(head + n, sizeof head - (size_t)n, "\n");
    for (k = 0; k < 6; k++)
        n += snprintf(head + n, sizeof head - (size_t)n, "%ld ",
                      lround(p->bias[k]));
    n += snprintf(head + n, sizeof head - (size_t)n, "\n");
    *size = (size_t)n + 9 * plane;
    out = malloc(*size);
    if (!out) {
        msg(err, cap, "out of memory");
        return -1;
    }
    memcpy(out, head, (size_t)n);
    body = out + n;
    /* Rows bottom to top: file row y is image row height-1-y. */
    for (y = 0; y < p->height; y++) {
        size_t src = (size_t)(p->height - 1 - y) * p->width;
        for (i = 0; i < p->width; i++)
            for (k = 0; k < 6; k++)
                body[6 * (y * p->width + i) + (size_t)k] =
                    p->planes[(size_t)k * plane + src + i];
        for (i = 0; i < p->width; i++)
            for (k = 0; k < 3; k++)
                body[6 * plane + 3 * (y * p->width + i) + (size_t)k] =
                    p->planes[(size_t)(6 + k) * plane + src + i];
    }
    *data = out;
    return 0;
}

int hp_ptm_write_lrgb(const char *path, const hp_ptm *p, char *err,
                      size_t cap)
{
    uint8_t *data;
    size_t n;
    int rc;
    if (hp_ptm_serialise_lrgb(p, &data, &n, err, cap) != 0)
        return -1;
    rc = atomic_file_write_all(path, data, n, err, cap);
    free(data);
    return rc;
}

void hp_ptm_free(hp_ptm *p)
{
    free(p->planes);
    p->planes = NULL;
}
