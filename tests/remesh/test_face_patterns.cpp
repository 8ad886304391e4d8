// test_face_patterns.cpp - the split patterns of section 3.3, one by one, on a
// single triangle and on a pair: face counts from the pattern, pieces and
// piece areas from the knife's geometry.
#include "remesh_support.h"

using namespace tct;

namespace {

tc::HostMesh one_triangle() {
    tc::HostMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.uvs = {{0, 0}, {1, 0}, {0, 1}};
    m.faces = {0, 1, 2};
    return m;
}

tc::HostMesh square_pair() {  // unit square, diagonal from (0,0) to (1,1)
    tc::HostMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    m.faces = {0, 1, 2, 0, 2, 3};
    return m;
}

struct Outcome {
    uint32_t faces_cut, faces, vertices, pieces;
    std::vector<double> areas;  // rest area per piece, ascending
    tc::ClothSnapshot snap;
};

Outcome cut(const tc::HostMesh& m, std::vector<vec3> pts) {
    auto be = backend_under_test();
    auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
    Outcome o;
    o.faces_cut = c->cut(tc::knife_from_blade(pts.data(), uint32_t(pts.size()), vec3{0, 0, 0.5f}), true);
    o.snap = c->snapshot();
    o.faces = uint32_t(o.snap.faces.size() / 3);
    o.vertices = uint32_t(o.snap.x.size());
    std::vector<uint32_t> ids(o.vertices);
    o.pieces = c->pieces(ids.data());
    o.areas.assign(o.pieces, 0.0);
    for (uint32_t f = 0; f < o.faces; ++f) {
        const uint32_t* t = &o.snap.faces[3 * f];
        o.areas[ids[t[0]]] += tri_area(o.snap.rest[t[0]], o.snap.rest[t[1]], o.snap.rest[t[2]]);
    }
    std::sort(o.areas.begin(), o.areas.end());
    expect_valid_mesh(o.snap, total_area(m.positions, m.faces), "pattern");
    return o;
}

}  // namespace

TEST(FacePatterns, EdgeEdgeCutsACornerOff) {
    // x + y = 0.4 crosses E1 (x = 0) and E2 (y = 0): corner triangle + quad in 2
    const Outcome o = cut(one_triangle(), {{-0.1f, 0.5f, 0}, {0.5f, -0.1f, 0}});
    EXPECT_EQ(o.faces_cut, 1u);
    EXPECT_EQ(o.faces, 3u);
    ASSERT_EQ(o.pieces, 2u);
    EXPECT_NEAR(o.areas[0], 0.5 * 0.4 * 0.4, 1e-6);
    // two CutPoints on boundary edges, each split in two: 3 + 2 * 2 vertices
    EXPECT_EQ(o.vertices, 7u);
}

TEST(FacePatterns, EdgeNodeSplitsThroughTheOppositeNode) {
    // the diagonal through N0 = (0,0) crosses E0 at (0.5, 0.5)
    const Outcome o = cut(one_triangle(), {{-0.1f, -0.1f, 0}, {0.7f, 0.7f, 0}});
    EXPECT_EQ(o.faces, 2u);
    ASSERT_EQ(o.pieces, 2u);
    EXPECT_NEAR(o.areas[0], 0.25, 1e-6);
    EXPECT_NEAR(o.areas[1], 0.25, 1e-6);
}

TEST(FacePatterns, KnifeEndingInsideMakesAFaceCutPointAndDoesNotSeparate) {
    const Outcome o = cut(one_triangle(), {{-0.1f, 0.3f, 0}, {0.3f, 0.3f, 0}});
    EXPECT_EQ(o.faces_cut, 1u);
    EXPECT_EQ(o.faces, 4u);  // fan of 3 around the face CutPoint, one split again
    EXPECT_EQ(o.pieces, 1u);
    // the tip lies where the knife ended (inside the face margin)
    bool tip = false;
    for (const vec3& p : o.snap.rest) tip |= std::fabs(p.x - 0.3f) < 1e-5f && std::fabs(p.y - 0.3f) < 1e-5f;
    EXPECT_TRUE(tip);
}

TEST(FacePatterns, KnifeTurningInsideAFaceCutsAroundTheCorner) {
    const Outcome o = cut(one_triangle(), {{-0.1f, 0.3f, 0}, {0.3f, 0.3f, 0}, {0.3f, -0.1f, 0}});
    EXPECT_EQ(o.faces, 5u);  // fan of 3, two edges split again
    ASSERT_EQ(o.pieces, 2u);
    EXPECT_NEAR(o.areas[0], 0.3 * 0.3, 1e-6);
}

TEST(FacePatterns, CutPointOnASharedEdgeSplitsTheNeighbourToo) {
    // ends inside the lower triangle (0,1,2) after crossing the diagonal
    const Outcome o = cut(square_pair(), {{0.2f, 0.8f, 0}, {0.4f, 0.8f, 0}, {0.6f, 0.2f, 0}});
    // upper triangle: knife starts inside it; diagonal CutPoint conforming
    EXPECT_EQ(o.pieces, 1u);
    // every face around the diagonal's CutPoint uses it: no T-junction
    const tc::ClothSnapshot& s = o.snap;
    const auto und = undirected_edges(s.faces);
    int boundary = 0;
    for (auto& e : und) boundary += e.second == 1;
    // the outer square has 4 boundary edges; the crack is closed at both
    // ends so it opens only where a vertex splits
    EXPECT_GE(boundary, 4);
}

TEST(FacePatterns, KnifeAlongAnEdgeSeparatesWithoutNewFaces) {
    const Outcome o = cut(square_pair(), {{-0.2f, -0.2f, 0}, {1.2f, 1.2f, 0}});
    EXPECT_EQ(o.faces, 2u);
    ASSERT_EQ(o.pieces, 2u);
    EXPECT_NEAR(o.areas[0], 0.5, 1e-6);
    EXPECT_EQ(o.vertices, 6u);  // both diagonal ends split
}

TEST(FacePatterns, ThreeCutPointsOfAZigzagJoinAtAFaceCutPoint) {
    // crosses E2 (y=0), E0 (x+y=1), then back across E1 (x=0) without a turn inside
    const Outcome o = cut(one_triangle(), {{0.3f, -0.2f, 0}, {0.5f, 0.9f, 0}, {-0.2f, 0.3f, 0}});
    EXPECT_EQ(o.faces, 6u);  // star over the hexagon N0 CP2 N1 CP0 N2 CP1
    EXPECT_GE(o.pieces, 2u);
}

TEST(FacePatterns, MissChangesNothing) {
    auto be = backend_under_test();
    auto c = be->create_cloth(square_pair(), tc::SolverParams{}, tc::CutParams{});
    const std::vector<vec3> pts = {{2, 2, 0}, {3, 3, 0}};
    EXPECT_EQ(c->cut(tc::knife_from_blade(pts.data(), 2, vec3{0, 0, 1}), true), 0u);
    EXPECT_EQ(c->face_count(), 2u);
    EXPECT_EQ(c->vertex_count(), 4u);
}
