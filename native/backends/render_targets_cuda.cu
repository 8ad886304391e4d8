// render_targets_cuda.cu - the CUDA half of render_targets.h: an OpenGL buffer
// registered as a CUDA graphics resource and mapped around each write, or a
// Vulkan / D3D12 allocation imported as CUDA external memory and mapped once,
// as a device pointer, for as long as the target lives.
#include <cuda_runtime.h>

#include <string>
#include <vector>

#include "backends/render_targets.h"

// From cuda_gl_interop.h, which needs the GL headers for one typedef (GLuint
// is an unsigned int on every platform): declared here so that the library
// builds without any GL development package. The function is in cudart.
extern "C" cudaError_t CUDARTAPI cudaGraphicsGLRegisterBuffer(struct cudaGraphicsResource** resource,
                                                              unsigned int buffer, unsigned int flags);

namespace tc {
namespace {

// A failing runtime call as a status with what the host can do about it.
void check(cudaError_t e, const char* fn, const char* what, const char* hint) {
    if (e == cudaSuccess) return;
    cudaGetLastError();
    std::string m = std::string(fn) + ": " + what + " failed: " + cudaGetErrorString(e);
    if (hint) m += std::string(" (") + hint + ")";
    fail(e == cudaErrorMemoryAllocation ? Status::out_of_memory : Status::device, m);
}

class CudaRenderTargets final : public RenderTargets {
public:
    CudaRenderTargets(int device, cudaStream_t stream) : device_(device), stream_(stream) {}
    ~CudaRenderTargets() override {
        for (Target& t : targets_) release(t);
    }

    uint32_t add(const RenderTargetDesc& in) override {
        const char* fn = "tc_cloth_add_render_target";
        RenderTargetDesc d = in;
        check_render_layout(d, fn);
        const uint64_t bytes = render_target_bytes(d);
        check(cudaSetDevice(device_), fn, "cudaSetDevice", nullptr);
        Target t;
        t.desc = d;
        if (d.kind == RenderTargetDesc::Kind::gl_buffer) {
            if (d.gl_buffer == 0) fail(Status::invalid_argument, std::string(fn) + ": gl_buffer is 0, not a buffer object");
            check(cudaGraphicsGLRegisterBuffer(&t.gl, d.gl_buffer, cudaGraphicsRegisterFlagsNone), fn,
                  "cudaGraphicsGLRegisterBuffer",
                  "is the buffer's GL context current on this thread, and on this cloth's GPU?");
            // the buffer's size, seen through one mapping
            size_t size = 0;
            void* p = nullptr;
            cudaError_t e = cudaGraphicsMapResources(1, &t.gl, stream_);
            if (e == cudaSuccess) {
                e = cudaGraphicsResourceGetMappedPointer(&p, &size, t.gl);
                const cudaError_t u = cudaGraphicsUnmapResources(1, &t.gl, stream_);
                if (e == cudaSuccess) e = u;
            }
            if (e != cudaSuccess || size < bytes) {
                release(t);
                check(e, fn, "mapping the GL buffer", nullptr);
                fail(Status::capacity_too_small, std::string(fn) + ": the GL buffer holds " + std::to_string(size) +
                                                     " bytes, the layout needs " + std::to_string(bytes));
            }
        } else {
            cudaExternalMemoryHandleDesc h{};
            switch (d.kind) {
            case RenderTargetDesc::Kind::opaque_fd:
                if (d.fd < 0) fail(Status::invalid_argument, std::string(fn) + ": memory_fd is negative");
                h.type = cudaExternalMemoryHandleTypeOpaqueFd;
                h.handle.fd = d.fd;
                break;
            case RenderTargetDesc::Kind::opaque_win32:
            case RenderTargetDesc::Kind::d3d12_resource:
                if (!d.win32_handle) fail(Status::invalid_argument, std::string(fn) + ": memory_win32_handle is NULL");
                h.type = d.kind == RenderTargetDesc::Kind::opaque_win32 ? cudaExternalMemoryHandleTypeOpaqueWin32
                                                                        : cudaExternalMemoryHandleTypeD3D12Resource;
                h.handle.win32.handle = d.win32_handle;
                break;
            default:
                fail(Status::invalid_argument, std::string(fn) + ": unknown kind " + std::to_string(uint32_t(d.kind)));
            }
            if (d.memory_offset > d.memory_size || bytes > d.memory_size - d.memory_offset)
                fail(Status::capacity_too_small, std::string(fn) + ": the layout needs " + std::to_string(bytes) +
                                                     " bytes from memory_offset " + std::to_string(d.memory_offset) +
                                                     ", memory_size is " + std::to_string(d.memory_size));
            h.size = d.memory_size;
            // a D3D12 committed resource is always a dedicated allocation
            h.flags = (d.dedicated || d.kind == RenderTargetDesc::Kind::d3d12_resource) ? cudaExternalMemoryDedicated : 0;
            check(cudaImportExternalMemory(&t.ext, &h), fn, "cudaImportExternalMemory",
                  "was the memory exported by a device of this cloth's GPU, with this size and handle type?");
            cudaExternalMemoryBufferDesc b{};
            b.offset = d.memory_offset;
            b.size = bytes;
            void* p = nullptr;
            const cudaError_t e = cudaExternalMemoryGetMappedBuffer(&p, t.ext, &b);
            t.ptr = static_cast<uint8_t*>(p);
            if (e != cudaSuccess) {
                release(t);
                check(e, fn, "cudaExternalMemoryGetMappedBuffer", nullptr);
            }
        }
        t.id = next_id_++;
        try {
            targets_.push_back(t);
        } catch (...) {
            release(t);
            throw;
        }
        return t.id;
    }

    void remove(uint32_t id) override {
        for (size_t k = 0; k < targets_.size(); ++k)
            if (targets_[k].id == id) {
                cudaSetDevice(device_);
                release(targets_[k]);
                targets_.erase(targets_.begin() + std::ptrdiff_t(k));
                return;
            }
        fail(Status::out_of_range, "tc_cloth_remove_render_target: no render target " + std::to_string(id) +
                                       " on this cloth");
    }
    bool empty() const override { return targets_.empty(); }
    bool has_external() const override {
        for (const Target& t : targets_)
            if (t.ext) return true;
        return false;
    }

    std::vector<RenderTargetView> map() override {
        const char* fn = "writing the render targets";
        gl_.clear();
        for (const Target& t : targets_)
            if (t.gl) gl_.push_back(t.gl);
        if (!gl_.empty())
            check(cudaGraphicsMapResources(int(gl_.size()), gl_.data(), stream_), fn, "cudaGraphicsMapResources",
                  "is the GL context of every GL target current on this thread?");
        std::vector<RenderTargetView> views;
        try {
            views.reserve(targets_.size());
            for (const Target& t : targets_) {
                RenderTargetView v;
                v.base = t.ptr;
                if (t.gl) {
                    void* p = nullptr;
                    size_t size = 0;
                    check(cudaGraphicsResourceGetMappedPointer(&p, &size, t.gl), fn,
                          "cudaGraphicsResourceGetMappedPointer", nullptr);
                    v.base = static_cast<uint8_t*>(p);
                }
                v.capacity = t.desc.capacity;
                v.stride = t.desc.stride;
                v.positions_offset = t.desc.positions_offset;
                v.normals_offset = t.desc.normals_offset;
                views.push_back(v);
            }
        } catch (...) {
            unmap_quietly();
            throw;
        }
        return views;
    }
    void unmap() override {
        if (gl_.empty()) return;
        const cudaError_t e = cudaGraphicsUnmapResources(int(gl_.size()), gl_.data(), stream_);
        gl_.clear();
        check(e, "writing the render targets", "cudaGraphicsUnmapResources", nullptr);
    }

private:
    struct Target {
        uint32_t id = 0;
        RenderTargetDesc desc;
        cudaGraphicsResource_t gl = nullptr;
        cudaExternalMemory_t ext = nullptr;
        uint8_t* ptr = nullptr;  // external memory's mapping
    };
    // Errors here are not reported: a host that destroyed the GL context or
    // freed the memory first leaves nothing to give back.
    static void release(Target& t) {
        if (t.gl) cudaGraphicsUnregisterResource(t.gl);
        if (t.ptr) cudaFree(t.ptr);
        if (t.ext) cudaDestroyExternalMemory(t.ext);
        cudaGetLastError();
        t.gl = nullptr;
        t.ptr = nullptr;
        t.ext = nullptr;
    }
    void unmap_quietly() {
        if (!gl_.empty()) cudaGraphicsUnmapResources(int(gl_.size()), gl_.data(), stream_);
        cudaGetLastError();
        gl_.clear();
    }

    int device_;
    cudaStream_t stream_;
    std::vector<Target> targets_;
    std::vector<cudaGraphicsResource_t> gl_;  // mapped now
    uint32_t next_id_ = 1;
};

}  // namespace

std::unique_ptr<RenderTargets> make_cuda_render_targets(int device, void* stream) {
    return std::make_unique<CudaRenderTargets>(device, static_cast<cudaStream_t>(stream));
}

}  // namespace tc
