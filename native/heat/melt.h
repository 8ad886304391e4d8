// melt.h - melting: the cloth is cut along the isoline T = melt_temperature
// through its faces (the cut pipeline's refinement, fed with the isoline's
// edge crossings instead of a knife's) and the hot side is removed, so the
// melted hole has a smooth rim rather than a jagged one of whole triangles.
//
// When a melt is due is heat_pending.h's question.
//   melt         : isoline crossings (snapped, see kMeltSnap) -> face_cutinfo
//                  -> refine_mesh -> keep the faces whose centre is not hot ->
//                  keep_faces -> topology and constraints.
// Vertices that melt away are removed: the survivors keep their order, but
// indices above the first removed one shift down. The survivors are left at
// most at the melt temperature (the heat went into melting).
#pragma once

#include "core/cloth_state.h"
#include "core/params.h"
#include "remesh/cut_codes.h"
#include "remesh/face_cutinfo.h"
#include "remesh/keep_faces.h"
#include "remesh/refine_mesh.h"
#include "solver/build_constraints.h"
#include "topology/build_topology.h"

namespace tc {

// The isoline is drawn a hair above the melt temperature, so that the rim
// left at the melt temperature (and rounding around it) never melts again
// until heat really rises there.
TC_HD TC_INLINE float melt_isoline(float melt_temperature) {
    return melt_temperature + 1e-4f * maxf(1.0f, fabsf(melt_temperature));
}

// Where edge a-b crosses the isoline: status (kEdge*) and t from a.
TC_HD TC_INLINE uint32_t isoline_crossing(float ta, float tb, float tm, float snap, float& t) {
    t = 0.0f;
    if ((ta > tm) == (tb > tm)) return kEdgeUncut;
    t = minf(maxf((tm - ta) / (tb - ta), 0.0f), 1.0f);
    return t < snap ? kEdgeSnapLo : (t > 1.0f - snap ? kEdgeSnapHi : kEdgeCutPoint);
}

// Crossings of the isoline within this fraction of a node pass through the
// node. Coarser than a knife's default 0.1: each melt refines the rim, and
// measured on a 24 x 24 cloth melted for a second, 0.1 left 2.6 times the
// vertices it started with, 0.25 1.3 times, for a rim a quarter of an edge
// from the isoline at most.
constexpr float kMeltSnap = 0.25f;

template <class Ex>
ClothState melt(Ex& ex, const ClothState& st, const SolverParams& sp, const CutParams& cp) {
    Memory& mem = ex.memory();
    const uint32_t F = st.face_count, E = st.topo.edge_count;
    const float tm = melt_isoline(sp.melt_temperature), rim = sp.melt_temperature, snap = maxf(cp.snap, kMeltSnap);
    const float margin = cp.face_margin_used();

    Array<uint32_t> edge_status(mem, E), edge_bits(mem, E), code(mem, size_t(F) + 1);
    Array<float> edge_t(mem, E), face_bary(mem, 3 * size_t(F));
    uint32_t* status = edge_status.data();
    float* param = edge_t.data();
    const uint32_t* edges = st.topo.edges.data();
    const float* T = st.temperature.data();
    ex.for_each(E, [=] TC_HD(uint32_t e) {
        float t;
        status[e] = isoline_crossing(T[edges[2 * e]], T[edges[2 * e + 1]], tm, snap, t);
        param[e] = t;
    });
    codes_from_crossings(ex, st, status, param, st.rest.data(), SegmentsView{}, margin, nullptr,
                         nullptr, code.data(), face_bary.data(), edge_bits.data());
    const CutInfo ci{status, param, edge_bits.data(), code.data(), face_bary.data()};
    RefinedMesh rm = refine_mesh(ex, st, ci, refine_offsets(ex, st, ci), nullptr, nullptr, cp.face_limit(),
                                 cp.vertex_limit());

    Array<uint32_t> keep(mem, rm.face_count);
    uint32_t* kept = keep.data();
    const uint32_t* rf = rm.faces.data();
    const float* rT = rm.temperature.data();
    ex.for_each(rm.face_count, [=] TC_HD(uint32_t f) {
        const float c = (rT[rf[3 * f]] + rT[rf[3 * f + 1]] + rT[rf[3 * f + 2]]) * (1.0f / 3.0f);
        kept[f] = c > tm ? 0u : 1u;
    });
    ClothState out = keep_faces(ex, rm, rm.vertex_count, rf, rm.face_count, kept);
    // What is left is at most at the melt temperature: a node kept on the rim
    // a hair above it would otherwise make the isoline between it and its
    // neighbours (all within a hair of it) cross their edges anywhere.
    float* oT = out.temperature.data();
    ex.for_each(out.vertex_count, [=] TC_HD(uint32_t v) { oT[v] = minf(oT[v], rim); });
    out.topo = build_topology(ex, out.vertex_count, out.faces.data(), out.face_count, false);
    out.con = build_constraints(ex, out, sp);
    return out;
}

}  // namespace tc
