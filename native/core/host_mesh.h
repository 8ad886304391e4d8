// host_mesh.h - a triangle mesh in host memory, as a host hands it over
// (topology/validate_mesh.h says whether it can be a cloth).
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"

namespace tc {

struct HostMesh {
    std::vector<vec3> positions;  // #V rest positions
    std::vector<vec2> uvs;        // #V texture coordinates
    std::vector<uint32_t> faces;  // #F by 3 vertex indices
};

// A res_u x res_v grid of quads split with alternating diagonals (see tc_grid_desc).
HostMesh make_grid(float width, float height, uint32_t res_u, uint32_t res_v, vec3 origin, vec3 axis_u,
                   vec3 axis_v);

}  // namespace tc
