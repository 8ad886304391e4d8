// pd_frames.cuh - the frames of many small cloths in one launch on the CUDA
// backend (backends/step_cloths.h): one block a cloth, which walks the
// phases of SubstepSchedule (solver/pd_step.h) as pd_substeps does, each
// phase a block-stride loop, the phases separated by __syncthreads. A
// cloth's frame alone is about 180 launches or grid barriers, each costing
// microseconds whatever the cloth's size; a block's barrier costs tens of
// nanoseconds, and the device's other SMs run the other cloths meanwhile.
// The GPU half of pd_frames.h; every item is computed as pd_substeps
// computes it, so each cloth ends with the bits its own step gives.
//
// In:  count frames (BatchedFrame, pd_step.h), in host memory.
// Out: diverged[c] = 1 if cloth c flagged a vertex, else 0, in host memory
//      after the launch's one host wait.
#pragma once

#include "core/memory.h"
#include "exec/cuda_exec.cuh"
#include "solver/pd_step.h"

namespace tc {

// One block a cloth: at most kBatchMaxElements (step_cloths.h) / 512 = 64
// items a thread and phase; 512 threads leave each 128 registers.
constexpr uint32_t kFramesBlock = 512;

__global__ void __launch_bounds__(kFramesBlock)
    tc_pd_frames_kernel(const BatchedFrame* frames, uint32_t* diverged) {
    // the frame in shared memory: every phase item reads the view's
    // pointers, and from there they cost a broadcast, not a global load
    constexpr uint32_t kWords = sizeof(BatchedFrame) / sizeof(uint32_t);
    static_assert(sizeof(BatchedFrame) % sizeof(uint32_t) == 0, "copied as words");
    __shared__ alignas(16) uint32_t words[kWords];
    const uint32_t* src = reinterpret_cast<const uint32_t*>(frames + blockIdx.x);
    for (uint32_t i = threadIdx.x; i < kWords; i += blockDim.x) words[i] = src[i];
    __syncthreads();
    const BatchedFrame& b = *reinterpret_cast<const BatchedFrame*>(words);
    const SubstepView& q = b.q;
    for (uint32_t i = threadIdx.x; i < q.V; i += blockDim.x) keep_vertex(b, i);
    __syncthreads();
    SubstepSchedule schedule(q.p, b.substeps);
    for (PhaseStep s; schedule.next(s);) {
        const uint32_t n = phase_items(q, s.phase);
        for (uint32_t i = threadIdx.x; i < n; i += blockDim.x) run_phase_item(q, s, i);
        __syncthreads();
    }
    int any = 0;
    for (uint32_t i = threadIdx.x; i < q.V; i += blockDim.x) any |= q.bad[i] != 0;
    any = __syncthreads_or(any);
    if (threadIdx.x == 0) diverged[blockIdx.x] = any ? 1u : 0u;
}

inline void pd_frames(CudaExec& ex, const BatchedFrame* frames, uint32_t count, uint32_t* diverged) {
    if (count == 0) return;
    Array<BatchedFrame> f(ex.memory(), count);
    Array<uint32_t> d(ex.memory(), count);
    f.upload(frames, count);  // pageable: staged by the copy, no wait
    tc_pd_frames_kernel<<<count, kFramesBlock, 0, ex.stream()>>>(f.data(), d.data());
    TC_CUDA(cudaGetLastError());
    ex.count_launch();
    d.download(diverged, count);  // the batch's one host wait
}

}  // namespace tc
