// test_cut_basic.cpp - straight, closed and partial cuts on flat squares,
// checked against the geometry of the knife.
#include "remesh_support.h"

using namespace tct;

namespace {

struct Pieces {
    uint32_t count;
    std::vector<double> area;  // rest area per piece
};

Pieces piece_areas(tc::Cloth& c) {
    const tc::ClothSnapshot s = c.snapshot();
    std::vector<uint32_t> ids(s.x.size());
    Pieces p;
    p.count = c.pieces(ids.data());
    p.area.assign(p.count, 0.0);
    for (size_t f = 0; f < s.faces.size() / 3; ++f) {
        const uint32_t a = s.faces[3 * f], b = s.faces[3 * f + 1], cc = s.faces[3 * f + 2];
        EXPECT_EQ(ids[a], ids[b]);
        EXPECT_EQ(ids[a], ids[cc]);
        p.area[ids[a]] += tri_area(s.rest[a], s.rest[b], s.rest[cc]);
    }
    return p;
}

}  // namespace

TEST(CutBasic, StraightCutAcrossSquareGivesTwoPiecesOfTheRightArea) {
    for (float jitter : {0.0f, 0.25f}) {
        auto be = backend_under_test();
        auto cloth = be->create_cloth(grid_mesh(16, 16, jitter, 7), tc::SolverParams{}, tc::CutParams{});
        const vec3 pts[2] = {{0.3f, -0.1f, 0.0f}, {0.3f, 1.1f, 0.0f}};
        const uint32_t n = cloth->cut(tc::knife_from_blade(pts, 2, vec3{0, 0, 0.1f}), true);
        EXPECT_GT(n, 0u);
        expect_valid_mesh(cloth->snapshot(), 1.0, "straight cut");
        const Pieces p = piece_areas(*cloth);
        ASSERT_EQ(p.count, 2u) << "jitter " << jitter;
        const double small = std::min(p.area[0], p.area[1]), large = std::max(p.area[0], p.area[1]);
        // crossings within cut_snap of a node pass through it: the boundary
        // moves by at most snap * edge length, so the area by at most that
        // times the cut's length (1); x = 0.3 lies 0.8 of a cell in, no snap
        const double h = 1.0 / 16 * (1 + jitter);
        EXPECT_NEAR(small, 0.3, jitter == 0.0f ? 1e-5 : tc::CutParams{}.snap * h * 1.0) << "jitter " << jitter;
        EXPECT_NEAR(small + large, 1.0, 1e-5);
    }
}
