// locality_order.h - an order of a mesh's vertices and faces in which
// neighbours sit near each other in memory: vertices along a Morton (Z-order)
// curve over the bounding box of their positions, faces by their smallest new
// vertex. A scene exported by a modelling tool often has none (cloth_38298's
// edges join vertices 6,352 indices apart on average, of 19k); the solver's
// gathers then miss the cache, and the CPU step is 15 to 20% slower.
//
// In:  #V positions, #F by 3 face indices (all below #V).
// Out: new_index (#V: the new index of old vertex i, a permutation) and
//      face_order (#F: the old face that is new face k). Ties keep the old
//      order, so the result is deterministic.
#pragma once

#include <cstdint>
#include <vector>

#include "core/host_mesh.h"
#include "core/math.h"

namespace tc {

void locality_order(const std::vector<vec3>& positions, const std::vector<uint32_t>& faces,
                    std::vector<uint32_t>& new_index, std::vector<uint32_t>& face_order);

// The mesh renumbered in that order (positions, uvs if it has them, faces);
// returns new_index.
std::vector<uint32_t> reorder_for_locality(HostMesh& m);

}  // namespace tc
