// host_mesh.cpp - mesh validation and the grid generator.
#include "core/host_mesh.h"

#include <string>

#include "core/error.h"
#include "exec/cpu_exec.h"
#include "topology/build_topology.h"

namespace tc {

void validate_mesh(const HostMesh& m) {
    const size_t V = m.positions.size();
    if (V == 0 || m.faces.empty()) fail(TC_ERROR_INVALID_MESH, "the mesh has no vertices or no triangles");
    if (m.faces.size() % 3 != 0) fail(TC_ERROR_INVALID_MESH, "the index count is not a multiple of 3");
    if (V > 0x3fffffffu || m.faces.size() > 0xbffffffdu)
        fail(TC_ERROR_INVALID_ARGUMENT, "the mesh is too large for 32-bit indices");
    for (size_t i = 0; i < V; ++i)
        if (!is_finite(m.positions[i]))
            fail(TC_ERROR_NON_FINITE, "position of vertex " + std::to_string(i) + " is not finite");
    for (size_t i = 0; i < m.uvs.size(); ++i)
        if (!is_finite(m.uvs[i].x) || !is_finite(m.uvs[i].y))
            fail(TC_ERROR_NON_FINITE, "uv of vertex " + std::to_string(i) + " is not finite");
    std::vector<uint8_t> used(V, 0);
    const size_t F = m.faces.size() / 3;
    for (size_t f = 0; f < F; ++f) {
        const uint32_t a = m.faces[3 * f], b = m.faces[3 * f + 1], c = m.faces[3 * f + 2];
        if (a >= V || b >= V || c >= V)
            fail(TC_ERROR_OUT_OF_RANGE, "triangle " + std::to_string(f) + " has a vertex index past vertex count " +
                                            std::to_string(V));
        if (a == b || b == c || a == c)
            fail(TC_ERROR_DEGENERATE_TRIANGLE, "triangle " + std::to_string(f) + " repeats a vertex");
        const vec3 e1 = m.positions[b] - m.positions[a], e2 = m.positions[c] - m.positions[a];
        const float area2 = length(cross(e1, e2));
        const float scale = dot(e1, e1) + dot(e2, e2);
        if (!(area2 > 1e-7f * scale))
            fail(TC_ERROR_DEGENERATE_TRIANGLE, "triangle " + std::to_string(f) + " has (near) zero area");
        used[a] = used[b] = used[c] = 1;
    }
    for (size_t i = 0; i < V; ++i)
        if (!used[i]) fail(TC_ERROR_INVALID_MESH, "vertex " + std::to_string(i) + " is used by no triangle");
    CpuExec ex(1);
    const Topology t = build_topology(ex, static_cast<uint32_t>(V), m.faces.data(), static_cast<uint32_t>(F));
    if (t.bad_edges)
        fail(TC_ERROR_NON_MANIFOLD, std::to_string(t.bad_edges) +
                                        " edge(s) are shared by more than two triangles or wound the same way by both");
}

HostMesh make_grid(float width, float height, uint32_t res_u, uint32_t res_v, vec3 origin, vec3 axis_u,
                   vec3 axis_v) {
    HostMesh m;
    const uint32_t nu = res_u + 1, nv = res_v + 1;
    m.positions.reserve(size_t(nu) * nv);
    m.uvs.reserve(size_t(nu) * nv);
    for (uint32_t j = 0; j < nv; ++j)
        for (uint32_t i = 0; i < nu; ++i) {
            const float u = float(i) / float(res_u), v = float(j) / float(res_v);
            m.positions.push_back(origin + axis_u * (u * width) + axis_v * (v * height));
            m.uvs.push_back(vec2{u, v});
        }
    m.faces.reserve(size_t(res_u) * res_v * 6);
    for (uint32_t j = 0; j < res_v; ++j)
        for (uint32_t i = 0; i < res_u; ++i) {
            const uint32_t a = j * nu + i, b = a + 1, c = a + nu, d = c + 1;
            if ((i + j) % 2 == 0) {
                m.faces.insert(m.faces.end(), {a, b, d, a, d, c});
            } else {
                m.faces.insert(m.faces.end(), {a, b, c, b, d, c});
            }
        }
    return m;
}

}  // namespace tc
