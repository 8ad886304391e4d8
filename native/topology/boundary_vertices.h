// boundary_vertices.h - which vertices lie on a boundary (the border, or a
// crack side): the ends of every edge with one face.
//
// In:  Topology (#E by 2 edges, #E by 2 edge faces).
// Out: #V flags, 1 on a boundary, 0 inside (in the backend's memory).
#pragma once

#include "core/memory.h"
#include "core/topology.h"

namespace tc {

template <class Ex>
Array<uint32_t> boundary_vertices(Ex& ex, const Topology& t, uint32_t vertex_count) {
    Array<uint32_t> on(ex.memory(), vertex_count);
    on.set_zero();
    uint32_t* b = on.data();
    const uint32_t* edges = t.edges.data();
    const uint32_t* edge_faces = t.edge_faces.data();
    ex.for_each(t.edge_count, [=] TC_HD(uint32_t e) {
        if (edge_faces[2 * e + 1] != kNone) return;
        b[edges[2 * e]] = 1u;  // the same value from every writer
        b[edges[2 * e + 1]] = 1u;
    });
    return on;
}

}  // namespace tc
