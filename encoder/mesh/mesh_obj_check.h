/*
 * mesh_obj_check.h - reject Wavefront OBJ files whose faces refer to
 * vertices, texture coordinates or normals that do not exist, before they
 * reach draco: libdraco 1.5.5's OBJ decoder reads out of bounds on them
 * (found by fuzz/fuzz_mesh.c; regression file tests/crashers/mesh/).
 */
#ifndef PTLF_MESH_OBJ_CHECK_H
#define PTLF_MESH_OBJ_CHECK_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 0 when every face index of the OBJ text file is in range (or the file
 * is not named *.obj), else -1 with a message naming the line. */
int mesh_obj_check(const char *path, char *err, size_t cap);

#ifdef __cplusplus
}
#endif
#endif
