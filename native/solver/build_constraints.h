// build_constraints.h - projective-dynamics constraint data of a ClothState
// from its rest shape and topology: per-face stretch frames, per-edge bending
// hinges, per-vertex lumped masses and the Jacobi diagonal, and where the
// step's element kernels leave their force terms for the vertices to gather.
// Cheap (a few passes over faces, edges and vertices), so it is simply redone
// after every cut.
#pragma once

#include "core/cloth_state.h"
#include "core/params.h"
#include "solver/bend_stencil.h"
#include "solver/element_math.h"
#include "solver/hinge_incidence.h"

namespace tc {

// Per face: the rest frame (#F by 4 inverse edge matrices), rest area, the
// heat's shrink factor and the stretch weight. A face shrunk by heat to sc of
// its size (the mean of its vertices' factors) has its rest frame scaled by
// sc; its mass stays.
template <class Ex>
void build_stretch_frames(Ex& ex, const ClothState& s, const SolverParams& p, Constraints& c) {
    const vec3* X = s.rest.data();
    const uint32_t* faces = s.faces.data();
    const float* shrink = s.shrink.data();
    float* dinv = c.face_dinv.data();
    float* weight = c.face_weight.data();
    float* area_out = c.face_area.data();
    float* scale = c.face_scale.data();
    const float kstretch = p.stretch_stiffness;
    ex.for_each(s.face_count, [=] TC_HD(uint32_t f) {
        const uint32_t a = faces[3 * f], b = faces[3 * f + 1], cc = faces[3 * f + 2];
        const float area = triangle_rest_frame(X[a], X[b], X[cc], dinv + 4 * f);
        const float sc = (shrink[a] + shrink[b] + shrink[cc]) * (1.0f / 3.0f);
        if (sc != 1.0f)
            for (int i = 0; i < 4; ++i) dinv[4 * f + i] /= sc;
        area_out[f] = area;
        scale[f] = sc;
        weight[f] = kstretch * area * sc * sc;
    });
}

// A hinge's rest curvature below this many of its edge's length counts as
// none (a flat cloth's is rounding noise, about 1e-7 of it).
constexpr float kFlatHinge = 1e-4f;

// Per edge: the bending hinge over its two faces (#E by 4 weights, #E by 2
// opposite vertices, rest curvature length, weight); zero on a boundary edge.
template <class Ex>
void build_bending_hinges(Ex& ex, const ClothState& s, const SolverParams& p, Constraints& c) {
    const vec3* X = s.rest.data();
    const uint32_t* faces = s.faces.data();
    const uint32_t* edges = s.topo.edges.data();
    const uint32_t* edge_faces = s.topo.edge_faces.data();
    float* hk = c.hinge_k.data();
    uint32_t* opposite = c.hinge_opposite.data();
    float* rest = c.hinge_rest.data();
    float* weight = c.hinge_weight.data();
    const float kbend = p.bend_stiffness;
    ex.for_each(s.topo.edge_count, [=] TC_HD(uint32_t e) {
        const uint32_t a = edges[2 * e], b = edges[2 * e + 1];
        const uint32_t f0 = edge_faces[2 * e], f1 = edge_faces[2 * e + 1];
        if (f1 == kNone) {
            hk[4 * e] = hk[4 * e + 1] = hk[4 * e + 2] = hk[4 * e + 3] = 0.0f;
            opposite[2 * e] = opposite[2 * e + 1] = kNone;
            rest[e] = 0.0f;
            weight[e] = 0.0f;
            return;
        }
        uint32_t o[2];
        const uint32_t fs[2] = {f0, f1};
        for (int i = 0; i < 2; ++i) {
            const uint32_t* t = faces + 3 * fs[i];
            o[i] = (t[0] != a && t[0] != b) ? t[0] : ((t[1] != a && t[1] != b) ? t[1] : t[2]);
        }
        float K[4];
        const float area_sum = hinge_weights(X[a], X[b], X[o[0]], X[o[1]], K);
        const vec3 q = X[a] * K[0] + X[b] * K[1] + X[o[0]] * K[2] + X[o[1]] * K[3];
        for (int i = 0; i < 4; ++i) hk[4 * e + i] = K[i];
        opposite[2 * e] = o[0];
        opposite[2 * e + 1] = o[1];
        // flat within a ten-thousandth of a radian or so: exactly flat, so that
        // the hinge folds into the vertices' stencil (bend_stencil.h)
        const float r = length(q);
        rest[e] = r > kFlatHinge * length(X[b] - X[a]) ? r : 0.0f;
        weight[e] = area_sum > 0.0f ? kbend * 3.0f / area_sum : 0.0f;
    });
}

// Per vertex: the lumped mass and the Jacobi diagonal, gathered over its
// corners (each hinge once: see hinge_incidence.h). Needs the stretch frames
// and the hinges.
template <class Ex>
void build_masses_and_diagonal(Ex& ex, const ClothState& s, const SolverParams& p, Constraints& c) {
    const uint32_t* edges = s.topo.edges.data();
    const uint32_t* edge_faces = s.topo.edge_faces.data();
    const uint32_t* face_edges = s.topo.face_edges.data();
    const uint32_t* coff = s.topo.corner_offsets.data();
    const uint32_t* corners = s.topo.corners.data();
    const float* dinv = c.face_dinv.data();
    const float* fw = c.face_weight.data();
    const float* farea = c.face_area.data();
    const float* hk = c.hinge_k.data();
    const float* hw = c.hinge_weight.data();
    float* mass = c.mass.data();
    float* diag = c.diag.data();
    const float density = p.density;
    ex.for_each(s.vertex_count, [=] TC_HD(uint32_t v) {
        float m = 0.0f, d = 0.0f;
        for (uint32_t i = coff[v]; i < coff[v + 1]; ++i) {
            const uint32_t cn = corners[i], f = cn / 3, k = cn % 3;
            vec2 G[3];
            triangle_gradients(dinv + 4 * f, G);
            m += density * farea[f] / 3.0f;
            // Jacobi diagonal of an element matrix A (rows sum to zero):
            // A_kk plus its positive off-diagonals. With those added, 2D - A
            // is diagonally dominant, so the Jacobi iteration converges for
            // any mesh; the plain diagonal diverges where obtuse slivers or
            // bending hinges (positive couplings) outweigh the mass term. For
            // well-shaped triangles nothing is added. The solution is the same.
            float dk = 0.0f;
            for (uint32_t j = 0; j < 3; ++j) {
                const float a = G[k].x * G[j].x + G[k].y * G[j].y;
                dk += (j == k) ? a : maxf(a, 0.0f);
            }
            d += fw[f] * dk;
            for (uint32_t j = 0; j < 3; ++j) {
                uint32_t e, slot;
                if (!hinge_of_corner(face_edges, edge_faces, edges, f, k, j, v, e, slot) || hw[e] == 0.0f) continue;
                const float kk = hk[4 * e + slot];
                float dh = 0.0f;
                for (uint32_t i = 0; i < 4; ++i) dh += (i == slot) ? kk * kk : maxf(kk * hk[4 * e + i], 0.0f);
                d += hw[e] * dh;
            }
        }
        mass[v] = m;
        diag[v] = d;
    });
}

// The gather layout of the step (cloth_state.h): corners are already listed
// per vertex; the terms of curved hinges are numbered per vertex in its corner
// order (count, scan, fill), so the layout is the same on every backend. (Flat
// hinges have no terms: see bend_stencil.h.)
template <class Ex>
void build_gather_layout(Ex& ex, const ClothState& s, Constraints& c) {
    Memory& mem = ex.memory();
    const uint32_t V = s.vertex_count, F = s.face_count, E = s.topo.edge_count;
    const uint32_t* edges = s.topo.edges.data();
    const uint32_t* edge_faces = s.topo.edge_faces.data();
    const uint32_t* face_edges = s.topo.face_edges.data();
    const uint32_t* coff = s.topo.corner_offsets.data();
    const uint32_t* corners = s.topo.corners.data();
    const float* hw = c.hinge_weight.data();
    const float* hrest = c.hinge_rest.data();
    c.corner_slot = Array<uint32_t>(mem, 3 * size_t(F));
    c.hinge_offsets = Array<uint32_t>(mem, size_t(V) + 1);
    c.hinge_slot = Array<uint32_t>(mem, 4 * size_t(E));
    uint32_t* cslot = c.corner_slot.data();
    uint32_t* hoff = c.hinge_offsets.data();
    uint32_t* hslot = c.hinge_slot.data();
    ex.for_each(V + 1, [=] TC_HD(uint32_t v) {
        uint32_t n = 0;
        if (v < V)
            for (uint32_t i = coff[v]; i < coff[v + 1]; ++i) {
                cslot[corners[i]] = i;
                const uint32_t cn = corners[i], f = cn / 3, k = cn % 3;
                for (uint32_t j = 0; j < 3; ++j) {
                    uint32_t e, slot;
                    if (hinge_of_corner(face_edges, edge_faces, edges, f, k, j, v, e, slot) && hinge_is_curved(hw, hrest, e)) ++n;
                }
            }
        hoff[v] = n;
    });
    c.hinge_terms = ex.exclusive_scan(hoff, hoff, V + 1);
    ex.for_each(4 * E, [=] TC_HD(uint32_t i) { hslot[i] = kNone; });
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        uint32_t n = hoff[v];
        for (uint32_t i = coff[v]; i < coff[v + 1]; ++i) {
            const uint32_t cn = corners[i], f = cn / 3, k = cn % 3;
            for (uint32_t j = 0; j < 3; ++j) {
                uint32_t e, slot;
                if (hinge_of_corner(face_edges, edge_faces, edges, f, k, j, v, e, slot) && hinge_is_curved(hw, hrest, e))
                    hslot[4 * e + slot] = n++;
            }
        }
    });
}

template <class Ex>
Constraints build_constraints(Ex& ex, const ClothState& s, const SolverParams& p) {
    Memory& mem = ex.memory();
    const uint32_t V = s.vertex_count, F = s.face_count, E = s.topo.edge_count;
    Constraints c;
    c.face_dinv = Array<float>(mem, 4 * size_t(F));
    c.face_weight = Array<float>(mem, F);
    c.face_area = Array<float>(mem, F);
    c.face_scale = Array<float>(mem, F);
    c.hinge_k = Array<float>(mem, 4 * size_t(E));
    c.hinge_opposite = Array<uint32_t>(mem, 2 * size_t(E));
    c.hinge_rest = Array<float>(mem, E);
    c.hinge_weight = Array<float>(mem, E);
    c.mass = Array<float>(mem, V);
    c.diag = Array<float>(mem, V);
    build_stretch_frames(ex, s, p, c);
    build_bending_hinges(ex, s, p, c);
    build_masses_and_diagonal(ex, s, p, c);
    build_gather_layout(ex, s, c);
    build_bend_stencil(ex, s, c);
    return c;
}

}  // namespace tc
