// flip_edges.h - the last stage of a cut: edge flips towards Delaunay around
// what the cut made. Snapping keeps the new boundary on the knife, but the
// faces it leaves near the knife can be thin (a CutPoint a third of the way
// along an edge, a face CutPoint near a side); flipping the inner edge of two
// such faces to the other diagonal of their quad, where that raises their
// smallest angle, mends most of them. The cut's boundary edges have one face
// and are never flipped, so the boundary stays where the knife put it.
//
// Parallel and deterministic: every face picks its best flip among its three
// edges (largest gain, then lowest edge), an edge flips when both its faces
// picked it (so no two flips share a face), a few rounds.
//
// In:  #F by 3 faces (rewritten in place), #V rest positions, which vertices
//      the cut made, moved or went on from (vertices at or past first_new,
//      moved[v], the crack tips it started or ended at).
#pragma once

#include "core/math.h"
#include "core/topology.h"
#include "topology/build_topology.h"

namespace tc {


constexpr int kFlipRounds = 2;

// edge_count: the faces' edge count if the caller knows it (kNone: counted
// by the first round); count_mismatch: see build_topology. No flip changes
// the count (a flip is refused where its new edge exists; two in one round
// cannot make the same edge, as both their quads would hold it in a rest
// shape that does not overlap itself), so the later rounds and the caller's
// next build of the faces take it as known.
template <class Ex>
void flip_edges(Ex& ex, uint32_t V, uint32_t F, uint32_t* faces, const vec3* X, uint32_t first_new,
                const uint32_t* moved, uint32_t moved_count, uint32_t start_vertex = kNone,
                uint32_t end_vertex = kNone, uint32_t edge_count = kNone, uint32_t* count_mismatch = nullptr) {
    Memory& mem = ex.memory();
    Array<uint32_t> pick(mem, F);
    uint32_t* pk = pick.data();
    for (int round = 0; round < kFlipRounds; ++round) {
        Topology t = build_topology(ex, V, faces, F, false, edge_count, count_mismatch);
        const uint32_t E = t.edge_count;
        edge_count = E;
        Array<float> gain(mem, E);
        float* gn = gain.data();
        const uint32_t* fe = t.face_edges.data();
        const uint32_t* ef = t.edge_faces.data();
        const uint32_t* off = t.corner_offsets.data();
        const uint32_t* corners = t.corners.data();
        ex.for_each(E, [=] TC_HD(uint32_t e) {
            gn[e] = 0.0f;
            const uint32_t f = ef[2 * e], g = ef[2 * e + 1];
            if (g == kNone) return;  // a boundary: never flipped
            uint32_t k = 0, kg = 0;
            while (k < 2 && fe[3 * f + k] != e) ++k;
            while (kg < 2 && fe[3 * g + kg] != e) ++kg;
            const uint32_t c = faces[3 * f + k], a = faces[3 * f + (k + 1) % 3], b = faces[3 * f + (k + 2) % 3];
            const uint32_t d = faces[3 * g + kg];
            const uint32_t q[4] = {a, b, c, d};
            bool near_cut = false;
            for (uint32_t v : q)
                near_cut = near_cut || v >= first_new || (v < moved_count && moved[v]) || v == start_vertex ||
                           v == end_vertex;
            if (!near_cut) return;
            // the quad a d b c must be flat and convex at a and b
            const vec3 n1 = cross(X[b] - X[a], X[c] - X[a]), n2 = cross(X[a] - X[b], X[d] - X[b]);
            if (!(dot(n1, n2) >= 0.999f * length(n1) * length(n2))) return;
            const vec3 m1 = cross(X[d] - X[a], X[c] - X[a]), m2 = cross(X[b] - X[d], X[c] - X[d]);
            if (!(dot(m1, n1) > 0.0f && dot(m2, n1) > 0.0f)) return;
            const float before = minf(smallest_angle_sin2(X[a], X[b], X[c]), smallest_angle_sin2(X[b], X[a], X[d]));
            const float after = minf(smallest_angle_sin2(X[a], X[d], X[c]), smallest_angle_sin2(X[d], X[b], X[c]));
            if (!(after > before * 1.0001f) || !(after > 1e-6f)) return;  // never to a degenerate face
            // c and d must not be joined already (the flip would double that edge)
            for (uint32_t i = off[c]; i < off[c + 1]; ++i) {
                const uint32_t h = corners[i] / 3;
                if (faces[3 * h] == d || faces[3 * h + 1] == d || faces[3 * h + 2] == d) return;
            }
            gn[e] = after - before;
        });
        ex.for_each(F, [=] TC_HD(uint32_t f) {
            uint32_t best = kNone;
            float bg = 0.0f;
            for (uint32_t j = 0; j < 3; ++j) {
                const uint32_t e = fe[3 * f + j];
                if (gn[e] > bg || (gn[e] == bg && bg > 0.0f && e < best)) {
                    bg = gn[e];
                    best = e;
                }
            }
            pk[f] = best;
        });
        // the lower face of each flipping edge rewrites both
        ex.for_each(E, [=] TC_HD(uint32_t e) {
            const uint32_t f = ef[2 * e], g = ef[2 * e + 1];
            if (g == kNone || pk[f] != e || pk[g] != e) return;
            uint32_t k = 0, kg = 0;
            while (k < 2 && fe[3 * f + k] != e) ++k;
            while (kg < 2 && fe[3 * g + kg] != e) ++kg;
            const uint32_t c = faces[3 * f + k], a = faces[3 * f + (k + 1) % 3], b = faces[3 * f + (k + 2) % 3];
            const uint32_t d = faces[3 * g + kg];
            faces[3 * f] = a;
            faces[3 * f + 1] = d;
            faces[3 * f + 2] = c;
            faces[3 * g] = d;
            faces[3 * g + 1] = b;
            faces[3 * g + 2] = c;
        });
    }
}

}  // namespace tc
