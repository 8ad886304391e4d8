// backend_cpu.cpp - the CPU backend: ClothOn over CpuExec (a pool of threads).
#include <chrono>
#include <cstring>
#include <string>

#include "backends/cloth_on.h"
#include "backends/pd_frame_team.h"  // the frame job CpuExec::kHasFrameKernel promises
#include "backends/pd_frames.h"
#include "backends/step_cloths.h"
#include "exec/cpu_exec.h"

namespace tc {

namespace {
class CpuBackend final : public Backend {
public:
    explicit CpuBackend(int threads) : ex_(threads) {}
    BackendStats stats() const override {
        return BackendStats{ex_.launches(), ex_.memory().host_waits(), ex_.memory().bytes_in_use(),
                            ex_.memory().peak_bytes()};
    }
    void reset_peak() override { ex_.memory().reset_peak(); }
    double copy_bandwidth() override {
        const size_t n = size_t(1) << 26;  // 64 MiB, past the caches
        Array<uint8_t> a(ex_.memory(), n), b(ex_.memory(), n);
        a.set_zero();
        uint8_t* dst = b.data();
        const uint8_t* src = a.data();
        const int chunks = ex_.threads();
        double best = 0;
        for (int rep = 0; rep < 5; ++rep) {
            const auto t0 = std::chrono::steady_clock::now();
            ex_.run_chunks(chunks, [=](int c) {
                const size_t lo = n * size_t(c) / chunks, hi = n * size_t(c + 1) / chunks;
                std::memcpy(dst + lo, src + lo, hi - lo);
            });
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            best = std::max(best, 2.0 * double(n) / s);
        }
        return best;
    }
    BackendKind kind() const override { return BackendKind::cpu; }
    std::string device_name() const override { return "CPU, " + std::to_string(ex_.threads()) + (ex_.threads() == 1 ? " thread" : " threads"); }
    // A cloth a thread pays where each alone would wake the whole pool for
    // every phase: from two cloths a thread (fewer would leave threads idle).
    void step_cloths(Cloth* const* cloths, uint32_t count, float dt, StepOutcome* out) override {
        step_cloths_on(ex_, cloths, count, dt, out, 2u * uint32_t(ex_.threads()));
    }
    std::unique_ptr<Cloth> create_cloth(const HostMesh& m, const SolverParams& sp, const CutParams& cp) override {
        return std::make_unique<ClothOn<CpuExec>>(ex_, m, sp, cp);
    }

private:
    CpuExec ex_;
};
}  // namespace

std::unique_ptr<Backend> make_cpu_backend(int threads) { return std::make_unique<CpuBackend>(threads); }

}  // namespace tc
