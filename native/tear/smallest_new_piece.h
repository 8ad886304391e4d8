// smallest_new_piece.h - how many faces the smallest piece a remesh touched
// has: a tear that would cut off a crumb (a piece of a few faces) is not made.
//
// In:  ClothState after the remesh, the first vertex index the remesh made
//      (pieces holding a vertex at or past it are the ones it touched).
// Out: the face count of the smallest such piece (kNone if none).
#pragma once

#include "core/cloth_state.h"
#include "exec/atomics.h"
#include "topology/connected_pieces.h"

namespace tc {

template <class Ex>
uint32_t smallest_new_piece(Ex& ex, const ClothState& st, uint32_t first_new_vertex) {
    Memory& mem = ex.memory();
    const uint32_t V = st.vertex_count, F = st.face_count;
    Array<uint32_t> ids(mem, V);
    const uint32_t P = connected_pieces(ex, st.topo, ids.data());
    Array<uint32_t> count(mem, P), touched(mem, F);
    count.set_zero();
    uint32_t* c = count.data();
    uint32_t* t = touched.data();
    const uint32_t* id = ids.data();
    const uint32_t* faces = st.faces.data();
    ex.for_each(F, [=] TC_HD(uint32_t f) { atomic_add(&c[id[faces[3 * f]]], 1u); });
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        const bool made = faces[3 * f] >= first_new_vertex || faces[3 * f + 1] >= first_new_vertex ||
                          faces[3 * f + 2] >= first_new_vertex;
        // reduce_max below: the largest of (kNone - count) is the smallest count
        t[f] = made ? kNone - c[id[faces[3 * f]]] : 0u;
    });
    const uint32_t m = ex.reduce_max(t, F);
    return m == 0 ? kNone : kNone - m;
}

}  // namespace tc
