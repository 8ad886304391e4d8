// find_tear.h - where the cloth tears under load: the face stretched most
// past the threshold, and the line through it perpendicular to its principal
// stretch (in the rest shape), so that the tear goes through faces along the
// direction the stress dictates rather than along existing edges. The tear
// itself is a cut (remesh/cut_mesh.h) along that line.
//
// In:  a ClothState, the threshold on the largest principal stretch.
// Out: the rest-space knife of the tear, or false if no face passes it.
#pragma once

#include "core/cloth_state.h"
#include "exec/atomics.h"
#include "remesh/knife.h"
#include "solver/element_math.h"

namespace tc {

template <class Ex>
bool find_tear(Ex& ex, const ClothState& st, float threshold, Knife& out) {
    Memory& mem = ex.memory();
    const uint32_t V = st.vertex_count, F = st.face_count, E = st.topo.edge_count;
    Array<uint32_t> key(mem, F), best(mem, 1), boundary(mem, V);
    uint32_t* k = key.data();
    const vec3* x = st.x.data();
    const uint32_t* faces = st.faces.data();
    const float* dinv = st.con.face_dinv.data();
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        vec2 G[3];
        triangle_gradients(dinv + 4 * f, G);
        const vec3 xs[3] = {x[faces[3 * f]], x[faces[3 * f + 1]], x[faces[3 * f + 2]]};
        vec3 c0, c1;
        deformation(xs, G, c0, c1);
        float vx, vy;
        const float s1 = principal_stretch(c0, c1, vx, vy);
        // a stretch >= 0 orders like its float bits
        uint32_t bits;
        memcpy(&bits, &s1, sizeof bits);
        k[f] = (s1 > threshold && is_finite(s1)) ? bits : 0u;
    });
    const uint32_t top = ex.reduce_max(k, F);
    if (top == 0) return false;
    // the lowest-numbered face of the largest stretch: deterministic
    uint32_t* b = best.data();
    ex.for_each(1, [=] TC_HD(uint32_t) { *b = 0xffffffffu; });
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        if (k[f] == top) atomic_min(b, f);
    });
    const uint32_t f = ex.read(b);

    // vertices on the boundary (a border or an earlier tear) start the tear
    // there, so that it goes on from a crack tip instead of beside it
    uint32_t* bd = boundary.data();
    const uint32_t* edges = st.topo.edges.data();
    const uint32_t* ef = st.topo.edge_faces.data();
    boundary.set_zero();
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        if (ef[2 * e + 1] != 0xffffffffu) return;
        bd[edges[2 * e]] = 1u;
        bd[edges[2 * e + 1]] = 1u;
    });

    uint32_t tri[3], on_boundary[3];
    float di[4];
    vec3 X[3], xc[3];
    st.faces.memory()->to_host(tri, faces + 3 * f, sizeof tri);
    st.faces.memory()->to_host(di, dinv + 4 * f, sizeof di);
    for (int i = 0; i < 3; ++i) {
        st.rest.memory()->to_host(&X[i], st.rest.data() + tri[i], sizeof(vec3));
        st.x.memory()->to_host(&xc[i], x + tri[i], sizeof(vec3));
        st.faces.memory()->to_host(&on_boundary[i], bd + tri[i], sizeof(uint32_t));
    }
    // principal direction in the rest frame (u along the first edge, w in
    // the plane), and the tear line perpendicular to it
    vec2 G[3];
    triangle_gradients(di, G);
    vec3 c0, c1;
    deformation(xc, G, c0, c1);
    float vx, vy;
    principal_stretch(c0, c1, vx, vy);
    const vec3 e1 = X[1] - X[0], e2 = X[2] - X[0];
    const vec3 n = cross(e1, e2);
    const float nl = length(n), l1 = length(e1);
    if (!(nl > 0.0f) || !(l1 > 0.0f)) return false;
    const vec3 nn = n * (1.0f / nl), u = e1 * (1.0f / l1), w = cross(nn, u);
    const vec3 d = u * vx + w * vy;
    const vec3 t = cross(nn, d);
    const float h = fmaxf(fmaxf(l1, length(e2)), length(X[2] - X[1]));
    const vec3 centre = (X[0] + X[1] + X[2]) * (1.0f / 3.0f);

    // from a boundary vertex of the face (the one nearest the line through the
    // centre) across the face; else through the centre, ending in the faces beside
    vec3 p0 = centre - t * h, p1 = centre + t * h;
    float nearest = 1e30f;
    for (int i = 0; i < 3; ++i) {
        if (!on_boundary[i]) continue;
        const vec3 r = X[i] - centre;
        const float off = length(r - t * dot(r, t));
        if (off < nearest) {
            nearest = off;
            const float side = dot(r, t) > 0.0f ? -1.0f : 1.0f;  // go from the vertex through the face
            p0 = X[i] - t * (side * 0.05f * h);
            p1 = X[i] + t * (side * 1.5f * h);
        }
    }
    const vec3 pts[2] = {p0, p1};
    out = knife_from_blade(pts, 2, nn * h);
    return true;
}

}  // namespace tc
