// test_grid.cpp - tc_cloth_create_grid: the documented layout (counts,
// positions, uvs, winding, area) and its argument checks.
#include <functional>
#include <map>

#include "capi_test_util.h"

using namespace tct;

namespace {

tc_cloth* const kSentinel = reinterpret_cast<tc_cloth*>(uintptr_t(0x5e18));

void check_grid_layout(tc_context* ctx, const tc_grid_desc& g) {
    INFO("grid " << g.res_u << "x" << g.res_v << ", " << g.width << " x " << g.height << " m, origin (" << g.origin[0]
                 << ", " << g.origin[1] << ", " << g.origin[2] << "), u (" << g.axis_u[0] << ", " << g.axis_u[1]
                 << ", " << g.axis_u[2] << "), v (" << g.axis_v[0] << ", " << g.axis_v[1] << ", " << g.axis_v[2]
                 << ")");
    tc_cloth* c = make_grid(ctx, g);
    const uint32_t nu = g.res_u + 1, nv = g.res_v + 1;
    uint32_t V = 0, I = 0;
    TC_REQUIRE_OK(tc_cloth_counts(c, &V, &I));
    REQUIRE(V == nu * nv);
    REQUIRE(I == g.res_u * g.res_v * 6);

    const V3 o = v3(g.origin), u = v3(g.axis_u), v = v3(g.axis_v);
    const V3 n = cross(u, v);
    const std::vector<float> x = positions(c), X = rest_positions(c), uv = uvs(c), vel = velocities(c),
                             nrm = normals(c);
    const std::vector<uint32_t> idx = indices(c);

    // positions and uvs of vertex j * (res_u + 1) + i
    const double scale = 1.0 + length(o) + g.width + g.height;
    for (uint32_t j = 0; j < nv; ++j)
        for (uint32_t i = 0; i < nu; ++i) {
            const uint32_t k = j * nu + i;
            const double s = double(i) / g.res_u, t = double(j) / g.res_v;
            const V3 e = o + u * (s * g.width) + v * (t * g.height);
            const V3 p = at(x, k);
            INFO("vertex " << k << " (i " << i << ", j " << j << ") at (" << p.x << ", " << p.y << ", " << p.z
                           << "), expected (" << e.x << ", " << e.y << ", " << e.z << ")");
            CHECK(length(p - e) <= 1e-5 * scale);
            CHECK(uv[2 * k] == Approx(s).margin(1e-6));
            CHECK(uv[2 * k + 1] == Approx(t).margin(1e-6));
        }
    CHECK(bit_equal(x, X));  // the rest shape is the initial shape
    for (float f : vel) CHECK(f == 0.0f);

    // indices in range, every vertex used, triangles counter-clockwise seen
    // from axis_u x axis_v, each half a quad, total area width * height
    std::vector<int> used(V, 0);
    const double quad = double(g.width) / g.res_u * double(g.height) / g.res_v;
    double area = 0;
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (uint32_t f = 0; f < I / 3; ++f) {
        const uint32_t a = idx[3 * f], b = idx[3 * f + 1], cc = idx[3 * f + 2];
        INFO("triangle " << f << " (" << a << ", " << b << ", " << cc << ")");
        REQUIRE(a < V);
        REQUIRE(b < V);
        REQUIRE(cc < V);
        CHECK(a != b);
        CHECK(b != cc);
        CHECK(a != cc);
        used[a] = used[b] = used[cc] = 1;
        const V3 cr = cross(at(x, b) - at(x, a), at(x, cc) - at(x, a));
        CHECK(dot(cr, n) > 0.0);  // counter-clockwise front
        CHECK(0.5 * length(cr) == Approx(0.5 * quad).epsilon(1e-3));
        area += 0.5 * length(cr);
        directed[{a, b}]++;
        directed[{b, cc}]++;
        directed[{cc, a}]++;
    }
    CHECK(area == Approx(double(g.width) * g.height).epsilon(1e-4));
    for (uint32_t k = 0; k < V; ++k) CHECK(used[k] == 1);
    // manifold and consistently wound: no directed edge twice
    for (const auto& e : directed) CHECK(e.second == 1);
    // flat: every normal is axis_u x axis_v
    for (uint32_t k = 0; k < V; ++k) CHECK(length(at(nrm, k) - n) < 1e-5);
    CHECK(piece_count(c) == 1u);
    tc_cloth_destroy(c);
}

}  // namespace

TEST_CASE("tc_cloth_create_grid makes the documented grid", "[grid]") {
    Context ctx;
    SECTION("8 x 8 in the XY plane") { check_grid_layout(ctx, grid_desc(8, 8)); }
    SECTION("1 x 1") { check_grid_layout(ctx, grid_desc(1, 1)); }
    SECTION("3 x 5, offset, scaled, axes along z and x") {
        tc_grid_desc g = grid_desc(3, 5);
        g.width = 2.0f;
        g.height = 0.5f;
        g.origin[0] = 1.0f, g.origin[1] = -2.0f, g.origin[2] = 3.0f;
        g.axis_u[0] = 0, g.axis_u[1] = 0, g.axis_u[2] = 1;
        g.axis_v[0] = 1, g.axis_v[1] = 0, g.axis_v[2] = 0;
        check_grid_layout(ctx, g);
    }
    SECTION("left-handed axes: the front faces -z") {
        tc_grid_desc g = grid_desc(4, 3);
        g.axis_u[0] = 0, g.axis_u[1] = 1, g.axis_u[2] = 0;
        g.axis_v[0] = 1, g.axis_v[1] = 0, g.axis_v[2] = 0;
        check_grid_layout(ctx, g);
    }
    SECTION("rotated axes") {
        tc_grid_desc g = grid_desc(6, 4);
        const float c30 = std::cos(0.5235988f), s30 = std::sin(0.5235988f);
        g.axis_u[0] = c30, g.axis_u[1] = s30, g.axis_u[2] = 0;
        g.axis_v[0] = 0, g.axis_v[1] = 0, g.axis_v[2] = 1;
        g.width = 0.75f;
        g.height = 1.25f;
        g.origin[1] = 0.5f;
        check_grid_layout(ctx, g);
    }
    SECTION("a NULL cloth desc means the defaults") {
        const tc_grid_desc g = grid_desc(4, 4);
        tc_cloth* c = kSentinel;
        TC_REQUIRE_OK(tc_cloth_create_grid(ctx, nullptr, &g, &c));
        REQUIRE(c != kSentinel);
        REQUIRE(c != nullptr);
        CHECK(vertex_count(c) == 25u);
    }
}

TEST_CASE("tc_cloth_create_grid accepts a newer host's bigger grid desc", "[grid][struct_size]") {
    Context ctx;
    alignas(8) unsigned char buf[sizeof(tc_grid_desc) + 16] = {};
    tc_grid_desc g = grid_desc(3, 2);
    g.struct_size = uint32_t(sizeof buf);
    std::memcpy(buf, &g, sizeof g);
    tc_cloth* c = nullptr;
    TC_REQUIRE_OK(tc_cloth_create_grid(ctx, nullptr, reinterpret_cast<const tc_grid_desc*>(buf), &c));
    uint32_t V = 0, I = 0;
    TC_REQUIRE_OK(tc_cloth_counts(c, &V, &I));
    CHECK(V == 12u);
    CHECK(I == 36u);
}

TEST_CASE("tc_cloth_create_grid rejects bad grids", "[grid]") {
    Context ctx;
    struct Bad {
        const char* what;
        std::function<void(tc_grid_desc&)> edit;
        tc_status expected;
    };
    const std::vector<Bad> bad = {
        {"width 0", [](tc_grid_desc& g) { g.width = 0; }, TC_ERROR_INVALID_ARGUMENT},
        {"width < 0", [](tc_grid_desc& g) { g.width = -1; }, TC_ERROR_INVALID_ARGUMENT},
        {"height 0", [](tc_grid_desc& g) { g.height = 0; }, TC_ERROR_INVALID_ARGUMENT},
        {"height < 0", [](tc_grid_desc& g) { g.height = -0.5f; }, TC_ERROR_INVALID_ARGUMENT},
        {"res_u 0", [](tc_grid_desc& g) { g.res_u = 0; }, TC_ERROR_INVALID_ARGUMENT},
        {"res_v 0", [](tc_grid_desc& g) { g.res_v = 0; }, TC_ERROR_INVALID_ARGUMENT},
        {"NaN origin", [](tc_grid_desc& g) { g.origin[0] = kNaN; }, TC_ERROR_NON_FINITE},
        {"infinite origin", [](tc_grid_desc& g) { g.origin[2] = -kInf; }, TC_ERROR_NON_FINITE},
        {"NaN width", [](tc_grid_desc& g) { g.width = kNaN; }, TC_ERROR_NON_FINITE},
        {"infinite height", [](tc_grid_desc& g) { g.height = kInf; }, TC_ERROR_NON_FINITE},
        {"NaN axis_u", [](tc_grid_desc& g) { g.axis_u[1] = kNaN; }, TC_ERROR_NON_FINITE},
        {"NaN axis_v", [](tc_grid_desc& g) { g.axis_v[2] = kNaN; }, TC_ERROR_NON_FINITE},
        {"non-orthogonal unit axes",
         [](tc_grid_desc& g) {
             g.axis_v[0] = 0.6f, g.axis_v[1] = 0.8f, g.axis_v[2] = 0;
         },
         TC_ERROR_INVALID_ARGUMENT},
        {"parallel axes",
         [](tc_grid_desc& g) {
             g.axis_v[0] = 1, g.axis_v[1] = 0, g.axis_v[2] = 0;
         },
         TC_ERROR_INVALID_ARGUMENT},
        {"axis_u of length 2", [](tc_grid_desc& g) { g.axis_u[0] = 2; }, TC_ERROR_INVALID_ARGUMENT},
        {"axis_v of length 0.5", [](tc_grid_desc& g) { g.axis_v[1] = 0.5f; }, TC_ERROR_INVALID_ARGUMENT},
        {"zero axis_u", [](tc_grid_desc& g) { g.axis_u[0] = 0; }, TC_ERROR_INVALID_ARGUMENT},
        {"struct_size 0", [](tc_grid_desc& g) { g.struct_size = 0; }, TC_ERROR_STRUCT_SIZE},
        {"struct_size too small",
         [](tc_grid_desc& g) { g.struct_size = uint32_t(sizeof(tc_grid_desc) - 4); },
         TC_ERROR_STRUCT_SIZE},
    };
    for (const Bad& b : bad) {
        INFO(b.what);
        tc_grid_desc g = grid_desc(4, 4);
        b.edit(g);
        tc_cloth* c = kSentinel;
        TC_CHECK_FAILS(tc_cloth_create_grid(ctx, nullptr, &g, &c), b.expected);
        CHECK(c == kSentinel);
    }

    SECTION("a grid too large for 32-bit indices fails cleanly") {
        tc_grid_desc g = grid_desc(0xffffffffu, 0xffffffffu);
        tc_cloth* c = kSentinel;
        const tc_status s = tc_cloth_create_grid(ctx, nullptr, &g, &c);
        INFO(St{s} << ": " << last_error());
        CHECK((s == TC_ERROR_INVALID_ARGUMENT || s == TC_ERROR_OUT_OF_MEMORY));
        CHECK(c == kSentinel);
        g = grid_desc(1u << 16, 1u << 16);
        const tc_status s2 = tc_cloth_create_grid(ctx, nullptr, &g, &c);
        INFO(St{s2} << ": " << last_error());
        CHECK((s2 == TC_ERROR_INVALID_ARGUMENT || s2 == TC_ERROR_OUT_OF_MEMORY));
        CHECK(c == kSentinel);
    }
    SECTION("NULL pointers") {
        const tc_grid_desc g = grid_desc(2, 2);
        tc_cloth* c = kSentinel;
        TC_CHECK_FAILS(tc_cloth_create_grid(ctx, nullptr, nullptr, &c), TC_ERROR_NULL_POINTER);
        CHECK(c == kSentinel);
        TC_CHECK_FAILS(tc_cloth_create_grid(ctx, nullptr, &g, nullptr), TC_ERROR_NULL_POINTER);
        TC_CHECK_FAILS(tc_cloth_create_grid(nullptr, nullptr, &g, &c), TC_ERROR_NULL_POINTER);
        CHECK(c == kSentinel);
    }
    SECTION("a bad cloth desc") {
        const tc_grid_desc g = grid_desc(2, 2);
        tc_cloth_desc d = cloth_desc();
        d.density = -1;
        tc_cloth* c = kSentinel;
        TC_CHECK_FAILS(tc_cloth_create_grid(ctx, &d, &g, &c), TC_ERROR_INVALID_ARGUMENT);
        CHECK(c == kSentinel);
    }
}
