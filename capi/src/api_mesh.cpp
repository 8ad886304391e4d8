// api_mesh.cpp - what a host may do to a mesh before it becomes a cloth
// (native/topology/locality_order.h).
#include <algorithm>
#include <cmath>
#include <vector>

#include "api_guard.h"
#include "topology/locality_order.h"

using namespace tc::api;

extern "C" {

TC_API tc_status tc_mesh_reorder(float* positions_xyz, uint32_t vertex_count, uint32_t* indices,
                                 uint32_t index_count, float* uvs_or_null, uint32_t* out_new_index_or_null) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_PTR(positions_xyz);
        TC_REQUIRE_PTR(indices);
        if (index_count == 0 || index_count % 3 != 0)
            return error(TC_ERROR_INVALID_MESH, "tc_mesh_reorder: index_count is " + std::to_string(index_count) +
                                                    ", not a positive multiple of 3");
        for (uint32_t i = 0; i < index_count; ++i)
            if (indices[i] >= vertex_count)
                return error(TC_ERROR_OUT_OF_RANGE, "tc_mesh_reorder: indices[" + std::to_string(i) + "] is " +
                                                        std::to_string(indices[i]) + ", past vertex_count " +
                                                        std::to_string(vertex_count));
        for (size_t i = 0; i < 3 * size_t(vertex_count); ++i)
            if (!std::isfinite(positions_xyz[i]))
                return error(TC_ERROR_NON_FINITE, "tc_mesh_reorder: positions_xyz[" + std::to_string(i) +
                                                      "] is not finite");
        // everything is computed before anything is written
        tc::HostMesh m;
        m.positions.resize(vertex_count);
        for (uint32_t i = 0; i < vertex_count; ++i)
            m.positions[i] = tc::vec3{positions_xyz[3 * i], positions_xyz[3 * i + 1], positions_xyz[3 * i + 2]};
        if (uvs_or_null) {
            m.uvs.resize(vertex_count);
            for (uint32_t i = 0; i < vertex_count; ++i) m.uvs[i] = tc::vec2{uvs_or_null[2 * i], uvs_or_null[2 * i + 1]};
        }
        m.faces.assign(indices, indices + index_count);
        const std::vector<uint32_t> new_index = tc::reorder_for_locality(m);
        for (uint32_t i = 0; i < vertex_count; ++i) {
            positions_xyz[3 * i] = m.positions[i].x;
            positions_xyz[3 * i + 1] = m.positions[i].y;
            positions_xyz[3 * i + 2] = m.positions[i].z;
            if (uvs_or_null) {
                uvs_or_null[2 * i] = m.uvs[i].x;
                uvs_or_null[2 * i + 1] = m.uvs[i].y;
            }
        }
        std::copy(m.faces.begin(), m.faces.end(), indices);
        if (out_new_index_or_null) std::copy(new_index.begin(), new_index.end(), out_new_index_or_null);
        return TC_OK;
    });
}

}  // extern "C"
