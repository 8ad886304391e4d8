// test_heat.cpp - heat: the implicit diffusion step against a direct solve of
// the same equations (built here independently, in double), exact cooling,
// the maximum principle, melting (a radial temperature field melts a round
// hole whose rim follows the isoline through the faces), shrinking, heat
// carried across cuts, and CPU against GPU.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>

#include "remesh/knife.h"
#include "remesh_support.h"

using namespace tct;

namespace {

// Heat-only scenes: no gravity, so the cloth stays at its rest shape.
tc::SolverParams still_params() {
    tc::SolverParams p;
    p.gravity = vec3{0, 0, 0};
    return p;
}

// ... and heat that only diffuses and cools: shrinking and melting out of reach.
tc::SolverParams diffusion_params(float diffusivity, float cooling, uint32_t iterations = 8) {
    tc::SolverParams p = still_params();
    p.heat_diffusivity = diffusivity;
    p.heat_cooling = cooling;
    p.ambient_temperature = 20;
    p.melt_temperature = 1e6f;
    p.shrink_temperature = 1e5f;
    p.heat_iterations = iterations;
    return p;
}

// Every vertex's temperature through the API of the cloth.
std::vector<float> temperatures(const tc::Cloth& c) {
    std::vector<float> t(c.vertex_count());
    c.read_temperatures(t.data());
    return t;
}

// One backward-Euler heat step, solved directly:
//   (M/dt + D L + c M) T = M T0/dt + M q + c M T_amb
// L from clamped half-cotangent weights of the rest triangles, M lumped areas.
Eigen::VectorXd direct_heat_step(const tc::ClothSnapshot& s, const std::vector<double>& T0, double D, double c,
                                 double amb, double dt, const std::vector<double>& q) {
    const size_t V = s.rest.size();
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(V, V);
    Eigen::VectorXd M = Eigen::VectorXd::Zero(V);
    auto P = [&](uint32_t i) { return Eigen::Vector3d(s.rest[i].x, s.rest[i].y, s.rest[i].z); };
    for (size_t f = 0; f + 2 < s.faces.size(); f += 3) {
        const uint32_t n[3] = {s.faces[f], s.faces[f + 1], s.faces[f + 2]};
        const double area = 0.5 * (P(n[1]) - P(n[0])).cross(P(n[2]) - P(n[0])).norm();
        for (int k = 0; k < 3; ++k) {
            M[n[k]] += area / 3.0;
            // the corner k's angle weighs the opposite edge n[k+1]-n[k+2]
            const Eigen::Vector3d a = P(n[(k + 1) % 3]) - P(n[k]), b = P(n[(k + 2) % 3]) - P(n[k]);
            const double w = std::max(0.5 * a.dot(b) / a.cross(b).norm(), 0.0);
            const uint32_t i = n[(k + 1) % 3], j = n[(k + 2) % 3];
            A(i, i) += D * w;
            A(j, j) += D * w;
            A(i, j) -= D * w;
            A(j, i) -= D * w;
        }
    }
    Eigen::VectorXd rhs(V);
    for (size_t i = 0; i < V; ++i) {
        A(i, i) += M[i] / dt + c * M[i];
        rhs[i] = M[i] * (T0[i] / dt + q[i] + c * amb);
    }
    return A.ldlt().solve(rhs);
}

double hole_boundary_distance(const tc::ClothSnapshot& s, vec3 centre, double r0, double& max_dev) {
    // boundary edges of the hole: on one face only and away from the square's border
    max_dev = 0;
    int count = 0;
    for (const auto& [e, n] : undirected_edges(s.faces)) {
        if (n != 1) continue;
        for (uint32_t v : {e.first, e.second}) {
            const vec3 p = s.rest[v];
            if (p.x < 1e-4 || p.x > 1 - 1e-4 || p.y < 1e-4 || p.y > 1 - 1e-4) continue;
            const double r = std::hypot(p.x - centre.x, p.y - centre.y);
            max_dev = std::max(max_dev, std::fabs(r - r0));
            ++count;
        }
    }
    return count;
}

}  // namespace

TEST(Heat, CoolingWithoutDiffusionIsExactBackwardEuler) {
    auto be = backend_under_test();
    const tc::SolverParams p = diffusion_params(0, 0.5f);
    auto cloth = be->create_cloth(grid_mesh(8, 8, 0.2f, 3), p, tc::CutParams{});
    EXPECT_EQ(temperatures(*cloth), std::vector<float>(cloth->vertex_count(), 20.0f)) << "starts at ambient";
    cloth->set_temperatures(std::vector<float>(cloth->vertex_count(), 100.0f).data());
    const double dt = 0.1;
    for (int k = 0; k < 10; ++k) cloth->step(float(dt));
    const double expect = 20.0 + 80.0 / std::pow(1.0 + 0.5 * dt, 10);
    for (float t : temperatures(*cloth)) ASSERT_NEAR(t, expect, 1e-3);
}

TEST(Heat, DiffusionStepMatchesADirectSolve) {
    auto be = backend_under_test();
    const tc::SolverParams p = diffusion_params(0.05f, 0.1f, 64);
    auto cloth = be->create_cloth(grid_mesh(16, 16, 0.24f, 7), p, tc::CutParams{});
    const uint32_t V = cloth->vertex_count();
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 200.0f);
    std::vector<float> t0(V);
    for (float& t : t0) t = u(rng);
    cloth->set_temperatures(t0.data());
    const tc::HeatSource src{vec3{0.3f, 0.6f, 0.0f}, 0.25f, 400.0f};
    cloth->set_heat_sources({src});
    const tc::ClothSnapshot s = cloth->snapshot();
    std::vector<double> q(V), T0(t0.begin(), t0.end());
    for (uint32_t i = 0; i < V; ++i) {
        const double dx = s.x[i].x - src.c.x, dy = s.x[i].y - src.c.y, dz = s.x[i].z - src.c.z;
        const double w = (dx * dx + dy * dy + dz * dz) / (double(src.r) * src.r);
        q[i] = w < 1 ? src.rate * (1 - w) * (1 - w) : 0.0;
    }
    const double dt = 1.0 / 60.0;
    cloth->step(float(dt));
    const Eigen::VectorXd ref = direct_heat_step(s, T0, p.heat_diffusivity, p.heat_cooling, 20, dt, q);
    const std::vector<float> got = temperatures(*cloth);
    double worst = 0, moved = 0;
    for (uint32_t i = 0; i < V; ++i) {
        worst = std::max(worst, std::fabs(got[i] - ref[i]));
        moved = std::max(moved, std::fabs(ref[i] - T0[i]));
    }
    EXPECT_LT(worst, 2e-3) << "largest change in the step " << moved;
    EXPECT_GT(moved, 1.0) << "the step must do something for the comparison to mean anything";
}

TEST(Heat, DiffusionKeepsTheMaximumPrincipleAndConservesHeat) {
    auto be = backend_under_test();
    const tc::SolverParams p = diffusion_params(0.05f, 0, 32);
    auto cloth = be->create_cloth(grid_mesh(20, 20, 0.24f, 9), p, tc::CutParams{});
    const uint32_t V = cloth->vertex_count();
    const tc::ClothSnapshot s = cloth->snapshot();
    std::vector<float> t0(V);
    for (uint32_t i = 0; i < V; ++i) t0[i] = s.rest[i].x < 0.3f ? 180.0f : 20.0f;  // a hot strip
    cloth->set_temperatures(t0.data());
    std::vector<double> M(V, 0.0);
    for (size_t f = 0; f + 2 < s.faces.size(); f += 3)
        for (int k = 0; k < 3; ++k)
            M[s.faces[f + k]] += tri_area(s.rest[s.faces[f]], s.rest[s.faces[f + 1]], s.rest[s.faces[f + 2]]) / 3;
    auto heat = [&](const std::vector<float>& t) {
        double h = 0;
        for (uint32_t i = 0; i < V; ++i) h += M[i] * t[i];
        return h;
    };
    const double h0 = heat(t0);
    for (int k = 0; k < 30; ++k) cloth->step(1.0f / 30.0f);
    const std::vector<float> t = temperatures(*cloth);
    for (float x : t) {
        ASSERT_GE(x, 20.0f - 1e-3f);
        ASSERT_LE(x, 180.0f + 1e-3f);
    }
    EXPECT_NEAR(heat(t), h0, 1e-4 * h0);
    // and it did spread: the cold side warmed
    float far = 0;
    for (uint32_t i = 0; i < V; ++i)
        if (s.rest[i].x > 0.35f && s.rest[i].x < 0.45f) far = std::max(far, t[i]);
    EXPECT_GT(far, 25.0f);
}

TEST(Heat, ARadialFieldMeltsARoundHoleAlongTheIsoline) {
    auto be = backend_under_test();
    tc::SolverParams p = still_params();
    p.heat_diffusivity = 0;
    p.heat_cooling = 0;
    p.melt_temperature = 250;
    p.shrink_temperature = 200;
    p.shrink_max = 0;
    const uint32_t res = 40;
    auto cloth = be->create_cloth(grid_mesh(res, res, 0.2f, 11), p, tc::CutParams{});
    const tc::ClothSnapshot s0 = cloth->snapshot();
    const vec3 centre{0.5f, 0.5f, 0};
    const double r0 = 0.25;
    std::vector<float> t(cloth->vertex_count());
    for (size_t i = 0; i < t.size(); ++i)
        t[i] = 250.0f + 1000.0f * float(r0 - std::hypot(s0.rest[i].x - centre.x, s0.rest[i].y - centre.y));
    cloth->set_temperatures(t.data());
    cloth->step(1.0f / 60.0f);
    ASSERT_EQ(cloth->melts(), 1u);
    const tc::ClothSnapshot s = cloth->snapshot();
    expect_valid_mesh(s, total_area(s.rest, s.faces), "after the melt");
    const double pi = 3.14159265358979;
    const double hole = 1.0 - total_area(s.rest, s.faces);
    EXPECT_NEAR(hole, pi * r0 * r0, 0.03 * pi * r0 * r0) << "the hole's area is the disc's";
    // the rim lies on the circle: within the melt's snap distance (a quarter
    // of an edge, at most 1.6 cells long here) where a crossing passed
    // through a node; whole faces removed would leave it up to a cell away
    double dev = 0;
    ASSERT_GT(hole_boundary_distance(s, centre, r0, dev), 40);
    EXPECT_LT(dev, 0.25 * 1.6 / res + 1e-4);
    std::printf("melted hole: area %.5f against the disc's %.5f, rim within %.4f cells of the circle\n", hole,
                pi * r0 * r0, dev * res);
    for (size_t f = 0; f + 2 < s.faces.size(); f += 3) {
        const float c = (s.temperature[s.faces[f]] + s.temperature[s.faces[f + 1]] + s.temperature[s.faces[f + 2]]) / 3;
        ASSERT_LE(c, 250.0f + 1e-3f) << "a hot face survived";
    }
    EXPECT_EQ(cloth->pieces(nullptr), 1u);
    // nothing is left to melt: the next step changes no face
    const size_t faces = s.faces.size();
    cloth->step(1.0f / 60.0f);
    EXPECT_EQ(cloth->melts(), 1u);
    EXPECT_EQ(cloth->snapshot().faces.size(), faces);
}

TEST(Heat, AClothWhollyAboveTheMeltTemperatureMeltsAway) {
    auto be = backend_under_test();
    tc::SolverParams p = still_params();
    auto cloth = be->create_cloth(grid_mesh(6, 6), p, tc::CutParams{});
    cloth->set_temperatures(std::vector<float>(cloth->vertex_count(), 400.0f).data());
    cloth->step(1.0f / 60.0f);
    EXPECT_EQ(cloth->vertex_count(), 0u);
    EXPECT_EQ(cloth->face_count(), 0u);
    cloth->step(1.0f / 60.0f);  // an empty cloth steps, cuts and reads fine
    const vec3 pts[2] = {vec3{-1, 0.5f, 0}, vec3{2, 0.5f, 0}};
    EXPECT_EQ(cloth->cut(tc::knife_from_blade(pts, 2, vec3{0, 0, 0.1f}), true), 0u);
    EXPECT_EQ(cloth->pieces(nullptr), 0u);
}

TEST(Heat, ShrinkingScalesTheRestShapeForGoodAndKeepsTheMass) {
    auto be = backend_under_test();
    tc::SolverParams p = still_params();
    p.heat_diffusivity = 0;
    p.heat_cooling = 0;
    p.shrink_temperature = 100;
    p.melt_temperature = 200;
    p.shrink_max = 0.3f;
    auto cloth = be->create_cloth(grid_mesh(12, 12, 0.2f, 4), p, tc::CutParams{});
    const tc::ClothSnapshot s0 = cloth->snapshot();
    double m0 = 0;
    for (float m : s0.mass) m0 += m;
    cloth->set_temperatures(std::vector<float>(cloth->vertex_count(), 150.0f).data());  // halfway: 0.85
    for (int k = 0; k < 120; ++k) cloth->step(1.0f / 60.0f);
    tc::ClothSnapshot s = cloth->snapshot();
    const double want = 0.85 * 0.85;
    EXPECT_NEAR(total_area(s.x, s.faces), want, 0.02 * want);
    double m1 = 0;
    for (float m : s.mass) m1 += m;
    EXPECT_NEAR(m1, m0, 1e-5 * m0);
    for (float f : s.shrink) ASSERT_NEAR(f, 0.85f, 1e-5f);
    // cooled down again, it stays shrunk
    cloth->set_temperatures(std::vector<float>(cloth->vertex_count(), 20.0f).data());
    for (int k = 0; k < 60; ++k) cloth->step(1.0f / 60.0f);
    s = cloth->snapshot();
    EXPECT_NEAR(total_area(s.x, s.faces), want, 0.02 * want);
    EXPECT_EQ(cloth->melts(), 0u);
}

TEST(Heat, TemperaturesAreInterpolatedOntoTheVerticesOfACut) {
    auto be = backend_under_test();
    tc::SolverParams p = still_params();
    p.heat_diffusivity = 0;
    p.heat_cooling = 0;
    auto cloth = be->create_cloth(grid_mesh(10, 10, 0.2f, 2), p, tc::CutParams{});
    const tc::ClothSnapshot s0 = cloth->snapshot();
    std::vector<float> t(cloth->vertex_count());
    for (size_t i = 0; i < t.size(); ++i) t[i] = 30.0f + 40.0f * s0.rest[i].x + 20.0f * s0.rest[i].y;  // linear
    cloth->set_temperatures(t.data());
    const vec3 pts[3] = {vec3{-0.1f, 0.33f, 0}, vec3{0.55f, 0.61f, 0}, vec3{0.8f, 0.2f, 0}};
    ASSERT_GT(cloth->cut(tc::knife_from_blade(pts, 3, vec3{0, 0, 0.1f}), true), 0u);
    const tc::ClothSnapshot s = cloth->snapshot();
    ASSERT_GT(s.rest.size(), s0.rest.size());
    for (size_t i = 0; i < s.rest.size(); ++i)
        ASSERT_NEAR(s.temperature[i], 30.0f + 40.0f * s.rest[i].x + 20.0f * s.rest[i].y, 1e-3f) << "vertex " << i;
}

TEST(Heat, CpuAndGpuMeltTheSameMesh) {
    if (!tc::cuda_backend_available()) GTEST_SKIP() << "no CUDA device";
    auto cpu = tc::make_cpu_backend(0);
    auto gpu = tc::make_cuda_backend(0);
    tc::SolverParams p;  // gravity on: the cloth moves while it heats
    const tc::HostMesh m = grid_mesh(30, 30, 0.2f, 8);
    auto a = cpu->create_cloth(m, p, tc::CutParams{});
    auto b = gpu->create_cloth(m, p, tc::CutParams{});
    for (auto* c : {a.get(), b.get()}) {
        c->pin(30 * 31, m.positions[30 * 31]);
        c->pin(30 * 31 + 30, m.positions[30 * 31 + 30]);
        c->set_heat_sources({tc::HeatSource{vec3{0.5f, 0.4f, 0}, 0.3f, 3000.0f}});
    }
    for (int k = 0; k < 40; ++k) {
        a->step(1.0f / 60.0f);
        b->step(1.0f / 60.0f);
        ASSERT_EQ(a->melts(), b->melts()) << "step " << k;
        const tc::ClothSnapshot sa = a->snapshot(), sb = b->snapshot();
        ASSERT_EQ(sa.faces, sb.faces) << "step " << k;
        double dt = 0;
        for (size_t i = 0; i < sa.temperature.size(); ++i)
            dt = std::max(dt, double(std::fabs(sa.temperature[i] - sb.temperature[i])));
        ASSERT_LT(dt, 1e-2) << "step " << k;
    }
    EXPECT_GT(a->melts(), 0u) << "the scene must melt for the comparison to cover melting";
}
