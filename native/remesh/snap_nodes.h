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
#include "remesh/cut_codes.h"
#include "remesh/face_cutinfo.h"

namespace tc {

// A node slides onto a crossing within this fraction of its edge, if no face
// around it loses half its smallest angle or drops below 15 degrees (or
// below its own smallest angle, where that was less).
constexpr float kSlideSnap = 0.3f;
TC_HD TC_INLINE float slide_keeps(float old_sin2) {
    const float sin2_15 = 0.067f;
    return fmaxf(0.25f * old_sin2, fminf(old_sin2, sin2_15));
}


// Rounds of the independent set: a node that lost to a neighbour may slide
// once that neighbour is on the knife.
constexpr int kSnapRounds = 3;

template <class Ex>
void snap_nodes(Ex& ex, const ClothState& st, const uint32_t* status, const float* param, SegmentsView segs,
                const vec3* pos, VertexAttributes& out, Array<uint32_t>& moves, bool slide = true) {
    const uint32_t start_vertex = segs.start_vertex, end_vertex = segs.end_vertex;
    Memory& mem = ex.memory();
    const uint32_t V = st.vertex_count;
    Array<float> want(mem, V);        // the fraction a node would slide (2: none)
    Array<uint32_t> along(mem, V);    // ... towards this vertex
    moves = Array<uint32_t>(mem, V);  // 1 once it slid
    Array<uint32_t> wins(mem, V);     // 1 if it slides this round
    Array<uint32_t> border(mem, V);   // 1 on a boundary
    float* wd = want.data();
    uint32_t* wa = along.data();
    uint32_t* mv = moves.data();
    uint32_t* wn = wins.data();
    uint32_t* bd = border.data();
    const uint32_t* off = st.topo.corner_offsets.data();
    const uint32_t* corners = st.topo.corners.data();
    const uint32_t* faces = st.faces.data();
    const uint32_t* fe = st.topo.face_edges.data();
    const uint32_t* ef = st.topo.edge_faces.data();
    const uint32_t* edges = st.topo.edges.data();
    const uint32_t* pinned = st.pinned.data();
    const vec3* X0 = st.rest.data();
    moves.set_zero();

    // the snapped attributes, updated round by round
    out.allocate(mem, V);
    out.copy_prefix_from(st, V);
    const VertexPointers op = out.pointers();
    vec3 *ox = out.x.data(), *orr = out.rest.data();

    // which nodes lie on a boundary, and may slide along it (straight there)
    Array<uint32_t> straight(mem, V);
    uint32_t* sb = straight.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) {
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
        bd[v] = nb ? 1u : 0u;
        const vec3 c = cross(bdir[0], bdir[1]);
        sb[v] = nb == 0 || (nb == 2 && dot(bdir[0], bdir[1]) < 0.0f &&
                            dot(c, c) <= 1e-8f * dot(bdir[0], bdir[0]) * dot(bdir[1], bdir[1]));
    });

    // nodes of a face the knife turns or ends in stay: two of them slid onto
    // the knife on either side of the turn would vote their edge beside it
    const uint32_t F = st.face_count;
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        const vec3 A = pos[faces[3 * f]], B = pos[faces[3 * f + 1]], C = pos[faces[3 * f + 2]];
        for (uint32_t i = 0; i < segs.count; ++i) {
            float t, u, w;
            if (!segment_triangle(segs.p[i], segs.q[i], A, B, C, t, u, w)) continue;
            for (uint32_t j = 0; j < 3; ++j) sb[faces[3 * f + j]] = 0;  // the same value from every writer
            return;
        }
    });

    for (int round = 0; round < (slide ? kSnapRounds : 0); ++round) {
        // 1. what each node would do: slide along its nearest crossing's
        // edge (not towards a node already on the knife)
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            float best = 2.0f;
            uint32_t to = kNone;
            if (!mv[v] && !pinned[v] && v != start_vertex && v != end_vertex && sb[v]) {
                for (uint32_t i = off[v]; i < off[v + 1]; ++i) {
                    const uint32_t f = corners[i] / 3, k = corners[i] % 3;
                    for (uint32_t s = 1; s <= 2; ++s) {
                        const uint32_t e = fe[3 * f + (k + s) % 3];
                        const bool lo = edges[2 * e] == v;
                        if (status[e] != (lo ? kEdgeSnapLo : kEdgeSnapHi)) continue;
                        if (bd[v] && ef[2 * e + 1] != kNone) continue;  // a border node stays on its border
                        const uint32_t o = lo ? edges[2 * e + 1] : edges[2 * e];
                        if (mv[o]) continue;
                        const float d = lo ? param[e] : 1.0f - param[e];
                        if (d < best || (d == best && o < to)) {
                            best = d;
                            to = o;
                        }
                    }
                }
            }
            wd[v] = best;
            wa[v] = to;
        });
        // 2. an independent set: no neighbour nearer its crossing also
        // wants to slide; and no face around the node degenerates
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            wn[v] = 0;
            const uint32_t to = wa[v];
            if (to == kNone) return;
            const float d = wd[v];
            for (uint32_t i = off[v]; i < off[v + 1]; ++i) {
                const uint32_t f = corners[i] / 3;
                for (uint32_t j = 0; j < 3; ++j) {
                    const uint32_t u = faces[3 * f + j];
                    if (u == v || wa[u] == kNone) continue;
                    if (wd[u] < d || (wd[u] == d && u < v)) return;
                }
            }
            wn[v] = 1;
        });
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            if (!wn[v]) return;
            const uint32_t to = wa[v];
            const float d = wd[v];
            const vec3 Xn = lerp(orr[v], orr[to], d), xn = lerp(ox[v], ox[to], d);
            for (uint32_t i = off[v]; i < off[v + 1]; ++i) {
                const uint32_t f = corners[i] / 3, k = corners[i] % 3;
                const uint32_t a = faces[3 * f + (k + 1) % 3], b = faces[3 * f + (k + 2) % 3];
                if (a == to || b == to) continue;  // shrinks along its side: stays a triangle
                const vec3 n0 = cross(orr[a] - orr[v], orr[b] - orr[v]), n1 = cross(orr[a] - Xn, orr[b] - Xn);
                const vec3 m0 = cross(ox[a] - ox[v], ox[b] - ox[v]), m1 = cross(ox[a] - xn, ox[b] - xn);
                if (!(dot(n0, n1) >= 0.2f * dot(n0, n0)) || !(dot(m0, m1) > 0.0f) ||
                    !(smallest_angle_sin2(Xn, orr[a], orr[b]) >= slide_keeps(smallest_angle_sin2(orr[v], orr[a], orr[b])))) {
                    wn[v] = 2;  // stays; only its own entry is written, and only 1 is read below
                    return;
                }
            }
        });
        // 3. the winners slide: their edge's far node is no winner, so every
        // read below sees values from before this pass
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            if (wn[v] != 1) return;
            const uint32_t o = wa[v];
            const float d = wd[v];
            slide_vertex(op, v, o, d);
            mv[v] = 1;
        });
    }
}

// After the crossings are found again on the snapped nodes. A crossing near
// a boundary node is not bent through it unless the knife meets the boundary
// there too. Bending a cut onto an earlier crack (or the border) where it
// does not cross it would pinch the cloth there and cut off a crumb; the
// crossing stays a CutPoint instead, if at least kBoundarySnap of its edge
// from the node (closer, a sliver would be worse than the pinch).
constexpr float kBoundarySnap = 0.01f;

// moved: #V from snap_nodes. An edge of a moved node meets the knife at that
// node (rounding may leave the node a hair off the knife's surface on
// either side), unless the knife also crosses it farther on.
template <class Ex>
void keep_off_boundaries(Ex& ex, const ClothState& st, const uint32_t* moved, uint32_t* status, const float* param) {
    const uint32_t V = st.vertex_count, E = st.topo.edge_count;
    Array<uint32_t> border(ex.memory(), V);  // 0 inside, 1 on a boundary, 2 if the knife meets it near the node
    uint32_t* bd = border.data();
    const uint32_t* off = st.topo.corner_offsets.data();
    const uint32_t* corners = st.topo.corners.data();
    const uint32_t* fe = st.topo.face_edges.data();
    const uint32_t* ef = st.topo.edge_faces.data();
    const uint32_t* edges = st.topo.edges.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        uint32_t on = 0, met = 0;
        for (uint32_t i = off[v]; i < off[v + 1]; ++i) {
            const uint32_t f = corners[i] / 3, k = corners[i] % 3;
            for (uint32_t s = 1; s <= 2; ++s) {
                const uint32_t e = fe[3 * f + (k + s) % 3];
                if (ef[2 * e + 1] != kNone) continue;
                on = 1;
                if (status[e] == (edges[2 * e] == v ? kEdgeSnapLo : kEdgeSnapHi)) met = 1;
            }
        }
        bd[v] = on + met;
    });
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        const uint32_t lo = edges[2 * e], hi = edges[2 * e + 1];
        if (moved[lo] || moved[hi]) {
            const uint32_t away = moved[lo] ? kEdgeSnapHi : kEdgeSnapLo;
            if (status[e] != away) status[e] = moved[lo] ? kEdgeSnapLo : kEdgeSnapHi;
            return;
        }
        if (ef[2 * e + 1] == kNone) return;
        const uint32_t st_e = status[e];
        const uint32_t node = st_e == kEdgeSnapLo ? edges[2 * e] : (st_e == kEdgeSnapHi ? edges[2 * e + 1] : kNone);
        const float t = param[e];
        if (node != kNone && bd[node] == 1u && t >= kBoundarySnap && t <= 1.0f - kBoundarySnap) status[e] = kEdgeCutPoint;
    });
}

}  // namespace tc
