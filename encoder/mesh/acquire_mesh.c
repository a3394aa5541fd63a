/*
 * acquire_mesh.c - preparing meshes for rendering (mesh.h): validation,
 * smooth normals, normalisation into the unit sphere, the built-in meshes
 * and a brute-force ray test.
 */
#include "mesh.h"
#include "vec3.h"
#include "diag.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

int mesh_alloc(mesh *m, uint32_t vertices, uint32_t triangles, int normals,
               int uvs)
{
    memset(m, 0, sizeof *m);
    m->vertex_count = vertices;
    m->triangle_count = triangles;
    m->scale = 1;
    m->pos = calloc(vertices ? vertices : 1, sizeof *m->pos);
    m->tri = calloc(triangles ? triangles : 1, sizeof *m->tri);
    if (normals)
        m->nrm = calloc(vertices ? vertices : 1, sizeof *m->nrm);
    if (uvs)
        m->uv = calloc(vertices ? vertices : 1, sizeof *m->uv);
    if (!m->pos || !m->tri || (normals && !m->nrm) || (uvs && !m->uv)) {
        mesh_free(m);
        return -1;
    }
    return 0;
}

void mesh_free(mesh *m)
{
    if (!m)
        return;
    free(m->pos);
    free(m->nrm);
    free(m->uv);
    free(m->tan);
    free(m->tri);
    free(m->tri_mat);
    memset(m, 0, sizeof *m);
}

void mesh_prepare_defaults(mesh_prepare_options *o)
{
    memset(o, 0, sizeof *o);
    o->uv = MESH_UV_FILE;
    o->normalise = 1;
}

static void sub3(const float a[3], const float b[3], double o[3])
{
    o[0] = (double)a[0] - b[0];
    o[1] = (double)a[1] - b[1];
    o[2] = (double)a[2] - b[2];
}

/* Twice the area vector of triangle f. */
static void face_normal(const mesh *m, uint32_t f, double n[3])
{
    double e1[3], e2[3];
    sub3(m->pos[m->tri[f][1]], m->pos[m->tri[f][0]], e1);
    sub3(m->pos[m->tri[f][2]], m->pos[m->tri[f][0]], e2);
    cross3(e1, e2, n);
}

/* Order of vertices by position, for welding. */
static const mesh *sort_mesh;
static int cmp_pos(const void *a, const void *b)
{
    const float *p = sort_mesh->pos[*(const uint32_t *)a];
    const float *q = sort_mesh->pos[*(const uint32_t *)b];
    int k;
    for (k = 0; k < 3; k++)
        if (p[k] != q[k])
            return p[k] < q[k] ? -1 : 1;
    return *(const uint32_t *)a < *(const uint32_t *)b ? -1 : 1;
}

/* Smooth normals: area-weighted face normals summed per position. */
static int smooth_normals(mesh *m, char *err, size_t cap)
{
    double (*acc)[3] = calloc(m->vertex_count, sizeof *acc);
    uint32_t *order = malloc(m->vertex_count * sizeof *order), i, f, bad = 0;
    int k;
    if (!acc || !order) {
        free(acc);
        free(order);
        msg(err, cap, "out of memory (normals)");
        return -1;
    }
    if (!m->nrm && !(m->nrm = calloc(m->vertex_count, sizeof *m->nrm))) {
        free(acc);
        free(order);
        msg(err, cap, "out of memory (normals)");
        return -1;
    }
    for (f = 0; f < m->triangle_count; f++) {
        double n[3];
        face_normal(m, f, n);
        for (k = 0; k < 3; k++) {
            double *a = acc[m->tri[f][k]];
            a[0] += n[0];
            a[1] += n[1];
            a[2] += n[2];
        }
    }
    for (i = 0; i < m->vertex_count; i++)
        order[i] = i;
    sort_mesh = m;
    qsort(order, m->vertex_count, sizeof *order, cmp_pos);
    for (i = 0; i < m->vertex_count;) {
        uint32_t j = i + 1, q;
        double s[3];
        while (j < m->vertex_count &&
               !memcmp(m->pos[order[j]], m->pos[order[i]], sizeof m->pos[0]))
            j++;
        s[0] = s[1] = s[2] = 0;
        for (q = i; q < j; q++)
            for (k = 0; k < 3; k++)
                s[k] += acc[order[q]][k];
        for (q = i; q < j; q++) {
            double l = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
            float *n = m->nrm[order[q]];
            if (l > 0) {
                n[0] = (float)(s[0] / l);
                n[1] = (float)(s[1] / l);
                n[2] = (float)(s[2] / l);
            } else { /* unused vertex, or faces that cancel */
                n[0] = 0;
                n[1] = 0;
                n[2] = 1;
                bad++;
            }
        }
        i = j;
    }
    (void)bad;
    free(acc);
    free(order);
    m->normals_from_file = 0;
    return 0;
}

int mesh_prepare(mesh *m, const mesh_prepare_options *opt, char *err,
                 size_t cap)
{
    mesh_prepare_options def;
    double lo[3] = {INFINITY, INFINITY, INFINITY},
           hi[3] = {-INFINITY, -INFINITY, -INFINITY}, r2 = 0, area = 0,
           tiny;
    uint32_t i, f, kept = 0;
    uint8_t *used;
    int k, need_normals = !m->nrm;
    if (!opt) {
        mesh_prepare_defaults(&def);
        opt = &def;
    }
    if (m->vertex_count < 3 || m->triangle_count < 1) {
        msg(err, cap, "the mesh has no triangles");
        return -1;
    }
    for (i = 0; i < m->vertex_count; i++)
        for (k = 0; k < 3; k++)
            if (!isfinite(m->pos[i][k])) {
                msg(err, cap, "degenerate geometry: vertex %u has a "
                              "non-finite coordinate (%g)", i,
                    (double)m->pos[i][k]);
                return -1;
            }
    if (m->uv)
        for (i = 0; i < m->vertex_count; i++)
            if (!isfinite(m->uv[i][0]) || !isfinite(m->uv[i][1])) {
                msg(err, cap, "vertex %u has a non-finite texture coordinate",
                    i);
                return -1;
            }
    used = calloc(m->vertex_count, 1);
    if (!used) {
        msg(err, cap, "out of memory");
        return -1;
    }
    for (f = 0; f < m->triangle_count; f++)
        for (k = 0; k < 3; k++) {
            if (m->tri[f][k] >= m->vertex_count) {
                free(used);
                msg(err, cap, "triangle %u refers to vertex %u of %u", f,
                    m->tri[f][k], m->vertex_count);
                return -1;
            }
            used[m->tri[f][k]] = 1;
        }
    for (i = 0; i < m->vertex_count; i++)
        if (used[i])
            for (k = 0; k < 3; k++) {
                lo[k] = fmin(lo[k], m->pos[i][k]);
                hi[k] = fmax(hi[k], m->pos[i][k]);
            }
    for (k = 0; k < 3; k++)
        m->centre[k] = 0.5 * (lo[k] + hi[k]);
    for (i = 0; i < m->vertex_count; i++)
        if (used[i]) {
            double d = 0;
            for (k = 0; k < 3; k++)
                d += (m->pos[i][k] - m->centre[k]) * (m->pos[i][k] - m->centre[k]);
            r2 = fmax(r2, d);
        }
    /* Zero-area triangles carry no surface: drop them. */
    tiny = 1e-14 * r2;
    for (f = 0; f < m->triangle_count; f++) {
        double n[3], a2;
        face_normal(m, f, n);
        a2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if (!(a2 > tiny * tiny) || m->tri[f][0] == m->tri[f][1] ||
            m->tri[f][1] == m->tri[f][2] || m->tri[f][0] == m->tri[f][2])
            continue;
        area += 0.5 * sqrt(a2);
        memmove(m->tri[kept], m->tri[f], sizeof m->tri[0]);
        if (m->tri_mat)
            m->tri_mat[kept] = m->tri_mat[f];
        kept++;
    }
    free(used);
    if (kept == 0 || !(r2 > 0)) {
        msg(err, cap, "degenerate geometry: all %u triangles have zero area",
            m->triangle_count);
        return -1;
    }
    m->dropped_triangles += m->triangle_count - kept;
    m->triangle_count = kept;
    (void)area;
    if (opt->normalise) {
        double s = 1 / sqrt(r2);
        m->scale = s;
        for (i = 0; i < m->vertex_count; i++)
            for (k = 0; k < 3; k++)
                m->pos[i][k] = (float)((m->pos[i][k] - m->centre[k]) * s);
    } else {
        m->centre[0] = m->centre[1] = m->centre[2] = 0;
        m->scale = 1;
    }
    /* Normals: from the file unless missing or unusable. */
    if (!need_normals)
        for (i = 0; i < m->vertex_count; i++) {
            double l = 0;
            for (k = 0; k < 3; k++) {
                if (!isfinite(m->nrm[i][k]))
                    l = -1;
                if (l >= 0)
                    l += (double)m->nrm[i][k] * m->nrm[i][k];
            }
            if (!(l > 1e-12)) {
                need_normals = 1;
                break;
            }
            l = sqrt(l);
            for (k = 0; k < 3; k++)
                m->nrm[i][k] = (float)(m->nrm[i][k] / l);
        }
    if (need_normals && smooth_normals(m, err, cap) != 0)
        return -1;
    /* UVs. */
    if (m->uv && opt->flip_v && !opt->force_uv)
        for (i = 0; i < m->vertex_count; i++)
            m->uv[i][1] = 1 - m->uv[i][1];
    if (opt->uv != MESH_UV_FILE && (!m->uv || opt->force_uv)) {
        if (mesh_generate_uv(m, opt->uv, err, cap) != 0)
            return -1;
    } else if (!m->uv) {
        msg(err, cap, "the mesh has no texture coordinates (UVs): generate "
                      "them with --uv spherical|cylindrical|box");
        return -1;
    } else {
        snprintf(m->uv_mode, sizeof m->uv_mode, "file");
    }
    return mesh_compute_tangents(m, err, cap);
}

int mesh_load(const char *path, const mesh_prepare_options *o, mesh *m,
              char *err, size_t cap)
{
    char sub[768];
    if (mesh_read_draco(path, m, err, cap) != 0)
        return -1;
    if (mesh_prepare(m, o, sub, sizeof sub) != 0) {
        msg(err, cap, "%s: %s", path, sub);
        mesh_free(m);
        return -1;
    }
    return 0;
}

int mesh_builtin_torus(mesh *m, uint32_t seg, uint32_t sides, double tube,
                       double u_repeat, double v_repeat, char *err,
                       size_t cap)
{
    uint32_t i, j, nv, nt;
    if (seg < 3 || sides < 3 || seg > 4096 || sides > 4096 || !(tube > 0) ||
        !(tube < 1)) {
        msg(err, cap, "torus: bad parameters");
        return -1;
    }
    nv = (seg + 1) * (sides + 1);
    nt = 2 * seg * sides;
    if (mesh_alloc(m, nv, nt, 1, 1) != 0) {
        msg(err, cap, "out of memory");
        return -1;
    }
    /* phi runs clockwise seen from +y so that (dP/du, dP/dv, n) is
     * right-handed. */
    for (j = 0; j <= sides; j++)
        for (i = 0; i <= seg; i++) {
            double ph = 2 * PI * i / seg, th = 2 * PI * j / sides;
            double cp = cos(ph), sp = sin(ph), ct = cos(th), st = sin(th);
            uint32_t v = j * (seg + 1) + i;
            if (i == seg) {
                cp = 1;
                sp = 0;
            }
            if (j == sides) {
                ct = 1;
                st = 0;
            }
            m->pos[v][0] = (float)((1 + tube * ct) * cp);
            m->pos[v][1] = (float)(tube * st);
            m->pos[v][2] = (float)(-(1 + tube * ct) * sp);
            m->nrm[v][0] = (float)(ct * cp);
            m->nrm[v][1] = (float)st;
            m->nrm[v][2] = (float)(-ct * sp);
            m->uv[v][0] = (float)(u_repeat * i / seg);
            m->uv[v][1] = (float)(v_repeat * j / sides);
        }
    for (j = 0; j < sides; j++)
        for (i = 0; i < seg; i++) {
            uint32_t a = j * (seg + 1) + i, b = a + 1, c = a + seg + 2,
                     d = a + seg + 1, t = 2 * (j * seg + i);
            m->tri[t][0] = a;
            m->tri[t][1] = b;
            m->tri[t][2] = c;
            m->tri[t + 1][0] = a;
            m->tri[t + 1][1] = c;
            m->tri[t + 1][2] = d;
        }
    m->normals_from_file = 1;
    m->uv_from_file = 1;
    return 0;
}

int mesh_builtin_quad(mesh *m, uint32_t n, char *err, size_t cap)
{
    uint32_t i, j;
    if (n < 1 || n > 4096) {
        msg(err, cap, "quad: bad subdivision");
        return -1;
    }
    if (mesh_alloc(m, (n + 1) * (n + 1), 2 * n * n, 1, 1) != 0) {
        msg(err, cap, "out of memory");
        return -1;
    }
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) {
            uint32_t v = j * (n + 1) + i;
            m->pos[v][0] = (float)(2.0 * i / n - 1);
            m->pos[v][1] = (float)(2.0 * j / n - 1);
            m->pos[v][2] = 0;
            m->nrm[v][2] = 1;
            m->uv[v][0] = (float)((double)i / n);
            m->uv[v][1] = (float)((double)j / n);
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            uint32_t a = j * (n + 1) + i, t = 2 * (j * n + i);
            m->tri[t][0] = a;
            m->tri[t][1] = a + 1;
            m->tri[t][2] = a + n + 2;
            m->tri[t + 1][0] = a;
            m->tri[t + 1][1] = a + n + 2;
            m->tri[t + 1][2] = a + n + 1;
        }
    m->normals_from_file = 1;
    m->uv_from_file = 1;
    return 0;
}

int mesh_builtin_scene(mesh *m, char *err, size_t cap)
{
    const double a = 30 * PI / 180, c = cos(a), s = sin(a);
    uint32_t i;
    if (mesh_builtin_torus(m, 128, 64, 0.45, 4, 2, err, cap) != 0)
        return -1;
    for (i = 0; i < m->vertex_count; i++) { /* rotate about x */
        float *p = m->pos[i], *n = m->nrm[i];
        double y = p[1], z = p[2];
        p[1] = (float)(c * y - s * z);
        p[2] = (float)(s * y + c * z);
        y = n[1];
        z = n[2];
        n[1] = (float)(c * y - s * z);
        n[2] = (float)(s * y + c * z);
    }
    if (mesh_prepare(m, NULL, err, cap) != 0) {
        mesh_free(m);
        return -1;
    }
    return 0;
}

int mesh_ray_hit(const mesh *m, const double o[3], const double d[3],
                 double *t_out)
{
    double best = INFINITY;
    uint32_t f;
    for (f = 0; f < m->triangle_count; f++) {
        double e1[3], e2[3], p[3], s[3], q[3], det, u, v, t;
        const float *a = m->pos[m->tri[f][0]];
        int k;
        sub3(m->pos[m->tri[f][1]], a, e1);
        sub3(m->pos[m->tri[f][2]], a, e2);
        cross3(d, e2, p);
        det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
        if (fabs(det) < 1e-18)
            continue;
        for (k = 0; k < 3; k++)
            s[k] = o[k] - a[k];
        u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
        if (u < 0 || u > 1)
            continue;
        cross3(s, e1, q);
        v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
        if (v < 0 || u + v > 1)
            continue;
        t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
        if (t > 1e-9 && t < best)
            best = t;
    }
    if (best == INFINITY)
        return 0;
    *t_out = best;
    return 1;
}
