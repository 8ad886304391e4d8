// smooth_nodes.h - the last stage of a cut, after the flips: nodes near what
// the cut made move to raise the smallest angle around them. Flips cannot mend
// a face whose short side joins two vertices the knife made close together
// (a crack tip a hair from the crossing before it, a crossing near a turn);
// moving one of them along the new boundary, or an inner node towards the
// middle of its neighbours, can.
//
// A move never changes the cloth's shape or its cut:
//  - an inner node moves inside its own star (every face around it keeps its
//    orientation), so the star's area, and every piece's, stays the same;
//  - a boundary node moves only along a straight boundary, between its two
//    boundary neighbours, so the boundary stays on the knife;
//  - the node lands on a point of the old surface, and every attribute (rest,
//    current position, velocity, uv, temperature, shrink) is interpolated
//    there from the face (or boundary edge) it lands in.
// Pinned and pulled nodes, the vertex the knife ends at and crack tips stay
// (the vertex it starts at, an old tip, is inside the crack now and moves
// like the crack's other vertices). A
// move is kept only if its star's smallest angle (in the rest shape) grows,
// so no face anywhere gets worse.
//
// Parallel and deterministic: an independent set a round (a node moves only
// if no neighbour that also would has a worse star, ties to the lower index),
// kSmoothRounds rounds.
//
// In:  ClothState (faces, topology, attributes; rewritten in place), which
//      vertices the cut made or moved (at or past first_new, moved[v]), the
//      knife's end vertices and the 2 crack tips the cut wrote (or null).
#pragma once

#include "core/cloth_state.h"
#include "core/math.h"

namespace tc {

constexpr int kSmoothRounds = 3;
// Stars whose smallest angle is at least this (sin^2 of 25 degrees) stay.
constexpr float kSmoothBelowSin2 = 0.1786f;

// What the smoothing of one node reads and writes, by value (passed to kernels).
struct SmoothView {
    const uint32_t *faces, *off, *corners, *face_edges, *edge_faces, *edges, *pinned;
    const vec3* force;
    const vec3 *X, *x;       // rest and current positions
    const uint32_t* tips;    // the cut's 2 crack tips, or null
    uint32_t start_vertex, end_vertex;
    const uint32_t* near_cut;  // #V
    float* worst;              // #V: the star's smallest angle (sin^2); 2 where the node stays
    float* weight;             // #V by 3: where it goes, weights of 3 vertices ...
    uint32_t* from;            // ... of its star (the node itself first)
    uint32_t* wins;            // #V: moves this round
};

// The best move found so far for a node: its star's smallest angle there, and
// the point as weights of three vertices.
struct SmoothMove {
    float best;
    float w[3] = {1, 0, 0};
    uint32_t id[3];
    bool found = false;
};

// Node v moved to the point w over id (rest and current positions alike): kept
// as m's best if every face of its star keeps its orientation in both shapes
// and the star's smallest angle grows past m.best.
TC_HD TC_INLINE void try_smooth_point(const SmoothView& q, uint32_t v, const float w[3], const uint32_t id[3],
                                      SmoothMove& m) {
    const vec3* X = q.X;
    const vec3* x = q.x;
    const vec3 P = X[v];
    const vec3 Q = X[id[0]] * w[0] + X[id[1]] * w[1] + X[id[2]] * w[2];
    const vec3 pq = x[id[0]] * w[0] + x[id[1]] * w[1] + x[id[2]] * w[2];
    float s1 = 2.0f;
    for (uint32_t i = q.off[v]; i < q.off[v + 1]; ++i) {
        const uint32_t f = q.corners[i] / 3, k = q.corners[i] % 3;
        const uint32_t a = q.faces[3 * f + (k + 1) % 3], b = q.faces[3 * f + (k + 2) % 3];
        const vec3 n0 = cross(X[a] - P, X[b] - P), n1 = cross(X[a] - Q, X[b] - Q);
        const vec3 m0 = cross(x[a] - x[v], x[b] - x[v]), m1 = cross(x[a] - pq, x[b] - pq);
        if (!(dot(n0, n1) > 0.0f) || !(dot(m0, m1) > 0.0f)) return;
        s1 = minf(s1, smallest_angle_sin2(Q, X[a], X[b]));
    }
    if (!(s1 > m.best)) return;
    m.best = s1;
    m.found = true;
    for (int j = 0; j < 3; ++j) {
        m.w[j] = w[j];
        m.id[j] = id[j];
    }
}

// An inner node: towards `goal`, the whole way, half or a quarter, landing in
// the star face that holds the point.
TC_HD TC_INLINE void try_inner_moves(const SmoothView& q, uint32_t v, vec3 goal, SmoothMove& m) {
    const vec3 P = q.X[v];
    const float steps[3] = {1.0f, 0.5f, 0.25f};
    for (float step : steps) {
        const vec3 target = lerp(P, goal, step);
        for (uint32_t i = q.off[v]; i < q.off[v + 1]; ++i) {
            const uint32_t f = q.corners[i] / 3, k = q.corners[i] % 3;
            const uint32_t id[3] = {v, q.faces[3 * f + (k + 1) % 3], q.faces[3 * f + (k + 2) % 3]};
            // barycentric coordinates of the target projected on the face
            const vec3 e1 = q.X[id[1]] - P, e2 = q.X[id[2]] - P, d = target - P;
            const float a11 = dot(e1, e1), a12 = dot(e1, e2), a22 = dot(e2, e2);
            const float b1 = dot(d, e1), b2 = dot(d, e2), det = a11 * a22 - a12 * a12;
            if (!(det > 0.0f)) continue;
            const float u = (b1 * a22 - b2 * a12) / det, w = (b2 * a11 - b1 * a12) / det;
            if (!(u >= 0.0f && w >= 0.0f && u + w <= 1.0f)) continue;
            const float wts[3] = {1.0f - u - w, u, w};
            try_smooth_point(q, v, wts, id, m);
            break;
        }
    }
}

// Where v would make its face with the side a-b equilateral (on v's side of
// it, in the face's plane): the goal that mends the star's worst face, where
// the middle of the neighbours lies too near v to (a vertex the knife made a
// hair away, the middle of the star on the other side).
TC_HD TC_INLINE vec3 equilateral_apex(vec3 P, vec3 A, vec3 B) {
    const vec3 ab = B - A, mid = (A + B) * 0.5f;
    const vec3 n = cross(ab, P - A);
    vec3 up = cross(n, ab);  // in the plane, towards P's side
    const float L = length(up);
    if (!(L > 0.0f)) return P;
    return mid + up * (0.8660254f * length(ab) / L);
}

// A boundary node between boundary neighbours bn[0], bn[1]: along the
// boundary only where it is straight, to the middle of the two or to the
// middle of all neighbours projected on it.
TC_HD TC_INLINE void try_boundary_moves(const SmoothView& q, uint32_t v, const uint32_t bn[2], vec3 mean,
                                        SmoothMove& m) {
    const vec3* X = q.X;
    const vec3 P = X[v];
    const vec3 du = X[bn[0]] - P, dw = X[bn[1]] - P, c = cross(du, dw);
    const float lu = dot(du, du), lw = dot(dw, dw);
    if (!(dot(du, dw) < 0.0f) || !(dot(c, c) <= 1e-8f * lu * lw)) return;  // straight to within 1e-4 rad (rounding of CutPoints)
    const vec3 line = X[bn[1]] - X[bn[0]];
    const float L2 = dot(line, line);
    // where along the line: 0 at bn[0], 1 at bn[1]
    const float here = dot(P - X[bn[0]], line) / L2;
    const float cand[2] = {0.5f, clampf(dot(mean - X[bn[0]], line) / L2, 0.2f, 0.8f)};
    for (float at : cand) {
        const bool to_w = at > here;
        const float span = to_w ? 1.0f - here : here;
        if (!(span > 0.0f)) continue;
        const float d = (to_w ? at - here : here - at) / span;
        const float wts[3] = {1.0f - d, d, 0.0f};
        const uint32_t id[3] = {v, to_w ? bn[1] : bn[0], v};
        try_smooth_point(q, v, wts, id, m);
    }
}

// Step 1 of a round: where node v would go, and how bad its star is now
// (q.worst[v] stays 2 where it does not move).
TC_HD TC_INLINE void plan_smooth_move(const SmoothView& q, uint32_t v) {
    q.worst[v] = 2.0f;
    if (!q.near_cut[v] || q.pinned[v] || dot(q.force[v], q.force[v]) > 0.0f ||
        v == q.end_vertex || (q.tips && (v == q.tips[0] || v == q.tips[1])))
        return;
    const vec3 P = q.X[v];
    float s0 = 2.0f;
    vec3 mean{0, 0, 0}, apex = P, nearest = P;
    float near2 = 3.4e38f, reach = 0.0f;
    uint32_t nb = 0, bn[2] = {kNone, kNone};
    for (uint32_t i = q.off[v]; i < q.off[v + 1]; ++i) {
        const uint32_t f = q.corners[i] / 3, k = q.corners[i] % 3;
        const uint32_t a = q.faces[3 * f + (k + 1) % 3], b = q.faces[3 * f + (k + 2) % 3];
        const float s = smallest_angle_sin2(P, q.X[a], q.X[b]);
        if (s < s0) {
            s0 = s;
            apex = equilateral_apex(P, q.X[a], q.X[b]);
        }
        const float la = dot(q.X[a] - P, q.X[a] - P);
        if (la < near2) {
            near2 = la;
            nearest = q.X[a];
        }
        reach += sqrtf(la);
        mean = mean + q.X[a] + q.X[b];
        for (uint32_t t = 1; t <= 2; ++t) {
            const uint32_t e = q.face_edges[3 * f + (k + t) % 3];
            if (q.edge_faces[2 * e + 1] != kNone) continue;
            if (nb < 2) bn[nb] = q.edges[2 * e] == v ? q.edges[2 * e + 1] : q.edges[2 * e];
            ++nb;
        }
    }
    const uint32_t deg = q.off[v + 1] - q.off[v];
    if (deg == 0 || !(s0 < kSmoothBelowSin2)) return;
    mean = mean * (0.5f / float(deg));
    SmoothMove m;
    m.best = s0 * 1.0001f;
    m.id[0] = m.id[1] = m.id[2] = v;
    if (nb == 0) {
        try_inner_moves(q, v, mean, m);
        try_inner_moves(q, v, apex, m);
        // away from a neighbour the cut made a hair from it (a crack tip beside
        // an old node), to the star's mean reach: what the two goals above
        // cannot do where that neighbour sits between the node and them
        const float d = sqrtf(near2), mean_reach = reach / float(deg);
        if (d > 0.0f && d < 0.5f * mean_reach) try_inner_moves(q, v, P + (P - nearest) * ((mean_reach - d) / d), m);
    }
    else if (nb == 2)
        try_boundary_moves(q, v, bn, mean, m);
    if (!m.found) return;
    q.worst[v] = s0;
    for (int j = 0; j < 3; ++j) {
        q.weight[3 * v + j] = m.w[j];
        q.from[3 * v + j] = m.id[j];
    }
}

// Step 2: an independent set, where no neighbour with a worse star (ties: the
// lower index) also moves.
TC_HD TC_INLINE void choose_smooth_winner(const SmoothView& q, uint32_t v) {
    q.wins[v] = 0;
    const float s0 = q.worst[v];
    if (!(s0 < 2.0f)) return;
    for (uint32_t i = q.off[v]; i < q.off[v + 1]; ++i) {
        const uint32_t f = q.corners[i] / 3;
        for (uint32_t j = 0; j < 3; ++j) {
            const uint32_t u = q.faces[3 * f + j];
            if (u != v && (q.worst[u] < s0 || (q.worst[u] == s0 && u < v))) return;
        }
    }
    q.wins[v] = 1;
}

template <class Ex>
void smooth_nodes(Ex& ex, ClothState& s, uint32_t first_new, const uint32_t* moved, uint32_t moved_count,
                  uint32_t start_vertex, uint32_t end_vertex, const uint32_t* tips) {
    Memory& mem = ex.memory();
    const uint32_t V = s.vertex_count, F = s.face_count;
    Array<uint32_t> near_cut(mem, V), wins(mem, V), from(mem, 3 * size_t(V));
    Array<float> worst(mem, V), weight(mem, 3 * size_t(V));
    const SmoothView q{s.faces.data(),   s.topo.corner_offsets.data(), s.topo.corners.data(), s.topo.face_edges.data(),
                       s.topo.edge_faces.data(), s.topo.edges.data(),  s.pinned.data(),       s.force.data(),
                       s.rest.data(),    s.x.data(),                   tips,                  start_vertex,
                       end_vertex,       near_cut.data(),              worst.data(),          weight.data(),
                       from.data(),      wins.data()};
    // the nodes of faces that touch what the cut made or moved
    const uint32_t* faces = q.faces;
    uint32_t* near = near_cut.data();
    near_cut.set_zero();
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        bool touches = false;
        for (uint32_t j = 0; j < 3; ++j) {
            const uint32_t v = faces[3 * f + j];
            touches = touches || v >= first_new || (v < moved_count && moved[v]) || v == start_vertex || v == end_vertex;
        }
        if (touches)
            for (uint32_t j = 0; j < 3; ++j) near[faces[3 * f + j]] = 1;  // the same value from every writer
    });
    const VertexPointers attrs = s.pointers();
    for (int round = 0; round < kSmoothRounds; ++round) {
        ex.for_each(V, [=] TC_HD(uint32_t v) { plan_smooth_move(q, v); });
        ex.for_each(V, [=] TC_HD(uint32_t v) { choose_smooth_winner(q, v); });
        // step 3: the winners move; the vertices they read from are no winners
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            if (!q.wins[v]) return;
            move_vertex(attrs, v, q.from[3 * v], q.from[3 * v + 1], q.from[3 * v + 2], q.weight[3 * v],
                        q.weight[3 * v + 1], q.weight[3 * v + 2]);
        });
    }
}

}  // namespace tc
