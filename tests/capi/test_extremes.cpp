// test_extremes.cpp - every float the API takes, across the whole float range
// (denormals to FLT_MAX, both signs): each call either works or is refused
// with a status that leaves the cloth unchanged, and no later step, cut, tear
// or melt makes a NaN or infinity in any buffer the host can read.
#include "capi_test_util.h"

#include <cfloat>
#include <functional>

using namespace tct;

namespace {

// Magnitudes from the smallest denormal to the largest float.
const float kMagnitudes[] = {1.4e-45f, 1e-38f, 1e-20f, 1e-6f, 1e6f, 1e12f, 1e19f, 1e30f, 3e38f, FLT_MAX};

// Every float buffer the host can read is finite; temperatures too where
// heat is on.
void require_finite_buffers(const tc_cloth* c) {
    if (vertex_count(c) == 0) return;  // melted away
    CHECK(all_finite(positions(c)));
    CHECK(all_finite(rest_positions(c)));
    CHECK(all_finite(velocities(c)));
    CHECK(all_finite(normals(c)));
    CHECK(all_finite(uvs(c)));
    const uint32_t n = vertex_count(c);
    std::vector<float> t(n + 1, kNaN);
    if (tc_cloth_read_temperatures(c, t.data(), n) == TC_OK) {
        t.resize(n);
        CHECK(all_finite(t));
    }
}

// Steps that either work or are refused as a divergence (and rolled back).
void step_and_check(tc_cloth* c, int steps) {
    for (int k = 0; k < steps; ++k) {
        const tc_status s = tc_cloth_step(c, 1.0f / 60.0f);
        INFO("step " << k << ": " << last_error());
        CHECK((s == TC_OK || s == TC_ERROR_DIVERGED));
    }
    require_finite_buffers(c);
}

// A call on a fresh tearing 8 x 8 grid with heat on: its status is TC_OK or
// an error that changed nothing; then five steps and a cut keep every
// buffer finite.
void try_call(tc_context* ctx, const char* what, float value, const std::function<tc_status(tc_cloth*)>& call) {
    INFO(what << " with " << value);
    tc_cloth_desc d = cloth_desc();
    d.tear_strain = 1.5f;
    tc_cloth* c = make_grid(ctx, 8, 8, &d);
    const float warm[5] = {0.5f, 0.5f, 0.0f, 0.3f, 50.0f};
    TC_REQUIRE_OK(tc_cloth_set_heat_sources(c, warm, 1));
    const Snapshot before = snapshot(c);
    const tc_status s = call(c);
    INFO("-> " << St{s} << ": " << last_error());
    if (s != TC_OK) {
        CHECK(!last_error().empty());
        check_same(before, snapshot(c));
    }
    require_finite_buffers(c);
    step_and_check(c, 5);
    const float knife[6] = {0.5f, -0.2f, 0.0f, 0.5f, 1.2f, 0.0f}, blade[3] = {0.0f, 0.0f, 1.0f};
    const tc_status sc = tc_cloth_cut_rest(c, knife, 2, blade, nullptr);
    CHECK((sc == TC_OK || sc == TC_ERROR_DEGENERATE_TRIANGLE || sc == TC_ERROR_BUDGET));
    step_and_check(c, 2);
    tc_cloth_destroy(c);
}

template <class Fn>
void over_float_range(Fn fn) {
    for (float m : kMagnitudes)
        for (float sign : {1.0f, -1.0f}) fn(sign * m);
}

}  // namespace

TEST_CASE("Pins, pulls, spheres and heat anywhere in float range work or are refused, and stay finite", "[extremes]") {
    Context ctx;
    over_float_range([&](float e) {
        try_call(ctx, "pin target", e, [&](tc_cloth* c) {
            const float t[3] = {e, 0.5f, e};
            return tc_cloth_pin(c, 80, t);
        });
        try_call(ctx, "pull force", e, [&](tc_cloth* c) {
            const float f[3] = {e, e, 0.0f};
            return tc_cloth_pull(c, 40, f);
        });
        try_call(ctx, "sphere", e, [&](tc_cloth* c) {
            const float s[8] = {e, 0.5f, 0.0f, 0.25f, 0.5f, 0.5f, 0.0f, std::fabs(e)};
            return tc_cloth_set_spheres(c, s, 2);
        });
        try_call(ctx, "heat source", e, [&](tc_cloth* c) {
            const float s[10] = {e, e, 0.0f, 1.0f, 100.0f, 0.5f, 0.5f, 0.0f, std::fabs(e), e};
            return tc_cloth_set_heat_sources(c, s, 2);
        });
        try_call(ctx, "temperatures", e, [&](tc_cloth* c) {
            std::vector<float> t(vertex_count(c), e);
            t[0] = -e;
            return tc_cloth_set_temperatures(c, t.data(), uint32_t(t.size()));
        });
        try_call(ctx, "knife", e, [&](tc_cloth* c) {
            const float k[6] = {e, 0.5f, 0.0f, -e, 0.5f, 0.0f}, blade[3] = {0.0f, 0.0f, e};
            return tc_cloth_cut(c, k, 2, blade, nullptr);
        });
        try_call(ctx, "view_proj", e, [&](tc_cloth* c) {
            const float vp[16] = {e, 0, 0, 0, 0, e, 0, 0, 0, 0, e, -1, 0, 0, e, 1};
            const float p[4] = {-1.0f, 0.1f, 1.0f, 0.1f};
            return tc_cloth_cut_screen(c, vp, p, 2, nullptr);
        });
        try_call(ctx, "screen points", e, [&](tc_cloth* c) {
            const float vp[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, -1, 0, 0, -0.2f, 0};
            const float p[4] = {e, 0.1f, -e, 0.1f};
            return tc_cloth_cut_screen(c, vp, p, 2, nullptr);
        });
    });
}

TEST_CASE("Descs anywhere in float range are refused or give finite cloths", "[extremes]") {
    Context ctx;
    over_float_range([&](float e) {
        const std::function<void(tc_cloth_desc&)> edits[] = {
            [&](tc_cloth_desc& d) { d.gravity[1] = e; },
            [&](tc_cloth_desc& d) { d.density = e; },
            [&](tc_cloth_desc& d) { d.stretch_stiffness = d.bend_stiffness = e; },
            [&](tc_cloth_desc& d) { d.max_speed = d.collision_margin = e; },
            [&](tc_cloth_desc& d) { d.heat_diffusivity = d.heat_cooling = e; },
            [&](tc_cloth_desc& d) { d.ambient_temperature = e; },
            [&](tc_cloth_desc& d) {
                d.melt_temperature = e;
                d.shrink_temperature = e - std::fabs(e) * 0.5f - 1.0f;
            },
            [&](tc_cloth_desc& d) { d.tear_strain = 1.0f + std::fabs(e); },
        };
        for (size_t k = 0; k < sizeof(edits) / sizeof(edits[0]); ++k) {
            INFO("desc edit " << k << " with " << e);
            tc_cloth_desc d = cloth_desc();
            edits[k](d);
            const tc_grid_desc g = grid_desc(8, 8);
            tc_cloth* c = nullptr;
            const tc_status s = tc_cloth_create_grid(ctx, &d, &g, &c);
            INFO("create -> " << St{s} << ": " << last_error());
            if (s != TC_OK) {
                CHECK(c == nullptr);
                CHECK(!last_error().empty());
                continue;
            }
            const float hot[5] = {0.5f, 0.5f, 0.0f, 0.4f, 1e4f};
            TC_CHECK_OK(tc_cloth_set_heat_sources(c, hot, 1));
            step_and_check(c, 5);
            tc_cloth_destroy(c);
        }
    });
}

TEST_CASE("Grids of any size and place are refused or give finite cloths", "[extremes]") {
    Context ctx;
    over_float_range([&](float e) {
        for (int k = 0; k < 2; ++k) {
            INFO((k ? "origin " : "size ") << e);
            tc_grid_desc g = grid_desc(8, 8);
            if (k) g.origin[0] = g.origin[2] = e;
            else g.width = g.height = e;
            tc_cloth* c = nullptr;
            const tc_status s = tc_cloth_create_grid(ctx, nullptr, &g, &c);
            INFO("create -> " << St{s} << ": " << last_error());
            if (s != TC_OK) {
                CHECK(c == nullptr);
                continue;
            }
            require_finite_buffers(c);
            step_and_check(c, 3);
            tc_cloth_destroy(c);
        }
    });
}
