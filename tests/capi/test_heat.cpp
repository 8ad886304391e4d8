// test_heat.cpp - tc_cloth_set_heat_sources, tc_cloth_set_temperatures,
// tc_cloth_read_temperatures, and a 1.0 host's desc getting the heat defaults.
#include <cstring>

#include "capi_test_util.h"

using namespace tct;

namespace {

std::vector<float> temperatures(const tc_cloth* c) {
    std::vector<float> t(vertex_count(c));
    TC_REQUIRE_OK(tc_cloth_read_temperatures(c, t.data(), uint32_t(t.size())));
    return t;
}

}  // namespace

TEST_CASE("heat sources and temperatures reject bad input and change nothing", "[heat]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 4, 4);
    const uint32_t n = vertex_count(c);
    std::vector<float> many(5 * 65, 0.5f);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_heat_sources(c, many.data(), 65), TC_ERROR_INVALID_ARGUMENT);
    TC_CHECK_OK(tc_cloth_set_heat_sources(c, many.data(), 64));
    for (float r : {0.0f, -1.0f}) {
        const float s[5] = {0, 0, 0, r, 100};
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_heat_sources(c, s, 1), TC_ERROR_INVALID_ARGUMENT);
    }
    for (int k = 0; k < 5; ++k)
        for (float bad : {kNaN, kInf}) {
            float s[5] = {0, 0, 0, 0.5f, 100};
            s[k] = bad;
            INFO("component " << k);
            TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_heat_sources(c, s, 1), TC_ERROR_NON_FINITE);
        }
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_heat_sources(c, nullptr, 1), TC_ERROR_NULL_POINTER);
    TC_CHECK_OK(tc_cloth_set_heat_sources(c, nullptr, 0));

    std::vector<float> t(n, 50.0f);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_temperatures(c, t.data(), n - 1), TC_ERROR_INVALID_ARGUMENT);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_temperatures(c, nullptr, n), TC_ERROR_NULL_POINTER);
    t[3] = kNaN;
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_set_temperatures(c, t.data(), n), TC_ERROR_NON_FINITE);
    CHECK(temperatures(c) == std::vector<float>(n, 20.0f));  // still the ambient default

    std::vector<float> out(n);
    TC_CHECK_FAILS(tc_cloth_read_temperatures(c, out.data(), n - 1), TC_ERROR_CAPACITY_TOO_SMALL);
    TC_CHECK_FAILS(tc_cloth_read_temperatures(c, nullptr, n), TC_ERROR_NULL_POINTER);
    TC_CHECK_FAILS(tc_cloth_read_temperatures(nullptr, out.data(), n), TC_ERROR_NULL_POINTER);
}

TEST_CASE("a heat source warms the cloth near it and melts a hole", "[heat]") {
    Context ctx;
    tc_cloth_desc d = no_gravity_desc();
    tc_cloth* c = make_grid(ctx, horizontal_grid(0.0f, 1.0f, 24), &d);
    const uint32_t v0 = vertex_count(c), i0 = index_count(c);
    const float src[5] = {0, 0, 0, 0.2f, 3000.0f};  // at the centre of the cloth
    TC_REQUIRE_OK(tc_cloth_set_heat_sources(c, src, 1));
    step(c, 5);
    std::vector<float> t = temperatures(c), x = positions(c);
    double near_t = 0, far_t = 1e30;
    for (uint32_t k = 0; k < vertex_count(c); ++k) {
        const double r = length(at(x, k));
        if (r < 0.05) near_t = std::max(near_t, double(t[k]));
        if (r > 0.45) far_t = std::min(far_t, double(t[k]));
    }
    CHECK(near_t > 60.0);
    CHECK(far_t < 21.0);
    step(c, 60);
    // a melted hole: less rest area, and no vertex left near the source's centre
    const std::vector<float> rest = rest_positions(c);
    const std::vector<uint32_t> f = indices(c);
    double area = 0;
    for (size_t k = 0; k + 2 < f.size(); k += 3)
        area += 0.5 * length(cross(at(rest, f[k + 1]) - at(rest, f[k]), at(rest, f[k + 2]) - at(rest, f[k])));
    CHECK(area < 1.0 - 3.14159 * 0.1 * 0.1);
    x = positions(c);
    REQUIRE(all_finite(x));
    double nearest = 1e30;
    for (uint32_t k = 0; k < vertex_count(c); ++k) nearest = std::min(nearest, length(at(x, k)));
    CHECK(nearest > 0.1);
    // remeshing the rim as it moves refines it, within bounds
    CHECK(vertex_count(c) < 2 * v0);
    (void)i0;
    CHECK(piece_count(c) == 1);
}

TEST_CASE("a version 1.0 cloth desc gets the heat defaults", "[heat][struct_size]") {
    Context ctx;
    tc_cloth_desc full;
    tc_cloth_desc_init(&full, sizeof full);
    CHECK(full.struct_size == sizeof(tc_cloth_desc));
    CHECK(TC_CLOTH_DESC_SIZE_1_0 < sizeof(tc_cloth_desc));
    // a 1.0 host knows nothing past tear_per_step; what lies beyond is garbage
    alignas(8) unsigned char buf[sizeof(tc_cloth_desc)];
    std::memset(buf, 0xff, sizeof buf);
    tc_cloth_desc old = no_gravity_desc();
    old.struct_size = TC_CLOTH_DESC_SIZE_1_0;
    std::memcpy(buf, &old, TC_CLOTH_DESC_SIZE_1_0);
    const tc_grid_desc g = grid_desc(4, 4);
    tc_cloth* c = nullptr;
    TC_REQUIRE_OK(tc_cloth_create_grid(ctx, reinterpret_cast<const tc_cloth_desc*>(buf), &g, &c));
    CHECK(temperatures(c) == std::vector<float>(vertex_count(c), full.ambient_temperature));
    step(c, 3);
    CHECK(all_finite(positions(c)));
}

TEST_CASE("the 1.0 defaults function writes no byte past the 1.0 struct", "[desc][struct_size]") {
    // a host built with the 1.0 header calls the exported tc_cloth_desc_default
    // on its smaller struct: nothing past it may change
    alignas(8) unsigned char buf[sizeof(tc_cloth_desc) + 8];
    std::memset(buf, 0xab, sizeof buf);
    tc_cloth_desc_default(reinterpret_cast<tc_cloth_desc*>(buf));
    for (size_t i = TC_CLOTH_DESC_SIZE_1_0; i < sizeof buf; ++i) REQUIRE(buf[i] == 0xab);
    tc_cloth_desc d;
    std::memcpy(&d, buf, TC_CLOTH_DESC_SIZE_1_0);
    CHECK(d.struct_size == TC_CLOTH_DESC_SIZE_1_0);
    CHECK(d.density == 0.2f);
    // tc_cloth_desc_init fills the whole struct when asked, and no more than asked
    std::memset(buf, 0xab, sizeof buf);
    tc_cloth_desc_init(reinterpret_cast<tc_cloth_desc*>(buf), sizeof(tc_cloth_desc));
    for (size_t i = sizeof(tc_cloth_desc); i < sizeof buf; ++i) REQUIRE(buf[i] == 0xab);
    std::memcpy(&d, buf, sizeof d);
    CHECK(d.struct_size == sizeof(tc_cloth_desc));
    CHECK(d.tether_scale == 1.1f);
    std::memset(buf, 0xab, sizeof buf);
    tc_cloth_desc_init(reinterpret_cast<tc_cloth_desc*>(buf), 12);
    for (size_t i = 12; i < sizeof buf; ++i) REQUIRE(buf[i] == 0xab);
}
