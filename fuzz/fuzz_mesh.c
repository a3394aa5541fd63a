/*
 * fuzz_mesh.c - libFuzzer target for the mesh shim (encoder/mesh/mesh.h): the
 * bytes go to a temporary file whose extension comes from the first byte
 * (.drc, .obj, .ply, .gltf, .glb; draco reads by path), then
 * mesh_read_draco (or, for .obj, .gltf and .glb, the material path:
 * gltf_check, mesh_read_asset and material_convert of whatever materials
 * come back, at most 8x8 texels) and mesh_prepare with UV generation
 * modes from the second byte. Whatever draco returns, the shim's results
 * must be consistent: indices in range, material indices in range, finite
 * normalised positions, unit normals, finite converted coefficients.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <pthread.h>
#include <signal.h>
#include <sanitizer/common_interface_defs.h>

#include "fuzz_common.h"
#include "material.h"
#include "mesh.h"

/* mesh_read_draco runs draco in a child process and turns a crash there
 * into an error message. The child inherits libFuzzer's and the
 * sanitizers' crash handlers, which would record the child's death as a
 * finding of this process: in the child, a crash just ends it. */
static void child_dies_quietly(void) { _exit(111); }
static void at_fork_child(void)
{
    static const int sigs[] = {SIGSEGV, SIGBUS, SIGABRT, SIGILL, SIGFPE};
    size_t i;
    __sanitizer_set_death_callback(child_dies_quietly);
    for (i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
        signal(sigs[i], SIG_DFL);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *ext[5] = {".drc", ".obj", ".ply", ".gltf", ".glb"};
    char path[64], err[512];
    mesh m;
    mesh_prepare_options o;
    int fd;
    FILE *f;
    uint32_t i, k;
    static int once;
    if (!once) {
        pthread_atfork(NULL, NULL, at_fork_child);
        once = 1;
    }
    if (size < 2)
        return 0;
    snprintf(path, sizeof path, "/tmp/ptlf-fuzz-mesh-%d-XXXXXX%s", (int)getpid(),
             ext[data[0] % 5]);
    fd = mkstemps(path, (int)strlen(ext[data[0] % 5]));
    if (fd < 0)
        return 0;
    f = fdopen(fd, "wb");
    fwrite(data + 2, 1, size - 2, f);
    fclose(f);
    memset(&m, 0, sizeof m);
    if (data[0] % 5 != 0 && data[0] % 5 != 2) {
        material_set_src mats;
        int r = data[0] % 5 == 1 ? 0 : gltf_check(path, err, sizeof err);
        FZ_ASSERT(r == 0 || err[0], "gltf_check refused without a message");
        if (r == 0 && mesh_read_asset(path, &m, &mats, err, sizeof err) == 0) {
            if (m.tri_mat)
                for (i = 0; i < m.triangle_count; i++)
                    FZ_ASSERT(m.tri_mat[i] < m.material_count &&
                                  m.material_count <= mats.count,
                              "triangle %u: material %u of %u", i, m.tri_mat[i],
                              m.material_count);
            if (mats.count && strcmp(mats.origin, "MTL")) {
                material mat;
                if (material_convert(&mats, 8, &mat, NULL, err, sizeof err) == 0) {
                    size_t px = (size_t)mat.width * mat.height * mat.layers, q;
                    for (q = 0; q < 6 * px; q++)
                        FZ_ASSERT(isfinite(mat.coef[q]), "coefficient not finite");
                    free(mat.coef);
                    free(mat.chroma);
                    free(mat.spec);
                    free(mat.exp_map);
                } else {
                    FZ_ASSERT(err[0], "material_convert refused without a message");
                }
            }
            material_set_src_free(&mats);
            mesh_free(&m);
        } else {
            FZ_ASSERT(err[0], "mesh_read_asset refused without a message");
        }
        memset(&m, 0, sizeof m);
    }
    if (mesh_read_draco(path, &m, err, sizeof err) == 0) {
        mesh_prepare_defaults(&o);
        o.uv = (mesh_uv_mode)(data[1] % 4);
        o.force_uv = (data[1] >> 2) & 1;
        o.flip_v = (data[1] >> 3) & 1;
        if (mesh_prepare(&m, &o, err, sizeof err) == 0) {
            FZ_ASSERT(m.vertex_count > 0 && m.triangle_count > 0 && m.nrm,
                      "prepared mesh without vertices, triangles or normals");
            for (i = 0; i < m.triangle_count; i++)
                for (k = 0; k < 3; k++)
                    FZ_ASSERT(m.tri[i][k] < m.vertex_count,
                              "triangle %u index %u out of range", i, k);
            /* Vertices that triangles use are normalised into the unit
             * sphere with unit normals (unused ones are left alone). */
            for (i = 0; i < m.triangle_count; i++)
                for (k = 0; k < 3; k++) {
                    uint32_t v = m.tri[i][k], c;
                    float n2 = m.nrm[v][0] * m.nrm[v][0] +
                               m.nrm[v][1] * m.nrm[v][1] +
                               m.nrm[v][2] * m.nrm[v][2];
                    for (c = 0; c < 3; c++)
                        FZ_ASSERT(isfinite(m.pos[v][c]) &&
                                      fabsf(m.pos[v][c]) <= 1.01f,
                                  "vertex %u not normalised", v);
                    FZ_ASSERT(n2 > 0.98f && n2 < 1.02f, "normal %u not unit", v);
                }
        } else {
            FZ_ASSERT(err[0], "mesh_prepare refused without a message");
        }
    } else {
        FZ_ASSERT(err[0], "mesh_read_draco refused without a message");
    }
    mesh_free(&m);
    unlink(path);
    return 0;
}
