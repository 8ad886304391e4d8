// test_desc.cpp - tc_cloth_desc validation at creation and in
// tc_cloth_set_desc, and that set_desc applies a valid desc.
#include <functional>

#include "capi_test_util.h"

using namespace tct;

namespace {

tc_cloth* const kSentinel = reinterpret_cast<tc_cloth*>(uintptr_t(0x5e18));

struct BadDesc {
    const char* what;
    const char* field;  // tc_last_error should name it (nullptr: don't check)
    std::function<void(tc_cloth_desc&)> edit;
    tc_status expected;
};

std::vector<BadDesc> bad_descs() {
    std::vector<BadDesc> v = {
        {"density 0", "density", [](tc_cloth_desc& d) { d.density = 0; }, TC_ERROR_INVALID_ARGUMENT},
        {"density < 0", "density", [](tc_cloth_desc& d) { d.density = -0.2f; }, TC_ERROR_INVALID_ARGUMENT},
        {"stretch_stiffness < 0", "stretch_stiffness", [](tc_cloth_desc& d) { d.stretch_stiffness = -1; },
         TC_ERROR_INVALID_ARGUMENT},
        {"bend_stiffness < 0", "bend_stiffness", [](tc_cloth_desc& d) { d.bend_stiffness = -0.001f; },
         TC_ERROR_INVALID_ARGUMENT},
        {"strain_min > 1", "strain_min", [](tc_cloth_desc& d) { d.strain_min = d.strain_max = 1.5f; },
         TC_ERROR_INVALID_ARGUMENT},
        {"strain_min > strain_max", "strain", [](tc_cloth_desc& d) {
             d.strain_min = 1.0f;
             d.strain_max = 0.9f;
         },
         TC_ERROR_INVALID_ARGUMENT},
        {"damping 1", "damping", [](tc_cloth_desc& d) { d.damping = 1.0f; }, TC_ERROR_INVALID_ARGUMENT},
        {"damping > 1", "damping", [](tc_cloth_desc& d) { d.damping = 1.5f; }, TC_ERROR_INVALID_ARGUMENT},
        {"damping < 0", "damping", [](tc_cloth_desc& d) { d.damping = -0.1f; }, TC_ERROR_INVALID_ARGUMENT},
        {"iterations 0", "iterations", [](tc_cloth_desc& d) { d.iterations = 0; }, TC_ERROR_INVALID_ARGUMENT},
        {"substeps 0", "substeps", [](tc_cloth_desc& d) { d.substeps = 0; }, TC_ERROR_INVALID_ARGUMENT},
        {"substeps 65", "substeps", [](tc_cloth_desc& d) { d.substeps = 65; }, TC_ERROR_INVALID_ARGUMENT},
        {"chebyshev_rho 1", "chebyshev_rho", [](tc_cloth_desc& d) { d.chebyshev_rho = 1.0f; },
         TC_ERROR_INVALID_ARGUMENT},
        {"chebyshev_rho < 0", "chebyshev_rho", [](tc_cloth_desc& d) { d.chebyshev_rho = -0.5f; },
         TC_ERROR_INVALID_ARGUMENT},
        {"relaxation 0", "relaxation", [](tc_cloth_desc& d) { d.relaxation = 0; }, TC_ERROR_INVALID_ARGUMENT},
        {"relaxation > 1", "relaxation", [](tc_cloth_desc& d) { d.relaxation = 1.1f; }, TC_ERROR_INVALID_ARGUMENT},
        {"friction > 1", "friction", [](tc_cloth_desc& d) { d.friction = 1.1f; }, TC_ERROR_INVALID_ARGUMENT},
        {"friction < 0", "friction", [](tc_cloth_desc& d) { d.friction = -0.1f; }, TC_ERROR_INVALID_ARGUMENT},
        {"cut_snap > 0.45", "cut_snap", [](tc_cloth_desc& d) { d.cut_snap = 0.46f; }, TC_ERROR_INVALID_ARGUMENT},
        {"cut_snap < 0", "cut_snap", [](tc_cloth_desc& d) { d.cut_snap = -0.01f; }, TC_ERROR_INVALID_ARGUMENT},
        {"cut_face_margin > 0.3", "cut_face_margin", [](tc_cloth_desc& d) { d.cut_face_margin = 0.31f; },
         TC_ERROR_INVALID_ARGUMENT},
        {"cut_face_margin < 0", "cut_face_margin", [](tc_cloth_desc& d) { d.cut_face_margin = -0.01f; },
         TC_ERROR_INVALID_ARGUMENT},
        {"tear_strain in (0, 1]", "tear_strain", [](tc_cloth_desc& d) { d.tear_strain = 1.0f; },
         TC_ERROR_INVALID_ARGUMENT},
        {"tear_strain < 0", "tear_strain", [](tc_cloth_desc& d) { d.tear_strain = -1.5f; }, TC_ERROR_INVALID_ARGUMENT},
        {"tear_per_step 0", "tear_per_step", [](tc_cloth_desc& d) { d.tear_per_step = 0; }, TC_ERROR_INVALID_ARGUMENT},
        {"tear_per_step 65", "tear_per_step", [](tc_cloth_desc& d) { d.tear_per_step = 65; },
         TC_ERROR_INVALID_ARGUMENT},
        {"tear_speed 0", "tear_speed", [](tc_cloth_desc& d) { d.tear_speed = 0.0f; }, TC_ERROR_INVALID_ARGUMENT},
        {"struct_size 0", nullptr, [](tc_cloth_desc& d) { d.struct_size = 0; }, TC_ERROR_STRUCT_SIZE},
        {"struct_size below version 1.0's", nullptr,
         [](tc_cloth_desc& d) { d.struct_size = TC_CLOTH_DESC_SIZE_1_0 - 4; }, TC_ERROR_STRUCT_SIZE},
        {"heat_diffusivity < 0", "heat_diffusivity", [](tc_cloth_desc& d) { d.heat_diffusivity = -1e-3f; },
         TC_ERROR_INVALID_ARGUMENT},
        {"heat_cooling < 0", "heat_cooling", [](tc_cloth_desc& d) { d.heat_cooling = -0.1f; },
         TC_ERROR_INVALID_ARGUMENT},
        {"melt_temperature at shrink_temperature", "melt_temperature",
         [](tc_cloth_desc& d) { d.melt_temperature = d.shrink_temperature; }, TC_ERROR_INVALID_ARGUMENT},
        {"shrink_max > 0.9", "shrink_max", [](tc_cloth_desc& d) { d.shrink_max = 0.95f; }, TC_ERROR_INVALID_ARGUMENT},
        {"shrink_max < 0", "shrink_max", [](tc_cloth_desc& d) { d.shrink_max = -0.1f; }, TC_ERROR_INVALID_ARGUMENT},
        {"heat_iterations 0", "heat_iterations", [](tc_cloth_desc& d) { d.heat_iterations = 0; },
         TC_ERROR_INVALID_ARGUMENT},
        {"heat_iterations 65", "heat_iterations", [](tc_cloth_desc& d) { d.heat_iterations = 65; },
         TC_ERROR_INVALID_ARGUMENT},
        {"tether_scale in (0, 1)", "tether_scale", [](tc_cloth_desc& d) { d.tether_scale = 0.5f; },
         TC_ERROR_INVALID_ARGUMENT},
        {"tether_scale < 0", "tether_scale", [](tc_cloth_desc& d) { d.tether_scale = -1.0f; },
         TC_ERROR_INVALID_ARGUMENT},
    };
    // a NaN or an infinity in every float field
    struct FloatField {
        const char* name;
        float* (*ptr)(tc_cloth_desc&);
    };
    static const FloatField floats[] = {
        {"density", [](tc_cloth_desc& d) { return &d.density; }},
        {"stretch_stiffness", [](tc_cloth_desc& d) { return &d.stretch_stiffness; }},
        {"bend_stiffness", [](tc_cloth_desc& d) { return &d.bend_stiffness; }},
        {"strain_min", [](tc_cloth_desc& d) { return &d.strain_min; }},
        {"strain_max", [](tc_cloth_desc& d) { return &d.strain_max; }},
        {"damping", [](tc_cloth_desc& d) { return &d.damping; }},
        {"gravity[0]", [](tc_cloth_desc& d) { return &d.gravity[0]; }},
        {"gravity[1]", [](tc_cloth_desc& d) { return &d.gravity[1]; }},
        {"gravity[2]", [](tc_cloth_desc& d) { return &d.gravity[2]; }},
        {"chebyshev_rho", [](tc_cloth_desc& d) { return &d.chebyshev_rho; }},
        {"relaxation", [](tc_cloth_desc& d) { return &d.relaxation; }},
        {"ground_height", [](tc_cloth_desc& d) { return &d.ground_height; }},
        {"friction", [](tc_cloth_desc& d) { return &d.friction; }},
        {"collision_margin", [](tc_cloth_desc& d) { return &d.collision_margin; }},
        {"max_speed", [](tc_cloth_desc& d) { return &d.max_speed; }},
        {"cut_snap", [](tc_cloth_desc& d) { return &d.cut_snap; }},
        {"cut_face_margin", [](tc_cloth_desc& d) { return &d.cut_face_margin; }},
        {"tear_strain", [](tc_cloth_desc& d) { return &d.tear_strain; }},
        {"heat_diffusivity", [](tc_cloth_desc& d) { return &d.heat_diffusivity; }},
        {"heat_cooling", [](tc_cloth_desc& d) { return &d.heat_cooling; }},
        {"ambient_temperature", [](tc_cloth_desc& d) { return &d.ambient_temperature; }},
        {"shrink_temperature", [](tc_cloth_desc& d) { return &d.shrink_temperature; }},
        {"melt_temperature", [](tc_cloth_desc& d) { return &d.melt_temperature; }},
        {"shrink_max", [](tc_cloth_desc& d) { return &d.shrink_max; }},
        {"tether_scale", [](tc_cloth_desc& d) { return &d.tether_scale; }},
    };
    static std::vector<std::string> names;  // keeps the c_str()s alive
    names.clear();
    names.reserve(2 * (sizeof floats / sizeof floats[0]));
    for (const FloatField& f : floats) {
        for (float bad : {kNaN, kInf}) {
            names.push_back(std::string(std::isnan(bad) ? "NaN " : "+inf ") + f.name);
            auto ptr = f.ptr;
            v.push_back({names.back().c_str(), nullptr, [ptr, bad](tc_cloth_desc& d) { *ptr(d) = bad; },
                         TC_ERROR_NON_FINITE});
        }
    }
    return v;
}

}  // namespace

TEST_CASE("an invalid cloth desc is rejected at creation", "[desc]") {
    Context ctx;
    const tc_grid_desc g = grid_desc(2, 2);
    const QuadMesh q;
    for (const BadDesc& b : bad_descs()) {
        INFO(b.what);
        tc_cloth_desc d = cloth_desc();
        b.edit(d);
        tc_cloth* c = kSentinel;
        TC_CHECK_FAILS(tc_cloth_create_grid(ctx, &d, &g, &c), b.expected);
        CHECK(c == kSentinel);
        if (b.field) CHECK(mentions(last_error(), b.field));
        TC_CHECK_FAILS(tc_cloth_create_mesh(ctx, &d, q.pos.data(), 4, q.idx.data(), 6, nullptr, &c), b.expected);
        CHECK(c == kSentinel);
    }
}

TEST_CASE("tc_cloth_set_desc rejects an invalid desc and leaves the cloth working", "[desc]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 4, 4);
    tc_cloth* twin = make_grid(ctx, 4, 4);  // never given a bad desc
    const float corner[3] = {0.0f, 1.0f, 0.0f};
    TC_REQUIRE_OK(tc_cloth_pin(c, 20, corner));
    TC_REQUIRE_OK(tc_cloth_pin(twin, 20, corner));
    step(c, 2);
    step(twin, 2);
    for (const BadDesc& b : bad_descs()) {
        INFO(b.what);
        tc_cloth_desc d = cloth_desc();
        b.edit(d);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_desc(c, &d), b.expected);
    }
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_desc(c, nullptr), TC_ERROR_NULL_POINTER);
    // the rejected descs changed nothing: it moves exactly like its twin
    step(c, 5);
    step(twin, 5);
    CHECK(bit_equal(positions(c), positions(twin)));
    CHECK(bit_equal(velocities(c), velocities(twin)));
}

TEST_CASE("the documented range ends are accepted", "[desc]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 2, 2);
    const std::vector<std::pair<const char*, std::function<void(tc_cloth_desc&)>>> ok = {
        {"stiffnesses 0", [](tc_cloth_desc& d) { d.stretch_stiffness = d.bend_stiffness = 0; }},
        {"strain range [0.9, 1.1]", [](tc_cloth_desc& d) { d.strain_min = 0.9f, d.strain_max = 1.1f; }},
        {"damping 0", [](tc_cloth_desc& d) { d.damping = 0; }},
        {"damping 0.99", [](tc_cloth_desc& d) { d.damping = 0.99f; }},
        {"iterations 1", [](tc_cloth_desc& d) { d.iterations = 1; }},
        {"chebyshev_rho 0 (plain Jacobi)", [](tc_cloth_desc& d) { d.chebyshev_rho = 0; }},
        {"relaxation 1", [](tc_cloth_desc& d) { d.relaxation = 1; }},
        {"friction 0", [](tc_cloth_desc& d) { d.friction = 0; }},
        {"friction 1", [](tc_cloth_desc& d) { d.friction = 1; }},
        {"cut_snap 0", [](tc_cloth_desc& d) { d.cut_snap = 0; }},
        {"cut_snap 0.45", [](tc_cloth_desc& d) { d.cut_snap = 0.45f; }},
        {"tear_strain 1.01", [](tc_cloth_desc& d) { d.tear_strain = 1.01f; }},
        {"tear_per_step 64", [](tc_cloth_desc& d) { d.tear_per_step = 64; }},
        {"cut_face_margin 0", [](tc_cloth_desc& d) { d.cut_face_margin = 0; }},
        {"cut_face_margin 0.3", [](tc_cloth_desc& d) { d.cut_face_margin = 0.3f; }},
        {"ground on", [](tc_cloth_desc& d) { d.ground_enabled = 1, d.ground_height = -10; }},
        {"substeps 1", [](tc_cloth_desc& d) { d.substeps = 1; }},
        {"substeps 64", [](tc_cloth_desc& d) { d.substeps = 64; }},
    };
    const tc_grid_desc g = grid_desc(2, 2);
    for (const auto& e : ok) {
        INFO(e.first);
        tc_cloth_desc d = cloth_desc();
        e.second(d);
        TC_CHECK_OK(tc_cloth_set_desc(c, &d));
        TC_CHECK_OK(tc_cloth_step(c, 1.0f / 60.0f));
        tc_cloth* made = nullptr;
        TC_CHECK_OK(tc_cloth_create_grid(ctx, &d, &g, &made));
        tc_cloth_destroy(made);
    }
}

TEST_CASE("tc_cloth_set_desc applies a valid desc and keeps the state", "[desc]") {
    Context ctx;
    const tc_cloth_desc still = no_gravity_desc();
    tc_cloth* c = make_grid(ctx, 4, 4, &still);
    const std::vector<float> x0 = positions(c);
    step(c, 3);
    CHECK(max_abs_diff(positions(c), x0) < 1e-6);  // no gravity: nothing moves

    const float target[3] = {0.0f, 1.0f, 0.0f};  // vertex 20 rests here
    TC_REQUIRE_OK(tc_cloth_pin(c, 20, target));
    const Snapshot before = snapshot(c);
    tc_cloth_desc falling = cloth_desc();
    TC_REQUIRE_OK(tc_cloth_set_desc(c, &falling));
    check_same(before, snapshot(c));  // set_desc itself moves nothing
    step(c, 10);
    const std::vector<float> x1 = positions(c);
    CHECK(mean(x1).y < mean(x0).y - 0.01);  // the new gravity applies
    CHECK(at(x1, 20).x == target[0]);        // the pin was kept
    CHECK(at(x1, 20).y == target[1]);
    CHECK(at(x1, 20).z == target[2]);

    SECTION("gravity along +x moves the cloth along +x") {
        tc_cloth_desc sideways = no_gravity_desc();
        sideways.gravity[0] = 5.0f;
        TC_REQUIRE_OK(tc_cloth_unpin(c, 20));
        TC_REQUIRE_OK(tc_cloth_set_desc(c, &sideways));
        // (still swinging from the pin: compare velocities, not positions)
        const V3 v0 = mean(velocities(c));
        step(c, 10);
        const V3 v1 = mean(velocities(c));
        // 10 steps of 5 m/s^2 add about 0.83 m/s along +x, nothing along y
        CHECK(v1.x - v0.x > 0.5);
        CHECK(v1.x - v0.x < 1.2);
    }
    SECTION("a newer host's bigger desc is read") {
        alignas(8) unsigned char buf[sizeof(tc_cloth_desc) + 16] = {};
        tc_cloth_desc up = no_gravity_desc();
        up.gravity[1] = 9.81f;  // upwards
        up.struct_size = uint32_t(sizeof buf);
        std::memcpy(buf, &up, sizeof up);
        TC_REQUIRE_OK(tc_cloth_unpin(c, 20));
        TC_REQUIRE_OK(tc_cloth_set_desc(c, reinterpret_cast<const tc_cloth_desc*>(buf)));
        // velocities point down after the fall; give it time to turn around
        step(c, 30);
        const std::vector<float> v = velocities(c);
        CHECK(mean(v).y > 0.0);
    }
}

TEST_CASE("a cloth desc of a newer host is accepted at creation", "[desc][struct_size]") {
    Context ctx;
    alignas(8) unsigned char buf[sizeof(tc_cloth_desc) + 16] = {};
    tc_cloth_desc d = no_gravity_desc();
    d.gravity[0] = 5.0f;
    d.struct_size = uint32_t(sizeof buf);
    std::memcpy(buf, &d, sizeof d);
    const tc_grid_desc g = grid_desc(4, 4);
    tc_cloth* c = nullptr;
    TC_REQUIRE_OK(tc_cloth_create_grid(ctx, reinterpret_cast<const tc_cloth_desc*>(buf), &g, &c));
    const V3 m0 = mean(positions(c));
    step(c, 5);
    const V3 m1 = mean(positions(c));
    CHECK(m1.x > m0.x + 0.001);  // the host's gravity was read
    CHECK(std::fabs(m1.y - m0.y) < 1e-5);
}

TEST_CASE("a NULL cloth desc at creation means the defaults", "[desc]") {
    Context ctx;
    const tc_cloth_desc d = cloth_desc();
    tc_cloth* a = make_grid(ctx, 4, 4, nullptr);
    tc_cloth* b = make_grid(ctx, 4, 4, &d);
    step(a, 5);
    step(b, 5);
    CHECK(bit_equal(positions(a), positions(b)));
    CHECK(bit_equal(velocities(a), velocities(b)));
}
