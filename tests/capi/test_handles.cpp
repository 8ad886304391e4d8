// test_handles.cpp - every cloth function answers a NULL handle with
// TC_ERROR_NULL_POINTER and a handle that is not live (destroyed, never made,
// or an object of another type) with TC_ERROR_INVALID_HANDLE, without
// dereferencing it.
#include <functional>

#include "capi_test_util.h"

using namespace tct;

namespace {

struct ClothFn {
    const char* name;
    std::function<tc_status(tc_cloth*)> call;
};

// Every function taking a tc_cloth, with otherwise valid arguments (enough
// for the 4x4 grids used here). The knives miss the cloth.
std::vector<ClothFn> cloth_functions() {
    static std::vector<float> fbuf(4096, 0.0f);
    static std::vector<uint32_t> ubuf(4096, 0u);
    static const float knife[6] = {10.0f, 10.0f, 0.0f, 11.0f, 10.0f, 0.0f};
    static const float blade[3] = {0.0f, 0.0f, 0.1f};
    static const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    static const float ndc[4] = {-0.95f, -0.95f, -0.9f, -0.95f};
    static const float target[3] = {0.0f, 0.0f, 0.0f};
    static const float force[3] = {0.0f, 0.0f, 0.0f};
    static const float sphere[4] = {0.0f, -5.0f, 0.0f, 0.5f};
    static const tc_cloth_desc desc = cloth_desc();
    const uint32_t cap = 1024;
    return {
        {"tc_cloth_set_desc", [](tc_cloth* c) { return tc_cloth_set_desc(c, &desc); }},
        {"tc_cloth_step", [](tc_cloth* c) { return tc_cloth_step(c, 1.0f / 60.0f); }},
        {"tc_cloth_pin", [](tc_cloth* c) { return tc_cloth_pin(c, 0, target); }},
        {"tc_cloth_unpin", [](tc_cloth* c) { return tc_cloth_unpin(c, 0); }},
        {"tc_cloth_pull", [](tc_cloth* c) { return tc_cloth_pull(c, 0, force); }},
        {"tc_cloth_set_spheres", [](tc_cloth* c) { return tc_cloth_set_spheres(c, sphere, 1); }},
        {"tc_cloth_counts",
         [](tc_cloth* c) {
             uint32_t v, i;
             return tc_cloth_counts(c, &v, &i);
         }},
        {"tc_cloth_read_positions", [cap](tc_cloth* c) { return tc_cloth_read_positions(c, fbuf.data(), cap); }},
        {"tc_cloth_read_rest_positions",
         [cap](tc_cloth* c) { return tc_cloth_read_rest_positions(c, fbuf.data(), cap); }},
        {"tc_cloth_read_velocities", [cap](tc_cloth* c) { return tc_cloth_read_velocities(c, fbuf.data(), cap); }},
        {"tc_cloth_read_normals", [cap](tc_cloth* c) { return tc_cloth_read_normals(c, fbuf.data(), cap); }},
        {"tc_cloth_read_uvs", [cap](tc_cloth* c) { return tc_cloth_read_uvs(c, fbuf.data(), cap); }},
        {"tc_cloth_read_indices", [cap](tc_cloth* c) { return tc_cloth_read_indices(c, ubuf.data(), cap); }},
        {"tc_cloth_cut", [](tc_cloth* c) { return tc_cloth_cut(c, knife, 2, blade, nullptr); }},
        {"tc_cloth_cut_rest", [](tc_cloth* c) { return tc_cloth_cut_rest(c, knife, 2, blade, nullptr); }},
        {"tc_cloth_cut_screen", [](tc_cloth* c) { return tc_cloth_cut_screen(c, identity, ndc, 2, nullptr); }},
        {"tc_cloth_piece_count",
         [](tc_cloth* c) {
             uint32_t n;
             return tc_cloth_piece_count(c, &n);
         }},
        {"tc_cloth_read_piece_ids", [cap](tc_cloth* c) { return tc_cloth_read_piece_ids(c, ubuf.data(), cap); }},
        {"tc_cloth_read_new_pieces",
         [cap](tc_cloth* c) {
             uint32_t n;
             return tc_cloth_read_new_pieces(c, ubuf.data(), cap, &n);
         }},
    };
}

}  // namespace

TEST_CASE("every cloth function rejects NULL, destroyed and never-made handles", "[handles]") {
    Context ctx;
    tc_cloth* live = make_grid(ctx, 4, 4);
    tc_cloth* dead = make_grid(ctx, 4, 4);
    tc_cloth_destroy(dead);
    struct {
        uint64_t words[32];
    } local{};  // never made: the address of a local struct
    tc_cloth* never = reinterpret_cast<tc_cloth*>(&local);

    for (const ClothFn& f : cloth_functions()) {
        INFO(f.name);
        TC_CHECK_FAILS(f.call(nullptr), TC_ERROR_NULL_POINTER);
        CHECK(mentions(last_error(), "cloth"));
        TC_CHECK_FAILS(f.call(dead), TC_ERROR_INVALID_HANDLE);
        CHECK(mentions(last_error(), "cloth"));
        TC_CHECK_FAILS(f.call(never), TC_ERROR_INVALID_HANDLE);
        // The same call on a live cloth succeeds: the handle was the only problem.
        TC_CHECK_OK(f.call(live));
    }
    for (uint64_t w : local.words) CHECK(w == 0u);  // never written through
}

TEST_CASE("tc_cloth_destroy ignores NULL and handles that are not live", "[handles]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 2, 2);
    tc_cloth_destroy(nullptr);
    tc_cloth_destroy(c);
    tc_cloth_destroy(c);  // twice
    uint64_t local[32] = {};
    tc_cloth_destroy(reinterpret_cast<tc_cloth*>(local));
    for (uint64_t w : local) CHECK(w == 0u);
    // the context still makes cloths
    tc_cloth* d = make_grid(ctx, 2, 2);
    CHECK(vertex_count(d) == 9u);
}

TEST_CASE("context arguments of the creation functions", "[handles]") {
    Context ctx;
    tc_cloth* const sentinel = reinterpret_cast<tc_cloth*>(uintptr_t(0x5e18));
    const tc_grid_desc g = grid_desc(2, 2);
    QuadMesh q;
    uint64_t local[32] = {};
    tc_context* never = reinterpret_cast<tc_context*>(local);
    tc_context* dead = nullptr;
    const tc_context_desc cd = test_context_desc();
    TC_REQUIRE_OK(tc_context_create(&cd, &dead));
    tc_context_destroy(dead);
    for (tc_context* bad : {never, dead}) {
        tc_cloth* out = sentinel;
        TC_CHECK_FAILS(tc_cloth_create_grid(bad, nullptr, &g, &out), TC_ERROR_INVALID_HANDLE);
        CHECK(out == sentinel);
        TC_CHECK_FAILS(tc_cloth_create_mesh(bad, nullptr, q.pos.data(), 4, q.idx.data(), 6, nullptr, &out),
                       TC_ERROR_INVALID_HANDLE);
        CHECK(out == sentinel);
        tc_backend b = -1;
        TC_CHECK_FAILS(tc_context_backend(bad, &b), TC_ERROR_INVALID_HANDLE);
        char name[64];
        TC_CHECK_FAILS(tc_context_device_name(bad, name, sizeof name), TC_ERROR_INVALID_HANDLE);
    }
    tc_cloth* out = sentinel;
    TC_CHECK_FAILS(tc_cloth_create_grid(nullptr, nullptr, &g, &out), TC_ERROR_NULL_POINTER);
    CHECK(out == sentinel);
    TC_CHECK_FAILS(tc_cloth_create_mesh(nullptr, nullptr, q.pos.data(), 4, q.idx.data(), 6, nullptr, &out),
                   TC_ERROR_NULL_POINTER);
    CHECK(out == sentinel);
    tc_context_destroy(never);  // ignored
    for (uint64_t w : local) CHECK(w == 0u);
}

// A new cloth may take a destroyed one's slot (or, were handles addresses, its
// memory): the stale handle must still be refused, not name the new cloth.
TEST_CASE("a destroyed handle stays invalid after new cloths are made", "[handles]") {
    Context ctx;
    std::vector<tc_cloth*> dead;
    for (int k = 0; k < 8; ++k) {
        tc_cloth* c = make_grid(ctx, 2, 2);
        dead.push_back(c);
        tc_cloth_destroy(c);
    }
    std::vector<tc_cloth*> alive;
    for (int k = 0; k < 8; ++k) alive.push_back(make_grid(ctx, 2, 2));
    for (tc_cloth* d : dead) {
        uint32_t v = 0;
        INFO("stale handle " << static_cast<const void*>(d) << " reused: "
                             << (std::find(alive.begin(), alive.end(), d) != alive.end()));
        TC_CHECK_FAILS(tc_cloth_counts(d, &v, nullptr), TC_ERROR_INVALID_HANDLE);
    }
}

// A handle of one kind passed where the other is expected is not live for
// that kind (the first context and the first cloth of a process must not
// share a value). Run alone it sees those first handles:
//   capi_tests "a handle of one kind is not accepted as the other"
TEST_CASE("a handle of one kind is not accepted as the other", "[handles]") {
    Context ctx;
    std::vector<tc_cloth*> cloths;
    for (int k = 0; k < 4; ++k) cloths.push_back(make_grid(ctx, 2, 2));
    std::vector<tc_context*> contexts;
    const tc_context_desc cd = test_context_desc();
    for (int k = 0; k < 4; ++k) {
        tc_context* c = nullptr;
        TC_REQUIRE_OK(tc_context_create(&cd, &c));
        contexts.push_back(c);
    }
    contexts.push_back(ctx.get());
    for (tc_context* c : contexts) {
        INFO("context handle " << static_cast<const void*>(c));
        for (tc_cloth* cl : cloths) CHECK(static_cast<const void*>(c) != static_cast<const void*>(cl));
        uint32_t v = 0;
        TC_CHECK_FAILS(tc_cloth_counts(reinterpret_cast<const tc_cloth*>(c), &v, nullptr), TC_ERROR_INVALID_HANDLE);
        TC_CHECK_FAILS(tc_cloth_step(reinterpret_cast<tc_cloth*>(c), 0.01f), TC_ERROR_INVALID_HANDLE);
    }
    for (tc_cloth* cl : cloths) {
        INFO("cloth handle " << static_cast<const void*>(cl));
        tc_backend b = -1;
        TC_CHECK_FAILS(tc_context_backend(reinterpret_cast<const tc_context*>(cl), &b), TC_ERROR_INVALID_HANDLE);
        char name[64];
        TC_CHECK_FAILS(tc_context_device_name(reinterpret_cast<const tc_context*>(cl), name, sizeof name),
                       TC_ERROR_INVALID_HANDLE);
        tc_cloth* out = reinterpret_cast<tc_cloth*>(uintptr_t(0x5e18));
        const tc_grid_desc g = grid_desc(2, 2);
        TC_CHECK_FAILS(tc_cloth_create_grid(reinterpret_cast<tc_context*>(cl), nullptr, &g, &out),
                       TC_ERROR_INVALID_HANDLE);
    }
    // destroying through the wrong kind destroys nothing
    for (tc_context* c : contexts) tc_cloth_destroy(reinterpret_cast<tc_cloth*>(c));
    for (tc_cloth* cl : cloths) tc_context_destroy(reinterpret_cast<tc_context*>(cl));
    for (tc_cloth* cl : cloths) {
        uint32_t v = 0;
        INFO("cloth handle " << static_cast<const void*>(cl));
        TC_CHECK_OK(tc_cloth_counts(cl, &v, nullptr));
    }
    for (tc_context* c : contexts) {
        tc_backend b = -1;
        TC_CHECK_OK(tc_context_backend(c, &b));
    }
    for (size_t k = 0; k + 1 < contexts.size(); ++k) tc_context_destroy(contexts[k]);
}
