// test_validation.cpp - validate_mesh: one bad mesh of each class named in
// core/host_mesh.h, and the status it must be rejected with.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tearcloth.h"
#include "topology/validate_mesh.h"
#include "test_support.h"

using namespace tc_test;

namespace {

tc::HostMesh quad() {  // two triangles, consistently wound
    tc::HostMesh m;
    m.positions = {vec3{0, 0, 0}, vec3{1, 0, 0}, vec3{1, 1, 0}, vec3{0, 1, 0}};
    m.uvs = {vec2{0, 0}, vec2{1, 0}, vec2{1, 1}, vec2{0, 1}};
    m.faces = {0, 1, 2, 0, 2, 3};
    return m;
}

// The status validate_mesh throws, or TC_OK when it accepts the mesh.
tc_status status_of(const tc::HostMesh& m) {
    try {
        tc::validate_mesh(m);
    } catch (const tc::Error& e) {
        EXPECT_NE(std::string(e.what()), "") << "an error must name the problem";
        return static_cast<tc_status>(e.status());  // the C API reports the same numbers
    }
    return TC_OK;
}

}  // namespace

TEST(Validation, ValidMeshesPass) {
    EXPECT_EQ(status_of(quad()), TC_OK);
    EXPECT_EQ(status_of(grid(5, 3)), TC_OK);
    EXPECT_EQ(status_of(jittered_grid(8, 0.3f, 1, 0.1f)), TC_OK);
    EXPECT_EQ(status_of(irregular_disc(4, 6)), TC_OK);
    EXPECT_EQ(status_of(merged(grid(2, 2), grid(3, 1), vec3{4, 0, 0})), TC_OK);  // two pieces are fine
    tc::HostMesh no_uv = quad();
    no_uv.uvs.clear();
    EXPECT_EQ(status_of(no_uv), TC_OK);
}

TEST(Validation, EmptyOrMalformed) {
    tc::HostMesh m = quad();
    m.positions.clear();
    m.uvs.clear();
    EXPECT_EQ(status_of(m), TC_ERROR_INVALID_MESH) << "no vertices";
    m = quad();
    m.faces.clear();
    EXPECT_EQ(status_of(m), TC_ERROR_INVALID_MESH) << "no triangles";
    m = quad();
    m.faces.push_back(1);
    EXPECT_EQ(status_of(m), TC_ERROR_INVALID_MESH) << "index count not a multiple of 3";
}

TEST(Validation, NonFinite) {
    const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                         -std::numeric_limits<float>::infinity()};
    for (float b : bad) {
        for (int c = 0; c < 3; ++c) {
            tc::HostMesh m = quad();
            (&m.positions[2].x)[c] = b;
            EXPECT_EQ(status_of(m), TC_ERROR_NON_FINITE) << "position component " << c << " = " << b;
        }
        tc::HostMesh m = quad();
        m.uvs[1].y = b;
        EXPECT_EQ(status_of(m), TC_ERROR_NON_FINITE) << "uv = " << b;
    }
}

TEST(Validation, IndexOutOfRange) {
    tc::HostMesh m = quad();
    m.faces[4] = 4;  // == vertex count
    EXPECT_EQ(status_of(m), TC_ERROR_OUT_OF_RANGE);
    m.faces[4] = 0xffffffffu;
    EXPECT_EQ(status_of(m), TC_ERROR_OUT_OF_RANGE);
}

TEST(Validation, DegenerateTriangles) {
    tc::HostMesh m = quad();
    m.faces = {0, 1, 2, 0, 2, 2};  // repeats a vertex (vertex 3 unused too: the face is reported first)
    EXPECT_EQ(status_of(m), TC_ERROR_DEGENERATE_TRIANGLE);
    m = quad();
    m.faces = {0, 1, 2, 3, 0, 3};
    EXPECT_EQ(status_of(m), TC_ERROR_DEGENERATE_TRIANGLE);
    // zero area: three collinear points
    m = quad();
    m.positions[3] = vec3{2, 2, 0};  // on the diagonal 0-2
    EXPECT_EQ(status_of(m), TC_ERROR_DEGENERATE_TRIANGLE);
    // near-zero area: a sliver whose height is ~1e-8 of its size (the check is
    // relative: twice the area against 1e-7 of the squared edge lengths)
    m = quad();
    m.positions[3] = vec3{0.5f, 0.5f, 1e-8f};
    EXPECT_EQ(status_of(m), TC_ERROR_DEGENERATE_TRIANGLE);
    // coincident vertices (distinct indices, same position)
    m = quad();
    m.positions[3] = m.positions[0];
    EXPECT_EQ(status_of(m), TC_ERROR_DEGENERATE_TRIANGLE);
    // a thin but honest triangle is accepted
    m = quad();
    m.positions[3] = vec3{0.5f, 0.52f, 0};
    m.faces = {0, 1, 2, 0, 2, 3};
    EXPECT_EQ(status_of(m), TC_OK);
}

TEST(Validation, UnusedVertex) {
    tc::HostMesh m = quad();
    m.positions.push_back(vec3{5, 5, 5});
    m.uvs.push_back(vec2{0, 0});
    EXPECT_EQ(status_of(m), TC_ERROR_INVALID_MESH);
}

TEST(Validation, NonManifoldAndWinding) {
    // Three triangles on edge 0-1.
    tc::HostMesh m;
    m.positions = {vec3{0, 0, 0}, vec3{1, 0, 0}, vec3{0.5f, 1, 0}, vec3{0.5f, -1, 0}, vec3{0.5f, 0, 1}};
    m.faces = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    EXPECT_EQ(status_of(m), TC_ERROR_NON_MANIFOLD);
    // Two triangles winding their shared edge the same way.
    m = quad();
    m.faces = {0, 1, 2, 0, 3, 2};
    EXPECT_EQ(status_of(m), TC_ERROR_NON_MANIFOLD);
    // One face flipped inside a grid.
    m = grid(4, 4);
    std::swap(m.faces[3 * 13 + 1], m.faces[3 * 13 + 2]);
    EXPECT_EQ(status_of(m), TC_ERROR_NON_MANIFOLD);
}

TEST(Validation, FirstProblemIsReported) {
    // A non-finite position is found before an index past the end.
    tc::HostMesh m = quad();
    m.positions[0].x = std::numeric_limits<float>::quiet_NaN();
    m.faces[5] = 9;
    EXPECT_EQ(status_of(m), TC_ERROR_NON_FINITE);
}
