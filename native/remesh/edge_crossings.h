// edge_crossings.h - stage 1 of a cut, one thread per edge: where the knife's
// surface crosses the edge. Several crossings are averaged into the edge's one
// CutPoint (paper 3.1); a crossing within `snap` of a node passes through the
// node instead, so no sliver is made.
//
// In:  #E by 2 edges, #V positions (current or rest), #Q knife quads as
//      ribbon points a[0..Q], b[0..Q] and their boxes (knife_boxes.h).
// Out: #E status (kEdge*), #E parameter t from the lower node.
#pragma once

#include "core/math.h"
#include "core/topology.h"
#include "remesh/cut_codes.h"
#include "remesh/knife_boxes.h"
#include "remesh/segment_triangle.h"

namespace tc {

struct KnifeView {
    const vec3* a;
    const vec3* b;
    uint32_t points;  // ribbon points; quads = points - 1
    // Vertices the knife starts and ends at (kNone if none): crossings
    // within snap of them are the knife leaving or reaching them, not cuts.
    uint32_t start_vertex = kNone, end_vertex = kNone;
    KnifeBoxes quads;  // of the points - 1 quads
};

template <class Ex>
void edge_crossings(Ex& ex, uint32_t E, const uint32_t* edges, const vec3* pos, KnifeView knife, float snap,
                    uint32_t* status, float* param) {
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        const uint32_t lo = edges[2 * e], hi = edges[2 * e + 1];
        const vec3 p = pos[lo], q = pos[hi];
        const bool lo_fixed = lo == knife.start_vertex || lo == knife.end_vertex;
        const bool hi_fixed = hi == knife.start_vertex || hi == knife.end_vertex;
        float sum = 0.0f;
        uint32_t hits = 0;
        vec3 box_lo = p, box_hi = p;
        add_to_box(box_lo, box_hi, q);
        visit_knife_near(knife.quads, knife.points ? knife.points - 1 : 0u, box_lo, box_hi, [&](uint32_t j) {
            const vec3 a0 = knife.a[j], b0 = knife.b[j], a1 = knife.a[j + 1], b1 = knife.b[j + 1];
            float t, u, v;
            // The two triangles of the quad share the diagonal a0-b1; a crossing
            // on it is seen twice and averages to itself.
            if (segment_triangle(p, q, a0, b0, b1, t, u, v) && !(lo_fixed && t < snap) &&
                !(hi_fixed && t > 1.0f - snap)) {
                sum += t;
                ++hits;
            }
            if (segment_triangle(p, q, a0, b1, a1, t, u, v) && !(lo_fixed && t < snap) &&
                !(hi_fixed && t > 1.0f - snap)) {
                sum += t;
                ++hits;
            }
            return true;
        });
        uint32_t st = kEdgeUncut;
        float t = 0.0f;
        if (hits) {
            t = sum / float(hits);
            st = t < snap ? kEdgeSnapLo : (t > 1.0f - snap ? kEdgeSnapHi : kEdgeCutPoint);
        }
        status[e] = st;
        param[e] = t;
    });
}

}  // namespace tc
