/*
 * icosphere.h - vertices and triangles of a subdivided icosahedron on the
 * unit sphere: the camera and light arrangements of the paper (§5.1, §6.1:
 * 12, 42, 162, 642 positions).
 *
 * Level k has 10*4^k + 2 vertices and 20*4^k triangles. The order is
 * deterministic: the 12 icosahedron vertices first, then at each level the
 * edge midpoints in the order the edges are met walking the triangles of
 * the previous level. Every triangle is counter-clockwise seen from outside
 * the sphere (normal . centroid > 0). Level k's vertices are the first
 * vertices of level k+1.
 */
#ifndef PTLF_ICOSPHERE_H
#define PTLF_ICOSPHERE_H

#include <stdint.h>

#define ICOSPHERE_MAX_LEVEL 5 /* 10242 vertices: still fits u16 indices */

typedef struct icosphere {
    int level;
    uint32_t vertex_count;   /* 10*4^level + 2 */
    uint32_t triangle_count; /* 20*4^level = 2*vertex_count - 4 */
    double (*v)[3];          /* unit vectors */
    uint16_t (*tri)[3];      /* vertex numbers, counter-clockwise from outside */
} icosphere;

/* Build level 0..ICOSPHERE_MAX_LEVEL. Returns 0, or -1 (bad level, out of
 * memory; s is then zeroed). */
int icosphere_build(int level, icosphere *s);
void icosphere_free(icosphere *s);

/* Vertex count of a level (0 for a bad level). */
uint32_t icosphere_vertex_count(int level);
/* Level whose vertex count is n, or -1 when n is not 10*4^k + 2. */
int icosphere_level_for_count(uint32_t n);

#endif
