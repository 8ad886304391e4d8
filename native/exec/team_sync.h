// team_sync.h - the barrier of a small team: every thread of one job that
// loops over short phases and waits for the others between them
// (Ex::run_small_team). On the GPU the team is one block of threads and the
// barrier __syncthreads, which costs tens of nanoseconds against a kernel
// launch's microseconds; on the CPU it is the pool's threads at a
// TeamBarrier. For work of many short rounds (a worklist's sweeps) whose
// every round is too small to fill the GPU.
//
// Threading: every thread of the team calls wait() the same number of times;
// what a thread wrote before wait() is visible to the team after it.
#pragma once

#include "core/hd.h"

namespace tc {

class TeamBarrier;

struct TeamSync {
    TeamBarrier* host = nullptr;  // the CPU's barrier; unused on the device

    TC_HD TC_INLINE void wait() const;
};

}  // namespace tc

#include "exec/team_barrier.h"

namespace tc {

TC_HD TC_INLINE void TeamSync::wait() const {
#if defined(__CUDA_ARCH__)
    __syncthreads();
#else
    if (host) host->arrive_and_wait();
#endif
}

}  // namespace tc
