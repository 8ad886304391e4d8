// Loading a triangle mesh from OBJ and writing the cloth back as OBJ.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

struct TriMesh {
    std::vector<float> positions;   // xyz per vertex
    std::vector<float> uvs;         // uv per vertex; empty if the file has none
    std::vector<uint32_t> indices;  // three per triangle
    uint32_t vertex_count() const { return uint32_t(positions.size() / 3); }
};

// Reads every shape of the file as one triangle mesh (polygons are
// triangulated). One uv per vertex: a vertex's uv is the vt that its first
// corner names (the scenes use shared v/vt indices). Vertices keep the file's
// order, except that vertices no face uses are dropped. Returns false and
// fills error on failure.
bool load_obj(const std::string& path, TriMesh& mesh, std::string& error);

// Writes v, vt, vn and "f a/a/a" lines (uvs and normals per vertex, may be
// empty: then the vt/vn parts are left out).
bool write_obj(const std::string& path, const std::vector<float>& positions,
               const std::vector<float>& uvs, const std::vector<float>& normals,
               const std::vector<uint32_t>& indices, std::string& error);
