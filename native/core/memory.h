// memory.h - a memory space (host RAM or one GPU's memory) and Array<T>, an
// owning, move-only buffer that lives in one. All mesh and solver data is held
// in Arrays so that the same code owns data on either backend.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/error.h"

namespace tc {

// Allocation faults, for the tests of the out-of-memory paths: once `after`
// more allocations have succeeded (in any memory space of the process), every
// allocation fails with Status::out_of_memory until the fault is cleared
// (after < 0, the default). One atomic read per allocation when cleared.
// Process-wide: a test that sets it must not run beside other cloth work.
void set_allocation_fault(long long after);
bool allocation_fault_due();

class Memory {
public:
    virtual ~Memory() = default;
    // Bytes held now and at most since reset_peak(), for the benchmark.
    size_t bytes_in_use() const { return in_use_; }
    size_t peak_bytes() const { return peak_; }
    void reset_peak() { peak_ = in_use_; }
    // Times the host has waited for this space's work so far (a copy out, a
    // value read back, a finish). Both backends count the same calls, so the
    // CPU's count is the GPU's host syncs for the same work, but for one
    // case: a copy in from page-locked or managed host memory waits on CUDA
    // only (from pageable memory, what the library itself uploads from,
    // neither waits). The bench reports it per cut and per step.
    uint64_t host_waits() const { return waits_; }
    void count_wait() const { ++waits_; }
    // Throws tc::Error(Status::out_of_memory) when the space is exhausted
    // (or an allocation fault is due).
    void* allocate(size_t bytes) {
        if (allocation_fault_due())
            fail(Status::out_of_memory, "allocation of " + std::to_string(bytes) + " bytes failed (an injected fault)");
        return allocate_bytes(bytes);
    }
    virtual void deallocate(void* p) noexcept = 0;
    // A copy in, ordered after the work queued before it; host_src may be
    // reused as soon as it returns.
    virtual void to_space(void* dst, const void* host_src, size_t bytes) = 0;
    virtual void to_host(void* host_dst, const void* src, size_t bytes) const = 0;
    // A copy to the host that may still be running on return; finish() waits
    // for every one (several read-backs, one wait).
    virtual void to_host_async(void* host_dst, const void* src, size_t bytes) const { to_host(host_dst, src, bytes); }
    virtual void finish() const {}
    virtual void within(void* dst, const void* src, size_t bytes) = 0;
    virtual void zero(void* dst, size_t bytes) = 0;
    virtual bool is_host() const = 0;

protected:
    virtual void* allocate_bytes(size_t bytes) = 0;
    void count_alloc(size_t bytes) {
        in_use_ += bytes;
        if (in_use_ > peak_) peak_ = in_use_;
    }
    void count_free(size_t bytes) { in_use_ -= bytes; }

private:
    size_t in_use_ = 0, peak_ = 0;
    mutable uint64_t waits_ = 0;
};

template <class T>
class Array {
public:
    Array() = default;
    Array(Memory& mem, size_t n) : mem_(&mem), n_(n) {
        if (n) ptr_ = static_cast<T*>(mem.allocate(n * sizeof(T)));
    }
    ~Array() { release(); }
    Array(const Array&) = delete;
    Array& operator=(const Array&) = delete;
    Array(Array&& o) noexcept : mem_(o.mem_), ptr_(o.ptr_), n_(o.n_) {
        o.ptr_ = nullptr;
        o.n_ = 0;
    }
    Array& operator=(Array&& o) noexcept {
        if (this != &o) {
            release();
            mem_ = o.mem_;
            ptr_ = o.ptr_;
            n_ = o.n_;
            o.ptr_ = nullptr;
            o.n_ = 0;
        }
        return *this;
    }

    T* data() { return ptr_; }
    const T* data() const { return ptr_; }
    size_t size() const { return n_; }
    bool empty() const { return n_ == 0; }
    Memory* memory() const { return mem_; }

    void upload(const T* host, size_t count) {
        if (count) mem_->to_space(ptr_, host, count * sizeof(T));
    }
    void upload(const std::vector<T>& host) { upload(host.data(), host.size()); }
    void download(T* host, size_t count) const {
        if (count) mem_->to_host(host, ptr_, count * sizeof(T));
    }
    // As download, landing by the memory's next finish().
    void download_async(T* host, size_t count) const {
        if (count) mem_->to_host_async(host, ptr_, count * sizeof(T));
    }
    std::vector<T> to_vector() const {
        std::vector<T> h(n_);
        download(h.data(), n_);
        return h;
    }
    // Copies the first count elements of src (same space) into this array.
    void copy_from(const Array& src, size_t count) {
        if (count) mem_->within(ptr_, src.ptr_, count * sizeof(T));
    }
    void set_zero() {
        if (n_) mem_->zero(ptr_, n_ * sizeof(T));
    }

private:
    void release() {
        if (ptr_) mem_->deallocate(ptr_);
        ptr_ = nullptr;
        n_ = 0;
    }
    Memory* mem_ = nullptr;
    T* ptr_ = nullptr;
    size_t n_ = 0;
};

template <class T>
Array<T> make_array(Memory& mem, const std::vector<T>& host) {
    Array<T> a(mem, host.size());
    a.upload(host);
    return a;
}

}  // namespace tc
