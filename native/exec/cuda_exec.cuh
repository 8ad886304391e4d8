// cuda_exec.cuh - the CUDA half of the backend seam: element functions run as
// a grid on the context's stream, prefix sums and reductions come from CUB
// with explicit, grow-only temporary storage. Every runtime call is checked.
#pragma once

#include <cuda_runtime.h>

#include <cub/device/device_reduce.cuh>
#include <cub/device/device_scan.cuh>
#include <string>
#include <map>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "exec/later_reads.h"
#include "exec/team_sync.h"
#include "core/memory.h"
#include "exec/stamps.h"

namespace tc {

inline void cuda_check(cudaError_t e, const char* what) {
    if (e == cudaSuccess) return;
    cudaGetLastError();  // clear a sticky-free error so the next call starts clean
    const Status s = (e == cudaErrorMemoryAllocation) ? Status::out_of_memory : Status::device;
    fail(s, std::string(what) + ": " + cudaGetErrorString(e));
}
#define TC_CUDA(call) ::tc::cuda_check((call), #call)

// Device memory with a cache of freed blocks: a cut allocates and frees dozens
// of arrays, and cudaMalloc / cudaFree (which synchronizes the device) would
// cost more than the cut itself. Sizes are rounded up to a quarter octave
// (at most 19 % slack), freed blocks wait in per-size lists and are reused in
// stream order, which is safe because all work of a backend runs on its one
// stream. When the device runs out, the cache is released and the allocation
// tried once more before Status::out_of_memory.
class DeviceMemory final : public Memory {
public:
    explicit DeviceMemory(cudaStream_t s) : stream_(s) {}
    ~DeviceMemory() override { release_cache(); }

    void* allocate_bytes(size_t bytes) override {
        const size_t size = bin_size(bytes);
        void* p = nullptr;
        auto it = cache_.find(size);
        if (it != cache_.end() && !it->second.empty()) {
            p = it->second.back();
            it->second.pop_back();
            cached_bytes_ -= size;
        } else {
            cudaError_t e = cudaMalloc(&p, size);
            if (e == cudaErrorMemoryAllocation) {
                cudaGetLastError();
                release_cache();
                e = cudaMalloc(&p, size);
            }
            if (e != cudaSuccess) {
                cudaGetLastError();
                fail(e == cudaErrorMemoryAllocation ? Status::out_of_memory : Status::device,
                     "device allocation of " + std::to_string(bytes) + " bytes failed: " + cudaGetErrorString(e));
            }
        }
        sizes_[p] = size;
        count_alloc(size);
        return p;
    }
    void deallocate(void* p) noexcept override {
        auto it = sizes_.find(p);
        if (it == sizes_.end()) return;
        const size_t size = it->second;
        count_free(size);
        sizes_.erase(it);
        try {
            cache_[size].push_back(p);
            cached_bytes_ += size;
        } catch (...) {
            cudaFree(p);
        }
    }
    // From pageable memory (what hosts and the library's own vectors hand
    // in) CUDA copies the bytes to its staging memory before cudaMemcpyAsync
    // returns (the API's synchronisation rules say the call may even wait
    // for the stream to do so, never that it returns before the source is
    // read), so the source may be reused at once and the host need not wait
    // for the stream; from page-locked (or managed) memory the copy reads
    // the source later, so there the host waits for it.
    void to_space(void* dst, const void* src, size_t bytes) override {
        TC_CUDA(cudaMemcpyAsync(dst, src, bytes, cudaMemcpyHostToDevice, stream_));
        if (source_is_pageable(src)) return;
        count_wait();
        TC_CUDA(cudaStreamSynchronize(stream_));
    }
    void to_host(void* dst, const void* src, size_t bytes) const override {
        TC_CUDA(cudaMemcpyAsync(dst, src, bytes, cudaMemcpyDeviceToHost, stream_));
        count_wait();
        TC_CUDA(cudaStreamSynchronize(stream_));
    }
    void to_host_async(void* dst, const void* src, size_t bytes) const override {
        TC_CUDA(cudaMemcpyAsync(dst, src, bytes, cudaMemcpyDeviceToHost, stream_));
    }
    void finish() const override {
        count_wait();
        TC_CUDA(cudaStreamSynchronize(stream_));
    }
    void within(void* dst, const void* src, size_t bytes) override {
        TC_CUDA(cudaMemcpyAsync(dst, src, bytes, cudaMemcpyDeviceToDevice, stream_));
    }
    void zero(void* dst, size_t bytes) override { TC_CUDA(cudaMemsetAsync(dst, 0, bytes, stream_)); }
    bool is_host() const override { return false; }
    size_t cached_bytes() const { return cached_bytes_; }

private:
    static bool source_is_pageable(const void* p) {
        cudaPointerAttributes a{};
        if (cudaPointerGetAttributes(&a, p) != cudaSuccess) {
            cudaGetLastError();
            return false;  // unknown: wait, as before
        }
        return a.type == cudaMemoryTypeUnregistered;
    }
    static size_t bin_size(size_t bytes) {
        size_t b = bytes < 256 ? 256 : bytes;
        size_t octave = 256;
        while (octave * 2 <= b) octave *= 2;
        const size_t quarter = octave / 4;
        return (b + quarter - 1) / quarter * quarter;
    }
    void release_cache() noexcept {
        cudaStreamSynchronize(stream_);
        for (auto& kv : cache_)
            for (void* p : kv.second) cudaFree(p);
        cache_.clear();
        cached_bytes_ = 0;
    }

    cudaStream_t stream_;
    std::unordered_map<void*, size_t> sizes_;
    std::map<size_t, std::vector<void*>> cache_;
    size_t cached_bytes_ = 0;
};

template <class F>
__global__ void tc_for_each_kernel(uint32_t n, F f) {
    const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < n) f(i);
}

// One block: a small team (exec/team_sync.h). At most 64 registers a
// thread, so that the block's 1024 threads fit on one multiprocessor.
constexpr uint32_t kSmallTeam = 1024;
template <class F>
__global__ void __launch_bounds__(kSmallTeam) tc_small_team_kernel(F f) {
    f(threadIdx.x, blockDim.x, TeamSync{});
}

__global__ inline void tc_scan_total_kernel(const uint32_t* last_in, const uint32_t* last_out, uint32_t* total) {
    *total = *last_in + *last_out;
}

class CudaExec {
public:
    static constexpr bool is_device = true;
    // A small cloth's frame runs as one kernel (backends/pd_frame_persistent.cuh).
    static constexpr bool kHasFrameKernel = true;

    CudaExec(int device, cudaStream_t stream) : device_(device), stream_(stream), mem_(stream) {
        TC_CUDA(cudaMallocHost(&pinned_, 64 + LaterReads::kSlots * sizeof(uint32_t)));
    }
    ~CudaExec() {
        mem_.deallocate(scratch_);
        mem_.deallocate(scalars_);
        if (pinned_) cudaFreeHost(pinned_);
        for (cudaEvent_t e : events_)
            if (e) cudaEventDestroy(e);
    }
    CudaExec(const CudaExec&) = delete;
    CudaExec& operator=(const CudaExec&) = delete;

    Memory& memory() { return mem_; }
    const Memory& memory() const { return mem_; }
    uint64_t launches() const { return launches_; }
    void count_launch() { ++launches_; }
    cudaStream_t stream() const { return stream_; }
    int device() const { return device_; }
    void activate() const { TC_CUDA(cudaSetDevice(device_)); }

    template <class F>
    void for_each(uint32_t n, const F& f) {
        if (n == 0) return;
        constexpr uint32_t block = 256;
        ++launches_;
        tc_for_each_kernel<<<(n + block - 1) / block, block, 0, stream_>>>(n, f);
        TC_CUDA(cudaGetLastError());
    }

    // Calls f(t, n, sync) on the n threads of one block, sync.wait() the
    // block's barrier (exec/team_sync.h).
    template <class F>
    void run_small_team(const F& f) {
        ++launches_;
        tc_small_team_kernel<<<1, kSmallTeam, 0, stream_>>>(f);
        TC_CUDA(cudaGetLastError());
    }

    // out[i] = sum of in[0..i); returns the total (the one value read back).
    uint32_t exclusive_scan(const uint32_t* in, uint32_t* out, uint32_t n) {
        if (n == 0) return 0;
        uint32_t* s = scalars();
        TC_CUDA(cudaMemcpyAsync(s, in + n - 1, sizeof(uint32_t), cudaMemcpyDeviceToDevice, stream_));
        size_t bytes = 0;
        TC_CUDA(cub::DeviceScan::ExclusiveSum(nullptr, bytes, in, out, n, stream_));
        TC_CUDA(cub::DeviceScan::ExclusiveSum(scratch(bytes), bytes, in, out, n, stream_));
        launches_ += 3;  // the scan's two kernels and the total
        tc_scan_total_kernel<<<1, 1, 0, stream_>>>(s, out + n - 1, s + 1);
        TC_CUDA(cudaGetLastError());
        return read(s + 1);
    }

    // The same without reading the total back: no host sync.
    void exclusive_scan_no_total(const uint32_t* in, uint32_t* out, uint32_t n) {
        if (n == 0) return;
        size_t bytes = 0;
        TC_CUDA(cub::DeviceScan::ExclusiveSum(nullptr, bytes, in, out, n, stream_));
        TC_CUDA(cub::DeviceScan::ExclusiveSum(scratch(bytes), bytes, in, out, n, stream_));
        launches_ += 2;
    }

    uint32_t reduce_max(const uint32_t* in, uint32_t n) {
        if (n == 0) return 0;
        uint32_t* s = scalars();
        size_t bytes = 0;
        TC_CUDA(cub::DeviceReduce::Max(nullptr, bytes, in, s, n, stream_));
        TC_CUDA(cub::DeviceReduce::Max(scratch(bytes), bytes, in, s, n, stream_));
        return read(s);
    }
    uint32_t reduce_sum(const uint32_t* in, uint32_t n) {
        if (n == 0) return 0;
        uint32_t* s = scalars();
        size_t bytes = 0;
        TC_CUDA(cub::DeviceReduce::Sum(nullptr, bytes, in, s, n, stream_));
        TC_CUDA(cub::DeviceReduce::Sum(scratch(bytes), bytes, in, s, n, stream_));
        return read(s);
    }

    template <class T>
    T read(const T* p) {
        static_assert(sizeof(T) <= 64, "read() is for single values");
        TC_CUDA(cudaMemcpyAsync(pinned_, p, sizeof(T), cudaMemcpyDeviceToHost, stream_));
        wait();
        T v;
        memcpy(&v, pinned_, sizeof(T));
        return v;
    }
    void sync() { wait(); }

    // A value wanted later (exec/later_reads.h): copied beside the next
    // wait's own read; the ticket is for take().
    uint32_t read_later(const uint32_t* p) {
        return later_.add(p);
    }
    // A ticket not to be taken (the work that wanted it failed).
    void drop(uint32_t ticket) { later_.release(ticket); }
    uint32_t take(uint32_t ticket) {
        if (!later_.is_fetched(ticket)) wait();
        return later_.release(ticket);
    }

    // A recorded sequence of launches, replayed as one CUDA graph while its key
    // (what the launches depend on: buffers, sizes, parameters) is unchanged.
    struct GraphCache {
        cudaGraphExec_t exec = nullptr;
        uint64_t key = 0;
        GraphCache() = default;
        GraphCache(const GraphCache&) = delete;
        GraphCache& operator=(const GraphCache&) = delete;
        ~GraphCache() {
            if (exec) cudaGraphExecDestroy(exec);
        }
    };
    template <class F>
    void run_graph(GraphCache& g, uint64_t key, const F& record) {
        if (!g.exec || g.key != key) {
            if (g.exec) cudaGraphExecDestroy(g.exec);
            g.exec = nullptr;
            cudaGraph_t graph = nullptr;
            TC_CUDA(cudaStreamBeginCapture(stream_, cudaStreamCaptureModeThreadLocal));
            try {
                record();
            } catch (...) {
                cudaStreamEndCapture(stream_, &graph);
                if (graph) cudaGraphDestroy(graph);
                throw;
            }
            TC_CUDA(cudaStreamEndCapture(stream_, &graph));
            const cudaError_t e = cudaGraphInstantiate(&g.exec, graph, 0);
            cudaGraphDestroy(graph);
            TC_CUDA(e);
            g.key = key;
        }
        TC_CUDA(cudaGraphLaunch(g.exec, stream_));
        ++launches_;
    }

    // Phase timing with events on the stream: stamp(i) records, seconds(a, b)
    // waits for b and returns the device time between the two.
    void stamp(int slot) {
        if (!events_[slot]) TC_CUDA(cudaEventCreate(&events_[slot]));
        TC_CUDA(cudaEventRecord(events_[slot], stream_));
    }
    double seconds(int a, int b) {
        TC_CUDA(cudaEventSynchronize(events_[b]));
        float ms = 0.0f;
        TC_CUDA(cudaEventElapsedTime(&ms, events_[a], events_[b]));
        return ms * 1e-3;
    }

private:
    // The host's wait for the stream, with the later reads copied before it.
    void wait() {
        uint32_t* staged = static_cast<uint32_t*>(pinned_) + 16;  // after read()'s 64 bytes
        later_.each_outstanding([&](uint32_t i, const uint32_t* src) {
            TC_CUDA(cudaMemcpyAsync(staged + i, src, sizeof(uint32_t), cudaMemcpyDeviceToHost, stream_));
        });
        mem_.count_wait();
        TC_CUDA(cudaStreamSynchronize(stream_));
        later_.fetched(staged);
    }
    void* scratch(size_t bytes) {
        if (bytes > scratch_bytes_) {
            mem_.deallocate(scratch_);
            scratch_ = nullptr;
            scratch_bytes_ = 0;
            const size_t want = bytes + bytes / 2;
            scratch_ = mem_.allocate(want);
            scratch_bytes_ = want;
        }
        return scratch_;
    }
    uint32_t* scalars() {
        if (!scalars_) scalars_ = static_cast<uint32_t*>(mem_.allocate(16 * sizeof(uint32_t)));
        return scalars_;
    }

    int device_;
    cudaStream_t stream_;
    DeviceMemory mem_;
    uint64_t launches_ = 0;
    void* scratch_ = nullptr;
    size_t scratch_bytes_ = 0;
    uint32_t* scalars_ = nullptr;
    void* pinned_ = nullptr;  // read()'s 64 bytes, then the later reads' slots
    LaterReads later_;
    cudaEvent_t events_[kStampCount] = {};  // one per Stamp (exec/stamps.h)
};

}  // namespace tc
