// node_wedges.h - stage 4 of a cut: node mapping (paper 3.4). Around every
// refined vertex, its corners are glued across the sides that are not
// CutEdges; each connected group (a wedge) becomes one vertex of the final
// mesh. One thread per refined vertex walks only its own corners, so no
// atomics are needed and the result is deterministic.
//
// The first wedge of an old vertex (the one holding its lowest corner) keeps
// the old index, so hosts' vertex indices stay valid; every other wedge gets
// a new index after the old ones, placed by an exclusive prefix sum.
#pragma once

#include "core/topology.h"
#include "remesh/refine_mesh.h"

namespace tc {

struct WedgeMap {
    uint32_t vertex_count = 0;   // of the final mesh
    Array<uint32_t> faces;       // #F' by 3 final vertex ids
    Array<uint32_t> source;      // #V' refined vertex each final vertex copies
    Array<uint32_t> is_original; // #V' 1 for the first wedge of an old vertex
};

// tips (optional, 2 entries in the backend's memory): refined vertex ids,
// turned in place into the final id of their first wedge (kNone stays).
template <class Ex>
WedgeMap node_wedges(Ex& ex, uint32_t old_vertex_count, const RefinedMesh& rm, const Topology& rt,
                     uint32_t* tips = nullptr) {
    Memory& mem = ex.memory();
    const uint32_t V = old_vertex_count, R = rm.vertex_count, C = 3 * rm.face_count, E = rt.edge_count;
    const uint32_t* off = rt.corner_offsets.data();
    const uint32_t* corners = rt.corners.data();
    const uint32_t* fe = rt.face_edges.data();
    const uint32_t* ef = rt.edge_faces.data();
    const uint32_t* scut = rm.side_cut.data();

    // An edge separates if either of its faces marks its side as a CutEdge.
    Array<uint32_t> ecut(mem, E);
    uint32_t* ec = ecut.data();
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        uint32_t cut = 0;
        for (uint32_t s = 0; s < 2; ++s) {
            const uint32_t f = ef[2 * e + s];
            if (f == kNone) continue;
            for (uint32_t j = 0; j < 3; ++j)
                if (fe[3 * f + j] == e && ((scut[f] >> j) & 1u)) cut = 1;
        }
        ec[e] = cut;
    });

    Array<uint32_t> label(mem, C), extra(mem, R + 1);
    uint32_t* lab = label.data();
    uint32_t* ex_n = extra.data();
    ex.for_each(R + 1, [=] TC_HD(uint32_t r) {
        if (r == R) {
            ex_n[r] = 0;
            return;
        }
        const uint32_t b = off[r], e = off[r + 1];
        for (uint32_t i = b; i < e; ++i) lab[corners[i]] = corners[i];
        // min-label propagation over this vertex's corners; a ring of n
        // corners settles in at most n sweeps
        for (bool changed = true; changed;) {
            changed = false;
            for (uint32_t i = b; i < e; ++i) {
                const uint32_t c = corners[i], f = c / 3, k = c % 3;
                for (uint32_t s = 1; s <= 2; ++s) {
                    const uint32_t edge = fe[3 * f + (k + s) % 3];  // a side through this vertex
                    if (ec[edge]) continue;
                    const uint32_t g = ef[2 * edge] == f ? ef[2 * edge + 1] : ef[2 * edge];
                    if (g == kNone) continue;
                    for (uint32_t i2 = b; i2 < e; ++i2) {
                        const uint32_t c2 = corners[i2];
                        if (c2 / 3 != g) continue;
                        const uint32_t m = lab[c] < lab[c2] ? lab[c] : lab[c2];
                        if (lab[c] != m || lab[c2] != m) {
                            lab[c] = m;
                            lab[c2] = m;
                            changed = true;
                        }
                    }
                }
            }
        }
        uint32_t w = 0;
        for (uint32_t i = b; i < e; ++i) w += lab[corners[i]] == corners[i] ? 1u : 0u;
        ex_n[r] = r < V ? (w > 0 ? w - 1 : 0) : w;
    });
    const uint32_t added = ex.exclusive_scan(ex_n, ex_n, R + 1);
    if (tips)
        ex.for_each(2, [=] TC_HD(uint32_t i) {
            const uint32_t r = tips[i];
            if (r != kNone) tips[i] = r < V ? r : V + ex_n[r];
        });

    WedgeMap m;
    m.vertex_count = V + added;
    m.faces = Array<uint32_t>(mem, C);
    m.source = Array<uint32_t>(mem, m.vertex_count);
    m.is_original = Array<uint32_t>(mem, m.vertex_count);
    uint32_t* out = m.faces.data();
    uint32_t* src = m.source.data();
    uint32_t* orig = m.is_original.data();
    ex.for_each(R, [=] TC_HD(uint32_t r) {
        const uint32_t b = off[r], e = off[r + 1];
        for (uint32_t i = b; i < e; ++i) {
            const uint32_t c = corners[i], head = lab[c];
            uint32_t rank = 0;  // wedges are ranked by their lowest corner
            for (uint32_t i2 = b; i2 < e; ++i2) {
                const uint32_t c2 = corners[i2];
                if (lab[c2] == c2 && c2 < head) ++rank;
            }
            uint32_t id;
            if (r < V && rank == 0)
                id = r;
            else
                id = V + ex_n[r] + rank - (r < V ? 1u : 0u);
            out[c] = id;
            if (c == head) {
                src[id] = r;
                orig[id] = (r < V && rank == 0) ? 1u : 0u;
            }
        }
    });
    return m;
}

}  // namespace tc
