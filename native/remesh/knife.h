// knife.h - a cutting surface as a ribbon: point pairs (a_j, b_j), j = 0..n-1;
// consecutive pairs span the quads (a_j, b_j, b_j+1, a_j+1). A blade swept along
// a polyline and a screen-space drag between camera rays are both ribbons, so
// the remesher itself never needs to know how the cut was given.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"

namespace tc {

struct Knife {
    std::vector<vec3> a, b;
    uint32_t size() const { return static_cast<uint32_t>(a.size()); }
};

// points: #P polyline points; the ribbon is points -/+ blade.
Knife knife_from_blade(const vec3* points, uint32_t count, vec3 blade);

// view_proj: column-major 4x4; points_ndc: #P (x, y) pairs. The ribbon joins the
// near-plane and far-plane points of each camera ray. Returns false when the
// matrix is singular.
bool knife_from_screen(const float view_proj[16], const vec2* points_ndc, uint32_t count, Knife& out);

// Segments whose crossings with a face put a CutPoint inside it: the knife's
// two ends, the ribbon lines where the knife turns, and its two rails (the
// depth limits of the blade). #S segments p[i] -> q[i] out.
void knife_inner_segments(const Knife& k, std::vector<vec3>& p, std::vector<vec3>& q);

}  // namespace tc
