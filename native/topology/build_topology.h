// build_topology.h - Topology from #F by 3 face indices over #V vertices.
//
// Deterministic and sort-free: corners are bucketed per vertex by counting
// (atomic counts, an exclusive scan for the offsets), then each vertex orders
// its own short list. Edges are numbered by a scan over per-vertex counts of
// unique neighbours with a larger index, which yields them sorted by (a, b)
// whatever the thread count or backend.
#pragma once

#include <string>

#include "core/math.h"
#include "core/topology.h"
#include "exec/atomics.h"

namespace tc {

namespace topo_detail {
TC_HD TC_INLINE void insertion_sort(uint32_t* a, uint32_t n) {
    for (uint32_t i = 1; i < n; ++i) {
        const uint32_t v = a[i];
        uint32_t j = i;
        while (j > 0 && a[j - 1] > v) {
            a[j] = a[j - 1];
            --j;
        }
        a[j] = v;
    }
}

// The #V + 1 corner offsets and each vertex's corners (in no order yet);
// cursor: #V + 1 scratch.
template <class Ex>
void list_corners(Ex& ex, uint32_t V, const uint32_t* faces, uint32_t C, Topology& t, Array<uint32_t>& cursor) {
    uint32_t* off = t.corner_offsets.data();
    uint32_t* cur = cursor.data();
    uint32_t* corners = t.corners.data();
    cursor.set_zero();
    ex.for_each(C, [=] TC_HD(uint32_t c) { atomic_add(&cur[faces[c]], 1u); });
    ex.exclusive_scan_no_total(cur, off, V + 1);  // cur[V] is 0, so off[V] = C
    t.corner_offsets.memory()->within(cur, off, (V + 1) * sizeof(uint32_t));
    ex.for_each(C, [=] TC_HD(uint32_t c) { corners[atomic_add(&cur[faces[c]], 1u)] = c; });
}

// Per vertex: orders its corners, and lists its larger neighbours (the edges
// it owns), sorted and unique, in its 2 * corners slots of candidates (the
// rest kNone); count: #V + 1, each vertex's edges (count[V] = 0).
template <class Ex>
void own_edges(Ex& ex, uint32_t V, const uint32_t* faces, Topology& t, uint32_t* candidates, uint32_t* count) {
    const uint32_t* off = t.corner_offsets.data();
    uint32_t* corners = t.corners.data();
    ex.for_each(V + 1, [=] TC_HD(uint32_t v) {
        if (v == V) {
            count[v] = 0;
            return;
        }
        const uint32_t b = off[v], e = off[v + 1];
        insertion_sort(corners + b, e - b);
        uint32_t n = 0;
        uint32_t* my = candidates + 2 * b;
        for (uint32_t i = b; i < e; ++i) {
            const uint32_t c = corners[i], f = c / 3, k = c % 3;
            const uint32_t w1 = faces[f * 3 + (k + 1) % 3], w2 = faces[f * 3 + (k + 2) % 3];
            if (w1 > v) my[n++] = w1;
            if (w2 > v) my[n++] = w2;
        }
        insertion_sort(my, n);
        uint32_t u = 0;
        for (uint32_t i = 0; i < n; ++i)
            if (i == 0 || my[i] != my[i - 1]) my[u++] = my[i];
        for (uint32_t i = u; i < n; ++i) my[i] = kNone;
        count[v] = u;
    });
}

// Per vertex, for each edge it owns (at edge_offsets[v]): the edge's ends, its
// (at most two) faces, and its id in the face_edges slot of each face that
// holds it (the slot of the face's third corner: only the edge's owner writes
// it); bad[v] counts its edges of more than two faces or of two faces that
// wind the same way.
template <class Ex>
void edges_and_faces(Ex& ex, uint32_t V, const uint32_t* faces, Topology& t, const uint32_t* candidates,
                     const uint32_t* edge_offsets, uint32_t* bad) {
    const uint32_t* off = t.corner_offsets.data();
    const uint32_t* corners = t.corners.data();
    uint32_t* edges = t.edges.data();
    uint32_t* edge_faces = t.edge_faces.data();
    uint32_t* fe = t.face_edges.data();
    const uint32_t E = t.edge_count;
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        const uint32_t b = off[v], e = off[v + 1];
        const uint32_t* my = candidates + 2 * b;
        const uint32_t n = edge_offsets[v + 1] - edge_offsets[v];
        uint32_t nbad = 0;
        for (uint32_t j = 0; j < n; ++j) {
            const uint32_t w = my[j], id = edge_offsets[v] + j;
            if (id >= E) break;  // a known count that was wrong (build_topology): no write past the arrays
            edges[2 * id] = v;
            edges[2 * id + 1] = w;
            uint32_t found = 0, f0 = kNone, f1 = kNone;
            int dir0 = 0, dir1 = 0;
            for (uint32_t i = b; i < e; ++i) {
                const uint32_t c = corners[i], f = c / 3, k = c % 3;
                const uint32_t nx = faces[f * 3 + (k + 1) % 3], pv = faces[f * 3 + (k + 2) % 3];
                if (nx != w && pv != w) continue;
                const int dir = (nx == w) ? 1 : -1;
                fe[3 * f + (nx == w ? (k + 2) % 3 : (k + 1) % 3)] = id;
                if (found == 0) {
                    f0 = f;
                    dir0 = dir;
                } else if (found == 1) {
                    f1 = f;
                    dir1 = dir;
                }
                ++found;
            }
            if (found > 2 || (found == 2 && dir0 == dir1)) ++nbad;
            edge_faces[2 * id] = f0;
            edge_faces[2 * id + 1] = f1;
        }
        bad[v] = nbad;
    });
}

}  // namespace topo_detail

// known_edges: the edge count where the caller knows it (faces that only
// flipped edges since the last build have as many), which saves the scan's
// host sync. A wrong one is caught: with count_mismatch (a word in the
// backend's memory) it is set to 1 there, for the caller to read with its
// next wait; without, the CPU backend throws Status::internal. Either way
// every index the topology holds stays in range.
template <class Ex>
Topology build_topology(Ex& ex, uint32_t vertex_count, const uint32_t* faces, uint32_t face_count,
                        bool count_bad_edges = true, uint32_t known_edges = kNone,
                        uint32_t* count_mismatch = nullptr) {
    Memory& mem = ex.memory();
    Topology t;
    t.vertex_count = vertex_count;
    t.face_count = face_count;
    const uint32_t V = vertex_count, C = face_count * 3;
    t.corner_offsets = Array<uint32_t>(mem, V + 1);
    t.corners = Array<uint32_t>(mem, C);
    t.face_edges = Array<uint32_t>(mem, C);
    Array<uint32_t> per_vertex(mem, V + 1);  // corner cursors, then edge counts, then bad-edge counts
    Array<uint32_t> candidates(mem, 2 * size_t(C));
    topo_detail::list_corners(ex, V, faces, C, t, per_vertex);
    topo_detail::own_edges(ex, V, faces, t, candidates.data(), per_vertex.data());
    Array<uint32_t> edge_offsets(mem, V + 1);
    if (known_edges == kNone) {
        t.edge_count = ex.exclusive_scan(per_vertex.data(), edge_offsets.data(), V + 1);
    } else {
        ex.exclusive_scan_no_total(per_vertex.data(), edge_offsets.data(), V + 1);
        t.edge_count = known_edges;
        if (count_mismatch) {
            const uint32_t* eo = edge_offsets.data();
            ex.for_each(1, [=] TC_HD(uint32_t) {
                if (eo[V] != known_edges) *count_mismatch = 1u;
            });
        } else if constexpr (!Ex::is_device) {  // host memory: the check costs no sync
            if (edge_offsets.data()[V] != known_edges)
                fail(Status::internal, "build_topology: the faces have " + std::to_string(edge_offsets.data()[V]) +
                                           " edges, not the " + std::to_string(known_edges) + " the caller gave");
        }
    }
    t.edges = Array<uint32_t>(mem, 2 * size_t(t.edge_count));
    t.edge_faces = Array<uint32_t>(mem, 2 * size_t(t.edge_count));
    if (known_edges != kNone) {  // what a wrong (larger) count leaves unwritten names vertex, face and edge 0
        t.edges.set_zero();
        t.edge_faces.set_zero();
        t.face_edges.set_zero();
    }
    topo_detail::edges_and_faces(ex, V, faces, t, candidates.data(), edge_offsets.data(), per_vertex.data());
    // a host sync: remeshes, valid by construction, skip it
    if (count_bad_edges) t.bad_edges = ex.reduce_sum(per_vertex.data(), V);
    return t;
}

}  // namespace tc
