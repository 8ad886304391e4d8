// status.h - what went wrong, as the native code reports it. The numbers are
// the C API's tc_status values (capi/src/api_guard.h checks each one), so the
// boundary converts by a cast; core itself knows nothing of the public header.
#pragma once

#include <cstdint>

namespace tc {

enum class Status : int32_t {
    ok = 0,
    null_pointer = 1,
    invalid_handle = 2,
    invalid_argument = 3,
    non_finite = 4,
    out_of_range = 5,
    capacity_too_small = 6,
    struct_size = 7,
    invalid_mesh = 8,
    degenerate_triangle = 9,
    non_manifold = 10,
    backend_unavailable = 11,
    out_of_memory = 12,
    diverged = 13,
    device = 14,
    internal = 15,
    budget = 16,
};

}  // namespace tc
