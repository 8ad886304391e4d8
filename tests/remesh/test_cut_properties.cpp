// test_cut_properties.cpp - thousands of random cuts on regular and jittered
// grids, the invariants checked after every one; the quality bound the
// snapping threshold guarantees; cuts through vertices, along edges, across
// earlier cuts and on from a crack tip; closed loops.
#include <algorithm>

#include "remesh/snap_nodes.h"
#include "remesh_support.h"

using namespace tct;

namespace {

std::vector<vec3> random_polyline(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-0.2f, 1.2f);
    std::uniform_int_distribution<int> n(2, 5);
    std::vector<vec3> p(n(rng));
    for (vec3& q : p) q = vec3{u(rng), u(rng), 0.0f};
    return p;
}

// Index of the face of (pos, faces) containing the point, in the XY plane.
int locate(const std::vector<vec3>& pos, const std::vector<uint32_t>& faces, double x, double y) {
    for (size_t f = 0; f < faces.size() / 3; ++f) {
        const vec3 a = pos[faces[3 * f]], b = pos[faces[3 * f + 1]], c = pos[faces[3 * f + 2]];
        const double d = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
        const double l1 = ((b.x - x) * (c.y - y) - (c.x - x) * (b.y - y)) / d;
        const double l2 = ((c.x - x) * (a.y - y) - (a.x - x) * (c.y - y)) / d;
        const double l3 = 1 - l1 - l2;
        if (l1 >= -1e-9 && l2 >= -1e-9 && l3 >= -1e-9) return int(f);
    }
    return -1;
}

}  // namespace

TEST(CutProperties, InvariantsHoldAfterEveryOneOfThousandsOfRandomCuts) {
    auto be = backend_under_test();
    std::mt19937 rng(12345);
    int cuts = 0, separated = 0;
    for (int mesh = 0; mesh < 60; ++mesh) {
        const bool jitter = mesh % 2 == 1;
        const uint32_t res = 6 + mesh % 7;
        const tc::HostMesh m = grid_mesh(res, res, jitter ? 0.25f : 0.0f, mesh + 1);
        const double area0 = total_area(m.positions, m.faces);
        auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        for (int k = 0; k < 20; ++k, ++cuts) {
            const std::vector<vec3> pts = random_polyline(rng);
            const uint32_t before = c->face_count();
            const uint32_t n = c->cut(tc::knife_from_blade(pts.data(), uint32_t(pts.size()), vec3{0, 0, 0.3f}), true);
            if (n == 0) EXPECT_EQ(c->face_count(), before);
 expect_valid_mesh(c->snapshot(), area0, "mesh " + std::to_string(mesh) + " cut " + std::to_string(k));
            if (HasFatalFailure()) return;
        }
        separated += c->pieces(nullptr) > 1;
    }
    EXPECT_EQ(cuts, 1200);
    EXPECT_GT(separated, 40);  // random polylines across the square nearly always separate something
}

TEST(CutProperties, NewFacesRespectTheAreaBoundOfTheSnappingThreshold) {
    // A crossing sits at t in [snap, 1 - snap] of its edge and a face
    // CutPoint at barycentric coordinates >= margin, so every sub-face keeps
    // at least snap * min(snap, margin) of its parent's area (a crossing
    // nearer a node, a boundary node too, bends through it). A node that
    // slid onto the knife keeps its faces at a fifth of their area at least,
    // which the parent (the original face under the sub-face's centre) does
    // not see: the bound is a fifth lower.
    auto be = backend_under_test();
    const tc::CutParams cp;
    const double bound = 0.2 * cp.snap * std::min(cp.snap, cp.face_margin);
    std::mt19937 rng(777);
    double worst = 1.0;
    for (int trial = 0; trial < 300; ++trial) {
        const tc::HostMesh m = grid_mesh(5, 5, 0.25f, trial + 100);
        auto c = be->create_cloth(m, tc::SolverParams{}, cp);
        const std::vector<vec3> pts = random_polyline(rng);
        if (!c->cut(tc::knife_from_blade(pts.data(), uint32_t(pts.size()), vec3{0, 0, 0.3f}), true)) continue;
        const tc::ClothSnapshot s = c->snapshot();
        for (size_t f = 0; f < s.faces.size() / 3; ++f) {
            const vec3 a = s.rest[s.faces[3 * f]], b = s.rest[s.faces[3 * f + 1]], d = s.rest[s.faces[3 * f + 2]];
            const int parent = locate(m.positions, m.faces, (a.x + b.x + d.x) / 3.0, (a.y + b.y + d.y) / 3.0);
            ASSERT_GE(parent, 0);
            const double pa = tri_area(m.positions[m.faces[3 * parent]], m.positions[m.faces[3 * parent + 1]],
                                       m.positions[m.faces[3 * parent + 2]]);
            worst = std::min(worst, tri_area(a, b, d) / pa);
        }
    }
    std::printf("smallest sub-face / parent area over 300 random cuts: %.4f (bound %.4f)\n", worst, bound);
    EXPECT_GE(worst, bound * (1 - 1e-3));
}

TEST(CutProperties, NewBoundaryFollowsTheKnife) {
    // Straight cut at x = 0.3 through jittered grids: every vertex on the new
    // boundary lies within snap * (longest edge) of the knife, and on average
    // far closer; tearing along existing edges would be off by up to half an edge.
    auto be = backend_under_test();
    for (uint32_t res : {8u, 16u, 32u}) {
        const tc::HostMesh m = grid_mesh(res, res, 0.25f, res);
        double hmax = 0;
        for (size_t f = 0; f < m.faces.size() / 3; ++f)
            for (int k = 0; k < 3; ++k) {
                const vec3 a = m.positions[m.faces[3 * f + k]], b = m.positions[m.faces[3 * f + (k + 1) % 3]];
                hmax = std::max(hmax, double(tc::length(b - a)));
            }
        auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        const vec3 pts[2] = {{0.3f, -0.1f, 0}, {0.3f, 1.1f, 0}};
        ASSERT_GT(c->cut(tc::knife_from_blade(pts, 2, vec3{0, 0, 0.1f}), true), 0u);
        const tc::ClothSnapshot s = c->snapshot();
        const auto und = undirected_edges(s.faces);
        double worst = 0, sum = 0;
        int n = 0;
        std::set<uint32_t> seen;
        for (auto& e : und) {
            if (e.second != 1) continue;
            for (uint32_t v : {e.first.first, e.first.second}) {
                const vec3 p = s.rest[v];
                const bool outer = p.x < 1e-6f || p.x > 1 - 1e-6f || p.y < 1e-6f || p.y > 1 - 1e-6f;
                if (outer || !seen.insert(v).second) continue;
                const double d = std::fabs(p.x - 0.3);
                worst = std::max(worst, d);
                sum += d;
                ++n;
            }
        }
        ASSERT_GT(n, int(res));
        std::printf("res %u: %d new boundary vertices, distance to knife max %.2e mean %.2e (longest edge %.3f)\n", res,
                    n, worst, sum / n, hmax);
        EXPECT_LE(worst, tc::CutParams{}.snap * hmax + 1e-6);
        EXPECT_EQ(c->pieces(nullptr), 2u);
    }
}

TEST(CutProperties, ClosedLoopCutsOutADiscOfTheRightArea) {
    auto be = backend_under_test();
    auto c = be->create_cloth(grid_mesh(32, 32, 0.25f, 5), tc::SolverParams{}, tc::CutParams{});
    const int n = 64;
    const double r = 0.3, pi = 3.14159265358979;
    std::vector<vec3> pts;
    for (int i = 0; i <= n + 1; ++i)  // one segment past the start closes the loop
        pts.push_back(vec3{float(0.5 + r * std::cos(2 * pi * i / n)), float(0.5 + r * std::sin(2 * pi * i / n)), 0});
    ASSERT_GT(c->cut(tc::knife_from_blade(pts.data(), uint32_t(pts.size()), vec3{0, 0, 0.1f}), true), 0u);
    expect_valid_mesh(c->snapshot(), 1.0, "loop");
    std::vector<uint32_t> ids(c->vertex_count());
    ASSERT_EQ(c->pieces(ids.data()), 2u);
    const tc::ClothSnapshot s = c->snapshot();
    std::vector<double> area(2, 0.0);
    for (size_t f = 0; f < s.faces.size() / 3; ++f)
        area[ids[s.faces[3 * f]]] += tri_area(s.rest[s.faces[3 * f]], s.rest[s.faces[3 * f + 1]], s.rest[s.faces[3 * f + 2]]);
    const double disc = std::min(area[0], area[1]);
    const double polygon = 0.5 * n * r * r * std::sin(2 * pi / n);
    // boundary within snap * edge of the knife: area within perimeter * that
    const double tol = 2 * pi * r * tc::CutParams{}.snap * (1.0 / 32) * 1.6;
    std::printf("disc area %.6f, polygon %.6f, tolerance %.6f\n", disc, polygon, tol);
    EXPECT_NEAR(disc, polygon, tol);
}

TEST(CutProperties, CutAlongGridLinesThroughVerticesIsExact) {
    auto be = backend_under_test();
    auto c = be->create_cloth(grid_mesh(16, 16), tc::SolverParams{}, tc::CutParams{});
    const uint32_t faces = c->face_count();
    const vec3 pts[2] = {{0.5f, -0.1f, 0}, {0.5f, 1.1f, 0}};
    ASSERT_GT(c->cut(tc::knife_from_blade(pts, 2, vec3{0, 0, 0.1f}), true), 0u);
    EXPECT_EQ(c->face_count(), faces);  // along edges: no face is split
    // the 17 vertices on the line split; the two on the border too, since a
    // cut through a boundary vertex leaves it in two wedges
    EXPECT_EQ(c->vertex_count(), 17u * 17u + 17u);
    EXPECT_EQ(c->pieces(nullptr), 2u);
    expect_valid_mesh(c->snapshot(), 1.0, "along");
}

TEST(CutProperties, CrossingCutsMakeFourPieces) {
    auto be = backend_under_test();
    auto c = be->create_cloth(grid_mesh(16, 16, 0.25f, 9), tc::SolverParams{}, tc::CutParams{});
    const vec3 a[2] = {{0.37f, -0.1f, 0}, {0.41f, 1.1f, 0}};
    const vec3 b[2] = {{-0.1f, 0.62f, 0}, {1.1f, 0.55f, 0}};
    ASSERT_GT(c->cut(tc::knife_from_blade(a, 2, vec3{0, 0, 0.1f}), true), 0u);
    ASSERT_GT(c->cut(tc::knife_from_blade(b, 2, vec3{0, 0, 0.1f}), true), 0u);
    expect_valid_mesh(c->snapshot(), 1.0, "cross");
    EXPECT_EQ(c->pieces(nullptr), 4u);
}

TEST(CutProperties, ALaterCutGoesOnFromACrackTip) {
    auto be = backend_under_test();
    auto c = be->create_cloth(grid_mesh(16, 16, 0.25f, 11), tc::SolverParams{}, tc::CutParams{});
    const vec3 first[2] = {{-0.1f, 0.43f, 0}, {0.52f, 0.43f, 0}};  // ends inside
    ASSERT_GT(c->cut(tc::knife_from_blade(first, 2, vec3{0, 0, 0.1f}), true), 0u);
    EXPECT_EQ(c->pieces(nullptr), 1u);
    const vec3 second[2] = {{0.52f, 0.43f, 0}, {1.1f, 0.43f, 0}};  // from the tip on
    ASSERT_GT(c->cut(tc::knife_from_blade(second, 2, vec3{0, 0, 0.1f}), true), 0u);
    expect_valid_mesh(c->snapshot(), 1.0, "tip");
    EXPECT_EQ(c->pieces(nullptr), 2u);
}

TEST(CutProperties, RepeatingACutAlongItsOwnBoundaryChangesNothing) {
    // A knife exactly on the boundary it made finds only boundary edges,
    // which have nothing to separate. (A snapped cut repeated is not a no-op:
    // the second pass follows the knife exactly and trims what snapping left.)
    auto be = backend_under_test();
    auto c = be->create_cloth(grid_mesh(12, 12), tc::SolverParams{}, tc::CutParams{});
    const vec3 p[2] = {{0.25f, -0.1f, 0}, {0.25f, 1.1f, 0}};
    ASSERT_GT(c->cut(tc::knife_from_blade(p, 2, vec3{0, 0, 0.1f}), true), 0u);
    const uint32_t v = c->vertex_count(), f = c->face_count();
    EXPECT_EQ(c->cut(tc::knife_from_blade(p, 2, vec3{0, 0, 0.1f}), true), 0u);
    EXPECT_EQ(c->vertex_count(), v);
    EXPECT_EQ(c->face_count(), f);
    EXPECT_EQ(c->pieces(nullptr), 2u);
}

// A knife run exactly along a grid's edges, from node to node, to a node
// inside the cloth: the crack ends at that node. Every face around the node
// used to take the knife's end as its crack tip and cut a crumb out round it.
TEST(CutProperties, AKnifeAlongEdgesEndingAtANodeCutsNoCrumb) {
    auto be = backend_under_test();
    const tc::HostMesh m = grid_mesh(20, 20);
    struct Case {
        float crack_y, end_y;  // crack_y < 0: no crack across first
        std::vector<double> areas;  // of the pieces, largest first
    };
    const std::vector<Case> cases = {
        {-1.0f, 0.2f, {1.0}},           // a slit from the top border: no piece comes off
        {-1.0f, -0.1f, {0.6, 0.4}},     // through: the halves either side of x = 0.6
        {0.31f, 0.2f, {0.69 * 0.6, 0.31, 0.69 * 0.4}},  // across a crack, on into the strip below it
    };
    for (const Case& k : cases) {
        auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        if (k.crack_y > 0) {
            const vec3 p[2] = {vec3{-0.1f, k.crack_y, 0}, vec3{1.1f, k.crack_y, 0}};
            ASSERT_GT(c->cut(tc::knife_from_blade(p, 2, vec3{0, 0, 0.1f}), true), 0u);
        }
        const vec3 q[2] = {vec3{0.6f, 1.1f, 0}, vec3{0.6f, k.end_y, 0}};
        ASSERT_GT(c->cut(tc::knife_from_blade(q, 2, vec3{0, 0, 0.1f}), true), 0u);
        const tc::ClothSnapshot s = c->snapshot();
        const std::string where = "crack " + std::to_string(k.crack_y) + ", end " + std::to_string(k.end_y);
        expect_valid_mesh(s, 1.0, where);
        std::vector<uint32_t> ids(s.x.size());
        std::vector<double> a(c->pieces(ids.data()), 0.0);
        for (size_t f = 0; f < s.faces.size() / 3; ++f)
            a[ids[s.faces[3 * f]]] += tri_area(s.rest[s.faces[3 * f]], s.rest[s.faces[3 * f + 1]], s.rest[s.faces[3 * f + 2]]);
        std::sort(a.rbegin(), a.rend());
        std::vector<double> want = k.areas;
        std::sort(want.rbegin(), want.rend());
        ASSERT_EQ(a.size(), want.size()) << where << ": a crumb came off";
        // the crack across at y = 0.31 snaps within a tenth of a cell (0.005 m)
        for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], want[i], 0.005) << where << ", piece " << i;
    }
}
