// pd_frame_persistent.cuh - a whole frame of substeps as one cooperative
// kernel on the CUDA backend: it walks the phases of SubstepSchedule
// (solver/pd_step.h), as pd_substeps does, each as a grid-stride loop, the
// phases separated by grid-wide barriers. A frame as launches is about 180
// short kernels (10 substeps x (2 per iteration x 8 + 2)), and on a cloth of
// tens of thousands of faces each is bound by launch latency, not by memory;
// a barrier costs less than a launch while few blocks wait at it. Larger
// cloths, or devices without cooperative launch, take the graph of launches.
//
// In:  the substep view (pd_step.h), substeps of the frame.
// Out: false if the cloth is too large for it (nothing launched), else the
//      frame is enqueued on the executor's stream.
#pragma once

#include <cooperative_groups.h>

#include <atomic>

#include "exec/cuda_exec.cuh"
#include "solver/pd_step.h"

namespace tc {

__global__ inline void tc_pd_frame_kernel(SubstepView q, uint32_t substeps) {
    cooperative_groups::grid_group grid = cooperative_groups::this_grid();
    const uint32_t tid = blockIdx.x * blockDim.x + threadIdx.x, stride = gridDim.x * blockDim.x;
    SubstepSchedule schedule(q.p, substeps);
    for (PhaseStep s; schedule.next(s);) {
        const uint32_t n = phase_items(q, s.phase);
        for (uint32_t i = tid; i < n; i += stride) run_phase_item(q, s, i);
        grid.sync();
    }
}

// Blocks of kPersistentBlock threads the device keeps resident for the kernel
// at once (0 without cooperative launch); computed once per device.
constexpr uint32_t kPersistentBlock = 256;
constexpr uint32_t kPersistentMaxElements = 32768;  // faces + edges (see pd_frame_persistent)
inline uint32_t persistent_resident_blocks(int device) {
    // per device, computed once (racing threads compute the same value);
    // stored as the value + 1, 0 meaning not yet known
    static std::atomic<uint32_t> cached[64];
    if (device < 0 || device >= 64) return 0;
    uint32_t c = cached[device].load(std::memory_order_relaxed);
    if (c == 0) {
        int coop = 0, sms = 0, per_sm = 0, current = -1;
        cudaGetDevice(&current);
        cudaDeviceGetAttribute(&coop, cudaDevAttrCooperativeLaunch, device);
        cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device);
        // the occupancy query answers for the current device
        if (current != device || cudaOccupancyMaxActiveBlocksPerMultiprocessor(&per_sm, tc_pd_frame_kernel,
                                                                               kPersistentBlock, 0) != cudaSuccess)
            per_sm = 0;
        cudaGetLastError();
        if (current != device) return 0;  // ask again once this device is current
        c = uint32_t(coop ? sms * per_sm : 0) + 1u;
        cached[device].store(c, std::memory_order_relaxed);
    }
    return c - 1u;
}

inline bool pd_frame_persistent(CudaExec& ex, ClothState& st, StepScratch& w, const SolverParams& p, float h,
                                uint32_t substeps, Colliders col, const Tethers* tethers) {
    const uint32_t resident = persistent_resident_blocks(ex.device());
    const uint32_t work = st.face_count + st.topo.edge_count;
    // Measured on an H100 against the graph of launches of the version
    // before it (whose vertex pass still gathered through index chains):
    // the 10k-face grid (25k faces and edges) 1.02 against 1.16 ms a frame,
    // the 2.8k- and 9k-face scenes 1.02 and 1.14 against 2.13 and 2.36 ms,
    // but the 40k-face grid (100k elements) 2.07 against 1.25 ms: barriers
    // cost more the more blocks wait at them. So only small cloths take it.
    if (resident == 0 || work > kPersistentMaxElements) return false;
    const uint32_t wanted = (std::max(work, st.vertex_count) + kPersistentBlock - 1) / kPersistentBlock;
    const uint32_t blocks = std::max(1u, std::min(resident, wanted));
    SubstepView q = substep_view(st, w, p, h, col, tethers);
    void* args[] = {&q, &substeps};
    TC_CUDA(cudaLaunchCooperativeKernel(reinterpret_cast<const void*>(tc_pd_frame_kernel), dim3(blocks),
                                        dim3(kPersistentBlock), args, 0, ex.stream()));
    ex.count_launch();
    return true;
}

}  // namespace tc
