// stamps.h - the named points in the work that phase timing marks
// (ex.stamp(s); ex.seconds(a, b) is the time between two), one list for
// every stage and caller so that no two reuse a slot.
#pragma once

namespace tc {

enum Stamp : int {
    // a cut (remesh/cut_mesh.h, remesh/refine_mesh.h), in the order they come
    kCutBegin = 0,
    kCutCrossings,  // edge crossings and snapped nodes
    kCutInfo,       // face codes
    kCutRefined,    // the refined mesh's faces
    kCutRefinedTopology,
    kCutWedges,
    kCutGathered,
    kCutEnd,
    // a step's solve (backends/cloth_on.h)
    kStepBegin,
    kStepEnd,
    // inside refine_mesh
    kCutCounts,  // counts and scans
    kCutNodes,   // new nodes
    // heat, the bandwidth probe, the tethers
    kHeatBegin,
    kHeatEnd,
    kProbeBegin,
    kProbeEnd,
    kTethersBegin,
    kTethersEnd,
    kStampCount
};

}  // namespace tc
