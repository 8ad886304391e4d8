// pd_frames.h - the frames of many small cloths at once on the CPU backend
// (backends/step_cloths.h): each cloth's whole frame on one thread of the
// pool, walking SubstepSchedule (solver/pd_step.h) with no barrier, the
// cloths handed out to the threads as they come free. The CPU half of
// pd_frames.cuh. Each item is computed as pd_substeps computes it, so every
// cloth ends with the bits its own step gives.
//
// In:  count frames (BatchedFrame, pd_step.h).
// Out: diverged[c] = 1 if cloth c flagged a vertex, else 0.
#pragma once

#include "backends/pd_frame_team.h"
#include "exec/cpu_exec.h"

namespace tc {

inline void pd_frames(CpuExec& ex, const BatchedFrame* frames, uint32_t count, uint32_t* diverged) {
    ex.run_chunks(int(count), [&](int c) {
        const BatchedFrame& b = frames[c];
        const SubstepView& q = b.q;
        for (uint32_t i = 0; i < q.V; ++i) keep_vertex(b, i);
        SubstepSchedule schedule(q.p, b.substeps);
        for (PhaseStep s; schedule.next(s);) run_phase_share(q, s, 0, 1);
        uint32_t any = 0;
        for (uint32_t i = 0; i < q.V; ++i) any |= q.bad[i];
        diverged[c] = any != 0 ? 1u : 0u;
    });
    ex.sync();  // counted as the GPU batch's one wait (Memory::host_waits)
}

}  // namespace tc
