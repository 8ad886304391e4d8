// test_strokes.cpp - cuts that compose: a knife path cut as N consecutive
// strokes, each starting where the last ended (a mouse drag, one stroke a
// frame), gives the same pieces as the whole path in one cut, in rest space
// and in world space on a cloth that moves between the strokes; a crack that
// ends inside goes on from either tip; a loop drawn in many strokes cuts out
// its disc, and so does a lasso of a thousand points in one cut. Piece areas are checked against the exact geometry of the path.
#include <algorithm>

#include "remesh_support.h"
#include "scene_obj.h"

using namespace tct;

namespace {

// Cuts the strokes one by one in rest space, checking the invariants as it goes.
void cut_in_strokes(tc::Cloth& c, const std::vector<std::vector<vec3>>& strokes, double area0,
                    const std::string& where) {
    for (size_t i = 0; i < strokes.size(); ++i) {
        c.cut(tc::knife_from_blade(strokes[i].data(), uint32_t(strokes[i].size()), vec3{0, 0, 0.1f}), true);
        if (i % 50 == 0 || i + 1 == strokes.size()) {
            expect_valid_mesh(c.snapshot(), area0, where + " stroke " + std::to_string(i));
            if (::testing::Test::HasFatalFailure()) return;
        }
    }
}

std::vector<tc::HostMesh> test_meshes() {
    std::vector<tc::HostMesh> ms;
    for (const char* name : {"cloth_2822.obj", "cloth_9022.obj"}) {
        tc::HostMesh m;
        if (load_scene(scene_path(name), m)) ms.push_back(m);
    }
    ms.push_back(grid_mesh(24, 24, 0.2f, 3));
    ms.push_back(grid_mesh(17, 23));
    return ms;
}

}  // namespace

TEST(Strokes, AStraightPathInNStrokesGivesTheSamePiecesAsOneCut) {
    auto be = backend_under_test();
    const std::vector<vec3> path = {{-0.1f, 0.55f, 0}, {1.1f, 0.55f, 0}};
    int mesh = 0;
    for (const tc::HostMesh& m : test_meshes()) {
        const double area0 = total_area(m.positions, m.faces);
        for (uint32_t n : {1u, 2u, 7u, 30u, 120u, 1000u}) {
            auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
            const std::string where = "mesh " + std::to_string(mesh) + ", " + std::to_string(n) + " strokes";
            cut_in_strokes(*c, split_path(path, n), area0, where);
            if (HasFatalFailure()) return;
            const std::vector<double> a = piece_rest_areas(*c);
            ASSERT_EQ(a.size(), 2u) << where;
            // exact: 0.45 above the path, 0.55 below; the boundary may sit off
            // the path by the snap bound (a tenth of an edge)
            EXPECT_NEAR(a[0], 0.55, 0.01) << where;
            EXPECT_NEAR(a[1], 0.45, 0.01) << where;
        }
        ++mesh;
    }
}

TEST(Strokes, ACurvedPathSplitAtRandomGivesTheSamePiecesAsOneCut) {
    auto be = backend_under_test();
    std::mt19937 rng(99);
    // a wave across the square
    std::vector<vec3> path;
    for (int i = 0; i <= 24; ++i) {
        const float x = -0.1f + 1.2f * i / 24.0f;
        path.push_back(vec3{x, 0.5f + 0.15f * std::sin(6.0f * x), 0});
    }
    int mesh = 0;
    for (const tc::HostMesh& m : test_meshes()) {
        const double area0 = total_area(m.positions, m.faces);
        auto whole = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        whole->cut(tc::knife_from_blade(path.data(), uint32_t(path.size()), vec3{0, 0, 0.1f}), true);
        const std::vector<double> ref = piece_rest_areas(*whole);
        ASSERT_EQ(ref.size(), 2u);
        for (uint32_t n : {5u, 64u, 400u}) {
            auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
            const std::string where = "mesh " + std::to_string(mesh) + ", " + std::to_string(n) + " random strokes";
            cut_in_strokes(*c, split_path(path, n, &rng), area0, where);
            if (HasFatalFailure()) return;
            const std::vector<double> a = piece_rest_areas(*c);
            ASSERT_EQ(a.size(), ref.size()) << where;
            for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], ref[i], 0.01) << where;
        }
        ++mesh;
    }
}

TEST(Strokes, ACrackEndingInsideGoesOnFromEitherTip) {
    auto be = backend_under_test();
    int mesh = 0;
    for (const tc::HostMesh& m : test_meshes()) {
        const double area0 = total_area(m.positions, m.faces);
        auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        const vec3 crack[2] = {{0.2f, 0.55f, 0}, {0.7f, 0.55f, 0}};
        ASSERT_GT(c->cut(tc::knife_from_blade(crack, 2, vec3{0, 0, 0.1f}), true), 0u);
        EXPECT_EQ(piece_rest_areas(*c).size(), 1u) << "mesh " << mesh << ": a crack inside separates nothing";
        const vec3 right[2] = {{0.7f, 0.55f, 0}, {1.1f, 0.55f, 0}};
        ASSERT_GT(c->cut(tc::knife_from_blade(right, 2, vec3{0, 0, 0.1f}), true), 0u);
        EXPECT_EQ(piece_rest_areas(*c).size(), 1u) << "mesh " << mesh;
        // the left part drawn backwards: its last point is the first crack's start
        const vec3 left[2] = {{-0.1f, 0.55f, 0}, {0.2f, 0.55f, 0}};
        ASSERT_GT(c->cut(tc::knife_from_blade(left, 2, vec3{0, 0, 0.1f}), true), 0u);
        expect_valid_mesh(c->snapshot(), area0, "continued crack");
        const std::vector<double> a = piece_rest_areas(*c);
        ASSERT_EQ(a.size(), 2u) << "mesh " << mesh;
        EXPECT_NEAR(a[0], 0.55, 0.01);
        EXPECT_NEAR(a[1], 0.45, 0.01);
        ++mesh;
    }
}

TEST(Strokes, ALoopDrawnInManyStrokesCutsOutItsDisc) {
    auto be = backend_under_test();
    int mesh = 0;
    for (const tc::HostMesh& m : test_meshes()) {
        const double area0 = total_area(m.positions, m.faces);
        for (uint32_t n : {48u, 300u}) {
            auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
            std::vector<vec3> loop;
            for (uint32_t i = 0; i <= n; ++i) {
                const float a = 2.0f * 3.14159265f * float(i % n) / float(n);
                loop.push_back(vec3{0.5f + 0.25f * std::cos(a), 0.5f + 0.25f * std::sin(a), 0});
            }
            const std::string where = "mesh " + std::to_string(mesh) + ", loop of " + std::to_string(n);
            cut_in_strokes(*c, split_path(loop, n), area0, where);
            if (HasFatalFailure()) return;
            const std::vector<double> a = piece_rest_areas(*c);
            ASSERT_EQ(a.size(), 2u) << where;
            // the inscribed polygon's area
            const double disc = 0.5 * n * 0.25 * 0.25 * std::sin(2 * 3.14159265358979 / n);
            EXPECT_NEAR(a[1], disc, 0.01) << where;
        }
        ++mesh;
    }
}

TEST(Strokes, ALassoOfAThousandPointsInOneCutCutsOutItsShape) {
    // a lasso tool hands the whole path over at once: a circle and a wavy
    // loop of 1000 points each, one cut; the piece inside has the area of
    // the polygon (shoelace), within the snap bound
    auto be = backend_under_test();
    int mesh = 0;
    for (const tc::HostMesh& m : test_meshes()) {
        const double area0 = total_area(m.positions, m.faces);
        for (float wave : {0.0f, 0.04f}) {
            const uint32_t n = 1000;
            std::vector<vec3> loop;
            for (uint32_t i = 0; i <= n; ++i) {
                const float a = 2.0f * 3.14159265f * float(i % n) / float(n);
                const float r = 0.25f + wave * std::sin(7.0f * a);
                loop.push_back(vec3{0.5f + r * std::cos(a), 0.5f + r * std::sin(a), 0});
            }
            double shape = 0;
            for (uint32_t i = 0; i < n; ++i)
                shape += 0.5 * (double(loop[i].x) * loop[i + 1].y - double(loop[i + 1].x) * loop[i].y);
            auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
            const std::string where = "mesh " + std::to_string(mesh) + ", wave " + std::to_string(wave);
            ASSERT_GT(c->cut(tc::knife_from_blade(loop.data(), n + 1, vec3{0, 0, 0.1f}), true), 0u) << where;
            expect_valid_mesh(c->snapshot(), area0, where);
            if (HasFatalFailure()) return;
            const std::vector<double> a = piece_rest_areas(*c);
            ASSERT_EQ(a.size(), 2u) << where;
            EXPECT_NEAR(a[1], shape, 0.01) << where;
        }
        ++mesh;
    }
}

TEST(Strokes, AWorldSpaceDragAcrossAHangingClothSeparatesIt) {
    // a cloth hanging from its top edge, cut across in world space one short
    // stroke a frame with a step between: the lower part falls
    auto be = backend_under_test();
    tc::HostMesh m;
    if (!load_scene(scene_path("cloth_9022.obj"), m)) GTEST_SKIP();
    for (uint32_t n : {10u, 30u}) {
        auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        for (uint32_t i = 0; i < m.positions.size(); ++i)
            if (m.positions[i].y > 1.0f - 1e-4f) c->pin(i, m.positions[i]);
        for (int f = 0; f < 10; ++f) c->step(1.0f / 60.0f);
        std::vector<vec3> pts;
        for (uint32_t i = 0; i <= n; ++i) pts.push_back(vec3{-0.1f + 1.2f * i / n, 0.5f, 0.0f});
        for (uint32_t i = 0; i < n; ++i) {
            const vec3 seg[2] = {pts[i], pts[i + 1]};
            c->cut(tc::knife_from_blade(seg, 2, vec3{0, 0, 0.3f}), false);
            c->step(1.0f / 60.0f);
        }
        for (int f = 0; f < 40; ++f) c->step(1.0f / 60.0f);
        const std::vector<double> a = piece_rest_areas(*c);
        ASSERT_EQ(a.size(), 2u) << n << " strokes";
        // the piece cut free has fallen: 2/3 s of free fall is 2.2 m
        const tc::ClothSnapshot s = c->snapshot();
        std::vector<uint32_t> ids(s.x.size());
        std::vector<int> held(c->pieces(ids.data()), 0);
        for (size_t i = 0; i < s.x.size(); ++i)
            if (s.pinned[i]) held[ids[i]] = 1;
        double y = 0;
        int free_vertices = 0;
        for (size_t i = 0; i < s.x.size(); ++i)
            if (!held[ids[i]]) {
                y += s.x[i].y;
                ++free_vertices;
            }
        ASSERT_GT(free_vertices, 0) << n << " strokes";
        EXPECT_LT(y / free_vertices, -1.0) << n << " strokes: the lower piece still hangs";
    }
}

namespace {

// Area of the part of the unit square seen from c between the directions
// at angles a0 < a1 (less than pi apart): the polygon c, the ray hits and
// the square's corners in between.
double wedge_area(vec2 c, double a0, double a1) {
    auto hit = [&](double a) {
        const double dx = std::cos(a), dy = std::sin(a);
        double t = 1e30;
        if (dx > 1e-12) t = std::min(t, (1 - c.x) / dx);
        if (dx < -1e-12) t = std::min(t, -c.x / dx);
        if (dy > 1e-12) t = std::min(t, (1 - c.y) / dy);
        if (dy < -1e-12) t = std::min(t, -c.y / dy);
        return std::make_pair(c.x + t * dx, c.y + t * dy);
    };
    std::vector<std::pair<double, double>> poly{{c.x, c.y}, hit(a0)};
    const double corner[4][2] = {{1, 1}, {0, 1}, {0, 0}, {1, 0}};
    for (auto& q : corner) {
        double a = std::atan2(q[1] - c.y, q[0] - c.x);
        while (a < a0) a += 2 * 3.14159265358979;
        if (a < a1) poly.push_back({q[0], q[1]});
    }
    // corners in angle order
    std::sort(poly.begin() + 2, poly.end(), [&](auto& p, auto& q) {
        double ap = std::atan2(p.second - c.y, p.first - c.x), aq = std::atan2(q.second - c.y, q.first - c.x);
        while (ap < a0) ap += 2 * 3.14159265358979;
        while (aq < a0) aq += 2 * 3.14159265358979;
        return ap < aq;
    });
    poly.push_back(hit(a1));
    double s = 0;
    for (size_t i = 0; i < poly.size(); ++i) {
        const auto& p = poly[i];
        const auto& q = poly[(i + 1) % poly.size()];
        s += p.first * q.second - q.first * p.second;
    }
    return 0.5 * std::fabs(s);
}

}  // namespace

TEST(Strokes, SixCutsThroughOnePointMakeTwelvePiecesOfTheirExactAreas) {
    // scene 16's six directions, each cut across the whole cloth through the
    // centre: exactly the 12 sectors, no crumbs where the cuts cross
    auto be = backend_under_test();
    const double pi = 3.14159265358979;
    std::vector<double> exact;
    for (int k = 0; k < 12; ++k) exact.push_back(wedge_area(vec2{0.5f, 0.5f}, pi * k / 6, pi * (k + 1) / 6));
    std::sort(exact.rbegin(), exact.rend());
    std::vector<tc::HostMesh> meshes = test_meshes();
    tc::HostMesh big;
    if (load_scene(scene_path("cloth_38298.obj"), big)) meshes.push_back(big);
    int mesh = 0;
    for (const tc::HostMesh& m : meshes) {
        const double area0 = total_area(m.positions, m.faces);
        auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        for (int k = 0; k < 6; ++k) {
            const vec3 d{float(std::cos(pi * k / 6)), float(std::sin(pi * k / 6)), 0};
            const vec3 p[2] = {vec3{0.5f, 0.5f, 0} - d * 0.9f, vec3{0.5f, 0.5f, 0} + d * 0.9f};
            c->cut(tc::knife_from_blade(p, 2, vec3{0, 0, 0.1f}), true);
            expect_valid_mesh(c->snapshot(), area0, "mesh " + std::to_string(mesh) + " cut " + std::to_string(k));
        }
        const std::vector<double> a = piece_rest_areas(*c);
        std::printf("mesh %d: %zu pieces, smallest %.5f (exact %.5f)\n", mesh, a.size(), a.back(), exact.back());
        ASSERT_EQ(a.size(), 12u) << "mesh " << mesh;
        // exact where the cuts stayed on their knives; a node that could not slide
        // (a corner of the border, a pin) bends the cut by at most snap * its edge
        for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], exact[i], 0.002) << "mesh " << mesh;
        ++mesh;
    }
}
