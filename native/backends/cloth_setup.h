// cloth_setup.h - what a cloth is made from, once, at creation: its state
// uploaded into the backend's memory (positions relative to an anchor, the
// topology, the pieces, the constraints) and the measures of the mesh it was
// made from, which later scale cracks, crumbs and long blades.
//
// In:  a HostMesh (#V positions and uvs, #F by 3 faces), validated.
#pragma once

#include <cmath>
#include <vector>

#include "core/cloth_state.h"
#include "core/host_mesh.h"
#include "core/math.h"
#include "core/params.h"
#include "solver/build_constraints.h"
#include "topology/build_topology.h"
#include "topology/connected_pieces.h"

namespace tc {

// Where the cloth's local frame sits in the world. Float positions far from
// the origin cannot hold a substep's motion (at 1000 m a float step is 6e-5 m,
// more than gravity moves a cloth in 1/600 s), so a cloth made far away is
// simulated relative to an anchor at its centre (per axis; 0 within 32 m of
// the origin, where floats are fine). Subtracting a float anchor from a
// coordinate within a factor of two of it is exact (Sterbenz), so positions
// near the cloth, pins and read-backs round-trip bit for bit.
inline vec3 choose_anchor(const std::vector<vec3>& p) {
    if (p.empty()) return vec3{0, 0, 0};
    vec3 lo = p[0], hi = p[0];
    for (const vec3& q : p) {
        lo = vec3{minf(lo.x, q.x), minf(lo.y, q.y), minf(lo.z, q.z)};
        hi = vec3{maxf(hi.x, q.x), maxf(hi.y, q.y), maxf(hi.z, q.z)};
    }
    auto axis = [](float a, float b) {
        const double c = 0.5 * (double(a) + double(b));
        return std::fabs(c) < 32.0 ? 0.0f : float(c);
    };
    return vec3{axis(lo.x, hi.x), axis(lo.y, hi.y), axis(lo.z, hi.z)};
}

template <class Ex>
ClothState upload_state(Ex& ex, const HostMesh& m, const SolverParams& sp, vec3 anchor) {
    Memory& mem = ex.memory();
    ClothState st;
    const uint32_t V = static_cast<uint32_t>(m.positions.size());
    st.vertex_count = V;
    st.face_count = static_cast<uint32_t>(m.faces.size() / 3);
    std::vector<vec3> local(m.positions);
    for (vec3& q : local) q = q - anchor;
    st.allocate(mem, V);
    st.x.upload(local);
    st.rest.upload(local);
    st.v.set_zero();
    if (m.uvs.size() == V)
        st.uv.upload(m.uvs);
    else
        st.uv.set_zero();
    st.pinned.set_zero();
    st.pin_target.set_zero();
    st.force.set_zero();
    st.temperature.upload(std::vector<float>(V, sp.ambient_temperature));
    st.shrink.upload(std::vector<float>(V, 1.0f));
    st.faces = make_array(mem, m.faces);
    st.topo = build_topology(ex, V, st.faces.data(), st.face_count, false);  // validated on the host
    connected_pieces(ex, st.topo, st.piece_tag.data());  // a mesh may come in several pieces: none is new
    st.con = build_constraints(ex, st, sp);
    return st;
}

// The mean rest length of the mesh's edges (each inner edge counted twice):
// the scale of a crack's step.
inline float mean_edge_length(const HostMesh& m) {
    double sum = 0;
    for (size_t f = 0; f + 2 < m.faces.size(); f += 3)
        for (int k = 0; k < 3; ++k)
            sum += length(m.positions[m.faces[f + (k + 1) % 3]] - m.positions[m.faces[f + k]]);
    return m.faces.empty() ? 0.0f : float(sum / double(m.faces.size()));
}

// The diagonal of the positions' bounding box: the cloth's size.
inline float bounds_diagonal(const std::vector<vec3>& p) {
    if (p.empty()) return 0.0f;
    vec3 lo = p[0], hi = p[0];
    for (const vec3& q : p) {
        lo = vec3{minf(lo.x, q.x), minf(lo.y, q.y), minf(lo.z, q.z)};
        hi = vec3{maxf(hi.x, q.x), maxf(hi.y, q.y), maxf(hi.z, q.z)};
    }
    return length(hi - lo);
}

// The mean rest area of the mesh's faces: a crumb's measure.
inline float mean_face_area(const HostMesh& m) {
    double sum = 0;
    for (size_t f = 0; f + 2 < m.faces.size(); f += 3) {
        const vec3 a = m.positions[m.faces[f]];
        sum += 0.5 * double(length(cross(m.positions[m.faces[f + 1]] - a, m.positions[m.faces[f + 2]] - a)));
    }
    return m.faces.empty() ? 0.0f : float(sum / double(m.faces.size() / 3));
}

}  // namespace tc
