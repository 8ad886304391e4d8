// Summary statistics of per-frame wall times.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <vector>

struct FrameStats {
    size_t count = 0;
    double median = 0, mean = 0, p95 = 0, min = 0, max = 0;
};

// Statistics of samples[skip:] (all samples if there are no more than skip).
inline FrameStats frame_stats(const std::vector<double>& samples, size_t skip) {
    std::vector<double> s(samples.size() > skip ? samples.begin() + std::ptrdiff_t(skip) : samples.begin(),
                          samples.end());
    FrameStats r;
    r.count = s.size();
    if (s.empty()) return r;
    std::sort(s.begin(), s.end());
    const size_t n = s.size();
    r.median = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
    r.mean = std::accumulate(s.begin(), s.end(), 0.0) / double(n);
    r.p95 = s[size_t(std::ceil(0.95 * double(n))) - 1];  // nearest rank
    r.min = s.front();
    r.max = s.back();
    return r;
}
