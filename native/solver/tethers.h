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
//   depend on thread order, in buckets of length: delta stepping), when the
//   pins change.
// repair_tethers: the same result after cuts and tears, from the paths
//   before them: only the paths the cut broke are found again.
// Each vertex keeps the lexicographically least (length, anchor, parent)
// over its neighbours, so the paths are unique and both give the same
// arrays bit for bit.
// In:  ClothState (rest, shrink, pinned, faces, corners). Out: #V anchor
//   vertex (kNone: untethered), #V path length, #V parent (the neighbour the
//   path comes through; the vertex itself at a pin).
#pragma once

#include <cstring>

#include "core/cloth_state.h"
#include "exec/atomics.h"
#include "exec/team_sync.h"

namespace tc {

struct Tethers {
    Array<uint32_t> anchor;  // #V nearest pinned vertex along the mesh, or kNone
    Array<float> length;     // #V that path's rest length
    Array<uint32_t> parent;  // #V the path's last step: the neighbour it comes from
};

namespace tethers_detail {

// Lengths are never negative, so their float bits order as they do: an
// atomic minimum of the bits is one of the lengths.
TC_HD TC_INLINE uint32_t length_bits(float l) {
    uint32_t b;
    std::memcpy(&b, &l, sizeof b);
    return b;
}
TC_HD TC_INLINE float bits_length(uint32_t b) {
    float l;
    std::memcpy(&l, &b, sizeof l);
    return l;
}


// Rest length of each face's edge from corner k to corners k + 1 and k + 2,
// as heat has shrunk it (the mean of its ends' factors): #F by 6; and the
// longest of them (its float bits, for relax's buckets).
struct CornerLengths {
    Array<float> length;
    Array<uint32_t> longest;
};
template <class Ex>
CornerLengths corner_lengths(Ex& ex, const ClothState& st) {
    CornerLengths c;
    c.length = Array<float>(ex.memory(), 6 * size_t(st.face_count));
    c.longest = Array<uint32_t>(ex.memory(), 1);
    c.longest.set_zero();
    const vec3* X = st.rest.data();
    const uint32_t* faces = st.faces.data();
    const float* S = st.shrink.data();
    float* cl = c.length.data();
    uint32_t* longest = c.longest.data();
    ex.for_each(st.face_count, [=] TC_HD(uint32_t f) {
        float m = 0.0f;
        for (uint32_t k = 0; k < 3; ++k)
            for (uint32_t j = 1; j < 3; ++j) {
                const uint32_t a = faces[3 * f + k], b = faces[3 * f + (k + j) % 3];
                const float l = length(X[b] - X[a]) * (0.5f * (S[a] + S[b]));
                cl[6 * f + 2 * k + (j - 1)] = l;
                m = maxf(m, l);
            }
        atomic_max(longest, length_bits(m));
    });
    return c;
}

// What one sweep of relax reads and writes, by value (passed to kernels).
struct RelaxView {
    const uint32_t *faces, *coff, *corners, *pinned;
    const float* corner_length;  // #F by 6: the rest length from each corner to the face's other two
    uint32_t *anchor, *parent;   // the tethers (Tethers::anchor, parent, length)
    float* length;
    uint32_t *new_anchor, *new_parent, *improved;  // per list entry
    float* new_length;
    uint32_t* listed;  // #V: on the next sweep's list already
    uint32_t* count;   // [0] this sweep's list length, [1] the next one's, [2] and [3] the deferred lists'
    // delta stepping (relax): an improved vertex lists its neighbours only
    // while its length is below the threshold, else it waits, once, on the
    // deferred list
    uint32_t* deferred_flag;  // #V: on the deferred list
    uint32_t* steps;          // [0] the threshold, [1] the least deferred length (float bits), [2] the bucket width
};

// List entry k of this sweep: the least (length, anchor, parent) over its
// neighbours' paths, one answer whatever the order; pinned vertices keep
// their own.
TC_HD TC_INLINE void relax_propose(const RelaxView& w, const uint32_t* list, uint32_t k) {
    if (k >= w.count[0]) return;
    const uint32_t v = list[k];
    w.listed[v] = 0u;  // listed once; it may be listed again for the next sweep
    uint32_t best_a = w.anchor[v], best_p = w.parent[v];
    float best_l = w.length[v];
    if (!w.pinned[v])
        for (uint32_t i = w.coff[v]; i < w.coff[v + 1]; ++i) {
            const uint32_t c = w.corners[i], f = c / 3, kk = c % 3;
            for (uint32_t j = 1; j < 3; ++j) {
                const uint32_t u = w.faces[3 * f + (kk + j) % 3], au = w.anchor[u];
                if (au == kNone) continue;
                const float l = w.length[u] + w.corner_length[6 * f + 2 * kk + (j - 1)];
                if (best_a == kNone || l < best_l || (l == best_l && (au < best_a || (au == best_a && u < best_p)))) {
                    best_a = au;
                    best_l = l;
                    best_p = u;
                }
            }
        }
    w.improved[k] = (best_a != w.anchor[v] || best_l != w.length[v] || best_p != w.parent[v]) ? 1u : 0u;
    w.new_anchor[k] = best_a;
    w.new_length[k] = best_l;
    w.new_parent[k] = best_p;
}

// ... its improvement written, after every entry has proposed (Jacobi).
TC_HD TC_INLINE void relax_apply(const RelaxView& w, const uint32_t* list, uint32_t k) {
    if (k >= w.count[0] || !w.improved[k]) return;
    const uint32_t v = list[k];
    w.anchor[v] = w.new_anchor[k];
    w.length[v] = w.new_length[k];
    w.parent[v] = w.new_parent[k];
}

// v's unpinned neighbours put on a list (of length *count) once.
TC_HD TC_INLINE void relax_list_neighbours_of(const RelaxView& w, uint32_t v, uint32_t* next, uint32_t* count) {
    for (uint32_t i = w.coff[v]; i < w.coff[v + 1]; ++i) {
        const uint32_t c = w.corners[i], f = c / 3, kk = c % 3;
        for (uint32_t j = 1; j < 3; ++j) {
            const uint32_t u = w.faces[3 * f + (kk + j) % 3];
            if (!w.pinned[u] && atomic_or(&w.listed[u], 1u) == 0u) next[atomic_add(count, 1u)] = u;
        }
    }
}

// v waits on the deferred list (once) until the threshold passes its length.
TC_HD TC_INLINE void relax_defer(const RelaxView& w, uint32_t v, uint32_t* deferred, uint32_t* count) {
    atomic_min(&w.steps[1], length_bits(w.length[v]));
    if (atomic_or(&w.deferred_flag[v], 1u) == 0u) deferred[atomic_add(count, 1u)] = v;
}

// ... and, if it improved, its neighbours listed for the next sweep, or it
// deferred.
TC_HD TC_INLINE void relax_list_neighbours(const RelaxView& w, const uint32_t* list, uint32_t* next, uint32_t* deferred,
                                           uint32_t k) {
    if (k >= w.count[0] || !w.improved[k]) return;
    const uint32_t v = list[k];
    if (!(w.length[v] > bits_length(w.steps[0])))  // (a NaN passes on: it must not wait forever)
        relax_list_neighbours_of(w, v, next, &w.count[1]);
    else
        relax_defer(w, v, deferred, &w.count[2]);
}

// One sweep of relax over list's entries k = t, t + n, ... of a team of n
// threads (the three passes, a barrier after each, then the lists' lengths
// moved on).
TC_HD TC_INLINE void relax_sweep(const RelaxView& w, const uint32_t* list, uint32_t* next, uint32_t* deferred,
                                 uint32_t t, uint32_t n, TeamSync sync) {
    const uint32_t m = w.count[0];
    for (uint32_t k = t; k < m; k += n) relax_propose(w, list, k);
    sync.wait();
    for (uint32_t k = t; k < m; k += n) relax_apply(w, list, k);
    sync.wait();
    for (uint32_t k = t; k < m; k += n) relax_list_neighbours(w, list, next, deferred, k);
    sync.wait();
    if (t == 0) {
        w.count[0] = w.count[1];
        w.count[1] = 0u;
    }
    sync.wait();
}

// When the list has emptied: the threshold raised to a bucket past the least
// deferred length, and the deferred vertices below it list their neighbours
// on the (empty) list; the others stay deferred, onto the other deferred list.
TC_HD TC_INLINE void relax_next_bucket(const RelaxView& w, uint32_t* list, const uint32_t* deferred,
                                       uint32_t* deferred_next, uint32_t t, uint32_t n, TeamSync sync) {
    if (t == 0) {
        w.steps[0] = length_bits(bits_length(w.steps[1]) + bits_length(w.steps[2]));
        w.steps[1] = 0x7f800000u;  // +inf
    }
    sync.wait();
    const float threshold = bits_length(w.steps[0]);
    const uint32_t m = w.count[2];
    for (uint32_t k = t; k < m; k += n) {
        const uint32_t v = deferred[k];
        if (!(w.length[v] > threshold)) {
            w.deferred_flag[v] = 0u;
            relax_list_neighbours_of(w, v, list, &w.count[0]);
        } else {
            atomic_min(&w.steps[1], length_bits(w.length[v]));
            deferred_next[atomic_add(&w.count[3], 1u)] = v;
        }
    }
    sync.wait();
    if (t == 0) {
        w.count[2] = w.count[3];
        w.count[3] = 0u;
    }
    sync.wait();
}

// The bucket's width in longest edges. Narrower buckets pass fewer lengths on
// but take more rounds (cloth_38298 cut across, 2 threads: 2 edges, 250
// rounds and 68k vertices listed, 8 ms; 4 edges, 208 and 75k, 10 ms; 8
// edges, 186 and 89k, 12 ms; one bucket, Bellman-Ford, 147 and 302k, 40 ms);
// a round of the GPU's one block costs its barriers whatever it holds. Both
// backends take the same width: a vertex keeps its own value where a
// neighbour's shorter path rounds to the same length, so the ties between two
// pins could depend on the order of the buckets.
constexpr float kBucketEdges = 4.0f;

// Sweeps from t (upper bounds, each realised by a path) until no vertex
// improves. Each sweep looks only at a worklist: the neighbours of the
// vertices the last sweep improved (the first looks at every vertex), so a
// repair costs what the cut broke, not the cloth's size. A sweep reads the
// old values and writes the new ones in a second pass (Jacobi), so that the
// list's order, which the atomics make, changes nothing.
//
// Delta stepping: an improved vertex lists its neighbours only if its length
// lies below a threshold, which rises by a bucket (kBucketEdges longest
// edges) past the least waiting length whenever the list empties. A vertex then
// passes its length on once or twice, not once for every shorter path that
// reaches it: Bellman-Ford alone visited each vertex 15 times on average
// where a cut across cloth_38298 re-routed half of it. The result is the
// same: the least (length, anchor, parent) of each vertex is one fixed
// point whatever the order of the sweeps.
//
// The first sweep runs over the whole grid; the rest, whose lists are a
// front of a few hundred vertices a sweep for as many sweeps as the longest
// new path has edges, run in one small team (exec/team_sync.h: one block on
// the GPU) that reads the list's length itself: no launch and no host sync
// a sweep (they were four launches a sweep and a sync every 16).
template <class Ex>
void relax(Ex& ex, const ClothState& st, const CornerLengths& corner, Tethers& t) {
    const float* cl = corner.length.data();
    Memory& mem = ex.memory();
    const uint32_t V = st.vertex_count;
    Array<uint32_t> list_a(mem, V), list_b(mem, V), listed(mem, V), counts(mem, 4), new_anchor(mem, V),
        new_parent(mem, V), improved(mem, V), deferred_a(mem, V), deferred_b(mem, V), deferred_flag(mem, V),
        steps(mem, 3);
    Array<float> new_length(mem, V);
    listed.set_zero();
    deferred_flag.set_zero();
    const RelaxView w{st.faces.data(),     st.topo.corner_offsets.data(), st.topo.corners.data(), st.pinned.data(),
                      cl,                  t.anchor.data(),               t.parent.data(),        t.length.data(),
                      new_anchor.data(),   new_parent.data(),             improved.data(),        new_length.data(),
                      listed.data(),       counts.data(),                 deferred_flag.data(),   steps.data()};
    uint32_t* list = list_a.data();
    uint32_t* next = list_b.data();
    uint32_t* deferred = deferred_a.data();
    uint32_t* deferred_next = deferred_b.data();
    {
        uint32_t* count = w.count;
        uint32_t* step = w.steps;
        const uint32_t* longest = corner.longest.data();
        const float width = kBucketEdges;
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            list[v] = v;
            if (v == 0) {
                for (uint32_t i = 0; i < 4; ++i) count[i] = i == 0 ? V : 0u;
                step[0] = 0u;           // a threshold of 0: the first sweep defers every improvement
                step[1] = 0x7f800000u;  // +inf
                step[2] = length_bits(width * bits_length(*longest));
            }
        });
    }
    ex.for_each(V, [=] TC_HD(uint32_t k) { relax_propose(w, list, k); });
    ex.for_each(V, [=] TC_HD(uint32_t k) { relax_apply(w, list, k); });
    ex.for_each(V, [=] TC_HD(uint32_t k) { relax_list_neighbours(w, list, next, deferred, k); });
    ex.run_small_team([=] TC_HD(uint32_t tid, uint32_t n, TeamSync sync) {
        if (tid == 0) {
            w.count[0] = w.count[1];
            w.count[1] = 0u;
        }
        sync.wait();
        uint32_t *cur = next, *nxt = list;  // the first sweep wrote next
        uint32_t *dcur = deferred, *dnxt = deferred_next;
        // each round sweeps a non-empty list or opens a bucket; a vertex
        // waits at most once (lengths only fall, the threshold only rises),
        // so there are at most V buckets, and the sweeps of a bucket end
        // within one more than the vertices it settles: the bound only
        // guards the loop
        for (uint32_t round = 0; round < 4u * V + 16u; ++round) {
            if (w.count[0] == 0u) {
                if (w.count[2] == 0u) break;
                relax_next_bucket(w, cur, dcur, dnxt, tid, n, sync);
                uint32_t* s = dcur;
                dcur = dnxt;
                dnxt = s;
                continue;
            }
            relax_sweep(w, cur, nxt, dcur, tid, n, sync);
            uint32_t* s = cur;
            cur = nxt;
            nxt = s;
        }
    });
}

inline Tethers allocate(Memory& mem, uint32_t V) {
    Tethers t;
    t.anchor = Array<uint32_t>(mem, V);
    t.length = Array<float>(mem, V);
    t.parent = Array<uint32_t>(mem, V);
    return t;
}

}  // namespace tethers_detail

template <class Ex>
Tethers build_tethers(Ex& ex, const ClothState& st) {
    const uint32_t V = st.vertex_count;
    Tethers t = tethers_detail::allocate(ex.memory(), V);
    if (V == 0) return t;
    const uint32_t* pinned = st.pinned.data();
    uint32_t* a0 = t.anchor.data();
    float* l0 = t.length.data();
    uint32_t* p0 = t.parent.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        a0[v] = pinned[v] ? v : kNone;
        l0[v] = 0.0f;
        p0[v] = pinned[v] ? v : kNone;
    });
    const tethers_detail::CornerLengths cl = tethers_detail::corner_lengths(ex, st);
    tethers_detail::relax(ex, st, cl, t);
    return t;
}

// After cuts and tears that kept the ids of the first old_count vertices
// (they append vertices, never renumber) and the pins: old are the tethers
// before them. A path whose last step is no longer an edge of the same
// length (cut, flipped, a node moved) is broken, and so is every path that
// runs through it (found by pointer jumping up the parents, log2 V rounds);
// the rest still exist unchanged, so they bound the new lengths from above
// and the sweeps only shorten them. Vertices whose paths broke start
// untethered and find their new path from their neighbours.
template <class Ex>
Tethers repair_tethers(Ex& ex, const ClothState& st, const Tethers& old, uint32_t old_count) {
    Memory& mem = ex.memory();
    const uint32_t V = st.vertex_count;
    Tethers t = tethers_detail::allocate(mem, V);
    if (V == 0) return t;
    const tethers_detail::CornerLengths cla = tethers_detail::corner_lengths(ex, st);
    const float* cl = cla.length.data();
    const uint32_t* faces = st.faces.data();
    const uint32_t* coff = st.topo.corner_offsets.data();
    const uint32_t* corners = st.topo.corners.data();
    const uint32_t* pinned = st.pinned.data();
    const uint32_t* oa = old.anchor.data();
    const float* ol = old.length.data();
    const uint32_t* op = old.parent.data();

    // broken[v]: v's own last step is gone; up[v]: the vertex the jump reaches
    Array<uint32_t> broken_a(mem, V), broken_b(mem, V), up_a(mem, V), up_b(mem, V);
    uint32_t* b0 = broken_a.data();
    uint32_t* u0 = up_a.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        if (v >= old_count) {  // a vertex the cut made: no path yet
            b0[v] = 1u;
            u0[v] = v;
            return;
        }
        const uint32_t p = op[v];
        u0[v] = (p == kNone || p == v) ? v : p;
        if (p == kNone || p == v) {
            b0[v] = 0u;  // untethered stays so (cuts never join pieces); pins stay roots
            return;
        }
        bool kept = false;
        for (uint32_t i = coff[v]; i < coff[v + 1] && !kept; ++i) {
            const uint32_t c = corners[i], f = c / 3, k = c % 3;
            for (uint32_t j = 1; j < 3; ++j)
                if (faces[3 * f + (k + j) % 3] == p && ol[p] + cl[6 * f + 2 * k + (j - 1)] == ol[v]) kept = true;
        }
        b0[v] = kept ? 0u : 1u;
    });
    uint32_t rounds = 1;
    while ((1ull << rounds) < uint64_t(old_count) + 1) ++rounds;
    uint32_t* bs[2] = {broken_a.data(), broken_b.data()};
    uint32_t* us[2] = {up_a.data(), up_b.data()};
    uint32_t cur = 0;
    for (uint32_t r = 0; r <= rounds; ++r) {
        const uint32_t* bin = bs[cur];
        const uint32_t* uin = us[cur];
        uint32_t* bout = bs[cur ^ 1u];
        uint32_t* uout = us[cur ^ 1u];
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            const uint32_t u = uin[v];
            bout[v] = bin[v] | bin[u];
            uout[v] = uin[u];
        });
        cur ^= 1u;
    }
    const uint32_t* broken = bs[cur];

    uint32_t* a0 = t.anchor.data();
    float* l0 = t.length.data();
    uint32_t* p0 = t.parent.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        const bool keep = v < old_count && !broken[v];
        a0[v] = keep ? oa[v] : (pinned[v] ? v : kNone);  // a pin's copy is a pin
        l0[v] = keep ? ol[v] : 0.0f;
        p0[v] = keep ? op[v] : (pinned[v] ? v : kNone);
    });
    // the first sweep looks everywhere: a flip may have made a shorter path
    tethers_detail::relax(ex, st, cla, t);
    return t;
}

}  // namespace tc
