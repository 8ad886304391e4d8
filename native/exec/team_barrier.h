// team_barrier.h - a barrier for the threads of one thread-pool job that all
// run at once (CpuExec::run_team): the CPU's grid-wide barrier. It spins a
// short while (phases of a frame are tens of microseconds apart, shorter than
// waking a sleeping thread), then yields, so that a machine with more threads
// than cores still makes progress.
//
// Threading: exactly `count` threads call arrive_and_wait() for each phase.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>

#if defined(__x86_64__) || defined(_M_X64) || defined(__i386__) || defined(_M_IX86)
#include <immintrin.h>
#define TC_SPIN_PAUSE() _mm_pause()
#else
#define TC_SPIN_PAUSE() std::this_thread::yield()
#endif

namespace tc {

class TeamBarrier {
public:
    explicit TeamBarrier(uint32_t count) : count_(count) {}

    // Returns once all count threads have arrived; what each wrote before it
    // arrived is visible to all after.
    void arrive_and_wait() {
        const uint32_t gen = generation_.load(std::memory_order_acquire);
        if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == count_) {
            arrived_.store(0, std::memory_order_relaxed);
            generation_.store(gen + 1, std::memory_order_release);
            return;
        }
        constexpr int kSpins = 4096;
        for (int i = 0; generation_.load(std::memory_order_acquire) == gen; ++i) {
            if (i < kSpins) {
                TC_SPIN_PAUSE();
            } else {
                std::this_thread::yield();
            }
        }
    }

private:
    const uint32_t count_;
    std::atomic<uint32_t> arrived_{0};
    std::atomic<uint32_t> generation_{0};
};

}  // namespace tc
