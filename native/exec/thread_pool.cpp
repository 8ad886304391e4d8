// thread_pool.cpp - see thread_pool.h.
#include "exec/thread_pool.h"

namespace tc {

ThreadPool::ThreadPool(int threads) {
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> l(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
}

void ThreadPool::work(const std::function<void(uint32_t)>* job, uint32_t chunks) {
    for (;;) {
        const uint32_t i = next_.fetch_add(1, std::memory_order_relaxed);
        if (i >= chunks) return;
        try {
            (*job)(i);
        } catch (...) {
            std::lock_guard<std::mutex> l(mutex_);
            if (!error_) error_ = std::current_exception();
        }
    }
}

void ThreadPool::worker_loop() {
    uint64_t seen = 0;
    for (;;) {
        const std::function<void(uint32_t)>* job;
        uint32_t chunks;
        {
            std::unique_lock<std::mutex> l(mutex_);
            wake_.wait(l, [&] { return stop_ || generation_ != seen; });
            if (stop_) return;
            seen = generation_;
            // a job is copied under the lock together with busy_, so run()
            // cannot return (and start the next job) while this thread holds it
            job = job_;
            chunks = chunks_;
            if (!job) continue;  // woke after that job had finished
            ++busy_;
        }
        work(job, chunks);
        {
            std::lock_guard<std::mutex> l(mutex_);
            if (--busy_ == 0) done_.notify_one();
        }
    }
}

void ThreadPool::run(uint32_t chunks, const std::function<void(uint32_t)>& chunk) {
    if (chunks == 0) return;
    if (workers_.empty() || chunks == 1) {
        for (uint32_t i = 0; i < chunks; ++i) chunk(i);
        return;
    }
    {
        std::lock_guard<std::mutex> l(mutex_);
        job_ = &chunk;
        chunks_ = chunks;
        next_.store(0, std::memory_order_relaxed);
        error_ = nullptr;
        ++generation_;
    }
    wake_.notify_all();
    work(&chunk, chunks);
    std::exception_ptr err;
    {
        std::unique_lock<std::mutex> l(mutex_);
        // every worker that took this job has left work() when busy_ is 0; one
        // that wakes later finds job_ cleared and goes back to sleep
        done_.wait(l, [&] { return busy_ == 0; });
        job_ = nullptr;
        err = error_;
    }
    if (err) std::rethrow_exception(err);
}

}  // namespace tc
