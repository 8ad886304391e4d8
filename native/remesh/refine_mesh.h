// refine_mesh.h - stage 3 of a cut: the refined, still connected mesh. Every
// edge and face CutPoint becomes a vertex and every face is split by its
// pattern; exclusive prefix sums over per-element counts place each new vertex
// and face (paper 3.2, 3.3), so the order is the same on every backend.
//
// Refined vertex ids: the old #V nodes, then one per edge CutPoint in edge
// order, then one per face CutPoint in face order. Sub-faces follow their
// parent's order.
#pragma once

#include <string>

#include "core/cloth_state.h"
#include "core/error.h"
#include "exec/atomics.h"
#include "exec/stamps.h"
#include "remesh/face_split.h"

namespace tc {

struct RefinedMesh : VertexAttributes {
    uint32_t vertex_count = 0, face_count = 0;
    Array<uint32_t> faces;     // #F' by 3
    Array<uint32_t> side_cut;  // #F' 3-bit masks: side opposite corner j is a CutEdge
};

// Per-element inputs of the refinement (stage 1 and 2 outputs).
struct CutInfo {
    const uint32_t* edge_status;  // #E
    const float* edge_t;          // #E
    const uint32_t* edge_bits;    // #E
    const uint32_t* face_code;    // #F
    const float* face_bary;       // #F by 3
};

// New edge CutPoints, face CutPoints and sub-faces; the faces the knife cuts
// (an inner cut, or the knife along one of its edges): none, and there is
// nothing to refine.
// inner: the edges the splits add inside faces, so that the refined mesh
// has E + ecp + inner edges (its connectivity needs no count of its own).
struct RefineTotals {
    uint32_t ecp, fcp, sub, cut, inner;
};

// Where each edge's CutPoint, each face's CutPoint and each face's sub-faces
// go: exclusive scans of the counts (#E + 1, #F + 1, #F + 1), and the totals.
struct RefineOffsets {
    Array<uint32_t> edge_cp, face_cp, sub_faces;
    RefineTotals totals;
};

template <class Ex>
RefineOffsets refine_offsets(Ex& ex, const ClothState& st, const CutInfo& ci) {
    Memory& mem = ex.memory();
    const uint32_t F = st.face_count, E = st.topo.edge_count;
    RefineOffsets o;
    o.edge_cp = Array<uint32_t>(mem, E + 1);
    o.face_cp = Array<uint32_t>(mem, F + 1);
    o.sub_faces = Array<uint32_t>(mem, F + 1);
    uint32_t* edge_cp = o.edge_cp.data();
    uint32_t* face_cp = o.face_cp.data();
    uint32_t* sub_faces = o.sub_faces.data();
    const uint32_t* status = ci.edge_status;
    const uint32_t* code = ci.face_code;
    const uint32_t* along = ci.edge_bits;
    const uint32_t* face_edges = st.topo.face_edges.data();
    Array<uint32_t> sums(mem, 2);  // faces cut, edges inside faces
    sums.set_zero();
    uint32_t* cut = sums.data();
    ex.for_each(E + 1, [=] TC_HD(uint32_t e) { edge_cp[e] = (e < E && status[e] == kEdgeCutPoint) ? 1u : 0u; });
    ex.for_each(F + 1, [=] TC_HD(uint32_t f) {
        if (f == F) {
            face_cp[f] = sub_faces[f] = 0;
            return;
        }
        FaceSplit s;
        split_face(code[f], s);
        face_cp[f] = FaceCode::face_cp(code[f]) ? 1u : 0u;
        sub_faces[f] = s.count;
        const bool on_edge = along[face_edges[3 * f]] | along[face_edges[3 * f + 1]] | along[face_edges[3 * f + 2]];
        if (FaceCode::has_inner_cut(code[f]) || on_edge) atomic_add(cut, 1u);
        // s sub-faces tile the face, whose border has 3 + k vertices (k of
        // its edges have a CutPoint): 3s = 2 inner + (3 + k) edge sides
        if (s.count > 1) {
            uint32_t k = 0;
            for (uint32_t j = 0; j < 3; ++j) k += status[face_edges[3 * f + j]] == kEdgeCutPoint ? 1u : 0u;
            atomic_add(cut + 1, (3u * s.count - 3u - k) / 2u);
        }
    });
    // the counts' last entries are 0, so each total lands in the scan's last
    // entry; the three, with the faces cut and the inner edges, come back in
    // one read (one host sync, not five)
    ex.exclusive_scan_no_total(edge_cp, edge_cp, E + 1);
    ex.exclusive_scan_no_total(face_cp, face_cp, F + 1);
    ex.exclusive_scan_no_total(sub_faces, sub_faces, F + 1);
    Array<RefineTotals> totals(mem, 1);
    RefineTotals* tot = totals.data();
    ex.for_each(1, [=] TC_HD(uint32_t) { *tot = RefineTotals{edge_cp[E], face_cp[F], sub_faces[F], cut[0], cut[1]}; });
    o.totals = ex.read(tot);
    return o;
}

inline void check_refine_budget(uint32_t V, const RefineTotals& t, uint32_t max_faces, uint32_t max_vertices) {
    if (t.sub > max_faces)
        fail(Status::budget, "the cut would give the cloth " + std::to_string(t.sub) + " faces, past its max_faces (" +
                                  std::to_string(max_faces) + "); nothing was changed");
    if (uint64_t(V) + t.ecp + t.fcp > max_vertices)
        fail(Status::budget, "the cut would give the cloth " + std::to_string(uint64_t(V) + t.ecp + t.fcp) +
                                  " vertices, past its max_vertices (" + std::to_string(max_vertices) +
                                  "); nothing was changed");
}

// The new nodes' attributes, interpolated along their edge (edge CutPoints,
// after the V old vertices) or inside their face (face CutPoints, after those).
template <class Ex>
void refine_new_nodes(Ex& ex, const ClothState& st, const CutInfo& ci, const RefineOffsets& o,
                      const VertexAttributes& from_attrs, RefinedMesh& r) {
    const uint32_t V = st.vertex_count, F = st.face_count, E = st.topo.edge_count;
    const VertexPointers to = r.pointers(), from = from_attrs.pointers();
    const uint32_t* edges = st.topo.edges.data();
    const uint32_t* faces = st.faces.data();
    const uint32_t* status = ci.edge_status;
    const uint32_t* code = ci.face_code;
    const float* edge_t = ci.edge_t;
    const float* bary = ci.face_bary;
    const uint32_t* edge_cp = o.edge_cp.data();
    const uint32_t* face_cp = o.face_cp.data();
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        if (status[e] != kEdgeCutPoint) return;
        const uint32_t i = V + edge_cp[e], a = edges[2 * e], b = edges[2 * e + 1];
        lerp_vertex(to, i, from, a, b, edge_t[e]);
    });
    const uint32_t face_cp_base = V + o.totals.ecp;
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        if (!FaceCode::face_cp(code[f])) return;
        const uint32_t i = face_cp_base + face_cp[f];
        const uint32_t a = faces[3 * f], b = faces[3 * f + 1], c = faces[3 * f + 2];
        bary_vertex(to, i, from, a, b, c, bary[3 * f], bary[3 * f + 1], bary[3 * f + 2]);
    });
}

// tips_out (2 entries): the refined vertex at the knife's start and end
// (the lowest where several faces hold one, kNone where none does).
template <class Ex>
void refine_crack_tips(Ex& ex, const ClothState& st, const CutInfo& ci, const RefineOffsets& o, uint32_t* tips_out) {
    const uint32_t V = st.vertex_count;
    const uint32_t* faces = st.faces.data();
    const uint32_t* face_edges = st.topo.face_edges.data();
    const uint32_t* code = ci.face_code;
    const uint32_t* edge_cp = o.edge_cp.data();
    const uint32_t* face_cp = o.face_cp.data();
    const uint32_t face_cp_base = V + o.totals.ecp;
    ex.for_each(2, [=] TC_HD(uint32_t i) { tips_out[i] = kNone; });
    ex.for_each(st.face_count, [=] TC_HD(uint32_t f) {
        const uint32_t c = code[f];
        if (c & (kFaceTipStartAtPort | kFaceTipEndAtPort)) {
            // the tip is the face's one port (an edge CutPoint or a node), or
            // the one kFaceTipPort names
            uint32_t i = kNone;
            for (uint32_t k = 0; k < 3; ++k) {
                if ((FaceCode::cp_mask(c) >> k) & 1u) i = V + edge_cp[face_edges[3 * f + k]];
                if ((FaceCode::node_ports(c) >> k) & 1u) i = faces[3 * f + k];
            }
            const uint32_t named = (c & kFaceTipPort) >> kFaceTipPortShift;
            if (named >= 4) i = V + edge_cp[face_edges[3 * f + named - 4]];
            else if (named >= 1) i = faces[3 * f + named - 1];
            if (c & kFaceTipStartAtPort) atomic_min(tips_out, i);
            if (c & kFaceTipEndAtPort) atomic_min(tips_out + 1, i);
            return;
        }
        if (!FaceCode::face_cp(c)) return;
        const uint32_t i = face_cp_base + face_cp[f];
        if (c & kFaceTipStart) atomic_min(tips_out, i);
        if (c & kFaceTipEnd) atomic_min(tips_out + 1, i);
    });
}

// The new faces: each face writes its pattern at its scanned offset, with a
// bit per side that lies on the cut (RefinedMesh::side_cut).
template <class Ex>
void refine_new_faces(Ex& ex, const ClothState& st, const CutInfo& ci, const RefineOffsets& o, RefinedMesh& r) {
    const uint32_t V = st.vertex_count;
    const uint32_t* edges = st.topo.edges.data();
    const uint32_t* faces = st.faces.data();
    const uint32_t* face_edges = st.topo.face_edges.data();
    const uint32_t* code = ci.face_code;
    const uint32_t* edge_bits = ci.edge_bits;
    const uint32_t* edge_cp = o.edge_cp.data();
    const uint32_t* face_cp = o.face_cp.data();
    const uint32_t* sub_faces = o.sub_faces.data();
    const uint32_t face_cp_base = V + o.totals.ecp;
    uint32_t* out_faces = r.faces.data();
    uint32_t* side_cut = r.side_cut.data();
    ex.for_each(st.face_count, [=] TC_HD(uint32_t f) {
        FaceSplit s;
        split_face(code[f], s);
        uint32_t ids[7];
        for (uint32_t k = 0; k < 3; ++k) {
            ids[k] = faces[3 * f + k];
            ids[3 + k] = V + edge_cp[face_edges[3 * f + k]];  // meaningful only where the edge has a CutPoint
        }
        ids[6] = face_cp_base + face_cp[f];
        for (uint32_t i = 0; i < s.count; ++i) {
            const uint32_t out = sub_faces[f] + i;
            uint32_t m = s.cut[i];
            for (uint32_t j = 0; j < 3; ++j) {
                out_faces[3 * out + j] = ids[s.tri[i][j]];
                uint32_t k, part;
                if (!side_on_edge(s.tri[i][(j + 1) % 3], s.tri[i][(j + 2) % 3], k, part)) continue;
                const uint32_t e = face_edges[3 * f + k];
                const uint32_t bits = edge_bits[e];
                bool cut;
                if (part == 3u) {
                    cut = bits == 3u;
                } else {
                    const bool lo_first = faces[3 * f + (k + 1) % 3] == edges[2 * e];
                    const uint32_t want = (part == 1u) == lo_first ? kEdgeCutLoPart : kEdgeCutHiPart;
                    cut = (bits & want) != 0;
                }
                if (cut) m |= 1u << j;
            }
            side_cut[out] = m;
        }
    });
}

// attrs (optional): the vertex attributes to refine, in place of st's (a
// cut's snapped nodes, see snap_nodes.h). tips_out (optional, 2 entries in
// the backend's memory): see refine_crack_tips. max_faces, max_vertices: the
// budget; a refinement past either throws Status::budget before anything is
// allocated.
// o: refine_offsets(st, ci).
template <class Ex>
RefinedMesh refine_mesh(Ex& ex, const ClothState& st, const CutInfo& ci, const RefineOffsets& o,
                        uint32_t* tips_out = nullptr, const VertexAttributes* attrs = nullptr,
                        uint32_t max_faces = kNone, uint32_t max_vertices = kNone) {
    const VertexAttributes& va = attrs ? *attrs : st;
    Memory& mem = ex.memory();
    const uint32_t V = st.vertex_count;
    check_refine_budget(V, o.totals, max_faces, max_vertices);

    RefinedMesh r;
    const uint32_t R = V + o.totals.ecp + o.totals.fcp;
    r.vertex_count = R;
    r.face_count = o.totals.sub;
    r.allocate(mem, R);
    r.faces = Array<uint32_t>(mem, 3 * size_t(o.totals.sub));
    r.side_cut = Array<uint32_t>(mem, o.totals.sub);
    r.copy_prefix_from(va, V);
    refine_new_nodes(ex, st, ci, o, va, r);
    if (tips_out) refine_crack_tips(ex, st, ci, o, tips_out);
    ex.stamp(kCutNodes);  // new nodes done
    refine_new_faces(ex, st, ci, o, r);
    return r;
}

}  // namespace tc
