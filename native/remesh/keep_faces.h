// keep_faces.h - the mesh without some of its faces: kept faces and the
// vertices they use are compacted by exclusive prefix sums, in their old
// order (so every backend numbers them alike).
//
// In:  VertexAttributes of #V vertices, #F by 3 faces, #F keep flags (0/1).
// Out: a ClothState of the kept faces and their vertices (attributes and
//      faces only: the caller builds topology and constraints).
#pragma once

#include "core/cloth_state.h"
#include "core/gather_vertices.h"

namespace tc {

template <class Ex>
ClothState keep_faces(Ex& ex, const VertexAttributes& in, uint32_t V, const uint32_t* faces, uint32_t F,
                      const uint32_t* keep) {
    Memory& mem = ex.memory();
    Array<uint32_t> face_slot(mem, size_t(F) + 1), vert_slot(mem, size_t(V) + 1);
    uint32_t* fs = face_slot.data();
    uint32_t* vs = vert_slot.data();
    vert_slot.set_zero();
    ex.for_each(F + 1, [=] TC_HD(uint32_t f) { fs[f] = (f < F && keep[f]) ? 1u : 0u; });
    // every kept face marks its vertices; equal writes, so races are benign
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        if (!keep[f]) return;
        vs[faces[3 * f]] = vs[faces[3 * f + 1]] = vs[faces[3 * f + 2]] = 1u;
    });
    const uint32_t NF = ex.exclusive_scan(fs, fs, F + 1);
    const uint32_t NV = ex.exclusive_scan(vs, vs, V + 1);

    ClothState out;
    out.vertex_count = NV;
    out.face_count = NF;
    Array<uint32_t> src(mem, NV);
    uint32_t* sr = src.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        if (vs[v + 1] != vs[v]) sr[vs[v]] = v;
    });
    gather_vertices(ex, in, sr, NV, out);
    out.faces = Array<uint32_t>(mem, 3 * size_t(NF));
    uint32_t* of = out.faces.data();
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        if (fs[f + 1] == fs[f]) return;
        const uint32_t o = fs[f];
        for (uint32_t k = 0; k < 3; ++k) of[3 * o + k] = vs[faces[3 * f + k]];
    });
    return out;
}

}  // namespace tc
