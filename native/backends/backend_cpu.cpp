// backend_cpu.cpp - the CPU backend: ClothOn over CpuExec (a pool of threads).
#include <string>

#include "backends/cloth_on.h"
#include "exec/cpu_exec.h"

namespace tc {

namespace {
class CpuBackend final : public Backend {
public:
    explicit CpuBackend(int threads) : ex_(threads) {}
    tc_backend kind() const override { return TC_BACKEND_CPU; }
    std::string device_name() const override { return "CPU, " + std::to_string(ex_.threads()) + " threads"; }
    std::unique_ptr<Cloth> create_cloth(const HostMesh& m, const SolverParams& sp, const CutParams& cp) override {
        return std::make_unique<ClothOn<CpuExec>>(ex_, m, sp, cp);
    }

private:
    CpuExec ex_;
};
}  // namespace

std::unique_ptr<Backend> make_cpu_backend(int threads) { return std::make_unique<CpuBackend>(threads); }

}  // namespace tc
