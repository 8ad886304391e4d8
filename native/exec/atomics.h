// atomics.h - the few atomic operations element kernels may use, for host
// threads and device threads alike. Only order-independent uses are allowed
// (counts, minima) so that results stay deterministic.
#pragma once

#include <cstdint>

#include "core/hd.h"

namespace tc {

TC_HD TC_INLINE uint32_t atomic_add(uint32_t* p, uint32_t v) {
#if defined(__CUDA_ARCH__)
    return atomicAdd(p, v);
#elif defined(_MSC_VER)
    return (uint32_t)_InterlockedExchangeAdd((volatile long*)p, (long)v);
#else
    return __atomic_fetch_add(p, v, __ATOMIC_RELAXED);
#endif
}

TC_HD TC_INLINE uint32_t atomic_min(uint32_t* p, uint32_t v) {
#if defined(__CUDA_ARCH__)
    return atomicMin(p, v);
#else
    uint32_t cur = __atomic_load_n(p, __ATOMIC_RELAXED);
    while (v < cur && !__atomic_compare_exchange_n(p, &cur, v, true, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
    }
    return cur;
#endif
}

TC_HD TC_INLINE uint32_t atomic_max(uint32_t* p, uint32_t v) {
#if defined(__CUDA_ARCH__)
    return atomicMax(p, v);
#else
    uint32_t cur = __atomic_load_n(p, __ATOMIC_RELAXED);
    while (v > cur && !__atomic_compare_exchange_n(p, &cur, v, true, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
    }
    return cur;
#endif
}

TC_HD TC_INLINE uint32_t atomic_or(uint32_t* p, uint32_t v) {
#if defined(__CUDA_ARCH__)
    return atomicOr(p, v);
#else
    return __atomic_fetch_or(p, v, __ATOMIC_RELAXED);
#endif
}

}  // namespace tc
