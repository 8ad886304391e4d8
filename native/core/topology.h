// topology.h - connectivity derived from a face list, rebuilt after every
// topology change (creation, every cut). All arrays live in the backend's memory.
#pragma once

#include <cstdint>

#include "core/memory.h"

namespace tc {

constexpr uint32_t kNone = 0xffffffffu;

struct Topology {
    uint32_t vertex_count = 0;
    uint32_t face_count = 0;
    uint32_t edge_count = 0;
    // Corners of vertex v (corner id = face * 3 + local), ascending:
    // corners[corner_offsets[v] .. corner_offsets[v + 1]); #V + 1 and #F*3.
    Array<uint32_t> corner_offsets;
    Array<uint32_t> corners;
    // #E by 2 vertex pairs (a < b), sorted by (a, b).
    Array<uint32_t> edges;
    // #E by 2 faces beside each edge, in ascending order; the second is kNone
    // on a boundary edge.
    Array<uint32_t> edge_faces;
    // #F by 3: the edge opposite each corner.
    Array<uint32_t> face_edges;
    // Number of edges shared by more than two faces, or by two faces that
    // wind it the same way (0 for a valid cloth; counted only when asked).
    uint32_t bad_edges = 0;
};

}  // namespace tc
