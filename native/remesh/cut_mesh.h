// cut_mesh.h - the cut pipeline (placeholder until the remesh stages land).
#pragma once

#include "core/cloth.h"
#include "core/cloth_state.h"
#include "remesh/knife.h"

namespace tc {

struct CutResult {
    uint32_t faces_cut = 0;
    ClothState state;
};

template <class Ex>
CutResult cut_mesh(Ex&, const ClothState&, const Knife&, bool, const CutParams&, const SolverParams&, CutTimings&) {
    return CutResult{};
}

}  // namespace tc
