/*
 * icosphere.c - see icosphere.h. Subdivision splits each triangle (a, b, c)
 * into (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca), which keeps the
 * orientation; midpoints are pushed out onto the sphere. An edge's
 * midpoint is created once, found again through a small hash table.
 */
#include "icosphere.h"
#include "vec3.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

uint32_t icosphere_vertex_count(int level)
{
    if (level < 0 || level > ICOSPHERE_MAX_LEVEL)
        return 0;
    return 10u * (1u << (2 * level)) + 2u;
}

int icosphere_level_for_count(uint32_t n)
{
    int k;
    for (k = 0; k <= ICOSPHERE_MAX_LEVEL; k++)
        if (icosphere_vertex_count(k) == n)
            return k;
    return -1;
}

/* Open-addressing table from an edge (lo, hi) to its midpoint vertex. */
typedef struct edge_map {
    uint32_t *key; /* lo << 16 | hi, plus 1 so 0 means empty */
    uint16_t *val;
    uint32_t mask;
} edge_map;

static uint16_t midpoint(edge_map *m, icosphere *s, uint16_t a, uint16_t b)
{
    uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
    uint32_t key = ((lo << 16) | hi) + 1u;
    uint32_t h = (key * 2654435761u) & m->mask;
    double *p;
    while (m->key[h]) {
        if (m->key[h] == key)
            return m->val[h];
        h = (h + 1) & m->mask;
    }
    m->key[h] = key;
    m->val[h] = (uint16_t)s->vertex_count;
    p = s->v[s->vertex_count];
    p[0] = s->v[a][0] + s->v[b][0];
    p[1] = s->v[a][1] + s->v[b][1];
    p[2] = s->v[a][2] + s->v[b][2];
    normalize3(p);
    return (uint16_t)s->vertex_count++;
}

int icosphere_build(int level, icosphere *s)
{
    /* (±1, ±phi, 0), (0, ±1, ±phi), (±phi, 0, ±1): P stands for phi. */
#define P 1.6180339887498948482
    static const double base[12][3] = {
        {-1, P, 0}, {1, P, 0}, {-1, -P, 0}, {1, -P, 0},
        {0, -1, P}, {0, 1, P}, {0, -1, -P}, {0, 1, -P},
        {P, 0, -1}, {P, 0, 1}, {-P, 0, -1}, {-P, 0, 1}};
#undef P
    static const uint16_t faces[20][3] = {
        {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
        {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
        {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
        {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    uint32_t nv, nt, i, t, l;
    edge_map m;
    memset(s, 0, sizeof *s);
    nv = icosphere_vertex_count(level);
    if (!nv)
        return -1;
    nt = 2 * nv - 4;
    s->v = malloc(nv * sizeof *s->v);
    s->tri = malloc(nt * sizeof *s->tri);
    m.mask = 1;
    while (m.mask < 4 * nv)
        m.mask <<= 1;
    m.key = calloc(m.mask, sizeof *m.key);
    m.val = malloc(m.mask * sizeof *m.val);
    m.mask -= 1;
    if (!s->v || !s->tri || !m.key || !m.val) {
        free(m.key);
        free(m.val);
        icosphere_free(s);
        return -1;
    }
    for (i = 0; i < 12; i++) {
        memcpy(s->v[i], base[i], sizeof base[i]);
        normalize3(s->v[i]);
    }
    memcpy(s->tri, faces, sizeof faces);
    s->vertex_count = 12;
    s->triangle_count = 20;
    for (l = 0; l < (uint32_t)level; l++) {
        uint32_t n = s->triangle_count;
        memset(m.key, 0, (m.mask + 1) * sizeof *m.key);
        {
            uint16_t (*next)[3] = malloc(4 * n * sizeof *next);
            if (!next) {
                free(m.key);
                free(m.val);
                icosphere_free(s);
                return -1;
            }
            for (t = 0; t < n; t++) {
                uint16_t a = s->tri[t][0], b = s->tri[t][1], c = s->tri[t][2];
                uint16_t ab = midpoint(&m, s, a, b);
                uint16_t bc = midpoint(&m, s, b, c);
                uint16_t ca = midpoint(&m, s, c, a);
                uint16_t (*q)[3] = next + 4 * t;
                q[0][0] = a;  q[0][1] = ab; q[0][2] = ca;
                q[1][0] = ab; q[1][1] = b;  q[1][2] = bc;
                q[2][0] = ca; q[2][1] = bc; q[2][2] = c;
                q[3][0] = ab; q[3][1] = bc; q[3][2] = ca;
            }
            memcpy(s->tri, next, 4 * n * sizeof *next);
            free(next);
        }
        s->triangle_count = 4 * n;
    }
    free(m.key);
    free(m.val);
    s->level = level;
    return 0;
}

void icosphere_free(icosphere *s)
{
    free(s->v);
    free(s->tri);
    memset(s, 0, sizeof *s);
}
