// validate_mesh.cpp - the checks that make a host's mesh a valid cloth; the
// manifold check needs the connectivity, which is why it sits above core.
#include "topology/validate_mesh.h"

#include <string>

#include "core/error.h"
#include "exec/cpu_exec.h"
#include "topology/build_topology.h"

namespace tc {

void validate_mesh(const HostMesh& m) {
    const size_t V = m.positions.size();
    if (V == 0 || m.faces.empty()) fail(Status::invalid_mesh, "the mesh has no vertices or no triangles");
    if (m.faces.size() % 3 != 0) fail(Status::invalid_mesh, "the index count is not a multiple of 3");
    if (V > 0x3fffffffu || m.faces.size() > 0xbffffffdu)
        fail(Status::invalid_argument, "the mesh is too large for 32-bit indices");
    for (size_t i = 0; i < V; ++i)
        if (!is_finite(m.positions[i]))
            fail(Status::non_finite, "position of vertex " + std::to_string(i) + " is not finite");
    for (size_t i = 0; i < m.uvs.size(); ++i)
        if (!is_finite(m.uvs[i].x) || !is_finite(m.uvs[i].y))
            fail(Status::non_finite, "uv of vertex " + std::to_string(i) + " is not finite");
    std::vector<uint8_t> used(V, 0);
    const size_t F = m.faces.size() / 3;
    for (size_t f = 0; f < F; ++f) {
        const uint32_t a = m.faces[3 * f], b = m.faces[3 * f + 1], c = m.faces[3 * f + 2];
        if (a >= V || b >= V || c >= V)
            fail(Status::out_of_range, "triangle " + std::to_string(f) + " has a vertex index past vertex count " +
                                            std::to_string(V));
        if (a == b || b == c || a == c)
            fail(Status::degenerate_triangle, "triangle " + std::to_string(f) + " repeats a vertex");
        const vec3 e1 = m.positions[b] - m.positions[a], e2 = m.positions[c] - m.positions[a];
        const float area2 = length(cross(e1, e2));
        const float scale = dot(e1, e1) + dot(e2, e2);
        if (!(area2 > 1e-7f * scale))
            fail(Status::degenerate_triangle, "triangle " + std::to_string(f) + " has (near) zero area");
        used[a] = used[b] = used[c] = 1;
    }
    for (size_t i = 0; i < V; ++i)
        if (!used[i]) fail(Status::invalid_mesh, "vertex " + std::to_string(i) + " is used by no triangle");
    CpuExec ex(1);
    const Topology t = build_topology(ex, static_cast<uint32_t>(V), m.faces.data(), static_cast<uint32_t>(F));
    if (t.bad_edges)
        fail(Status::non_manifold, std::to_string(t.bad_edges) +
                                        " edge(s) are shared by more than two triangles or wound the same way by both");
}

}  // namespace tc
