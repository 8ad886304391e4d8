// test_cut_parity.cpp - the same cuts on the CPU and on the GPU give the same
// mesh: the same counts, the same faces in the same order, the same new
// vertices (the prefix sums fix the order; both backends do the same IEEE
// operations, so the positions agree to 1e-6 m, which is what is checked).
// Skipped without a GPU.
#include "remesh_support.h"
#include "scene_obj.h"

using namespace tct;

namespace {

void expect_same(const tc::ClothSnapshot& a, const tc::ClothSnapshot& b, const std::string& where) {
    ASSERT_EQ(a.faces.size(), b.faces.size()) << where;
    ASSERT_EQ(a.x.size(), b.x.size()) << where;
    EXPECT_TRUE(a.faces == b.faces) << where << ": faces differ";
    EXPECT_TRUE(a.edges == b.edges) << where << ": edges differ";
    EXPECT_TRUE(a.edge_faces == b.edge_faces) << where << ": edge faces differ";
    EXPECT_TRUE(a.pinned == b.pinned) << where;
    double dx = 0, dr = 0;
    for (size_t i = 0; i < a.x.size(); ++i) {
        dx = std::max(dx, double(tc::length(a.x[i] - b.x[i])));
        dr = std::max(dr, double(tc::length(a.rest[i] - b.rest[i])));
    }
    EXPECT_LE(dx, 1e-6) << where << ": positions differ by " << dx;
    EXPECT_LE(dr, 1e-7) << where << ": rest positions differ by " << dr;
}

}  // namespace

TEST(CutParity, RandomCutSequencesGiveTheSameMeshOnCpuAndGpu) {
    if (!tc::cuda_backend_available()) GTEST_SKIP() << "no CUDA device";
    auto cpu = tc::make_cpu_backend(0);
    auto gpu = tc::make_cuda_backend(0);
    std::mt19937 rng(99);
    std::uniform_real_distribution<float> u(-0.2f, 1.2f);
    int compared = 0;
    for (int mesh = 0; mesh < 12; ++mesh) {
        const tc::HostMesh m = grid_mesh(10 + mesh, 10 + mesh, mesh % 2 ? 0.25f : 0.0f, mesh);
        auto a = cpu->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        auto b = gpu->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        for (int k = 0; k < 25; ++k) {
            std::vector<vec3> pts(2 + k % 3);
            for (vec3& p : pts) p = vec3{u(rng), u(rng), 0.0f};
            const tc::Knife knife = tc::knife_from_blade(pts.data(), uint32_t(pts.size()), vec3{0, 0, 0.3f});
            const uint32_t na = a->cut(knife, true), nb = b->cut(knife, true);
            ASSERT_EQ(na, nb) << "mesh " << mesh << " cut " << k;
            expect_same(a->snapshot(), b->snapshot(), "mesh " + std::to_string(mesh) + " cut " + std::to_string(k));
            std::vector<uint32_t> ia(a->vertex_count()), ib(b->vertex_count());
            ASSERT_EQ(a->pieces(ia.data()), b->pieces(ib.data()));
            EXPECT_TRUE(ia == ib);
            ++compared;
            if (HasFailure()) return;
        }
    }
    EXPECT_EQ(compared, 300);
}

TEST(CutParity, Scene16OnTheLargestMeshWhileSimulating) {
    if (!tc::cuda_backend_available()) GTEST_SKIP() << "no CUDA device";
    tc::HostMesh m;
    if (!load_scene(scene_path("cloth_38298.obj"), m)) GTEST_SKIP() << "scene not found";
    auto cpu = tc::make_cpu_backend(0);
    auto gpu = tc::make_cuda_backend(0);
    auto a = cpu->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
    auto b = gpu->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
    const float pi = 3.14159265f;
    for (int k = 0; k < 6; ++k) {
        const vec3 d{std::cos(pi * k / 6), std::sin(pi * k / 6), 0};
        const vec3 p[2] = {vec3{0.5f, 0.5f, 0} - d * 0.35f, vec3{0.5f, 0.5f, 0} + d * 0.35f};
        const tc::Knife knife = tc::knife_from_blade(p, 2, vec3{0, 0, 0.1f});
        ASSERT_EQ(a->cut(knife, true), b->cut(knife, true));
        expect_same(a->snapshot(), b->snapshot(), "scene 16 cut " + std::to_string(k));
    }
}

TEST(CutParity, AStrokeInPiecesAndATearGiveTheSameMeshOnCpuAndGpu) {
    // a drag of 60 strokes (crack tips, held strokes) in rest space, then a
    // torn hanging cloth (tips loaded, new cracks): the same faces in the
    // same order after every stroke and every step
    if (!tc::cuda_backend_available()) GTEST_SKIP() << "no CUDA device";
    tc::HostMesh m;
    if (!load_scene(scene_path("cloth_2822.obj"), m)) GTEST_SKIP() << "scene not found";
    auto cpu = tc::make_cpu_backend(0);
    auto gpu = tc::make_cuda_backend(0);
    {
        auto a = cpu->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        auto b = gpu->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        for (int i = 0; i < 60; ++i) {
            const float x0 = -0.1f + 1.2f * i / 60, x1 = -0.1f + 1.2f * (i + 1) / 60;
            const vec3 seg[2] = {{x0, 0.5f + 0.1f * std::sin(5 * x0), 0}, {x1, 0.5f + 0.1f * std::sin(5 * x1), 0}};
            const tc::Knife knife = tc::knife_from_blade(seg, 2, vec3{0, 0, 0.1f});
            ASSERT_EQ(a->cut(knife, true), b->cut(knife, true)) << "stroke " << i;
            expect_same(a->snapshot(), b->snapshot(), "stroke " + std::to_string(i));
            if (HasFailure()) return;
        }
        EXPECT_EQ(a->pieces(nullptr), 2u);
        EXPECT_EQ(b->pieces(nullptr), 2u);
    }
    tc::SolverParams sp;
    sp.tear_strain = 1.5f;
    auto a = cpu->create_cloth(m, sp, tc::CutParams{});
    auto b = gpu->create_cloth(m, sp, tc::CutParams{});
    uint32_t grab = 0;
    for (uint32_t i = 0; i < m.positions.size(); ++i) {
        if (m.positions[i].y > 1.0f - 1e-4f) {
            a->pin(i, m.positions[i]);
            b->pin(i, m.positions[i]);
        }
        if (std::fabs(m.positions[i].x - 0.5f) + 10 * m.positions[i].y <
            std::fabs(m.positions[grab].x - 0.5f) + 10 * m.positions[grab].y)
            grab = i;
    }
    a->pull(grab, vec3{0, -30, 0});
    b->pull(grab, vec3{0, -30, 0});
    for (int f = 0; f < 12; ++f) {
        a->step(1.0f / 60.0f);
        b->step(1.0f / 60.0f);
        ASSERT_EQ(a->tears(), b->tears()) << "step " << f;
        const tc::ClothSnapshot sa = a->snapshot(), sb = b->snapshot();
        ASSERT_EQ(sa.faces.size(), sb.faces.size()) << "step " << f;
        EXPECT_TRUE(sa.faces == sb.faces) << "step " << f << ": faces differ";
        if (HasFailure()) return;
    }
    EXPECT_GT(a->tears(), 0u);
}
