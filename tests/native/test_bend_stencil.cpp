// test_bend_stencil.cpp - the flat hinges folded into per-vertex stencils
// (solver/bend_stencil.h): for any positions, a vertex's stencil sum must be
// the sum of its flat hinges' terms -w K_v (sum_j K_j x_j) computed hinge by
// hinge; on flat cloths (grids, an irregular disc, cut meshes with snapped
// nodes and new borders) every hinge folds, on a curved one none does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "backends/cloth_setup.h"
#include "exec/cpu_exec.h"
#include "remesh/knife.h"
#include "test_support.h"

using namespace tc_test;

namespace {

struct StencilCheck {
    uint32_t flat = 0, curved = 0;  // interior hinges of each kind
    double worst = 0.0;             // largest |stencil - hinges| over |hinges| + scale
};

// The state's stencils against the hinges' terms at positions jiggled in 3-D.
StencilCheck check_stencil(const tc::HostMesh& m, uint32_t seed) {
    tc::CpuExec ex(2);
    const tc::SolverParams p;
    tc::ClothState st = tc::upload_state(ex, m, p, vec3{0, 0, 0});
    const tc::Constraints& c = st.con;
    const uint32_t V = st.vertex_count, E = st.topo.edge_count;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> U(-0.02f, 0.02f);
    std::vector<vec3> x(V);
    for (uint32_t i = 0; i < V; ++i) x[i] = st.rest.data()[i] + vec3{U(rng), U(rng), 5.0f * U(rng)};
    StencilCheck out;
    std::vector<double> want(3 * size_t(V), 0.0);
    double scale = 0.0;
    for (uint32_t e = 0; e < E; ++e) {
        if (c.hinge_weight.data()[e] == 0.0f) continue;  // a border edge
        if (c.hinge_rest.data()[e] != 0.0f) {
            ++out.curved;
            continue;
        }
        ++out.flat;
        const uint32_t u[4] = {st.topo.edges.data()[2 * e], st.topo.edges.data()[2 * e + 1],
                               c.hinge_opposite.data()[2 * e], c.hinge_opposite.data()[2 * e + 1]};
        const float* K = c.hinge_k.data() + 4 * e;
        double q[3] = {0, 0, 0};
        for (int k = 0; k < 4; ++k) {
            q[0] += double(K[k]) * x[u[k]].x;
            q[1] += double(K[k]) * x[u[k]].y;
            q[2] += double(K[k]) * x[u[k]].z;
        }
        for (int k = 0; k < 4; ++k)
            for (int d = 0; d < 3; ++d) {
                const double t = -double(c.hinge_weight.data()[e]) * K[k] * q[d];
                want[3 * u[k] + d] += t;
                scale = std::max(scale, std::fabs(t));
            }
    }
    const uint32_t* coff = st.topo.corner_offsets.data();
    for (uint32_t v = 0; v < V; ++v) {
        const uint32_t base = 3 * coff[v] + v, n = c.bend_count.data()[v];
        EXPECT_LE(n, 1 + 3 * (coff[v + 1] - coff[v])) << "vertex " << v << " overflows its room";
        double got[3] = {0, 0, 0};
        for (uint32_t i = base; i < base + n; ++i) {
            const uint32_t j = c.bend_vertex.data()[i];
            EXPECT_LT(j, V);
            const double w = c.bend_weight.data()[i];
            got[0] += w * x[j].x;
            got[1] += w * x[j].y;
            got[2] += w * x[j].z;
        }
        for (int d = 0; d < 3; ++d)
            out.worst = std::max(out.worst, std::fabs(got[d] - want[3 * v + d]) / (std::fabs(want[3 * v + d]) + scale));
    }
    return out;
}

// The rest shape and faces of a cloth after its cuts, as a mesh.
tc::HostMesh rest_mesh(tc::Cloth& c) {
    const tc::ClothSnapshot s = c.snapshot();
    tc::HostMesh m;
    m.positions = s.rest;
    m.uvs = s.uv;
    m.faces = s.faces;
    return m;
}

}  // namespace

TEST(BendStencil, EqualsTheFlatHingesTermsOnFlatCloths) {
    const tc::HostMesh meshes[] = {jittered_grid(12, 0.3f, 3), shuffled(irregular_disc(4, 8), 2)};
    for (const tc::HostMesh& m : meshes) {
        const StencilCheck r = check_stencil(m, 11);
        EXPECT_GT(r.flat, 0u);
        EXPECT_EQ(r.curved, 0u) << "a flat cloth's hinges all fold";
        EXPECT_LT(r.worst, 1e-5);
    }
}

TEST(BendStencil, EqualsTheFlatHingesTermsAfterCuts) {
    // Cuts make the vertices a stencil is hardest on: snapped nodes of many
    // faces, new borders, fans split in two, slits that end inside.
    auto be = tc::make_cpu_backend(2);
    auto cloth = be->create_cloth(jittered_grid(16, 0.3f, 5), tc::SolverParams{}, tc::CutParams{});
    const vec3 lines[][2] = {{{-0.1f, 0.37f, 0}, {1.1f, 0.61f, 0}},
                             {{0.43f, -0.1f, 0}, {0.52f, 1.1f, 0}},
                             {{0.2f, 0.2f, 0}, {0.7f, 0.8f, 0}},     // a slit, both ends inside
                             {{0.05f, 0.9f, 0}, {0.9f, 0.12f, 0}}};  // through the crossings
    for (const auto& l : lines) {
        ASSERT_GT(cloth->cut(tc::knife_from_blade(l, 2, vec3{0, 0, 0.2f}), true), 0u);
        const StencilCheck r = check_stencil(rest_mesh(*cloth), 17);
        EXPECT_EQ(r.curved, 0u);
        EXPECT_LT(r.worst, 1e-5);
    }
}

TEST(BendStencil, CurvedHingesKeepTheirProjection) {
    // A cloth made curved keeps its rest curvature: no hinge folds, and the
    // stencils are empty; a cloth that is flat but for one bump folds the rest.
    tc::HostMesh bowl = jittered_grid(10, 0.2f, 4);  // curved the same way everywhere
    for (vec3& p : bowl.positions) p.z = 0.5f * ((p.x - 0.5f) * (p.x - 0.5f) + (p.y - 0.5f) * (p.y - 0.5f));
    const StencilCheck curved = check_stencil(bowl, 5);
    EXPECT_EQ(curved.flat, 0u);
    EXPECT_GT(curved.curved, 0u);
    tc::HostMesh bump = jittered_grid(10, 0.2f, 4);
    bump.positions[5 * 11 + 5].z = 0.02f;  // one interior vertex lifted
    const StencilCheck mixed = check_stencil(bump, 6);
    EXPECT_GT(mixed.flat, 0u);
    EXPECT_GT(mixed.curved, 0u);
    EXPECT_LT(mixed.worst, 1e-5);
}
