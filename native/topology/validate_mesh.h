// validate_mesh.h - whether a host's mesh can be a cloth.
#pragma once

#include "core/host_mesh.h"

namespace tc {

// Throws tc::Error naming the first problem: non-finite numbers, indices out
// of range, a triangle that repeats a vertex or has (near) zero area, an
// unused vertex, or an edge that is non-manifold or wound inconsistently.
void validate_mesh(const HostMesh& mesh);

}  // namespace tc
