// cloth_state.h - everything one cloth owns, in the backend's memory: the
// vertex attributes, the faces, their topology and the solver's constraint
// data derived from them. A topology change builds a whole new ClothState
// and swaps it in, so a failure midway leaves the old one untouched.
#pragma once

#include <cstdint>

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
};

// The per-vertex arrays, shared by the cloth's state and a cut's refined mesh.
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

    void allocate(Memory& m, uint32_t n) {
        x = Array<vec3>(m, n);
        v = Array<vec3>(m, n);
        rest = Array<vec3>(m, n);
        uv = Array<vec2>(m, n);
        pinned = Array<uint32_t>(m, n);
        pin_target = Array<vec3>(m, n);
        force = Array<vec3>(m, n);
        temperature = Array<float>(m, n);
        shrink = Array<float>(m, n);
    }
    // The first n vertices of o (same memory space).
    void copy_prefix_from(const VertexAttributes& o, uint32_t n) {
        x.copy_from(o.x, n);
        v.copy_from(o.v, n);
        rest.copy_from(o.rest, n);
        uv.copy_from(o.uv, n);
        pinned.copy_from(o.pinned, n);
        pin_target.copy_from(o.pin_target, n);
        force.copy_from(o.force, n);
        temperature.copy_from(o.temperature, n);
        shrink.copy_from(o.shrink, n);
    }
};

struct ClothState : VertexAttributes {
    uint32_t vertex_count = 0;
    uint32_t face_count = 0;
    Array<uint32_t> faces;  // #F by 3

    Topology topo;
    Constraints con;
};

}  // namespace tc
