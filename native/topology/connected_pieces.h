// connected_pieces.h - connected components of a mesh's vertices over its edges.
// Min-label propagation with pointer jumping; each vertex ends labelled with
// the lowest vertex index of its piece, so the result is deterministic.
#pragma once

#include "core/topology.h"
#include "exec/atomics.h"

namespace tc {

// out_ids: #V piece ids (0 .. pieces-1, ordered by lowest vertex), in the
// backend's memory. Returns the number of pieces.
template <class Ex>
uint32_t connected_pieces(Ex& ex, const Topology& t, uint32_t* out_ids) {
    Memory& mem = ex.memory();
    const uint32_t V = t.vertex_count, E = t.edge_count;
    if (V == 0) return 0;
    Array<uint32_t> label(mem, V), flag(mem, V + 1), changed(mem, 1);
    uint32_t* L = label.data();
    uint32_t* fl = flag.data();
    uint32_t* ch = changed.data();
    const uint32_t* edges = t.edges.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) { L[v] = v; });
    for (;;) {
        changed.set_zero();
        ex.for_each(E, [=] TC_HD(uint32_t e) {
            const uint32_t a = edges[2 * e], b = edges[2 * e + 1];
            const uint32_t la = L[a], lb = L[b];
            if (la == lb) return;
            const uint32_t m = la < lb ? la : lb;
            // hook the larger root under the smaller label
            atomic_min(&L[la < lb ? lb : la], m);
            atomic_min(&L[a], m);
            atomic_min(&L[b], m);
            atomic_or(ch, 1u);
        });
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            uint32_t l = L[v];
            while (L[l] != l) l = L[l];
            L[v] = l;
        });
        if (ex.read(ch) == 0) break;
    }
    ex.for_each(V + 1, [=] TC_HD(uint32_t v) { fl[v] = (v < V && L[v] == v) ? 1u : 0u; });
    const uint32_t pieces = ex.exclusive_scan(fl, fl, V + 1);
    ex.for_each(V, [=] TC_HD(uint32_t v) { out_ids[v] = fl[L[v]]; });
    return pieces;
}

}  // namespace tc
