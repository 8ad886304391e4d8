// test_backend_parity.cpp - the CPU and CUDA backends run the same scene to the
// same result: identical topology arrays, positions within a small tolerance
// (the library builds CPU code with -ffp-contract=off and CUDA with
// --fmad=false, so the two do the same IEEE operations; only the order of a
// few reductions and libm/intrinsic last-bit differences may remain).
// Skipped where no CUDA device is usable.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_support.h"

using namespace tc_test;

namespace {
constexpr double kPositionTolerance = 1e-4;  // metres, max abs difference

struct SceneResult {
    tc::ClothSnapshot s;
    std::vector<uint32_t> ids;
    uint32_t pieces = 0;
};

SceneResult run_scene(tc::Backend& be, const tc::HostMesh& m, int steps) {
    const tc::SolverParams p;  // defaults
    auto cloth = be.create_cloth(m, p, tc::CutParams{});
    const uint32_t res = 24, n = res + 1;
    cloth->pin(res * n, m.positions[res * n]);
    cloth->pin(res * n + res, m.positions[res * n + res]);
    for (int k = 0; k < steps; ++k) cloth->step(1.0f / 60.0f);
    SceneResult r;
    r.s = cloth->snapshot();
    r.ids.resize(cloth->vertex_count());
    r.pieces = cloth->pieces(r.ids.data());
    return r;
}
}  // namespace

TEST(BackendParity, CpuAndCudaAgree) {
    if (!tc::cuda_backend_available()) GTEST_SKIP() << "no usable CUDA device in this build or machine";
    auto cpu = tc::make_cpu_backend(0);
    auto gpu = tc::make_cuda_backend(0);
    ASSERT_EQ(gpu->kind(), tc::BackendKind::cuda);
    // 24x24 grid hanging in the XZ plane (so that it swings out of plane),
    // pinned at two corners, 60 steps of 1/60 s with default parameters.
    const tc::HostMesh m = tc::make_grid(1.0f, 1.0f, 24, 24, vec3{0, 1, 0}, vec3{1, 0, 0}, vec3{0, 0, 1});
    for (int steps : {1, 60}) {
        const SceneResult a = run_scene(*cpu, m, steps), b = run_scene(*gpu, m, steps);
        EXPECT_EQ(a.s.faces, b.s.faces);
        EXPECT_EQ(a.s.edges, b.s.edges);
        EXPECT_EQ(a.s.edge_faces, b.s.edge_faces);
        EXPECT_EQ(a.s.face_edges, b.s.face_edges);
        EXPECT_EQ(a.pieces, b.pieces);
        EXPECT_EQ(a.ids, b.ids);
        ASSERT_EQ(a.s.mass.size(), b.s.mass.size());
        double dmass = 0;
        for (size_t i = 0; i < a.s.mass.size(); ++i)
            dmass = std::max(dmass, std::fabs(double(a.s.mass[i]) - b.s.mass[i]) / a.s.mass[i]);
        const double dx = max_abs_diff(a.s.x, b.s.x), dv = max_abs_diff(a.s.v, b.s.v);
        double travel = 0;
        for (size_t i = 0; i < m.positions.size(); ++i) travel = std::max(travel, (E(a.s.x[i]) - E(m.positions[i])).norm());
        std::printf("[ parity ] %s vs CPU, %d steps: max |dx| = %.3g m (max travel %.3f m), max |dv| = %.3g m/s, "
                    "max rel |dm| = %.3g\n",
                    gpu->device_name().c_str(), steps, dx, travel, dv, dmass);
        EXPECT_LT(dx, kPositionTolerance);
        EXPECT_LT(dmass, 1e-6);
        EXPECT_GT(travel, steps > 1 ? 0.1 : 0.0);
    }
}

// The backend under test (TC_TEST_BACKEND) is the one asked for.
TEST(BackendParity, TestBackendIsTheRequestedOne) {
    if (test_backend_name() == "cuda" && !tc::cuda_backend_available())
        GTEST_SKIP() << "TC_TEST_BACKEND=cuda but no usable CUDA device";
    auto be = make_test_backend();
    EXPECT_EQ(be->kind(), test_backend_name() == "cuda" ? tc::BackendKind::cuda : tc::BackendKind::cpu);
    EXPECT_FALSE(be->device_name().empty());
}
