// test_pins.cpp - tc_cloth_pin, tc_cloth_unpin and tc_cloth_pull.
#include "capi_test_util.h"

using namespace tct;

namespace {
// The 8x8 grid in the XY plane: vertex j * 9 + i rests at (i / 8, j / 8, 0).
constexpr uint32_t kTopLeft = 72, kTopRight = 80, kCentre = 40;
}  // namespace

TEST_CASE("pin, unpin and pull reject bad arguments and change nothing", "[pin]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 8, 8);
    step(c, 2);
    const uint32_t V = vertex_count(c);
    const float ok[3] = {0.0f, 0.0f, 0.0f};
    for (uint32_t v : {V, V + 1, 0xffffffffu}) {
        INFO("vertex " << v);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_pin(c, v, ok), TC_ERROR_OUT_OF_RANGE);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_unpin(c, v), TC_ERROR_OUT_OF_RANGE);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_pull(c, v, ok), TC_ERROR_OUT_OF_RANGE);
    }
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_pin(c, 0, nullptr), TC_ERROR_NULL_POINTER);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_pull(c, 0, nullptr), TC_ERROR_NULL_POINTER);
    for (int k = 0; k < 3; ++k) {
        for (float bad : {kNaN, kInf}) {
            float t[3] = {0.5f, 0.5f, 0.0f};
            t[k] = bad;
            INFO("component " << k << " = " << bad);
            TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_pin(c, 0, t), TC_ERROR_NON_FINITE);
            TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_pull(c, 0, t), TC_ERROR_NON_FINITE);
        }
    }
    // none of the rejected calls left a pin or a force behind: it falls like a twin
    tc_cloth* twin = make_grid(ctx, 8, 8);
    step(twin, 2);
    step(c, 10);
    step(twin, 10);
    CHECK(bit_equal(positions(c), positions(twin)));
}

TEST_CASE("a pinned vertex stays exactly at its target while the rest falls", "[pin]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 8, 8);
    const std::vector<float> x0 = positions(c);
    const float target[3] = {0.0f, 1.0f, 0.0f};  // where kTopLeft rests
    TC_REQUIRE_OK(tc_cloth_pin(c, kTopLeft, target));
    // A stiff sheet swings about its pin like a pendulum (period ~2 s), so
    // watch the whole second rather than only its end.
    double lowest_mean = 1e30, lowest_free_corner = 1e30, farthest = 0;
    bool pin_exact = true;
    for (int k = 0; k < 60; ++k) {
        step(c, 1);
        const std::vector<float> x = positions(c);
        REQUIRE(all_finite(x));
        pin_exact = pin_exact && x[3 * kTopLeft] == target[0] && x[3 * kTopLeft + 1] == target[1] &&
                    x[3 * kTopLeft + 2] == target[2];
        lowest_mean = std::min(lowest_mean, mean(x).y);
        lowest_free_corner = std::min(lowest_free_corner, at(x, kTopRight).y);
        for (uint32_t v = 0; v < 81; ++v) farthest = std::max(farthest, length(at(x, v) - v3(target)));
    }
    CHECK(pin_exact);  // after every step
    CHECK(lowest_mean < mean(x0).y - 0.1);                   // the rest fell
    CHECK(lowest_free_corner < at(x0, kTopRight).y - 0.3);  // the free corner swung down
    // hanging, not falling freely: the cloth stayed within reach of the pin
    // (the diagonal is 1.41 m; free fall would have taken it 4.9 m away)
    CHECK(farthest < 1.6);

    SECTION("pinning again moves the target") {
        const float moved[3] = {0.2f, 1.1f, 0.05f};
        TC_REQUIRE_OK(tc_cloth_pin(c, kTopLeft, moved));
        step(c, 1);
        std::vector<float> y = positions(c);
        CHECK(y[3 * kTopLeft] == moved[0]);
        CHECK(y[3 * kTopLeft + 1] == moved[1]);
        CHECK(y[3 * kTopLeft + 2] == moved[2]);
        step(c, 20);
        y = positions(c);
        CHECK(y[3 * kTopLeft] == moved[0]);
        CHECK(y[3 * kTopLeft + 1] == moved[1]);
        CHECK(y[3 * kTopLeft + 2] == moved[2]);
    }
    SECTION("unpinning lets it fall") {
        TC_REQUIRE_OK(tc_cloth_unpin(c, kTopLeft));
        step(c, 15);
        const std::vector<float> y = positions(c);
        CHECK(y[3 * kTopLeft + 1] < target[1] - 0.05f);
        TC_CHECK_OK(tc_cloth_unpin(c, kTopLeft));  // unpinning an unpinned vertex is harmless
    }
    SECTION("a pulled pinned vertex stays at its target") {
        const float f[3] = {0.0f, 0.0f, 1.0f};
        TC_REQUIRE_OK(tc_cloth_pull(c, kTopLeft, f));
        step(c, 10);
        const std::vector<float> y = positions(c);
        CHECK(y[3 * kTopLeft] == target[0]);
        CHECK(y[3 * kTopLeft + 1] == target[1]);
        CHECK(y[3 * kTopLeft + 2] == target[2]);
    }
}

TEST_CASE("two pins hold the top edge", "[pin]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 8, 8);
    const float l[3] = {0.0f, 1.0f, 0.0f}, r[3] = {1.0f, 1.0f, 0.0f};
    TC_REQUIRE_OK(tc_cloth_pin(c, kTopLeft, l));
    TC_REQUIRE_OK(tc_cloth_pin(c, kTopRight, r));
    step(c, 40);
    const std::vector<float> x = positions(c);
    CHECK(at(x, kTopLeft).y == 1.0);
    CHECK(at(x, kTopRight).y == 1.0);
    CHECK(at(x, kTopRight).x == 1.0);
    for (uint32_t k = 0; k < 81; ++k) {
        CHECK(at(x, k).y <= 1.0 + 1e-3);
        CHECK(at(x, k).y > -0.5);  // held up, not in free fall (which would be at y < -1.9)
    }
}

TEST_CASE("a pull moves its vertex along the force", "[pull]") {
    Context ctx;
    const tc_cloth_desc d = no_gravity_desc();
    for (float fz : {0.01f, -0.01f}) {
        INFO("force (0, 0, " << fz << ")");
        tc_cloth* c = make_grid(ctx, 8, 8, &d);
        const std::vector<float> x0 = positions(c);
        const float f[3] = {0.0f, 0.0f, fz};
        TC_REQUIRE_OK(tc_cloth_pull(c, kCentre, f));
        step(c, 20);
        const std::vector<float> x = positions(c);
        REQUIRE(all_finite(x));
        const V3 dc = at(x, kCentre) - at(x0, kCentre);
        const V3 dir{0, 0, fz > 0 ? 1.0 : -1.0};
        INFO("centre moved by (" << dc.x << ", " << dc.y << ", " << dc.z << ")");
        CHECK(dot(dc, dir) > 1e-3);
        CHECK(dot(dc, dir) > 0.9 * length(dc));  // along the force
        // the pulled vertex leads: it moved at least as far as any other
        for (uint32_t k = 0; k < 81; ++k) CHECK(dot(at(x, k) - at(x0, k), dir) <= dot(dc, dir) + 1e-6);
        tc_cloth_destroy(c);
    }
}

TEST_CASE("a zero force releases a pull", "[pull]") {
    Context ctx;
    const tc_cloth_desc d = no_gravity_desc();
    const float f[3] = {0.0f, 0.0f, 0.01f}, zero[3] = {0.0f, 0.0f, 0.0f};

    SECTION("released before any step: nothing moves") {
        tc_cloth* c = make_grid(ctx, 8, 8, &d);
        const std::vector<float> x0 = positions(c);
        TC_REQUIRE_OK(tc_cloth_pull(c, kCentre, f));
        TC_REQUIRE_OK(tc_cloth_pull(c, kCentre, zero));
        step(c, 10);
        CHECK(max_abs_diff(positions(c), x0) < 1e-6);
    }
    SECTION("released midway: it moves less far than one pulled throughout") {
        tc_cloth* held = make_grid(ctx, 8, 8, &d);
        tc_cloth* released = make_grid(ctx, 8, 8, &d);
        TC_REQUIRE_OK(tc_cloth_pull(held, kCentre, f));
        TC_REQUIRE_OK(tc_cloth_pull(released, kCentre, f));
        step(held, 5);
        step(released, 5);
        TC_REQUIRE_OK(tc_cloth_pull(released, kCentre, zero));
        step(held, 15);
        step(released, 15);
        const double zh = at(positions(held), kCentre).z, zr = at(positions(released), kCentre).z;
        CHECK(zr > 0.0);        // it kept its momentum
        CHECK(zr < zh - 1e-3);  // but no longer accelerates
    }
}

TEST_CASE("tc_cloth_set_pins pins many vertices in one call, all or nothing", "[pin][set_pins]") {
    Context ctx;
    // the top row of the 8 x 8 grid: vertices 72 to 80 at y = 1
    std::vector<uint32_t> top;
    std::vector<float> targets;
    for (uint32_t i = 0; i <= 8; ++i) {
        top.push_back(72 + i);
        targets.insert(targets.end(), {i / 8.0f, 1.0f, 0.0f});
    }
    SECTION("bad lists are refused and pin nothing") {
        tc_cloth* c = make_grid(ctx, 8, 8);
        std::vector<uint32_t> twice = top;
        twice[3] = twice[5];
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_pins(c, twice.data(), targets.data(), 9), TC_ERROR_INVALID_ARGUMENT);
        std::vector<uint32_t> past = top;
        past[8] = 81;
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_pins(c, past.data(), targets.data(), 9), TC_ERROR_OUT_OF_RANGE);
        std::vector<float> nan = targets;
        nan[3 * 6 + 1] = kNaN;
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_pins(c, top.data(), nan.data(), 9), TC_ERROR_NON_FINITE);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_pins(c, nullptr, targets.data(), 9), TC_ERROR_NULL_POINTER);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_pins(c, top.data(), nullptr, 9), TC_ERROR_NULL_POINTER);
        TC_CHECK_OK(tc_cloth_set_pins(c, nullptr, nullptr, 0));  // nothing to do
        // none of the refused calls pinned anything: the whole cloth falls
        step(c, 20);
        const std::vector<float> x = positions(c);
        for (uint32_t v : top) CHECK(at(x, v).y < 0.9);
    }
    SECTION("the same as one tc_cloth_pin per vertex, bit for bit") {
        tc_cloth* a = make_grid(ctx, 8, 8);
        tc_cloth* b = make_grid(ctx, 8, 8);
        TC_REQUIRE_OK(tc_cloth_set_pins(a, top.data(), targets.data(), 9));
        for (uint32_t k = 0; k < 9; ++k) TC_REQUIRE_OK(tc_cloth_pin(b, top[k], &targets[3 * k]));
        for (int frame = 0; frame < 30; ++frame) {
            // the whole edge moves a little every frame, as a hand would
            for (uint32_t k = 0; k < 9; ++k) targets[3 * k + 2] = 0.01f * frame;
            TC_REQUIRE_OK(tc_cloth_set_pins(a, top.data(), targets.data(), 9));
            for (uint32_t k = 0; k < 9; ++k) TC_REQUIRE_OK(tc_cloth_pin(b, top[k], &targets[3 * k]));
            step(a, 1);
            step(b, 1);
        }
        const std::vector<float> xa = positions(a), xb = positions(b);
        CHECK(bit_equal(xa, xb));
        for (uint32_t k = 0; k < 9; ++k) {
            CHECK(xa[3 * top[k]] == targets[3 * k]);
            CHECK(xa[3 * top[k] + 1] == 1.0f);
            CHECK(xa[3 * top[k] + 2] == targets[3 * k + 2]);
        }
        // the rest hangs below the edge and follows it
        for (uint32_t v = 0; v <= 8; ++v) CHECK(at(xa, v).y < 0.1);
        CHECK(mean(xa).z > 0.05);
    }
}
