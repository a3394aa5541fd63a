/*
 * gl_ptm_shaders.c - the 3D PTM renderer's GLSL (gl_ptm_internal.h): the
 * geometry passes (perspective and parabolic cameras), the shadow pass,
 * and the deferred lighting pass's variants.
 */
#include "gl_ptm_internal.h"

#include <stdio.h>

/* LAYERS 1: the materials of an asset (material.h `layers`): the textures
 * are arrays with one layer per material, the vertex attribute 4 is the
 * layer, and the §4.2 exponent comes per texel (texture 3's w), carried to
 * the lighting pass in g2.w = handedness * (1 + exponent). With LAYERS 0
 * the macros expand to the single-material program exactly. */
#define HDR_LAYERS                                                             \
    "#if LAYERS\n"                                                             \
    "#define V_LAYER float layer;\n"                                           \
    "#define T_LAYER flat float layer;\n"                                      \
    "#define COPY_LAYER(d, s) d.layer = s.layer;\n"                            \
    "#define TEX2D sampler2DArray\n"                                           \
    "#define TC(uv) vec3(uv, tri.layer)\n"                                     \
    "#define G2W(hand, e) ((hand) * (1.0 + (e)))\n"                            \
    "#else\n"                                                                  \
    "#define V_LAYER\n"                                                        \
    "#define T_LAYER\n"                                                        \
    "#define COPY_LAYER(d, s)\n"                                               \
    "#define TEX2D sampler2D\n"                                                \
    "#define TC(uv) uv\n"                                                      \
    "#define G2W(hand, e) (hand)\n"                                            \
    "#endif\n"
#define HDR_BODY                                                               \
    "uniform mat4 u_view;\n"    /* world -> camera frame */ \
    "uniform int u_proj;\n"     /* 0 perspective, 1 parabolic */ \
    "uniform vec2 u_tan;\n" \
    "uniform float u_extent;\n" \
    "uniform float u_near, u_far;\n" \
    "uniform vec2 u_size;\n" \
    "vec4 project(vec3 p) {\n" \
    "  if (u_proj == 0) {\n" \
    "    float a = (u_far + u_near) / (u_near - u_far);\n" \
    "    float b = 2.0 * u_far * u_near / (u_near - u_far);\n" \
    "    return vec4(p.x / u_tan.x, p.y / u_tan.y, a * p.z + b, -p.z);\n" \
    "  }\n" \
    "  float r = length(p);\n" \
    "  vec3 d = p / r;\n" \
    "  float k = 1.0 / ((1.0 - d.z) * u_extent);\n" \
    "  return vec4(d.x * k, d.y * k, (r - u_near) / (u_far - u_near) * 2.0 - 1.0, 1.0);\n" \
    "}\n"

static const char hdr[] = "#version 450 core\n#define LAYERS 0\n" HDR_LAYERS HDR_BODY;
static const char hdr_layers[] = "#version 450 core\n#define LAYERS 1\n" HDR_LAYERS HDR_BODY;


static const char vs_geom[] =
    "layout(location = 0) in vec3 a_pos;\n"
    "layout(location = 1) in vec3 a_nrm;\n"
    "layout(location = 2) in vec2 a_uv;\n"
    "layout(location = 3) in vec4 a_tan;\n"
    "#if LAYERS\n"
    "layout(location = 4) in float a_layer;\n"
    "#endif\n"
    "uniform float u_uv_scale;\n"
    "out V { vec3 pc; vec3 n; vec2 uv; vec4 t; V_LAYER } vo;\n"
    "void main() {\n"
    "#if LAYERS\n"
    "  vo.layer = a_layer;\n"
    "#endif\n"
    "  vo.pc = (u_view * vec4(a_pos, 1.0)).xyz;\n"
    "  vo.n = a_nrm; vo.uv = a_uv * u_uv_scale; vo.t = a_tan;\n"
    "  gl_Position = project(vo.pc);\n"
    "}\n";

#define TRI_BLOCK                                                              \
    "T { flat vec3 p0; flat vec3 p1; flat vec3 p2;"                            \
    " flat vec3 n0; flat vec3 n1; flat vec3 n2;"                               \
    " flat vec4 t0; flat vec4 t1; flat vec4 t2;"                               \
    " flat vec2 uv0; flat vec2 uv1; flat vec2 uv2; T_LAYER }"

static const char gs_persp[] =
    "layout(triangles) in;\n"
    "layout(triangle_strip, max_vertices = 3) out;\n"
    "in V { vec3 pc; vec3 n; vec2 uv; vec4 t; V_LAYER } gi[];\n"
    "out " TRI_BLOCK " to;\n"
    "void main() {\n"
    "  for (int i = 0; i < 3; i++) {\n"
    "    to.p0 = gi[0].pc; to.p1 = gi[1].pc; to.p2 = gi[2].pc;\n"
    "    to.n0 = gi[0].n; to.n1 = gi[1].n; to.n2 = gi[2].n;\n"
    "    to.t0 = gi[0].t; to.t1 = gi[1].t; to.t2 = gi[2].t;\n"
    "    to.uv0 = gi[0].uv; to.uv1 = gi[1].uv; to.uv2 = gi[2].uv;\n"
    "    COPY_LAYER(to, gi[0])\n"
    "    gl_Position = gl_in[i].gl_Position;\n"
    "    EmitVertex();\n"
    "  }\n"
    "  EndPrimitive();\n"
    "}\n";

static const char tcs_para[] =
    "layout(vertices = 3) out;\n"
    "in V { vec3 pc; vec3 n; vec2 uv; vec4 t; V_LAYER } ci[];\n"
    "out V { vec3 pc; vec3 n; vec2 uv; vec4 t; V_LAYER } co[];\n"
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
    "  COPY_LAYER(co[gl_InvocationID], ci[gl_InvocationID])\n"
    "  if (gl_InvocationID == 0) {\n"
    "    float e0 = level(ci[1].pc, ci[2].pc);\n"
    "    float e1 = level(ci[2].pc, ci[0].pc);\n"
    "    float e2 = level(ci[0].pc, ci[1].pc);\n"
    "    gl_TessLevelOuter[0] = e0; gl_TessLevelOuter[1] = e1;\n"
    "    gl_TessLevelOuter[2] = e2;\n"
    "    gl_TessLevelInner[0] = max(e0, max(e1, e2));\n"
    "  }\n"
    "}\n";

static const char tes_para[] =
    "layout(triangles, equal_spacing, ccw) in;\n"
    "in V { vec3 pc; vec3 n; vec2 uv; vec4 t; V_LAYER } ei[];\n"
    "out " TRI_BLOCK " to;\n"
    "void main() {\n"
    "  vec3 b = gl_TessCoord;\n"
    "  vec3 pc = b.x * ei[0].pc + b.y * ei[1].pc + b.z * ei[2].pc;\n"
    "  to.p0 = ei[0].pc; to.p1 = ei[1].pc; to.p2 = ei[2].pc;\n"
    "  to.n0 = ei[0].n; to.n1 = ei[1].n; to.n2 = ei[2].n;\n"
    "  to.t0 = ei[0].t; to.t1 = ei[1].t; to.t2 = ei[2].t;\n"
    "  to.uv0 = ei[0].uv; to.uv1 = ei[1].uv; to.uv2 = ei[2].uv;\n"
    "  COPY_LAYER(to, ei[0])\n"
    "  gl_Position = project(pc);\n"
    "}\n";

static const char fs_geom[] =
    "in " TRI_BLOCK " tri;\n"
    "uniform vec3 u_cam_pos;\n"
    "uniform TEX2D u_tex0, u_tex1, u_tex2, u_tex3;\n"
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
    "  vec4 c0 = textureGrad(u_tex0, TC(uv), dx, dy);\n"
    "  vec4 c1 = textureGrad(u_tex1, TC(uv), dx, dy);\n"
    "  vec4 c2 = textureGrad(u_tex2, TC(uv), dx, dy);\n"
    "  vec4 c3 = textureGrad(u_tex3, TC(uv), dx, dy);\n"
    "  g0 = vec4(pw, max(dot(pc, d), 1e-6));\n"
    "  g1 = vec4(n, c1.z);\n"
    "  g2 = vec4(t, G2W(t4.w < 0.0 ? -1.0 : 1.0, c3.w));\n"
    "  g3 = c0;\n"
    "  g4 = vec4(c1.xy, c2.xy);\n"
    "  g5 = vec4(c2.z, c3.xyz);\n"
    "}\n";

static const char vs_full[] =
    "void main() {\n"
    "  vec2 p = vec2((gl_VertexID & 1) * 4 - 1, (gl_VertexID & 2) * 2 - 1);\n"
    "  gl_Position = vec4(p, 1.0, 1.0);\n"
    "}\n";

/* The lighting pass. llvmpipe runs both sides of every branch, so the
 * number of lights a program evaluates is fixed at compile time: variant
 * k (1..8) evaluates 4k lights into k RGBA32F targets; variant 0 one light
 * as colour. Generated by light_source(). */
static const char fs_light_common[] =
    "uniform sampler2D u_g0, u_g1, u_g2, u_g3, u_g4, u_g5;\n"
    "uniform int u_nl;\n"
    "uniform vec3 u_light[32];\n"
    "uniform mat4 u_smat[32];\n"
    "uniform sampler2DShadow u_shadow;\n"

    "uniform float u_exp, u_fade, u_offset, u_bias;\n"
    "uniform vec3 u_cam_pos;\n"
    "vec3 P, N, T, B, V, PN; float A[6]; float RKS;\n"
    "#if LAYERS\n"
    "float EXP;\n"
    "#else\n"
    "#define EXP u_exp\n"
    "#endif\n"
    "float spec(vec3 l, vec3 v) {\n"
    "  vec3 h = l + v; float hl = length(h);\n"
    "  if (hl < 1e-6) return 0.0;\n"
    "  return RKS * max(dot(PN, l), 0.0) * pow(max(dot(PN, h / hl), 0.0), EXP);\n"
    "}\n"
    "float shade(int i) {\n"
    "  if (i >= u_nl) return 0.0;\n"
    "#if VISIBILITY\n"
    /* the lighting's own shadow test (same offset, bias and PCF), at any
     * elevation: the cast-shadow visibility of spec 1.1 §15 */
    "#if SHADOWS\n"
    "  vec4 vp = u_smat[i] * vec4(P + N * u_offset, 1.0);\n"
    "  return texture(u_shadow, vec3(vp.xy, vp.z - u_bias));\n"
    "#else\n"
    "  return 1.0;\n"
    "#endif\n"
    "#endif\n"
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
    "#if LAYERS\n"
    "  EXP = abs(g2.w) - 1.0;\n"
    "  T = normalize(g2.xyz - N * dot(N, g2.xyz)); B = sign(g2.w) * cross(N, T);\n"
    "#else\n"
    "  T = normalize(g2.xyz - N * dot(N, g2.xyz)); B = g2.w * cross(N, T);\n"
    "#endif\n"
    "  A[0] = g3.x; A[1] = g3.y; A[2] = g3.z; A[3] = g3.w; A[4] = g4.x; A[5] = g4.y;\n"
    "  PN = g5.yzw; float pl = length(PN); PN = pl > 1e-6 ? PN / pl : vec3(0.0, 0.0, 1.0);\n"
    "  CHROMA = vec3(g4.zw, g5.x);\n"
    "  vec3 vw = normalize(u_cam_pos - P);\n"
    "  V = vec3(dot(T, vw), dot(B, vw), dot(N, vw));\n"
    "  return true;\n"
    "}\n";

/* Fragment source of lighting variant k into buf. */
void gl_ptm_light_source(int k, int shadows, int spec, int vis, char *buf,
                         size_t cap)
{
    size_t n = 0;
    int i;
    n += (size_t)snprintf(buf + n, cap - n, "#define SHADOWS %d\n#define SPEC %d\n#define VISIBILITY %d\n%s",
                          shadows, spec, vis, fs_light_common);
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

static const char vs_shadow[] =
    "layout(location = 0) in vec3 a_pos;\n"
    "uniform mat4 u_mvp;\n"
    "void main() { gl_Position = u_mvp * vec4(a_pos, 1.0); }\n";

static const char fs_shadow[] = "void main() { }\n";

const gl_ptm_glsl gl_ptm_src = {hdr, hdr_layers, vs_geom, gs_persp, tcs_para, tes_para, fs_geom, vs_full, vs_shadow, fs_shadow};
