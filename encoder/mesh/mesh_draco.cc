// mesh_draco.cc - the thin C++ shim between libdraco and the C encoder:
// mesh_read_draco() of mesh.h. Nothing else in the encoder is C++.
// glTF 2.0 (.gltf, .glb) is read as a scene: every mesh instance of the
// node tree is flattened into one mesh in the asset's own units (metres)
// with its node transform applied, one material index per triangle, and
// the materials' factors and images handed over as material_src
// (material_src.h); their conversion to 3D PTMs is C (material_convert.c).
//
// Draco traps handled here (see the osmesa-draco notes): iterate points,
// not attribute values (att->size() counts unique values); a face corner
// is a point id; GetNamedAttribute() is nullptr for a missing attribute.
#include "mesh.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include <draco/io/mesh_io.h>
#include <draco/io/scene_io.h>
#include <draco/material/material.h>
#include <draco/mesh/mesh.h>
#include <draco/metadata/geometry_metadata.h>
#include <draco/scene/scene_utils.h>
#include <draco/texture/texture.h>

#include "material_src.h"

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

// ---- glTF scenes ----

static bool has_suffix(const char *path, const char *suf)
{
    size_t n = std::strlen(path), k = std::strlen(suf);
    if (n < k)
        return false;
    for (size_t i = 0; i < k; i++)
        if (std::tolower((unsigned char)path[n - k + i]) != suf[i])
            return false;
    return true;
}

static const char *base_name(const std::string &p)
{
    size_t s = p.find_last_of('/');
    return p.c_str() + (s == std::string::npos ? 0 : s + 1);
}

// One texture map as a material_image; the image bytes stay in the scene
// when the file is external (the parent reads it), else they are copied.
static int take_image(const draco::TextureMap *tm, const char *asset, int index,
                      material_image *img, char *err, size_t cap)
{
    const draco::Texture *t = tm->texture();
    std::memset(img, 0, sizeof *img);
    if (!t) {
        msg(err, cap, "a texture without an image");
        return -1;
    }
    const draco::SourceImage &si = t->source_image();
    if (!si.encoded_data().empty()) {
        img->size = si.encoded_data().size();
        img->data = (uint8_t *)std::malloc(img->size);
        if (!img->data) {
            msg(err, cap, "out of memory (image)");
            return -1;
        }
        std::memcpy(img->data, si.encoded_data().data(), img->size);
        if (!si.filename().empty())
            std::snprintf(img->name, sizeof img->name, "%s", base_name(si.filename()));
        else
            std::snprintf(img->name, sizeof img->name, "%s#image %d", asset, index);
    } else if (!si.filename().empty()) {
        std::snprintf(img->path, sizeof img->path, "%s", si.filename().c_str());
        std::snprintf(img->name, sizeof img->name, "%s", base_name(si.filename()));
    } else {
        msg(err, cap, "an image without data or file (images embedded as data: URIs are not supported: use an image file or a .glb)");
        return -1;
    }
    return 0;
}

// UV set and KHR_texture_transform of a map (glTF: scale, then rotation,
// then offset, in glTF's UV space where v runs down).
struct uv_rule {
    int set;
    double off[2], rot, scale[2];
    bool operator==(const uv_rule &o) const
    {
        return set == o.set && off[0] == o.off[0] && off[1] == o.off[1] &&
               rot == o.rot && scale[0] == o.scale[0] && scale[1] == o.scale[1];
    }
};

static uv_rule rule_of(const draco::TextureMap *tm)
{
    uv_rule r = {tm->tex_coord_index(), {0, 0}, 0, {1, 1}};
    const draco::TextureTransform &tt = tm->texture_transform();
    if (tt.IsOffsetSet()) {
        r.off[0] = tt.offset()[0];
        r.off[1] = tt.offset()[1];
    }
    if (tt.IsRotationSet())
        r.rot = tt.rotation();
    if (tt.IsScaleSet()) {
        r.scale[0] = tt.scale()[0];
        r.scale[1] = tt.scale()[1];
    }
    if (tt.IsTexCoordSet())
        r.set = tt.tex_coord();
    if (r.set < 0)
        r.set = 0;
    return r;
}

// Draco stores glTF UVs as (u, 1 - v), mesh.h's convention; the transform
// is defined on glTF's (u, v).
static void apply_rule(const uv_rule &r, float uv[2])
{
    double u = uv[0], v = 1.0 - uv[1];
    double su = u * r.scale[0], sv = v * r.scale[1];
    double c = std::cos(r.rot), s = std::sin(r.rot);
    double ru = c * su + s * sv, rv = -s * su + c * sv;
    uv[0] = (float)(ru + r.off[0]);
    uv[1] = (float)(1.0 - (rv + r.off[1]));
}

static int convert_material(const draco::Material *dm, const char *asset,
                            material_src *out, uv_rule *rule, bool *textured,
                            char *err, size_t cap)
{
    static const draco::TextureMap::Type used[3] = {
        draco::TextureMap::COLOR, draco::TextureMap::NORMAL_TANGENT_SPACE,
        draco::TextureMap::METALLIC_ROUGHNESS};
    material_image *img[3] = {&out->base, &out->normal, &out->mr};
    int *has[3] = {&out->has_base, &out->has_normal, &out->has_mr};
    const char *what[3] = {"baseColorTexture", "normalTexture",
                           "metallicRoughnessTexture"};
    bool first = true;
    material_src_default(out);
    *textured = false;
    if (!dm)
        return 0; // glTF's default material
    std::snprintf(out->name, sizeof out->name, "%s", dm->GetName().c_str());
    if (!out->name[0])
        std::snprintf(out->name, sizeof out->name, "(unnamed)");
    draco::Vector4f c = dm->GetColorFactor();
    for (int k = 0; k < 3; k++)
        out->base_factor[k] = c[k];
    out->metallic = dm->GetMetallicFactor();
    out->roughness = dm->GetRoughnessFactor();
    out->normal_scale = dm->GetNormalTextureScale();
    for (int k = 0; k < 3; k++) {
        const draco::TextureMap *tm = dm->GetTextureMapByType(used[k]);
        if (!tm)
            continue;
        uv_rule r = rule_of(tm);
        if (first) {
            *rule = r;
            first = false;
        } else if (!(r == *rule)) {
            msg(err, cap, "material '%s': its %s uses another UV set or "
                          "texture transform than its other textures "
                          "(unsupported)", out->name, what[k]);
            return -1;
        }
        char sub[256];
        if (take_image(tm, asset, (int)(k), img[k], sub, sizeof sub) != 0) {
            msg(err, cap, "material '%s', %s: %s", out->name, what[k], sub);
            return -1;
        }
        *has[k] = 1;
        *textured = true;
    }
    if (dm->GetTextureMapByType(draco::TextureMap::NORMAL_OBJECT_SPACE)) {
        msg(err, cap, "material '%s': object-space normal maps are not "
                      "supported", out->name);
        return -1;
    }
    return 0;
}

static int read_scene(const char *path, mesh *m, material_set_src *mats,
                      char *err, size_t cap)
{
    auto res = draco::ReadSceneFromFile(std::string(path));
    if (!res.ok()) {
        msg(err, cap, "%s: not a readable glTF asset (draco: %s)", path,
            res.status().error_msg());
        return -1;
    }
    std::unique_ptr<draco::Scene> sc = std::move(res).value();
    const char *asset = base_name(path);
    const draco::MaterialLibrary &lib = sc->GetMaterialLibrary();
    uint32_t nm = (uint32_t)lib.NumMaterials();
    // materials: the library's, then glTF's default material last
    std::vector<uv_rule> rules(nm + 1);
    std::vector<char> textured(nm + 1, 0);
    std::memset(mats, 0, sizeof *mats);
    mats->items = (material_src *)std::calloc(nm + 1, sizeof *mats->items);
    if (!mats->items) {
        msg(err, cap, "%s: out of memory", path);
        return -1;
    }
    mats->count = nm; // + 1 below when a primitive has no material
    std::snprintf(mats->origin, sizeof mats->origin, "glTF");
    std::snprintf(mats->asset, sizeof mats->asset, "%s", asset);
    for (uint32_t i = 0; i <= nm; i++) {
        bool t = false;
        char sub[512];
        if (convert_material(i < nm ? lib.GetMaterial((int)i) : nullptr, asset,
                             &mats->items[i], &rules[i], &t, sub,
                             sizeof sub) != 0) {
            msg(err, cap, "%s: %s", path, sub);
            return -1;
        }
        textured[i] = t;
    }
    auto inst = draco::SceneUtils::ComputeAllInstances(*sc);
    uint64_t np = 0, nf = 0;
    bool all_nrm = true;
    for (draco::MeshInstanceIndex i(0); i < inst.size(); ++i) {
        const draco::Mesh &dm = sc->GetMesh(inst[i].mesh_index);
        int mi = draco::SceneUtils::GetMeshInstanceMaterialIndex(*sc, inst[i]);
        if (mi < 0 || (uint32_t)mi >= nm)
            mats->count = nm + 1; // glTF's default material is used
        np += dm.num_points();
        nf += dm.num_faces();
        if (!dm.GetNamedAttribute(draco::GeometryAttribute::NORMAL))
            all_nrm = false;
    }
    if (nf == 0 || np < 3) {
        msg(err, cap, "%s: no triangles in the asset's scene", path);
        return -1;
    }
    if (np > 0x7FFFFFFF || nf > 0x7FFFFFFF ||
        mesh_alloc(m, (uint32_t)np, (uint32_t)nf, all_nrm, 1) != 0 ||
        !(m->tri_mat = (uint32_t *)std::calloc(nf, sizeof *m->tri_mat))) {
        mesh_free(m);
        msg(err, cap, "%s: out of memory (%llu points, %llu triangles)", path,
            (unsigned long long)np, (unsigned long long)nf);
        return -1;
    }
    uint32_t p0 = 0, f0 = 0;
    for (draco::MeshInstanceIndex i(0); i < inst.size(); ++i) {
        const draco::Mesh &dm = sc->GetMesh(inst[i].mesh_index);
        int mi = draco::SceneUtils::GetMeshInstanceMaterialIndex(*sc, inst[i]);
        uint32_t mat = mi >= 0 && (uint32_t)mi < nm ? (uint32_t)mi : nm;
        const Eigen::Matrix4d &T = inst[i].transform;
        Eigen::Matrix3d N = T.block<3, 3>(0, 0).inverse().transpose();
        const draco::PointAttribute *pos =
            dm.GetNamedAttribute(draco::GeometryAttribute::POSITION);
        const draco::PointAttribute *nrm =
            dm.GetNamedAttribute(draco::GeometryAttribute::NORMAL);
        const draco::PointAttribute *uv = nullptr;
        const char *mname = mats->items[mat].name;
        if (!pos || pos->num_components() < 3) {
            msg(err, cap, "%s: a primitive without 3D positions", path);
            mesh_free(m);
            return -1;
        }
        if (dm.NumNamedAttributes(draco::GeometryAttribute::TEX_COORD) >
            rules[mat].set)
            uv = dm.GetNamedAttribute(draco::GeometryAttribute::TEX_COORD,
                                      rules[mat].set);
        if (textured[mat] && (!uv || uv->num_components() < 2)) {
            msg(err, cap, "%s: material '%s': its textures use TEXCOORD_%d, "
                          "which a primitive using it does not have",
                path, mname, rules[mat].set);
            mesh_free(m);
            return -1;
        }
        for (draco::PointIndex p(0); p < dm.num_points(); ++p) {
            float v[4] = {0, 0, 0, 0};
            uint32_t o = p0 + p.value();
            if (!pos->ConvertValue<float>(pos->mapped_index(p), 3, v)) {
                msg(err, cap, "%s: a position could not be converted", path);
                mesh_free(m);
                return -1;
            }
            Eigen::Vector4d q = T * Eigen::Vector4d(v[0], v[1], v[2], 1.0);
            for (int k = 0; k < 3; k++)
                m->pos[o][k] = (float)q[k];
            if (all_nrm) {
                v[0] = v[1] = v[2] = 0;
                if (nrm->ConvertValue<float>(nrm->mapped_index(p), 3, v)) {
                    Eigen::Vector3d n = N * Eigen::Vector3d(v[0], v[1], v[2]);
                    for (int k = 0; k < 3; k++)
                        m->nrm[o][k] = (float)n[k];
                }
            }
            if (uv && textured[mat]) {
                float t[2] = {0, 0};
                if (!uv->ConvertValue<float>(uv->mapped_index(p), 2, t)) {
                    msg(err, cap, "%s: a texture coordinate could not be "
                                  "converted", path);
                    mesh_free(m);
                    return -1;
                }
                apply_rule(rules[mat], t);
                m->uv[o][0] = t[0];
                m->uv[o][1] = t[1];
            }
        }
        bool flip = T.block<3, 3>(0, 0).determinant() < 0;
        for (uint32_t f = 0; f < dm.num_faces(); f++) {
            const draco::Mesh::Face &face = dm.face(draco::FaceIndex(f));
            for (int c = 0; c < 3; c++) {
                uint32_t p = face[flip ? 2 - c : c].value();
                if (p >= dm.num_points()) {
                    msg(err, cap, "%s: a triangle refers to point %u of %u",
                        path, p, dm.num_points());
                    mesh_free(m);
                    return -1;
                }
                m->tri[f0 + f][c] = p0 + p;
            }
            m->tri_mat[f0 + f] = mat;
        }
        p0 += dm.num_points();
        f0 += dm.num_faces();
    }
    if (mats->count == 0) { // no materials at all: the default one
        mats->count = 1;
        for (uint32_t f = 0; f < m->triangle_count; f++)
            m->tri_mat[f] = 0;
        material_src_default(&mats->items[0]);
    }
    m->material_count = mats->count;
    m->normals_from_file = all_nrm;
    m->uv_from_file = 1;
    std::snprintf(m->uv_mode, sizeof m->uv_mode, "file");
    std::snprintf(m->units, sizeof m->units, "m");
    return 0;
}

// An OBJ's material of each triangle: draco's material attribute (values
// in the order of the MTL file's newmtl lines) and its names.
static int obj_materials(const draco::Mesh &dm, mesh *m, material_set_src *mats,
                         const char *path, char *err, size_t cap)
{
    const draco::PointAttribute *a = nullptr;
    for (int i = 0; i < dm.num_attributes(); i++) {
        const draco::PointAttribute *t = dm.attribute(i);
        const draco::AttributeMetadata *md =
            dm.GetAttributeMetadataByAttributeId(i);
        std::string nm;
        if (t->attribute_type() == draco::GeometryAttribute::GENERIC && md &&
            md->GetEntryString("name", &nm) && nm == "material")
            a = t;
    }
    std::memset(mats, 0, sizeof *mats);
    if (!a)
        return 0; // no usemtl: no materials
    const draco::AttributeMetadata *md =
        dm.GetAttributeMetadataByAttributeId(a->unique_id());
    std::string file;
    md->GetEntryString("file_name", &file);
    int count = 0;
    for (auto &e : md->entries()) {
        int32_t id;
        if (e.first != "name" && e.first != "file_name" &&
            md->GetEntryInt(e.first, &id) && id >= 0 && id < 4096)
            count = std::max(count, id + 1);
    }
    if (count == 0)
        return 0;
    mats->items = (material_src *)std::calloc((size_t)count, sizeof *mats->items);
    m->tri_mat = (uint32_t *)std::calloc(m->triangle_count, sizeof *m->tri_mat);
    if (!mats->items || !m->tri_mat) {
        msg(err, cap, "%s: out of memory", path);
        return -1;
    }
    mats->count = (uint32_t)count;
    std::snprintf(mats->origin, sizeof mats->origin, "MTL");
    std::snprintf(mats->asset, sizeof mats->asset, "%s", file.c_str());
    for (int i = 0; i < count; i++)
        material_src_default(&mats->items[i]);
    for (auto &e : md->entries()) {
        int32_t id;
        if (e.first != "name" && e.first != "file_name" &&
            md->GetEntryInt(e.first, &id) && id >= 0 && id < count)
            std::snprintf(mats->items[id].name, sizeof mats->items[id].name,
                          "%s", e.first.c_str());
    }
    for (uint32_t f = 0; f < m->triangle_count; f++) {
        int32_t v = 0;
        a->ConvertValue<int32_t>(a->mapped_index(draco::PointIndex(m->tri[f][0])),
                                 1, &v);
        m->tri_mat[f] = v >= 0 && v < count ? (uint32_t)v : 0;
    }
    m->material_count = (uint32_t)count;
    return 0;
}

extern "C" int mesh_read_draco_direct(const char *path, mesh *m,
                                      material_set_src *mats, char *err,
                                      size_t cap)
{
    std::memset(m, 0, sizeof *m);
    if (mats)
        std::memset(mats, 0, sizeof *mats);
    FILE *probe = std::fopen(path, "rb");
    if (!probe) {
        msg(err, cap, "%s: cannot open: %s", path, std::strerror(errno));
        return -1;
    }
    std::fclose(probe);
    try {
        if (mats && (has_suffix(path, ".gltf") || has_suffix(path, ".glb"))) {
            int rc = read_scene(path, m, mats, err, cap);
            if (rc != 0)
                material_set_src_free(mats);
            return rc;
        }
        draco::Options opt;
        bool obj = mats && has_suffix(path, ".obj");
        if (obj)
            opt.SetBool("use_metadata", true);
        auto res = obj ? draco::ReadMeshFromFile(std::string(path), opt, nullptr)
                       : draco::ReadMeshFromFile(std::string(path));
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
        if (convert(*dm, m, path, err, cap) != 0)
            return -1;
        if (obj && obj_materials(*dm, m, mats, path, err, cap) != 0) {
            material_set_src_free(mats);
            mesh_free(m);
            return -1;
        }
        return 0;
    } catch (const std::bad_alloc &) {
        mesh_free(m);
        if (mats)
            material_set_src_free(mats);
        msg(err, cap, "%s: out of memory while reading the mesh", path);
        return -1;
    } catch (...) {
        mesh_free(m);
        if (mats)
            material_set_src_free(mats);
        msg(err, cap, "%s: the mesh reader failed", path);
        return -1;
    }
}
