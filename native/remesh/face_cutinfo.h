// face_cutinfo.h - stage 2 of a cut, one thread per face: its ports (edge
// CutPoints and nodes the knife passes through, read from its edges), the
// knife's tips, turns and depth limits inside it, and from these its CutEdges
// as a FaceCode (cut_codes.h). Then one thread per edge ORs the votes of its
// two faces into the edge's cut bits.
//
// In:  #F by 3 faces, #F by 3 face edges, #E by 2 edges, #E by 2 edge faces, #E status from
//      edge_crossings, #V positions, knife segments (tips, turns, rails), #V boundary flags,
//      #F flags of the faces whose boundary edge the knife runs along (follow_boundaries; may be null).
// Out: #F codes, #F by 3 barycentric coordinates of the face CutPoint.
#pragma once

#include "core/cloth_state.h"
#include "core/math.h"
#include "core/topology.h"
#include "exec/atomics.h"
#include "remesh/cut_codes.h"
#include "remesh/knife_boxes.h"
#include "remesh/segment_triangle.h"
#include "topology/boundary_vertices.h"

namespace tc {

// The knife's inner segments (knife_inner_segments) and the vertices it
// starts or ends at exactly (ports of every face around them).
struct SegmentsView {
    const vec3* p = nullptr;
    const vec3* q = nullptr;
    uint32_t count = 0;
    KnifeBoxes boxes;  // of the count segments
    uint32_t start_line = kNone, end_line = kNone;
    uint32_t start_vertex = kNone, end_vertex = kNone;
    bool long_stroke = false;  // Knife::long_stroke
    // A fresh stroke's tip this near (world or rest units) to a boundary
    // node it passed through grazes the boundary there (0: the rule is off)
    float graze = 0.0f;
    // At each of those vertices, the normal of the knife's surface there and
    // the way along the knife from the vertex: the vertex is a port of the
    // face the knife leaves it through (or reaches it from), and of no other.
    vec3 start_normal{0, 0, 0}, start_way{0, 0, 0}, end_normal{0, 0, 0}, end_way{0, 0, 0};
};

// True if the knife's surface (normal kn), followed from corner m of the face
// the way `way` goes, runs into the face (between its two sides at m).
TC_HD TC_INLINE bool knife_enters_corner(const vec3 P[3], uint32_t m, vec3 kn, vec3 way) {
    const vec3 e1 = P[(m + 1) % 3] - P[m], e2 = P[(m + 2) % 3] - P[m];
    const vec3 nf = cross(e1, e2);
    vec3 d = cross(kn, nf);
    if (dot(d, way) < 0.0f) d = d * -1.0f;
    const float tol = 1e-4f * length(d) * maxf(length(e1), length(e2)) * length(nf);
    return dot(cross(e1, d), nf) >= -tol && dot(cross(d, e2), nf) >= -tol && dot(d, d) > 0.0f;
}

// A crack tip whose CutPoint would lie within this (barycentric) distance of
// the one port of its face (the edge CutPoint it entered through, or a
// snapped node) ends at that port instead, where it may: so near, the two
// would be the ends of a short boundary edge with a sliver beside it.
constexpr float kTipNearPort = 0.25f;

TC_HD TC_INLINE uint32_t popcount3(uint32_t m) { return (m & 1u) + ((m >> 1) & 1u) + ((m >> 2) & 1u); }
// The index (0, 1, 2) of the one bit set in a 3-bit mask.
TC_HD TC_INLINE uint32_t bit_index3(uint32_t one_hot) { return one_hot == 1u ? 0u : (one_hot == 2u ? 1u : 2u); }

// A face's ports: the sides with an edge CutPoint (cps) and the corners the
// knife passes through (nodes), as 3-bit masks; forced, the knife's own end
// vertices among the corners; pb, the sum of the ports' positions
// (barycentric); P, the corners' positions.
struct FacePorts {
    uint32_t cps = 0, nodes = 0, forced = 0, count = 0;
    float pb[3] = {0.0f, 0.0f, 0.0f};
    float cp_t[3] = {0.0f, 0.0f, 0.0f};  // side k's CutPoint: its weight on corner (k + 1) % 3
    vec3 P[3];
};

TC_HD TC_INLINE FacePorts face_ports(const uint32_t n[3], const uint32_t* face_edge, const uint32_t* edges,
                                     const uint32_t* status, const float* param, const vec3* pos,
                                     const SegmentsView& segs) {
    FacePorts fp;
    for (uint32_t k = 0; k < 3; ++k) {
        const uint32_t e = face_edge[k];
        const uint32_t st = status[e];
        if (st == kEdgeCutPoint) {
            fp.cps |= 1u << k;
            // local position: t from the edge's lower node
            const uint32_t lo = edges[2 * e];
            const uint32_t ka = (k + 1) % 3, kb = (k + 2) % 3;
            const float t = param[e];
            const float wa = (n[ka] == lo) ? 1.0f - t : t;
            fp.cp_t[k] = wa;
            fp.pb[ka] += wa;
            fp.pb[kb] += 1.0f - wa;
        } else if (st == kEdgeSnapLo || st == kEdgeSnapHi) {
            const uint32_t node = edges[2 * e + (st == kEdgeSnapLo ? 0 : 1)];
            for (uint32_t m = 0; m < 3; ++m)
                if (n[m] == node) fp.nodes |= 1u << m;
        }
    }
    for (uint32_t m = 0; m < 3; ++m) fp.P[m] = pos[n[m]];
    for (uint32_t m = 0; m < 3; ++m) {
        if (n[m] == segs.start_vertex || n[m] == segs.end_vertex) fp.forced |= 1u << m;
        if ((n[m] == segs.start_vertex && knife_enters_corner(fp.P, m, segs.start_normal, segs.start_way)) ||
            (n[m] == segs.end_vertex && knife_enters_corner(fp.P, m, segs.end_normal, segs.end_way)))
            fp.nodes |= 1u << m;
        if ((fp.nodes >> m) & 1u) fp.pb[m] += 1.0f;
    }
    fp.count = popcount3(fp.cps) + popcount3(fp.nodes);
    return fp;
}

// The knife's inner segments inside the face: how many cross it, the sum of
// their crossings (barycentric), and whether the knife's start or end lies
// in it (kFaceTipStart, kFaceTipEnd).
struct KnifeInFace {
    float ib[3] = {0.0f, 0.0f, 0.0f};
    uint32_t inner = 0, tips = 0;
};

// A knife that ends this near (barycentric) a corner of a face ends at that
// node: every face around the node would otherwise take the end as its own
// crack tip, and their tips' CutPoints, pushed inside each face, would cut a
// crumb out around the node (seen for a knife run along a grid's edges to a
// node).
constexpr float kTipOnCorner = 1e-3f;

TC_HD TC_INLINE KnifeInFace knife_in_face(const vec3 P[3], const SegmentsView& segs) {
    KnifeInFace k;
    vec3 lo = P[0], hi = P[0];
    add_to_box(lo, hi, P[1]);
    add_to_box(lo, hi, P[2]);
    visit_knife_near(segs.boxes, segs.count, lo, hi, [&](uint32_t i) {
        float t, u, v;
        if (segment_triangle(segs.p[i], segs.q[i], P[0], P[1], P[2], t, u, v)) {
            const bool tip_line = i == segs.start_line || i == segs.end_line;
            if (tip_line && maxf(1.0f - u - v, maxf(u, v)) > 1.0f - kTipOnCorner) return true;
            k.ib[0] += 1.0f - u - v;
            k.ib[1] += u;
            k.ib[2] += v;
            ++k.inner;
            if (i == segs.start_line) k.tips |= kFaceTipStart;
            if (i == segs.end_line) k.tips |= kFaceTipEnd;
        }
        return true;
    });
    return k;
}

// A crack tip in a face it entered once: the CutPoint goes back along the
// knife from the tip until `margin` inside the face, so the crack stays on
// the knife (pushed inwards, it would kink off it and leave thin faces about
// the tip); k.ib is moved there. Where no point of the knife in the face is
// that far inside, the crack ends at the port instead if that is an edge
// CutPoint; a node port (the crack tip the knife goes on from, or a snapped
// node) keeps the CutPoint pushed inwards, or the stroke would cut nothing,
// unless the stroke is fresh (below).
// True if the crack ends at the port (then the face's code is the port's
// with the AtPort bits).
// reaches_border: the knife crosses the cloth's boundary somewhere other than
// at this face's port, so the crack opens at that end whatever its length.
TC_HD TC_INLINE bool tip_ends_at_port(const FacePorts& fp, KnifeInFace& k, const SegmentsView& segs, float margin,
                                      bool port_on_border, bool reaches_border) {
    float lo = 0.0f, hi = 1.0f;
    for (int i = 0; i < 3; ++i) {
        const float d = k.ib[i] - fp.pb[i], need = margin - fp.pb[i];
        if (d > 0.0f) lo = maxf(lo, need / d);
        else if (d < 0.0f) hi = minf(hi, need / d);
        else if (need > 0.0f) hi = -1.0f;
    }
    // (at the end of a knife that goes on from a crack tip at its other end,
    // runs several edges long, or comes in over a boundary: a fresh crack of
    // one edge inside the cloth would not open, one from a boundary opens as
    // a notch)
    const bool other_end_at_tip = segs.long_stroke || (reaches_border && !port_on_border) ||
                                  ((k.tips & kFaceTipStart) ? segs.end_vertex != kNone : segs.start_vertex != kNone);
    // The port may be the tip: an edge CutPoint, or a node the knife passed
    // through (snapped) if the knife comes from no tip (a stroke going on from
    // a tip at a node would start off the knife there; and the vertex a knife
    // goes on from must stay a port, or the stroke would cut nothing). It is
    // where no point is far enough inside, or where the one that is lies
    // within kTipNearPort of the port.
    const bool fresh = segs.start_vertex == kNone && segs.end_vertex == kNone;
    // A snapped node may also be the tip where the knife's part in the face
    // lies within `margin` of it: so near, the next stroke starts off the
    // knife by less than a snap moves it, and a CutPoint pushed inwards
    // would leave a spur with a sliver beside it.
    const bool node_may_end = (fresh || !(lo <= hi)) && (fp.nodes & ~fp.forced) != 0u;
    const bool port_may_end = other_end_at_tip && (fp.cps != 0u || node_may_end);
    float gap2 = 0.0f;
    for (int i = 0; i < 3; ++i) gap2 += (k.ib[i] - fp.pb[i]) * (k.ib[i] - fp.pb[i]) * hi * hi;
    // A fresh stroke whose tip lies within segs.graze of the boundary node
    // that is its face's port (a stroke started a tenth of an edge beside a
    // crack, by a node of the crack's lip) ends there too, however small
    // the face: its CutPoint made a notch from the node to the tip, a
    // quarter of an edge long on a regular grid, in a stroke that otherwise
    // follows the crack.
    bool near_node = false;
    if (fp.nodes != 0u && fp.cps == 0u && segs.graze > 0.0f) {
        const vec3 tip = fp.P[0] * k.ib[0] + fp.P[1] * k.ib[1] + fp.P[2] * k.ib[2], d = tip - fp.P[bit_index3(fp.nodes)];
        near_node = dot(d, d) < segs.graze * segs.graze;
    }
    if (port_may_end && (!(lo <= hi) || ((fp.cps != 0u || fresh) && gap2 < kTipNearPort * kTipNearPort) ||
                         (fresh && port_on_border && near_node)))
        return true;
    // A fresh stroke that only grazes a boundary (it ends, or starts, within
    // kTipNearPort of where it crossed a border side or of a boundary node
    // it passed through, or on it) cuts nothing there: its CutPoint, so near
    // the boundary (or pushed inwards), would make slivers beside it. Cutting
    // nothing, the stroke is held and the next one goes on with it
    // (Cloth::cut), so a drag that enters a hair at a time still cuts, once
    // it is a quarter of a face in. (At a port inside the cloth the one-port
    // crack is kept: the crack a loop closes onto starts so.)
    if (fresh && !other_end_at_tip && port_on_border && (!(lo <= hi) || gap2 < kTipNearPort * kTipNearPort || near_node))
        return true;
    if (lo <= hi)
        for (int i = 0; i < 3; ++i) k.ib[i] = fp.pb[i] + (k.ib[i] - fp.pb[i]) * hi;
    return false;
}

// The face CutPoint's barycentric weights: the mean crossing of the knife
// (or, with none, between the ports and the centre), kept at least `margin`
// inside the face.
TC_HD TC_INLINE void face_cutpoint(const FacePorts& fp, const KnifeInFace& k, float margin, float fb[3]) {
    if (k.inner > 0) {
        for (int i = 0; i < 3; ++i) fb[i] = k.ib[i] / float(k.inner);
    } else {
        for (int i = 0; i < 3; ++i) fb[i] = 0.5f * fp.pb[i] / float(fp.count) + 0.5f / 3.0f;
    }
    float c[3], s = 0.0f;
    for (int i = 0; i < 3; ++i) {
        c[i] = maxf(fb[i] - margin, 0.0f);
        s += c[i];
    }
    for (int i = 0; i < 3; ++i) fb[i] = s > 0.0f ? margin + (1.0f - 3.0f * margin) * c[i] / s : 1.0f / 3.0f;
}

// The CutEdge of a face with two ports and no face CutPoint (cut_codes.h).
TC_HD TC_INLINE uint32_t two_port_code(uint32_t cps, uint32_t nodes) {
    if (popcount3(cps) == 2) return (1u + bit_index3((~cps) & 7u)) << 7;  // between the two CutPoints
    if (popcount3(cps) == 1) {
        const uint32_t k = bit_index3(cps), m = bit_index3(nodes);
        if (m == k) return (4u + k) << 7;  // edge-node CutEdge
        return (m == (k + 1) % 3 ? 1u : 2u) << (10 + 2 * k);  // along Ek from Nm to its CutPoint
    }
    return 3u << (10 + 2 * bit_index3((~nodes) & 7u));  // two nodes: the edge between them
}

// A turn of the knife this near (a fraction of the face's longest side) to
// one of the face's two ports is dropped: the cut runs straight from port to
// port. Kept, its face CutPoint and the port would be the ends of a short
// boundary edge, and the face beside that edge a sliver (the turns of a
// dragged or wavy knife left faces of 3 to 6 degrees). The boundary then
// leaves the knife by at most that distance, where the knife turns.
constexpr float kTurnNearPort = 0.1f;

// The port nearest the knife's mean point in the face (its local id: 0-2 a
// node, 3 + k the CutPoint of side k; 7 if none), and whether it lies within
// kTurnNearPort of the face's longest side.
TC_HD TC_INLINE bool turn_near_a_port(const FacePorts& fp, const KnifeInFace& k, uint32_t* nearest = nullptr) {
    const vec3 turn = fp.P[0] * k.ib[0] + fp.P[1] * k.ib[1] + fp.P[2] * k.ib[2];
    float longest2 = 0.0f, nearest2 = 1e30f;
    uint32_t id = 7;
    for (uint32_t m = 0; m < 3; ++m) {
        const vec3 side = fp.P[(m + 2) % 3] - fp.P[(m + 1) % 3];
        longest2 = maxf(longest2, dot(side, side));
        if ((fp.cps >> m) & 1u) {
            const vec3 d = turn - (fp.P[(m + 1) % 3] * fp.cp_t[m] + fp.P[(m + 2) % 3] * (1.0f - fp.cp_t[m]));
            if (dot(d, d) < nearest2) {
                nearest2 = dot(d, d);
                id = 3 + m;
            }
        }
        if ((fp.nodes >> m) & 1u) {
            const vec3 d = turn - fp.P[m];
            if (dot(d, d) < nearest2) {
                nearest2 = dot(d, d);
                id = m;
            }
        }
    }
    if (nearest) *nearest = id;
    return nearest2 < kTurnNearPort * kTurnNearPort * longest2;
}

// A knife that comes into a face through one of its corners and leaves
// through that corner again (both crossings snapped to the node), turning
// inside: cut, the face would get a slit from the node to a face CutPoint
// beside it and a sliver either side of the slit. Where the turn lies within
// this fraction of the face's longest side of the node, the face is not cut;
// the boundary then leaves the knife there by at most that distance, as a
// snapped crossing does (kSlideSnap).
constexpr float kSpurNearNode = 0.3f;

TC_HD TC_INLINE bool spur_near_its_node(const FacePorts& fp, const KnifeInFace& k) {
    if (fp.count != 1 || fp.cps != 0u || k.inner == 0 || k.tips) return false;
    const uint32_t m = bit_index3(fp.nodes);
    const vec3 turn = (fp.P[0] * k.ib[0] + fp.P[1] * k.ib[1] + fp.P[2] * k.ib[2]) * (1.0f / float(k.inner));
    float longest2 = 0.0f;
    for (uint32_t j = 0; j < 3; ++j) {
        const vec3 side = fp.P[(j + 2) % 3] - fp.P[(j + 1) % 3];
        longest2 = maxf(longest2, dot(side, side));
    }
    const vec3 d = turn - fp.P[m];
    return dot(d, d) < kSpurNearNode * kSpurNearNode * longest2;
}

// A tip face whose two ports lie on one of its sides, the knife's end within
// `margin` of that side, where tips_along_sides put the second port (tip_side:
// #E, its flags; may be null): the knife ran along the side from a node, so
// the side is cut from port to port. Returns the tip, the port nearer the
// knife's end (local id: 0-2 a node, 3 + s the CutPoint of side s), or 7 if
// the face is not such a face.
TC_HD TC_INLINE uint32_t tip_along_a_side(const FacePorts& fp, const KnifeInFace& k, float margin,
                                          const uint32_t* face_edge, const uint32_t* tip_side) {
    if (!tip_side || fp.count != 2 || k.inner != 1 || !k.tips) return 7;
    for (uint32_t s = 0; s < 3; ++s) {
        const uint32_t a = (s + 1) % 3, b = (s + 2) % 3;
        if (!tip_side[face_edge[s]] || !(k.ib[s] < margin)) continue;
        const bool na = (fp.nodes >> a) & 1u, nb = (fp.nodes >> b) & 1u;
        if (na && nb) return k.ib[a] >= k.ib[b] ? a : b;
        if (((fp.cps >> s) & 1u) && (na || nb)) return 3 + s;
    }
    return 7;
}

// True if a one-port tip face lies beside a boundary edge the knife runs
// along (along_face, from follow_boundaries; may be null) and its port is a
// node the knife was bent onto: the tip ends there, the knife cutting nothing
// in the face. tips_onto_border leaves such a tip where it is.
TC_HD TC_INLINE bool tip_beside_followed_boundary(const FacePorts& fp, const uint32_t* along_face, uint32_t f) {
    return along_face && along_face[f] && (fp.nodes & ~fp.forced) != 0u;
}

// *flag = 1 if the knife crosses a boundary edge or passes through a boundary
// node (edge statuses from edge_crossings, #V boundary flags); else as it was.
template <class Ex>
void knife_crosses_boundary(Ex& ex, const Topology& t, const uint32_t* status, const uint32_t* border_node,
                            uint32_t* flag) {
    const uint32_t* edges = t.edges.data();
    const uint32_t* edge_faces = t.edge_faces.data();
    ex.for_each(t.edge_count, [=] TC_HD(uint32_t e) {
        const uint32_t s = status[e];
        const bool on = s == kEdgeCutPoint ? edge_faces[2 * e + 1] == kNone
                        : s == kEdgeSnapLo ? border_node[edges[2 * e]] != 0u
                        : s == kEdgeSnapHi ? border_node[edges[2 * e + 1]] != 0u
                                           : false;
        if (on) atomic_or(flag, 1u);
    });
}

template <class Ex>
void face_cutinfo(Ex& ex, uint32_t F, const uint32_t* faces, const uint32_t* face_edges, const uint32_t* edges,
                  const uint32_t* edge_faces, const uint32_t* status, const float* param, const vec3* pos,
                  SegmentsView segs, float margin, const uint32_t* border_node, const uint32_t* knife_on_border,
                  const uint32_t* along_face, const uint32_t* tip_side, uint32_t* codes, float* bary) {
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        const uint32_t n[3] = {faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]};
        const FacePorts fp = face_ports(n, face_edges + 3 * f, edges, status, param, pos, segs);
        KnifeInFace k = knife_in_face(fp.P, segs);
        uint32_t code = fp.cps;
        float fb[3] = {0.0f, 0.0f, 0.0f};
        // the face's port lies on a border side (or is a node a crossing of
        // one snapped to), or is a node on a boundary (a stroke started a
        // hair beside a crack, where the last one turned back along it)
        auto port_on_border = [&]() {
            bool on = false;
            for (uint32_t j = 0; j < 3; ++j) {
                const uint32_t e = face_edges[3 * f + j];
                on |= edge_faces[2 * e + 1] == kNone && status[e] != kEdgeUncut;
                on |= ((fp.nodes >> j) & 1u) && border_node[n[j]];
            }
            return on;
        };
        if (fp.count == 1 && k.inner == 1 && k.tips &&
            (tip_beside_followed_boundary(fp, along_face, f) ||
             tip_ends_at_port(fp, k, segs, margin, port_on_border(), *knife_on_border != 0u))) {
            codes[f] = fp.cps | (fp.nodes << 4) | (k.tips << 2);  // the AtPort bits
            bary[3 * f] = bary[3 * f + 1] = bary[3 * f + 2] = 0.0f;
            return;
        }
        // A tip in a face of two ports: the knife came in through one and
        // ends inside (one knife point in the face), so the other port is
        // the crack's end, made for it: the crossing of a border side that
        // tips_onto_border.h took the knife through to (or the node it
        // snapped to), or a side the knife ended a hair short of. Near one of
        // the ports, the cut runs straight between them; else through the
        // face's CutPoint. A port on the cloth's border is the crack's tip
        // (the AtPort bits and kFaceTipPort): the CutPoint inside, or the
        // port the knife came in by, would lie inside the crack, and a stroke
        // going on from it would cut a second crack beside the first with a
        // crumb between them. Elsewhere a straight face's tip is the port
        // nearer the knife's end.
        uint32_t tip_port = 7;
        const bool two_port_tip = fp.count == 2 && k.inner == 1 && k.tips;
        const uint32_t side_tip = tip_along_a_side(fp, k, margin, face_edges + 3 * f, tip_side);
        const bool two_port_straight =
            fp.count == 2 && k.inner == 1 && (turn_near_a_port(fp, k, &tip_port) || side_tip < 7);
        if (side_tip < 7) {
            code |= (k.tips << 2) | ((1u + side_tip) << kFaceTipPortShift);
        } else if (two_port_tip) {
            const auto border_side = [&](uint32_t s) { return edge_faces[2 * face_edges[3 * f + s] + 1] == kNone; };
            const auto on_border = [&](uint32_t id) {
                return id >= 3 ? border_side(id - 3) : border_side((id + 1) % 3) || border_side((id + 2) % 3);
            };
            if (!(tip_port < 7 && on_border(tip_port))) {
                uint32_t border_port = 7;
                for (uint32_t m = 0; m < 3; ++m) {
                    if (((fp.cps >> m) & 1u) && on_border(3 + m)) border_port = 3 + m;
                    if (((fp.nodes >> m) & 1u) && on_border(m)) border_port = m;
                }
                if (border_port < 7 || !two_port_straight) tip_port = border_port;
            }
            if (tip_port < 7) code |= (k.tips << 2) | ((1u + tip_port) << kFaceTipPortShift);
        }
        const bool straight = two_port_straight || spur_near_its_node(fp, k);
        if (fp.count >= 1 && ((k.inner > 0 && !straight) || fp.count >= 3)) {
            code |= 8u | (fp.nodes << 4);
            face_cutpoint(fp, k, margin, fb);
            // a tip only where the knife ends in a face it entered once: where
            // it also left the face (ending on its border), the crack is through
            if (fp.count == 1) code |= k.tips;
        } else if (fp.count == 2) {
            code |= two_port_code(fp.cps, fp.nodes);
        }
        codes[f] = code;
        bary[3 * f] = fb[0];
        bary[3 * f + 1] = fb[1];
        bary[3 * f + 2] = fb[2];
    });
}

// One thread per edge: its cut bits (kEdgeCut*), lo -> hi, from its faces'
// votes. A boundary edge has nothing to separate and stays uncut.
template <class Ex>
void edge_cut_bits(Ex& ex, uint32_t E, const uint32_t* edges, const uint32_t* edge_faces, const uint32_t* faces,
                   const uint32_t* face_edges, const uint32_t* codes, uint32_t* bits) {
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        uint32_t b = 0;
        const uint32_t f1 = edge_faces[2 * e + 1];
        if (f1 != kNone) {
            const uint32_t lo = edges[2 * e];
            for (uint32_t s = 0; s < 2; ++s) {
                const uint32_t f = edge_faces[2 * e + s];
                for (uint32_t k = 0; k < 3; ++k) {
                    if (face_edges[3 * f + k] != e) continue;
                    const uint32_t v = FaceCode::votes(codes[f], k);
                    // vote bit 0 is the part at N(k+1)
                    const bool lo_first = faces[3 * f + (k + 1) % 3] == lo;
                    if (v & 1u) b |= lo_first ? kEdgeCutLoPart : kEdgeCutHiPart;
                    if (v & 2u) b |= lo_first ? kEdgeCutHiPart : kEdgeCutLoPart;
                }
            }
        }
        bits[e] = b;
    });
}

// What a cut (a knife's or the melt isoline's) does to each face and edge,
// from its edge crossings: the face codes and CutPoint weights (#F, #F by 3),
// then the edges' cut bits (#E), in the order both need. pos: the node
// positions the crossings were found on; border_or_null: the #V flags of
// boundary_vertices where the caller has them.
template <class Ex>
void codes_from_crossings(Ex& ex, const ClothState& st, const uint32_t* edge_status, const float* edge_t,
                          const vec3* pos, SegmentsView segs, float margin, const uint32_t* along_face,
                          const uint32_t* tip_side, uint32_t* code, float* face_bary, uint32_t* edge_bits,
                          const uint32_t* border_or_null = nullptr) {
    Array<uint32_t> own_border;
    if (!border_or_null) own_border = boundary_vertices(ex, st.topo, st.vertex_count);
    const uint32_t* border = border_or_null ? border_or_null : own_border.data();
    Array<uint32_t> on_border(ex.memory(), 1);
    on_border.set_zero();
    // (read only for a knife's crack tips: the melt isoline has none)
    if (segs.count > 0) knife_crosses_boundary(ex, st.topo, edge_status, border, on_border.data());
    face_cutinfo(ex, st.face_count, st.faces.data(), st.topo.face_edges.data(), st.topo.edges.data(),
                 st.topo.edge_faces.data(), edge_status, edge_t, pos, segs, margin, border, on_border.data(),
                 along_face, tip_side, code, face_bary);
    edge_cut_bits(ex, st.topo.edge_count, st.topo.edges.data(), st.topo.edge_faces.data(), st.faces.data(),
                  st.topo.face_edges.data(), code, edge_bits);
}

}  // namespace tc
