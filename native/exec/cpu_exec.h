// cpu_exec.h - the CPU half of the backend seam: element functions run as a
// multi-threaded loop over chunks of elements (ThreadPool), prefix sums are
// two-pass parallel scans; no result depends on the thread count.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <thread>

#include "core/error.h"
#include "core/memory.h"
#include "exec/later_reads.h"
#include "exec/stamps.h"
#include "exec/team_sync.h"
#include "exec/thread_pool.h"

namespace tc {

class HostMemory final : public Memory {
public:
    // Each block carries its size in a 16-byte header, for the accounting.
    void* allocate_bytes(size_t bytes) override {
        char* p = static_cast<char*>(std::malloc(bytes + 16));
        if (!p) fail(Status::out_of_memory, "host allocation of " + std::to_string(bytes) + " bytes failed");
        std::memcpy(p, &bytes, sizeof(size_t));
        count_alloc(bytes);
        return p + 16;
    }
    void deallocate(void* p) noexcept override {
        if (!p) return;
        char* b = static_cast<char*>(p) - 16;
        size_t bytes;
        std::memcpy(&bytes, b, sizeof(size_t));
        count_free(bytes);
        std::free(b);
    }
    // no wait counted: a GPU's copy in from pageable memory has none
    void to_space(void* dst, const void* src, size_t bytes) override { std::memcpy(dst, src, bytes); }
    void to_host(void* dst, const void* src, size_t bytes) const override {
        count_wait();
        std::memcpy(dst, src, bytes);
    }
    void finish() const override { count_wait(); }
    void within(void* dst, const void* src, size_t bytes) override { std::memmove(dst, src, bytes); }
    void zero(void* dst, size_t bytes) override { std::memset(dst, 0, bytes); }
    bool is_host() const override { return true; }
};

class CpuExec {
public:
    static constexpr bool is_device = false;
    // A whole frame of substeps runs as one job of the pool, every thread
    // walking SubstepSchedule between barriers (backends/pd_frame_team.h).
    static constexpr bool kHasFrameKernel = true;
    // Timing slots: one per Stamp (exec/stamps.h).
    static constexpr int kStampSlots = kStampCount;
    void activate() const {}

    explicit CpuExec(int threads) : threads_(threads > 0 ? threads : default_threads()), pool_(threads_) {}

    static int default_threads() {
        const unsigned n = std::thread::hardware_concurrency();
        return n ? int(n) : 1;
    }
    int threads() const { return threads_; }
    Memory& memory() { return mem_; }
    const Memory& memory() const { return mem_; }
    // Parallel passes started so far (the CPU's analogue of kernel launches).
    uint64_t launches() const { return launches_; }

    // Calls f(i) for every i in [0, n), in parallel.
    // Elements are handed out in chunks of at least kGrain, so that short
    // loops stay on the calling thread.
    template <class F>
    void for_each(uint32_t n, const F& f) {
        if (n == 0) return;
        ++launches_;
        constexpr uint32_t kGrain = 2048;
        const uint32_t chunks = std::min<uint32_t>(uint32_t(threads_) * 4, (n + kGrain - 1) / kGrain);
        if (chunks <= 1) {
            for (uint32_t i = 0; i < n; ++i) f(i);
            return;
        }
        pool_.run(chunks, [&](uint32_t c) {
            const uint32_t b = uint32_t(uint64_t(n) * c / chunks), e = uint32_t(uint64_t(n) * (c + 1) / chunks);
            for (uint32_t i = b; i < e; ++i) f(i);
        });
    }

    // Calls f(c) for c in [0, chunks), one chunk per task.
    template <class F>
    void run_chunks(int chunks, const F& f) {
        pool_.run(uint32_t(chunks), [&](uint32_t c) { f(int(c)); });
    }

    // Calls f(t, n) once on each of the n = threads() threads, all at once,
    // so that they may wait for each other (TeamBarrier). f must not throw
    // while another thread could be waiting for it.
    template <class F>
    void run_team(const F& f) {
        ++launches_;
        const uint32_t n = uint32_t(threads_);
        if (n == 1) {
            f(0u, 1u);
            return;
        }
        // a thread that takes a chunk stays in it until every thread has
        // arrived at the first barrier, so no thread takes two: each of the
        // n chunks runs on its own thread
        pool_.run(n, [&](uint32_t t) { f(t, n); });
    }

    // Calls f(t, n, sync) on each of the n = threads() threads at once,
    // sync.wait() a barrier between them (exec/team_sync.h): the same call
    // as CudaExec's, whose team is one block.
    template <class F>
    void run_small_team(const F& f) {
        TeamBarrier barrier{uint32_t(threads_)};
        run_team([&](uint32_t t, uint32_t n) { f(t, n, TeamSync{&barrier}); });
    }

    // The same as exclusive_scan without reading the total back (that costs
    // nothing here; on the GPU it saves a host sync where the caller knows the
    // total or does not need it).
    void exclusive_scan_no_total(const uint32_t* in, uint32_t* out, uint32_t n) { scan(in, out, n); }
    // out[i] = sum of in[0..i); returns the total. in and out may be the same.
    uint32_t exclusive_scan(const uint32_t* in, uint32_t* out, uint32_t n) {
        if (n == 0) return 0;
        waited();  // the GPU reads the total back
        return scan(in, out, n);
    }

    uint32_t reduce_max(const uint32_t* in, uint32_t n) {
        if (n == 0) return 0;
        waited();
        uint32_t m = 0;
        for (uint32_t i = 0; i < n; ++i) m = std::max(m, in[i]);
        return m;
    }
    uint32_t reduce_sum(const uint32_t* in, uint32_t n) {
        if (n == 0) return 0;
        waited();
        uint64_t s = 0;
        for (uint32_t i = 0; i < n; ++i) s += in[i];
        return static_cast<uint32_t>(s);
    }

    template <class T>
    T read(const T* p) const {
        waited();
        return *p;
    }
    void sync() { waited(); }

    // A value wanted later (exec/later_reads.h): the ticket for take().
    uint32_t read_later(const uint32_t* p) {
        const uint32_t t = later_.add(p);
        later_.set(t, *p);  // host memory: read now, counted as the GPU waits
        return t;
    }
    // A ticket not to be taken (the work that wanted it failed).
    void drop(uint32_t ticket) { later_.release(ticket); }
    uint32_t take(uint32_t ticket) {
        if (!later_.is_fetched(ticket)) waited();
        return later_.release(ticket);
    }

    // The CPU has no graphs: a recorded sequence simply runs.
    struct GraphCache {};
    template <class F>
    void run_graph(GraphCache&, uint64_t, const F& record) {
        record();
    }

    // Phase timing: stamp(i) marks a point in the work; seconds(a, b) is the
    // time between two stamps.
    void stamp(int slot) { stamps_[slot] = std::chrono::steady_clock::now(); }
    double seconds(int a, int b) { return std::chrono::duration<double>(stamps_[b] - stamps_[a]).count(); }

private:
    // A wait of the host, as CudaExec counts it: the later reads come with it.
    void waited() const {
        mem_.count_wait();
        later_.fetched(nullptr);
    }
    // exclusive_scan without counting a wait: the body of both scans
    uint32_t scan(const uint32_t* in, uint32_t* out, uint32_t n) {
        if (n == 0) return 0;
        launches_ += 2;
        const int chunks = (threads_ > 1 && n >= 65536) ? threads_ : 1;
        std::vector<uint64_t> sums(chunks + 1, 0);
        auto range = [&](int c, uint32_t& b, uint32_t& e) {
            b = static_cast<uint32_t>(uint64_t(n) * c / chunks);
            e = static_cast<uint32_t>(uint64_t(n) * (c + 1) / chunks);
        };
        run_chunks(chunks, [&](int c) {
            uint32_t b, e;
            range(c, b, e);
            uint64_t s = 0;
            for (uint32_t i = b; i < e; ++i) s += in[i];
            sums[c + 1] = s;
        });
        for (int c = 0; c < chunks; ++c) sums[c + 1] += sums[c];
        if (sums[chunks] > 0xffffffffull) fail(Status::out_of_memory, "element count overflows 32 bits");
        run_chunks(chunks, [&](int c) {
            uint32_t b, e;
            range(c, b, e);
            uint32_t s = static_cast<uint32_t>(sums[c]);
            for (uint32_t i = b; i < e; ++i) {
                const uint32_t v = in[i];
                out[i] = s;
                s += v;
            }
        });
        return static_cast<uint32_t>(sums[chunks]);
    }

    int threads_;
    uint64_t launches_ = 0;
    mutable LaterReads later_;
    ThreadPool pool_;
    HostMemory mem_;
    std::chrono::steady_clock::time_point stamps_[kStampSlots];
};

}  // namespace tc
