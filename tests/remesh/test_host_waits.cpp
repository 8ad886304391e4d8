// test_host_waits.cpp - the host's waits (host syncs on CUDA) a step and a
// cut make, counted by the backend's memory (Memory::host_waits): a step
// waits once (its divergence check), a cut no more than its stages' counts
// need (3 today: docs/performance.md names them), and the CUDA backend
// counts what the CPU backend counts for the same work.
#include "remesh_support.h"
#include "scene_obj.h"

using namespace tct;

namespace {

struct Waits {
    uint64_t step = 0, cut = 0;
    uint32_t faces_cut = 0;
};

// A hanging cloth stepped twice (its tethers built), then one step and one
// cut across it, each counted.
Waits count_waits(tc::Backend& be, const tc::HostMesh& m) {
    tc::SolverParams sp;
    auto c = be.create_cloth(m, sp, tc::CutParams{});
    uint32_t left = 0, right = 0;
    for (uint32_t i = 0; i < m.positions.size(); ++i) {
        const vec3 p = m.positions[i];
        if (p.y - p.x > m.positions[left].y - m.positions[left].x) left = i;
        if (p.y + p.x > m.positions[right].y + m.positions[right].x) right = i;
    }
    c->pin(left, m.positions[left]);
    c->pin(right, m.positions[right]);
    c->step(1.0f / 60.0f);
    c->step(1.0f / 60.0f);
    Waits w;
    uint64_t w0 = be.stats().host_waits;
    c->step(1.0f / 60.0f);
    w.step = be.stats().host_waits - w0;
    const vec3 knife[2] = {{-0.1f, 0.55f, 0}, {1.1f, 0.55f, 0}};
    w0 = be.stats().host_waits;
    w.faces_cut = c->cut(tc::knife_from_blade(knife, 2, vec3{0, 0, 0.1f}), true);
    w.cut = be.stats().host_waits - w0;
    return w;
}

tc::HostMesh waits_mesh() {
    tc::HostMesh m;
    if (!load_scene(scene_path("cloth_2822.obj"), m)) m = grid_mesh(24, 24, 0.2f, 3);
    return m;
}

}  // namespace

TEST(HostWaits, AStepWaitsOnceAndACutNoMoreThanItsCounts) {
    auto be = backend_under_test();
    const Waits w = count_waits(*be, waits_mesh());
    ASSERT_GT(w.faces_cut, 0u);
    EXPECT_EQ(w.step, 1u);
    EXPECT_GE(w.cut, 1u);  // at the least the refinement's totals (with the count of faces cut)
    EXPECT_LE(w.cut, 3u);  // a stage that adds a sync fails here (the target is 2: docs/performance.md)
    std::printf("host waits: %llu a step, %llu a cut\n", (unsigned long long)w.step, (unsigned long long)w.cut);
}

TEST(HostWaits, TheCudaBackendWaitsAsOftenAsTheCpuBackend) {
    const char* which = std::getenv("TC_TEST_BACKEND");
    if (!which || std::string(which) != "cuda") GTEST_SKIP() << "runs where TC_TEST_BACKEND=cuda";
    auto be = backend_under_test();
    auto cpu = tc::make_cpu_backend(2);
    const tc::HostMesh m = waits_mesh();
    const Waits a = count_waits(*be, m), b = count_waits(*cpu, m);
    EXPECT_EQ(a.faces_cut, b.faces_cut);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.cut, b.cut);
}
