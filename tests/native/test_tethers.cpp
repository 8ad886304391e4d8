// test_tethers.cpp - tethers: their lengths are the shortest rest paths over
// the edges to the nearest pin (an independent Dijkstra in double here), they
// hold a hanging cloth near its rest size at any resolution, a piece cut off
// from the pins has none, and a cut lengthens the paths around it.
#include <gtest/gtest.h>

#include <queue>

#include "core/topology.h"
#include "remesh/knife.h"
#include "test_support.h"

using namespace tc_test;

namespace {

// Multi-source Dijkstra over the mesh's edges, rest lengths in double.
std::vector<double> shortest_paths(const tc::ClothSnapshot& s) {
    const size_t V = s.rest.size();
    std::vector<std::vector<std::pair<uint32_t, double>>> adj(V);
    for (size_t f = 0; f + 2 < s.faces.size(); f += 3)
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = s.faces[f + k], b = s.faces[f + (k + 1) % 3];
            const double l = (E(s.rest[a]) - E(s.rest[b])).norm();
            adj[a].push_back({b, l});
            adj[b].push_back({a, l});
        }
    std::vector<double> d(V, INFINITY);
    using Item = std::pair<double, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
    for (uint32_t v = 0; v < V; ++v)
        if (s.pinned[v]) {
            d[v] = 0;
            q.push({0.0, v});
        }
    while (!q.empty()) {
        auto [dv, v] = q.top();
        q.pop();
        if (dv > d[v]) continue;
        for (auto [u, l] : adj[v])
            if (dv + l < d[u]) {
                d[u] = dv + l;
                q.push({d[u], u});
            }
    }
    return d;
}

void expect_tethers_are_shortest_paths(const tc::ClothSnapshot& s, const std::string& where) {
    ASSERT_EQ(s.tether_length.size(), s.rest.size()) << where;
    const std::vector<double> d = shortest_paths(s);
    int tethered = 0;
    for (size_t v = 0; v < d.size(); ++v) {
        if (std::isinf(d[v])) {
            EXPECT_EQ(s.tether_anchor[v], tc::kNone) << where << ": vertex " << v << " has no path to a pin";
            continue;
        }
        ASSERT_NE(s.tether_anchor[v], tc::kNone) << where << ": vertex " << v;
        EXPECT_TRUE(s.pinned[s.tether_anchor[v]]) << where;
        EXPECT_NEAR(s.tether_length[v], d[v], 1e-5 * (1 + d[v])) << where << ": vertex " << v;
        ++tethered;
    }
    EXPECT_GT(tethered, 0) << where;
}

}  // namespace

TEST(Tethers, AreTheShortestRestPathsToTheNearestPin) {
    auto be = make_test_backend();
    const tc::HostMesh m = jittered_grid(24, 0.3f, 3);
    auto cloth = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
    const uint32_t n = 25;
    cloth->pin(24 * n, m.positions[24 * n]);
    cloth->pin(24 * n + 24, m.positions[24 * n + 24]);
    cloth->pin(12, m.positions[12]);  // the middle of the bottom edge too
    cloth->step(1.0f / 60.0f);
    expect_tethers_are_shortest_paths(cloth->snapshot(), "three pins");
}

TEST(Tethers, HoldAHangingCloth) {
    auto be = make_test_backend();
    // 60 x 60 quads hanging from two corners: without tethers the truncated
    // solve lets it sag far past its size within a second
    const uint32_t res = 60, n = res + 1;
    const tc::HostMesh m = grid(res, res);
    tc::SolverParams p;
    auto cloth = be->create_cloth(m, p, tc::CutParams{});
    cloth->pin(res * n, m.positions[res * n]);
    cloth->pin(res * n + res, m.positions[res * n + res]);
    for (int k = 0; k < 60; ++k) cloth->step(1.0f / 60.0f);
    const tc::ClothSnapshot s = cloth->snapshot();
    for (size_t v = 0; v < s.x.size(); ++v) {
        const vec3 c = s.pin_target[s.tether_anchor[v]];
        ASSERT_LE((E(s.x[v]) - E(c)).norm(), p.tether_scale * s.tether_length[v] + 1e-5) << "vertex " << v;
    }
    float lowest = 1e30f;
    for (const vec3& q : s.x) lowest = std::min(lowest, q.y);
    EXPECT_GT(lowest, -0.25f) << "a 1 m cloth hanging from its top corners reaches at most ~1.2 m down";
}

TEST(Tethers, FollowCutsAndLeaveCutOffPiecesFree) {
    auto be = make_test_backend();
    const uint32_t res = 20, n = res + 1;
    const tc::HostMesh m = jittered_grid(res, 0.2f, 5);
    auto cloth = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
    cloth->pin(res * n, m.positions[res * n]);
    cloth->pin(res * n + res, m.positions[res * n + res]);
    cloth->step(1.0f / 60.0f);
    const std::vector<float> before = cloth->snapshot().tether_length;
    // a slit below the top edge from the left border to the middle: the
    // paths from the left pin down now go around it
    const vec3 slit[2] = {vec3{-0.1f, 0.83f, 0}, vec3{0.55f, 0.83f, 0}};
    ASSERT_GT(cloth->cut(tc::knife_from_blade(slit, 2, vec3{0, 0, 0.2f}), true), 0u);
    cloth->step(1.0f / 60.0f);
    tc::ClothSnapshot s = cloth->snapshot();
    expect_tethers_are_shortest_paths(s, "after the slit");
    const uint32_t below_left = 10 * n + 1;  // an old vertex below the slit, near the left border
    EXPECT_GT(s.tether_length[below_left], before[below_left] + 0.2f);
    // a horizontal cut across the whole cloth frees the lower part
    const vec3 across[2] = {vec3{-0.1f, 0.4f, 0}, vec3{1.1f, 0.4f, 0}};
    ASSERT_GT(cloth->cut(tc::knife_from_blade(across, 2, vec3{0, 0, 0.2f}), true), 0u);
    cloth->step(1.0f / 60.0f);
    s = cloth->snapshot();
    expect_tethers_are_shortest_paths(s, "after the cut across");
    int free = 0;
    for (size_t v = 0; v < s.rest.size(); ++v)
        if (s.rest[v].y < 0.35f) {
            EXPECT_EQ(s.tether_anchor[v], tc::kNone);
            ++free;
        }
    EXPECT_GT(free, 100);
}

TEST(Tethers, ShrinkWithTheCloth) {
    auto be = make_test_backend();
    tc::SolverParams p;
    p.heat_diffusivity = 0;
    p.heat_cooling = 0;
    const tc::HostMesh m = jittered_grid(12, 0.2f, 9);
    auto cloth = be->create_cloth(m, p, tc::CutParams{});
    cloth->pin(12 * 13, m.positions[12 * 13]);
    cloth->step(1.0f / 60.0f);
    const std::vector<float> before = cloth->snapshot().tether_length;
    // uniformly at 185 degrees: the rest size shrinks to 1 - 0.3 * (185 - 120) / 130 = 0.85
    cloth->set_temperatures(std::vector<float>(cloth->vertex_count(), 185.0f).data());
    cloth->step(1.0f / 60.0f);
    cloth->step(1.0f / 60.0f);
    const tc::ClothSnapshot s = cloth->snapshot();
    ASSERT_EQ(s.tether_length.size(), before.size());
    for (size_t v = 0; v < before.size(); ++v) EXPECT_NEAR(s.tether_length[v], 0.85f * before[v], 1e-5f);
}
