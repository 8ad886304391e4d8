// pd_frame_team.h - a whole frame of substeps as one job of the CPU backend's
// thread pool: every thread walks the phases of SubstepSchedule
// (solver/pd_step.h), as pd_substeps does, doing its own share of each phase
// and then waiting at a barrier, the CPU half of pd_frame_persistent.cuh. A
// frame as parallel loops is about 180 jobs, and waking the pool's sleeping
// threads for each cost more than the solve on a cloth of a few thousand
// faces; a barrier between running threads costs a microsecond.
//
// Each item is computed as pd_substeps computes it, so the result is the same
// bit for bit for any thread count. The element phase splits faces and edges
// separately over the threads: a face's term costs several times an edge's.
//
// In:  the substep view (pd_step.h), substeps of the frame.
// Out: true (the frame ran); the CPU takes any cloth size.
#pragma once

#include "exec/cpu_exec.h"
#include "exec/team_barrier.h"
#include "solver/pd_step.h"

namespace tc {

// [begin, end) of thread t's share of n items among `threads`.
inline void team_share(uint32_t n, uint32_t t, uint32_t threads, uint32_t& begin, uint32_t& end) {
    begin = uint32_t(uint64_t(n) * t / threads);
    end = uint32_t(uint64_t(n) * (t + 1) / threads);
}

// The stretch terms of faces [b, e) in batches: gather the corners into
// structure-of-arrays, compute the terms in a loop without a branch (which
// the compiler vectorises: four faces an instruction with SSE), scatter them.
// The terms are the same function, the same operations, as pd_substeps'
// face by face, so the results are the same bit for bit; a thin face of a
// batch is computed again alone (stretch_terms). Curved hinges (flat ones
// are the vertices' stencils, solver/bend_stencil.h) stay one by one:
// their few operations cost less than their four scattered writes, and
// batching them measured slower (9k faces, one thread: 46.7 against 43.2 ms
// a step, best of five).
constexpr uint32_t kTermBatch = 64;

// Faces [b, e) of the element phase (pd_frame_team.cpp: there it is also
// compiled for AVX2 where the loader can choose by the CPU).
void face_terms_batched(const SubstepView& q, const vec3* xc, uint32_t b, uint32_t e);

inline void run_phase_share(const SubstepView& q, const PhaseStep& s, uint32_t t, uint32_t threads) {
    uint32_t b, e;
    if (s.phase == SubstepPhase::elements) {
        const vec3* xc = q.buf[s.cur];
        team_share(q.F, t, threads, b, e);
        face_terms_batched(q, xc, b, e);
        team_share(q.E, t, threads, b, e);
        for (uint32_t edge = b; edge < e; ++edge) hinge_terms(q, xc, edge);
        return;
    }
    team_share(q.V, t, threads, b, e);
    for (uint32_t i = b; i < e; ++i) run_phase_item(q, s, i);
}

inline bool pd_frame_persistent(CpuExec& ex, ClothState& st, StepScratch& w, const SolverParams& p, float h,
                                uint32_t substeps, Colliders col, const Tethers* tethers) {
    const SubstepView q = substep_view(st, w, p, h, col, tethers);
    TeamBarrier barrier(uint32_t(ex.threads()));
    ex.run_team([&](uint32_t t, uint32_t threads) {
        SubstepSchedule schedule(q.p, substeps);
        for (PhaseStep s; schedule.next(s);) {
            run_phase_share(q, s, t, threads);
            if (threads > 1) barrier.arrive_and_wait();
        }
    });
    return true;
}

}  // namespace tc
