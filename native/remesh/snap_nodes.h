// snap_nodes.h - stage 1b of a cut: snapping that keeps the cut on the knife.
// A crossing within `snap` of a node must not make a sliver. Bending the cut
// through the node (the paper's way) moves the new boundary off the knife by
// up to snap times the edge, and two bent paths can cross twice and cut out a
// crumb. Instead the node slides along that edge onto the crossing, in every
// attribute at once (rest, current position, velocity, uv, temperature,
// shrink: a point of the old surface), so the knife passes exactly through
// it. A node moves only if no neighbour that also wants to is nearer its
// crossing (an independent set, so the moves are exact and parallel), if it
// is not pinned, not a vertex the knife starts or ends at, and, on a border,
// only along a straight border; and only if every face around it keeps its
// orientation, a fifth of its area and half its smallest angle. Otherwise the
// cut bends through the node as before.
//
// In:  ClothState (topology, pinned, rest and current positions), #E edge
//      status and t from edge_crossings (kEdgeSnapLo/Hi mark the crossings
//      near a node), the vertices the knife starts and ends at.
// Out: the snapped vertex attributes (the crossings are then found again
//      on them: every edge of a moved node meets the knife at that node).
#pragma once

#include "core/cloth_state.h"
#include "exec/atomics.h"
#include "remesh/cut_codes.h"
#include "remesh/face_cutinfo.h"

namespace tc {

// A node slides onto a crossing within this fraction of its edge, if no face
// around it loses half its smallest angle or drops below 15 degrees (or
// below its own smallest angle, where that was less).
constexpr float kSlideSnap = 0.3f;
TC_HD TC_INLINE float slide_keeps(float old_sin2) {
    const float sin2_15 = 0.067f;
    return maxf(0.25f * old_sin2, minf(old_sin2, sin2_15));
}


// Rounds of the independent set: a node that lost to a neighbour may slide
// once that neighbour is on the knife.
constexpr int kSnapRounds = 3;

// What a round of snap_nodes reads and writes, by value (passed to kernels).
struct SnapView {
    const uint32_t *off, *corners, *faces, *face_edges, *edge_faces, *edges, *pinned;
    const uint32_t* status;  // #E from edge_crossings
    const float* param;      // #E
    uint32_t start_vertex, end_vertex;
    const uint32_t* may_slide;  // #V: not on a boundary, or on a straight one, and in no face the knife turns in
    const uint32_t* border;     // #V: on a boundary
    float* want;                // #V: the fraction a node would slide (2: none) ...
    uint32_t* along;            // ... towards this vertex
    uint32_t* wins;             // #V: 1 if it slides this round (2: it would, but a face says no)
    uint32_t* moved;            // #V: 1 once it slid
    const vec3 *rest, *x;       // the snapped attributes so far
};

// Per vertex: whether it lies on a boundary (border), whether it may slide
// (not on one, or on a straight stretch of it: may_slide), and whether it is
// a boundary node that may not (border_corner).
template <class Ex>
void snap_borders(Ex& ex, const ClothState& st, uint32_t* border, uint32_t* may_slide, uint32_t* border_corner) {
    const uint32_t* off = st.topo.corner_offsets.data();
    const uint32_t* corners = st.topo.corners.data();
    const uint32_t* fe = st.topo.face_edges.data();
    const uint32_t* ef = st.topo.edge_faces.data();
    const uint32_t* edges = st.topo.edges.data();
    const vec3* X0 = st.rest.data();
    ex.for_each(st.vertex_count, [=] TC_HD(uint32_t v) {
        uint32_t nb = 0;
        vec3 bdir[2] = {vec3{0, 0, 0}, vec3{0, 0, 0}};
        for (uint32_t i = off[v]; i < off[v + 1]; ++i) {
            const uint32_t f = corners[i] / 3, k = corners[i] % 3;
            for (uint32_t s = 1; s <= 2; ++s) {
                const uint32_t e = fe[3 * f + (k + s) % 3];
                if (ef[2 * e + 1] != kNone) continue;
                const bool lo = edges[2 * e] == v;
                if (nb < 2) bdir[nb] = X0[lo ? edges[2 * e + 1] : edges[2 * e]] - X0[v];
                ++nb;
            }
        }
        border[v] = nb ? 1u : 0u;
        const vec3 c = cross(bdir[0], bdir[1]);
        const bool slides = nb == 0 || (nb == 2 && dot(bdir[0], bdir[1]) < 0.0f &&
                                        dot(c, c) <= 1e-8f * dot(bdir[0], bdir[0]) * dot(bdir[1], bdir[1]));
        may_slide[v] = slides ? 1u : 0u;
        border_corner[v] = nb && !slides ? 1u : 0u;
    });
}

// Nodes of a face the knife turns or ends in stay: two of them slid onto the
// knife on either side of the turn would vote their edge beside it.
template <class Ex>
void hold_nodes_where_the_knife_turns(Ex& ex, const ClothState& st, const SegmentsView& segs, const vec3* pos,
                                      uint32_t* may_slide) {
    const uint32_t* faces = st.faces.data();
    ex.for_each(st.face_count, [=] TC_HD(uint32_t f) {
        const vec3 A = pos[faces[3 * f]], B = pos[faces[3 * f + 1]], C = pos[faces[3 * f + 2]];
        vec3 lo = A, hi = A;
        add_to_box(lo, hi, B);
        add_to_box(lo, hi, C);
        visit_knife_near(segs.boxes, segs.count, lo, hi, [&](uint32_t i) {
            float t, u, w;
            if (!segment_triangle(segs.p[i], segs.q[i], A, B, C, t, u, w)) return true;
            for (uint32_t j = 0; j < 3; ++j) may_slide[faces[3 * f + j]] = 0;  // the same value from every writer
            return false;
        });
    });
}

// Step 1 of a round: what node v would do, slide along its nearest
// crossing's edge (not towards a node already on the knife).
TC_HD TC_INLINE void want_slide(const SnapView& q, uint32_t v) {
    float best = 2.0f;
    uint32_t to = kNone;
    if (!q.moved[v] && !q.pinned[v] && v != q.start_vertex && v != q.end_vertex && q.may_slide[v]) {
        for (uint32_t i = q.off[v]; i < q.off[v + 1]; ++i) {
            const uint32_t f = q.corners[i] / 3, k = q.corners[i] % 3;
            for (uint32_t s = 1; s <= 2; ++s) {
                const uint32_t e = q.face_edges[3 * f + (k + s) % 3];
                const bool lo = q.edges[2 * e] == v;
                if (q.status[e] != (lo ? kEdgeSnapLo : kEdgeSnapHi)) continue;
                if (q.border[v] && q.edge_faces[2 * e + 1] != kNone) continue;  // a border node stays on its border
                const uint32_t o = lo ? q.edges[2 * e + 1] : q.edges[2 * e];
                if (q.moved[o]) continue;
                const float d = lo ? q.param[e] : 1.0f - q.param[e];
                if (d < best || (d == best && o < to)) {
                    best = d;
                    to = o;
                }
            }
        }
    }
    q.want[v] = best;
    q.along[v] = to;
}

// Step 2: an independent set, where no neighbour nearer its crossing also
// wants to slide.
TC_HD TC_INLINE void choose_slide_winner(const SnapView& q, uint32_t v) {
    q.wins[v] = 0;
    if (q.along[v] == kNone) return;
    const float d = q.want[v];
    for (uint32_t i = q.off[v]; i < q.off[v + 1]; ++i) {
        const uint32_t f = q.corners[i] / 3;
        for (uint32_t j = 0; j < 3; ++j) {
            const uint32_t u = q.faces[3 * f + j];
            if (u == v || q.along[u] == kNone) continue;
            if (q.want[u] < d || (q.want[u] == d && u < v)) return;
        }
    }
    q.wins[v] = 1;
}

// Step 2b: a winner stays (wins 2) if a face around it would flip, lose four
// fifths of its area or too much of its smallest angle (slide_keeps).
TC_HD TC_INLINE void veto_bad_slide(const SnapView& q, uint32_t v) {
    if (!q.wins[v]) return;
    const uint32_t to = q.along[v];
    const float d = q.want[v];
    const vec3* R = q.rest;
    const vec3* x = q.x;
    const vec3 Xn = lerp(R[v], R[to], d), xn = lerp(x[v], x[to], d);
    for (uint32_t i = q.off[v]; i < q.off[v + 1]; ++i) {
        const uint32_t f = q.corners[i] / 3, k = q.corners[i] % 3;
        const uint32_t a = q.faces[3 * f + (k + 1) % 3], b = q.faces[3 * f + (k + 2) % 3];
        if (a == to || b == to) continue;  // shrinks along its side: stays a triangle
        const vec3 n0 = cross(R[a] - R[v], R[b] - R[v]), n1 = cross(R[a] - Xn, R[b] - Xn);
        const vec3 m0 = cross(x[a] - x[v], x[b] - x[v]), m1 = cross(x[a] - xn, x[b] - xn);
        if (!(dot(n0, n1) >= 0.2f * dot(n0, n0)) || !(dot(m0, m1) > 0.0f) ||
            !(smallest_angle_sin2(Xn, R[a], R[b]) >= slide_keeps(smallest_angle_sin2(R[v], R[a], R[b])))) {
            q.wins[v] = 2;  // stays; only its own entry is written, and only 1 is read below
            return;
        }
    }
}

// border (out, #V): 1 for a node on a boundary (boundary_vertices), for
// the face codes; border_corner (out, #V): 1 for a node of a boundary that
// may not slide along it (a crack's tip, a corner), for
// snap_beside_bent_nodes.
template <class Ex>
void snap_nodes(Ex& ex, const ClothState& st, const uint32_t* status, const float* param, SegmentsView segs,
                const vec3* pos, VertexAttributes& out, Array<uint32_t>& moves, Array<uint32_t>& border,
                Array<uint32_t>& border_corner, bool slide = true) {
    Memory& mem = ex.memory();
    const uint32_t V = st.vertex_count;
    Array<float> want(mem, V);
    Array<uint32_t> along(mem, V), wins(mem, V), may_slide(mem, V);
    moves = Array<uint32_t>(mem, V);
    moves.set_zero();
    border = Array<uint32_t>(mem, V);
    border_corner = Array<uint32_t>(mem, V);
    // the snapped attributes, updated round by round
    out.allocate(mem, V);
    out.copy_prefix_from(st, V);
    snap_borders(ex, st, border.data(), may_slide.data(), border_corner.data());
    hold_nodes_where_the_knife_turns(ex, st, segs, pos, may_slide.data());
    const SnapView q{st.topo.corner_offsets.data(),
                     st.topo.corners.data(),
                     st.faces.data(),
                     st.topo.face_edges.data(),
                     st.topo.edge_faces.data(),
                     st.topo.edges.data(),
                     st.pinned.data(),
                     status,
                     param,
                     segs.start_vertex,
                     segs.end_vertex,
                     may_slide.data(),
                     border.data(),
                     want.data(),
                     along.data(),
                     wins.data(),
                     moves.data(),
                     out.rest.data(),
                     out.x.data()};
    const VertexPointers attrs = out.pointers();
    for (int round = 0; round < (slide ? kSnapRounds : 0); ++round) {
        ex.for_each(V, [=] TC_HD(uint32_t v) { want_slide(q, v); });
        ex.for_each(V, [=] TC_HD(uint32_t v) { choose_slide_winner(q, v); });
        ex.for_each(V, [=] TC_HD(uint32_t v) { veto_bad_slide(q, v); });
        // step 3: the winners slide; their edge's far node is no winner, so
        // every read sees values from before this pass
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            if (q.wins[v] != 1) return;
            slide_vertex(attrs, v, q.along[v], q.want[v]);
            q.moved[v] = 1;
        });
    }
}

// After the crossings are found again on the snapped nodes. A crossing near
// a node of a boundary (an earlier crack, or the border) bends through the
// node like any other, as a blade that wide would cut through to it: left a
// CutPoint a hair from the node, it made a face that thin beside the
// boundary (0.8 to 6 degrees for a knife passing a crack's tip).
//
// A knife runs along a boundary edge where it crosses the two other sides of
// the edge's face within kAlongBoundary of a scale (the cloth's mean edge,
// or the face's longest side if that is more) from the edge's line, or
// through the edge's ends; or crosses one of them so and either ends in the
// face that near the edge or comes in over the edge itself (closing on a
// crack by its tip at a shallow angle); and runs within 20 degrees of the
// edge between the two: a stroke turned back along the crack it just made,
// or drawn over an earlier crack or a tear. The cloth between knife and
// boundary is then a ribbon or a wedge too thin to mesh (cut, it gave 0.3
// degrees and crumbs, and most of the faces below 10 degrees in a soak of
// wandering strokes and tears), so those crossings bend onto the edge's
// nodes (one over the edge onto its nearer end), and so does every other
// crossing within kSlideSnap of them: the knife follows the boundary and
// cuts nothing new, the boundary within kAlongBoundary of that scale of it.
// A crack tip in such a face ends at its port (face_cutinfo).
constexpr float kAlongBoundary = 0.15f;
// ... and the knife there within this angle of the edge (sin^2 of 20 degrees).
constexpr float kAlongSin2 = 0.117f;

// moved: #V from snap_nodes. An edge of a moved node meets the knife at that
// node (rounding may leave the node a hair off the knife's surface on
// either side), unless the knife also crosses it farther on. pos: the
// positions the crossings were found on; segs: the knife's inner segments
// (where it ends in a face) and the vertices it starts and ends at (on the
// knife, as a snapped node); mean_edge: CutParams::mean_edge. along_face:
// #F, set to 1 for each face whose boundary edge the knife runs along (a
// crack tip there ends at its port: the knife cuts nothing in the face).
template <class Ex>
void follow_boundaries(Ex& ex, const ClothState& st, const uint32_t* moved, uint32_t* status, const float* param,
                       const vec3* pos, SegmentsView segs, float mean_edge, uint32_t* along_face) {
    const uint32_t start_vertex = segs.start_vertex, end_vertex = segs.end_vertex;
    const uint32_t V = st.vertex_count, E = st.topo.edge_count;
    Array<uint32_t> along(ex.memory(), V);  // #V: 1 where the knife runs along a boundary
    Array<uint32_t> onto(ex.memory(), E);   // #E: 1 (2) to bend a crossing onto the edge's lower (higher) node
    along.set_zero();
    onto.set_zero();
    uint32_t* al = along.data();
    uint32_t* on = onto.data();
    const uint32_t* fe = st.topo.face_edges.data();
    const uint32_t* ef = st.topo.edge_faces.data();
    const uint32_t* edges = st.topo.edges.data();
    const uint32_t* faces = st.faces.data();
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        if (ef[2 * e + 1] != kNone) return;
        const uint32_t f = ef[2 * e];
        uint32_t k = 0;  // the face's side e, opposite its corner k
        while (k < 2 && fe[3 * f + k] != e) ++k;
        const vec3 a = pos[edges[2 * e]], d = pos[edges[2 * e + 1]] - a;
        if (!(dot(d, d) > 0.0f)) return;
        vec3 P[3];
        for (uint32_t j = 0; j < 3; ++j) P[j] = pos[faces[3 * f + j]];
        float scale2 = mean_edge * mean_edge;
        for (uint32_t j = 0; j < 3; ++j) scale2 = maxf(scale2, dot(P[(j + 1) % 3] - P[j], P[(j + 1) % 3] - P[j]));
        const float reach2 = kAlongBoundary * kAlongBoundary * scale2;
        // |(p - a) x d|^2 = p's distance from the edge's line^2 * |d|^2
        auto near_edge = [&](vec3 p) {
            const vec3 c = cross(p - a, d);
            return dot(c, c) < reach2 * dot(d, d);
        };
        // where the knife meets each side: its crossing, or the side's end
        // at the edge where the knife passes through that; where it meets
        // one side not at all, it must end in the face
        vec3 q[2];
        int open = -1;
        for (uint32_t s = 1; s <= 2; ++s) {
            // side (k + s) % 3 joins corner k to the end of e at corner m
            const uint32_t m = (k + 3 - s) % 3, side = fe[3 * f + (k + s) % 3], end = faces[3 * f + m];
            const uint32_t lo = edges[2 * side], hi = edges[2 * side + 1], st_s = status[side];
            const bool from_end = (end == start_vertex && knife_enters_corner(P, m, segs.start_normal, segs.start_way)) ||
                                  (end == end_vertex && knife_enters_corner(P, m, segs.end_normal, segs.end_way));
            if (from_end || st_s == (lo == end ? kEdgeSnapLo : kEdgeSnapHi)) {
                q[s - 1] = pos[end];
            } else if (st_s == kEdgeCutPoint) {
                q[s - 1] = lerp(pos[lo], pos[hi], param[side]);
                if (!near_edge(q[s - 1])) return;
            } else if (st_s == kEdgeUncut && open < 0) {
                open = int(s - 1);
            } else {
                return;
            }
        }
        bool over_edge = false;  // the knife comes in over the edge itself
        if (open >= 0) {
            const KnifeInFace kf = knife_in_face(P, segs);
            if (kf.inner == 1 && kf.tips) {
                q[open] = P[0] * kf.ib[0] + P[1] * kf.ib[1] + P[2] * kf.ib[2];
                if (!near_edge(q[open])) return;
            } else if (status[e] == kEdgeCutPoint) {
                q[open] = lerp(a, a + d, param[e]);
                over_edge = true;
            } else if (status[e] == kEdgeSnapLo || status[e] == kEdgeSnapHi) {
                q[open] = pos[edges[2 * e + (status[e] == kEdgeSnapLo ? 0 : 1)]];  // ... through one of its ends
            } else {
                return;
            }
        }
        // and run along the edge, not across its line beside the face (a
        // knife crossing a crack by a short edge of it passes near both ends)
        const vec3 w = q[1] - q[0], c = cross(w, d);
        if (!(dot(w, w) > 0.0f) || !(dot(c, c) <= kAlongSin2 * dot(w, w) * dot(d, d))) return;
        al[edges[2 * e]] = 1u;  // the same value from every writer; read only by the pass below
        al[edges[2 * e + 1]] = 1u;
        along_face[f] = 1u;
        // the crossings found near the edge bend onto its ends, however far
        // along their sides (an OR of the two faces' choices: any order)
        for (uint32_t s = 1; s <= 2; ++s) {
            const uint32_t side = fe[3 * f + (k + s) % 3], end = faces[3 * f + (k + 3 - s) % 3];
            if (status[side] == kEdgeCutPoint) atomic_or(on + side, edges[2 * side] == end ? 1u : 2u);
        }
        if (over_edge) atomic_or(on + e, 3u);  // onto its nearer end
    });
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        const uint32_t lo = edges[2 * e], hi = edges[2 * e + 1];
        if (moved[lo] || moved[hi]) {
            const uint32_t away = moved[lo] ? kEdgeSnapHi : kEdgeSnapLo;
            if (status[e] != away) status[e] = moved[lo] ? kEdgeSnapLo : kEdgeSnapHi;
            return;
        }
        const uint32_t o = on[e];
        if (status[e] != kEdgeCutPoint || (ef[2 * e + 1] == kNone && o == 0u)) return;
        const float t = param[e];
        if (o == 3u) status[e] = t <= 0.5f ? kEdgeSnapLo : kEdgeSnapHi;
        else if (o == 1u || (o == 0u && al[lo] && t < kSlideSnap)) status[e] = kEdgeSnapLo;
        else if (o == 2u || (o == 0u && al[hi] && t > 1.0f - kSlideSnap)) status[e] = kEdgeSnapHi;
    });
}

// A node the cut bends through (a crossing snapped to it, the node not slid:
// on a boundary, held in the face the knife ends or turns in, pinned, or
// vetoed) takes the crossings of its other edges that lie within kSlideSnap
// of it too: the knife passes a hair from the node, and a CutPoint at a
// tenth of the edge beside the bent path made a boundary edge that short and
// a sliver beside it (the knife ending past a held node: 5.9 degrees on a
// grid in 7 strokes). So does a node of a boundary that may not slide along
// it (a crack's tip, a corner; not the knife's own end vertices): a knife
// passing a crack's tip by a tenth of an edge, across the crack's lips or
// beyond them, cuts through to the tip (it left 6.8 to 9.3 degrees on a
// jittered grid), as a blade that wide would. The boundary strays from the
// knife no farther than such a node, within kSlideSnap of its edge.
// border_corner: #V, from snap_nodes.
template <class Ex>
void snap_beside_bent_nodes(Ex& ex, const ClothState& st, const uint32_t* moved, const uint32_t* border_corner,
                            uint32_t* status, const float* param, uint32_t start_vertex, uint32_t end_vertex) {
    const uint32_t V = st.vertex_count, E = st.topo.edge_count;
    Array<uint32_t> bent(ex.memory(), V);
    uint32_t* b = bent.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        b[v] = border_corner[v] && !moved[v] && v != start_vertex && v != end_vertex;
    });
    const uint32_t* edges = st.topo.edges.data();
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        // the same value from every writer
        if (status[e] == kEdgeSnapLo && !moved[edges[2 * e]]) b[edges[2 * e]] = 1;
        if (status[e] == kEdgeSnapHi && !moved[edges[2 * e + 1]]) b[edges[2 * e + 1]] = 1;
    });
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        if (status[e] != kEdgeCutPoint) return;
        const float t = param[e];
        const bool lo = b[edges[2 * e]] && t < kSlideSnap, hi = b[edges[2 * e + 1]] && t > 1.0f - kSlideSnap;
        if (lo && hi) status[e] = t <= 0.5f ? kEdgeSnapLo : kEdgeSnapHi;
        else if (lo) status[e] = kEdgeSnapLo;
        else if (hi) status[e] = kEdgeSnapHi;
    });
}

}  // namespace tc
