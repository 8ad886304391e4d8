// test_library.cpp - tc_version, tc_status_string, tc_last_error and the
// *_default functions.
#include <set>
#include <thread>

#include "capi_test_util.h"

using namespace tct;

TEST_CASE("tc_version encodes the header's version macros", "[library]") {
    const uint32_t expected = (uint32_t(TC_VERSION_MAJOR) << 16) | (uint32_t(TC_VERSION_MINOR) << 8) |
                              uint32_t(TC_VERSION_PATCH);
    CHECK(tc_version() == expected);
    CHECK((tc_version() >> 16) == uint32_t(TC_VERSION_MAJOR));
    CHECK(((tc_version() >> 8) & 0xffu) == uint32_t(TC_VERSION_MINOR));
    CHECK((tc_version() & 0xffu) == uint32_t(TC_VERSION_PATCH));
}

TEST_CASE("tc_status_string names every status distinctly", "[library]") {
    const tc_status all[] = {TC_OK,
                             TC_ERROR_NULL_POINTER,
                             TC_ERROR_INVALID_HANDLE,
                             TC_ERROR_INVALID_ARGUMENT,
                             TC_ERROR_NON_FINITE,
                             TC_ERROR_OUT_OF_RANGE,
                             TC_ERROR_CAPACITY_TOO_SMALL,
                             TC_ERROR_STRUCT_SIZE,
                             TC_ERROR_INVALID_MESH,
                             TC_ERROR_DEGENERATE_TRIANGLE,
                             TC_ERROR_NON_MANIFOLD,
                             TC_ERROR_BACKEND_UNAVAILABLE,
                             TC_ERROR_OUT_OF_MEMORY,
                             TC_ERROR_DIVERGED,
                             TC_ERROR_DEVICE,
                             TC_ERROR_INTERNAL,
                             TC_ERROR_BUDGET};
    STATIC_REQUIRE(sizeof(all) / sizeof(all[0]) == 17);
    std::set<std::string> seen;
    for (tc_status s : all) {
        const char* n = tc_status_string(s);
        INFO("status " << s);
        REQUIRE(n != nullptr);
        CHECK(std::string(n) != "");
        CHECK(seen.insert(n).second);  // distinct
        CHECK(std::string(tc_status_string(s)) == n);  // stable
    }
    CHECK(seen.size() == 17);

    SECTION("an unknown value gets a non-empty string that names no known status") {
        for (tc_status s : {tc_status(-1), tc_status(17), tc_status(99), std::numeric_limits<tc_status>::min(),
                            std::numeric_limits<tc_status>::max()}) {
            INFO("status " << s);
            const char* n = tc_status_string(s);
            REQUIRE(n != nullptr);
            CHECK(std::string(n) != "");
            CHECK(seen.count(n) == 0);
        }
    }
}

TEST_CASE("tc_last_error is per thread and empty before any failure", "[library][threads]") {
    std::string fresh = "<not run>", after = "<not run>";
    tc_status st = TC_OK;
    std::thread t([&] {
        const char* e = tc_last_error();
        fresh = e ? e : "<NULL>";
        st = tc_cloth_step(nullptr, 0.1f);
        e = tc_last_error();
        after = e ? e : "<NULL>";
    });
    t.join();
    CHECK(fresh == "");
    CHECK(St{st} == St{TC_ERROR_NULL_POINTER});
    CHECK(after != "");

    // A failure on another thread leaves this thread's message alone.
    tc_context_desc d;
    tc_context_desc_default(&d);
    d.backend = 77;
    tc_context* ctx = nullptr;
    TC_CHECK_FAILS(tc_context_create(&d, &ctx), TC_ERROR_INVALID_ARGUMENT);
    const std::string mine = last_error();
    REQUIRE(mine != "");
    std::string other;
    std::thread t2([&] {
        tc_grid_desc g;
        tc_grid_desc_default(&g);
        tc_cloth* c = nullptr;
        tc_cloth_create_grid(nullptr, nullptr, &g, &c);
        other = tc_last_error();
    });
    t2.join();
    CHECK(other != "");
    CHECK(other != mine);
    CHECK(last_error() == mine);
}

TEST_CASE("tc_last_error says what was wrong", "[library]") {
    tc_context_desc d;
    tc_context_desc_default(&d);
    d.backend = 1234;
    tc_context* ctx = nullptr;
    TC_CHECK_FAILS(tc_context_create(&d, &ctx), TC_ERROR_INVALID_ARGUMENT);
    CHECK(mentions(last_error(), "backend"));

    TC_CHECK_FAILS(tc_cloth_step(nullptr, 0.1f), TC_ERROR_NULL_POINTER);
    CHECK(mentions(last_error(), "cloth"));
}

namespace {
template <class T>
void fill_garbage(T& t) {
    std::memset(&t, 0xCD, sizeof t);
}
}  // namespace

TEST_CASE("tc_context_desc_default", "[defaults]") {
    tc_context_desc d;
    fill_garbage(d);
    tc_context_desc_default(&d);
    CHECK(d.struct_size == sizeof(tc_context_desc));
    CHECK(d.backend == TC_BACKEND_AUTO);
    CHECK(d.cpu_thread_count == 0u);
    CHECK(d.cuda_device == 0);
    tc_context_desc_default(nullptr);  // must not crash
}

TEST_CASE("tc_cloth_desc_init", "[defaults]") {
    tc_cloth_desc d;
    fill_garbage(d);
    tc_cloth_desc_init(&d, sizeof d);
    CHECK(d.struct_size == sizeof(tc_cloth_desc));
    // sane
    CHECK(d.density > 0.0f);
    CHECK(d.stretch_stiffness >= 0.0f);
    CHECK(d.bend_stiffness >= 0.0f);
    CHECK(d.strain_min <= 1.0f);
    CHECK(d.strain_max >= 1.0f);
    CHECK(d.damping >= 0.0f);
    CHECK(d.damping < 1.0f);
    CHECK(d.gravity[1] < 0.0f);
    CHECK(d.substeps >= 1u);
    CHECK(d.substeps <= 64u);
    CHECK(d.iterations >= 1u);
    CHECK(d.chebyshev_rho >= 0.0f);
    CHECK(d.chebyshev_rho < 1.0f);
    CHECK(d.relaxation > 0.0f);
    CHECK(d.relaxation <= 1.0f);
    CHECK(d.friction >= 0.0f);
    CHECK(d.friction <= 1.0f);
    CHECK(d.cut_snap >= 0.0f);
    CHECK(d.cut_snap <= 0.45f);
    CHECK(d.cut_face_margin >= 0.0f);
    CHECK(d.cut_face_margin <= 0.3f);
    // the documented values
    CHECK(d.density == Approx(0.2f));
    CHECK(d.stretch_stiffness == Approx(2000.0f));
    CHECK(d.bend_stiffness == Approx(0.002f));
    CHECK(d.strain_min == Approx(1.0f));
    CHECK(d.strain_max == Approx(1.0f));
    CHECK(d.damping == Approx(0.1f));
    CHECK(d.gravity[0] == 0.0f);
    CHECK(d.gravity[1] == Approx(-9.81f));
    CHECK(d.gravity[2] == 0.0f);
    CHECK(d.substeps == 10u);
    CHECK(d.iterations == 8u);
    CHECK(d.chebyshev_rho == Approx(0.8f));
    CHECK(d.chebyshev_delay == 5u);
    CHECK(d.relaxation == Approx(1.0f));
    CHECK(d.ground_enabled == 0u);
    CHECK(d.ground_height == 0.0f);
    CHECK(d.friction == Approx(0.3f));
    CHECK(d.collision_margin == Approx(0.005f));
    CHECK(d.max_speed == Approx(1000.0f));
    CHECK(d.cut_snap == Approx(0.1f));
    CHECK(d.cut_face_margin == Approx(0.1f));
    CHECK(d.tear_speed == Approx(3.0f));
    CHECK(d.max_faces == 0u);
    CHECK(d.max_vertices == 0u);
    tc_cloth_desc_default(nullptr);  // must not crash
    tc_cloth_desc_init(nullptr, sizeof(tc_cloth_desc));

    SECTION("the 1.0 entry point fills the 1.0 fields and says so") {
        tc_cloth_desc old;
        fill_garbage(old);
        tc_cloth_desc_default(&old);
        CHECK(old.struct_size == TC_CLOTH_DESC_SIZE_1_0);
        CHECK(std::memcmp(reinterpret_cast<const char*>(&old) + 4, reinterpret_cast<const char*>(&d) + 4,
                          TC_CLOTH_DESC_SIZE_1_0 - 4) == 0);
    }
}

TEST_CASE("tc_context_desc_init and tc_grid_desc_init equal the defaults and never write past struct_size",
          "[defaults]") {
    tc_context_desc c, c0;
    tc_context_desc_default(&c0);
    fill_garbage(c);
    tc_context_desc_init(&c, sizeof c);
    CHECK(std::memcmp(&c, &c0, sizeof c) == 0);
    tc_grid_desc g, g0;
    tc_grid_desc_default(&g0);
    fill_garbage(g);
    tc_grid_desc_init(&g, sizeof g);
    CHECK(std::memcmp(&g, &g0, sizeof g) == 0);
    // an older, smaller struct: the bytes past it stay untouched
    unsigned char buf[sizeof(tc_grid_desc) + 8];
    std::memset(buf, 0xab, sizeof buf);
    tc_grid_desc_init(reinterpret_cast<tc_grid_desc*>(buf), 12);
    uint32_t size = 0;
    std::memcpy(&size, buf, 4);
    CHECK(size == 12u);
    for (size_t i = 12; i < sizeof buf; ++i) CHECK(buf[i] == 0xab);
    tc_context_desc_init(nullptr, sizeof c);  // must not crash
    tc_grid_desc_init(nullptr, sizeof g);
}

TEST_CASE("tc_grid_desc_default", "[defaults]") {
    tc_grid_desc g;
    fill_garbage(g);
    tc_grid_desc_default(&g);
    CHECK(g.struct_size == sizeof(tc_grid_desc));
    CHECK(g.width == 1.0f);
    CHECK(g.height == 1.0f);
    CHECK(g.res_u == 32u);
    CHECK(g.res_v == 32u);
    for (int k = 0; k < 3; ++k) CHECK(g.origin[k] == 0.0f);
    CHECK(g.axis_u[0] == 1.0f);
    CHECK(g.axis_u[1] == 0.0f);
    CHECK(g.axis_u[2] == 0.0f);
    CHECK(g.axis_v[0] == 0.0f);
    CHECK(g.axis_v[1] == 1.0f);
    CHECK(g.axis_v[2] == 0.0f);
    tc_grid_desc_default(nullptr);  // must not crash
}

TEST_CASE("the defaults are accepted as they are", "[defaults]") {
    Context ctx;
    const tc_cloth_desc d = cloth_desc();
    tc_grid_desc g;
    tc_grid_desc_default(&g);  // 32 x 32
    tc_cloth* c = nullptr;
    TC_REQUIRE_OK(tc_cloth_create_grid(ctx, &d, &g, &c));
    CHECK(vertex_count(c) == 33u * 33u);
    TC_CHECK_OK(tc_cloth_step(c, 1.0f / 60.0f));
    tc_context* ctx2 = nullptr;
    tc_context_desc cd;
    tc_context_desc_default(&cd);
    cd.backend = test_backend();  // the default AUTO is tested in test_context.cpp
    TC_REQUIRE_OK(tc_context_create(&cd, &ctx2));
    tc_context_destroy(ctx2);
}
