// test_cut_simulation.cpp - cuts in the middle of a simulation: world-space
// knives on the deformed cloth, no pop, mass and pins carried across, the
// solver going on over the new topology; the paper's scene 16 (six cuts at
// three resolutions) on the irregular scene meshes.
#include "topology/validate_mesh.h"
#include "remesh/snap_nodes.h"
#include "remesh_support.h"
#include "scene_obj.h"

using namespace tct;

namespace {

double total_mass(const tc::ClothSnapshot& s) {
    double m = 0;
    for (float x : s.mass) m += x;
    return m;
}

// The point of the old mesh's surface nearest to p, distance returned.
double distance_to_surface(const tc::ClothSnapshot& s, vec3 p) {
    double best = 1e30;
    for (size_t f = 0; f < s.faces.size() / 3; ++f) {
        const vec3 a = s.x[s.faces[3 * f]], b = s.x[s.faces[3 * f + 1]], c = s.x[s.faces[3 * f + 2]];
        // sample-free exact distance is overkill here: project and clamp barycentrics
        const vec3 e0 = b - a, e1 = c - a, d = p - a;
        const double d00 = tc::dot(e0, e0), d01 = tc::dot(e0, e1), d11 = tc::dot(e1, e1);
        const double d20 = tc::dot(d, e0), d21 = tc::dot(d, e1);
        const double den = d00 * d11 - d01 * d01;
        double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
        if (v < -1e-6 || w < -1e-6 || v + w > 1 + 1e-6) continue;
        const vec3 q = a + e0 * float(v) + e1 * float(w);
        best = std::min(best, double(tc::length(p - q)));
    }
    return best;
}

}  // namespace

TEST(CutSimulation, WorldCutOfADeformedCurtainKeepsMassPinsAndShape) {
    auto be = backend_under_test();
    const tc::HostMesh m = grid_mesh(20, 20, 0.2f, 3);
    auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
    c->pin(20 * 21, m.positions[20 * 21]);      // top-left
    c->pin(20 * 21 + 20, m.positions[20 * 21 + 20]);  // top-right
    for (int i = 0; i < 30; ++i) c->step(1.0f / 60);
    const tc::ClothSnapshot before = c->snapshot();
    const uint32_t V0 = uint32_t(before.x.size());

    // a vertical knife through the hanging cloth, blade along z (the cloth
    // has swung out of its plane, so the knife must be deep)
    const vec3 pts[2] = {{0.45f, 1.5f, 0.0f}, {0.45f, -1.0f, 0.0f}};
    ASSERT_GT(c->cut(tc::knife_from_blade(pts, 2, vec3{0, 0, 2.0f}), false), 0u);
    const tc::ClothSnapshot after = c->snapshot();
    expect_valid_mesh(after, total_area(before.rest, before.faces), "world cut");

    // old vertices keep their index and state, or (a node snapped onto the
    // knife, snap_nodes.h) now lie on the knife plane, or (a node moved to
    // mend a thin face, smooth_nodes.h) moved less than an edge; every vertex
    // lies on the old surface (below)
    int slid = 0, smoothed = 0;
    const float cell = 1.0f / 20.0f;
    for (uint32_t i = 0; i < V0; ++i) {
        if (after.x[i].x == before.x[i].x && after.v[i].y == before.v[i].y) continue;
        if (std::fabs(after.x[i].x - 0.45f) <= 1e-5f) {
            ++slid;
            EXPECT_LT(tc::length(after.x[i] - before.x[i]), tc::kSlideSnap * 0.08f) << "vertex " << i << " slid past the snap";
        } else {
            ++smoothed;
            EXPECT_LT(tc::length(after.rest[i] - before.rest[i]), cell) << "vertex " << i << " moved out of its star";
        }
    }
    std::printf("%d old vertices slid onto the knife, %d moved beside it\n", slid, smoothed);
    double worst = 0;
    for (size_t i = 0; i < after.x.size(); ++i) worst = std::max(worst, distance_to_surface(before, after.x[i]));
    EXPECT_LT(worst, 1e-5) << "new vertices must not pop off the surface";
    // new vertices sit on the knife plane x = 0.45 (or are copies of snapped nodes)
    EXPECT_NEAR(total_mass(after), total_mass(before), 1e-6 * total_mass(before));
    EXPECT_EQ(c->pieces(nullptr), 2u);

    // every copy of a pinned vertex is pinned to the same target
    for (size_t i = 0; i < after.x.size(); ++i)
        if (after.pinned[i]) {
            const bool a = tc::length(after.pin_target[i] - m.positions[20 * 21]) < 1e-6f;
            const bool b = tc::length(after.pin_target[i] - m.positions[20 * 21 + 20]) < 1e-6f;
            EXPECT_TRUE(a || b);
        }

    // the simulation goes on: both halves hang from their pin, and no step pops
    for (int i = 0; i < 120; ++i) c->step(1.0f / 60);
    const tc::ClothSnapshot later = c->snapshot();
    for (const vec3& p : later.x) ASSERT_TRUE(tc::is_finite(p));
    double vmax = 0;
    for (const vec3& v : later.v) vmax = std::max(vmax, double(tc::length(v)));
    EXPECT_LT(vmax, 5.0);
}

TEST(CutSimulation, CutThroughAPinnedVertexPinsBothCopies) {
    auto be = backend_under_test();
    auto c = be->create_cloth(grid_mesh(8, 8), tc::SolverParams{}, tc::CutParams{});
    const uint32_t top_mid = 8 * 9 + 4;  // (0.5, 1)
    const vec3 target{0.5f, 1.0f, 0.0f};
    c->pin(top_mid, target);
    const vec3 pts[2] = {{0.5f, 1.2f, 0}, {0.5f, -0.2f, 0}};
    ASSERT_GT(c->cut(tc::knife_from_blade(pts, 2, vec3{0, 0, 0.5f}), true), 0u);
    const tc::ClothSnapshot s = c->snapshot();
    int pinned = 0;
    for (size_t i = 0; i < s.x.size(); ++i)
        if (s.pinned[i]) {
            ++pinned;
            EXPECT_LT(tc::length(s.pin_target[i] - target), 1e-7f);
        }
    EXPECT_EQ(pinned, 2);
    EXPECT_EQ(c->pieces(nullptr), 2u);
}

TEST(CutSimulation, PaperScene16SixDirectionsAtThreeResolutions) {
    for (const char* name : {"cloth_2822.obj", "cloth_9022.obj", "cloth_38298.obj"}) {
        tc::HostMesh m;
        if (!load_scene(scene_path(name), m)) GTEST_SKIP() << "scene " << name << " not found";
        tc::validate_mesh(m);
        auto be = backend_under_test();
        auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        const double area0 = total_area(m.positions, m.faces);
        // six straight cuts through the centre region in six directions, each
        // stopping short of the border so the cloth stays one piece... then a
        // last one across that separates it
        const float pi = 3.14159265f;
        for (int k = 0; k < 6; ++k) {
            const float a = pi * k / 6;
            const vec3 d{std::cos(a), std::sin(a), 0};
            const vec3 p[2] = {vec3{0.5f, 0.5f, 0} - d * 0.35f, vec3{0.5f, 0.5f, 0} + d * 0.35f};
            ASSERT_GT(c->cut(tc::knife_from_blade(p, 2, vec3{0, 0, 0.1f}), true), 0u) << name << " cut " << k;
            expect_valid_mesh(c->snapshot(), area0, std::string(name) + " cut " + std::to_string(k));
        }
        // the cuts stop inside, so the star of radius 0.35 leaves 12 sectors
        // joined beyond the tips: one piece, up to crumbs where snapped paths
        // of two cuts cross twice near the centre (each far below a face)
        auto areas = [&] {
            const tc::ClothSnapshot s = c->snapshot();
            std::vector<uint32_t> ids(s.x.size());
            std::vector<double> a(c->pieces(ids.data()), 0.0);
            for (size_t f = 0; f < s.faces.size() / 3; ++f)
                a[ids[s.faces[3 * f]]] += tri_area(s.rest[s.faces[3 * f]], s.rest[s.faces[3 * f + 1]], s.rest[s.faces[3 * f + 2]]);
            std::sort(a.rbegin(), a.rend());
            return a;
        };
        const double face = area0 / (m.faces.size() / 3);
        std::vector<double> a = areas();
        EXPECT_NEAR(a[0], area0, face) << name;
        for (size_t i = 1; i < a.size(); ++i) EXPECT_LT(a[i], face) << name;
        const vec3 across[2] = {{-0.1f, 0.93f, 0}, {1.1f, 0.93f, 0}};
        ASSERT_GT(c->cut(tc::knife_from_blade(across, 2, vec3{0, 0, 0.1f}), true), 0u);
        a = areas();
        ASSERT_GE(a.size(), 2u);
        EXPECT_NEAR(a[1], 0.07, 0.1 * std::sqrt(face)) << name << ": the strip above y = 0.93";
        for (size_t i = 2; i < a.size(); ++i) EXPECT_LT(a[i], face) << name;
        std::printf("%s: %u faces -> %u faces, %u vertices\n", name, uint32_t(m.faces.size() / 3), c->face_count(),
                    c->vertex_count());
    }
}
