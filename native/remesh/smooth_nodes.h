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
// Pinned and pulled nodes, the knife's end vertices and crack tips stay. A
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

template <class Ex>
void smooth_nodes(Ex& ex, ClothState& s, uint32_t first_new, const uint32_t* moved, uint32_t moved_count,
                  uint32_t start_vertex, uint32_t end_vertex, const uint32_t* tips) {
    Memory& mem = ex.memory();
    const uint32_t V = s.vertex_count, F = s.face_count;
    Array<uint32_t> near_cut(mem, V), wins(mem, V);
    Array<float> worst(mem, V);     // the star's smallest angle (sin^2); 2 where the node stays
    Array<float> weight(mem, 3 * size_t(V));  // where it goes: weights of 3 vertices ...
    Array<uint32_t> from(mem, 3 * size_t(V)); // ... of its star (the node itself first)
    uint32_t* nc = near_cut.data();
    uint32_t* wn = wins.data();
    float* ws = worst.data();
    float* wt = weight.data();
    uint32_t* fr = from.data();
    const uint32_t* faces = s.faces.data();
    const uint32_t* off = s.topo.corner_offsets.data();
    const uint32_t* corners = s.topo.corners.data();
    const uint32_t* fe = s.topo.face_edges.data();
    const uint32_t* ef = s.topo.edge_faces.data();
    const uint32_t* edges = s.topo.edges.data();
    const uint32_t* pinned = s.pinned.data();
    const vec3* force = s.force.data();
    const VertexPointers sp = s.pointers();
    vec3 *X = s.rest.data(), *x = s.x.data();

    near_cut.set_zero();
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        bool near = false;
        for (uint32_t j = 0; j < 3; ++j) {
            const uint32_t v = faces[3 * f + j];
            near = near || v >= first_new || (v < moved_count && moved[v]) || v == start_vertex || v == end_vertex;
        }
        if (near)
            for (uint32_t j = 0; j < 3; ++j) nc[faces[3 * f + j]] = 1;  // the same value from every writer
    });

    for (int round = 0; round < kSmoothRounds; ++round) {
        // 1. where each node would go, and how bad its star is now
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            ws[v] = 2.0f;
            if (!nc[v] || pinned[v] || dot(force[v], force[v]) > 0.0f || v == start_vertex || v == end_vertex ||
                (tips && (v == tips[0] || v == tips[1])))
                return;
            const vec3 P = X[v];
            float s0 = 2.0f;
            vec3 mean{0, 0, 0};
            uint32_t nb = 0, bn[2] = {kNone, kNone};
            for (uint32_t i = off[v]; i < off[v + 1]; ++i) {
                const uint32_t f = corners[i] / 3, k = corners[i] % 3;
                const uint32_t a = faces[3 * f + (k + 1) % 3], b = faces[3 * f + (k + 2) % 3];
                s0 = fminf(s0, smallest_angle_sin2(P, X[a], X[b]));
                mean = mean + X[a] + X[b];
                for (uint32_t t = 1; t <= 2; ++t) {
                    const uint32_t e = fe[3 * f + (k + t) % 3];
                    if (ef[2 * e + 1] != kNone) continue;
                    if (nb < 2) bn[nb] = edges[2 * e] == v ? edges[2 * e + 1] : edges[2 * e];
                    ++nb;
                }
            }
            const uint32_t deg = off[v + 1] - off[v];
            if (deg == 0 || !(s0 < kSmoothBelowSin2)) return;
            mean = mean * (0.5f / float(deg));
            // candidates: weights over (v, a, b) of a star face, or along a
            // boundary edge (v, a)
            float best = s0 * 1.0001f, bw[3] = {1, 0, 0};
            uint32_t bf[3] = {v, v, v};
            bool found = false;
            auto try_point = [&](const float w[3], const uint32_t id[3]) {
                const vec3 Q = X[id[0]] * w[0] + X[id[1]] * w[1] + X[id[2]] * w[2];
                const vec3 q = x[id[0]] * w[0] + x[id[1]] * w[1] + x[id[2]] * w[2];
                float s1 = 2.0f;
                for (uint32_t i = off[v]; i < off[v + 1]; ++i) {
                    const uint32_t f = corners[i] / 3, k = corners[i] % 3;
                    const uint32_t a = faces[3 * f + (k + 1) % 3], b = faces[3 * f + (k + 2) % 3];
                    const vec3 n0 = cross(X[a] - P, X[b] - P), n1 = cross(X[a] - Q, X[b] - Q);
                    const vec3 m0 = cross(x[a] - x[v], x[b] - x[v]), m1 = cross(x[a] - q, x[b] - q);
                    if (!(dot(n0, n1) > 0.0f) || !(dot(m0, m1) > 0.0f)) return;
                    s1 = fminf(s1, smallest_angle_sin2(Q, X[a], X[b]));
                }
                if (s1 > best) {
                    best = s1;
                    found = true;
                    for (int j = 0; j < 3; ++j) {
                        bw[j] = w[j];
                        bf[j] = id[j];
                    }
                }
            };
            if (nb == 0) {
                // inner node: towards the middle of its neighbours, the whole
                // way or half, landing in the star face that holds the point
                const float steps[2] = {1.0f, 0.5f};
                for (float step : steps) {
                    const vec3 target = lerp(P, mean, step);
                    for (uint32_t i = off[v]; i < off[v + 1]; ++i) {
                        const uint32_t f = corners[i] / 3, k = corners[i] % 3;
                        const uint32_t id[3] = {v, faces[3 * f + (k + 1) % 3], faces[3 * f + (k + 2) % 3]};
                        // barycentric coordinates of the target projected on the face
                        const vec3 e1 = X[id[1]] - P, e2 = X[id[2]] - P, d = target - P;
                        const float a11 = dot(e1, e1), a12 = dot(e1, e2), a22 = dot(e2, e2);
                        const float b1 = dot(d, e1), b2 = dot(d, e2), det = a11 * a22 - a12 * a12;
                        if (!(det > 0.0f)) continue;
                        const float u = (b1 * a22 - b2 * a12) / det, w = (b2 * a11 - b1 * a12) / det;
                        if (!(u >= 0.0f && w >= 0.0f && u + w <= 1.0f)) continue;
                        const float wts[3] = {1.0f - u - w, u, w};
                        try_point(wts, id);
                        break;
                    }
                }
            } else if (nb == 2) {
                // boundary node: along a straight boundary only
                const vec3 du = X[bn[0]] - P, dw = X[bn[1]] - P, c = cross(du, dw);
                const float lu = dot(du, du), lw = dot(dw, dw);
                if (!(dot(du, dw) < 0.0f) || !(dot(c, c) <= 1e-10f * lu * lw)) return;
                const vec3 line = X[bn[1]] - X[bn[0]];
                const float L2 = dot(line, line);
                // where along the line (0 at bn[0], 1 at bn[1]): the middle of
                // the two, or the middle of all neighbours projected on it
                const float here = dot(P - X[bn[0]], line) / L2;
                const float cand[2] = {0.5f, clampf(dot(mean - X[bn[0]], line) / L2, 0.2f, 0.8f)};
                for (float at : cand) {
                    const bool to_w = at > here;
                    const float span = to_w ? 1.0f - here : here;
                    if (!(span > 0.0f)) continue;
                    const float d = (to_w ? at - here : here - at) / span;
                    const float wts[3] = {1.0f - d, d, 0.0f};
                    const uint32_t id[3] = {v, to_w ? bn[1] : bn[0], v};
                    try_point(wts, id);
                }
            }
            if (!found) return;
            ws[v] = s0;
            for (int j = 0; j < 3; ++j) {
                wt[3 * v + j] = bw[j];
                fr[3 * v + j] = bf[j];
            }
        });
        // 2. an independent set: no neighbour with a worse star also moves
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            wn[v] = 0;
            const float s0 = ws[v];
            if (!(s0 < 2.0f)) return;
            for (uint32_t i = off[v]; i < off[v + 1]; ++i) {
                const uint32_t f = corners[i] / 3;
                for (uint32_t j = 0; j < 3; ++j) {
                    const uint32_t u = faces[3 * f + j];
                    if (u != v && (ws[u] < s0 || (ws[u] == s0 && u < v))) return;
                }
            }
            wn[v] = 1;
        });
        // 3. the winners move; the vertices they read from are no winners
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            if (!wn[v]) return;
            const float w0 = wt[3 * v], w1 = wt[3 * v + 1], w2 = wt[3 * v + 2];
            const uint32_t a = fr[3 * v], b = fr[3 * v + 1], c = fr[3 * v + 2];
            move_vertex(sp, v, a, b, c, w0, w1, w2);
        });
    }
}

}  // namespace tc
