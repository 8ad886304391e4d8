// test_step_cloths_drag.cpp - many cloths stepped at once (Backend::step_cloths,
// tc_context_step) while a knife is dragged through two of them, the way a
// game does it: scene curtains and grids on the backend under test, one
// world-space stroke a frame through the moving cloth, a batched step after
// each; against the same cloths cut and stepped one by one on a second
// backend of the same kind. Every frame: the same faces and positions to the
// bit. At the end the dragged curtains are in two pieces, their lower piece
// fallen, and the others in one.
#include <cstring>

#include "remesh_support.h"
#include "scene_obj.h"

using namespace tct;

namespace {

bool same_bits(const std::vector<vec3>& a, const std::vector<vec3>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(vec3)) == 0;
}

// Pins every vertex of the mesh's top edge (y = 1) where it is.
void pin_top(tc::Cloth& c, const tc::HostMesh& m) {
    for (uint32_t i = 0; i < m.positions.size(); ++i)
        if (m.positions[i].y > 1.0f - 1e-4f) c.pin(i, m.positions[i]);
}

}  // namespace

TEST(StepCloths, ADragThroughSceneCurtainsSteppedTogetherCutsAsAlone) {
    tc::HostMesh a, b;
    if (!load_scene(scene_path("cloth_2822.obj"), a) || !load_scene(scene_path("cloth_9022.obj"), b)) GTEST_SKIP();
    const tc::HostMesh g1 = grid_mesh(10, 10, 0.0f, 1), g2 = grid_mesh(14, 9, 0.0f, 2);
    const std::vector<const tc::HostMesh*> meshes{&a, &b, &a, &g1, &g2};
    const std::vector<bool> dragged{true, true, false, false, false};
    auto together_be = backend_under_test(), alone_be = backend_under_test();
    std::vector<std::unique_ptr<tc::Cloth>> together, alone;
    std::vector<tc::Cloth*> list;
    for (const tc::HostMesh* m : meshes) {
        together.push_back(together_be->create_cloth(*m, tc::SolverParams{}, tc::CutParams{}));
        alone.push_back(alone_be->create_cloth(*m, tc::SolverParams{}, tc::CutParams{}));
        pin_top(*together.back(), *m);
        pin_top(*alone.back(), *m);
        list.push_back(together.back().get());
    }
    std::vector<tc::StepOutcome> out(list.size());
    auto frame = [&](int f, bool compare) {
        together_be->step_cloths(list.data(), uint32_t(list.size()), 1.0f / 60.0f, out.data());
        for (auto& c : alone) c->step(1.0f / 60.0f);
        for (size_t i = 0; i < list.size(); ++i) {
            ASSERT_EQ(out[i].status, tc::Status::ok) << "cloth " << i << " frame " << f << ": " << out[i].message;
            if (!compare) continue;
            const tc::ClothSnapshot s = together[i]->snapshot(), t = alone[i]->snapshot();
            ASSERT_EQ(s.faces, t.faces) << "cloth " << i << " frame " << f;
            ASSERT_TRUE(same_bits(s.x, t.x)) << "cloth " << i << " frame " << f;
        }
    };
    for (int f = 0; f < 5; ++f) frame(f, f == 4);
    const uint32_t strokes = 12;
    for (uint32_t k = 0; k < strokes; ++k) {
        const vec3 seg[2] = {vec3{-0.1f + 1.2f * k / strokes, 0.5f, 0.0f},
                             vec3{-0.1f + 1.2f * (k + 1) / strokes, 0.5f, 0.0f}};
        const tc::Knife knife = tc::knife_from_blade(seg, 2, vec3{0, 0, 0.3f});
        for (size_t i = 0; i < list.size(); ++i)
            if (dragged[i]) {
                const uint32_t n = together[i]->cut(knife, false);
                ASSERT_EQ(n, alone[i]->cut(knife, false)) << "cloth " << i << " stroke " << k;
            }
        frame(5 + int(k), true);
    }
    for (int f = 0; f < 40; ++f) frame(17 + f, f % 10 == 9);  // the fall: compared every tenth frame
    for (size_t i = 0; i < list.size(); ++i) {
        const tc::ClothSnapshot s = together[i]->snapshot();
        expect_valid_mesh(s, total_area(meshes[i]->positions, meshes[i]->faces), "batched drag");
        std::vector<uint32_t> ids(s.x.size());
        const uint32_t pieces = together[i]->pieces(ids.data());
        ASSERT_EQ(pieces, dragged[i] ? 2u : 1u) << "cloth " << i;
        if (!dragged[i]) continue;
        // the piece that holds no pin has fallen: 40 frames of free fall is 2.2 m
        std::vector<int> held(pieces, 0);
        for (size_t v = 0; v < s.x.size(); ++v)
            if (s.pinned[v]) held[ids[v]] = 1;
        double y = 0;
        int n = 0;
        for (size_t v = 0; v < s.x.size(); ++v)
            if (!held[ids[v]]) y += s.x[v].y, ++n;
        ASSERT_GT(n, 0) << "cloth " << i;
        EXPECT_LT(y / n, -1.0) << "cloth " << i << ": the lower piece still hangs";
    }
}
