// test_cut.cpp - the cutting API's argument checks, knives that miss, the
// piece queries of an uncut cloth, and (once cutting lands) the result of a
// cut straight across, screen cuts under every kind of perspective, the face
// budget.
#include <algorithm>
#include <array>
#include <cmath>

#include "capi_test_util.h"

using namespace tct;

namespace {

// The 8x8 test cloth of this file: 1 m square in the XY plane centred on the
// origin, so that its NDC image under the identity matrix is inside [-1, 1].
tc_grid_desc centred_grid(uint32_t res = 8) {
    tc_grid_desc g = grid_desc(res, res);
    g.origin[0] = -0.5f;
    g.origin[1] = -0.5f;
    return g;
}

const float kIdentity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
const float kBlade[3] = {0.0f, 0.0f, 0.1f};
constexpr uint32_t kUntouched = 0xabcdef01u;

using BladeCut = tc_status (*)(tc_cloth*, const float*, uint32_t, const float*, uint32_t*);

}  // namespace

TEST_CASE("tc_cloth_cut and tc_cloth_cut_rest check their arguments", "[cut]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, centred_grid());
    step(c, 2);
    const float pts[9] = {-0.7f, 0.03f, 0.0f, 0.0f, 0.03f, 0.0f, 0.7f, 0.03f, 0.0f};
    for (BladeCut fn : {BladeCut(tc_cloth_cut), BladeCut(tc_cloth_cut_rest)}) {
        INFO((fn == BladeCut(tc_cloth_cut) ? "tc_cloth_cut" : "tc_cloth_cut_rest"));
        uint32_t faces = kUntouched;
        TC_CHECK_FAILS_UNCHANGED(c, fn(c, pts, 0, kBlade, &faces), TC_ERROR_INVALID_ARGUMENT);
        TC_CHECK_FAILS_UNCHANGED(c, fn(c, pts, 1, kBlade, &faces), TC_ERROR_INVALID_ARGUMENT);
        TC_CHECK_FAILS_UNCHANGED(c, fn(c, nullptr, 3, kBlade, &faces), TC_ERROR_NULL_POINTER);
        TC_CHECK_FAILS_UNCHANGED(c, fn(c, pts, 3, nullptr, &faces), TC_ERROR_NULL_POINTER);
        for (int k = 0; k < 9; ++k) {
            float bad[9];
            std::memcpy(bad, pts, sizeof bad);
            bad[k] = k % 2 ? kNaN : kInf;
            INFO("point component " << k << " = " << bad[k]);
            TC_CHECK_FAILS_UNCHANGED(c, fn(c, bad, 3, kBlade, &faces), TC_ERROR_NON_FINITE);
        }
        for (int k = 0; k < 3; ++k) {
            float b[3] = {0.0f, 0.0f, 0.1f};
            b[k] = kNaN;
            INFO("blade component " << k << " = NaN");
            TC_CHECK_FAILS_UNCHANGED(c, fn(c, pts, 3, b, &faces), TC_ERROR_NON_FINITE);
        }
        const float zero[3] = {0.0f, 0.0f, 0.0f};
        TC_CHECK_FAILS_UNCHANGED(c, fn(c, pts, 3, zero, &faces), TC_ERROR_INVALID_ARGUMENT);
        CHECK(faces == kUntouched);  // no failing call wrote it
    }
}

TEST_CASE("tc_cloth_cut_screen checks its arguments", "[cut]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, centred_grid());
    const float pts[4] = {-0.9f, 0.03f, 0.9f, 0.03f};
    uint32_t faces = kUntouched;
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_cut_screen(c, nullptr, pts, 2, &faces), TC_ERROR_NULL_POINTER);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_cut_screen(c, kIdentity, nullptr, 2, &faces), TC_ERROR_NULL_POINTER);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_cut_screen(c, kIdentity, pts, 0, &faces), TC_ERROR_INVALID_ARGUMENT);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_cut_screen(c, kIdentity, pts, 1, &faces), TC_ERROR_INVALID_ARGUMENT);
    for (int k = 0; k < 4; ++k) {
        float bad[4];
        std::memcpy(bad, pts, sizeof bad);
        bad[k] = kNaN;
        INFO("point component " << k);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_cut_screen(c, kIdentity, bad, 2, &faces), TC_ERROR_NON_FINITE);
    }
    float m[16];
    std::memcpy(m, kIdentity, sizeof m);
    m[5] = kNaN;
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_cut_screen(c, m, pts, 2, &faces), TC_ERROR_NON_FINITE);
    const float zero[16] = {};
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_cut_screen(c, zero, pts, 2, &faces), TC_ERROR_INVALID_ARGUMENT);
    std::memcpy(m, kIdentity, sizeof m);
    m[10] = 0.0f;  // rank 3: singular as well
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_cut_screen(c, m, pts, 2, &faces), TC_ERROR_INVALID_ARGUMENT);
    CHECK(faces == kUntouched);
}

TEST_CASE("a knife that misses the cloth changes nothing", "[cut]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, centred_grid());
    step(c, 1);
    const Snapshot before = snapshot(c);
    const float far_pts[6] = {5.0f, 5.0f, 0.0f, 6.0f, 5.0f, 0.0f};
    // a knife over the cloth whose blade is too short to reach its plane
    const float above[6] = {-0.7f, 0.03f, 1.0f, 0.7f, 0.03f, 1.0f};

    uint32_t faces = kUntouched;
    TC_CHECK_OK(tc_cloth_cut(c, far_pts, 2, kBlade, &faces));
    CHECK(faces == 0u);
    faces = kUntouched;
    TC_CHECK_OK(tc_cloth_cut(c, above, 2, kBlade, &faces));
    CHECK(faces == 0u);
    TC_CHECK_OK(tc_cloth_cut(c, far_pts, 2, kBlade, nullptr));  // the count is optional
    faces = kUntouched;
    TC_CHECK_OK(tc_cloth_cut_rest(c, far_pts, 2, kBlade, &faces));
    CHECK(faces == 0u);
    // screen space, identity camera: the cloth covers [-0.5, 0.5]^2 of NDC
    const float corner_ndc[4] = {-0.95f, -0.95f, -0.7f, -0.95f};
    faces = kUntouched;
    TC_CHECK_OK(tc_cloth_cut_screen(c, kIdentity, corner_ndc, 2, &faces));
    CHECK(faces == 0u);
    TC_CHECK_OK(tc_cloth_cut_screen(c, kIdentity, corner_ndc, 2, nullptr));

    check_same(before, snapshot(c));
    CHECK(piece_count(c) == 1u);
}

TEST_CASE("an uncut cloth is one piece", "[cut][pieces]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, centred_grid());
    CHECK(piece_count(c) == 1u);
    const std::vector<uint32_t> ids = piece_ids(c);
    CHECK(ids.size() == 81u);
    for (uint32_t id : ids) CHECK(id == 0u);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_piece_count(c, nullptr), TC_ERROR_NULL_POINTER);
    std::vector<uint32_t> buf(81, kUntouched);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_read_piece_ids(c, buf.data(), 80), TC_ERROR_CAPACITY_TOO_SMALL);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_read_piece_ids(c, buf.data(), 0), TC_ERROR_CAPACITY_TOO_SMALL);
    for (uint32_t w : buf) CHECK(w == kUntouched);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_read_piece_ids(c, nullptr, 81), TC_ERROR_NULL_POINTER);
}

namespace {

// What a cut straight across the cloth (between rows 4 and 5 of vertices)
// must have done, once cutting is implemented.
void check_cut_across(tc_cloth* c, const Snapshot& before, uint32_t faces) {
    const Snapshot after = snapshot(c);
    CHECK(faces >= 8u);  // at least one row of quads' worth of faces
    CHECK(after.vertices > before.vertices);
    CHECK(after.index_count > before.index_count);
    CHECK(after.index_count % 3 == 0u);
    for (uint32_t i : after.idx) REQUIRE(i < after.vertices);
    // old vertex indices keep their meaning: the same position, rest position
    // and uv, or (a node within 0.3 of an edge of the knife) slid along that
    // edge onto the knife: now on the line y = 0.03, moved less than 0.3 of
    // the longest edge, or (beside the cut, to mend a thin face) moved less
    // than an edge; either way its uv where its rest position says (uv =
    // rest + 0.5 on this grid)
    for (uint32_t k = 0; k < before.vertices; ++k) {
        const double moved = length(at(after.rest, k) - at(before.rest, k));
        if (moved < 1e-6) {
            CHECK(length(at(after.x, k) - at(before.x, k)) < 1e-6);
            CHECK(after.uv[2 * k] == before.uv[2 * k]);
            CHECK(after.uv[2 * k + 1] == before.uv[2 * k + 1]);
            continue;
        }
        if (std::fabs(at(after.rest, k).y - 0.03) < 1e-5)
            CHECK(moved < 0.3 * 0.125 * 1.4143);
        else
            CHECK(moved < 0.125);
        CHECK(std::fabs(after.uv[2 * k] - (at(after.rest, k).x + 0.5)) < 1e-5);
        CHECK(std::fabs(after.uv[2 * k + 1] - (at(after.rest, k).y + 0.5)) < 1e-5);
    }
    // the rest area is unchanged and every triangle still faces +z
    double area = 0;
    for (uint32_t f = 0; f < after.index_count / 3; ++f) {
        const V3 a = at(after.rest, after.idx[3 * f]), b = at(after.rest, after.idx[3 * f + 1]),
                 cc = at(after.rest, after.idx[3 * f + 2]);
        const V3 n = cross(b - a, cc - a);
        CHECK(n.z > 0.0);
        area += 0.5 * length(n);
    }
    CHECK(area == Approx(1.0).epsilon(1e-4));
    // two pieces, numbered by their lowest vertex: the lower half holds vertex 0
    CHECK(piece_count(c) == 2u);
    const std::vector<uint32_t> ids = piece_ids(c);
    for (uint32_t k = 0; k < before.vertices; ++k) {
        const double y = at(before.rest, k).y;
        if (y < 0.0) CHECK(ids[k] == 0u);
        if (y > 0.1) CHECK(ids[k] == 1u);
    }
    // the read functions follow the new counts
    std::vector<float> buf(3 * size_t(after.vertices), 0.0f);
    TC_CHECK_FAILS(tc_cloth_read_positions(c, buf.data(), before.vertices), TC_ERROR_CAPACITY_TOO_SMALL);
    TC_CHECK_OK(tc_cloth_read_positions(c, buf.data(), after.vertices));
    // and it still simulates
    step(c, 3);
    CHECK(all_finite(positions(c)));
    for (float f : normals(c)) CHECK(std::isfinite(f));
}

}  // namespace

TEST_CASE("a cut straight across splits the cloth in two (once cutting lands)", "[cut]") {
    Context ctx;
    const tc_cloth_desc still = no_gravity_desc();
    tc_cloth* c = make_grid(ctx, centred_grid(), &still);
    const Snapshot before = snapshot(c);
    const float across[6] = {-0.8f, 0.03f, 0.0f, 0.8f, 0.03f, 0.0f};
    uint32_t faces = kUntouched;

    SECTION("world space") {
        TC_REQUIRE_OK(tc_cloth_cut(c, across, 2, kBlade, &faces));
    }
    SECTION("rest space") {
        TC_REQUIRE_OK(tc_cloth_cut_rest(c, across, 2, kBlade, &faces));
    }
    SECTION("screen space") {
        const float ndc[4] = {-0.9f, 0.03f, 0.9f, 0.03f};
        TC_REQUIRE_OK(tc_cloth_cut_screen(c, kIdentity, ndc, 2, &faces));
    }
    REQUIRE(faces != kUntouched);
    REQUIRE(faces > 0u);  // the knife crosses the whole cloth
    check_cut_across(c, before, faces);
}

TEST_CASE("a slit that ends inside the cloth keeps it in one piece", "[cut]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, centred_grid());
    const float slit[6] = {-0.2f, 0.03f, 0.0f, 0.2f, 0.03f, 0.0f};
    uint32_t faces = kUntouched;
    TC_REQUIRE_OK(tc_cloth_cut(c, slit, 2, kBlade, &faces));
    REQUIRE(faces > 0u);
    CHECK(faces < 81u * 2u);
    uint32_t V = 0, I = 0;
    TC_REQUIRE_OK(tc_cloth_counts(c, &V, &I));
    CHECK(V > 81u);
    CHECK(I > 8u * 8u * 6u);
    for (uint32_t i : indices(c)) REQUIRE(i < V);
    CHECK(piece_count(c) == 1u);
    for (uint32_t id : piece_ids(c)) CHECK(id == 0u);
    step(c, 5);
    CHECK(all_finite(positions(c)));
}

TEST_CASE("copies of a pinned vertex made by a cut stay pinned", "[cut][pin]") {
    Context ctx;
    tc_cloth_desc d = cloth_desc();
    d.cut_snap = 0.45f;  // the knife at y = 0.03 then passes through the nodes of row 4 (y = 0)
    tc_cloth* c = make_grid(ctx, centred_grid(), &d);
    const uint32_t kCentre = 40;  // at (0, 0, 0)
    const float target[3] = {0.0f, 0.0f, 0.0f};
    TC_REQUIRE_OK(tc_cloth_pin(c, kCentre, target));
    const float across[6] = {-0.8f, 0.03f, 0.0f, 0.8f, 0.03f, 0.0f};
    uint32_t faces = 0;
    TC_REQUIRE_OK(tc_cloth_cut(c, across, 2, kBlade, &faces));
    REQUIRE(faces > 0u);
    REQUIRE(piece_count(c) == 2u);
    const std::vector<float> rest = rest_positions(c);
    std::vector<uint32_t> copies;
    for (uint32_t k = 81; k < rest.size() / 3; ++k)
        if (length(at(rest, k) - at(rest, kCentre)) < 1e-6) copies.push_back(k);
    REQUIRE(copies.size() >= 1u);
    step(c, 30);
    const std::vector<float> x = positions(c);
    const std::vector<uint32_t> ids = piece_ids(c);
    copies.push_back(kCentre);
    for (uint32_t k : copies) {
        INFO("vertex " << k << " of piece " << ids[k]);
        CHECK(x[3 * k] == target[0]);
        CHECK(x[3 * k + 1] == target[1]);
        CHECK(x[3 * k + 2] == target[2]);
    }
    // both pieces hang from the pin: neither fell away
    for (uint32_t k = 0; k < x.size() / 3; ++k) CHECK(length(at(x, k)) < 1.0);
}

TEST_CASE("tc_cloth_cut_rest cuts the rest shape wherever the cloth has gone", "[cut]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, centred_grid());
    step(c, 30);  // it has fallen about a metre
    const float across[6] = {-0.8f, 0.03f, 0.0f, 0.8f, 0.03f, 0.0f};
    const Snapshot before = snapshot(c);
    uint32_t faces = kUntouched;
    TC_REQUIRE_OK(tc_cloth_cut(c, across, 2, kBlade, &faces));
    CHECK(faces == 0u);  // in world space the knife is above the cloth now
    check_same(before, snapshot(c));
    faces = kUntouched;
    TC_REQUIRE_OK(tc_cloth_cut_rest(c, across, 2, kBlade, &faces));
    REQUIRE(faces > 0u);
    CHECK(piece_count(c) == 2u);
    CHECK(vertex_count(c) > before.vertices);
}

TEST_CASE("a cut past max_faces is refused with TC_ERROR_BUDGET and changes nothing", "[cut][budget]") {
    Context ctx;
    tc_cloth_desc d = no_gravity_desc();
    const float across[6] = {-0.8f, 0.03f, 0.0f, 0.8f, 0.03f, 0.0f};
    uint32_t faces = kUntouched;
    SECTION("a budget a few faces above the cloth's") {
        d.max_faces = 8 * 8 * 2 + 4;  // the cut makes at least 8 more
        tc_cloth* c = make_grid(ctx, centred_grid(), &d);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_cut(c, across, 2, kBlade, &faces), TC_ERROR_BUDGET);
        CHECK(piece_count(c) == 1u);
        // a knife that fits still cuts: a short slit through one cell
        const float slit[6] = {-0.01f, 0.03f, 0.0f, 0.01f, 0.03f, 0.0f};
        const tc_status s = tc_cloth_cut(c, slit, 2, kBlade, &faces);
        CHECK((s == TC_OK || s == TC_ERROR_BUDGET));
        uint32_t nv = 0, ni = 0;
        TC_REQUIRE_OK(tc_cloth_counts(c, &nv, &ni));
        CHECK(ni / 3 <= d.max_faces);
    }
    SECTION("the default budget lets the cut through") {
        tc_cloth* c = make_grid(ctx, centred_grid(), &d);
        TC_REQUIRE_OK(tc_cloth_cut(c, across, 2, kBlade, &faces));
        CHECK(piece_count(c) == 2u);
    }
}

TEST_CASE("tearing stops at max_faces", "[tear][budget]") {
    // a runaway pull: a far-moved pin with many tears a step allowed
    Context ctx;
    tc_cloth_desc d = cloth_desc();
    d.tear_strain = 1.12f;
    d.tear_per_step = 56;
    d.max_faces = 124;  // the grid has 112; unbounded, this pull makes 138 in 30 steps
    tc_grid_desc g = grid_desc(14, 4);
    tc_cloth* c = make_grid(ctx, g, &d);
    const float far[3] = {1.4f, 0.485f, -0.085f};
    TC_REQUIRE_OK(tc_cloth_pin(c, 51, far));
    for (int i = 0; i < 30; ++i) {
        const tc_status s = tc_cloth_step(c, 1.0f / 60.0f);
        CHECK((s == TC_OK || s == TC_ERROR_DIVERGED));
        uint32_t nv = 0, ni = 0;
        TC_REQUIRE_OK(tc_cloth_counts(c, &nv, &ni));
        REQUIRE(ni / 3 <= 124u);
        CHECK(all_finite(positions(c)));
    }
    uint32_t nv = 0, ni = 0;
    TC_REQUIRE_OK(tc_cloth_counts(c, &nv, &ni));
    CHECK(ni / 3 > 112u);  // it tore, up to the budget
}

TEST_CASE("a cut or tear past max_vertices is refused with TC_ERROR_BUDGET and changes nothing", "[cut][tear][budget]") {
    Context ctx;
    SECTION("a cut") {
        tc_cloth_desc d = no_gravity_desc();
        d.max_vertices = 81 + 4;  // the 8 x 8 grid has 81; the cut across opens at least 9 more
        tc_cloth* c = make_grid(ctx, centred_grid(), &d);
        const float across[6] = {-0.8f, 0.03f, 0.0f, 0.8f, 0.03f, 0.0f};
        uint32_t faces = kUntouched;
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_cut(c, across, 2, kBlade, &faces), TC_ERROR_BUDGET);
        CHECK(mentions(last_error(), "max_vertices"));
        CHECK(piece_count(c) == 1u);
        // the same cut with room for it goes through
        d.max_vertices = 0;
        TC_REQUIRE_OK(tc_cloth_set_desc(c, &d));
        TC_REQUIRE_OK(tc_cloth_cut(c, across, 2, kBlade, &faces));
        CHECK(piece_count(c) == 2u);
    }
    SECTION("tearing") {
        tc_cloth_desc d = cloth_desc();
        d.tear_strain = 1.12f;
        d.tear_per_step = 56;
        d.max_vertices = 95;  // the 14 x 4 grid has 75; a tear opens 5 to 12 at a time (107 after 30 frames without the budget)
        tc_cloth* c = make_grid(ctx, grid_desc(14, 4), &d);
        const float far[3] = {1.4f, 0.485f, -0.085f};
        TC_REQUIRE_OK(tc_cloth_pin(c, 51, far));
        for (int i = 0; i < 30; ++i) {
            const tc_status s = tc_cloth_step(c, 1.0f / 60.0f);
            CHECK((s == TC_OK || s == TC_ERROR_DIVERGED));
            REQUIRE(vertex_count(c) <= 95u);
            CHECK(all_finite(positions(c)));
        }
        CHECK(vertex_count(c) > 75u);  // it tore, up to the budget
    }
}

namespace {

// Column-major view-projections of a camera at (0, 0, 2) looking down -z at
// the centred grid, 60 degree field of view, square aspect.
enum class Depth { finite, infinite, reversed_infinite };
std::array<float, 16> camera_view_proj(Depth depth, float n = 0.1f, float far = 10.0f, float cam_x = 0.0f) {
    const float f = 1.0f / std::tan(0.5f * 1.0471976f);
    // projection rows (OpenGL convention: clip w = -z_eye)
    float p[4][4] = {{f, 0, 0, 0}, {0, f, 0, 0}, {0, 0, 0, 0}, {0, 0, -1, 0}};
    if (depth == Depth::finite) {
        p[2][2] = -(far + n) / (far - n);
        p[2][3] = -2 * far * n / (far - n);
    } else if (depth == Depth::infinite) {
        p[2][2] = -1;
        p[2][3] = -2 * n;
    } else {
        p[2][3] = n;  // depth n / distance: 1 at the near plane, 0 at infinity
    }
    // view: translate by (-cam_x, 0, -2); view_proj = p * view
    std::array<float, 16> m{};
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m[4 * c + r] = p[r][c] + (c == 3 ? -2.0f * p[r][2] - cam_x * p[r][0] : 0.0f);
    return m;
}

// Rest areas of the pieces, smallest first.
std::vector<double> piece_areas(const tc_cloth* c) {
    const std::vector<uint32_t> ids = piece_ids(c), idx = indices(c);
    const std::vector<float> r = rest_positions(c);
    std::vector<double> a(piece_count(c), 0.0);
    for (size_t f = 0; f + 2 < idx.size(); f += 3) {
        const V3 p0 = at(r, idx[f]);
        a[ids[idx[f]]] += 0.5 * length(cross(at(r, idx[f + 1]) - p0, at(r, idx[f + 2]) - p0));
    }
    std::sort(a.begin(), a.end());
    return a;
}

std::array<float, 2> to_ndc(const std::array<float, 16>& m, float x, float y, float z) {
    const float cx = m[0] * x + m[4] * y + m[8] * z + m[12], cy = m[1] * x + m[5] * y + m[9] * z + m[13],
                cw = m[3] * x + m[7] * y + m[11] * z + m[15];
    return {cx / cw, cy / cw};
}

}  // namespace

TEST_CASE("tc_cloth_cut_screen takes finite, infinite and reversed-Z perspective matrices alike", "[cut][screen]") {
    Context ctx;
    const tc_cloth_desc still = no_gravity_desc();
    std::vector<double> areas[3];
    int k = 0;
    for (Depth depth : {Depth::finite, Depth::infinite, Depth::reversed_infinite}) {
        INFO("depth mode " << k);
        tc_cloth* c = make_grid(ctx, centred_grid(), &still);
        const std::array<float, 16> m = camera_view_proj(depth);
        const std::array<float, 2> a = to_ndc(m, -0.8f, 0.03f, 0.0f), b = to_ndc(m, 0.8f, 0.03f, 0.0f);
        const float ndc[4] = {a[0], a[1], b[0], b[1]};
        uint32_t faces = 0;
        TC_REQUIRE_OK(tc_cloth_cut_screen(c, m.data(), ndc, 2, &faces));
        CHECK(faces >= 8u);
        REQUIRE(piece_count(c) == 2u);
        CHECK(all_finite(positions(c)));
        // the pieces' rest areas: 0.47 above the line y = 0.03, 0.53 below
        const std::vector<uint32_t> ids = piece_ids(c), idx = indices(c);
        const std::vector<float> r = rest_positions(c);
        areas[k] = {0.0, 0.0};
        for (size_t f = 0; f + 2 < idx.size(); f += 3) {
            const V3 p0 = at(r, idx[f]);
            areas[k][ids[idx[f]]] += 0.5 * length(cross(at(r, idx[f + 1]) - p0, at(r, idx[f + 2]) - p0));
        }
        std::sort(areas[k].begin(), areas[k].end());
        CHECK(std::fabs(areas[k][0] - 0.47) < 0.01);
        CHECK(std::fabs(areas[k][1] - 0.53) < 0.01);
        ++k;
    }
    CHECK(std::fabs(areas[1][0] - areas[0][0]) < 1e-4);
    CHECK(std::fabs(areas[2][0] - areas[0][0]) < 1e-4);
}

TEST_CASE("a line dragged through tc_cloth_cut_screen a segment a frame cuts like one stroke, under any camera",
          "[cut][screen][strokes]") {
    // Game cameras see from 0.1 or 0.3 m to 100 m, 1 km or infinity; the
    // mouse moves a little each frame, each segment starting where the last
    // ended on the screen, and the camera may move in between.
    Context ctx;
    struct Cam {
        Depth depth;
        float n, far, drift;  // drift: the camera moves this far along x a frame
    };
    for (Cam cam : {Cam{Depth::finite, 0.1f, 100.0f, 0.0f}, Cam{Depth::finite, 0.3f, 1000.0f, 0.0f},
                    Cam{Depth::infinite, 0.1f, 0.0f, 0.0f}, Cam{Depth::reversed_infinite, 0.1f, 0.0f, 0.0f},
                    Cam{Depth::finite, 0.3f, 1000.0f, 0.004f}}) {
        for (int segs : {1, 7, 40}) {
            INFO("near " << cam.n << ", far " << cam.far << ", drift " << cam.drift << ", " << segs << " segments");
            const tc_cloth_desc still = no_gravity_desc();
            tc_cloth* c = make_grid(ctx, centred_grid(16), &still);
            std::array<float, 2> last{};
            for (int s = 0; s < segs; ++s) {
                const std::array<float, 16> m = camera_view_proj(cam.depth, cam.n, cam.far, cam.drift * s);
                const float x0 = -0.8f + 1.6f * s / segs, x1 = -0.8f + 1.6f * (s + 1) / segs;
                const std::array<float, 2> a = s == 0 ? to_ndc(m, x0, 0.03f, 0.0f) : last, b = to_ndc(m, x1, 0.03f, 0.0f);
                const float ndc[4] = {a[0], a[1], b[0], b[1]};
                TC_REQUIRE_OK(tc_cloth_cut_screen(c, m.data(), ndc, 2, nullptr));
                last = b;
            }
            REQUIRE(piece_count(c) == 2u);
            const std::vector<double> a = piece_areas(c);
            CHECK(std::fabs(a[0] - 0.47) < 0.01);  // above the line y = 0.03 (of 1 m^2)
            CHECK(std::fabs(a[1] - 0.53) < 0.01);
            tc_cloth_destroy(c);
        }
    }
}

TEST_CASE("tc_cloth_cut_screen refuses a matrix under which no ray is in front of the camera", "[cut][screen]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, centred_grid());
    const float behind[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1};  // w = -1 everywhere
    const float pts[4] = {-0.9f, 0.03f, 0.9f, 0.03f};
    uint32_t faces = kUntouched;
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_cut_screen(c, behind, pts, 2, &faces), TC_ERROR_INVALID_ARGUMENT);
    CHECK(faces == kUntouched);
}

TEST_CASE("a blade of any length in float range cuts through the cloth the same", "[cut][far]") {
    // Long blades are trimmed to the cloth before the crossings (in double),
    // so that their float ribbon does not lose every digit.
    Context ctx;
    const tc_cloth_desc still = no_gravity_desc();
    const float across[6] = {0.12f, -0.8f, 0.0f, 0.12f, 0.8f, 0.0f};
    std::vector<uint32_t> reference;
    for (float depth : {0.1f, 1e6f, 1e12f, 1e19f, 1e38f, -3e38f}) {
        INFO("blade depth " << depth);
        tc_cloth* c = make_grid(ctx, centred_grid(), &still);
        const float blade[3] = {0.0f, 0.0f, depth};
        uint32_t faces = 0;
        TC_REQUIRE_OK(tc_cloth_cut(c, across, 2, blade, &faces));
        CHECK(faces >= 8u);
        CHECK(piece_count(c) == 2u);
        CHECK(all_finite(positions(c)));
        if (reference.empty())
            reference = indices(c);
        else
            CHECK(indices(c) == reference);
    }
}

TEST_CASE("a knife far away misses whatever its blade, and makes no NaN", "[cut][far]") {
    Context ctx;
    struct Case {
        float x, depth;
    };
    for (Case k : {Case{3e38f, 1.4f}, Case{-2e38f, 2.0f}, Case{1e20f, 1e19f}, Case{5.0f, 1e38f}, Case{1e29f, 1e10f}}) {
        INFO("knife at x = " << k.x << ", blade " << k.depth);
        tc_cloth* c = make_grid(ctx, centred_grid());
        const Snapshot before = snapshot(c);
        const float pts[6] = {k.x, -0.8f, 0.0f, k.x, 0.8f, 0.0f};
        const float blade[3] = {0.0f, 0.0f, k.depth};
        uint32_t faces = kUntouched;
        TC_REQUIRE_OK(tc_cloth_cut(c, pts, 2, blade, &faces));
        CHECK(faces == 0u);
        check_same(before, snapshot(c));
        TC_REQUIRE_OK(tc_cloth_cut_rest(c, pts, 2, blade, &faces));
        CHECK(faces == 0u);
        TC_CHECK_OK(tc_cloth_step(c, 1.0f / 60.0f));
        CHECK(all_finite(positions(c)));
    }
}

TEST_CASE("tc_cloth_read_events counts cuts, tears and topology changes", "[events]") {
    Context ctx;
    tc_cloth_desc d = no_gravity_desc();
    tc_cloth* c = make_grid(ctx, centred_grid(), &d);
    tc_cloth_events e{};
    TC_CHECK_FAILS(tc_cloth_read_events(c, nullptr), TC_ERROR_NULL_POINTER);
    e.struct_size = 4;
    TC_CHECK_FAILS(tc_cloth_read_events(c, &e), TC_ERROR_STRUCT_SIZE);
    TC_CHECK_FAILS(tc_cloth_read_events(nullptr, &e), TC_ERROR_NULL_POINTER);
    e.struct_size = sizeof e;
    TC_REQUIRE_OK(tc_cloth_read_events(c, &e));
    CHECK(e.struct_size == sizeof e);
    CHECK(e.cuts == 0u);
    CHECK(e.tears == 0u);
    CHECK(e.topology_changes == 0u);
    CHECK(e.pieces == 1u);
    CHECK(e.faces_cut == 0u);

    // a knife that misses changes no count
    const float miss[6] = {5.0f, 5.0f, 0.0f, 6.0f, 5.0f, 0.0f};
    uint32_t faces = 0;
    TC_REQUIRE_OK(tc_cloth_cut(c, miss, 2, kBlade, &faces));
    TC_REQUIRE_OK(tc_cloth_read_events(c, &e));
    CHECK(e.cuts == 0u);
    CHECK(e.topology_changes == 0u);

    // a cut across: one cut, its faces, two pieces, a topology change
    const float across[6] = {-0.8f, 0.03f, 0.0f, 0.8f, 0.03f, 0.0f};
    TC_REQUIRE_OK(tc_cloth_cut(c, across, 2, kBlade, &faces));
    TC_REQUIRE_OK(tc_cloth_read_events(c, &e));
    CHECK(e.cuts == 1u);
    CHECK(e.faces_cut == faces);
    CHECK(e.pieces == 2u);
    CHECK(e.topology_changes == 1u);

    // a refused cut changes no count
    const float nan_pts[6] = {0.0f, std::nanf(""), 0.0f, 0.1f, 0.1f, 0.0f};
    CHECK(tc_cloth_cut(c, nan_pts, 2, kBlade, &faces) != TC_OK);
    tc_cloth_events again{};
    again.struct_size = sizeof again;
    TC_REQUIRE_OK(tc_cloth_read_events(c, &again));
    CHECK(again.cuts == e.cuts);
    CHECK(again.topology_changes == e.topology_changes);
}

TEST_CASE("tears show in tc_cloth_read_events", "[events][tear]") {
    Context ctx;
    tc_cloth_desc d = cloth_desc();
    d.tear_strain = 1.12f;
    tc_cloth* c = make_grid(ctx, grid_desc(14, 4), &d);
    const float far[3] = {1.4f, 0.485f, -0.085f};
    TC_REQUIRE_OK(tc_cloth_pin(c, 51, far));
    for (int i = 0; i < 30; ++i) tc_cloth_step(c, 1.0f / 60.0f);
    tc_cloth_events e{};
    e.struct_size = sizeof e;
    TC_REQUIRE_OK(tc_cloth_read_events(c, &e));
    CHECK(e.tears > 0u);
    CHECK(e.cuts == 0u);
    CHECK(e.topology_changes == e.tears + e.melts);
    CHECK(e.pieces == piece_count(c));
}

namespace {

// The new pieces through tc_cloth_read_new_pieces (REQUIREs success).
std::vector<uint32_t> new_pieces(tc_cloth* c) {
    uint32_t n = kUntouched;
    TC_CHECK_OK(tc_cloth_read_new_pieces(c, nullptr, 0, &n));
    std::vector<uint32_t> ids(n + 1, kUntouched);
    uint32_t m = kUntouched;
    TC_CHECK_OK(tc_cloth_read_new_pieces(c, ids.data(), uint32_t(ids.size()), &m));
    REQUIRE(m == n);
    CHECK(ids[n] == kUntouched);
    ids.resize(n);
    return ids;
}

// The piece id of the vertex nearest (x, y) in the rest shape.
uint32_t piece_at(tc_cloth* c, float x, float y) {
    const std::vector<float> rest = rest_positions(c);
    const std::vector<uint32_t> ids = piece_ids(c);
    uint32_t best = 0;
    double d = 1e30;
    for (uint32_t i = 0; i < ids.size(); ++i) {
        const double e = std::hypot(rest[3 * i] - x, rest[3 * i + 1] - y);
        if (e < d) {
            d = e;
            best = i;
        }
    }
    return ids[best];
}

}  // namespace

TEST_CASE("new pieces: the parts a cut takes off a piece, the largest part staying the piece it was",
          "[cut][pieces][events]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 20, 20);
    CHECK(new_pieces(c).empty());
    // a strip of 0.3 off the bottom: the strip is new, the rest is not
    const float across[6] = {-0.1f, 0.31f, 0.0f, 1.1f, 0.31f, 0.0f};
    TC_CHECK_OK(tc_cloth_cut_rest(c, across, 2, kBlade, nullptr));
    REQUIRE(piece_count(c) == 2u);
    uint32_t n = kUntouched;
    TC_CHECK_OK(tc_cloth_read_new_pieces(c, nullptr, 0, &n));  // a count only marks nothing
    CHECK(n == 1u);
    std::vector<uint32_t> small(1, kUntouched);
    n = kUntouched;
    TC_CHECK_FAILS(tc_cloth_read_new_pieces(c, small.data(), 0, &n), TC_ERROR_CAPACITY_TOO_SMALL);
    CHECK(n == 1u);
    CHECK(small[0] == kUntouched);
    TC_CHECK_FAILS(tc_cloth_read_new_pieces(c, nullptr, 3, &n), TC_ERROR_NULL_POINTER);
    TC_CHECK_FAILS(tc_cloth_read_new_pieces(c, small.data(), 1, nullptr), TC_ERROR_NULL_POINTER);
    const std::vector<uint32_t> first = new_pieces(c);
    REQUIRE(first.size() == 1u);
    CHECK(first[0] == piece_at(c, 0.5f, 0.1f));
    CHECK(first[0] != piece_at(c, 0.5f, 0.8f));
    CHECK(new_pieces(c).empty());  // marked: nothing new since
    // the upper part cut in two, 0.25 wide and 0.75 wide: the narrow part is new
    const float down[6] = {0.26f, 1.1f, 0.0f, 0.26f, 0.33f, 0.0f};
    const float on[6] = {0.26f, 0.33f, 0.0f, 0.26f, 0.2f, 0.0f};  // on through the crack made above
    TC_CHECK_OK(tc_cloth_cut_rest(c, down, 2, kBlade, nullptr));
    TC_CHECK_OK(tc_cloth_cut_rest(c, on, 2, kBlade, nullptr));
    REQUIRE(piece_count(c) == 3u);
    const std::vector<uint32_t> second = new_pieces(c);
    REQUIRE(second.size() == 1u);
    CHECK(second[0] == piece_at(c, 0.1f, 0.8f));
    // ... and both new pieces at once when two come off between calls
    const float strip1[6] = {0.62f, 1.1f, 0.0f, 0.62f, 0.2f, 0.0f};  // across the crack, ending in the bottom strip
    const float strip2[6] = {0.82f, 1.1f, 0.0f, 0.82f, 0.2f, 0.0f};
    TC_CHECK_OK(tc_cloth_cut_rest(c, strip1, 2, kBlade, nullptr));
    TC_CHECK_OK(tc_cloth_cut_rest(c, strip2, 2, kBlade, nullptr));
    REQUIRE(piece_count(c) == 5u);
    const std::vector<uint32_t> third = new_pieces(c);
    REQUIRE(third.size() == 2u);
    // of 0.26..0.62, 0.62..0.82 and 0.82..1 across the top, the widest stays
    const uint32_t mid = piece_at(c, 0.43f, 0.8f), a = piece_at(c, 0.72f, 0.8f), b = piece_at(c, 0.91f, 0.8f);
    CHECK(std::find(third.begin(), third.end(), mid) == third.end());
    CHECK(std::find(third.begin(), third.end(), a) != third.end());
    CHECK(std::find(third.begin(), third.end(), b) != third.end());
    CHECK(third[0] < third[1]);
}

TEST_CASE("new pieces: a mesh made of two pieces starts with none new", "[cut][pieces][events]") {
    Context ctx;
    const std::vector<float> pos{0, 0, 0, 1, 0, 0, 0, 1, 0, 3, 0, 0, 4, 0, 0, 3, 1, 0};
    const std::vector<uint32_t> idx{0, 1, 2, 3, 4, 5};
    tc_cloth* c = nullptr;
    TC_CHECK_OK(tc_cloth_create_mesh(ctx, nullptr, pos.data(), 6, idx.data(), 6, nullptr, &c));
    CHECK(piece_count(c) == 2u);
    CHECK(new_pieces(c).empty());
}
