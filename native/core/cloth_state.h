// cloth_state.h - everything one cloth owns, in the backend's memory: the
// vertex attributes, the faces, their topology and the solver's constraint
// data derived from them. A topology change builds a whole new ClothState
// and swaps it in, so a failure midway leaves the old one untouched.
#pragma once

#include <cstdint>
#include <type_traits>

#include "core/hd.h"
#include "core/math.h"
#include "core/memory.h"
#include "core/params.h"
#include "core/topology.h"

namespace tc {

// Projective-dynamics constraint data, derived from the rest shape and the
// topology (see solver/build_constraints.h).
struct Constraints {
    // #F: inverse of the rest-shape edge matrix in the face's own 2-D frame
    // (row-major 2x2), and the stretch weight (stiffness * rest area).
    Array<float> face_dinv;  // #F by 4
    Array<float> face_weight;
    Array<float> face_area;  // #F rest areas (before any shrink: they carry the mass)
    Array<float> face_scale; // #F heat shrink factor the frames were built with
    // #E: hinge weights of the bending constraint over the edge's endpoints
    // and its two opposite vertices, the rest curvature vector's length and
    // the weight; boundary edges have weight 0.
    Array<float> hinge_k;  // #E by 4
    Array<uint32_t> hinge_opposite;  // #E by 2 (kNone on a boundary edge)
    Array<float> hinge_rest;
    Array<float> hinge_weight;
    // #V: lumped mass and the constraint part of the (l1) Jacobi diagonal.
    Array<float> mass;
    Array<float> diag;
    // Where each element writes its force terms so that every vertex finds
    // its own in one contiguous run (a gather with no index chains):
    // #F by 3: corner c's place in the vertex-ordered corner list;
    // #V + 1 offsets into the vertex-ordered list of hinge terms, and #E by 4:
    // each hinge vertex slot's place in it (kNone where the hinge has no weight).
    Array<uint32_t> corner_slot;
    Array<uint32_t> hinge_offsets;
    Array<uint32_t> hinge_slot;
    uint32_t hinge_terms = 0;
    // The flat hinges (rest curvature zero: hinge_rest is 0) have no terms
    // there: their projection is zero, so their terms -w K_v K_j x_j are
    // linear in the positions, and each vertex sums them as one stencil over
    // itself, its ring and the far vertices across its opposite edges
    // (solver/bend_stencil.h). Vertex v's entries start at 3 coff[v] + v
    // (room for 1 + 3 corners), bend_count[v] of them are used.
    Array<uint32_t> bend_count;   // #V
    Array<uint32_t> bend_vertex;  // 9 #F + #V
    Array<float> bend_weight;     // 9 #F + #V
};

// What a vertex made on the old surface (a cut's CutPoint, a node slid or
// moved along it) takes of an attribute: interpolated there (it is a point of
// the old surface), cleared (pins and pulls stay on the old vertices), or
// inherited from the first vertex it is made from (a label, such as the
// piece a vertex belongs to: every vertex of an edge or face has the same).
// Tags, so that a visitor's branches are chosen at compile time.
struct Interpolated {};
struct Cleared {};
struct Inherited {};
template <class Rule>
constexpr bool is_inherited = std::is_same_v<Rule, Inherited>;
template <class Rule>
constexpr bool is_interpolated = std::is_same_v<Rule, Interpolated>;

// The per-vertex arrays, shared by the cloth's state and a cut's refined mesh.
// The list of them is written twice, side by side: as Arrays here (visited by
// for_each_array) and as raw pointers for kernels (VertexPointers, visited by
// visit_vertex_attributes); a new attribute is one line in each, and nothing
// else in the code names them all.
struct VertexPointers {
    vec3* x;
    vec3* v;
    vec3* rest;
    vec2* uv;
    uint32_t* pinned;
    vec3* pin_target;
    vec3* force;
    float* temperature;
    float* shrink;
    uint32_t* piece_tag;
};

// f(out's array, in's array, rule) for every attribute of two pointer sets.
template <class F>
TC_HD TC_INLINE void visit_vertex_attributes(const VertexPointers& out, const VertexPointers& in, F&& f) {
    f(out.x, in.x, Interpolated{});
    f(out.v, in.v, Interpolated{});
    f(out.rest, in.rest, Interpolated{});
    f(out.uv, in.uv, Interpolated{});
    f(out.pinned, in.pinned, Cleared{});
    f(out.pin_target, in.pin_target, Cleared{});
    f(out.force, in.force, Cleared{});
    f(out.temperature, in.temperature, Interpolated{});
    f(out.shrink, in.shrink, Interpolated{});
    f(out.piece_tag, in.piece_tag, Inherited{});
}

struct VertexAttributes {
    Array<vec3> x;     // positions
    Array<vec3> v;     // velocities
    Array<vec3> rest;  // rest (material) positions
    Array<vec2> uv;
    Array<uint32_t> pinned;  // 1 if held at pin_target
    Array<vec3> pin_target;
    Array<vec3> force;  // external force held on each vertex
    Array<float> temperature;  // degrees (the unit of the desc's temperatures)
    Array<float> shrink;       // rest-size factor left by heat, (0, 1]; 1 = unshrunk
    // the piece the vertex belonged to when the host last asked for new pieces
    // (topology/new_pieces.h): a piece split off since holds a tag another holds too
    Array<uint32_t> piece_tag;

    // f(this's array, o's array) for every attribute, in VertexPointers' order.
    template <class F>
    void for_each_array(VertexAttributes& o, F&& f) {
        f(x, o.x);
        f(v, o.v);
        f(rest, o.rest);
        f(uv, o.uv);
        f(pinned, o.pinned);
        f(pin_target, o.pin_target);
        f(force, o.force);
        f(temperature, o.temperature);
        f(shrink, o.shrink);
        f(piece_tag, o.piece_tag);
    }
    VertexPointers pointers() const {
        // (the arrays own device or host memory that kernels write: the
        // pointers are not const even from a const state)
        auto p = [](const auto& a) { return const_cast<std::remove_const_t<std::remove_pointer_t<decltype(a.data())>>*>(a.data()); };
        return VertexPointers{p(x), p(v), p(rest), p(uv), p(pinned), p(pin_target), p(force), p(temperature), p(shrink),
                              p(piece_tag)};
    }
    void allocate(Memory& m, uint32_t n) {
        for_each_array(*this, [&](auto& a, auto&) { a = std::remove_reference_t<decltype(a)>(m, n); });
    }
    // The first n vertices of o (same memory space).
    void copy_prefix_from(const VertexAttributes& o, uint32_t n) {
        for_each_array(const_cast<VertexAttributes&>(o), [&](auto& a, auto& b) { a.copy_from(b, n); });
    }
};

// A new vertex i of out at the point t of the way from a to b in in.
TC_HD TC_INLINE void lerp_vertex(const VertexPointers& out, uint32_t i, const VertexPointers& in, uint32_t a, uint32_t b,
                                 float t) {
    visit_vertex_attributes(out, in, [&](auto* o, const auto* s, auto rule) {
        if constexpr (is_interpolated<decltype(rule)>)
            o[i] = s[a] + (s[b] - s[a]) * t;
        else if constexpr (is_inherited<decltype(rule)>)
            o[i] = s[a];
        else
            o[i] = {};
    });
}
// A new vertex i of out at barycentric weights (w0, w1, w2) of a, b, c in in.
TC_HD TC_INLINE void bary_vertex(const VertexPointers& out, uint32_t i, const VertexPointers& in, uint32_t a, uint32_t b,
                                 uint32_t c, float w0, float w1, float w2) {
    visit_vertex_attributes(out, in, [&](auto* o, const auto* s, auto rule) {
        if constexpr (is_interpolated<decltype(rule)>)
            o[i] = s[a] * w0 + s[b] * w1 + s[c] * w2;
        else if constexpr (is_inherited<decltype(rule)>)
            o[i] = s[a];
        else
            o[i] = {};
    });
}
// Vertex v of p moved within the surface to the point t of the way to o (in
// place: pins and pulls untouched).
TC_HD TC_INLINE void slide_vertex(const VertexPointers& p, uint32_t v, uint32_t o, float t) {
    visit_vertex_attributes(p, p, [&](auto* a, const auto*, auto rule) {
        if constexpr (is_interpolated<decltype(rule)>) a[v] = a[v] + (a[o] - a[v]) * t;
    });
}
// Vertex v of p moved within the surface to barycentric weights of a, b, c
// (in place: pins and pulls untouched).
TC_HD TC_INLINE void move_vertex(const VertexPointers& p, uint32_t v, uint32_t a, uint32_t b, uint32_t c, float w0,
                                 float w1, float w2) {
    visit_vertex_attributes(p, p, [&](auto* q, const auto*, auto rule) {
        if constexpr (is_interpolated<decltype(rule)>) q[v] = q[a] * w0 + q[b] * w1 + q[c] * w2;
    });
}

struct ClothState : VertexAttributes {
    uint32_t vertex_count = 0;
    uint32_t face_count = 0;
    Array<uint32_t> faces;  // #F by 3

    Topology topo;
    Constraints con;
};

}  // namespace tc
