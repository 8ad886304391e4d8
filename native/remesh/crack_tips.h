// crack_tips.h - where cracks end inside the cloth, so that cuts compose. A
// mouse drag delivers the knife one short stroke a frame and a tear cuts a
// little further each step: each stroke must go on from the vertex where the
// last one stopped, or a bridge is left between them. The cloth keeps its
// crack tips: a stroke whose first (or last) point is the point where an
// earlier stroke ended, given in the same space (world, rest or screen),
// starts (or ends) exactly at that stroke's tip vertex, wherever the cloth has
// moved since.
//
// The tip vertices live in the backend's memory (slots in pairs: a cut's
// start and its end); the host keeps only the points the host gave, so a cut
// costs no extra host sync; a stroke that goes on from a tip reads the tip's
// vertex and position once. A cut writes its pair into a staging pair, which
// record() commits, so a cut that fails or is refused changes no slot.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/cloth_state.h"
#include "core/math.h"
#include "core/memory.h"
#include "core/topology.h"
#include "remesh/knife.h"

namespace tc {

enum class TipSpace : uint8_t { world, rest, screen, tear };

class CrackTips {
public:
    static constexpr uint32_t kPairs = 32, kSlots = 2 * kPairs;

    void init(Memory& mem) {
        ids_ = Array<uint32_t>(mem, kSlots);
        ids_.upload(std::vector<uint32_t>(kSlots, kNone));
        staged_ = Array<uint32_t>(mem, 2);
        saved_ids_ = Array<uint32_t>(mem, kSlots);
        clear();
    }
    // Every tip forgotten (vertex ids changed: a melt).
    void clear() {
        for (Record& r : rec_) r = Record{};
        held_live_ = false;
    }

    // The slot of a live tip given at point p in this space (same_point), or -1.
    int match(vec3 p, TipSpace space) const {
        int found = -1;
        uint64_t newest = 0;
        for (uint32_t s = 0; s < kSlots; ++s) {
            const Record& r = rec_[s];
            if (!r.live || r.space != space) continue;
            if (same_point(r.point, p) && r.age >= newest) {
                found = int(s);
                newest = r.age;
            }
        }
        return found;
    }

    // A pair of slots for the next cut: one whose tips are both used up,
    // else the oldest.
    uint32_t free_pair() const {
        uint32_t best = 0;
        uint64_t oldest = ~uint64_t(0);
        for (uint32_t p = 0; p < kPairs; ++p) {
            const Record &a = rec_[2 * p], &b = rec_[2 * p + 1];
            if (!a.live && !b.live) return p;
            const uint64_t age = a.age > b.age ? a.age : b.age;
            if (age < oldest) {
                oldest = age;
                best = p;
            }
        }
        return best;
    }
    // The pair's slots in the backend's memory, for cut_mesh to write.
    // Where a cut writes its two tips (cut_mesh's tips_out); record() moves
    // them into pair p.
    uint32_t* staged_pair() { return staged_.data(); }
    const uint32_t* slots() const { return ids_.data(); }

    // After a cut that wrote pair p: the tips at its ends, where an end was
    // not given as a vertex. A slot the cut left empty (the end lay outside
    // the cloth) is found empty when it is first read, and dropped then.
    void record(uint32_t p, bool start, vec3 start_point, bool end, vec3 end_point, TipSpace space) {
        ids_.memory()->within(ids_.data() + 2 * p, staged_.data(), 2 * sizeof(uint32_t));
        ++clock_;
        rec_[2 * p] = Record{start_point, space, start, clock_};
        rec_[2 * p + 1] = Record{end_point, space, end, clock_};
    }
    // The stroke that went on from slot s moved the crack on: the tip is used up.
    void consume(int s) { rec_[s].live = false; }
    // A stroke from slot s too short to cut yet: the tip stays, now at the
    // stroke's other end, so the next stroke of the drag finds it.
    void move(int s, vec3 point) {
        rec_[s].point = point;
        rec_[s].age = ++clock_;
    }
    bool live(uint32_t s) const { return rec_[s].live; }
    // A tear moved the crack on from slot s into pair p's end.

    // A stroke that cut nothing (it stayed inside one face, or off the cloth)
    // is held, so that the next stroke of the drag, starting where it ended,
    // cuts from where it began: a slow drag still cuts.
    void hold(const Knife& k, TipSpace space) {
        const size_t n = k.a.size(), from = n > kHeldPairs ? n - kHeldPairs : 0;
        held_.a.assign(k.a.begin() + from, k.a.end());
        held_.b.assign(k.b.begin() + from, k.b.end());
        held_.given.assign(k.given.begin() + from, k.given.end());  // one given point a pair
        held_space_ = space;
        held_live_ = true;
    }
    // Puts the held stroke in front of k if k starts where it ended.
    void prepend_held(Knife& k, TipSpace space) {
        if (!held_live_ || held_space_ != space || k.given.empty() || !same_point(held_.given.back(), k.given.front()))
            return;
        k.a.insert(k.a.begin(), held_.a.begin(), held_.a.end() - 1);
        k.b.insert(k.b.begin(), held_.b.begin(), held_.b.end() - 1);
        k.given.insert(k.given.begin(), held_.given.begin(), held_.given.end() - 1);
    }  // the held stroke stays until the cut commits (drop_held), so a failed cut changes nothing
    void drop_held() { held_live_ = false; }

private:
    struct Record {
        vec3 point{0, 0, 0};
        TipSpace space = TipSpace::world;
        bool live = false;
        uint64_t age = 0;
    };

public:
    // What a step may change (tears record and consume tips, a melt forgets
    // them), kept so that a failing step changes nothing. The slots are
    // copied within the backend's memory: no host sync.
    struct Saved {
        Record rec[kSlots];
        uint64_t clock = 0;
        bool held_live = false, slots = false;
    };
    Saved save(bool with_slots) {
        if (with_slots) saved_ids_.copy_from(ids_, kSlots);
        Saved s;
        s.slots = with_slots;
        for (uint32_t i = 0; i < kSlots; ++i) s.rec[i] = rec_[i];
        s.clock = clock_;
        s.held_live = held_live_;
        return s;
    }
    void restore(const Saved& s) {
        if (s.slots) ids_.copy_from(saved_ids_, kSlots);
        for (uint32_t i = 0; i < kSlots; ++i) rec_[i] = s.rec[i];
        clock_ = s.clock;
        held_live_ = s.held_live;
    }

private:
    static constexpr size_t kHeldPairs = 64;
    Array<uint32_t> ids_, staged_, saved_ids_;
    Record rec_[kSlots];
    uint64_t clock_ = 0;
    Knife held_;
    TipSpace held_space_ = TipSpace::world;
    bool held_live_ = false;
};

// A crack tip's vertex (kNone if the slot holds none) and its position, rest
// or current, in one read.
struct TipAt {
    uint32_t vertex;
    vec3 at;
};
template <class Ex>
TipAt read_tip(Ex& ex, const ClothState& st, const uint32_t* slots, uint32_t slot, bool rest) {
    Array<TipAt> a(ex.memory(), 1);
    TipAt* out = a.data();
    const vec3* pos = rest ? st.rest.data() : st.x.data();
    const uint32_t V = st.vertex_count;
    ex.for_each(1, [=] TC_HD(uint32_t) {
        const uint32_t v = slots[slot];
        *out = v < V ? TipAt{v, pos[v]} : TipAt{kNone, vec3{0.0f, 0.0f, 0.0f}};
    });
    return ex.read(out);
}

}  // namespace tc
