// test_step.cpp - tc_cloth_step: dt checks, gravity, rest without forces,
// determinism, and the roll-back on divergence.
#include "capi_test_util.h"

using namespace tct;

TEST_CASE("tc_cloth_step rejects a bad dt and leaves the cloth unchanged", "[step]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 4, 4);
    step(c, 2);  // moving, so that a wrongly taken step would show
    // the documented range is [1e-6, 1] s
    for (float dt : {0.0f, -0.0f, -0.01f, 1.0001f, 2.0f, std::numeric_limits<float>::max(), 9e-7f, 1e-20f,
                     std::numeric_limits<float>::denorm_min()}) {
        INFO("dt " << dt);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_step(c, dt), TC_ERROR_INVALID_ARGUMENT);
    }
    for (float dt : {kNaN, kInf, -kInf}) {
        INFO("dt " << dt);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_step(c, dt), TC_ERROR_NON_FINITE);
    }
    TC_CHECK_OK(tc_cloth_step(c, 1.0f));  // the ends are allowed
    TC_CHECK_OK(tc_cloth_step(c, 1e-6f));
    CHECK(all_finite(positions(c)));
}

TEST_CASE("under gravity an unpinned cloth falls", "[step]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 8, 8);
    const std::vector<float> x0 = positions(c);
    const int n = 10;
    const double dt = 1.0 / 60.0;
    step(c, n, float(dt));
    const std::vector<float> x = positions(c), v = velocities(c);
    REQUIRE(all_finite(x));
    REQUIRE(all_finite(v));
    const V3 d = mean(x) - mean(x0);
    const double t = n * dt, free_fall = 0.5 * 9.81 * t * t;
    CHECK(d.y < 0.0);
    // roughly free fall (implicit integration and damping lose a little)
    CHECK(-d.y > 0.5 * free_fall);
    CHECK(-d.y < 2.0 * free_fall);
    CHECK(std::fabs(d.x) < 1e-3);
    CHECK(std::fabs(d.z) < 1e-3);
    CHECK(mean(v).y < 0.0);
    // the sheet fell as a whole: every vertex went down
    for (uint32_t k = 0; k < 81; ++k) CHECK(at(x, k).y < at(x0, k).y);
}

TEST_CASE("with no gravity and no forces nothing moves", "[step]") {
    Context ctx;
    const tc_cloth_desc d = no_gravity_desc();
    tc_cloth* c = make_grid(ctx, 8, 8, &d);
    const std::vector<float> x0 = positions(c);
    step(c, 20);
    // (float rounding of positions near 1 m, divided by a substep, is ~1e-4 m/s)
    CHECK(max_abs_diff(positions(c), x0) < 1e-5);
    for (float f : velocities(c)) CHECK(std::fabs(f) < 1e-3f);
    CHECK(bit_equal(rest_positions(c), x0));
}

TEST_CASE("stepping is deterministic", "[step]") {
    Context ctx;
    const float corner[3] = {1.0f, 1.0f, 0.0f};  // vertex 80 of the 8x8 grid rests here
    tc_cloth* a = make_grid(ctx, 8, 8);
    tc_cloth* b = make_grid(ctx, 8, 8);
    TC_REQUIRE_OK(tc_cloth_pin(a, 80, corner));
    TC_REQUIRE_OK(tc_cloth_pin(b, 80, corner));
    step(a, 15);
    step(b, 15);
    CHECK(bit_equal(positions(a), positions(b)));
    CHECK(bit_equal(velocities(a), velocities(b)));
}

TEST_CASE("a step that diverges is rolled back", "[step]") {
    Context ctx;
    tc_cloth_desc d = cloth_desc();
    d.max_speed = 0.01f;  // one step of gravity passes it
    tc_cloth* c = make_grid(ctx, 4, 4, &d);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_step(c, 1.0f / 60.0f), TC_ERROR_DIVERGED);
    // the cloth keeps working with a sane limit
    d.max_speed = 1000.0f;
    TC_REQUIRE_OK(tc_cloth_set_desc(c, &d));
    step(c, 2);
    CHECK(all_finite(positions(c)));
}

// Regression: the roll-back must undo every substep of the call, not only the
// one that diverged (fixed in 0b8827b, one divergence check per frame).
TEST_CASE("a step that diverges in a later substep is rolled back entirely", "[step]") {
    Context ctx;
    tc_cloth_desc d = cloth_desc();
    d.damping = 0.0f;
    d.substeps = 2;
    // dt 0.1 in two substeps of free fall: speed 0.49 m/s after the first,
    // 0.98 m/s after the second; the limit lies between them.
    d.max_speed = 0.7f;
    tc_cloth* c = make_grid(ctx, 4, 4, &d);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_step(c, 0.1f), TC_ERROR_DIVERGED);
}

TEST_CASE("the smallest allowed dt moves a cloth at rest by almost nothing", "[step]") {
    // (dt used to be (0, 1]; below ~1e-19 dt * dt underflowed in the solver
    // and a cloth at rest "diverged". The range is now [1e-6, 1].)
    Context ctx;
    tc_cloth* c = make_grid(ctx, 4, 4);
    const std::vector<float> x0 = positions(c);
    for (int k = 0; k < 3; ++k) TC_CHECK_OK(tc_cloth_step(c, 1e-6f));
    CHECK(all_finite(velocities(c)));
    CHECK(max_abs_diff(positions(c), x0) < 1e-5);
}
