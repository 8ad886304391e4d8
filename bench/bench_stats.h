// bench_stats.h - medians and friends over repeated timings.
#pragma once

#include <algorithm>
#include <vector>

namespace tcb {

struct Summary {
    double median = 0, p10 = 0, p90 = 0, min = 0;
    size_t n = 0;
};

inline Summary summarize(std::vector<double> v) {
    Summary s;
    s.n = v.size();
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    auto at = [&](double q) { return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))]; };
    s.median = at(0.5);
    s.p10 = at(0.1);
    s.p90 = at(0.9);
    s.min = v.front();
    return s;
}

}  // namespace tcb
