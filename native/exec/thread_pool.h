// thread_pool.h - the CPU backend's workers. A fixed set of threads that sleep
// on a condition variable between jobs (no spinning, so a host's own threads
// are not starved), and run one job at a time as chunks taken from an atomic
// counter; the calling thread works too.
//
// Threading: one job at a time; run() is called by the thread that owns the
// context (see tearcloth.h).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tc {

class ThreadPool {
public:
    explicit ThreadPool(int threads);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int threads() const { return int(workers_.size()) + 1; }

    // Calls chunk(i) for every i in [0, chunks), spread over the threads;
    // returns when all are done. Exceptions from a chunk are rethrown here.
    void run(uint32_t chunks, const std::function<void(uint32_t)>& chunk);

private:
    void worker_loop();
    void work(const std::function<void(uint32_t)>* job, uint32_t chunks);

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    const std::function<void(uint32_t)>* job_ = nullptr;
    uint32_t chunks_ = 0;
    std::atomic<uint32_t> next_{0};
    uint32_t busy_ = 0;
    uint64_t generation_ = 0;
    bool stop_ = false;
    std::exception_ptr error_;
};

}  // namespace tc
