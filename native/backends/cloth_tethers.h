// cloth_tethers.h - a cloth's tethers kept up to date (solver/tethers.h):
// built again when the pins or the rest lengths change, repaired from the
// old paths after cuts and tears (only the paths a cut broke are found
// again), both at the start of the next step, so that several changes
// between two steps cost one update.
//
// In:  ClothState (pinned, rest, shrink, faces, corners).
// Out: the Tethers (#V anchor, length, parent), or none where nothing is
//      pinned or tethers are off.
//
// Threading: as the cloth's, one thread at a time.
#pragma once

#include "core/cloth_state.h"
#include "exec/stamps.h"
#include "solver/tethers.h"
#include "tear/find_tear.h"

namespace tc {

template <class Ex>
class ClothTethers {
public:
    // What tells the next step what to do; a step that fails puts it back.
    struct Due {
        bool rebuild = true;    // the pins or rest lengths changed
        bool repair = false;    // cuts or tears came since the last update
        uint32_t kept_ids = 0;  // the first cut's kept vertex ids: the repair starts from them
    };

    // The tethers for a step, updated first where due (true in updated: the
    // step's recorded launches need the new buffers); null when the cloth
    // has none. Off (enabled false) keeps what is due for when they are on.
    const Tethers* for_step(Ex& ex, const ClothState& st, bool enabled, bool& updated) {
        seconds_ = 0;
        updated = false;
        if (!enabled) return nullptr;
        if (due_.rebuild || due_.repair) {
            ex.stamp(kTethersBegin);
            if (due_.rebuild) {
                on_ = ex.reduce_max(st.pinned.data(), st.vertex_count) != 0;
                if (on_) t_ = build_tethers(ex, st);
            } else if (on_) {
                t_ = repair_tethers(ex, st, t_, due_.kept_ids);
            }
            due_ = Due{false, false, 0};
            updated = true;
            ex.stamp(kTethersEnd);
            seconds_ = ex.seconds(kTethersBegin, kTethersEnd);
        }
        return on_ ? &t_ : nullptr;
    }

    // New pins, pins let go, or new rest lengths: build them again.
    void pins_changed() { due_.rebuild = true; }
    // A cut or tear kept the ids of the first kept_ids vertices: the next
    // step repairs the tethers from the ones before it (from the first such
    // change when several come between steps), or, with repair off, builds
    // them again.
    void cut(uint32_t kept_ids) {
        if (!repair_on_) {
            due_.rebuild = true;
            return;
        }
        if (!due_.repair) due_.kept_ids = kept_ids;
        due_.repair = true;
    }
    void set_repair(bool on) { repair_on_ = on; }

    // The vertices the tethers hold to a pin, for the tears (none if off).
    Held held() const { return on_ ? Held{t_.anchor.data(), uint32_t(t_.anchor.size())} : Held{}; }
    // The tethers as they stand, if they match the cloth (none due).
    const Tethers* current() const { return on_ && !due_.rebuild && !due_.repair ? &t_ : nullptr; }
    double last_seconds() const { return seconds_; }

    Due due() const { return due_; }
    void restore(const Due& d) { due_ = d; }

private:
    Tethers t_;
    Due due_;
    bool on_ = false;  // some vertex was pinned at the last update
    bool repair_on_ = true;
    double seconds_ = 0;
};

}  // namespace tc
