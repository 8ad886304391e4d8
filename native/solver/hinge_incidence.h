// hinge_incidence.h - which bending hinges a vertex gathers from through one
// of its corners, so that each hinge is counted once per vertex: as the
// opposite vertex through the face that holds it, as an endpoint only through
// the edge's first face.
//
// In:  corner k of face f at vertex v, j in {0, 1, 2} (the face's edges from
//      the one opposite k on), #F by 3 face edges, #E by 2 edge faces and edges.
// Out: the edge e and the vertex's slot in the hinge's weights K[4]
//      (0, 1 endpoints; 2, 3 opposite vertices of the first and second face).
#pragma once

#include <cstdint>

#include "core/hd.h"

namespace tc {

TC_HD TC_INLINE bool hinge_of_corner(const uint32_t* fe, const uint32_t* ef, const uint32_t* edges, uint32_t f,
                                     uint32_t k, uint32_t j, uint32_t v, uint32_t& e, uint32_t& slot) {
    e = fe[3 * f + (k + j) % 3];
    if (j == 0) {
        slot = (ef[2 * e] == f) ? 2u : 3u;
        return true;
    }
    if (ef[2 * e] != f) return false;
    slot = (edges[2 * e] == v) ? 0u : 1u;
    return true;
}

}  // namespace tc
