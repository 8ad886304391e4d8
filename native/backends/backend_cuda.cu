// backend_cuda.cu - the CUDA backend: ClothOn over CudaExec, one stream per context.
#include <cuda_runtime.h>

#include <string>

#include "exec/cuda_exec.cuh"
#include "backends/pd_frame_persistent.cuh"  // the frame kernel CudaExec::kHasFrameKernel promises
#include "backends/cloth_on.h"
#include "backends/pd_frames.cuh"
#include "backends/step_cloths.h"

namespace tc {

namespace {
// Owns the stream; declared first in CudaBackend so that it outlives the
// executor (whose memory cache synchronizes the stream when released).
struct OwnedStream {
    cudaStream_t s;
    ~OwnedStream() { cudaStreamDestroy(s); }
};

class CudaBackend final : public Backend {
public:
    CudaBackend(int device, cudaStream_t stream) : stream_{stream}, ex_(device, stream) {
        cudaDeviceProp prop{};
        if (cudaGetDeviceProperties(&prop, device) == cudaSuccess) name_ = prop.name;
    }
    ~CudaBackend() override {
        try {
            ex_.sync();
        } catch (...) {
        }
    }
    BackendStats stats() const override {
        return BackendStats{ex_.launches(), ex_.memory().host_waits(), ex_.memory().bytes_in_use(),
                            ex_.memory().peak_bytes()};
    }
    void reset_peak() override { ex_.memory().reset_peak(); }
    double copy_bandwidth() override {
        ex_.activate();
        const size_t n = size_t(1) << 29;  // 512 MiB
        Array<uint8_t> a(ex_.memory(), n), b(ex_.memory(), n);
        a.set_zero();
        double best = 0;
        for (int rep = 0; rep < 6; ++rep) {
            ex_.stamp(kProbeBegin);
            b.copy_from(a, n);
            ex_.stamp(kProbeEnd);
            if (rep) best = std::max(best, 2.0 * double(n) / ex_.seconds(kProbeBegin, kProbeEnd));
        }
        return best;
    }
    BackendKind kind() const override { return BackendKind::cuda; }
    std::string device_name() const override { return name_; }
    void step_cloths(Cloth* const* cloths, uint32_t count, float dt, StepOutcome* out) override {
        ex_.activate();
        step_cloths_on(ex_, cloths, count, dt, out, 2u);
    }
    std::unique_ptr<Cloth> create_cloth(const HostMesh& m, const SolverParams& sp, const CutParams& cp) override {
        ex_.activate();
        return std::make_unique<ClothOn<CudaExec>>(ex_, m, sp, cp);
    }

private:
    OwnedStream stream_;
    CudaExec ex_;
    std::string name_ = "CUDA device";
};
}  // namespace

bool cuda_backend_available() {
    int n = 0;
    if (cudaGetDeviceCount(&n) != cudaSuccess) {
        cudaGetLastError();
        return false;
    }
    return n > 0;
}

std::unique_ptr<Backend> make_cuda_backend(int device) {
    int n = 0;
    if (cudaGetDeviceCount(&n) != cudaSuccess || n == 0) {
        cudaGetLastError();
        fail(Status::backend_unavailable, "no usable CUDA device is present");
    }
    if (device < 0 || device >= n)
        fail(Status::backend_unavailable,
             "CUDA device " + std::to_string(device) + " does not exist (" + std::to_string(n) + " present)");
    TC_CUDA(cudaSetDevice(device));
    cudaStream_t s = nullptr;
    TC_CUDA(cudaStreamCreateWithFlags(&s, cudaStreamNonBlocking));
    return std::make_unique<CudaBackend>(device, s);
}

}  // namespace tc
