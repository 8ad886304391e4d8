// sample_util.h - what the sample programs share: status checks that print
// tc_last_error and exit, and small lookups.
#pragma once

#include <tearcloth.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

[[noreturn]] inline void fail_tc(const char* call, tc_status status) {
    std::fflush(stdout);
    std::fprintf(stderr, "error: %s failed: %s (%d): %s\n", call, tc_status_string(status), int(status),
                 tc_last_error());
    std::exit(1);
}
#define TC_CHECK(call)                               \
    do {                                             \
        const tc_status tc_check_status_ = (call);   \
        if (tc_check_status_ != TC_OK) fail_tc(#call, tc_check_status_); \
    } while (0)

[[noreturn]] inline void fail(const std::string& message) {
    std::fflush(stdout);
    std::fprintf(stderr, "error: %s\n", message.c_str());
    std::exit(1);
}

inline const char* backend_name(tc_backend b) {
    return b == TC_BACKEND_CPU ? "cpu" : b == TC_BACKEND_CUDA ? "cuda" : "auto";
}

// Index of the vertex nearest to p.
inline uint32_t nearest_vertex(const std::vector<float>& xyz, const std::array<float, 3>& p) {
    uint32_t best = 0;
    double best_d = INFINITY;
    for (uint32_t i = 0; i < xyz.size() / 3; ++i) {
        double d = 0;
        for (int k = 0; k < 3; ++k) d += (double(xyz[3 * i + k]) - p[k]) * (double(xyz[3 * i + k]) - p[k]);
        if (d < best_d) best_d = d, best = i;
    }
    return best;
}

