#define TINYOBJLOADER_IMPLEMENTATION
#include "tiny_obj_loader.h"

#include "obj_io.h"

#include <cmath>
#include <cstdio>
#include <limits>

bool load_obj(const std::string& path, TriMesh& mesh, std::string& error) {
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, config)) {
        error = reader.Error().empty() ? "cannot read " + path : reader.Error();
        return false;
    }
    if (!reader.Warning().empty()) std::fprintf(stderr, "warning: %s: %s", path.c_str(), reader.Warning().c_str());
    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const size_t file_vertices = attrib.vertices.size() / 3;
    const bool has_uv = !attrib.texcoords.empty();

    // Vertices keep the file's order; ones that no face uses are dropped.
    constexpr uint32_t unused = std::numeric_limits<uint32_t>::max();
    std::vector<uint32_t> remap(file_vertices, unused);
    for (const tinyobj::shape_t& shape : reader.GetShapes())
        for (const tinyobj::index_t& corner : shape.mesh.indices) {
            if (corner.vertex_index < 0 || size_t(corner.vertex_index) >= file_vertices) {
                error = path + ": face corner with a bad vertex index";
                return false;
            }
            remap[size_t(corner.vertex_index)] = 0;
        }
    mesh = TriMesh{};
    for (size_t i = 0; i < file_vertices; ++i) {
        if (remap[i] == unused) continue;
        remap[i] = mesh.vertex_count();
        mesh.positions.insert(mesh.positions.end(), &attrib.vertices[3 * i], &attrib.vertices[3 * i] + 3);
    }
    if (has_uv) mesh.uvs.assign(2 * size_t(mesh.vertex_count()), 0.0f);

    // One uv per vertex: the first corner naming the vertex sets it.
    std::vector<char> uv_set(mesh.vertex_count(), 0);
    size_t uv_conflicts = 0;
    for (const tinyobj::shape_t& shape : reader.GetShapes())
        for (const tinyobj::index_t& corner : shape.mesh.indices) {
            const uint32_t vi = remap[size_t(corner.vertex_index)];
            mesh.indices.push_back(vi);
            if (!has_uv || corner.texcoord_index < 0) continue;
            const float u = attrib.texcoords[2 * size_t(corner.texcoord_index)];
            const float v = attrib.texcoords[2 * size_t(corner.texcoord_index) + 1];
            if (!uv_set[vi]) {
                uv_set[vi] = 1;
                mesh.uvs[2 * size_t(vi)] = u;
                mesh.uvs[2 * size_t(vi) + 1] = v;
            } else if (mesh.uvs[2 * size_t(vi)] != u || mesh.uvs[2 * size_t(vi) + 1] != v) {
                ++uv_conflicts;  // a uv seam: one uv per vertex keeps the first
            }
        }
    const size_t dropped = file_vertices - mesh.vertex_count();
    if (dropped)
        std::fprintf(stderr, "warning: %s: dropped %zu vertices that no face uses\n", path.c_str(), dropped);
    if (uv_conflicts)
        std::fprintf(stderr, "warning: %s: %zu face corners name another uv than their vertex's first; "
                             "kept one uv per vertex\n", path.c_str(), uv_conflicts);
    if (mesh.indices.empty()) {
        error = path + ": no faces";
        return false;
    }
    return true;
}

bool write_obj(const std::string& path, const std::vector<float>& positions,
               const std::vector<float>& uvs, const std::vector<float>& normals,
               const std::vector<uint32_t>& indices, std::string& error) {
    FILE* f = std::fopen(path.c_str(), "w");
    if (!f) {
        error = "cannot open " + path + " for writing";
        return false;
    }
    const size_t n = positions.size() / 3;
    const bool vt = uvs.size() >= 2 * n, vn = normals.size() >= 3 * n;
    std::fprintf(f, "# tearcloth_sample: %zu vertices, %zu faces\n", n, indices.size() / 3);
    for (size_t i = 0; i < n; ++i)
        std::fprintf(f, "v %.7g %.7g %.7g\n", positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
    if (vt)
        for (size_t i = 0; i < n; ++i) std::fprintf(f, "vt %.7g %.7g\n", uvs[2 * i], uvs[2 * i + 1]);
    if (vn)
        for (size_t i = 0; i < n; ++i)
            std::fprintf(f, "vn %.6g %.6g %.6g\n", normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        std::fputc('f', f);
        for (int k = 0; k < 3; ++k) {
            const unsigned a = indices[t + k] + 1;
            if (vt && vn) std::fprintf(f, " %u/%u/%u", a, a, a);
            else if (vt) std::fprintf(f, " %u/%u", a, a);
            else if (vn) std::fprintf(f, " %u//%u", a, a);
            else std::fprintf(f, " %u", a);
        }
        std::fputc('\n', f);
    }
    const bool ok = std::ferror(f) == 0;
    if (std::fclose(f) != 0 || !ok) {
        error = "error writing " + path;
        return false;
    }
    return true;
}
