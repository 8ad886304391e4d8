// step_cloths.h - many cloths of one backend stepped at once
// (Backend::step_cloths). A game has many small cloths, and a small cloth's
// frame is bound by its barriers and launches, not by its work: the GPU
// runs a 10k-face cloth's frame in about 1 ms however little it does between
// barriers, and the CPU's pool wakes its threads for every phase. So the
// cloths small enough go through pd_frames (backends/pd_frames.h, .cuh) as
// one batch: each cloth's frame on one team that is only its own (a CUDA
// block, a thread of the pool), all the teams at once, and one host wait
// for every cloth's divergence flag. What comes before and after the
// substeps (tethers, heat, tears, render targets) is each cloth's own, as in
// ClothOn::step, so each cloth ends as its own step would leave it.
//
// In:  count cloths made by this backend (ClothOn<Ex>), each once; dt.
//      min_batch: the fewest small cloths worth a batch (fewer step alone).
// Out: out[i], how cloths[i]'s step ended.
#pragma once

#include <vector>

#include "backends/cloth_on.h"

namespace tc {

// The most elements (faces + edges) of a cloth whose frame one team runs:
// past it a cloth fills the device (or the pool) on its own and steps alone.
constexpr uint32_t kBatchMaxElements = 32768;

template <class Ex>
void step_cloths_on(Ex& ex, Cloth* const* cloths, uint32_t count, float dt, StepOutcome* out, uint32_t min_batch) {
    // every host array first, so that nothing throws once a cloth has stepped
    std::vector<uint32_t> small, opened;
    std::vector<BatchedFrame> frames;
    std::vector<uint32_t> diverged;
    small.reserve(count);
    opened.reserve(count);
    frames.reserve(count);
    diverged.reserve(count);
    for (uint32_t i = 0; i < count; ++i) {
        auto* c = static_cast<ClothOn<Ex>*>(cloths[i]);
        if (c->face_count() > 0 && c->solve_elements() <= kBatchMaxElements) small.push_back(i);
    }
    if (small.size() < min_batch) small.clear();
    std::vector<uint8_t> batched(count, 0);
    for (uint32_t i : small) batched[i] = 1;
    for (uint32_t i = 0; i < count; ++i)
        if (!batched[i]) out[i] = outcome_of([&] { cloths[i]->step(dt); });
    if (small.empty()) return;

    // before the substeps, each cloth on its own; one that fails is out of the batch
    for (uint32_t i : small) {
        auto* c = static_cast<ClothOn<Ex>*>(cloths[i]);
        out[i] = outcome_of([&] {
            frames.push_back(c->batched_view(c->open_frame(dt, true)));
            opened.push_back(i);
        });
    }
    if (opened.empty()) return;

    diverged.assign(opened.size(), 0);
    double seconds = 0;
    bool ran = false;  // the frames ran to the end (a failure after it is the timing's)
    const StepOutcome solved = outcome_of([&] {
        ex.stamp(kStepBegin);
        pd_frames(ex, frames.data(), uint32_t(opened.size()), diverged.data());
        ran = true;
        ex.stamp(kStepEnd);
        seconds = ex.seconds(kStepBegin, kStepEnd);
    });
    for (size_t k = 0; k < opened.size(); ++k) {
        auto* c = static_cast<ClothOn<Ex>*>(cloths[opened[k]]);
        if (solved.status != Status::ok) {
            c->abandon_frame(ran);
            out[opened[k]] = solved;
            continue;
        }
        c->set_step_seconds(seconds);  // the batch's solve: the cloths' shares of it are not told apart
        out[opened[k]] = outcome_of([&] { c->close_frame(dt, diverged[k] != 0); });
    }
}

}  // namespace tc
