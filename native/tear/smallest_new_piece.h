// smallest_new_piece.h - how big the smallest piece a remesh touched is: a
// tear that would cut off a crumb is not made. Measured in rest area, not in
// faces: the faces by a crack are small, and a flap of a dozen of them can
// be a few faces' worth of cloth.
//
// In:  ClothState after the remesh (its constraints' #F rest areas), #V
//      flags of the vertices the remesh made or opened (CutResult::touched:
//      the pieces holding one are the ones it touched; the old id of an
//      opened node counts, as a piece cut off along old edges may hold only
//      old ids), the area of one unit (a mean face).
// Out: the smallest such piece's rest area in 1/256 units, summed in fixed
//      point so that every backend and thread count gives the same answer
//      (kNone if no piece was touched).
#pragma once

#include "core/cloth_state.h"
#include "exec/atomics.h"
#include "topology/connected_pieces.h"

namespace tc {

template <class Ex>
uint32_t smallest_new_piece(Ex& ex, const ClothState& st, const uint32_t* made_or_opened, float unit_area) {
    Memory& mem = ex.memory();
    const uint32_t V = st.vertex_count, F = st.face_count;
    Array<uint32_t> ids(mem, V);
    const uint32_t P = connected_pieces(ex, st.topo, ids.data());
    Array<uint32_t> count(mem, P), face_touched(mem, F);
    count.set_zero();
    uint32_t* c = count.data();
    uint32_t* t = face_touched.data();
    const uint32_t* id = ids.data();
    const uint32_t* faces = st.faces.data();
    const float* area = st.con.face_area.data();
    const float scale = 256.0f / unit_area;
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        const float a = minf(area[f] * scale, 16777216.0f);  // no overflow below 256 faces of 2^16 units
        atomic_add(&c[id[faces[3 * f]]], a > 0.0f ? uint32_t(a + 0.5f) : 0u);
    });
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        const uint32_t* n = faces + 3 * f;
        const bool made = (made_or_opened[n[0]] | made_or_opened[n[1]] | made_or_opened[n[2]]) != 0u;
        // reduce_max below: the largest of (kNone - count) is the smallest count
        t[f] = made ? kNone - c[id[faces[3 * f]]] : 0u;
    });
    const uint32_t m = ex.reduce_max(t, F);
    return m == 0 ? kNone : kNone - m;
}

}  // namespace tc
