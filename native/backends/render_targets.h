// render_targets.h - a renderer's own vertex buffers, which a cloth writes its
// world positions and normals into after every step and cut, GPU to GPU with
// no copy through host memory: OpenGL buffer objects (CUDA-OpenGL interop)
// and memory that Vulkan or D3D12 exported (CUDA external memory). The CUDA
// half is render_targets_cuda.cu; the CPU backend has none (a CPU host
// uploads from Cloth::map_buffers, which is host memory there).
//
// Threading: as the cloth's, one thread at a time. An OpenGL target also
// needs its GL context (or one sharing objects with it) current on the
// thread of every call that writes or removes it: CUDA maps the buffer
// through that context.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/hd.h"
#include "core/math.h"

namespace tc {

constexpr uint32_t kNoAttribute = 0xffffffffu;  // an attribute the target does not take

struct RenderTargetDesc {
    enum class Kind : uint32_t { gl_buffer = 1, opaque_fd = 2, opaque_win32 = 3, d3d12_resource = 4 };
    Kind kind = Kind::gl_buffer;
    uint32_t gl_buffer = 0;          // gl_buffer: the buffer object's name
    int fd = -1;                     // opaque_fd: the exported memory
    void* win32_handle = nullptr;    // opaque_win32, d3d12_resource
    uint64_t memory_size = 0;        // external memory: bytes of the whole allocation
    uint64_t memory_offset = 0;      // external memory: where the vertex buffer starts in it
    bool dedicated = false;          // external memory: a dedicated allocation
    // The layout: vertex i's position (3 floats) at byte
    // i * stride + positions_offset, its normal at i * stride + normals_offset.
    uint32_t capacity = 0;           // vertices the buffer holds
    uint32_t stride = 0;
    uint32_t positions_offset = 0;
    uint32_t normals_offset = kNoAttribute;
};

// Checks a layout and fills stride 0 in (the attributes packed): an
// attribute is 12 bytes at a 4-byte aligned offset inside the stride, and
// the two do not overlap. `fn` names the caller in the message.
inline void check_render_layout(RenderTargetDesc& d, const char* fn) {
    const auto bad = [&](const std::string& why) { fail(Status::invalid_argument, std::string(fn) + ": " + why); };
    const bool pos = d.positions_offset != kNoAttribute, nrm = d.normals_offset != kNoAttribute;
    if (!pos && !nrm) bad("the target takes neither positions nor normals (both offsets TC_RENDER_NO_ATTRIBUTE)");
    if (d.capacity == 0) bad("capacity_vertices is 0");
    if (d.stride == 0) d.stride = 12u * (uint32_t(pos) + uint32_t(nrm));
    if (d.stride % 4 || (pos && d.positions_offset % 4) || (nrm && d.normals_offset % 4))
        bad("stride_bytes and the offsets must be multiples of 4 (floats)");
    if ((pos && uint64_t(d.positions_offset) + 12 > d.stride) || (nrm && uint64_t(d.normals_offset) + 12 > d.stride))
        bad("an attribute (12 bytes) reaches past stride_bytes " + std::to_string(d.stride));
    if (pos && nrm && d.positions_offset < d.normals_offset + 12 && d.normals_offset < d.positions_offset + 12)
        bad("the positions and the normals overlap");
}

// The bytes a target's vertices span: the last vertex needs only up to the
// end of its last attribute.
inline uint64_t render_target_bytes(const RenderTargetDesc& d) {
    uint32_t end = 0;
    if (d.positions_offset != kNoAttribute) end = d.positions_offset + 12;
    if (d.normals_offset != kNoAttribute && d.normals_offset + 12 > end) end = d.normals_offset + 12;
    return uint64_t(d.capacity - 1) * d.stride + end;
}

// Where one target's vertices lie while the targets are mapped.
struct RenderTargetView {
    uint8_t* base = nullptr;
    uint32_t capacity = 0, stride = 0, positions_offset = kNoAttribute, normals_offset = kNoAttribute;
};

// One pass a target: vertex i's world position (x[i] + anchor) and normal
// into each view, for the first min(V, capacity) vertices.
// In: #V positions in the cloth's local frame, its anchor, #V unit normals.
template <class Ex>
void write_render_views(Ex& ex, const std::vector<RenderTargetView>& views, uint32_t V, const vec3* x, vec3 anchor,
                        const vec3* normals) {
    for (const RenderTargetView& t : views)
        ex.for_each(V < t.capacity ? V : t.capacity, [=] TC_HD(uint32_t i) {
            uint8_t* vertex = t.base + size_t(i) * t.stride;
            if (t.positions_offset != kNoAttribute) {
                const vec3 w = x[i] + anchor;
                float* q = reinterpret_cast<float*>(vertex + t.positions_offset);
                q[0] = w.x, q[1] = w.y, q[2] = w.z;
            }
            if (t.normals_offset != kNoAttribute) {
                float* q = reinterpret_cast<float*>(vertex + t.normals_offset);
                q[0] = normals[i].x, q[1] = normals[i].y, q[2] = normals[i].z;
            }
        });
}

// The targets of one cloth, on its device and stream.
class RenderTargets {
public:
    virtual ~RenderTargets() = default;
    // Registers or imports the buffer; returns its id (from 1). On failure
    // nothing is kept and an imported handle stays the caller's.
    virtual uint32_t add(const RenderTargetDesc& d) = 0;
    virtual void remove(uint32_t id) = 0;  // out_of_range for an id not added
    virtual bool empty() const = 0;
    // Maps every target for the writes queued next on the stream; unmap()
    // after them: OpenGL work issued later sees the writes.
    virtual std::vector<RenderTargetView> map() = 0;
    virtual void unmap() = 0;
    // Whether a target is external memory, which has no unmap to order the
    // graphics API after the writes: the caller waits for the stream.
    virtual bool has_external() const = 0;
};

// The CUDA half (render_targets_cuda.cu): stream is the cloth's cudaStream_t.
std::unique_ptr<RenderTargets> make_cuda_render_targets(int device, void* stream);

}  // namespace tc
