// mesh_draco.cc - the thin C++ shim between libdraco and the C encoder:
// mesh_read_draco() of mesh.h. Nothing else in the encoder is C++.
//
// Draco traps handled here (see the osmesa-draco notes): iterate points,
// not attribute values (att->size() counts unique values); a face corner
// is a point id; GetNamedAttribute() is nullptr for a missing attribute.
#include "mesh.h"

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#include <draco/io/mesh_io.h>
#include <draco/mesh/mesh.h>

static void msg(char *err, size_t cap, const char *fmt, ...)
{
    va_list ap;
    if (!err || !cap)
        return;
    va_start(ap, fmt);
    vsnprintf(err, cap, fmt, ap);
    va_end(ap);
}

static int read_attribute(const draco::Mesh &dm, const draco::PointAttribute *att,
                          int ncomp, float *out)
{
    float v[4];
    if (att->num_components() < ncomp)
        return -1;
    for (draco::PointIndex p(0); p < dm.num_points(); ++p) {
        if (!att->ConvertValue<float>(att->mapped_index(p), (int8_t)ncomp, v))
            return -1;
        std::memcpy(out + (size_t)p.value() * ncomp, v, sizeof(float) * ncomp);
    }
    return 0;
}

static int convert(const draco::Mesh &dm, mesh *m, const char *path, char *err,
                   size_t cap)
{
    const draco::PointAttribute *pos =
        dm.GetNamedAttribute(draco::GeometryAttribute::POSITION);
    const draco::PointAttribute *nrm =
        dm.GetNamedAttribute(draco::GeometryAttribute::NORMAL);
    const draco::PointAttribute *uv =
        dm.GetNamedAttribute(draco::GeometryAttribute::TEX_COORD);
    uint32_t np = dm.num_points(), nf = dm.num_faces(), f;
    if (!pos || pos->num_components() < 3) {
        msg(err, cap, "%s: the mesh has no 3D positions", path);
        return -1;
    }
    if (nf == 0 || np < 3) {
        msg(err, cap, "%s: no triangles in the file (a point cloud, or not a "
                      "mesh)", path);
        return -1;
    }
    if (nrm && nrm->num_components() < 3)
        nrm = nullptr;
    if (uv && uv->num_components() < 2)
        uv = nullptr;
    if (mesh_alloc(m, np, nf, nrm != nullptr, uv != nullptr) != 0) {
        msg(err, cap, "%s: out of memory (%u points, %u triangles)", path, np,
            nf);
        return -1;
    }
    if (read_attribute(dm, pos, 3, &m->pos[0][0]) != 0 ||
        (nrm && read_attribute(dm, nrm, 3, &m->nrm[0][0]) != 0) ||
        (uv && read_attribute(dm, uv, 2, &m->uv[0][0]) != 0)) {
        msg(err, cap, "%s: an attribute could not be converted to float",
            path);
        mesh_free(m);
        return -1;
    }
    for (f = 0; f < nf; f++) {
        const draco::Mesh::Face &face = dm.face(draco::FaceIndex(f));
        for (int c = 0; c < 3; c++) {
            uint32_t p = face[c].value();
            if (p >= np) {
                msg(err, cap, "%s: triangle %u refers to point %u of %u", path,
                    f, p, np);
                mesh_free(m);
                return -1;
            }
            m->tri[f][c] = p;
        }
    }
    m->normals_from_file = nrm != nullptr;
    m->uv_from_file = uv != nullptr;
    std::snprintf(m->uv_mode, sizeof m->uv_mode, "%s", uv ? "file" : "none");
    return 0;
}

extern "C" int mesh_read_draco_direct(const char *path, mesh *m, char *err,
                               size_t cap)
{
    std::memset(m, 0, sizeof *m);
    FILE *probe = std::fopen(path, "rb");
    if (!probe) {
        msg(err, cap, "%s: cannot open: %s", path, std::strerror(errno));
        return -1;
    }
    std::fclose(probe);
    try {
        auto res = draco::ReadMeshFromFile(std::string(path));
        if (!res.ok()) {
            msg(err, cap, "%s: not a readable mesh (draco: %s)", path,
                res.status().error_msg());
            return -1;
        }
        std::unique_ptr<draco::Mesh> dm = std::move(res).value();
        if (!dm) {
            msg(err, cap, "%s: not a readable mesh", path);
            return -1;
        }
        return convert(*dm, m, path, err, cap);
    } catch (const std::bad_alloc &) {
        mesh_free(m);
        msg(err, cap, "%s: out of memory while reading the mesh", path);
        return -1;
    } catch (...) {
        mesh_free(m);
        msg(err, cap, "%s: the mesh reader failed", path);
        return -1;
    }
}
