// cut_timings.h - seconds spent per phase of the last cut (measured with
// device events on CUDA, the host clock on the CPU), for the benchmark.
// mapping is the refined mesh's connectivity and the node wedges; rebuild the
// final topology and constraints.
#pragma once

namespace tc {

struct CutTimings {
    double crossings = 0, cutinfo = 0, counts_scans = 0, new_nodes = 0, new_faces = 0, mapping = 0,
           rebuild = 0, total = 0;
};

}  // namespace tc
