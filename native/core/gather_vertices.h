// gather_vertices.h - out[i] = in[src[i]] for every per-vertex attribute: how
// a remesh (a cut, a melt) builds its final vertex arrays in one pass.
//
// In:  VertexAttributes in, #N source ids into it.
// Out: out allocated to N vertices and filled.
#pragma once

#include "core/cloth_state.h"
#include "core/hd.h"

namespace tc {

template <class Ex>
void gather_vertices(Ex& ex, const VertexAttributes& in, const uint32_t* src, uint32_t n, VertexAttributes& out) {
    out.allocate(ex.memory(), n);
    const VertexPointers from = in.pointers(), to = out.pointers();
    ex.for_each(n, [=] TC_HD(uint32_t i) {
        const uint32_t s = src[i];
        visit_vertex_attributes(to, from, [&](auto* o, const auto* p, auto) { o[i] = p[s]; });
    });
}

}  // namespace tc
