// test_colliders.cpp - tc_cloth_set_spheres and the ground plane.
#include "capi_test_util.h"

using namespace tct;

namespace {

// The smallest distance of any vertex from a sphere's centre.
double min_distance(const std::vector<float>& x, V3 centre) {
    double m = 1e30;
    for (uint32_t k = 0; k < x.size() / 3; ++k) m = std::min(m, length(at(x, k) - centre));
    return m;
}

// The 8x8 horizontal test cloth: 1 m square at y = 0.5 over the origin;
// vertex 40 is its centre.
constexpr uint32_t kCentre = 40;

}  // namespace

TEST_CASE("tc_cloth_set_spheres rejects bad spheres and changes nothing", "[spheres]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 4, 4);
    std::vector<float> many(4 * 65);
    for (uint32_t i = 0; i < 65; ++i) {
        many[4 * i] = float(i);
        many[4 * i + 1] = -10.0f;
        many[4 * i + 2] = 0.0f;
        many[4 * i + 3] = 0.25f;
    }
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_spheres(c, many.data(), 65), TC_ERROR_INVALID_ARGUMENT);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_spheres(c, many.data(), 1000), TC_ERROR_INVALID_ARGUMENT);
    TC_CHECK_OK(tc_cloth_set_spheres(c, many.data(), 64));  // the most allowed

    for (float r : {0.0f, -0.0f, -1.0f}) {
        INFO("radius " << r);
        const float s[8] = {0, -10, 0, 0.5f, 0, -20, 0, r};  // the second is bad
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_spheres(c, s, 2), TC_ERROR_INVALID_ARGUMENT);
    }
    for (int k = 0; k < 4; ++k) {
        for (float bad : {kNaN, kInf}) {
            float s[4] = {0, -10, 0, 0.5f};
            s[k] = bad;
            INFO("component " << k << " = " << bad);
            TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_spheres(c, s, 1), TC_ERROR_NON_FINITE);
        }
    }
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_spheres(c, nullptr, 1), TC_ERROR_NULL_POINTER);
    TC_CHECK_OK(tc_cloth_set_spheres(c, nullptr, 0));  // count 0 removes all
    TC_CHECK_OK(tc_cloth_set_spheres(c, many.data(), 0));
}

TEST_CASE("a cloth dropped on a sphere stays outside it", "[spheres]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, horizontal_grid(0.5f));
    const V3 centre{0, 0, 0};
    const float r = 0.3f;
    const float s[4] = {0, 0, 0, r};
    TC_REQUIRE_OK(tc_cloth_set_spheres(c, s, 1));

    SECTION("it rests on top") {
        step(c, 60);
        const std::vector<float> x = positions(c);
        REQUIRE(all_finite(x));
        CHECK(min_distance(x, centre) >= r - 1e-3);
        CHECK(at(x, kCentre).y >= r - 1e-3);
        CHECK(at(x, kCentre).y < r + 0.05);  // it got there
        CHECK(mean(x).y < 0.3);              // and draped
        // the normals stay unit length on the draped shape
        const std::vector<float> n = normals(c);
        for (uint32_t k = 0; k < 81; ++k) CHECK(length(at(n, k)) == Approx(1.0).margin(1e-4));
    }
    SECTION("a failed call keeps the previous spheres") {
        const float bad[4] = {0, 0, 0, -1};
        TC_CHECK_FAILS(tc_cloth_set_spheres(c, bad, 1), TC_ERROR_INVALID_ARGUMENT);
        step(c, 60);
        const std::vector<float> x = positions(c);
        CHECK(min_distance(x, centre) >= r - 1e-3);
        CHECK(at(x, kCentre).y >= r - 1e-3);
    }
    SECTION("count 0 removes the spheres") {
        TC_REQUIRE_OK(tc_cloth_set_spheres(c, nullptr, 0));
        step(c, 60);
        CHECK(at(positions(c), kCentre).y < -1.0);  // fell through where the sphere was
    }
    SECTION("setting spheres replaces the previous set") {
        const float elsewhere[4] = {5, 0, 0, r};
        TC_REQUIRE_OK(tc_cloth_set_spheres(c, elsewhere, 1));
        step(c, 60);
        CHECK(at(positions(c), kCentre).y < -1.0);
    }
}

TEST_CASE("several spheres are all respected", "[spheres]") {
    // Two spheres with a gap: the cloth drapes over both and then slides down
    // between them. At no step may a vertex be inside either, and it must
    // have touched both.
    Context ctx;
    tc_cloth* c = make_grid(ctx, horizontal_grid(0.5f, 1.0f, 8));
    const float s[8] = {-0.3f, 0.0f, 0.0f, 0.2f, 0.3f, 0.0f, 0.0f, 0.2f};
    TC_REQUIRE_OK(tc_cloth_set_spheres(c, s, 2));
    const V3 a{-0.3, 0, 0}, b{0.3, 0, 0};
    double closest_a = 1e30, closest_b = 1e30;
    for (int k = 0; k < 60; ++k) {
        step(c, 1);
        const std::vector<float> x = positions(c);
        REQUIRE(all_finite(x));
        const double da = min_distance(x, a), db = min_distance(x, b);
        INFO("step " << k + 1);
        CHECK(da >= 0.2 - 1e-3);
        CHECK(db >= 0.2 - 1e-3);
        closest_a = std::min(closest_a, da);
        closest_b = std::min(closest_b, db);
    }
    CHECK(closest_a < 0.2 + 0.02);
    CHECK(closest_b < 0.2 + 0.02);
}

TEST_CASE("the ground plane stops a falling cloth", "[ground]") {
    Context ctx;
    for (float h : {0.0f, -0.2f}) {
        INFO("ground_height " << h);
        tc_cloth_desc d = cloth_desc();
        d.ground_enabled = 1;
        d.ground_height = h;
        tc_cloth* c = make_grid(ctx, horizontal_grid(0.5f), &d);
        step(c, 120);
        const std::vector<float> x = positions(c);
        REQUIRE(all_finite(x));
        for (uint32_t k = 0; k < x.size() / 3; ++k) CHECK(at(x, k).y >= h - 1e-4);
        CHECK(mean(x).y < h + 0.05);  // it came down and lies there
        tc_cloth_destroy(c);
    }
    SECTION("without the ground it falls through y = 0") {
        tc_cloth* c = make_grid(ctx, horizontal_grid(0.5f));
        step(c, 60);
        CHECK(mean(positions(c)).y < -1.0);
    }
}
