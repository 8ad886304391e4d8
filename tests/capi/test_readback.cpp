// test_readback.cpp - tc_cloth_counts and the read functions: capacities,
// NULL buffers, exact writes, and the meaning of what they return.
#include <functional>

#include "capi_test_util.h"

using namespace tct;

namespace {

struct Reader {
    const char* name;
    uint32_t per_item;  // floats or indices per counted item
    bool per_index;     // counted in indices (else vertices)
    bool is_float;
    std::function<tc_status(const tc_cloth*, void*, uint32_t)> read;
};

std::vector<Reader> readers() {
    auto f = [](ReadFloats fn) {
        return [fn](const tc_cloth* c, void* out, uint32_t cap) { return fn(c, static_cast<float*>(out), cap); };
    };
    return {
        {"tc_cloth_read_positions", 3, false, true, f(tc_cloth_read_positions)},
        {"tc_cloth_read_rest_positions", 3, false, true, f(tc_cloth_read_rest_positions)},
        {"tc_cloth_read_velocities", 3, false, true, f(tc_cloth_read_velocities)},
        {"tc_cloth_read_normals", 3, false, true, f(tc_cloth_read_normals)},
        {"tc_cloth_read_uvs", 2, false, true, f(tc_cloth_read_uvs)},
        {"tc_cloth_read_indices", 1, true, false,
         [](const tc_cloth* c, void* out, uint32_t cap) {
             return tc_cloth_read_indices(c, static_cast<uint32_t*>(out), cap);
         }},
        {"tc_cloth_read_piece_ids", 1, false, false,
         [](const tc_cloth* c, void* out, uint32_t cap) {
             return tc_cloth_read_piece_ids(c, static_cast<uint32_t*>(out), cap);
         }},
    };
}

constexpr uint32_t kSentinelWord = 0x7f7f1234u;  // a finite float pattern, and an unlikely index

bool all_sentinel(const std::vector<uint32_t>& buf, size_t from = 0) {
    for (size_t i = from; i < buf.size(); ++i)
        if (buf[i] != kSentinelWord) return false;
    return true;
}

}  // namespace

TEST_CASE("tc_cloth_counts", "[readback]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 5, 3);
    uint32_t v = 0, i = 0;
    TC_REQUIRE_OK(tc_cloth_counts(c, &v, &i));
    CHECK(v == 24u);
    CHECK(i == 90u);
    TC_CHECK_FAILS(tc_cloth_counts(c, nullptr, nullptr), TC_ERROR_NULL_POINTER);
    // One output alone: the header does not mark either as optional, so NULL
    // may be rejected; if accepted, the other must be right.
    uint32_t only = 0;
    const tc_status sv = tc_cloth_counts(c, &only, nullptr);
    CHECK((sv == TC_OK || sv == TC_ERROR_NULL_POINTER));
    if (sv == TC_OK) CHECK(only == 24u);
    only = 0;
    const tc_status si = tc_cloth_counts(c, nullptr, &only);
    CHECK((si == TC_OK || si == TC_ERROR_NULL_POINTER));
    if (si == TC_OK) CHECK(only == 90u);
}

TEST_CASE("every read function checks its buffer and capacity", "[readback]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 4, 3);
    step(c, 2);  // non-trivial contents
    uint32_t V = 0, I = 0;
    TC_REQUIRE_OK(tc_cloth_counts(c, &V, &I));
    for (const Reader& r : readers()) {
        INFO(r.name);
        const uint32_t n = r.per_index ? I : V;
        const size_t words = size_t(n) * r.per_item;
        std::vector<uint32_t> buf(words + 16, kSentinelWord);

        // exactly enough: fills the n items and not a word more
        TC_CHECK_OK(r.read(c, buf.data(), n));
        CHECK(all_sentinel(buf, words));
        bool all_written = true;
        for (size_t k = 0; k < words; ++k) all_written = all_written && buf[k] != kSentinelWord;
        CHECK(all_written);
        const std::vector<uint32_t> exact(buf.begin(), buf.begin() + words);

        // more than enough: the same, nothing past the n items
        std::fill(buf.begin(), buf.end(), kSentinelWord);
        TC_CHECK_OK(r.read(c, buf.data(), n + 3));
        CHECK(all_sentinel(buf, words));
        CHECK(std::equal(exact.begin(), exact.end(), buf.begin()));

        // one too few, or none: fails and leaves the buffer untouched
        for (uint32_t cap : {n - 1, 0u}) {
            INFO("capacity " << cap << " of " << n);
            std::fill(buf.begin(), buf.end(), kSentinelWord);
            TC_CHECK_FAILS_UNCHANGED(c, r.read(c, buf.data(), cap), TC_ERROR_CAPACITY_TOO_SMALL);
            CHECK(all_sentinel(buf));
        }
        TC_CHECK_FAILS_UNCHANGED(c, r.read(c, nullptr, n), TC_ERROR_NULL_POINTER);
        TC_CHECK_FAILS_UNCHANGED(c, r.read(c, nullptr, 0), TC_ERROR_NULL_POINTER);
    }
}

TEST_CASE("normals of a flat grid in the XY plane are (0, 0, 1)", "[readback][normals]") {
    Context ctx;
    tc_grid_desc g = grid_desc(8, 8);
    g.origin[2] = 0.25f;
    tc_cloth* c = make_grid(ctx, g);
    const std::vector<float> n = normals(c);
    for (uint32_t k = 0; k < 81; ++k) {
        INFO("vertex " << k);
        CHECK(n[3 * k] == Approx(0.0f).margin(1e-6));
        CHECK(n[3 * k + 1] == Approx(0.0f).margin(1e-6));
        CHECK(n[3 * k + 2] == Approx(1.0f).margin(1e-6));
    }
}

TEST_CASE("normals stay unit length as the cloth deforms", "[readback][normals]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 8, 8);
    const float corner[3] = {1.0f, 1.0f, 0.0f};
    const float push[3] = {0.0f, 0.0f, 0.01f};
    TC_REQUIRE_OK(tc_cloth_pin(c, 80, corner));
    TC_REQUIRE_OK(tc_cloth_pull(c, 40, push));  // out of the plane
    step(c, 30);
    const std::vector<float> n = normals(c);
    REQUIRE(all_finite(n));
    for (uint32_t k = 0; k < 81; ++k) CHECK(length(at(n, k)) == Approx(1.0).margin(1e-4));
    // the sheet is no longer flat
    double max_dev = 0;
    for (uint32_t k = 0; k < 81; ++k) max_dev = std::max(max_dev, length(at(n, k) - V3{0, 0, 1}));
    CHECK(max_dev > 1e-3);
}

TEST_CASE("stepping changes positions, not the rest shape, uvs or indices", "[readback]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 6, 4);
    const std::vector<float> X0 = rest_positions(c), uv0 = uvs(c);
    const std::vector<uint32_t> idx0 = indices(c);
    step(c, 10);
    CHECK(max_abs_diff(positions(c), X0) > 1e-3);
    CHECK(bit_equal(rest_positions(c), X0));
    CHECK(bit_equal(uvs(c), uv0));
    CHECK(bit_equal(indices(c), idx0));
    uint32_t V = 0, I = 0;
    TC_REQUIRE_OK(tc_cloth_counts(c, &V, &I));
    CHECK(V == 35u);
    CHECK(I == 144u);
}

TEST_CASE("velocities are zero at first and match the motion", "[readback]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 4, 4);
    for (float f : velocities(c)) CHECK(f == 0.0f);
    step(c, 5);
    const std::vector<float> v = velocities(c);
    REQUIRE(all_finite(v));
    for (uint32_t k = 0; k < 25; ++k) CHECK(at(v, k).y < 0.0);  // all falling
}

TEST_CASE("tc_cloth_read_mesh fills what is asked in one call, the same as the single reads", "[readback][read_mesh]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 8, 8);
    const float corner[3] = {0.0f, 1.0f, 0.0f};
    TC_REQUIRE_OK(tc_cloth_pin(c, 72, corner));
    step(c, 10);
    const uint32_t nv = vertex_count(c), ni = index_count(c);
    std::vector<float> x(3 * nv, kNaN), n(3 * nv, kNaN), uv(2 * nv, kNaN);
    std::vector<uint32_t> idx(ni, kSentinelWord);
    tc_mesh_buffers b;
    tc_mesh_buffers_init(&b, sizeof b);
    CHECK(b.struct_size == sizeof b);
    CHECK(b.positions_xyz == nullptr);
    b.vertex_capacity = nv;
    b.index_capacity = ni;
    b.positions_xyz = x.data();
    b.normals_xyz = n.data();
    b.uvs = uv.data();
    b.indices = idx.data();
    uint32_t got_v = 0, got_i = 0, version = 99;
    TC_REQUIRE_OK(tc_cloth_read_mesh(c, &b, &got_v, &got_i, &version));
    CHECK(got_v == nv);
    CHECK(got_i == ni);
    CHECK(version == 0u);
    CHECK(bit_equal(x, positions(c)));
    CHECK(bit_equal(n, normals(c)));
    CHECK(bit_equal(uv, uvs(c)));
    CHECK(bit_equal(idx, indices(c)));

    SECTION("any buffer may be left out") {
        std::vector<float> x2(3 * nv, kNaN);
        tc_mesh_buffers only;
        tc_mesh_buffers_init(&only, sizeof only);
        only.vertex_capacity = nv;
        only.positions_xyz = x2.data();
        TC_REQUIRE_OK(tc_cloth_read_mesh(c, &only, nullptr, nullptr, nullptr));
        CHECK(bit_equal(x2, x));
        tc_mesh_buffers none;
        tc_mesh_buffers_init(&none, sizeof none);
        got_v = got_i = 0;
        TC_REQUIRE_OK(tc_cloth_read_mesh(c, &none, &got_v, &got_i, nullptr));  // counts only
        CHECK(got_v == nv);
        CHECK(got_i == ni);
    }
    SECTION("a small capacity fails, writes no buffer and still gives the counts") {
        std::vector<float> x2(3 * nv, kNaN);
        tc_mesh_buffers small = b;
        small.positions_xyz = x2.data();
        small.normals_xyz = small.uvs = nullptr;
        small.indices = nullptr;
        small.vertex_capacity = nv - 1;
        got_v = 0;
        TC_CHECK_FAILS(tc_cloth_read_mesh(c, &small, &got_v, nullptr, nullptr), TC_ERROR_CAPACITY_TOO_SMALL);
        CHECK(got_v == nv);
        CHECK(!all_finite(x2));  // untouched NaNs
        std::vector<uint32_t> i2(ni, kSentinelWord);
        small.positions_xyz = nullptr;
        small.indices = i2.data();
        small.index_capacity = ni - 3;
        TC_CHECK_FAILS(tc_cloth_read_mesh(c, &small, nullptr, nullptr, nullptr), TC_ERROR_CAPACITY_TOO_SMALL);
        CHECK(all_sentinel(i2));
    }
    SECTION("bad structs and handles are refused") {
        TC_CHECK_FAILS(tc_cloth_read_mesh(c, nullptr, nullptr, nullptr, nullptr), TC_ERROR_NULL_POINTER);
        tc_mesh_buffers old = b;
        old.struct_size = 8;
        TC_CHECK_FAILS(tc_cloth_read_mesh(c, &old, nullptr, nullptr, nullptr), TC_ERROR_STRUCT_SIZE);
        TC_CHECK_FAILS(tc_cloth_read_mesh(nullptr, &b, nullptr, nullptr, nullptr), TC_ERROR_NULL_POINTER);
    }
}

TEST_CASE("the topology version changes with cuts, tears and melts, and only then", "[readback][topology_version]") {
    Context ctx;
    tc_cloth_desc d = cloth_desc();
    d.tear_strain = 1.3f;
    tc_cloth* c = make_grid(ctx, 16, 16, &d);
    const float tl[3] = {0.0f, 1.0f, 0.0f}, tr[3] = {1.0f, 1.0f, 0.0f};
    TC_REQUIRE_OK(tc_cloth_pin(c, 16 * 17, tl));
    TC_REQUIRE_OK(tc_cloth_pin(c, 16 * 17 + 16, tr));
    uint32_t v0 = 99, v = 99;
    TC_REQUIRE_OK(tc_cloth_topology_version(c, &v0));
    CHECK(v0 == 0u);
    step(c, 20);  // hangs, does not tear
    TC_REQUIRE_OK(tc_cloth_topology_version(c, &v));
    CHECK(v == v0);
    const uint32_t faces_before = index_count(c);
    const float knife[6] = {0.3f, -0.1f, 0.0f, 0.3f, 0.5f, 0.0f}, blade[3] = {0.0f, 0.0f, 1.0f};
    uint32_t cut = 0;
    TC_REQUIRE_OK(tc_cloth_cut_rest(c, knife, 2, blade, &cut));
    REQUIRE(cut > 0u);
    TC_REQUIRE_OK(tc_cloth_topology_version(c, &v));
    CHECK(v == v0 + 1);
    CHECK(index_count(c) > faces_before);
    // a knife that misses changes nothing
    const float miss[6] = {5.0f, 5.0f, 0.0f, 6.0f, 5.0f, 0.0f};
    TC_REQUIRE_OK(tc_cloth_cut_rest(c, miss, 2, blade, &cut));
    CHECK(cut == 0u);
    uint32_t v2 = 0;
    TC_REQUIRE_OK(tc_cloth_topology_version(c, &v2));
    CHECK(v2 == v);
    // a melt: the version moves on with the counts
    const float hot[5] = {0.8f, 0.2f, 0.0f, 0.15f, 4000.0f};
    TC_REQUIRE_OK(tc_cloth_set_heat_sources(c, hot, 1));
    const uint32_t nv_before = vertex_count(c);
    for (int k = 0; k < 60 && vertex_count(c) == nv_before; ++k) {
        const tc_status s = tc_cloth_step(c, 1.0f / 60.0f);
        CHECK((s == TC_OK || s == TC_ERROR_DIVERGED));
    }
    REQUIRE(vertex_count(c) != nv_before);
    TC_REQUIRE_OK(tc_cloth_topology_version(c, &v2));
    CHECK(v2 > v);
    tc_cloth_events e;
    e.struct_size = sizeof e;
    TC_REQUIRE_OK(tc_cloth_read_events(c, &e));
    CHECK(v2 == e.topology_changes);
    CHECK(e.melts >= 1u);
}
