// tips_onto_border.h - a cut stage between the edge crossings and the face
// codes, one thread per face: a knife that ends (or starts) inside a face
// within `margin` (barycentric) of one of the face's border sides is taken
// through to that side. Left inside, the crack tip's CutPoint would be
// pushed back along the knife to `margin` inside the face, and the face
// between it and the border side would be a sliver (3 to 9 degrees, seen
// for a drag whose stroke ends a hair short of the cloth's edge or exactly
// on it); the next stroke would cut through to the border anyway. The side
// gets a crossing at the tip's nearest point (a node within `snap` of it:
// through the node), which moves the boundary off the knife by less than
// `margin` of the face's height. Only a face holds a border side, so no two
// threads write one edge. A face whose boundary edge the knife runs along
// (follow_boundaries) keeps its tip where its port is a node the knife bent
// onto, since face_cutinfo ends the tip at that port: taken
// through to that edge, a stroke run a tenth of an edge beside a crack cut
// a one-face crumb out at its end (cloth_9022).
//
// In:  #F by 3 faces, #F by 3 face edges, #E by 2 edges, #E by 2 edge faces,
//      #V positions, knife segments, #F along-a-boundary flags.
// In/out: #E status and parameter.
#pragma once

#include "core/cloth_state.h"
#include "core/math.h"
#include "remesh/cut_codes.h"
#include "remesh/face_cutinfo.h"

namespace tc {

template <class Ex>
void tips_onto_border(Ex& ex, const ClothState& st, const vec3* pos, SegmentsView segs, float margin, float snap,
                      const uint32_t* along_face, uint32_t* status, float* param) {
    if (segs.count == 0) return;
    const uint32_t* faces = st.faces.data();
    const uint32_t* face_edges = st.topo.face_edges.data();
    const uint32_t* edges = st.topo.edges.data();
    const uint32_t* edge_faces = st.topo.edge_faces.data();
    ex.for_each(st.face_count, [=] TC_HD(uint32_t f) {
        const uint32_t n[3] = {faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]};
        const FacePorts fp = face_ports(n, face_edges + 3 * f, edges, status, param, pos, segs);
        if (fp.count != 1) return;
        const KnifeInFace k = knife_in_face(fp.P, segs);
        if (k.inner != 1 || !k.tips) return;
        if (tip_beside_followed_boundary(fp, along_face, f)) return;  // face_cutinfo ends it at its port
        // side s joins corners s + 1 and s + 2: the tip's weight on corner s
        // is its distance from that side over the face's height there
        uint32_t best = 3;
        for (uint32_t s = 0; s < 3; ++s) {
            const uint32_t e = face_edges[3 * f + s];
            if (edge_faces[2 * e + 1] != kNone || status[e] != kEdgeUncut || !(k.ib[s] < margin)) continue;
            if (best == 3 || k.ib[s] < k.ib[best]) best = s;
        }
        if (best == 3) return;
        const uint32_t e = face_edges[3 * f + best];
        const vec3 tip = fp.P[0] * k.ib[0] + fp.P[1] * k.ib[1] + fp.P[2] * k.ib[2];
        const vec3 lo = pos[edges[2 * e]], d = pos[edges[2 * e + 1]] - lo;
        const float dd = dot(d, d);
        if (!(dd > 0.0f)) return;
        const float t = minf(maxf(dot(tip - lo, d) / dd, 0.0f), 1.0f);
        status[e] = t < snap ? kEdgeSnapLo : (t > 1.0f - snap ? kEdgeSnapHi : kEdgeCutPoint);
        param[e] = t;
    });
}

}  // namespace tc
