// test_tear.cpp - a strip pulled apart tears through its faces, across the
// pull: the tear starts where the stretch passes the threshold and runs
// perpendicular to the principal stretch until the strip is in two.
#include <algorithm>

#include "core/error.h"
#include "remesh_support.h"
#include "scene_obj.h"

using namespace tct;

namespace {

// True if the piece of vertex v holds a pinned vertex.
bool held_by_a_pin(tc::Cloth& c, uint32_t v) {
    const tc::ClothSnapshot s = c.snapshot();
    std::vector<uint32_t> ids(s.x.size());
    c.pieces(ids.data());
    for (size_t i = 0; i < s.x.size(); ++i)
        if (s.pinned[i] && ids[i] == ids[v]) return true;
    return false;
}

// A scene mesh as a cloth that tears (tear_strain 1.5); null if the scene is
// not there.
std::unique_ptr<tc::Cloth> tearing_scene_cloth(tc::Backend& be, const char* name, tc::HostMesh& m) {
    if (!load_scene(scene_path(name), m)) return nullptr;
    tc::SolverParams sp;
    sp.tear_strain = 1.5f;
    return be.create_cloth(m, sp, tc::CutParams{});
}

}  // namespace

TEST(Tear, StripPulledApartTearsAcrossThePull) {
    auto be = backend_under_test();
    const uint32_t nu = 24, nv = 8;
    const tc::HostMesh m = grid_mesh(nu, nv, 0.2f, 4, 1.0f, 0.4f);
    tc::SolverParams sp;
    sp.gravity = vec3{0, 0, 0};
    sp.tear_strain = 1.25f;
    auto c = be->create_cloth(m, sp, tc::CutParams{});
    const double area0 = total_area(m.positions, m.faces);
    std::vector<uint32_t> right;
    for (uint32_t j = 0; j <= nv; ++j) {
        const uint32_t l = j * (nu + 1), r = l + nu;
        c->pin(l, m.positions[l]);
        right.push_back(r);
    }
    int frames = 0;
    uint32_t pieces = 1;
    double angle = 180.0;  // the smallest after any tear
    for (; frames < 400 && pieces < 2; ++frames) {
        const float pull = 0.004f * float(frames + 1);  // the right edge moves out 4 mm a frame
        for (uint32_t r : right) c->pin(r, m.positions[r] + vec3{pull, 0, 0});
        const uint32_t t0 = c->tears();
        c->step(1.0f / 60.0f);
        pieces = c->pieces(nullptr);
        if (c->tears() != t0) {
            const tc::ClothSnapshot s = c->snapshot();
            angle = std::min(angle, smallest_angle_deg(s.rest, s.faces));
        }
    }
    std::printf("smallest angle after a tear %.2f (the mesh's own %.2f)\n", angle,
                smallest_angle_deg(m.positions, m.faces));
    EXPECT_GE(angle, 10.0);
    const tc::ClothSnapshot s = c->snapshot();
    expect_valid_mesh(s, area0, "tear");
    std::printf("torn in two after %d frames, %u tears, %zu faces\n", frames, c->tears(), s.faces.size() / 3);
    {
        std::vector<uint32_t> ids(s.x.size());
        std::vector<double> a(c->pieces(ids.data()), 0.0);
        for (size_t f = 0; f < s.faces.size() / 3; ++f)
            a[ids[s.faces[3 * f]]] += tri_area(s.rest[s.faces[3 * f]], s.rest[s.faces[3 * f + 1]], s.rest[s.faces[3 * f + 2]]);
        for (double x : a) std::printf("  piece area %.5f\n", x);
    }
    ASSERT_EQ(pieces, 2u);
    EXPECT_GT(c->tears(), 0u);
    // the tear runs across the strip: the new boundary lies in a narrow band
    // of x in the rest shape, not along the pull
    const auto und = undirected_edges(s.faces);
    float lo = 1e9f, hi = -1e9f;
    for (auto& e : und) {
        if (e.second != 1) continue;
        for (uint32_t v : {e.first.first, e.first.second}) {
            const vec3 p = s.rest[v];
            if (p.y < 1e-4f || p.y > 0.4f - 1e-4f || p.x < 1e-4f || p.x > 1 - 1e-4f) continue;  // outer border
            lo = std::min(lo, p.x);
            hi = std::max(hi, p.x);
        }
    }
    std::printf("tear band in rest x: [%.3f, %.3f]\n", lo, hi);
    EXPECT_LT(hi - lo, 0.1f);  // measured 0.06 (docs/cutting.md)
}

TEST(Tear, BelowTheThresholdNothingTears) {
    auto be = backend_under_test();
    tc::SolverParams sp;
    sp.tear_strain = 3.0f;
    auto c = be->create_cloth(grid_mesh(12, 12), sp, tc::CutParams{});
    c->pin(12 * 13, vec3{0, 1, 0});
    c->pin(12 * 13 + 12, vec3{1, 1, 0});
    const uint32_t f0 = c->face_count();
    for (int i = 0; i < 60; ++i) c->step(1.0f / 60.0f);
    EXPECT_EQ(c->tears(), 0u);
    EXPECT_EQ(c->face_count(), f0);
}

TEST(Tear, APointPullTearsAFlapAlongOneCrackWithoutCrumbs) {
    // The paper's Fig. 18: a cloth hanging from its top edge, a vertex at the
    // bottom pulled down with 30 N, as a game's grab would until the piece
    // it holds comes off (then it lets go: a free piece under a constant
    // force only flies away faster).
    auto be = backend_under_test();
    for (const char* name : {"cloth_2822.obj", "cloth_9022.obj"}) {
        SCOPED_TRACE(name);
        tc::HostMesh m;
        auto c = tearing_scene_cloth(*be, name, m);
        if (!c) GTEST_SKIP();
        const double area0 = total_area(m.positions, m.faces), face = area0 / (m.faces.size() / 3);
        uint32_t grab = 0;
        for (uint32_t i = 0; i < m.positions.size(); ++i) {
            if (m.positions[i].y > 1.0f - 1e-4f) c->pin(i, m.positions[i]);
            const vec3 p = m.positions[i], g = m.positions[grab];
            if (std::fabs(p.x - 0.5f) + 10 * p.y < std::fabs(g.x - 0.5f) + 10 * g.y) grab = i;
        }
        int diverged = 0;
        double angle = 180.0;  // the smallest after any tear
        for (int f = 0; f < 120; ++f) {
            c->pull(grab, held_by_a_pin(*c, grab) ? vec3{0, -30, 0} : vec3{0, 0, 0});
            const uint32_t t0 = c->tears();
            try {
                c->step(1.0f / 60.0f);
            } catch (const tc::Error&) {
                ++diverged;
            }
            if (c->tears() != t0) {
                const tc::ClothSnapshot s = c->snapshot();
                angle = std::min(angle, smallest_angle_deg(s.rest, s.faces));
            }
        }
        EXPECT_EQ(diverged, 0);
        std::printf("smallest angle after a tear %.2f (the mesh's own %.2f)\n", angle,
                    smallest_angle_deg(m.positions, m.faces));
        EXPECT_GE(angle, 10.0);
        const tc::ClothSnapshot s = c->snapshot();
        expect_valid_mesh(s, area0, "point pull");
        const std::vector<double> a = piece_rest_areas(*c);
        std::printf("%u tears, %zu pieces:", c->tears(), a.size());
        for (double x : a) std::printf(" %.4f", x);
        std::printf("\n");
        EXPECT_GT(c->tears(), 0u);
        ASSERT_GE(a.size(), 2u) << "the pull tore nothing off";
        EXPECT_LE(a.size(), 3u);
        for (double x : a) EXPECT_GT(x, 10 * face) << "a crumb";
        for (size_t f = 0; f < s.faces.size() / 3; ++f)
            ASSERT_GT(tri_area(s.rest[s.faces[3 * f]], s.rest[s.faces[3 * f + 1]], s.rest[s.faces[3 * f + 2]]), 0.0);
    }
}

TEST(Tear, AGrowingPullFromTwoPinnedCornersTearsWithoutSlivers) {
    // The bench's scene 18: a cloth held by its two top corners, the vertex
    // nearest the bottom middle pulled down and out harder every frame. The
    // corners tear first, then new cracks start inside the cloth as slits
    // with two free ends (a slit end a hair from an edge crossing of its own
    // once made a 9.45 degree face on cloth_9022).
    auto be = backend_under_test();
    for (const char* name : {"cloth_2822.obj", "cloth_9022.obj"}) {
        SCOPED_TRACE(name);
        tc::HostMesh m;
        auto c = tearing_scene_cloth(*be, name, m);
        if (!c) GTEST_SKIP();
        const double area0 = total_area(m.positions, m.faces), face = area0 / (m.faces.size() / 3);
        uint32_t grab = 0, corner[2] = {0, 0};
        for (uint32_t i = 0; i < m.positions.size(); ++i) {
            const vec3 p = m.positions[i];
            if (length(p - vec3{0.5f, 0, 0}) < length(m.positions[grab] - vec3{0.5f, 0, 0})) grab = i;
            if (p.x - p.y < m.positions[corner[0]].x - m.positions[corner[0]].y) corner[0] = i;  // top left
            if (p.x + p.y > m.positions[corner[1]].x + m.positions[corner[1]].y) corner[1] = i;  // top right
        }
        for (uint32_t v : corner) c->pin(v, m.positions[v]);
        double angle = 180.0;  // the smallest after any tear
        for (int f = 0; f < 30; ++f) {
            c->pull(grab, vec3{0.0f, -0.02f * float(f), 0.3f});
            const uint32_t t0 = c->tears();
            ASSERT_NO_THROW(c->step(1.0f / 60.0f)) << "frame " << f;
            if (c->tears() != t0) {
                const tc::ClothSnapshot s = c->snapshot();
                angle = std::min(angle, smallest_angle_deg(s.rest, s.faces));
                expect_valid_mesh(s, area0, "growing pull");
            }
        }
        const std::vector<double> a = piece_rest_areas(*c);
        std::printf("%u tears, %zu pieces, smallest angle after a tear %.2f (the mesh's own %.2f)\n", c->tears(),
                    a.size(), angle, smallest_angle_deg(m.positions, m.faces));
        EXPECT_GT(c->tears(), 0u);
        EXPECT_LE(a.size(), 4u);
        EXPECT_GE(angle, 10.0);
        for (double x : a) EXPECT_GT(x, 10 * face) << "a crumb";
    }
}

TEST(Tear, TwoHandsPullingAClothApartTearItInTwo) {
    auto be = backend_under_test();
    const tc::HostMesh m = grid_mesh(24, 24, 0.2f, 5);
    tc::SolverParams sp;
    sp.tear_strain = 1.3f;
    sp.gravity = vec3{0, 0, 0};
    auto c = be->create_cloth(m, sp, tc::CutParams{});
    const double area0 = total_area(m.positions, m.faces), face = area0 / (m.faces.size() / 3);
    const uint32_t left = 12 * 25, right = 12 * 25 + 24;  // the middles of the left and right borders
    int diverged = 0;
    double angle = 180.0;  // the smallest after any tear
    for (int f = 0; f < 200; ++f) {
        const float d = 0.004f * f;
        c->pin(left, m.positions[left] - vec3{d, 0, 0});
        c->pin(right, m.positions[right] + vec3{d, 0, 0});
        const uint32_t t0 = c->tears();
        try {
            c->step(1.0f / 60.0f);
        } catch (const tc::Error&) {
            ++diverged;
        }
        if (c->tears() != t0) {
            const tc::ClothSnapshot s = c->snapshot();
            angle = std::min(angle, smallest_angle_deg(s.rest, s.faces));
        }
    }
    EXPECT_EQ(diverged, 0);
    std::printf("smallest angle after a tear %.2f (the mesh's own %.2f)\n", angle,
                smallest_angle_deg(m.positions, m.faces));
    EXPECT_GE(angle, 10.0);
    expect_valid_mesh(c->snapshot(), area0, "two hands");
    const std::vector<double> a = piece_rest_areas(*c);
    ASSERT_EQ(a.size(), 2u);
    EXPECT_GT(a[1], 10 * face);
    // the crack runs at the speed the desc allows: one mean edge a step at most
    EXPECT_LE(c->tears(), 200u);
}

TEST(Tear, ASoakOfStrokesPullsAndTearsKeepsEveryInvariant) {
    // what a player does at once: a knife wandering over a hanging cloth one
    // short stroke a frame (rest and world space in turns), random pulls, and
    // tearing on; the invariants after every frame, no diverged step
    auto be = backend_under_test();
    // odd seeds on cloth_2822, even ones on a jittered grid
    std::vector<double> per_seed;
    for (int seed = 1; seed <= 4; ++seed) {
        tc::HostMesh m;
        if (seed % 2 == 1) {
            if (!load_scene(scene_path("cloth_2822.obj"), m)) GTEST_SKIP();
        } else {
            m = grid_mesh(20, 20, 0.2f, seed);
        }
        tc::SolverParams sp;
        sp.tear_strain = 1.4f;
        auto c = be->create_cloth(m, sp, tc::CutParams{});
        for (uint32_t i = 0; i < m.positions.size(); ++i)
            if (m.positions[i].y > 1.0f - 1e-4f && i % 3 == 0) c->pin(i, m.positions[i]);
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> u(-0.1f, 1.1f), s(-0.05f, 0.05f);
        const double area0 = total_area(m.positions, m.faces);
        vec3 last{0, 0, 0};
        int diverged = 0;
        double smallest = 180.0;
        for (int f = 0; f < 100; ++f) {
            if (f % 40 == 0) last = vec3{u(rng), u(rng), 0};
            const vec3 seg[2] = {last, last + vec3{s(rng), s(rng), 0}};
            c->cut(tc::knife_from_blade(seg, 2, vec3{0, 0, 0.3f}), (f / 40) % 2 == 0);
            last = seg[1];
            if (f % 7 == 0) c->pull(uint32_t(rng() % m.positions.size()), vec3{0, -3, 0});
            try {
                c->step(1.0f / 60.0f);
            } catch (const tc::Error&) {
                ++diverged;
            }
            const tc::ClothSnapshot snap = c->snapshot();
            const std::string where = "seed " + std::to_string(seed) + " frame " + std::to_string(f);
            expect_valid_mesh(snap, area0, where);
            smallest = std::min(smallest, smallest_angle_deg(snap.rest, snap.faces));
            for (size_t q = 0; q < snap.faces.size() / 3; ++q)
                ASSERT_GT(tri_area(snap.rest[snap.faces[3 * q]], snap.rest[snap.faces[3 * q + 1]],
                                   snap.rest[snap.faces[3 * q + 2]]),
                          0.0)
                    << where;
            if (HasFatalFailure()) return;
        }
        EXPECT_EQ(diverged, 0) << "seed " << seed;
        // not the 10 degrees of a drag: where the walk turns back at a sharp
        // angle to a crack, the cloth between them is a wedge that sharp, and
        // a later stroke or tear through such a wedge keeps it (docs/cutting.md,
        // Known limits). Seeds 1 to 4 give 4.10, 5.61, 8.60 and 2.90 degrees;
        // 0.47 and 1.02 on seeds 1 and 2 before knives that pass a boundary
        // by a hair followed it. Any change of the cut moves each seed's
        // figure either way (a soak is chaotic), so the floor is on every
        // seed (no near-degenerate face) and on their median; over seeds 1
        // to 16 the median is 5.65 degrees.
        std::printf("seed %d: smallest angle %.2f degrees over 100 frames\n", seed, smallest);
        EXPECT_GE(smallest, 2.5) << "seed " << seed;
        per_seed.push_back(smallest);
    }
    std::sort(per_seed.begin(), per_seed.end());
    EXPECT_GE(0.5 * (per_seed[1] + per_seed[2]), 4.5) << "the median of the seeds' smallest angles";
}
