// test_tether_repair.cpp - tethers repaired after cuts and tears (only the
// paths a cut broke are searched again) equal tethers rebuilt from scratch,
// bit for bit, and so do the simulations that use them: strokes dragged a
// segment a frame across a hanging scene mesh, a slit, a cut that frees a
// piece, a tearing point pull, and pins added between cuts.
#include <cstring>

#include "core/error.h"

#include "remesh_support.h"
#include "scene_obj.h"

using namespace tct;

namespace {

template <class T>
bool bit_same(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

struct Pair {
    std::unique_ptr<tc::Cloth> repaired, rebuilt;
};

Pair make_pair(tc::Backend& be, const tc::HostMesh& m, const tc::SolverParams& sp) {
    Pair p{be.create_cloth(m, sp, tc::CutParams{}), be.create_cloth(m, sp, tc::CutParams{})};
    p.rebuilt->set_tether_repair(false);
    for (uint32_t i = 0; i < m.positions.size(); ++i)
        if (m.positions[i].y > 1.0f - 1e-4f) {
            p.repaired->pin(i, m.positions[i]);
            p.rebuilt->pin(i, m.positions[i]);
        }
    return p;
}

// Steps both and compares the tethers the step used, and the positions.
// (A step that tore leaves the tethers to the next step: then neither
// snapshot has them, and the positions still must agree.)
void step_and_compare(Pair& p, const std::string& where) {
    bool diverged[2] = {false, false};
    for (int k = 0; k < 2; ++k) {
        try {
            (k ? p.rebuilt : p.repaired)->step(1.0f / 60.0f);
        } catch (const tc::Error&) {
            diverged[k] = true;
        }
    }
    ASSERT_EQ(diverged[0], diverged[1]) << where;
    const tc::ClothSnapshot a = p.repaired->snapshot(), b = p.rebuilt->snapshot();
    ASSERT_TRUE(a.tether_anchor.empty() || a.tether_anchor.size() == a.rest.size()) << where;
    ASSERT_EQ(a.tether_anchor, b.tether_anchor) << where;
    ASSERT_TRUE(bit_same(a.tether_length, b.tether_length)) << where;
    ASSERT_TRUE(bit_same(a.x, b.x)) << where;
}

void cut_both(Pair& p, const std::vector<vec3>& stroke, float blade) {
    const tc::Knife k = tc::knife_from_blade(stroke.data(), uint32_t(stroke.size()), vec3{0, 0, blade});
    const uint32_t a = p.repaired->cut(k, true), b = p.rebuilt->cut(k, true);
    ASSERT_EQ(a, b);
}

}  // namespace

TEST(TetherRepair, EqualsARebuildAfterStrokesSlitsAndFreedPieces) {
    auto be = backend_under_test();
    std::vector<std::pair<std::string, tc::HostMesh>> meshes;
    for (const char* name : {"cloth_2822.obj", "cloth_9022.obj"}) {
        tc::HostMesh m;
        if (load_scene(scene_path(name), m)) meshes.push_back({name, m});
    }
    meshes.push_back({"grid 20x20", grid_mesh(20, 20)});  // ties everywhere: the order rule decides
    for (auto& [name, m] : meshes) {
        SCOPED_TRACE(name);
        Pair p = make_pair(*be, m, tc::SolverParams{});
        step_and_compare(p, "hanging");
        // a slit from the left border to the middle, dragged in 12 strokes a frame apart
        for (const auto& s : split_path({{-0.1f, 0.7f, 0}, {0.55f, 0.72f, 0}}, 12)) {
            cut_both(p, s, 0.1f);
            step_and_compare(p, "slit");
        }
        // a curved cut up from the bottom, in 5 strokes
        for (const auto& s : split_path({{0.3f, -0.1f, 0}, {0.35f, 0.3f, 0}, {0.5f, 0.45f, 0}}, 5)) {
            cut_both(p, s, 0.1f);
            step_and_compare(p, "from below");
        }
        // a new pin between cuts: a rebuild, then repairs again
        const tc::ClothSnapshot s = p.repaired->snapshot();
        p.repaired->pin(0, s.x[0]);
        p.rebuilt->pin(0, s.x[0]);
        step_and_compare(p, "new pin");
        // across the whole cloth: the lower part is freed (untethered)
        cut_both(p, {{-0.1f, 0.25f, 0}, {1.1f, 0.27f, 0}}, 0.1f);
        step_and_compare(p, "freed");
        const tc::ClothSnapshot e = p.repaired->snapshot();
        int free = 0;
        for (size_t v = 0; v < e.rest.size(); ++v)
            if (e.rest[v].y < 0.2f && !e.pinned[v]) free += e.tether_anchor[v] == tc::kNone;
        EXPECT_GT(free, 0);
    }
}

TEST(TetherRepair, EqualsARebuildWhileAPointPullTears) {
    auto be = backend_under_test();
    tc::HostMesh m;
    if (!load_scene(scene_path("cloth_2822.obj"), m)) GTEST_SKIP();
    tc::SolverParams sp;
    sp.tear_strain = 1.5f;
    Pair p = make_pair(*be, m, sp);
    uint32_t grab = 0;
    for (uint32_t i = 0; i < m.positions.size(); ++i) {
        const vec3 q = m.positions[i], g = m.positions[grab];
        if (std::fabs(q.x - 0.5f) + 10 * q.y < std::fabs(g.x - 0.5f) + 10 * g.y) grab = i;
    }
    int compared = 0;
    for (int f = 0; f < 90; ++f) {
        // pulled until the grabbed vertex is torn off the pinned piece
        std::vector<uint32_t> ids(p.repaired->vertex_count());
        p.repaired->pieces(ids.data());
        const tc::ClothSnapshot s = p.repaired->snapshot();
        bool held = false;
        for (size_t i = 0; i < ids.size(); ++i) held = held || (s.pinned[i] && ids[i] == ids[grab]);
        const vec3 force = held ? vec3{0, -30, 0} : vec3{0, 0, 0};
        p.repaired->pull(grab, force);
        p.rebuilt->pull(grab, force);
        compared += !s.tether_anchor.empty();
        step_and_compare(p, "frame " + std::to_string(f));
    }
    EXPECT_GT(compared, 45);  // at least half the frames had tethers to compare
    EXPECT_GT(p.repaired->tears(), 0u);
    EXPECT_EQ(p.repaired->tears(), p.rebuilt->tears());
}
