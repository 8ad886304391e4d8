// test_mesh_reorder.cpp - tc_mesh_reorder: the same surface numbered anew
// (a permutation, every attribute moved with its vertex, every triangle kept
// with its winding), neighbours near each other in memory, a cloth made from
// it moving as the original does; bad input writes nothing.
#include <algorithm>
#include <array>
#include <numeric>
#include <random>
#include <set>

#include "capi_test_util.h"

using namespace tct;

namespace {

struct Mesh {
    std::vector<float> pos, uv;
    std::vector<uint32_t> idx;
};

// An n x n grid of quads, level (the XZ plane), its vertices and triangles in a
// random order (as a modelling tool's export may leave them).
Mesh shuffled_grid(uint32_t n, uint32_t seed) {
    const uint32_t V = (n + 1) * (n + 1);
    std::mt19937 rng(seed);
    std::vector<uint32_t> perm(V);
    std::iota(perm.begin(), perm.end(), 0u);
    std::shuffle(perm.begin(), perm.end(), rng);
    Mesh m;
    m.pos.resize(3 * V);
    m.uv.resize(2 * V);
    for (uint32_t j = 0; j <= n; ++j)
        for (uint32_t i = 0; i <= n; ++i) {
            const uint32_t v = perm[j * (n + 1) + i];
            m.pos[3 * v] = float(i) / n;
            m.pos[3 * v + 1] = 0.0f;
            m.pos[3 * v + 2] = float(j) / n;
            m.uv[2 * v] = float(i) / n;
            m.uv[2 * v + 1] = 1.0f - float(j) / n;
        }
    std::vector<std::array<uint32_t, 3>> tris;
    for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) {
            const uint32_t a = perm[j * (n + 1) + i], b = perm[j * (n + 1) + i + 1];
            const uint32_t c = perm[(j + 1) * (n + 1) + i + 1], d = perm[(j + 1) * (n + 1) + i];
            tris.push_back({a, b, c});
            tris.push_back({a, c, d});
        }
    std::shuffle(tris.begin(), tris.end(), rng);
    for (const auto& t : tris) m.idx.insert(m.idx.end(), t.begin(), t.end());
    return m;
}

// A triangle as its rotation with the smallest index first (winding kept).
std::array<uint32_t, 3> canonical(uint32_t a, uint32_t b, uint32_t c) {
    if (b < a && b < c) return {b, c, a};
    if (c < a && c < b) return {c, a, b};
    return {a, b, c};
}

// The mean index distance between the two ends of the triangles' edges.
double mean_edge_spread(const std::vector<uint32_t>& idx) {
    double s = 0.0;
    for (size_t f = 0; f < idx.size(); f += 3)
        for (int k = 0; k < 3; ++k) s += std::abs(double(idx[f + k]) - double(idx[f + (k + 1) % 3]));
    return s / double(idx.size());
}

tc_status reorder(Mesh& m, uint32_t* new_index) {
    return tc_mesh_reorder(m.pos.data(), uint32_t(m.pos.size() / 3), m.idx.data(), uint32_t(m.idx.size()),
                           m.uv.empty() ? nullptr : m.uv.data(), new_index);
}

}  // namespace

TEST_CASE("tc_mesh_reorder: the same surface, numbered anew, neighbours near each other", "[reorder]") {
    const Mesh before = shuffled_grid(24, 3);
    Mesh after = before;
    const uint32_t V = uint32_t(before.pos.size() / 3);
    std::vector<uint32_t> to(V, 0xffffffffu);
    TC_REQUIRE_OK(reorder(after, to.data()));

    // a permutation that moved every attribute with its vertex, bit for bit
    std::vector<uint32_t> sorted = to;
    std::sort(sorted.begin(), sorted.end());
    for (uint32_t i = 0; i < V; ++i) REQUIRE(sorted[i] == i);
    for (uint32_t i = 0; i < V; ++i) {
        for (int d = 0; d < 3; ++d) CHECK(after.pos[3 * to[i] + d] == before.pos[3 * i + d]);
        for (int d = 0; d < 2; ++d) CHECK(after.uv[2 * to[i] + d] == before.uv[2 * i + d]);
    }
    // the same triangles, each with its winding
    std::multiset<std::array<uint32_t, 3>> want, got;
    for (size_t f = 0; f < before.idx.size(); f += 3)
        want.insert(canonical(to[before.idx[f]], to[before.idx[f + 1]], to[before.idx[f + 2]]));
    for (size_t f = 0; f < after.idx.size(); f += 3) got.insert(canonical(after.idx[f], after.idx[f + 1], after.idx[f + 2]));
    CHECK(got == want);
    // neighbours near each other, and triangles in the order of their vertices
    const double spread0 = mean_edge_spread(before.idx), spread1 = mean_edge_spread(after.idx);
    INFO("mean index distance along an edge: " << spread0 << " before, " << spread1 << " after");
    CHECK(spread1 < spread0 / 10.0);
    uint32_t last = 0;
    for (size_t f = 0; f < after.idx.size(); f += 3) {
        const uint32_t lowest = std::min({after.idx[f], after.idx[f + 1], after.idx[f + 2]});
        CHECK(lowest >= last);
        last = lowest;
    }
    // a second call finds the mesh in order already: nothing moves
    Mesh again = after;
    std::vector<uint32_t> to2(V);
    TC_REQUIRE_OK(reorder(again, to2.data()));
    for (uint32_t i = 0; i < V; ++i) CHECK(to2[i] == i);
    CHECK(again.idx == after.idx);
}

TEST_CASE("tc_mesh_reorder: a cloth from the reordered mesh moves as the original", "[reorder]") {
    Context ctx;
    const Mesh before = shuffled_grid(12, 9);
    Mesh after = before;
    const uint32_t V = uint32_t(before.pos.size() / 3);
    std::vector<uint32_t> to(V);
    TC_REQUIRE_OK(reorder(after, to.data()));
    tc_cloth *a = nullptr, *b = nullptr;
    TC_REQUIRE_OK(tc_cloth_create_mesh(ctx, nullptr, before.pos.data(), V, before.idx.data(),
                                       uint32_t(before.idx.size()), before.uv.data(), &a));
    TC_REQUIRE_OK(tc_cloth_create_mesh(ctx, nullptr, after.pos.data(), V, after.idx.data(), uint32_t(after.idx.size()),
                                       after.uv.data(), &b));
    // held by two corners (in the original numbering: z = 1, x = 0 and 1), it drapes
    for (uint32_t i = 0; i < V; ++i)
        if (before.pos[3 * i + 2] == 1.0f && (before.pos[3 * i] == 0.0f || before.pos[3 * i] == 1.0f)) {
            TC_REQUIRE_OK(tc_cloth_pin(a, i, &before.pos[3 * i]));
            TC_REQUIRE_OK(tc_cloth_pin(b, to[i], &before.pos[3 * i]));
        }
    for (int f = 0; f < 30; ++f) {
        TC_REQUIRE_OK(tc_cloth_step(a, 1.0f / 60.0f));
        TC_REQUIRE_OK(tc_cloth_step(b, 1.0f / 60.0f));
    }
    const std::vector<float> xa = positions(a), xb = positions(b);
    double worst = 0.0, moved = 0.0;
    for (uint32_t i = 0; i < V; ++i) {
        worst = std::max(worst, length(at(xa, i) - at(xb, to[i])));
        moved = std::max(moved, length(at(xa, i) - at(before.pos, i)));
    }
    INFO("largest difference " << worst << " m; the cloth moved up to " << moved << " m");
    CHECK(moved > 0.1);
    CHECK(worst < 5e-4);  // the sums run in another order: rounding only (5e-5 of 1.5 m here)
}

TEST_CASE("tc_mesh_reorder: bad input gets a status and writes nothing", "[reorder]") {
    const Mesh good = shuffled_grid(3, 1);
    const uint32_t V = uint32_t(good.pos.size() / 3);
    struct Case {
        const char* what;
        void (*spoil)(Mesh&);
        uint32_t drop_indices;
        tc_status expected;
    };
    const Case cases[] = {
        {"an index past the vertices", [](Mesh& m) { m.idx[7] = 1000; }, 0, TC_ERROR_OUT_OF_RANGE},
        {"a NaN position", [](Mesh& m) { m.pos[5] = std::nanf(""); }, 0, TC_ERROR_NON_FINITE},
        {"an infinite position", [](Mesh& m) { m.pos[0] = INFINITY; }, 0, TC_ERROR_NON_FINITE},
        {"an index count not a multiple of 3", [](Mesh&) {}, 1, TC_ERROR_INVALID_MESH},
        {"no triangle", [](Mesh&) {}, 0xffffffffu, TC_ERROR_INVALID_MESH},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        Mesh m = good;
        c.spoil(m);
        const Mesh kept = m;
        std::vector<uint32_t> to(V, 7u);
        const uint32_t n = c.drop_indices == 0xffffffffu ? 0u : uint32_t(m.idx.size()) - c.drop_indices;
        const tc_status s = tc_mesh_reorder(m.pos.data(), V, m.idx.data(), n, m.uv.data(), to.data());
        CHECK(St{s} == St{c.expected});
        CHECK(mentions(last_error(), "tc_mesh_reorder"));
        CHECK(bit_equal(m.pos, kept.pos));
        CHECK(bit_equal(m.uv, kept.uv));
        CHECK(m.idx == kept.idx);
        CHECK(std::all_of(to.begin(), to.end(), [](uint32_t v) { return v == 7u; }));
    }
    Mesh m = good;
    CHECK(St{tc_mesh_reorder(nullptr, V, m.idx.data(), uint32_t(m.idx.size()), nullptr, nullptr)} ==
          St{TC_ERROR_NULL_POINTER});
    CHECK(St{tc_mesh_reorder(m.pos.data(), V, nullptr, uint32_t(m.idx.size()), nullptr, nullptr)} ==
          St{TC_ERROR_NULL_POINTER});
    // without uvs or the map it still reorders
    TC_REQUIRE_OK(tc_mesh_reorder(m.pos.data(), V, m.idx.data(), uint32_t(m.idx.size()), nullptr, nullptr));
}
