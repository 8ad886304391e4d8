// later_reads.h - values in the backend's memory that the host wants, but
// not at once (a count to check at the end of a cut): each comes back with
// the host's next wait on the executor (a value read, a scan's total, a
// sync), at no wait of its own, and take() waits only where none came since.
// CudaExec copies them beside that wait's own read; CpuExec reads them on the
// spot and counts as CudaExec would.
//
// The value read is the one at the wait: what it points to must stay
// allocated and unchanged until then.
//
// Threading: the executor's, one thread at a time.
#pragma once

#include <cstdint>

#include "core/error.h"

namespace tc {

class LaterReads {
public:
    static constexpr uint32_t kSlots = 8;

    // A slot for *p (its ticket). More than kSlots outstanding is a
    // programming error (a cut holds two): Status::internal.
    uint32_t add(const uint32_t* p) {
        for (uint32_t i = 0; i < kSlots; ++i)
            if (!used_[i]) {
                used_[i] = true;
                fetched_[i] = false;
                src_[i] = p;
                return i;
            }
        fail(Status::internal, "LaterReads: more than 8 values outstanding");
    }
    // copy(i, src) for each slot not fetched yet (a copy into staging slot i).
    template <class Copy>
    void each_outstanding(const Copy& copy) const {
        for (uint32_t i = 0; i < kSlots; ++i)
            if (used_[i] && !fetched_[i]) copy(i, src_[i]);
    }
    // After the wait: staged[i] holds slot i's value (null: value set already).
    void fetched(const uint32_t* staged) {
        for (uint32_t i = 0; i < kSlots; ++i)
            if (used_[i] && !fetched_[i]) {
                if (staged) value_[i] = staged[i];
                fetched_[i] = true;
            }
    }
    void set(uint32_t t, uint32_t v) { value_[t] = v; }
    bool is_fetched(uint32_t t) const { return fetched_[t]; }
    uint32_t release(uint32_t t) {
        used_[t] = false;
        return value_[t];
    }

private:
    const uint32_t* src_[kSlots] = {};
    uint32_t value_[kSlots] = {};
    bool used_[kSlots] = {}, fetched_[kSlots] = {};
};

}  // namespace tc
