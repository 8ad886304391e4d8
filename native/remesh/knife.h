// knife.h - a cutting surface as a ribbon: point pairs (a_j, b_j), j = 0..n-1;
// consecutive pairs span the quads (a_j, b_j, b_j+1, a_j+1). A blade swept along
// a polyline and a screen-space drag between camera rays are both ribbons, so
// the remesher itself never needs to know how the cut was given.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/math.h"
#include "core/topology.h"

namespace tc {

struct Knife {
    std::vector<vec3> a, b;
    // The points as the host gave them (a blade's polyline, a drag's NDC
    // points with z = 0): where a later stroke that goes on from this one
    // starts (remesh/crack_tips.h).
    std::vector<vec3> given;
    bool screen = false;
    // Vertices the knife's first and last pairs pass through exactly: a stroke
    // that goes on from a crack tip starts at the tip's vertex, which then
    // acts as a node the knife passes through, with no CutPoint of its own.
    uint32_t start_vertex = kNone, end_vertex = kNone;
    // True if the knife runs several edges long across the cloth: a crack tip
    // too near its face's sides may then end on the edge before it (a crack of
    // a single edge would not open, so a short fresh stroke keeps its tips).
    bool long_stroke = false;
    uint32_t size() const { return static_cast<uint32_t>(a.size()); }
};

// points: #P polyline points; the ribbon is points -/+ blade.
Knife knife_from_blade(const vec3* points, uint32_t count, vec3 blade);

// Points equal within 1e-6 of their size: a host that passes the last point
// of one stroke as the first of the next gets the same floats back.
inline bool same_point(vec3 p, vec3 q) {
    const float tol = 1e-6f * maxf(1.0f, maxf(fabsf(p.x), maxf(fabsf(p.y), fabsf(p.z))));
    return fabsf(p.x - q.x) <= tol && fabsf(p.y - q.y) <= tol && fabsf(p.z - q.z) <= tol;
}

// The knife without pairs that repeat the one before (a mouse that did not
// move between two samples): a segment of no length has no direction to cut
// along. The first and last given points stay, for crack_tips to match.
Knife without_repeats(const Knife& k);

// view_proj: column-major 4x4; points_ndc: #P (x, y) pairs. The ribbon joins the
// near-plane and far-plane points of each camera ray (NDC depth -1 and 1, in
// either order: reversed-Z works); with an infinite far plane, the far end is
// 10^4 near-plane distances away. Returns false when the matrix is singular or
// a ray has no point in front of the camera.
bool knife_from_screen(const float view_proj[16], const vec2* points_ndc, uint32_t count, Knife& out);

// Segments whose crossings with a face put a CutPoint inside it: the knife's
// two ends (not where it starts or ends at a vertex), the ribbon lines where
// the knife turns, and its two rails (the depth limits of the blade).
// #S segments p[i] -> q[i] out; the start line's and the end line's indices
// (kNone where there is none), so that the faces holding the knife's tips are
// known.
struct InnerSegments {
    std::vector<vec3> p, q;
    uint32_t start_line = kNone, end_line = kNone;
};
InnerSegments knife_inner_segments(const Knife& k);

}  // namespace tc
