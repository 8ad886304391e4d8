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

// New edge CutPoints, face CutPoints and sub-faces.
struct RefineTotals {
    uint32_t ecp, fcp, sub;
};

// attrs (optional): the vertex attributes to refine, in place of st's (a
// cut's snapped nodes, see snap_nodes.h). tips_out (optional, 2 entries in
// the backend's memory): the refined vertex of the face CutPoint where the
// knife starts and where it ends (the lowest where several faces hold one,
// kNone where none does). max_faces, max_vertices: the budget; a refinement
// past either throws Status::budget before anything is allocated.
template <class Ex>
RefinedMesh refine_mesh(Ex& ex, const ClothState& st, const CutInfo& ci, uint32_t* tips_out = nullptr,
                        const VertexAttributes* attrs = nullptr, uint32_t max_faces = kNone,
                        uint32_t max_vertices = kNone) {
    const VertexAttributes& va = attrs ? *attrs : st;
    Memory& mem = ex.memory();
    const uint32_t V = st.vertex_count, F = st.face_count, E = st.topo.edge_count;
    Array<uint32_t> ecp(mem, E + 1), fcp(mem, F + 1), nsub(mem, F + 1);
    uint32_t* ecp_i = ecp.data();
    uint32_t* fcp_i = fcp.data();
    uint32_t* sub_i = nsub.data();
    const uint32_t* est = ci.edge_status;
    const uint32_t* code = ci.face_code;
    ex.for_each(E + 1, [=] TC_HD(uint32_t e) { ecp_i[e] = (e < E && est[e] == kEdgeCutPoint) ? 1u : 0u; });
    ex.for_each(F + 1, [=] TC_HD(uint32_t f) {
        if (f == F) {
            fcp_i[f] = sub_i[f] = 0;
            return;
        }
        FaceSplit s;
        split_face(code[f], s);
        fcp_i[f] = FaceCode::face_cp(code[f]) ? 1u : 0u;
        sub_i[f] = s.count;
    });
    // the counts' last entries are 0, so each total lands in the scan's last
    // entry; the three come back in one read (one host sync, not three)
    ex.exclusive_scan_no_total(ecp_i, ecp_i, E + 1);
    ex.exclusive_scan_no_total(fcp_i, fcp_i, F + 1);
    ex.exclusive_scan_no_total(sub_i, sub_i, F + 1);
    Array<RefineTotals> totals(mem, 1);
    RefineTotals* tot = totals.data();
    ex.for_each(1, [=] TC_HD(uint32_t) { *tot = RefineTotals{ecp_i[E], fcp_i[F], sub_i[F]}; });
    const RefineTotals t = ex.read(tot);
    const uint32_t n_ecp = t.ecp, n_fcp = t.fcp, n_sub = t.sub;
    if (n_sub > max_faces)
        fail(Status::budget, "the cut would give the cloth " + std::to_string(n_sub) + " faces, past its max_faces (" +
                                  std::to_string(max_faces) + "); nothing was changed");
    if (uint64_t(V) + n_ecp + n_fcp > max_vertices)
        fail(Status::budget, "the cut would give the cloth " + std::to_string(uint64_t(V) + n_ecp + n_fcp) +
                                  " vertices, past its max_vertices (" + std::to_string(max_vertices) +
                                  "); nothing was changed");
    ex.stamp(kCutCounts);  // counts and scans done (phase timing, see cut_mesh)

    RefinedMesh r;
    const uint32_t R = V + n_ecp + n_fcp;
    r.vertex_count = R;
    r.face_count = n_sub;
    r.allocate(mem, R);
    r.faces = Array<uint32_t>(mem, 3 * size_t(n_sub));
    r.side_cut = Array<uint32_t>(mem, n_sub);
    r.copy_prefix_from(va, V);

    const VertexPointers to = r.pointers(), from = va.pointers();
    const uint32_t* edges = st.topo.edges.data();
    const uint32_t* faces = st.faces.data();
    const uint32_t* fe = st.topo.face_edges.data();
    const float* et = ci.edge_t;
    const float* fb = ci.face_bary;
    const uint32_t* ebits = ci.edge_bits;

    // new nodes: attributes interpolated along the edge or inside the face
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        if (est[e] != kEdgeCutPoint) return;
        const uint32_t i = V + ecp_i[e], a = edges[2 * e], b = edges[2 * e + 1];
        lerp_vertex(to, i, from, a, b, et[e]);
    });
    const uint32_t fcp_base = V + n_ecp;
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        if (!FaceCode::face_cp(code[f])) return;
        const uint32_t i = fcp_base + fcp_i[f];
        const uint32_t a = faces[3 * f], b = faces[3 * f + 1], c = faces[3 * f + 2];
        bary_vertex(to, i, from, a, b, c, fb[3 * f], fb[3 * f + 1], fb[3 * f + 2]);
    });
    if (tips_out) {
        ex.for_each(2, [=] TC_HD(uint32_t i) { tips_out[i] = kNone; });
        ex.for_each(F, [=] TC_HD(uint32_t f) {
            const uint32_t c = code[f];
            if (c & (kFaceTipStartAtPort | kFaceTipEndAtPort)) {
                // the tip is the face's one port: an edge CutPoint or a node
                uint32_t i = kNone;
                for (uint32_t k = 0; k < 3; ++k) {
                    if ((FaceCode::cp_mask(c) >> k) & 1u) i = V + ecp_i[fe[3 * f + k]];
                    if ((FaceCode::node_ports(c) >> k) & 1u) i = faces[3 * f + k];
                }
                if (c & kFaceTipStartAtPort) atomic_min(tips_out, i);
                if (c & kFaceTipEndAtPort) atomic_min(tips_out + 1, i);
                return;
            }
            if (!FaceCode::face_cp(c)) return;
            const uint32_t i = fcp_base + fcp_i[f];
            if (c & kFaceTipStart) atomic_min(tips_out, i);
            if (c & kFaceTipEnd) atomic_min(tips_out + 1, i);
        });
    }

    ex.stamp(kCutNodes);  // new nodes done

    // new faces: each face writes its pattern at its scanned offset
    uint32_t* sf = r.faces.data();
    uint32_t* scut = r.side_cut.data();
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        FaceSplit s;
        split_face(code[f], s);
        uint32_t ids[7];
        for (uint32_t k = 0; k < 3; ++k) {
            ids[k] = faces[3 * f + k];
            ids[3 + k] = V + ecp_i[fe[3 * f + k]];  // meaningful only where the edge has a CutPoint
        }
        ids[6] = fcp_base + fcp_i[f];
        for (uint32_t i = 0; i < s.count; ++i) {
            const uint32_t o = sub_i[f] + i;
            uint32_t m = s.cut[i];
            for (uint32_t j = 0; j < 3; ++j) {
                sf[3 * o + j] = ids[s.tri[i][j]];
                uint32_t k, part;
                if (!side_on_edge(s.tri[i][(j + 1) % 3], s.tri[i][(j + 2) % 3], k, part)) continue;
                const uint32_t e = fe[3 * f + k];
                const uint32_t bits = ebits[e];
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
            scut[o] = m;
        }
    });
    return r;
}

}  // namespace tc
