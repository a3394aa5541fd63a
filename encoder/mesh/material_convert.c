/*
 * material_convert.c - an asset's materials (material_src.h: glTF
 * metallic-roughness, MTL, --base-color / --normal-map) as the 3D PTM the
 * renderer draws (paper §4), one layer per material (material.h).
 *
 * Per texel, with c the base colour (sRGB decoded to linear, times the
 * factor), m the metalness, r the roughness and n the normal map's normal
 * (tangent frame; (0, 0, 1) without a normal map: the flat PTM):
 *   exponent  e   = clamp(2 / alpha^2 - 2, 1, 1000), alpha = r^2
 *                   (the Blinn-Phong lobe of the same width as the GGX /
 *                   Beckmann lobe of roughness alpha);
 *   chroma        = c / max(c) (white when c is black);
 *   diffuse   kd  = (1 - m) max(c);
 *   specular  ks  = ((1 - m) 0.04 + m max(c)) (e + 8) / 8
 *                   (F0 of a dielectric or the metal's colour, times the
 *                   normalisation of a Blinn-Phong lobe against Lambert);
 *   PTM       a   = the least-squares biquadratic, over a dome of 97
 *                   lights above the surface, of
 *                   kd (n.l)+ + ks (n.l)+ (n.h0)+^e, h0 = unit(l + (0,0,1)):
 *                   the Lambert shading under the normal map with its
 *                   attached shadow, plus the highlight an acquisition
 *                   from straight above would record, which the renderer's
 *                   §4.2 correction subtracts again (S(l, v_acq)) before it
 *                   adds the highlight of the true view;
 *   §4.2          normal n, rho ks = ks, exponent e (per texel).
 * The PTM is linear in kd and ks, so per (n, e) two fits are made, and
 * kept while neighbouring texels share them.
 */
#define _POSIX_C_SOURCE 200809L
#include "material.h"
#include "diag.h"
#include "file_name.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image_io.h"
#include "ptm_fit.h"

#define PI 3.14159265358979323846
#define DOME_RINGS 6
#define DOME_AZ 16
#define DOME_N (DOME_RINGS * DOME_AZ + 1)
#define MAX_IMAGE_PIXELS ((uint64_t)1 << 26)

void material_src_default(material_src *m)
{
    memset(m, 0, sizeof *m);
    snprintf(m->name, sizeof m->name, "(default)");
    m->base_factor[0] = m->base_factor[1] = m->base_factor[2] = 1;
    m->metallic = 1;
    m->roughness = 1;
    m->normal_scale = 1;
}

static void image_src_free(material_image *i)
{
    free(i->data);
    i->data = NULL;
}

void material_set_src_free(material_set_src *s)
{
    uint32_t i;
    if (!s)
        return;
    for (i = 0; i < s->count && s->items; i++) {
        image_src_free(&s->items[i].base);
        image_src_free(&s->items[i].normal);
        image_src_free(&s->items[i].mr);
    }
    free(s->items);
    memset(s, 0, sizeof *s);
}

double material_exponent_of_roughness(double r)
{
    double a = fmin(1, fmax(0, r));
    a *= a;
    if (a < 1e-3)
        return 1000;
    return fmin(1000, fmax(1, 2 / (a * a) - 2));
}

void material_pbr_weights(const double c[3], double metallic, double e,
                          double *kd, double *ks, double chroma[3])
{
    double mx = fmax(c[0], fmax(c[1], c[2])), m = fmin(1, fmax(0, metallic));
    int k;
    for (k = 0; k < 3; k++)
        chroma[k] = mx > 0 ? c[k] / mx : 1;
    *kd = (1 - m) * mx;
    *ks = ((1 - m) * 0.04 + m * mx) * (e + 8) / 8;
}

/* ---- the fit's light dome ---- */

static pthread_once_t dome_once = PTHREAD_ONCE_INIT;
static double dome[DOME_N][3];
static ptm_fit dome_fit;
static int dome_ok;

static void dome_init(void)
{
    uint32_t n = 0;
    int r, i;
    for (r = 0; r < DOME_RINGS; r++) {
        double el = (10.0 + 15.0 * r) * PI / 180;
        for (i = 0; i < DOME_AZ; i++) {
            double az = 2 * PI * (i + 0.5 * (r & 1)) / DOME_AZ;
            dome[n][0] = cos(el) * cos(az);
            dome[n][1] = cos(el) * sin(az);
            dome[n][2] = sin(el);
            n++;
        }
    }
    dome[n][0] = dome[n][1] = 0;
    dome[n][2] = 1;
    dome_ok = ptm_fit_init(&dome_fit, (const double(*)[3])dome, DOME_N, NULL,
                           NULL, 0) == 0;
}

/* The two basis fits of a normal and exponent. */
static void basis_fits(const double n[3], double e, double al[6], double as[6])
{
    double ld[DOME_N], ls[DOME_N];
    int i;
    for (i = 0; i < DOME_N; i++) {
        const double *l = dome[i];
        double nl = n[0] * l[0] + n[1] * l[1] + n[2] * l[2], h[3], hl, nh;
        ld[i] = nl > 0 ? nl : 0;
        ls[i] = 0;
        if (nl <= 0)
            continue;
        h[0] = l[0];
        h[1] = l[1];
        h[2] = l[2] + 1;
        hl = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        nh = (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) / hl;
        ls[i] = nh > 0 ? nl * pow(nh, e) : 0;
    }
    ptm_fit_apply(&dome_fit, ld, al);
    ptm_fit_apply(&dome_fit, ls, as);
}

void material_texel_ptm(const double n[3], double kd, double ks, double e,
                        double a[6])
{
    double al[6], as[6];
    int k;
    pthread_once(&dome_once, dome_init);
    basis_fits(n, e, al, as);
    for (k = 0; k < 6; k++)
        a[k] = kd * al[k] + ks * as[k];
}

/* ---- images ---- */

/* Read an image of a material: embedded bytes or a file. */
static int load_image(const material_set_src *s, const material_src *m,
                      const material_image *im, const char *what,
                      rgb_image *out, char *err, size_t cap)
{
    char sub[768];
    uint8_t *buf = NULL;
    size_t size = 0;
    int rc;
    if (im->data) {
        rc = image_decode(im->name, im->data, im->size, MAX_IMAGE_PIXELS, out,
                          sub, sizeof sub);
    } else {
        FILE *f = fopen(im->path, "rb");
        long len;
        if (!f) {
            msg(err, cap, "%s: material '%s': %s %s: cannot open: %s",
                s->asset, m->name, what, im->name, strerror(errno));
            return -1;
        }
        if (fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 ||
            len > (1L << 30) || fseek(f, 0, SEEK_SET) != 0 ||
            !(buf = malloc((size_t)len + 1)) ||
            fread(buf, 1, (size_t)len, f) != (size_t)len) {
            fclose(f);
            free(buf);
            msg(err, cap, "%s: material '%s': %s %s: cannot be read",
                s->asset, m->name, what, im->name);
            return -1;
        }
        fclose(f);
        size = (size_t)len;
        rc = image_decode(im->name, buf, size, MAX_IMAGE_PIXELS, out, sub,
                          sizeof sub);
        free(buf);
    }
    if (rc != 0) {
        msg(err, cap, "%s: material '%s': %s %s", s->asset, m->name, what, sub);
        return -1;
    }
    return 0;
}

/* Box filter (or bilinear when enlarging) of 3 float channels. src is
 * sw x sh x 3 interleaved; dst gets 3 planes of w x h. */
static void resample(const float *src, uint32_t sw, uint32_t sh, uint32_t w,
                     uint32_t h, float *dst)
{
    size_t px = (size_t)w * h;
    uint32_t x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double acc[3] = {0, 0, 0}, wsum = 0;
            double x0 = (double)x * sw / w, x1 = (double)(x + 1) * sw / w;
            double y0 = (double)y * sh / h, y1 = (double)(y + 1) * sh / h;
            int k;
            if (sw <= w && sh <= h) { /* bilinear at the texel centre */
                double fx = (x + 0.5) * sw / w - 0.5, fy = (y + 0.5) * sh / h - 0.5;
                int ix = (int)floor(fx), iy = (int)floor(fy), dx, dy;
                for (dy = 0; dy < 2; dy++)
                    for (dx = 0; dx < 2; dx++) {
                        int sx = ix + dx, sy = iy + dy;
                        double wt = (dx ? fx - ix : 1 - (fx - ix)) *
                                    (dy ? fy - iy : 1 - (fy - iy));
                        sx = sx < 0 ? 0 : (sx >= (int)sw ? (int)sw - 1 : sx);
                        sy = sy < 0 ? 0 : (sy >= (int)sh ? (int)sh - 1 : sy);
                        for (k = 0; k < 3; k++)
                            acc[k] += wt * src[3 * ((size_t)sy * sw + (size_t)sx) + (size_t)k];
                        wsum += wt;
                    }
            } else {
                uint32_t sx, sy, ex = (uint32_t)ceil(x1), ey = (uint32_t)ceil(y1);
                for (sy = (uint32_t)y0; sy < ey && sy < sh; sy++)
                    for (sx = (uint32_t)x0; sx < ex && sx < sw; sx++) {
                        double wx = fmin(sx + 1, x1) - fmax(sx, x0);
                        double wy = fmin(sy + 1, y1) - fmax(sy, y0);
                        double wt = fmax(0, wx) * fmax(0, wy);
                        for (k = 0; k < 3; k++)
                            acc[k] += wt * src[3 * ((size_t)sy * sw + sx) + (size_t)k];
                        wsum += wt;
                    }
            }
            for (k = 0; k < 3; k++)
                dst[(size_t)k * px + (size_t)y * w + x] =
                    (float)(wsum > 0 ? acc[k] / wsum : 0);
        }
}

static double srgb_to_linear(double c)
{
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

typedef struct layer_images {
    rgb_image base, normal, mr;
} layer_images;

static void layer_images_free(layer_images *li)
{
    image_free(&li->base);
    image_free(&li->normal);
    image_free(&li->mr);
}

/* The image as floats: kind 0 sRGB colour, 1 normal vector, 2 linear. */
static float *image_floats(const rgb_image *im, int kind)
{
    size_t px = (size_t)im->width * im->height, i;
    float *f = malloc(3 * px * sizeof *f), lut[256];
    int k;
    if (!f)
        return NULL;
    for (k = 0; k < 256; k++)
        lut[k] = (float)(kind == 0 ? srgb_to_linear(k / 255.0)
                                   : (kind == 1 ? 2 * k / 255.0 - 1 : k / 255.0));
    for (i = 0; i < 3 * px; i++)
        f[i] = lut[im->rgb[i]];
    return f;
}

static int convert_layer(const material_set_src *s, uint32_t L,
                         const layer_images *li, material *o, char *err,
                         size_t cap)
{
    const material_src *ms = &s->items[L];
    uint32_t w = o->width, h = o->height;
    size_t px = (size_t)w * h, i;
    float *base = NULL, *nrm = NULL, *mr = NULL, *tmp;
    float *coef = o->coef + (size_t)L * 6 * px, *chroma = o->chroma + (size_t)L * 3 * px;
    float *spec = o->spec + (size_t)L * 4 * px, *ex = o->exp_map + (size_t)L * px;
    double cache_n[3] = {2, 2, 2}, cache_e = -1, al[6], as[6];
    const rgb_image *ims[3] = {&li->base, &li->normal, &li->mr};
    float **outs[3] = {&base, &nrm, &mr};
    int k;
    for (k = 0; k < 3; k++) {
        if (!ims[k]->rgb)
            continue;
        if (k == 1) { /* zero-length normals before any filtering */
            size_t n = (size_t)ims[k]->width * ims[k]->height;
            for (i = 0; i < n; i++) {
                const uint8_t *p = ims[k]->rgb + 3 * i;
                double v[3], l2 = 0;
                int c;
                for (c = 0; c < 3; c++) {
                    v[c] = 2 * p[c] / 255.0 - 1;
                    l2 += v[c] * v[c];
                }
                if (l2 < 0.25 * 0.25) {
                    msg(err, cap, "%s: material '%s': normal map %s: texel "
                                  "(%zu, %zu) is a zero-length normal "
                                  "(RGB %u %u %u)", s->asset, ms->name,
                        ms->normal.name, i % ims[k]->width,
                        i / ims[k]->width, p[0], p[1], p[2]);
                    goto fail;
                }
            }
        }
        tmp = image_floats(ims[k], k);
        if (!tmp || !(*outs[k] = malloc(3 * px * sizeof(float)))) {
            free(tmp);
            msg(err, cap, "out of memory (material '%s')", ms->name);
            goto fail;
        }
        resample(tmp, ims[k]->width, ims[k]->height, w, h, *outs[k]);
        free(tmp);
    }
    for (i = 0; i < px; i++) {
        double c[3], n[3] = {0, 0, 1}, met = ms->metallic, rough = ms->roughness,
               e, kd, ks, ch[3], a[6], l;
        for (k = 0; k < 3; k++) {
            c[k] = ms->base_factor[k] * (base ? base[(size_t)k * px + i] : 1);
            c[k] = fmin(1, fmax(0, c[k]));
        }
        if (mr) {
            rough *= mr[px + i];
            met *= mr[2 * px + i];
        }
        if (nrm) {
            n[0] = nrm[i] * ms->normal_scale;
            n[1] = nrm[px + i] * ms->normal_scale;
            n[2] = nrm[2 * px + i];
            l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            if (l > 1e-9) {
                n[0] /= l;
                n[1] /= l;
                n[2] /= l;
            } else {
                n[0] = n[1] = 0;
                n[2] = 1;
            }
        }
        e = material_exponent_of_roughness(rough);
        material_pbr_weights(c, met, e, &kd, &ks, ch);
        if (n[0] != cache_n[0] || n[1] != cache_n[1] || n[2] != cache_n[2] ||
            e != cache_e) {
            basis_fits(n, e, al, as);
            memcpy(cache_n, n, sizeof n);
            cache_e = e;
        }
        for (k = 0; k < 6; k++) {
            a[k] = kd * al[k] + ks * as[k];
            coef[(size_t)k * px + i] = (float)a[k];
        }
        for (k = 0; k < 3; k++) {
            chroma[(size_t)k * px + i] = (float)ch[k];
            spec[(size_t)k * px + i] = (float)n[k];
        }
        spec[3 * px + i] = (float)ks;
        ex[i] = (float)e;
    }
    free(base);
    free(nrm);
    free(mr);
    return 0;
fail:
    free(base);
    free(nrm);
    free(mr);
    return -1;
}

/* material_free without material.c (so the mesh fuzz target links only
 * the conversion). */
static void layers_free(material *m)
{
    free(m->coef);
    free(m->chroma);
    free(m->spec);
    free(m->exp_map);
    memset(m, 0, sizeof *m);
}

int material_convert(const material_set_src *s, uint32_t max_size,
                     material *out, material_convert_stats *st, char *err,
                     size_t cap)
{
    layer_images *li;
    uint32_t L, w = 1, h = 1;
    size_t px;
    double t0 = now();
    int n;
    memset(out, 0, sizeof *out);
    if (!s->count) {
        msg(err, cap, "internal: no materials to convert");
        return -1;
    }
    pthread_once(&dome_once, dome_init);
    if (!dome_ok) {
        msg(err, cap, "internal: the material fit's light dome");
        return -1;
    }
    if (max_size < 1)
        max_size = 1;
    li = calloc(s->count, sizeof *li);
    if (!li) {
        msg(err, cap, "out of memory");
        return -1;
    }
    for (L = 0; L < s->count; L++) {
        const material_src *m = &s->items[L];
        if ((m->has_base && load_image(s, m, &m->base, "base colour", &li[L].base, err, cap)) ||
            (m->has_normal && load_image(s, m, &m->normal, "normal map", &li[L].normal, err, cap)) ||
            (m->has_mr && load_image(s, m, &m->mr, "metallic-roughness", &li[L].mr, err, cap)))
            goto fail;
        {
            const rgb_image *ims[3] = {&li[L].base, &li[L].normal, &li[L].mr};
            for (n = 0; n < 3; n++)
                if (ims[n]->rgb) {
                    w = ims[n]->width > w ? ims[n]->width : w;
                    h = ims[n]->height > h ? ims[n]->height : h;
                }
        }
    }
    w = w > max_size ? max_size : w;
    h = h > max_size ? max_size : h;
    px = (size_t)w * h;
    out->width = w;
    out->height = h;
    out->layers = s->count;
    out->coef = malloc((size_t)s->count * 6 * px * sizeof(float));
    out->chroma = malloc((size_t)s->count * 3 * px * sizeof(float));
    out->spec = malloc((size_t)s->count * 4 * px * sizeof(float));
    out->exp_map = malloc((size_t)s->count * px * sizeof(float));
    if (!out->coef || !out->chroma || !out->spec || !out->exp_map) {
        msg(err, cap, "out of memory (%u materials of %ux%u)", s->count, w, h);
        goto fail;
    }
    for (L = 0; L < s->count; L++)
        if (convert_layer(s, L, &li[L], out, err, cap) != 0)
            goto fail;
    {
        size_t n0 = 0;
        n0 += (size_t)snprintf(out->source, sizeof out->source, "%s %s:",
                               s->origin, s->asset);
        for (L = 0; L < s->count && n0 < sizeof out->source; L++) {
            const material_src *m = &s->items[L];
            n0 += (size_t)snprintf(out->source + n0, sizeof out->source - n0,
                                   "%s '%s'", L ? ";" : "", m->name);
            if (m->has_base && n0 < sizeof out->source)
                n0 += (size_t)snprintf(out->source + n0, sizeof out->source - n0,
                                       " base %s", file_name_of(m->base.name));
            if (m->has_normal && n0 < sizeof out->source)
                n0 += (size_t)snprintf(out->source + n0, sizeof out->source - n0,
                                       " normal %s", file_name_of(m->normal.name));
            if (m->has_mr && n0 < sizeof out->source)
                n0 += (size_t)snprintf(out->source + n0, sizeof out->source - n0,
                                       " mr %s", file_name_of(m->mr.name));
        }
        if (n0 < sizeof out->source)
            snprintf(out->source + n0, sizeof out->source - n0, " (%ux%u)", w, h);
    }
    for (L = 0; L < s->count; L++)
        layer_images_free(&li[L]);
    free(li);
    if (st) {
        st->texels = (uint64_t)px * s->count;
        st->seconds = now() - t0;
    }
    return 0;
fail:
    for (L = 0; L < s->count; L++)
        layer_images_free(&li[L]);
    free(li);
    layers_free(out);
    return -1;
}
