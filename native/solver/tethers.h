// tethers.h - long-range attachments: every vertex that a path over the cloth
// joins to a pinned vertex is tethered to the nearest one (along the rest
// mesh's edges) and may never be farther from that pin's target than the
// path's length times a scale. A hanging cloth then cannot stretch far under
// its weight at any resolution: the Jacobi iterations carry a pin's support
// only a ring of vertices per iteration, so a cloth of a few hundred
// vertices across would otherwise sag like rubber within a frame's
// iterations. Pieces cut off from every pin have no tether and fall freely.
//
// build_tethers: multi-source shortest paths (Bellman-Ford as Jacobi sweeps
//   over each vertex's corners, double-buffered, so the result does not
//   depend on thread order), redone when pins or the topology change.
// In:  ClothState (rest, pinned, faces, corners). Out: #V anchor vertex
//   (kNone: untethered), #V path length.
#pragma once

#include "core/cloth_state.h"

namespace tc {

struct Tethers {
    Array<uint32_t> anchor;  // #V nearest pinned vertex along the mesh, or kNone
    Array<float> length;     // #V that path's rest length
};

template <class Ex>
Tethers build_tethers(Ex& ex, const ClothState& st) {
    Memory& mem = ex.memory();
    const uint32_t V = st.vertex_count;
    Tethers t;
    t.anchor = Array<uint32_t>(mem, V);
    t.length = Array<float>(mem, V);
    if (V == 0) return t;
    Array<uint32_t> anchor_b(mem, V), changed_a(mem, V), changed_b(mem, V);
    Array<float> length_b(mem, V), corner_len(mem, 6 * size_t(st.face_count));
    const uint32_t* pinned = st.pinned.data();
    uint32_t* a0 = t.anchor.data();
    float* l0 = t.length.data();
    uint32_t* c0 = changed_a.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        a0[v] = pinned[v] ? v : kNone;
        l0[v] = 0.0f;
        c0[v] = pinned[v];  // the sources start the first wave
    });
    const vec3* X = st.rest.data();
    const uint32_t* faces = st.faces.data();
    const uint32_t* coff = st.topo.corner_offsets.data();
    const uint32_t* corners = st.topo.corners.data();
    // rest length of each face's edge from corner k to corners k+1 and k+2,
    // as heat has shrunk it (the mean of its ends' factors)
    float* cl = corner_len.data();
    const float* S = st.shrink.data();
    ex.for_each(st.face_count, [=] TC_HD(uint32_t f) {
        for (uint32_t k = 0; k < 3; ++k)
            for (uint32_t j = 1; j < 3; ++j) {
                const uint32_t a = faces[3 * f + k], b = faces[3 * f + (k + j) % 3];
                cl[6 * f + 2 * k + (j - 1)] = length(X[b] - X[a]) * (0.5f * (S[a] + S[b]));
            }
    });
    // Ping-pong between (anchor, length, changed) and the _b copies. A sweep
    // can only shorten paths, and a vertex none of whose neighbours changed
    // in the last sweep would find what it has: it is skipped. The wave ends
    // when a sweep changes nothing.
    uint32_t* as[2] = {t.anchor.data(), anchor_b.data()};
    float* ls[2] = {t.length.data(), length_b.data()};
    uint32_t* cs[2] = {changed_a.data(), changed_b.data()};
    uint32_t cur = 0;
    for (uint32_t sweep = 0; sweep < V + 1; ++sweep) {
        const uint32_t* ain = as[cur];
        const float* lin = ls[cur];
        const uint32_t* cin = cs[cur];
        uint32_t* aout = as[cur ^ 1u];
        float* lout = ls[cur ^ 1u];
        uint32_t* cout = cs[cur ^ 1u];
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            uint32_t best_a = ain[v];
            float best_l = lin[v];
            bool near_change = false;
            for (uint32_t i = coff[v]; i < coff[v + 1] && !near_change; ++i) {
                const uint32_t c = corners[i], f = c / 3, k = c % 3;
                near_change = cin[faces[3 * f + (k + 1) % 3]] | cin[faces[3 * f + (k + 2) % 3]];
            }
            if (near_change)
                for (uint32_t i = coff[v]; i < coff[v + 1]; ++i) {
                    const uint32_t c = corners[i], f = c / 3, k = c % 3;
                    for (uint32_t j = 1; j < 3; ++j) {
                        const uint32_t u = faces[3 * f + (k + j) % 3];
                        if (ain[u] == kNone) continue;
                        const float l = lin[u] + cl[6 * f + 2 * k + (j - 1)];
                        if (best_a == kNone || l < best_l) {
                            best_a = ain[u];
                            best_l = l;
                        }
                    }
                }
            cout[v] = (best_a != ain[v] || best_l != lin[v]) ? 1u : 0u;
            aout[v] = best_a;
            lout[v] = best_l;
        });
        cur ^= 1u;
        // on the CPU a check is a loop; on the GPU a host sync, so there
        // only every 16 sweeps (a wave runs hundreds on a large cloth)
        const bool check = !Ex::is_device || (sweep % 16u) == 15u || sweep == V;
        if (check && ex.reduce_max(cs[cur], V) == 0) break;
    }
    if (cur != 0) {
        t.anchor.copy_from(anchor_b, V);
        t.length.copy_from(length_b, V);
    }
    return t;
}

}  // namespace tc
