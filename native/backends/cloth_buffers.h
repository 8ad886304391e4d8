// cloth_buffers.h - what a cloth hands its renderer: its world positions and
// normals in the backend's own memory (map: host pointers on the CPU, device
// pointers on CUDA), and the renderer's buffers it writes into after every
// step and cut (render targets, CUDA only: render_targets.h).
//
// In:  ClothState (#V positions in the local frame, #F by 3 faces), the
//      local frame's anchor in the world.
// Out: MappedBuffers (#V world positions, #V unit normals, #F by 3 indices),
//      valid until the next call that changes the cloth; the targets' bytes.
//
// Threading: as the cloth's, one thread at a time.
#pragma once

#include <memory>
#include <vector>

#include "backends/cloth.h"
#include "backends/render_targets.h"
#include "core/cloth_state.h"
#include "solver/vertex_normals.h"

namespace tc {

template <class Ex>
class ClothBuffers {
public:
    MappedBuffers map(Ex& ex, const ClothState& st, vec3 anchor) {
        const uint32_t V = st.vertex_count;
        if (mapped_x_.size() != V) {
            mapped_x_ = Array<vec3>(ex.memory(), V);
            mapped_n_ = Array<vec3>(ex.memory(), V);
        }
        const vec3* x = st.x.data();
        vec3* world = mapped_x_.data();
        ex.for_each(V, [=] TC_HD(uint32_t i) { world[i] = x[i] + anchor; });
        vertex_normals(ex, st, mapped_n_.data());
        MappedBuffers m;
        m.positions = mapped_x_.data();
        m.normals = mapped_n_.data();
        m.indices = st.faces.data();
        m.vertex_count = V;
        m.face_count = st.face_count;
        m.device = Ex::is_device;
        if constexpr (Ex::is_device) {
            m.stream = static_cast<void*>(ex.stream());
            m.device_ordinal = ex.device();
        }
        return m;
    }

    // Written once on adding, so the buffer holds the cloth from then on;
    // a target that fails its first write is not kept.
    uint32_t add_target(Ex& ex, const ClothState& st, vec3 anchor, const RenderTargetDesc& d) {
        if constexpr (Ex::is_device) {
            if (!targets_) targets_ = make_cuda_render_targets(ex.device(), static_cast<void*>(ex.stream()));
            const uint32_t id = targets_->add(d);
            try {
                write_targets(ex, st, anchor);
            } catch (...) {
                targets_->remove(id);
                throw;
            }
            return id;
        } else {
            (void)ex, (void)st, (void)anchor, (void)d;
            fail(Status::backend_unavailable,
                 "tc_cloth_add_render_target: render targets need the CUDA backend; on the CPU backend "
                 "tc_cloth_map_buffers gives host pointers to upload from");
        }
    }
    void remove_target(uint32_t id) {
        if (!targets_) fail(Status::out_of_range, "tc_cloth_remove_render_target: the cloth has no render targets");
        targets_->remove(id);
    }

    // GL targets are unmapped after the writes, on the stream; external
    // memory has no such order, so the host waits for the writes.
    void write_targets(Ex& ex, const ClothState& st, vec3 anchor) {
        if (!targets_ || targets_->empty()) return;
        const uint32_t V = st.vertex_count;
        if (render_n_.size() != V) render_n_ = Array<vec3>(ex.memory(), V);
        vertex_normals(ex, st, render_n_.data());
        const std::vector<RenderTargetView> views = targets_->map();
        try {
            write_render_views(ex, views, V, st.x.data(), anchor, render_n_.data());
        } catch (...) {
            try {
                targets_->unmap();
            } catch (...) {
            }
            throw;
        }
        targets_->unmap();
        if (targets_->has_external()) ex.sync();
    }

private:
    Array<vec3> mapped_x_, mapped_n_;  // map's world positions and normals
    Array<vec3> render_n_;             // the normals written into the render targets
    std::unique_ptr<RenderTargets> targets_;
};

}  // namespace tc
