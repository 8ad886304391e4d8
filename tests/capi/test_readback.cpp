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
