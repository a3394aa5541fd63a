/*
 * mesh_uv.c - generated texture coordinates and tangent frames (mesh.h).
 *
 * Generated UVs keep the convention of mesh.h (v up) and give every face a
 * right-handed frame (dP/du, dP/dv, outward normal), so a PTM is lit the
 * right way round. Texels stay roughly square: spherical and cylindrical u
 * runs 0..2 around the y axis (seam at -z), spherical v 0..1 pole to pole;
 * the texture repeats once per unit of u or v (GL_REPEAT), and
 * `--ptm-scale` multiplies both.
 */
#include "mesh.h"
#include "diag.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

int mesh_uv_mode_parse(const char *name)
{
    if (!strcmp(name, "spherical"))
        return MESH_UV_SPHERICAL;
    if (!strcmp(name, "cylindrical"))
        return MESH_UV_CYLINDRICAL;
    if (!strcmp(name, "box"))
        return MESH_UV_BOX;
    if (!strcmp(name, "file"))
        return MESH_UV_FILE;
    return -1;
}

/* Longitude coordinate: 0 at -z going through +x (so that u grows along
 * the right-handed tangent), 1 at +z, 2 back at -z. */
static double lon_u(const float p[3]) { return atan2(p[0], p[2]) / PI + 1; }

/* The UVs of one triangle's corners. */
static void corner_uvs(const mesh *m, uint32_t f, mesh_uv_mode mode,
                       double ymin, double uv[3][2])
{
    const float *p[3];
    int k, pole[3], npole = 0;
    for (k = 0; k < 3; k++)
        p[k] = m->pos[m->tri[f][k]];
    if (mode == MESH_UV_BOX) {
        double e1[3], e2[3], n[3], a[3];
        int ax = 0;
        for (k = 0; k < 3; k++) {
            e1[k] = (double)p[1][k] - p[0][k];
            e2[k] = (double)p[2][k] - p[0][k];
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        for (k = 0; k < 3; k++)
            a[k] = fabs(n[k]);
        if (a[1] > a[ax])
            ax = 1;
        if (a[2] > a[ax])
            ax = 2;
        for (k = 0; k < 3; k++) {
            double x = p[k][0], y = p[k][1], z = p[k][2], u, v;
            int pos = n[ax] >= 0;
            if (ax == 2) {
                u = pos ? x : -x;
                v = y;
            } else if (ax == 0) {
                u = pos ? -z : z;
                v = y;
            } else {
                u = x;
                v = pos ? -z : z;
            }
            uv[k][0] = (u + 1) / 2;
            uv[k][1] = (v + 1) / 2;
        }
        return;
    }
    for (k = 0; k < 3; k++) {
        double r = sqrt((double)p[k][0] * p[k][0] + (double)p[k][1] * p[k][1] +
                        (double)p[k][2] * p[k][2]);
        double rho = sqrt((double)p[k][0] * p[k][0] + (double)p[k][2] * p[k][2]);
        pole[k] = rho < 1e-6 * (r > 0 ? r : 1);
        npole += pole[k];
        uv[k][0] = pole[k] ? 0 : lon_u(p[k]);
        if (mode == MESH_UV_SPHERICAL)
            uv[k][1] = r > 0 ? asin(fmax(-1, fmin(1, p[k][1] / r))) / PI + 0.5
                             : 0.5;
        else
            uv[k][1] = (p[k][1] - ymin) / PI;
    }
    /* The seam: bring corners across to the side of the others. */
    {
        double lo = 3, hi = -1;
        for (k = 0; k < 3; k++)
            if (!pole[k]) {
                lo = fmin(lo, uv[k][0]);
                hi = fmax(hi, uv[k][0]);
            }
        if (hi - lo > 1)
            for (k = 0; k < 3; k++)
                if (!pole[k] && uv[k][0] < 1)
                    uv[k][0] += 2;
    }
    /* A corner on the axis has no longitude: take the others' mean. */
    if (npole > 0 && npole < 3) {
        double s = 0;
        for (k = 0; k < 3; k++)
            if (!pole[k])
                s += uv[k][0];
        s /= 3 - npole;
        for (k = 0; k < 3; k++)
            if (pole[k])
                uv[k][0] = s;
    }
}

int mesh_generate_uv(mesh *m, mesh_uv_mode mode, char *err, size_t cap)
{
    uint32_t nt = m->triangle_count, nv = m->vertex_count, cap_v, f, i;
    uint32_t *next = NULL; /* chain of copies of an original vertex */
    float (*pos)[3] = NULL, (*nrm)[3] = NULL, (*uv)[2] = NULL;
    uint32_t *orig = NULL;
    double ymin = INFINITY;
    int k;
    if (mode == MESH_UV_FILE) {
        msg(err, cap, "internal: no UV mode");
        return -1;
    }
    if (!m->nrm) {
        msg(err, cap, "internal: UVs need normals first");
        return -1;
    }
    if ((uint64_t)nt * 3 > 0xFFFFFFF0u) {
        msg(err, cap, "mesh too large");
        return -1;
    }
    for (i = 0; i < nv; i++)
        ymin = fmin(ymin, m->pos[i][1]);
    cap_v = nv + nt * 3; /* worst case: every corner its own vertex */
    pos = malloc((size_t)cap_v * sizeof *pos);
    nrm = malloc((size_t)cap_v * sizeof *nrm);
    uv = malloc((size_t)cap_v * sizeof *uv);
    next = malloc((size_t)cap_v * sizeof *next);
    orig = malloc((size_t)cap_v * sizeof *orig);
    if (!pos || !nrm || !uv || !next || !orig) {
        free(pos);
        free(nrm);
        free(uv);
        free(next);
        free(orig);
        msg(err, cap, "out of memory (UVs)");
        return -1;
    }
    /* Vertex i < nv starts unassigned (uv NaN); copies are appended. */
    memcpy(pos, m->pos, (size_t)nv * sizeof *pos);
    memcpy(nrm, m->nrm, (size_t)nv * sizeof *nrm);
    for (i = 0; i < nv; i++) {
        uv[i][0] = uv[i][1] = NAN;
        next[i] = UINT32_MAX;
        orig[i] = i;
    }
    {
        uint32_t count = nv;
        for (f = 0; f < nt; f++) {
            double cuv[3][2];
            corner_uvs(m, f, mode, ymin, cuv);
            for (k = 0; k < 3; k++) {
                uint32_t v = m->tri[f][k], w = v, last = v;
                float fu = (float)cuv[k][0], fv = (float)cuv[k][1];
                if (isnan(uv[v][0])) {
                    uv[v][0] = fu;
                    uv[v][1] = fv;
                    continue;
                }
                for (; w != UINT32_MAX; last = w, w = next[w])
                    if (uv[w][0] == fu && uv[w][1] == fv)
                        break;
                if (w == UINT32_MAX) {
                    w = count++;
                    memcpy(pos[w], pos[v], sizeof pos[w]);
                    memcpy(nrm[w], nrm[v], sizeof nrm[w]);
                    uv[w][0] = fu;
                    uv[w][1] = fv;
                    next[w] = UINT32_MAX;
                    next[last] = w;
                    orig[w] = v;
                }
                m->tri[f][k] = w;
            }
        }
        for (i = 0; i < nv; i++)
            if (isnan(uv[i][0]))
                uv[i][0] = uv[i][1] = 0; /* unused vertex */
        free(m->pos);
        free(m->nrm);
        free(m->uv);
        free(m->tan);
        m->tan = NULL;
        m->pos = realloc(pos, (size_t)count * sizeof *pos);
        m->nrm = realloc(nrm, (size_t)count * sizeof *nrm);
        m->uv = realloc(uv, (size_t)count * sizeof *uv);
        if (!m->pos)
            m->pos = pos;
        if (!m->nrm)
            m->nrm = nrm;
        if (!m->uv)
            m->uv = uv;
        m->vertex_count = count;
    }
    free(next);
    free(orig);
    snprintf(m->uv_mode, sizeof m->uv_mode, "%s",
             mode == MESH_UV_SPHERICAL ? "spherical"
             : mode == MESH_UV_CYLINDRICAL ? "cylindrical" : "box");
    return 0;
}

int mesh_compute_tangents(mesh *m, char *err, size_t cap)
{
    double (*T)[3], (*B)[3];
    uint32_t f, i;
    int k;
    if (!m->uv || !m->nrm) {
        msg(err, cap, "internal: tangents need normals and UVs");
        return -1;
    }
    T = calloc(m->vertex_count, sizeof *T);
    B = calloc(m->vertex_count, sizeof *B);
    free(m->tan);
    m->tan = malloc(m->vertex_count * sizeof *m->tan);
    if (!T || !B || !m->tan) {
        free(T);
        free(B);
        msg(err, cap, "out of memory (tangents)");
        return -1;
    }
    for (f = 0; f < m->triangle_count; f++) {
        const uint32_t *t = m->tri[f];
        double e1[3], e2[3], du1, dv1, du2, dv2, r, tt[3], bb[3], n[3], area,
            lt, lb;
        for (k = 0; k < 3; k++) {
            e1[k] = (double)m->pos[t[1]][k] - m->pos[t[0]][k];
            e2[k] = (double)m->pos[t[2]][k] - m->pos[t[0]][k];
        }
        du1 = (double)m->uv[t[1]][0] - m->uv[t[0]][0];
        dv1 = (double)m->uv[t[1]][1] - m->uv[t[0]][1];
        du2 = (double)m->uv[t[2]][0] - m->uv[t[0]][0];
        dv2 = (double)m->uv[t[2]][1] - m->uv[t[0]][1];
        r = du1 * dv2 - du2 * dv1;
        if (!(fabs(r) > 1e-20))
            continue; /* no UV area: no orientation to take */
        for (k = 0; k < 3; k++) {
            tt[k] = (e1[k] * dv2 - e2[k] * dv1) / r;
            bb[k] = (e2[k] * du1 - e1[k] * du2) / r;
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        area = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        lt = sqrt(tt[0] * tt[0] + tt[1] * tt[1] + tt[2] * tt[2]);
        lb = sqrt(bb[0] * bb[0] + bb[1] * bb[1] + bb[2] * bb[2]);
        if (!(lt > 0) || !(lb > 0))
            continue;
        for (i = 0; i < 3; i++)
            for (k = 0; k < 3; k++) {
                T[t[i]][k] += area * tt[k] / lt;
                B[t[i]][k] += area * bb[k] / lb;
            }
    }
    for (i = 0; i < m->vertex_count; i++) {
        const float *nf = m->nrm[i];
        double n[3] = {nf[0], nf[1], nf[2]}, d, t[3], l, c[3], w;
        d = n[0] * T[i][0] + n[1] * T[i][1] + n[2] * T[i][2];
        for (k = 0; k < 3; k++)
            t[k] = T[i][k] - d * n[k];
        l = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
        if (!(l > 1e-12)) { /* no UV gradient here: any perpendicular */
            double a[3] = {1, 0, 0};
            if (fabs(n[0]) > 0.9) {
                a[0] = 0;
                a[1] = 1;
            }
            d = n[0] * a[0] + n[1] * a[1] + n[2] * a[2];
            for (k = 0; k < 3; k++)
                t[k] = a[k] - d * n[k];
            l = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
        }
        for (k = 0; k < 3; k++)
            t[k] /= l;
        c[0] = n[1] * t[2] - n[2] * t[1];
        c[1] = n[2] * t[0] - n[0] * t[2];
        c[2] = n[0] * t[1] - n[1] * t[0];
        w = c[0] * B[i][0] + c[1] * B[i][1] + c[2] * B[i][2] < 0 ? -1 : 1;
        for (k = 0; k < 3; k++)
            m->tan[i][k] = (float)t[k];
        m->tan[i][3] = (float)w;
    }
    free(T);
    free(B);
    return 0;
}
