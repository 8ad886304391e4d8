// host_mesh.h - a triangle mesh in host memory, as a host hands it over, and
// the checks that make it a valid cloth.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"
#include "tearcloth.h"

namespace tc {

struct HostMesh {
    std::vector<vec3> positions;  // #V rest positions
    std::vector<vec2> uvs;        // #V texture coordinates
    std::vector<uint32_t> faces;  // #F by 3 vertex indices
};

// Throws tc::Error naming the first problem: non-finite numbers, indices out
// of range, a triangle that repeats a vertex or has (near) zero area, an
// unused vertex, or an edge that is non-manifold or wound inconsistently.
void validate_mesh(const HostMesh& mesh);

// A res_u x res_v grid of quads split with alternating diagonals (see tc_grid_desc).
HostMesh make_grid(float width, float height, uint32_t res_u, uint32_t res_v, vec3 origin, vec3 axis_u,
                   vec3 axis_v);

}  // namespace tc
