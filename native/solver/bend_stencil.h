// bend_stencil.h - the flat bending hinges folded into one linear stencil per
// vertex.
//
// A hinge whose rest curvature is zero (a cloth made flat: hinge_rest is 0)
// projects its curvature vector onto zero, so its terms w K_v (p(q) - q) are
// -w K_v sum_j K_j x_j: linear in the positions, the same every iteration.
// Summed over a vertex's flat hinges they are -sum_j B_vj x_j with B the
// hinges' sum of w K K^T, whose row v has one entry per vertex that shares a
// hinge with v: v itself, each vertex of its ring and each far vertex across
// the edges opposite v. The step then reads about a dozen positions a vertex
// instead of computing every hinge and writing four terms (on 9k faces the
// hinge phase was 40% of a CPU step).
//
// Each (hinge, v, j) is counted in exactly one entry, by how v and j sit in the
// hinge: the edge (v, j) itself and the other edges of its faces (v and j an
// endpoint each, or one an endpoint and the other opposite) go to j's ring
// entry; v and j both opposite, to the far entry across the hinge. A far
// vertex that is also in the ring (a vertex of three faces) gets two entries:
// the sum is the same.
//
// In:  topology (#E by 2 edges and edge faces, #F by 3 face edges, corners by
//      vertex), the hinges (#E by 4 K, #E by 2 opposite vertices, #E rest
//      lengths and weights).
// Out: Constraints::bend_count (#V), bend_vertex and bend_weight (vertex v's
//      from 3 corner_offsets[v] + v, at most 1 + 3 corners: 1 + 2 corners
//      ring edges + 1 far vertex a corner). Deterministic: the same entries in
//      the same order on every backend.
#pragma once

#include "core/cloth_state.h"

namespace tc {

// A hinge with weight whose rest curvature is zero: its terms are the stencil's.
TC_HD TC_INLINE bool hinge_is_flat(const float* hw, const float* hrest, uint32_t e) {
    return hw[e] != 0.0f && hrest[e] == 0.0f;
}

template <class Ex>
void build_bend_stencil(Ex& ex, const ClothState& s, Constraints& c) {
    Memory& mem = ex.memory();
    const uint32_t V = s.vertex_count, F = s.face_count;
    c.bend_count = Array<uint32_t>(mem, V);
    c.bend_vertex = Array<uint32_t>(mem, 9 * size_t(F) + V);
    c.bend_weight = Array<float>(mem, 9 * size_t(F) + V);
    const uint32_t* edges = s.topo.edges.data();
    const uint32_t* edge_faces = s.topo.edge_faces.data();
    const uint32_t* face_edges = s.topo.face_edges.data();
    const uint32_t* coff = s.topo.corner_offsets.data();
    const uint32_t* corners = s.topo.corners.data();
    const float* hk = c.hinge_k.data();
    const uint32_t* hopp = c.hinge_opposite.data();
    const float* hrest = c.hinge_rest.data();
    const float* hw = c.hinge_weight.data();
    uint32_t* count = c.bend_count.data();
    uint32_t* out_v = c.bend_vertex.data();
    float* out_w = c.bend_weight.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        // K of vertex u in hinge h, seen from face f of h (which tells the
        // opposite slots apart)
        auto k_of = [=](uint32_t h, uint32_t f, uint32_t u) {
            if (edges[2 * h] == u) return hk[4 * h];
            if (edges[2 * h + 1] == u) return hk[4 * h + 1];
            return edge_faces[2 * h] == f ? hk[4 * h + 2] : hk[4 * h + 3];
        };
        const uint32_t base = 3 * coff[v] + v;
        uint32_t n = 0;
        // v itself: every flat hinge through it, each once
        float self = 0.0f;
        bool any = false;
        for (uint32_t i = coff[v]; i < coff[v + 1]; ++i) {
            const uint32_t f = corners[i] / 3, k = corners[i] % 3;
            for (uint32_t j = 0; j < 3; ++j) {
                const uint32_t e = face_edges[3 * f + (k + j) % 3];
                if (!hinge_is_flat(hw, hrest, e)) continue;
                if (j != 0 && edge_faces[2 * e] != f) continue;  // an edge at v: through its first face only
                const float kv = k_of(e, f, v);
                self += hw[e] * kv * kv;
                any = true;
            }
        }
        if (any) {
            out_v[base + n] = v;
            out_w[base + n] = -self;
            ++n;
        }
        for (uint32_t i = coff[v]; i < coff[v + 1]; ++i) {
            const uint32_t f = corners[i] / 3, k = corners[i] % 3;
            // the ring: each edge (v, a) at v once, through its first face
            for (uint32_t j = 1; j < 3; ++j) {
                const uint32_t e = face_edges[3 * f + (k + j) % 3];
                if (edge_faces[2 * e] != f) continue;
                const uint32_t a = edges[2 * e] == v ? edges[2 * e + 1] : edges[2 * e];
                float w = 0.0f;
                bool used = false;
                if (hinge_is_flat(hw, hrest, e)) {
                    w += hw[e] * k_of(e, f, v) * k_of(e, f, a);
                    used = true;
                }
                for (uint32_t side = 0; side < 2; ++side) {
                    const uint32_t g = edge_faces[2 * e + side];
                    if (g == kNone) continue;
                    for (uint32_t m = 0; m < 3; ++m) {
                        const uint32_t h = face_edges[3 * g + m];
                        if (h == e || !hinge_is_flat(hw, hrest, h)) continue;
                        w += hw[h] * k_of(h, g, v) * k_of(h, g, a);
                        used = true;
                    }
                }
                if (used) {
                    out_v[base + n] = a;
                    out_w[base + n] = -w;
                    ++n;
                }
            }
            // the far vertex across the edge opposite v in this face
            const uint32_t h = face_edges[3 * f + k];
            if (hinge_is_flat(hw, hrest, h)) {
                const bool first = edge_faces[2 * h] == f;
                const uint32_t far = hopp[2 * h + (first ? 1 : 0)];
                out_v[base + n] = far;
                out_w[base + n] = -hw[h] * hk[4 * h + (first ? 2 : 3)] * hk[4 * h + (first ? 3 : 2)];
                ++n;
            }
        }
        count[v] = n;
    });
}

}  // namespace tc
