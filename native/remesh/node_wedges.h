// node_wedges.h - stage 4 of a cut: node mapping (paper 3.4). Around every
// refined vertex, its corners are glued across the sides that are not
// CutEdges; each connected group (a wedge) becomes one vertex of the final
// mesh. One thread per refined vertex walks only its own corners, so no
// atomics are needed and the result is deterministic.
//
// The first wedge of an old vertex (the one holding its lowest corner) keeps
// the old index, so hosts' vertex indices stay valid; every other wedge gets
// a new index after the old ones, placed by an exclusive prefix sum.
#pragma once

#include "core/topology.h"
#include "exec/atomics.h"
#include "remesh/refine_mesh.h"

namespace tc {

struct WedgeMap {
    uint32_t vertex_count = 0;   // of the final mesh
    uint32_t edge_count = 0;     // ... and its edges (for its connectivity: no count of its own)
    Array<uint32_t> faces;       // #F' by 3 final vertex ids
    Array<uint32_t> source;      // #V' refined vertex each final vertex copies
    Array<uint32_t> is_original; // #V' 1 for the first wedge of an old vertex
};

namespace wedge_detail {

// Per edge of the refined mesh: 1 if either of its faces marks its side as
// a CutEdge (RefinedMesh::side_cut), so that the edge separates.
template <class Ex>
void cut_edges(Ex& ex, const RefinedMesh& rm, const Topology& rt, uint32_t* edge_cut) {
    const uint32_t* face_edges = rt.face_edges.data();
    const uint32_t* edge_faces = rt.edge_faces.data();
    const uint32_t* side_cut = rm.side_cut.data();
    ex.for_each(rt.edge_count, [=] TC_HD(uint32_t e) {
        uint32_t cut = 0;
        for (uint32_t s = 0; s < 2; ++s) {
            const uint32_t f = edge_faces[2 * e + s];
            if (f == kNone) continue;
            for (uint32_t j = 0; j < 3; ++j)
                if (face_edges[3 * f + j] == e && ((side_cut[f] >> j) & 1u)) cut = 1;
        }
        edge_cut[e] = cut;
    });
}

// The fans label_wedges handles with a table of each corner's neighbours
// (the corners across its two sides), found once: a vertex's corners are
// then glued in sweeps of n steps instead of n^2. Larger fans (rare) scan.
constexpr uint32_t kWedgeFanMax = 24;

// cs: the n corners of one vertex (n <= kWedgeFanMax); label (out, by
// corner id): the lowest corner of each corner's wedge.
TC_HD TC_INLINE void label_small_fan(const uint32_t* cs, uint32_t n, const uint32_t* face_edges,
                                     const uint32_t* edge_faces, const uint32_t* edge_cut, uint32_t* label) {
    uint8_t nb[kWedgeFanMax][2];
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t c = cs[i], f = c / 3, k = c % 3;
        for (uint32_t s = 1; s <= 2; ++s) {
            nb[i][s - 1] = 0xffu;
            const uint32_t edge = face_edges[3 * f + (k + s) % 3];  // a side through this vertex
            if (edge_cut[edge]) continue;
            const uint32_t g = edge_faces[2 * edge] == f ? edge_faces[2 * edge + 1] : edge_faces[2 * edge];
            if (g == kNone) continue;
            for (uint32_t i2 = 0; i2 < n; ++i2)
                if (cs[i2] / 3 == g) nb[i][s - 1] = uint8_t(i2);  // a face holds a vertex once
        }
    }
    uint32_t lab[kWedgeFanMax];
    for (uint32_t i = 0; i < n; ++i) lab[i] = cs[i];
    for (bool changed = true; changed;) {
        changed = false;
        for (uint32_t i = 0; i < n; ++i)
            for (uint32_t s = 0; s < 2; ++s) {
                const uint32_t j = nb[i][s];
                if (j == 0xffu) continue;
                const uint32_t m = lab[i] < lab[j] ? lab[i] : lab[j];
                if (lab[i] != m || lab[j] != m) {
                    lab[i] = lab[j] = m;
                    changed = true;
                }
            }
    }
    for (uint32_t i = 0; i < n; ++i) label[cs[i]] = lab[i];
}

// The same for a fan of any size: min-label propagation over the corners,
// each finding its neighbours by a scan; a ring of n corners settles in at
// most n sweeps.
TC_HD TC_INLINE void label_fan_by_scans(const uint32_t* cs, uint32_t n, const uint32_t* face_edges,
                                        const uint32_t* edge_faces, const uint32_t* edge_cut, uint32_t* label) {
    for (uint32_t i = 0; i < n; ++i) label[cs[i]] = cs[i];
    for (bool changed = true; changed;) {
        changed = false;
        for (uint32_t i = 0; i < n; ++i) {
            const uint32_t c = cs[i], f = c / 3, k = c % 3;
            for (uint32_t s = 1; s <= 2; ++s) {
                const uint32_t edge = face_edges[3 * f + (k + s) % 3];  // a side through this vertex
                if (edge_cut[edge]) continue;
                const uint32_t g = edge_faces[2 * edge] == f ? edge_faces[2 * edge + 1] : edge_faces[2 * edge];
                if (g == kNone) continue;
                for (uint32_t i2 = 0; i2 < n; ++i2) {
                    const uint32_t c2 = cs[i2];
                    if (c2 / 3 != g) continue;
                    const uint32_t m = label[c] < label[c2] ? label[c] : label[c2];
                    if (label[c] != m || label[c2] != m) {
                        label[c] = m;
                        label[c2] = m;
                        changed = true;
                    }
                }
            }
        }
    }
}

// Per refined vertex: labels each of its corners with the lowest corner of
// its wedge (#C labels), and counts the new vertices it needs (#R + 1: one a
// wedge, less the one an old vertex keeps; the last entry 0).
template <class Ex>
void label_wedges(Ex& ex, uint32_t V, const RefinedMesh& rm, const Topology& rt, const uint32_t* edge_cut,
                  uint32_t* label, uint32_t* new_vertices) {
    const uint32_t R = rm.vertex_count;
    const uint32_t* off = rt.corner_offsets.data();
    const uint32_t* corners = rt.corners.data();
    const uint32_t* face_edges = rt.face_edges.data();
    const uint32_t* edge_faces = rt.edge_faces.data();
    ex.for_each(R + 1, [=] TC_HD(uint32_t r) {
        if (r == R) {
            new_vertices[r] = 0;
            return;
        }
        const uint32_t b = off[r], e = off[r + 1];
        if (e - b <= kWedgeFanMax)
            label_small_fan(corners + b, e - b, face_edges, edge_faces, edge_cut, label);
        else
            label_fan_by_scans(corners + b, e - b, face_edges, edge_faces, edge_cut, label);
        uint32_t w = 0;
        for (uint32_t i = b; i < e; ++i) w += label[corners[i]] == corners[i] ? 1u : 0u;
        new_vertices[r] = r < V ? (w > 0 ? w - 1 : 0) : w;
    });
}

// Adds to *split the refined edges of two faces that the wedges part: those
// whose faces' corners lie in different wedges at either end. Each becomes
// two edges of the final mesh; every other edge stays one.
template <class Ex>
void count_split_edges(Ex& ex, const RefinedMesh& rm, const Topology& rt, const uint32_t* label, uint32_t* split) {
    const uint32_t* faces = rm.faces.data();
    const uint32_t* edges = rt.edges.data();
    const uint32_t* edge_faces = rt.edge_faces.data();
    ex.for_each(rt.edge_count, [=] TC_HD(uint32_t e) {
        const uint32_t f = edge_faces[2 * e], g = edge_faces[2 * e + 1];
        if (g == kNone) return;
        bool parted = false;
        for (uint32_t end = 0; end < 2; ++end) {
            const uint32_t u = edges[2 * e + end];
            uint32_t cf = 3 * f, cg = 3 * g;
            while (faces[cf] != u && cf < 3 * f + 2) ++cf;
            while (faces[cg] != u && cg < 3 * g + 2) ++cg;
            parted = parted || label[cf] != label[cg];
        }
        if (parted) atomic_add(split, 1u);
    });
}

// Per refined vertex: the final id of each of its corners' wedge, and for
// each wedge the refined vertex it copies and whether it is the old vertex.
// first_new: the scanned counts of label_wedges.
template <class Ex>
void number_wedges(Ex& ex, uint32_t V, const RefinedMesh& rm, const Topology& rt, const uint32_t* label,
                   const uint32_t* first_new, WedgeMap& m) {
    const uint32_t* off = rt.corner_offsets.data();
    const uint32_t* corners = rt.corners.data();
    uint32_t* out = m.faces.data();
    uint32_t* src = m.source.data();
    uint32_t* orig = m.is_original.data();
    ex.for_each(rm.vertex_count, [=] TC_HD(uint32_t r) {
        const uint32_t b = off[r], e = off[r + 1];
        for (uint32_t i = b; i < e; ++i) {
            const uint32_t c = corners[i], head = label[c];
            uint32_t rank = 0;  // wedges are ranked by their lowest corner
            for (uint32_t i2 = b; i2 < e; ++i2) {
                const uint32_t c2 = corners[i2];
                if (label[c2] == c2 && c2 < head) ++rank;
            }
            uint32_t id;
            if (r < V && rank == 0)
                id = r;
            else
                id = V + first_new[r] + rank - (r < V ? 1u : 0u);
            out[c] = id;
            if (c == head) {
                src[id] = r;
                orig[id] = (r < V && rank == 0) ? 1u : 0u;
            }
        }
    });
}

}  // namespace wedge_detail

// tips (optional, 2 entries in the backend's memory): refined vertex ids,
// turned in place into the final id of their first wedge (kNone stays).
template <class Ex>
WedgeMap node_wedges(Ex& ex, uint32_t old_vertex_count, const RefinedMesh& rm, const Topology& rt,
                     uint32_t* tips = nullptr) {
    Memory& mem = ex.memory();
    const uint32_t V = old_vertex_count, R = rm.vertex_count, C = 3 * rm.face_count;
    Array<uint32_t> edge_cut(mem, rt.edge_count), label(mem, C), first_new(mem, R + 1);
    wedge_detail::cut_edges(ex, rm, rt, edge_cut.data());
    wedge_detail::label_wedges(ex, V, rm, rt, edge_cut.data(), label.data(), first_new.data());
    Array<uint32_t> split(mem, 1);
    split.set_zero();
    wedge_detail::count_split_edges(ex, rm, rt, label.data(), split.data());
    const uint32_t split_ticket = ex.read_later(split.data());  // comes back with the scan's total
    uint32_t* first = first_new.data();
    uint32_t added;
    try {
        added = ex.exclusive_scan(first, first, R + 1);
    } catch (...) {
        ex.drop(split_ticket);
        throw;
    }
    const uint32_t split_edges = ex.take(split_ticket);
    if (tips)
        ex.for_each(2, [=] TC_HD(uint32_t i) {
            const uint32_t r = tips[i];
            if (r != kNone) tips[i] = r < V ? r : V + first[r];
        });
    WedgeMap m;
    m.vertex_count = V + added;
    m.edge_count = rt.edge_count + split_edges;
    m.faces = Array<uint32_t>(mem, C);
    m.source = Array<uint32_t>(mem, m.vertex_count);
    m.is_original = Array<uint32_t>(mem, m.vertex_count);
    wedge_detail::number_wedges(ex, V, rm, rt, label.data(), first, m);
    return m;
}

}  // namespace tc
