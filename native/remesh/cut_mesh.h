// cut_mesh.h - a cut from start to commit, the stages in order:
//   edge_crossings -> snap_nodes -> edge_crossings -> follow_boundaries ->
//   snap_beside_bent_nodes -> tips_onto_border -> tips_along_sides -> face_cutinfo ->
//   edge_cut_bits -> refine_mesh (counts, scans, new nodes, new faces) ->
//   build_topology of the refined mesh ->
//   node_wedges (node mapping) -> final attributes -> flip_edges -> topology ->
//   smooth_nodes -> constraint rebuild.
// Everything stays in the backend's memory; only counts come back to the host
// to size the next arrays. The input state is only read: the caller swaps in
// the result, so a failure anywhere (bad input, out of memory) changes nothing.
#pragma once

#include <cmath>

#include "core/cloth_state.h"
#include "core/gather_vertices.h"
#include "exec/stamps.h"
#include "remesh/cut_timings.h"
#include "remesh/edge_crossings.h"
#include "remesh/face_cutinfo.h"
#include "remesh/flip_edges.h"
#include "remesh/knife.h"
#include "remesh/node_wedges.h"
#include "remesh/refine_mesh.h"
#include "remesh/smooth_nodes.h"
#include "remesh/snap_nodes.h"
#include "remesh/tips_along_sides.h"
#include "remesh/tips_onto_border.h"
#include "solver/build_constraints.h"
#include "topology/build_topology.h"

namespace tc {

struct CutResult {
    uint32_t faces_cut = 0;
    // true if even the paper's way (no slides, no flips) would leave a face
    // of (near) zero rest area: the cut must not be made (state stays empty)
    bool degenerate = false;
    ClothState state;
    // #V' flags of the vertices the cut made or opened (a new vertex, or the
    // old id of a node that got copies): the pieces holding one are the
    // pieces the cut touched
    Array<uint32_t> touched;
};

// tips_out (optional, 2 entries in the backend's memory): written when the
// knife cut something, with the final vertices at the knife's start and end
// where those lie inside the cloth (kNone elsewhere, and at an end the knife
// was given as a vertex): the crack tips a later stroke goes on from.
// The inner segments (in the backend's memory at p, q, their boxes at
// boxes), the vertices the knife starts and ends at, with the knife's
// surface there, and the reach within which it runs along a boundary
// (kAlongBoundary mean edges).
inline SegmentsView knife_segments_view(const Knife& k, const InnerSegments& inner, const vec3* p, const vec3* q,
                                        const vec3* boxes, float mean_edge) {
    SegmentsView v;
    v.p = p;
    v.q = q;
    v.boxes = KnifeBoxes{boxes};
    v.graze = kAlongBoundary * mean_edge;
    v.count = static_cast<uint32_t>(inner.p.size());
    v.start_line = inner.start_line;
    v.end_line = inner.end_line;
    v.start_vertex = k.start_vertex;
    v.long_stroke = k.long_stroke;
    v.end_vertex = k.end_vertex;
    const uint32_t n = k.size();
    if (n >= 2) {
        auto mid = [&](uint32_t j) { return (k.a[j] + k.b[j]) * 0.5f; };
        v.start_way = mid(1) - mid(0);
        v.start_normal = cross(k.b[0] - k.a[0], v.start_way);
        v.end_way = mid(n - 2) - mid(n - 1);
        v.end_normal = cross(k.b[n - 1] - k.a[n - 1], v.end_way);
    }
    return v;
}

// *flag = 1 if a face's 2A / (|e1|^2 + |e2|^2) is below 1e-7 (creation's
// test); else it is left as it was.
template <class Ex>
void flag_degenerate_faces(Ex& ex, uint32_t F, const uint32_t* faces, const vec3* X, uint32_t* flag) {
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        const vec3 a = X[faces[3 * f]], e1 = X[faces[3 * f + 1]] - a, e2 = X[faces[3 * f + 2]] - a;
        if (!(length(cross(e1, e2)) > 1e-7f * (dot(e1, e1) + dot(e2, e2)))) atomic_or(flag, 1u);
    });
}

// The knife in the backend's memory, in one upload: ribbon a, ribbon b,
// inner segments p, q, and the boxes of the quads and of the segments
// (knife_boxes.h).
struct KnifeArrays {
    Array<vec3> packed;
    const vec3 *a, *b, *p, *q, *quad_boxes, *segment_boxes;
};
template <class Ex>
KnifeArrays upload_knife(Ex& ex, const Knife& knife, const InnerSegments& inner) {
    std::vector<vec3> packed(knife.a);
    packed.insert(packed.end(), knife.b.begin(), knife.b.end());
    packed.insert(packed.end(), inner.p.begin(), inner.p.end());
    packed.insert(packed.end(), inner.q.begin(), inner.q.end());
    const size_t quad_boxes = packed.size();
    const uint32_t quads = knife.size() ? knife.size() - 1 : 0u;
    append_knife_boxes(packed, quads, [&](uint32_t j, vec3& lo, vec3& hi) {
        lo = hi = knife.a[j];
        for (vec3 c : {knife.b[j], knife.a[j + 1], knife.b[j + 1]}) add_to_box(lo, hi, c);
    });
    const size_t segment_boxes = packed.size();
    append_knife_boxes(packed, static_cast<uint32_t>(inner.p.size()), [&](uint32_t i, vec3& lo, vec3& hi) {
        lo = hi = inner.p[i];
        add_to_box(lo, hi, inner.q[i]);
    });
    KnifeArrays k;
    k.packed = make_array(ex.memory(), packed);
    k.a = k.packed.data();
    k.b = k.a + knife.a.size();
    k.p = k.b + knife.b.size();
    k.q = k.p + inner.p.size();
    k.quad_boxes = k.a + quad_boxes;
    k.segment_boxes = k.a + segment_boxes;
    return k;
}

// Where the knife crosses the mesh: per edge the crossing's status and
// parameter (#E each), per face its code and barycentric CutPoint (#F + 1,
// #F by 3), per edge whether the cut runs along it (#E); and the nodes slid
// onto the knife (their attributes, and a #V flag of which moved); #V flags
// of the boundary nodes and of those among them that may not slide.
struct Crossings {
    Array<uint32_t> edge_status, edge_bits, face_code;
    Array<float> edge_t, face_bary;
    VertexAttributes snapped;
    Array<uint32_t> moved, border, border_corner;
    CutInfo info() const {
        return CutInfo{edge_status.data(), edge_t.data(), edge_bits.data(), face_code.data(), face_bary.data()};
    }
};

// Nodes near a crossing (within kSlideSnap of the edge, farther than a bend
// would reach: a CutPoint near a node makes thin faces) slide onto the knife
// rather than bend it; then the crossings again, on the slid nodes, with the
// bend's own threshold (below a hair's breadth a crossing must snap, or it
// would make a zero-length edge), and the face codes from them.
template <class Ex>
Crossings find_crossings(Ex& ex, const ClothState& st, const Knife& knife, const KnifeArrays& k,
                         const SegmentsView& segs, bool rest_space, const CutParams& cp, bool slide) {
    Memory& mem = ex.memory();
    const uint32_t F = st.face_count, E = st.topo.edge_count;
    const float snap = cp.snap_used();
    Crossings c;
    c.edge_status = Array<uint32_t>(mem, E);
    c.edge_bits = Array<uint32_t>(mem, E);
    c.face_code = Array<uint32_t>(mem, F + 1);
    c.edge_t = Array<float>(mem, E);
    c.face_bary = Array<float>(mem, 3 * size_t(F));
    const KnifeView view{k.a, k.b, knife.size(), knife.start_vertex, knife.end_vertex, KnifeBoxes{k.quad_boxes}};
    const vec3* pos = rest_space ? st.rest.data() : st.x.data();
    edge_crossings(ex, E, st.topo.edges.data(), pos, view, maxf(snap, kSlideSnap), c.edge_status.data(),
                   c.edge_t.data());
    snap_nodes(ex, st, c.edge_status.data(), c.edge_t.data(), segs, pos, c.snapped, c.moved, c.border, c.border_corner,
               slide);
    pos = rest_space ? c.snapped.rest.data() : c.snapped.x.data();
    edge_crossings(ex, E, st.topo.edges.data(), pos, view, snap, c.edge_status.data(), c.edge_t.data());
    Array<uint32_t> along_face(mem, F);
    along_face.set_zero();
    follow_boundaries(ex, st, c.moved.data(), c.edge_status.data(), c.edge_t.data(), pos, segs, cp.mean_edge,
                      along_face.data());
    snap_beside_bent_nodes(ex, st, c.moved.data(), c.border_corner.data(), c.edge_status.data(), c.edge_t.data(),
                           segs.start_vertex, segs.end_vertex);
    tips_onto_border(ex, st, pos, segs, 2.0f * cp.face_margin_used(), snap, along_face.data(), c.edge_status.data(),
                     c.edge_t.data());
    Array<uint32_t> tip_side(mem, E);
    tip_side.set_zero();
    tips_along_sides(ex, st, pos, segs, 0.5f * cp.face_margin_used(), c.edge_status.data(), c.edge_t.data(),
                     tip_side.data());
    ex.stamp(kCutCrossings);
    codes_from_crossings(ex, st, c.edge_status.data(), c.edge_t.data(), pos, segs, cp.face_margin_used(),
                         along_face.data(), tip_side.data(), c.face_code.data(), c.face_bary.data(), c.edge_bits.data(),
                         c.border.data());
    return c;
}

// The new state's vertices: each copies the refined vertex it came from; a
// pull force stays on the original vertex only, pins on every copy. The
// vertex budget has its last word here, where the opened nodes have copies.
template <class Ex>
void gather_new_vertices(Ex& ex, const RefinedMesh& rm, const WedgeMap& wm, const CutParams& cp, ClothState& out) {
    const uint32_t NV = wm.vertex_count;
    if (cp.max_vertices && NV > cp.max_vertices)
        fail(Status::budget, "the cut would give the cloth " + std::to_string(NV) + " vertices, past its max_vertices (" +
                                  std::to_string(cp.max_vertices) + "); nothing was changed");
    out.vertex_count = NV;
    out.face_count = rm.face_count;
    gather_vertices(ex, rm, wm.source.data(), NV, out);
    const uint32_t* original = wm.is_original.data();
    vec3* force = out.force.data();
    ex.for_each(NV, [=] TC_HD(uint32_t i) {
        if (!original[i]) force[i] = vec3{0.0f, 0.0f, 0.0f};
    });
}

// CutResult::touched from the wedges: every vertex past the old count, and
// the old id each of them copies.
template <class Ex>
Array<uint32_t> touched_vertices(Ex& ex, uint32_t V, const WedgeMap& wm) {
    const uint32_t NV = wm.vertex_count;
    Array<uint32_t> touched(ex.memory(), NV);
    touched.set_zero();
    uint32_t* t = touched.data();
    const uint32_t* source = wm.source.data();
    ex.for_each(NV - V, [=] TC_HD(uint32_t i) {
        t[V + i] = 1u;
        if (source[V + i] < V) t[source[V + i]] = 1u;  // the same value from every writer
    });
    return touched;
}

template <class Ex>
CutTimings cut_timings(Ex& ex, bool cut_something) {
    CutTimings tm;
    tm.crossings = ex.seconds(kCutBegin, kCutCrossings);
    tm.cutinfo = ex.seconds(kCutCrossings, kCutInfo);
    if (!cut_something) {
        tm.total = ex.seconds(kCutBegin, kCutCounts);
        return tm;
    }
    tm.counts_scans = ex.seconds(kCutInfo, kCutCounts);
    tm.new_nodes = ex.seconds(kCutCounts, kCutNodes);
    tm.new_faces = ex.seconds(kCutNodes, kCutRefined);
    tm.mapping = ex.seconds(kCutRefined, kCutWedges);  // refined topology and wedges
    tm.rebuild = ex.seconds(kCutWedges, kCutEnd);
    tm.total = ex.seconds(kCutBegin, kCutEnd);
    return tm;
}

template <class Ex>
CutResult cut_mesh(Ex& ex, const ClothState& st, const Knife& knife, bool rest_space, const CutParams& cp,
                   const SolverParams& sp, CutTimings& tm, uint32_t* tips_out = nullptr, bool slide = true) {
    const uint32_t V = st.vertex_count;
    CutResult res;
    ex.stamp(kCutBegin);
    const InnerSegments inner = knife_inner_segments(knife);
    const KnifeArrays k = upload_knife(ex, knife, inner);
    const SegmentsView segs = knife_segments_view(knife, inner, k.p, k.q, k.segment_boxes, cp.mean_edge);
    Crossings c = find_crossings(ex, st, knife, k, segs, rest_space, cp, slide);
    ex.stamp(kCutInfo);
    // the new sizes and the faces cut (the count a cut reports), in one read
    const RefineOffsets ro = refine_offsets(ex, st, c.info());
    const uint32_t faces_cut = ro.totals.cut;
    ex.stamp(kCutCounts);
    if (faces_cut == 0) {
        tm = cut_timings(ex, false);
        return res;  // the knife missed: nothing changes
    }

    // What is checked on the device and read with the last wait: [0] a face
    // of (near) zero rest area, [1] an edge count given to a connectivity
    // build that was wrong (build_topology's known_edges).
    Array<uint32_t> checks(ex.memory(), 2);
    checks.set_zero();
    uint32_t* count_wrong = checks.data() + 1;
    RefinedMesh rm = refine_mesh(ex, st, c.info(), ro, tips_out, &c.snapped, cp.face_limit(), cp.vertex_limit());
    ex.stamp(kCutRefined);
    Topology rt = build_topology(ex, rm.vertex_count, rm.faces.data(), rm.face_count, false,
                                 st.topo.edge_count + ro.totals.ecp + ro.totals.inner, count_wrong);
    ex.stamp(kCutRefinedTopology);
    WedgeMap wm = node_wedges(ex, V, rm, rt, tips_out);
    ex.stamp(kCutWedges);

    ClothState out;
    gather_new_vertices(ex, rm, wm, cp, out);
    const uint32_t NV = out.vertex_count;
    res.touched = touched_vertices(ex, V, wm);
    out.faces = std::move(wm.faces);
    const uint32_t edges = wm.edge_count;
    if (slide)
        flip_edges(ex, NV, out.face_count, out.faces.data(), out.rest.data(), V, c.moved.data(), V,
                   knife.start_vertex, knife.end_vertex, edges, count_wrong);
    ex.stamp(kCutGathered);
    // Should a face of (near) zero rest area, which creation would refuse,
    // come of slides or flips (seen once, where an earlier face was already
    // that thin), the cut is made again the paper's way: no slides, no flips.
    // If that still would, the cut is refused.
    // The checks' answers come back with the constraints' count (one wait
    // for all); a mesh that fails one is built on and then dropped. A wrong
    // edge count can only come of flips (two making one edge, where the rest
    // shape folds over itself): made again without them, like a thin face.
    flag_degenerate_faces(ex, out.face_count, out.faces.data(), out.rest.data(), checks.data());
    uint32_t tickets[2] = {kNone, kNone};
    try {
        out.topo = build_topology(ex, NV, out.faces.data(), out.face_count, false, edges, count_wrong);
        if (slide) smooth_nodes(ex, out, V, c.moved.data(), V, knife.start_vertex, knife.end_vertex, tips_out);
        tickets[0] = ex.read_later(checks.data());
        tickets[1] = ex.read_later(count_wrong);
        out.con = build_constraints(ex, out, sp);
    } catch (...) {
        for (uint32_t t : tickets)
            if (t != kNone) ex.drop(t);
        throw;
    }
    const bool thin = ex.take(tickets[0]) != 0, miscounted = ex.take(tickets[1]) != 0;
    if (thin || miscounted) {
        if (slide) return cut_mesh(ex, st, knife, rest_space, cp, sp, tm, tips_out, false);
        if (miscounted)
            fail(Status::internal, "a cut's connectivity had another edge count than its stages computed; nothing was cut");
        res.faces_cut = faces_cut;
        res.degenerate = true;
        return res;
    }
    ex.stamp(kCutEnd);
    tm = cut_timings(ex, true);
    res.faces_cut = faces_cut;
    res.state = std::move(out);
    return res;
}

}  // namespace tc
