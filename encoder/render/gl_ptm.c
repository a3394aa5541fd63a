/*
 * gl_ptm.c - see gl_ptm.h.
 */
#define _POSIX_C_SOURCE 200809L
#include "gl_ptm.h"
#include "vec3.h"
#include "diag.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "gl_context.h"

#define GBUF 6

struct gl_ptm {
    gl_ptm_options opt;
    GLuint vao, vbo, ibo, empty_vao;
    GLsizei index_count;
    GLuint prog_persp, prog_para, prog_light[9], prog_shadow;
    GLuint tex[4];
    GLuint shadow_tex, shadow_fbo;
    uint32_t atlas_cols, atlas_rows; /* shadow atlas tiles, 0: none yet */
    uint32_t batch;                  /* lights per lighting pass */
    GLuint gfbo, gtex[GBUF], gdepth;
    GLuint lfbo, ltex[8];
    uint32_t w, h;  /* size of the G-buffer and light targets */
    int have_view;
    int spec_on;    /* the correction is on and some texel has ks > 0 */
    gl_view view;
    double radius;  /* of the mesh about the origin */
    float *readbuf; /* 4 * w * h */
    double seconds;
};

void gl_ptm_options_default(gl_ptm_options *o)
{
    memset(o, 0, sizeof *o);
    o->shadows = 1;
    o->shadow_size = 2048;
    o->specular = 1;
    o->exponent = 32;
    o->uv_scale = 1;
    o->horizon_fade = 0.05;
    o->tess_tolerance = 0.02;
}

int gl_view_look_at(gl_view *v, const double eye[3], const double target[3],
                    const double up[3], double fov_deg, uint32_t width,
                    uint32_t height, double radius)
{
    double z[3], x[3], y[3], d;
    int k;
    memset(v, 0, sizeof *v);
    for (k = 0; k < 3; k++)
        z[k] = eye[k] - target[k];
    d = sqrt(dot3(z, z));
    if (!(d > 0) || !(fov_deg > 0 && fov_deg < 179) || !width || !height)
        return -1;
    normalize3(z);
    cross3(up, z, x);
    if (!(sqrt(dot3(x, x)) > 1e-9))
        return -1; /* up parallel to the view direction */
    normalize3(x);
    cross3(z, x, y);
    v->projection = GL_VIEW_PERSPECTIVE;
    for (k = 0; k < 3; k++) {
        v->centre[k] = eye[k];
        v->axis[0][k] = x[k];
        v->axis[1][k] = y[k];
        v->axis[2][k] = z[k];
    }
    v->tan_half_fov = tan(fov_deg * 3.14159265358979323846 / 360);
    {
        double de = sqrt(dot3(eye, eye));
        v->near = fmax(1e-3 * (de + radius), de - radius * 1.01);
        v->far = de + radius * 1.01;
    }
    v->width = width;
    v->height = height;
    return 0;
}

/* ---- Shaders ---- */

static const char *hdr =
    "#version 450 core\n"
    "uniform mat4 u_view;\n"    /* world -> camera frame */
    "uniform int u_proj;\n"     /* 0 perspective, 1 parabolic */
    "uniform vec2 u_tan;\n"
    "uniform float u_extent;\n"
    "uniform float u_near, u_far;\n"
    "uniform vec2 u_size;\n"
    "vec4 project(vec3 p) {\n"
    "  if (u_proj == 0) {\n"
    "    float a = (u_far + u_near) / (u_near - u_far);\n"
    "    float b = 2.0 * u_far * u_near / (u_near - u_far);\n"
    "    return vec4(p.x / u_tan.x, p.y / u_tan.y, a * p.z + b, -p.z);\n"
    "  }\n"
    "  float r = length(p);\n"
    "  vec3 d = p / r;\n"
    "  float k = 1.0 / ((1.0 - d.z) * u_extent);\n"
    "  return vec4(d.x * k, d.y * k, (r - u_near) / (u_far - u_near) * 2.0 - 1.0, 1.0);\n"
    "}\n";

static const char *vs_geom =
    "layout(location = 0) in vec3 a_pos;\n"
    "layout(location = 1) in vec3 a_nrm;\n"
    "layout(location = 2) in vec2 a_uv;\n"
    "layout(location = 3) in vec4 a_tan;\n"
    "uniform float u_uv_scale;\n"
    "out V { vec3 pc; vec3 n; vec2 uv; vec4 t; } vo;\n"
    "void main() {\n"
    "  vo.pc = (u_view * vec4(a_pos, 1.0)).xyz;\n"
    "  vo.n = a_nrm; vo.uv = a_uv * u_uv_scale; vo.t = a_tan;\n"
    "  gl_Position = project(vo.pc);\n"
    "}\n";

#define TRI_BLOCK                                                              \
    "T { flat vec3 p0; flat vec3 p1; flat vec3 p2;"                            \
    " flat vec3 n0; flat vec3 n1; flat vec3 n2;"                               \
    " flat vec4 t0; flat vec4 t1; flat vec4 t2;"                               \
    " flat vec2 uv0; flat vec2 uv1; flat vec2 uv2; }"

static const char *gs_persp =
    "layout(triangles) in;\n"
    "layout(triangle_strip, max_vertices = 3) out;\n"
    "in V { vec3 pc; vec3 n; vec2 uv; vec4 t; } gi[];\n"
    "out " TRI_BLOCK " to;\n"
    "void main() {\n"
    "  for (int i = 0; i < 3; i++) {\n"
    "    to.p0 = gi[0].pc; to.p1 = gi[1].pc; to.p2 = gi[2].pc;\n"
    "    to.n0 = gi[0].n; to.n1 = gi[1].n; to.n2 = gi[2].n;\n"
    "    to.t0 = gi[0].t; to.t1 = gi[1].t; to.t2 = gi[2].t;\n"
    "    to.uv0 = gi[0].uv; to.uv1 = gi[1].uv; to.uv2 = gi[2].uv;\n"
    "    gl_Position = gl_in[i].gl_Position;\n"
    "    EmitVertex();\n"
    "  }\n"
    "  EndPrimitive();\n"
    "}\n";

static const char *tcs_para =
    "layout(vertices = 3) out;\n"
    "in V { vec3 pc; vec3 n; vec2 uv; vec4 t; } ci[];\n"
    "out V { vec3 pc; vec3 n; vec2 uv; vec4 t; } co[];\n"
    "uniform float u_tess_tol;\n"
    /* Chord error of an edge: how far the image of a 3D point of the edge
     * is from the chord of its image. Splitting into k parts divides it by
     * about k^2 where the curvature is even; it is not (an edge passing
     * near the view axis bends most at one end), so the two halves are
     * measured too and each asks for 2 ceil(sqrt(err / tol)) parts.
     * Symmetric in (a, b), so both triangles of an edge agree. */
    "float dev(vec3 a, vec3 b) {\n"
    "  vec4 pa = project(a), pb = project(b), pm = project(0.5 * (a + b));\n"
    "  return length((pm.xy - 0.5 * (pa.xy + pb.xy)) * 0.5 * u_size);\n"
    "}\n"
    "float level(vec3 a, vec3 b) {\n"
    "  vec3 m = 0.5 * (a + b);\n"
    "  float whole = ceil(sqrt(dev(a, b) / u_tess_tol));\n"
    "  float halves = 2.0 * ceil(sqrt(max(dev(a, m), dev(m, b)) / u_tess_tol));\n"
    "  return clamp(max(whole, whole > 1.0 ? halves : 1.0), 1.0, 64.0);\n"
    "}\n"
    "void main() {\n"
    "  co[gl_InvocationID].pc = ci[gl_InvocationID].pc;\n"
    "  co[gl_InvocationID].n = ci[gl_InvocationID].n;\n"
    "  co[gl_InvocationID].uv = ci[gl_InvocationID].uv;\n"
    "  co[gl_InvocationID].t = ci[gl_InvocationID].t;\n"
    "  if (gl_InvocationID == 0) {\n"
    "    float e0 = level(ci[1].pc, ci[2].pc);\n"
    "    float e1 = level(ci[2].pc, ci[0].pc);\n"
    "    float e2 = level(ci[0].pc, ci[1].pc);\n"
    "    gl_TessLevelOuter[0] = e0; gl_TessLevelOuter[1] = e1;\n"
    "    gl_TessLevelOuter[2] = e2;\n"
    "    gl_TessLevelInner[0] = max(e0, max(e1, e2));\n"
    "  }\n"
    "}\n";

static const char *tes_para =
    "layout(triangles, equal_spacing, ccw) in;\n"
    "in V { vec3 pc; vec3 n; vec2 uv; vec4 t; } ei[];\n"
    "out " TRI_BLOCK " to;\n"
    "void main() {\n"
    "  vec3 b = gl_TessCoord;\n"
    "  vec3 pc = b.x * ei[0].pc + b.y * ei[1].pc + b.z * ei[2].pc;\n"
    "  to.p0 = ei[0].pc; to.p1 = ei[1].pc; to.p2 = ei[2].pc;\n"
    "  to.n0 = ei[0].n; to.n1 = ei[1].n; to.n2 = ei[2].n;\n"
    "  to.t0 = ei[0].t; to.t1 = ei[1].t; to.t2 = ei[2].t;\n"
    "  to.uv0 = ei[0].uv; to.uv1 = ei[1].uv; to.uv2 = ei[2].uv;\n"
    "  gl_Position = project(pc);\n"
    "}\n";

static const char *fs_geom =
    "in " TRI_BLOCK " tri;\n"
    "uniform vec3 u_cam_pos;\n"
    "uniform sampler2D u_tex0, u_tex1, u_tex2, u_tex3;\n"
    "layout(location = 0) out vec4 g0;\n"
    "layout(location = 1) out vec4 g1;\n"
    "layout(location = 2) out vec4 g2;\n"
    "layout(location = 3) out vec4 g3;\n"
    "layout(location = 4) out vec4 g4;\n"
    "layout(location = 5) out vec4 g5;\n"
    "vec3 ray_dir(vec2 s) {\n"
    "  if (u_proj == 0) return normalize(vec3(s * u_tan, -1.0));\n"
    "  vec2 q = s * u_extent; float r2 = dot(q, q);\n"
    "  return vec3(2.0 * q, -(1.0 - r2)) / (1.0 + r2);\n"
    "}\n"
    "void main() {\n"
    "  vec2 s = gl_FragCoord.xy / u_size * 2.0 - 1.0;\n"
    "  vec3 d = ray_dir(s);\n"
    "  vec3 e1 = tri.p1 - tri.p0, e2 = tri.p2 - tri.p0;\n"
    "  vec3 pv = cross(d, e2);\n"
    "  float det = dot(e1, pv);\n"
    "  vec3 o = -tri.p0, q = cross(o, e1);\n"
    "  float b1 = 1.0 / 3.0, b2 = 1.0 / 3.0;\n"
    "  if (abs(det) > 1e-7 * length(e1) * length(e2)) {\n"
    "    b1 = dot(o, pv) / det; b2 = dot(d, q) / det;\n"
    "  }\n"
    "  vec2 uvr = (1.0 - b1 - b2) * tri.uv0 + b1 * tri.uv1 + b2 * tri.uv2;\n"
    "  vec2 dx = dFdx(uvr), dy = dFdy(uvr);\n"
    "  b1 = max(b1, 0.0); b2 = max(b2, 0.0);\n"
    "  float bs = b1 + b2; if (bs > 1.0) { b1 /= bs; b2 /= bs; }\n"
    "  float b0 = 1.0 - b1 - b2;\n"
    "  vec3 pc = b0 * tri.p0 + b1 * tri.p1 + b2 * tri.p2;\n"
    "  vec2 uv = b0 * tri.uv0 + b1 * tri.uv1 + b2 * tri.uv2;\n"
    "  mat3 c2w = transpose(mat3(u_view));\n"
    "  vec3 pw = c2w * pc + u_cam_pos;\n"
    "  vec3 n = normalize(b0 * tri.n0 + b1 * tri.n1 + b2 * tri.n2);\n"
    "  vec4 t4 = b0 * tri.t0 + b1 * tri.t1 + b2 * tri.t2;\n"
    "  vec3 fn = c2w * cross(e1, e2);\n"
    "  if (dot(fn, n) < 0.0) fn = -fn;\n"
    "  if (dot(fn, -pc * mat3(u_view)) < 0.0) n = -n;\n" /* back side */
    "  vec3 t = t4.xyz - n * dot(n, t4.xyz);\n"
    "  float tl = length(t);\n"
    "  t = tl > 1e-6 ? t / tl : normalize(abs(n.x) < 0.9 ? cross(n, vec3(1,0,0)) : cross(n, vec3(0,1,0)));\n"
    "  vec4 c0 = textureGrad(u_tex0, uv, dx, dy);\n"
    "  vec4 c1 = textureGrad(u_tex1, uv, dx, dy);\n"
    "  vec4 c2 = textureGrad(u_tex2, uv, dx, dy);\n"
    "  vec4 c3 = textureGrad(u_tex3, uv, dx, dy);\n"
    "  g0 = vec4(pw, max(dot(pc, d), 1e-6));\n"
    "  g1 = vec4(n, c1.z);\n"
    "  g2 = vec4(t, t4.w < 0.0 ? -1.0 : 1.0);\n"
    "  g3 = c0;\n"
    "  g4 = vec4(c1.xy, c2.xy);\n"
    "  g5 = vec4(c2.z, c3.xyz);\n"
    "}\n";

static const char *vs_full =
    "void main() {\n"
    "  vec2 p = vec2((gl_VertexID & 1) * 4 - 1, (gl_VertexID & 2) * 2 - 1);\n"
    "  gl_Position = vec4(p, 1.0, 1.0);\n"
    "}\n";

/* The lighting pass. llvmpipe runs both sides of every branch, so the
 * number of lights a program evaluates is fixed at compile time: variant
 * k (1..8) evaluates 4k lights into k RGBA32F targets; variant 0 one light
 * as colour. Generated by light_source(). */
static const char *fs_light_common =
    "uniform sampler2D u_g0, u_g1, u_g2, u_g3, u_g4, u_g5;\n"
    "uniform int u_nl;\n"
    "uniform vec3 u_light[32];\n"
    "uniform mat4 u_smat[32];\n"
    "uniform sampler2DShadow u_shadow;\n"

    "uniform float u_exp, u_fade, u_offset, u_bias;\n"
    "uniform vec3 u_cam_pos;\n"
    "vec3 P, N, T, B, V, PN; float A[6]; float RKS;\n"
    "float spec(vec3 l, vec3 v) {\n"
    "  vec3 h = l + v; float hl = length(h);\n"
    "  if (hl < 1e-6) return 0.0;\n"
    "  return RKS * max(dot(PN, l), 0.0) * pow(max(dot(PN, h / hl), 0.0), u_exp);\n"
    "}\n"
    "float shade(int i) {\n"
    "  if (i >= u_nl) return 0.0;\n"
    "  vec3 lw = u_light[i];\n"
    "  vec3 l = vec3(dot(T, lw), dot(B, lw), dot(N, lw));\n"
    "  if (l.z <= 0.0) return 0.0;\n"
    "  float L = A[0] * l.x * l.x + A[1] * l.y * l.y + A[2] * l.x * l.y\n"
    "          + A[3] * l.x + A[4] * l.y + A[5];\n"
    "#if SPEC\n"
    "  L += spec(l, V) - spec(l, vec3(0.0, 0.0, 1.0));\n"
    "#endif\n"
    "  L = max(L, 0.0) * clamp(l.z / u_fade, 0.0, 1.0);\n"
    "#if SHADOWS\n"
    "  vec4 sp = u_smat[i] * vec4(P + N * u_offset, 1.0);\n"
    "  L *= texture(u_shadow, vec3(sp.xy, sp.z - u_bias));\n"
    "#endif\n"
    "  return L;\n"
    "}\n"
    "vec3 CHROMA;\n"
    "bool fetch() {\n"
    "  ivec2 q = ivec2(gl_FragCoord.xy);\n"
    "  vec4 g0 = texelFetch(u_g0, q, 0);\n"
    "  if (g0.w <= 0.0) return false;\n"
    "  vec4 g1 = texelFetch(u_g1, q, 0), g2 = texelFetch(u_g2, q, 0);\n"
    "  vec4 g3 = texelFetch(u_g3, q, 0), g4 = texelFetch(u_g4, q, 0);\n"
    "  vec4 g5 = texelFetch(u_g5, q, 0);\n"
    "  P = g0.xyz; N = normalize(g1.xyz); RKS = g1.w;\n"
    "  T = normalize(g2.xyz - N * dot(N, g2.xyz)); B = g2.w * cross(N, T);\n"
    "  A[0] = g3.x; A[1] = g3.y; A[2] = g3.z; A[3] = g3.w; A[4] = g4.x; A[5] = g4.y;\n"
    "  PN = g5.yzw; float pl = length(PN); PN = pl > 1e-6 ? PN / pl : vec3(0.0, 0.0, 1.0);\n"
    "  CHROMA = vec3(g4.zw, g5.x);\n"
    "  vec3 vw = normalize(u_cam_pos - P);\n"
    "  V = vec3(dot(T, vw), dot(B, vw), dot(N, vw));\n"
    "  return true;\n"
    "}\n";

/* Fragment source of lighting variant k into buf. */
static void light_source(int k, int shadows, int spec, char *buf, size_t cap)
{
    size_t n = 0;
    int i;
    n += (size_t)snprintf(buf + n, cap - n, "#define SHADOWS %d\n#define SPEC %d\n%s",
                          shadows, spec, fs_light_common);
    if (k == 0) {
        snprintf(buf + n, cap - n,
                 "layout(location = 0) out vec4 o0;\n"
                 "void main() {\n"
                 "  if (!fetch()) { o0 = vec4(0.0); return; }\n"
                 "  o0 = vec4(shade(0) * CHROMA, 1.0);\n"
                 "}\n");
        return;
    }
    for (i = 0; i < k; i++)
        n += (size_t)snprintf(buf + n, cap - n,
                              "layout(location = %d) out vec4 o%d;\n", i, i);
    n += (size_t)snprintf(buf + n, cap - n, "void main() {\n  if (!fetch()) {");
    for (i = 0; i < k; i++)
        n += (size_t)snprintf(buf + n, cap - n, " o%d = vec4(0.0);", i);
    n += (size_t)snprintf(buf + n, cap - n, " return; }\n");
    for (i = 0; i < k; i++)
        n += (size_t)snprintf(buf + n, cap - n,
                              "  o%d = vec4(shade(%d), shade(%d), shade(%d), "
                              "shade(%d));\n",
                              i, 4 * i, 4 * i + 1, 4 * i + 2, 4 * i + 3);
    snprintf(buf + n, cap - n, "}\n");
}

static const char *vs_shadow =
    "layout(location = 0) in vec3 a_pos;\n"
    "uniform mat4 u_mvp;\n"
    "void main() { gl_Position = u_mvp * vec4(a_pos, 1.0); }\n";

static const char *fs_shadow = "void main() { }\n";

/* ---- Setup ---- */

static GLuint make_tex2d(GLenum ifmt, uint32_t w, uint32_t h)
{
    GLuint t;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glTexStorage2D(GL_TEXTURE_2D, 1, ifmt, (GLsizei)w, (GLsizei)h);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    return t;
}

static int upload_material(gl_ptm *r, const material *mat, char *err,
                           size_t cap)
{
    uint32_t w = mat->width, h = mat->height, x, y, levels = 1, s;
    size_t px = (size_t)w * h;
    float *buf = malloc(4 * px * sizeof *buf);
    float *spec = NULL;
    int t, k;
    if (!buf) {
        msg(err, cap, "out of memory (texture upload)");
        return -1;
    }
    if (mat->spec && mat->exponent == r->opt.exponent) {
        spec = mat->spec;
    } else {
        spec = malloc(4 * px * sizeof *spec);
        if (!spec) {
            free(buf);
            msg(err, cap, "out of memory (texture upload)");
            return -1;
        }
        for (size_t i = 0; i < px; i++) {
            double a[6], n[3], rks;
            for (k = 0; k < 6; k++)
                a[k] = mat->coef[k * px + i];
            material_specular_texel(a, r->opt.exponent, n, &rks, NULL, NULL);
            for (k = 0; k < 3; k++)
                spec[k * px + i] = (float)n[k];
            spec[3 * px + i] = (float)rks;
        }
    }
    for (s = w > h ? w : h; s > 1; s >>= 1)
        levels++;
    glGenTextures(4, r->tex);
    for (t = 0; t < 4; t++) {
        /* texture row y (GL, bottom first) is material row h-1-y */
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) {
                size_t src = (size_t)(h - 1 - y) * w + x, dst = 4 * ((size_t)y * w + x);
                float v[4] = {0, 0, 0, 0};
                switch (t) {
                case 0:
                    for (k = 0; k < 4; k++)
                        v[k] = mat->coef[k * px + src];
                    break;
                case 1:
                    v[0] = mat->coef[4 * px + src];
                    v[1] = mat->coef[5 * px + src];
                    v[2] = spec[3 * px + src];
                    break;
                case 2:
                    for (k = 0; k < 3; k++)
                        v[k] = mat->chroma[k * px + src];
                    break;
                default:
                    for (k = 0; k < 3; k++)
                        v[k] = spec[k * px + src];
                }
                memcpy(buf + dst, v, sizeof v);
            }
        glBindTexture(GL_TEXTURE_2D, r->tex[t]);
        /* coefficients and colour in float, so that the renderer is exact
         * (the head-on tests agree to 85-99 dB), half floats (about 60 dB)
         * for textures over 2 Mtexels and for the §4.2 normal, to bound
         * the memory (56 bytes a texel in float, with mipmaps 75) */
        glTexStorage2D(GL_TEXTURE_2D, (GLsizei)levels,
                       t == 3 || px > ((size_t)1 << 21) ? GL_RGBA16F : GL_RGBA32F,
                       (GLsizei)w, (GLsizei)h);
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, (GLsizei)w, (GLsizei)h, GL_RGBA,
                        GL_FLOAT, buf);
        glGenerateMipmap(GL_TEXTURE_2D);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                        GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    }
    {
        double mx = 0;
        for (size_t i = 0; i < px; i++)
            mx = fmax(mx, spec[3 * px + i]);
        r->spec_on = r->opt.specular && mx > 1e-6;
    }
    if (spec != mat->spec)
        free(spec);
    free(buf);
    return gl_check("texture upload", err, cap);
}

static int upload_mesh(gl_ptm *r, const mesh *m, char *err, size_t cap)
{
    float *v = malloc((size_t)m->vertex_count * 12 * sizeof *v);
    uint32_t i;
    if (!v) {
        msg(err, cap, "out of memory (mesh upload)");
        return -1;
    }
    r->radius = 0;
    for (i = 0; i < m->vertex_count; i++) {
        float *o = v + 12 * (size_t)i;
        memcpy(o, m->pos[i], 3 * sizeof(float));
        memcpy(o + 3, m->nrm[i], 3 * sizeof(float));
        memcpy(o + 6, m->uv[i], 2 * sizeof(float));
        memcpy(o + 8, m->tan[i], 4 * sizeof(float));
        r->radius = fmax(r->radius, sqrt((double)o[0] * o[0] + (double)o[1] * o[1] +
                                         (double)o[2] * o[2]));
    }
    glGenVertexArrays(1, &r->vao);
    glBindVertexArray(r->vao);
    glGenBuffers(1, &r->vbo);
    glBindBuffer(GL_ARRAY_BUFFER, r->vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((size_t)m->vertex_count * 48), v,
                 GL_STATIC_DRAW);
    glGenBuffers(1, &r->ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, r->ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 (GLsizeiptr)((size_t)m->triangle_count * 12), m->tri,
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 48, (void *)0);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 48, (void *)12);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 48, (void *)24);
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, 48, (void *)32);
    glBindVertexArray(0);
    r->index_count = (GLsizei)(m->triangle_count * 3);
    free(v);
    glGenVertexArrays(1, &r->empty_vao);
    return gl_check("mesh upload", err, cap);
}

gl_ptm *gl_ptm_create(const mesh *m, const material *mat,
                      const gl_ptm_options *o, char *err, size_t cap)
{
    gl_ptm *r;
    char sub[2048];
    double t0 = now();
    if (!m->nrm || !m->uv || !m->tan || !m->triangle_count) {
        msg(err, cap, "internal: the mesh is not prepared");
        return NULL;
    }
    if ((uint64_t)m->triangle_count * 3 > 0x7FFFFFFF) {
        msg(err, cap, "mesh too large for one draw");
        return NULL;
    }
    r = calloc(1, sizeof *r);
    if (!r) {
        msg(err, cap, "out of memory");
        return NULL;
    }
    if (o)
        r->opt = *o;
    else
        gl_ptm_options_default(&r->opt);
    if (r->opt.shadow_size < 16 || r->opt.shadow_size > 8192) {
        msg(err, cap, "shadow map size %u: must be 16 .. 8192",
            r->opt.shadow_size);
        free(r);
        return NULL;
    }
    if (!(r->opt.horizon_fade > 0))
        r->opt.horizon_fade = 1e-6;
    if (!(r->opt.tess_tolerance > 0))
        r->opt.tess_tolerance = 0.02;
    r->prog_persp = gl_program(hdr, vs_geom, NULL, NULL, gs_persp, fs_geom, sub,
                               sizeof sub);
    if (r->prog_persp)
        r->prog_para = gl_program(hdr, vs_geom, tcs_para, tes_para, NULL,
                                  fs_geom, sub, sizeof sub);
    if (r->prog_para)
        r->prog_shadow = gl_program(hdr, vs_shadow, NULL, NULL, NULL,
                                    fs_shadow, sub, sizeof sub);
    if (!r->prog_shadow) {
        msg(err, cap, "%s", sub);
        gl_ptm_destroy(r);
        return NULL;
    }
    if (upload_mesh(r, m, err, cap) != 0 || upload_material(r, mat, err, cap) != 0) {
        gl_ptm_destroy(r);
        return NULL;
    }
    /* Shadow maps live in one atlas of tiles (see ensure_atlas). */
    {
        uint32_t fit = 16384 / r->opt.shadow_size;
        r->batch = fit * fit < GL_PTM_BATCH ? fit * fit : GL_PTM_BATCH;
        r->batch &= ~3u;
        if (!r->batch)
            r->batch = 1;
    }
    glGenFramebuffers(1, &r->shadow_fbo);
    if (gl_check("setup", err, cap) != 0) {
        gl_ptm_destroy(r);
        return NULL;
    }
    r->seconds += now() - t0;
    return r;
}

static void free_targets(gl_ptm *r)
{
    if (r->gfbo) {
        glDeleteFramebuffers(1, &r->gfbo);
        glDeleteTextures(GBUF, r->gtex);
        glDeleteRenderbuffers(1, &r->gdepth);
        glDeleteFramebuffers(1, &r->lfbo);
        glDeleteTextures(8, r->ltex);
    }
    r->gfbo = r->lfbo = r->gdepth = 0;
    memset(r->gtex, 0, sizeof r->gtex);
    memset(r->ltex, 0, sizeof r->ltex);
    free(r->readbuf);
    r->readbuf = NULL;
    r->w = r->h = 0;
}

void gl_ptm_destroy(gl_ptm *r)
{
    if (!r)
        return;
    free_targets(r);
    if (r->prog_persp)
        glDeleteProgram(r->prog_persp);
    if (r->prog_para)
        glDeleteProgram(r->prog_para);
    for (int k = 0; k < 9; k++)
        if (r->prog_light[k])
            glDeleteProgram(r->prog_light[k]);
    if (r->prog_shadow)
        glDeleteProgram(r->prog_shadow);
    if (r->tex[0])
        glDeleteTextures(4, r->tex);
    if (r->shadow_tex)
        glDeleteTextures(1, &r->shadow_tex);
    if (r->shadow_fbo)
        glDeleteFramebuffers(1, &r->shadow_fbo);
    if (r->vao)
        glDeleteVertexArrays(1, &r->vao);
    if (r->empty_vao)
        glDeleteVertexArrays(1, &r->empty_vao);
    if (r->vbo)
        glDeleteBuffers(1, &r->vbo);
    if (r->ibo)
        glDeleteBuffers(1, &r->ibo);
    free(r);
}

static int make_targets(gl_ptm *r, uint32_t w, uint32_t h, char *err,
                        size_t cap)
{
    static const GLenum bufs[8] = {
        GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
        GL_COLOR_ATTACHMENT3, GL_COLOR_ATTACHMENT4, GL_COLOR_ATTACHMENT5,
        GL_COLOR_ATTACHMENT6, GL_COLOR_ATTACHMENT7};
    int i;
    if (r->w == w && r->h == h && r->gfbo)
        return 0;
    free_targets(r);
    r->readbuf = malloc((size_t)w * h * 4 * sizeof(float));
    if (!r->readbuf) {
        msg(err, cap, "out of memory (%ux%u targets)", w, h);
        return -1;
    }
    glGenFramebuffers(1, &r->gfbo);
    glBindFramebuffer(GL_FRAMEBUFFER, r->gfbo);
    for (i = 0; i < GBUF; i++) {
        r->gtex[i] = make_tex2d(GL_RGBA32F, w, h);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + (GLenum)i,
                               GL_TEXTURE_2D, r->gtex[i], 0);
    }
    glGenRenderbuffers(1, &r->gdepth);
    glBindRenderbuffer(GL_RENDERBUFFER, r->gdepth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, (GLsizei)w,
                          (GLsizei)h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
                              GL_RENDERBUFFER, r->gdepth);
    glDrawBuffers(GBUF, bufs);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        msg(err, cap, "G-buffer framebuffer incomplete");
        return -1;
    }
    glGenFramebuffers(1, &r->lfbo);
    glBindFramebuffer(GL_FRAMEBUFFER, r->lfbo);
    for (i = 0; i < 8; i++) {
        r->ltex[i] = make_tex2d(GL_RGBA32F, w, h);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + (GLenum)i,
                               GL_TEXTURE_2D, r->ltex[i], 0);
    }
    /* The G-buffer's depth: the lighting pass runs only where a surface
     * was drawn (early depth test), since llvmpipe would otherwise shade
     * every background pixel too. */
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT,
                              GL_RENDERBUFFER, r->gdepth);
    glDrawBuffers(8, bufs);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        msg(err, cap, "light framebuffer incomplete");
        return -1;
    }
    r->w = w;
    r->h = h;
    return gl_check("render targets", err, cap);
}

static void set_view_uniforms(gl_ptm *r, GLuint p)
{
    const gl_view *v = &r->view;
    float m[16];
    int i, k;
    /* world -> camera: rows are the axes; column-major for GL */
    memset(m, 0, sizeof m);
    for (i = 0; i < 3; i++) {
        double t = 0;
        for (k = 0; k < 3; k++) {
            m[k * 4 + i] = (float)v->axis[i][k];
            t += v->axis[i][k] * v->centre[k];
        }
        m[12 + i] = (float)-t;
    }
    m[15] = 1;
    glUseProgram(p);
    glUniformMatrix4fv(glGetUniformLocation(p, "u_view"), 1, GL_FALSE, m);
    glUniform1i(glGetUniformLocation(p, "u_proj"), (GLint)v->projection);
    glUniform2f(glGetUniformLocation(p, "u_tan"),
                (float)(v->tan_half_fov * v->width / v->height),
                (float)v->tan_half_fov);
    glUniform1f(glGetUniformLocation(p, "u_extent"), (float)v->extent);
    glUniform1f(glGetUniformLocation(p, "u_near"), (float)v->near);
    glUniform1f(glGetUniformLocation(p, "u_far"), (float)v->far);
    glUniform2f(glGetUniformLocation(p, "u_size"), (float)v->width,
                (float)v->height);
    glUniform3f(glGetUniformLocation(p, "u_cam_pos"), (float)v->centre[0],
                (float)v->centre[1], (float)v->centre[2]);
}

int gl_ptm_set_view(gl_ptm *r, const gl_view *v, char *err, size_t cap)
{
    static const float zero[4] = {0, 0, 0, 0};
    GLuint p;
    int i;
    double t0 = now();
    if (!v->width || !v->height || v->width > 8192 || v->height > 8192 ||
        !(v->near > 0) || !(v->far > v->near) ||
        (v->projection == GL_VIEW_PARABOLIC && !(v->extent > 0 && v->extent <= 1)) ||
        (v->projection == GL_VIEW_PERSPECTIVE && !(v->tan_half_fov > 0))) {
        msg(err, cap, "internal: bad view");
        return -1;
    }
    if (make_targets(r, v->width, v->height, err, cap) != 0)
        return -1;
    r->view = *v;
    p = v->projection == GL_VIEW_PARABOLIC ? r->prog_para : r->prog_persp;
    set_view_uniforms(r, p);
    glUniform1f(glGetUniformLocation(p, "u_uv_scale"), (float)r->opt.uv_scale);
    glUniform1f(glGetUniformLocation(p, "u_tess_tol"), (float)r->opt.tess_tolerance);
    for (i = 0; i < 4; i++) {
        char name[16];
        snprintf(name, sizeof name, "u_tex%d", i);
        glActiveTexture(GL_TEXTURE0 + (GLenum)i);
        glBindTexture(GL_TEXTURE_2D, r->tex[i]);
        glUniform1i(glGetUniformLocation(p, name), i);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, r->gfbo);
    glViewport(0, 0, (GLsizei)v->width, (GLsizei)v->height);
    for (i = 0; i < GBUF; i++)
        glClearBufferfv(GL_COLOR, i, zero);
    glClearDepth(1.0);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glBindVertexArray(r->vao);
    if (v->projection == GL_VIEW_PARABOLIC) {
        glPatchParameteri(GL_PATCH_VERTICES, 3);
        glDrawElements(GL_PATCHES, r->index_count, GL_UNSIGNED_INT, 0);
    } else {
        glDrawElements(GL_TRIANGLES, r->index_count, GL_UNSIGNED_INT, 0);
    }
    glBindVertexArray(0);
    r->have_view = 1;
    r->seconds += now() - t0;
    return gl_check("geometry pass", err, cap);
}

/* Read target tex (RGBA32F, current read framebuffer attachment `att`)
 * into r->readbuf. */
static void read_att(gl_ptm *r, GLuint fbo, int att)
{
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0 + (GLenum)att);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, (GLsizei)r->w, (GLsizei)r->h, GL_RGBA, GL_FLOAT,
                 r->readbuf);
}

/* Channel c of the read buffer into plane out, rows top first. */
static void deinterleave(const gl_ptm *r, int c, float *out)
{
    uint32_t x, y;
    for (y = 0; y < r->h; y++) {
        const float *src = r->readbuf + 4 * (size_t)(r->h - 1 - y) * r->w + c;
        float *dst = out + (size_t)y * r->w;
        for (x = 0; x < r->w; x++)
            dst[x] = src[4 * (size_t)x];
    }
}

int gl_ptm_read_geometry(gl_ptm *r, float *dist, float *chroma, float *pos,
                         char *err, size_t cap)
{
    size_t px;
    double t0 = now();
    if (!r->have_view) {
        msg(err, cap, "internal: no view");
        return -1;
    }
    px = (size_t)r->w * r->h;
    if (dist || pos) {
        read_att(r, r->gfbo, 0);
        if (dist)
            deinterleave(r, 3, dist);
        if (pos) {
            deinterleave(r, 0, pos);
            deinterleave(r, 1, pos + px);
            deinterleave(r, 2, pos + 2 * px);
        }
    }
    if (chroma) {
        read_att(r, r->gfbo, 4);
        deinterleave(r, 2, chroma);
        deinterleave(r, 3, chroma + px);
        read_att(r, r->gfbo, 5);
        deinterleave(r, 0, chroma + 2 * px);
    }
    r->seconds += now() - t0;
    return gl_check("geometry readback", err, cap);
}

/* World -> shadow texture coordinates for a light towards l. */
static void shadow_matrix(const gl_ptm *r, const double l[3], float tex[16],
                          float ndc[16])
{
    double z[3] = {l[0], l[1], l[2]}, x[3], y[3], up[3] = {0, 1, 0};
    double R = r->radius * 1.02 + 1e-6;
    int k;
    normalize3(z);
    if (fabs(z[1]) > 0.9) {
        up[1] = 0;
        up[0] = 1;
    }
    cross3(up, z, x);
    normalize3(x);
    cross3(z, x, y);
    memset(ndc, 0, 16 * sizeof *ndc);
    for (k = 0; k < 3; k++) {
        ndc[k * 4 + 0] = (float)(x[k] / R);
        ndc[k * 4 + 1] = (float)(y[k] / R);
        ndc[k * 4 + 2] = (float)(-z[k] / R);
    }
    ndc[15] = 1;
    for (k = 0; k < 16; k++)
        tex[k] = ndc[k];
    for (k = 0; k < 3; k++) { /* 0.5 * ndc + 0.5 */
        tex[k * 4 + 0] = 0.5f * ndc[k * 4 + 0];
        tex[k * 4 + 1] = 0.5f * ndc[k * 4 + 1];
        tex[k * 4 + 2] = 0.5f * ndc[k * 4 + 2];
    }
    tex[12] = tex[13] = tex[14] = 0.5f;
}

/* A depth atlas with room for n shadow maps: cols x rows tiles of
 * shadow_size, at most 16384 texels a side. One framebuffer and one clear
 * for a whole batch let llvmpipe bin all the maps' draws as one scene;
 * a layered texture, re-attached per light, was about 3x slower. */
static int ensure_atlas(gl_ptm *r, uint32_t n, char *err, size_t cap)
{
    uint32_t S = r->opt.shadow_size, cols, rows;
    cols = n < 8 ? n : 8;
    if (cols * S > 16384)
        cols = 16384 / S;
    rows = (n + cols - 1) / cols;
    if (r->atlas_cols && r->atlas_cols * r->atlas_rows >= n)
        return 0;
    if (rows * S > 16384) {
        msg(err, cap, "internal: shadow atlas too large");
        return -1;
    }
    if (r->shadow_tex)
        glDeleteTextures(1, &r->shadow_tex);
    glGenTextures(1, &r->shadow_tex);
    glBindTexture(GL_TEXTURE_2D, r->shadow_tex);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_DEPTH_COMPONENT32F, (GLsizei)(cols * S),
                   (GLsizei)(rows * S));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE,
                    GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glBindFramebuffer(GL_FRAMEBUFFER, r->shadow_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D,
                           r->shadow_tex, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        msg(err, cap, "shadow framebuffer incomplete");
        return -1;
    }
    r->atlas_cols = cols;
    r->atlas_rows = rows;
    return gl_check("shadow atlas", err, cap);
}

/* Shadow maps for n <= r->batch lights and the lighting pass. */
static int light_pass(gl_ptm *r, const double (*light)[3], uint32_t n,
                      int colour, char *err, size_t cap)
{
    float smat[GL_PTM_BATCH][16], lv[GL_PTM_BATCH][3];
    double texel = 2 * (r->radius * 1.02) / r->opt.shadow_size;
    double tprof = now();
    uint32_t i;
    int variant = colour ? 0 : (int)(n + 3) / 4;
    GLuint p;
    if (!r->prog_light[variant]) {
        char src[16384], sub[2048];
        light_source(variant, r->opt.shadows, r->spec_on, src, sizeof src);
        r->prog_light[variant] =
            gl_program(hdr, vs_full, NULL, NULL, NULL, src, sub, sizeof sub);
        if (!r->prog_light[variant]) {
            msg(err, cap, "%s", sub);
            return -1;
        }
    }
    p = r->prog_light[variant];
    if (r->opt.shadows) {
        if (ensure_atlas(r, n, err, cap) != 0)
            return -1;
        glBindFramebuffer(GL_FRAMEBUFFER, r->shadow_fbo);
        glDisable(GL_SCISSOR_TEST);
        glClearDepth(1.0);
        glClear(GL_DEPTH_BUFFER_BIT);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(2.0f, 4.0f);
        glUseProgram(r->prog_shadow);
        glBindVertexArray(r->vao);
    }
    for (i = 0; i < n; i++) {
        float ndc[16];
        double l[3] = {light[i][0], light[i][1], light[i][2]};
        uint32_t tx = r->opt.shadows ? i % r->atlas_cols : 0,
                 ty = r->opt.shadows ? i / r->atlas_cols : 0;
        normalize3(l);
        shadow_matrix(r, l, smat[i], ndc);
        if (r->opt.shadows) {
            /* texture coordinates of tile (tx, ty) of the atlas */
            double sx = 1.0 / r->atlas_cols, sy = 1.0 / r->atlas_rows;
            int k;
            for (k = 0; k < 4; k++) {
                smat[i][k * 4 + 0] = (float)(smat[i][k * 4 + 0] * sx);
                smat[i][k * 4 + 1] = (float)(smat[i][k * 4 + 1] * sy);
            }
            smat[i][12] += (float)(tx * sx);
            smat[i][13] += (float)(ty * sy);
        }
        lv[i][0] = (float)l[0];
        lv[i][1] = (float)l[1];
        lv[i][2] = (float)l[2];
        if (r->opt.shadows) {
            glUniformMatrix4fv(glGetUniformLocation(r->prog_shadow, "u_mvp"), 1,
                               GL_FALSE, ndc);
            glViewport((GLint)(tx * r->opt.shadow_size),
                       (GLint)(ty * r->opt.shadow_size),
                       (GLsizei)r->opt.shadow_size, (GLsizei)r->opt.shadow_size);
            glDrawElements(GL_TRIANGLES, r->index_count, GL_UNSIGNED_INT, 0);
        }
    }
    if (r->opt.shadows)
        glDisable(GL_POLYGON_OFFSET_FILL);
    if (getenv("PTLF_GL_PROFILE")) {
        glFinish();
        fprintf(stderr, "shadow maps %u: %.3f\n", n, now() - tprof);
        tprof = now();
    }
    set_view_uniforms(r, p);
    glUniform1i(glGetUniformLocation(p, "u_nl"), (GLint)n);
    glUniform3fv(glGetUniformLocation(p, "u_light"), (GLsizei)n, &lv[0][0]);
    glUniformMatrix4fv(glGetUniformLocation(p, "u_smat"), (GLsizei)n, GL_FALSE,
                       &smat[0][0]);
    glUniform1f(glGetUniformLocation(p, "u_exp"), (float)r->opt.exponent);
    glUniform1f(glGetUniformLocation(p, "u_fade"), (float)r->opt.horizon_fade);
    glUniform1f(glGetUniformLocation(p, "u_offset"), (float)(1.5 * texel));
    glUniform1f(glGetUniformLocation(p, "u_bias"),
                (float)(0.5 * texel / (2 * r->radius * 1.02)));
    for (i = 0; i < GBUF; i++) {
        char name[8];
        snprintf(name, sizeof name, "u_g%u", i);
        glActiveTexture(GL_TEXTURE0 + i);
        glBindTexture(GL_TEXTURE_2D, r->gtex[i]);
        glUniform1i(glGetUniformLocation(p, name), (GLint)i);
    }
    glActiveTexture(GL_TEXTURE0 + GBUF);
    glBindTexture(GL_TEXTURE_2D, r->shadow_tex);
    glUniform1i(glGetUniformLocation(p, "u_shadow"), GBUF);
    glBindFramebuffer(GL_FRAMEBUFFER, r->lfbo);
    {
        static const GLenum bufs[8] = {
            GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
            GL_COLOR_ATTACHMENT3, GL_COLOR_ATTACHMENT4, GL_COLOR_ATTACHMENT5,
            GL_COLOR_ATTACHMENT6, GL_COLOR_ATTACHMENT7};
        glDrawBuffers(variant ? variant : 1, bufs);
    }
    glViewport(0, 0, (GLsizei)r->w, (GLsizei)r->h);
    {
        static const float zero[4] = {0, 0, 0, 0};
        for (i = 0; i < (uint32_t)(variant ? variant : 1); i++)
            glClearBufferfv(GL_COLOR, (GLint)i, zero);
    }
    /* the full-screen triangle lies at depth 1: it passes only where the
     * geometry pass stored a nearer surface */
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GREATER);
    glDepthMask(GL_FALSE);
    glBindVertexArray(r->empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glBindVertexArray(0);
    if (getenv("PTLF_GL_PROFILE")) {
        glFinish();
        fprintf(stderr, "lighting %u: %.3f\n", n, now() - tprof);
    }
    return gl_check("lighting pass", err, cap);
}

int gl_ptm_luminance(gl_ptm *r, const double (*light)[3], uint32_t n,
                     float *lum, char *err, size_t cap)
{
    uint32_t b, i;
    size_t px;
    double t0 = now();
    if (!r->have_view) {
        msg(err, cap, "internal: no view");
        return -1;
    }
    px = (size_t)r->w * r->h;
    for (b = 0; b < n; b += r->batch) {
        uint32_t m = n - b < r->batch ? n - b : r->batch;
        if (light_pass(r, light + b, m, 0, err, cap) != 0)
            return -1;
        for (i = 0; i < (m + 3) / 4; i++) {
            uint32_t c;
            read_att(r, r->lfbo, (int)i);
            for (c = 0; c < 4 && 4 * i + c < m; c++)
                deinterleave(r, (int)c, lum + (size_t)(b + 4 * i + c) * px);
        }
    }
    r->seconds += now() - t0;
    return gl_check("luminance readback", err, cap);
}

int gl_ptm_colour(gl_ptm *r, const double light[3], float *rgb, char *err,
                  size_t cap)
{
    uint32_t x, y;
    double t0 = now();
    if (!r->have_view) {
        msg(err, cap, "internal: no view");
        return -1;
    }
    if (light_pass(r, (const double(*)[3])light, 1, 1, err, cap) != 0)
        return -1;
    read_att(r, r->lfbo, 0);
    for (y = 0; y < r->h; y++)
        for (x = 0; x < r->w; x++) {
            const float *s = r->readbuf + 4 * ((size_t)(r->h - 1 - y) * r->w + x);
            float *d = rgb + 3 * ((size_t)y * r->w + x);
            d[0] = s[0];
            d[1] = s[1];
            d[2] = s[2];
        }
    r->seconds += now() - t0;
    return gl_check("colour readback", err, cap);
}

double gl_ptm_seconds(const gl_ptm *r) { return r->seconds; }
