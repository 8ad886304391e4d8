// test_mesh.cpp - tc_cloth_create_mesh: a good mesh reads back as given, and
// every kind of bad mesh gets its own status with *out_cloth untouched.
#include <array>
#include <set>

#include "capi_test_util.h"

using namespace tct;

namespace {

tc_cloth* const kSentinel = reinterpret_cast<tc_cloth*>(uintptr_t(0x5e18));

// A triangle as a canonical rotation (smallest index first), keeping its winding.
std::array<uint32_t, 3> canonical(uint32_t a, uint32_t b, uint32_t c) {
    if (b < a && b < c) return {b, c, a};
    if (c < a && c < b) return {c, a, b};
    return {a, b, c};
}
std::multiset<std::array<uint32_t, 3>> triangles(const std::vector<uint32_t>& idx) {
    std::multiset<std::array<uint32_t, 3>> s;
    for (size_t f = 0; f + 2 < idx.size(); f += 3) s.insert(canonical(idx[f], idx[f + 1], idx[f + 2]));
    return s;
}

struct MeshCase {
    const char* what;
    std::vector<float> pos;
    std::vector<uint32_t> idx;
    tc_status expected;
};

// Never passes NULL arrays (an empty vector's data() may be NULL): the counts
// alone say a mesh is empty.
tc_status create(tc_context* ctx, const std::vector<float>& pos, const std::vector<uint32_t>& idx,
                 const float* uv, tc_cloth** out, const tc_cloth_desc* d = nullptr) {
    static const float no_pos[3] = {0, 0, 0};
    static const uint32_t no_idx[3] = {0, 0, 0};
    return tc_cloth_create_mesh(ctx, d, pos.empty() ? no_pos : pos.data(), uint32_t(pos.size() / 3),
                                idx.empty() ? no_idx : idx.data(), uint32_t(idx.size()), uv, out);
}

}  // namespace

TEST_CASE("tc_cloth_create_mesh: a good quad reads back as given", "[mesh]") {
    Context ctx;
    QuadMesh q;
    tc_cloth* c = kSentinel;
    TC_REQUIRE_OK(create(ctx, q.pos, q.idx, q.uv.data(), &c));
    REQUIRE(c != kSentinel);
    REQUIRE(c != nullptr);

    // the library keeps its own copy of the arrays
    const QuadMesh orig;
    std::fill(q.pos.begin(), q.pos.end(), 99.0f);
    std::fill(q.idx.begin(), q.idx.end(), 7u);
    std::fill(q.uv.begin(), q.uv.end(), 5.0f);

    uint32_t V = 0, I = 0;
    TC_REQUIRE_OK(tc_cloth_counts(c, &V, &I));
    CHECK(V == 4u);
    CHECK(I == 6u);
    CHECK(bit_equal(positions(c), orig.pos));
    CHECK(bit_equal(rest_positions(c), orig.pos));
    CHECK(bit_equal(uvs(c), orig.uv));
    CHECK(triangles(indices(c)) == triangles(orig.idx));
    for (float f : velocities(c)) CHECK(f == 0.0f);
    const std::vector<float> n = normals(c);
    for (uint32_t k = 0; k < 4; ++k) CHECK(length(at(n, k) - V3{0, 0, 1}) < 1e-6);
    CHECK(piece_count(c) == 1u);
    step(c, 3);
    CHECK(all_finite(positions(c)));
}

TEST_CASE("tc_cloth_create_mesh without uvs gives zero uvs", "[mesh]") {
    Context ctx;
    QuadMesh q;
    tc_cloth* c = nullptr;
    TC_REQUIRE_OK(create(ctx, q.pos, q.idx, nullptr, &c));
    for (float f : uvs(c)) CHECK(f == 0.0f);
}

TEST_CASE("tc_cloth_create_mesh accepts meshes that are edge-manifold", "[mesh]") {
    Context ctx;
    SECTION("two triangles sharing only a vertex (a bow tie)") {
        const std::vector<float> pos{0, 0, 0, 1, -0.5f, 0, 1, 0.5f, 0, -1, 0.5f, 0, -1, -0.5f, 0};
        const std::vector<uint32_t> idx{0, 1, 2, 0, 3, 4};
        tc_cloth* c = nullptr;
        TC_REQUIRE_OK(create(ctx, pos, idx, nullptr, &c));
        CHECK(vertex_count(c) == 5u);
    }
    SECTION("two separate triangles are two pieces, ids ordered by lowest vertex") {
        // triangle A uses vertices 0, 2, 4 and B uses 1, 3, 5
        const std::vector<float> pos{0, 0, 0, 5, 0, 0, 1, 0, 0, 6, 0, 0, 0, 1, 0, 5, 1, 0};
        const std::vector<uint32_t> idx{1, 3, 5, 0, 2, 4};
        tc_cloth* c = nullptr;
        TC_REQUIRE_OK(create(ctx, pos, idx, nullptr, &c));
        CHECK(piece_count(c) == 2u);
        CHECK(piece_ids(c) == std::vector<uint32_t>{0, 1, 0, 1, 0, 1});
    }
}

TEST_CASE("tc_cloth_create_mesh rejects bad meshes, each with its own status", "[mesh]") {
    Context ctx;
    const QuadMesh q;
    // a quad with a fifth vertex below edge 0-1
    const std::vector<float> pent{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5f, -1, 0};
    std::vector<float> nan_pos = q.pos;
    nan_pos[4] = kNaN;
    std::vector<float> inf_pos = q.pos;
    inf_pos[9] = kInf;
    const std::vector<MeshCase> cases = {
        {"index count not a multiple of 3", q.pos, {0, 1, 2, 0, 2}, TC_ERROR_INVALID_MESH},
        {"index count 0", q.pos, {}, TC_ERROR_INVALID_MESH},
        {"no vertices and no triangles", {}, {}, TC_ERROR_INVALID_MESH},
        {"an index past the vertex count", q.pos, {0, 1, 2, 0, 2, 4}, TC_ERROR_OUT_OF_RANGE},
        {"index 0xffffffff", q.pos, {0, 1, 2, 0xffffffffu, 2, 3}, TC_ERROR_OUT_OF_RANGE},
        {"a triangle repeating a vertex", q.pos, {0, 1, 2, 0, 2, 3, 1, 3, 3}, TC_ERROR_DEGENERATE_TRIANGLE},
        {"a zero-area triangle", {0, 0, 0, 1, 0, 0, 2, 0, 0}, {0, 1, 2}, TC_ERROR_DEGENERATE_TRIANGLE},
        {"three triangles sharing one edge",
         {0, 0, 0, 1, 0, 0, 0.5f, 1, 0, 0.5f, -1, 0, 0.5f, 0, 1},
         {0, 1, 2, 1, 0, 3, 1, 0, 4},
         TC_ERROR_NON_MANIFOLD},
        {"two triangles winding a shared edge the same way", pent, {0, 1, 2, 0, 2, 3, 0, 1, 4},
         TC_ERROR_NON_MANIFOLD},
        {"a NaN position", nan_pos, q.idx, TC_ERROR_NON_FINITE},
        {"an infinite position", inf_pos, q.idx, TC_ERROR_NON_FINITE},
        {"an unused vertex", pent, q.idx, TC_ERROR_INVALID_MESH},
    };
    for (const MeshCase& m : cases) {
        INFO(m.what);
        tc_cloth* c = kSentinel;
        TC_CHECK_FAILS(create(ctx, m.pos, m.idx, nullptr, &c), m.expected);
        CHECK(c == kSentinel);
    }

    SECTION("a NaN uv") {
        std::vector<float> uv = q.uv;
        uv[3] = kNaN;
        tc_cloth* c = kSentinel;
        TC_CHECK_FAILS(create(ctx, q.pos, q.idx, uv.data(), &c), TC_ERROR_NON_FINITE);
        CHECK(c == kSentinel);
    }
    SECTION("NULL pointers") {
        tc_cloth* c = kSentinel;
        TC_CHECK_FAILS(tc_cloth_create_mesh(ctx, nullptr, nullptr, 4, q.idx.data(), 6, nullptr, &c),
                       TC_ERROR_NULL_POINTER);
        CHECK(c == kSentinel);
        TC_CHECK_FAILS(tc_cloth_create_mesh(ctx, nullptr, q.pos.data(), 4, nullptr, 6, nullptr, &c),
                       TC_ERROR_NULL_POINTER);
        CHECK(c == kSentinel);
        TC_CHECK_FAILS(tc_cloth_create_mesh(ctx, nullptr, q.pos.data(), 4, q.idx.data(), 6, nullptr, nullptr),
                       TC_ERROR_NULL_POINTER);
    }
    SECTION("a bad cloth desc") {
        tc_cloth_desc d = cloth_desc();
        d.iterations = 0;
        tc_cloth* c = kSentinel;
        TC_CHECK_FAILS(create(ctx, q.pos, q.idx, nullptr, &c, &d), TC_ERROR_INVALID_ARGUMENT);
        CHECK(c == kSentinel);
        d = cloth_desc();
        d.struct_size = 8;
        TC_CHECK_FAILS(create(ctx, q.pos, q.idx, nullptr, &c, &d), TC_ERROR_STRUCT_SIZE);
        CHECK(c == kSentinel);
    }
    SECTION("the context still works after the failures") {
        tc_cloth* c = nullptr;
        TC_REQUIRE_OK(create(ctx, q.pos, q.idx, nullptr, &c));
        CHECK(vertex_count(c) == 4u);
    }
}
