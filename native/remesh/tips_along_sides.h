// tips_along_sides.h - a cut stage after tips_onto_border, before the face
// codes: a knife that passes through a node and ends inside a face of that
// node, within `margin` (barycentric) of the face's side from the node, ran
// along that side (a knife drawn along a grid's edges, whose nodes slid onto
// it). Left so, no point of the knife lies far enough inside the face for a
// CutPoint and the crack ended at the node, up to an edge short of the
// knife's end; a second knife closing on the real tip then passed beside
// the crack's end and left the cloth in one piece. Instead the side gets a
// crossing at the point nearest the knife's end (through the far node where
// that lies within kSlideSnap of it), and face_cutinfo cuts the side from
// the node to it (tip_along_a_side): the crack ends within kSlideSnap of the
// edge of the knife's end. A tip within kSlideSnap of the node it passed
// still ends there.
//
// In:  #F by 3 faces, #F by 3 face edges, #E by 2 edges, #E by 2 edge faces,
//      #V positions, knife segments (its tip lines).
// In/out: #E status and parameter. Out: #E flags of the sides so crossed.
#pragma once

#include "core/cloth_state.h"
#include "core/math.h"
#include "exec/atomics.h"
#include "remesh/cut_codes.h"
#include "remesh/face_cutinfo.h"
#include "remesh/snap_nodes.h"

namespace tc {

// The parameter along p -> q of the point nearest the line a -> b (clamped
// to the segment; 0 where the two are parallel).
TC_HD TC_INLINE float nearest_on_segment_to_line(vec3 p, vec3 q, vec3 a, vec3 b) {
    const vec3 d1 = q - p, d2 = b - a, r = p - a;
    const float A = dot(d1, d1), B = dot(d1, d2), C = dot(d2, d2), D = dot(d1, r), E = dot(d2, r);
    const float den = A * C - B * B;
    if (!(den > 1e-12f * A * C)) return 0.0f;
    return minf(maxf((B * E - C * D) / den, 0.0f), 1.0f);
}

// tip_side: #E, set to 1 where a side got its tip's crossing (zero before).
template <class Ex>
void tips_along_sides(Ex& ex, const ClothState& st, const vec3* pos, SegmentsView segs, float margin,
                      uint32_t* status, float* param, uint32_t* tip_side) {
    if (segs.count == 0) return;
    const uint32_t F = st.face_count, E = st.topo.edge_count;
    const uint32_t* faces = st.faces.data();
    const uint32_t* face_edges = st.topo.face_edges.data();
    const uint32_t* edges = st.topo.edges.data();
    const uint32_t* edge_faces = st.topo.edge_faces.data();
    // #E: which end of the edge is the node the knife passed (bit 0 lo,
    // bit 1 hi) and which tip ends beside it (bit 2 the start, bit 3 the
    // end); an OR of the faces' marks, so any order gives the same
    Array<uint32_t> mark(ex.memory(), E);
    mark.set_zero();
    uint32_t* mk = mark.data();
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        const uint32_t n[3] = {faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]};
        const FacePorts fp = face_ports(n, face_edges + 3 * f, edges, status, param, pos, segs);
        if (fp.count != 1 || fp.nodes == 0u) return;
        const KnifeInFace k = knife_in_face(fp.P, segs);
        if (k.inner != 1 || (k.tips != kFaceTipStart && k.tips != kFaceTipEnd)) return;
        const uint32_t m = bit_index3(fp.nodes);
        // side s joins corners s + 1 and s + 2; the tip's weight on corner s
        // is its distance from the side over the face's height there
        uint32_t best = 3;
        for (uint32_t s = 0; s < 3; ++s) {
            const uint32_t e = face_edges[3 * f + s];
            if (s == m || edge_faces[2 * e + 1] == kNone || status[e] != kEdgeUncut || !(k.ib[s] < margin)) continue;
            if (best == 3 || k.ib[s] < k.ib[best]) best = s;
        }
        if (best == 3) return;
        const uint32_t e = face_edges[3 * f + best];
        atomic_or(mk + e, (edges[2 * e] == n[m] ? 1u : 2u) | (k.tips == kFaceTipStart ? 4u : 8u));
    });
    const vec3 *lp = segs.p, *lq = segs.q;
    const uint32_t start_line = segs.start_line, end_line = segs.end_line;
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        const uint32_t w = mk[e];
        const uint32_t port = w & 3u, tip = w & 12u;
        if ((port != 1u && port != 2u) || (tip != 4u && tip != 8u)) return;  // none, or faces that disagree
        const uint32_t line = tip == 4u ? start_line : end_line;
        const float t = nearest_on_segment_to_line(pos[edges[2 * e]], pos[edges[2 * e + 1]], lp[line], lq[line]);
        const float from_port = port == 1u ? t : 1.0f - t;
        if (from_port < kSlideSnap) return;  // the crack ends at the node
        status[e] = 1.0f - from_port < kSlideSnap ? (port == 1u ? kEdgeSnapHi : kEdgeSnapLo)  // the far node
                                                  : kEdgeCutPoint;
        param[e] = t;
        tip_side[e] = 1u;
    });
}

}  // namespace tc
