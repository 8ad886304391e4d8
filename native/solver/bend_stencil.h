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
// In:  #F by 3 faces, topology (#E by 2 edges and edge faces, #F by 3 face
//      edges, corners by vertex), the hinges (#E by 4 K, #E by 2 opposite
//      vertices, #E rest lengths and weights).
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
// A hinge with weight and rest curvature: projected, its terms gathered
// through Constraints::hinge_slot.
TC_HD TC_INLINE bool hinge_is_curved(const float* hw, const float* hrest, uint32_t e) {
    return hw[e] != 0.0f && hrest[e] != 0.0f;
}

// Per face, for each of its edges m (opposite corner m): the flat hinge's
// weight (0 if the edge is a border or its hinge curved), the hinge's K of the
// face's three corners, the far vertex across the edge and its K, and whether
// this face is the hinge's first. The vertex pass then reads its faces'
// tables instead of finding each vertex's slot in each hinge (20% less time
// at 38k faces on the CPU).
struct FaceHinges {
    float w[3], k[3][3], k_far[3];
    uint32_t far[3];
    uint32_t first;  // bit m: this face is edge m's first
};

template <class Ex>
void build_bend_stencil(Ex& ex, const ClothState& s, Constraints& c) {
    Memory& mem = ex.memory();
    const uint32_t V = s.vertex_count, F = s.face_count;
    c.bend_count = Array<uint32_t>(mem, V);
    c.bend_vertex = Array<uint32_t>(mem, 9 * size_t(F) + V);
    c.bend_weight = Array<float>(mem, 9 * size_t(F) + V);
    Array<FaceHinges> tables(mem, F);
    FaceHinges* tab = tables.data();
    const uint32_t* faces = s.faces.data();
    const uint32_t* edges = s.topo.edges.data();
    const uint32_t* edge_faces = s.topo.edge_faces.data();
    const uint32_t* face_edges = s.topo.face_edges.data();
    const uint32_t* coff = s.topo.corner_offsets.data();
    const uint32_t* corners = s.topo.corners.data();
    const float* hk = c.hinge_k.data();
    const uint32_t* hopp = c.hinge_opposite.data();
    const float* hrest = c.hinge_rest.data();
    const float* hw = c.hinge_weight.data();
    ex.for_each(F, [=] TC_HD(uint32_t g) {
        FaceHinges t;
        t.first = 0;
        for (uint32_t m = 0; m < 3; ++m) {
            const uint32_t h = face_edges[3 * g + m];
            const bool first = edge_faces[2 * h] == g;
            t.first |= first ? (1u << m) : 0u;
            const bool flat = hinge_is_flat(hw, hrest, h);
            t.w[m] = flat ? hw[h] : 0.0f;
            for (uint32_t i = 0; i < 3; ++i) {
                const uint32_t u = faces[3 * g + i];
                const uint32_t slot = i == m ? (first ? 2u : 3u) : (edges[2 * h] == u ? 0u : 1u);
                t.k[m][i] = flat ? hk[4 * h + slot] : 0.0f;
            }
            t.far[m] = flat ? hopp[2 * h + (first ? 1 : 0)] : kNone;
            t.k_far[m] = flat ? hk[4 * h + (first ? 3 : 2)] : 0.0f;
        }
        tab[g] = t;
    });
    uint32_t* count = c.bend_count.data();
    uint32_t* out_v = c.bend_vertex.data();
    float* out_w = c.bend_weight.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        const uint32_t base = 3 * coff[v] + v;
        uint32_t n = 1;  // entry 0: v itself, written last
        float self = 0.0f;
        bool any = false;
        for (uint32_t i = coff[v]; i < coff[v + 1]; ++i) {
            const uint32_t g = corners[i] / 3, k = corners[i] % 3;
            const FaceHinges& t = tab[g];
            // the edge opposite v: v is an opposite vertex of its hinge
            if (t.w[k] != 0.0f) {
                self += t.w[k] * t.k[k][k] * t.k[k][k];
                any = true;
                out_v[base + n] = t.far[k];
                out_w[base + n] = -t.w[k] * t.k[k][k] * t.k_far[k];
                ++n;
            }
            // the two edges at v, each through its first face only
            for (uint32_t j = 1; j < 3; ++j) {
                const uint32_t m = (k + j) % 3;
                if (!(t.first & (1u << m))) continue;
                const uint32_t ia = (k + 3 - j) % 3;  // the edge's other end: the corner neither k nor m
                if (t.w[m] != 0.0f) {
                    self += t.w[m] * t.k[m][k] * t.k[m][k];
                    any = true;
                }
                // every hinge of this face holds v and a, and so do the
                // other face's two other edges
                float w = 0.0f;
                bool used = false;
                for (uint32_t m2 = 0; m2 < 3; ++m2)
                    if (t.w[m2] != 0.0f) {
                        w += t.w[m2] * t.k[m2][k] * t.k[m2][ia];
                        used = true;
                    }
                const uint32_t e = face_edges[3 * g + m], g2 = edge_faces[2 * e + 1];
                const uint32_t a = faces[3 * g + ia];
                if (g2 != kNone) {
                    const FaceHinges& t2 = tab[g2];
                    uint32_t kv = 0, ka = 0;
                    for (uint32_t q = 0; q < 3; ++q) {
                        const uint32_t u = faces[3 * g2 + q];
                        if (u == v) kv = q;
                        if (u == a) ka = q;
                    }
                    const uint32_t mc = 3 - kv - ka;  // e is opposite g2's third corner: counted above
                    for (uint32_t m2 = 0; m2 < 3; ++m2)
                        if (m2 != mc && t2.w[m2] != 0.0f) {
                            w += t2.w[m2] * t2.k[m2][kv] * t2.k[m2][ka];
                            used = true;
                        }
                }
                if (used) {
                    out_v[base + n] = a;
                    out_w[base + n] = -w;
                    ++n;
                }
            }
        }
        if (any) {
            out_v[base] = v;
            out_w[base] = -self;
        }
        count[v] = any ? n : 0u;
    });
}

}  // namespace tc
