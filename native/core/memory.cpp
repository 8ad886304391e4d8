// memory.cpp - the allocation fault of memory.h.
#include "core/memory.h"

#include <atomic>

namespace tc {

namespace {
std::atomic<long long> g_allocations_before_fault{-1};
}

void set_allocation_fault(long long after) { g_allocations_before_fault.store(after < 0 ? -1 : after); }

bool allocation_fault_due() {
    long long n = g_allocations_before_fault.load(std::memory_order_relaxed);
    while (n > 0)
        if (g_allocations_before_fault.compare_exchange_weak(n, n - 1)) return false;
    return n == 0;
}

}  // namespace tc
