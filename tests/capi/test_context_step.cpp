// test_context_step.cpp - tc_context_step and tc_cloth_last_step_status:
// every cloth of a context stepped in one call ends as tc_cloth_step leaves
// it, to the bit, while cloths are cut, added and destroyed between frames;
// a bad dt changes nothing; a cloth that diverges is put back and named,
// and the others step; dead and null handles are refused.
// tc_context_step_cloths: the listed cloths step as tc_cloth_step steps
// them and the others stay to the bit as they were; a bad list steps none.
#include <functional>

#include "capi_test_util.h"

using namespace tct;

namespace {

const float kUp[3] = {0.0f, 0.0f, 0.2f};  // a blade through the XY-plane grids

// Both contexts get the same cloths; a gets stepped by tc_context_step.
struct Twin {
    Context a, b;
    std::vector<tc_cloth*> in_a, in_b;
    void add(uint32_t res_u, uint32_t res_v, const tc_cloth_desc* d = nullptr) {
        in_a.push_back(make_grid(a, res_u, res_v, d));
        in_b.push_back(make_grid(b, res_u, res_v, d));
    }
    // Pins cloth i's top-left vertex (a grid of res_u quads a row) in both contexts.
    void pin_top_left(size_t i, uint32_t res_u) {
        const float corner[3] = {0.0f, 1.0f, 0.0f};  // where the grids' top-left vertex rests
        const uint32_t top_left = vertex_count(in_a[i]) - res_u - 1;
        TC_REQUIRE_OK(tc_cloth_pin(in_a[i], top_left, corner));
        TC_REQUIRE_OK(tc_cloth_pin(in_b[i], top_left, corner));
    }
    void both(const std::function<void(tc_cloth*)>& f) {
        for (tc_cloth* c : in_a) f(c);
        for (tc_cloth* c : in_b) f(c);
    }
};

}  // namespace

TEST_CASE("tc_context_step steps every cloth as tc_cloth_step does", "[context_step]") {
    Twin t;
    tc_cloth_desc torn = cloth_desc();
    torn.tear_strain = 1.1f;
    for (uint32_t k = 0; k < 6; ++k) t.add(6 + 3 * k, 5 + k, k == 2 ? &torn : nullptr);
    for (size_t i = 0; i < t.in_a.size(); ++i) t.pin_top_left(i, 6 + 3 * uint32_t(i));
    const float pull[3] = {0.0f, -300.0f, 0.0f};
    TC_REQUIRE_OK(tc_cloth_pull(t.in_a[2], 0, pull));
    TC_REQUIRE_OK(tc_cloth_pull(t.in_b[2], 0, pull));
    for (int f = 0; f < 30; ++f) {
        INFO("frame " << f);
        if (f == 5) {  // a cut between frames
            const float knife[6] = {-0.1f, 0.5f, 0.0f, 1.1f, 0.45f, 0.0f};
            TC_REQUIRE_OK(tc_cloth_cut_rest(t.in_a[1], knife, 2, kUp, nullptr));
            TC_REQUIRE_OK(tc_cloth_cut_rest(t.in_b[1], knife, 2, kUp, nullptr));
        }
        if (f == 10) {  // one destroyed, one made
            tc_cloth_destroy(t.in_a[3]);
            tc_cloth_destroy(t.in_b[3]);
            t.in_a.erase(t.in_a.begin() + 3);
            t.in_b.erase(t.in_b.begin() + 3);
            t.add(9, 9);
        }
        TC_REQUIRE_OK(tc_context_step(t.a, 1.0f / 60.0f));
        for (tc_cloth* c : t.in_b) TC_REQUIRE_OK(tc_cloth_step(c, 1.0f / 60.0f));
        for (size_t i = 0; i < t.in_a.size(); ++i) {
            INFO("cloth " << i);
            check_same(snapshot(t.in_a[i]), snapshot(t.in_b[i]));
            tc_status s = TC_ERROR_INTERNAL;
            TC_REQUIRE_OK(tc_cloth_last_step_status(t.in_a[i], &s));
            CHECK(St{s} == St{TC_OK});
        }
    }
    tc_cloth_events e{};
    e.struct_size = sizeof e;
    TC_REQUIRE_OK(tc_cloth_read_events(t.in_a[2], &e));
    CHECK(e.tears > 0);  // the pulled cloth tore inside the batch's steps, as alone
}

TEST_CASE("tc_context_step with a bad dt changes no cloth", "[context_step]") {
    Context ctx;
    tc_cloth* a = make_grid(ctx, 4, 4);
    tc_cloth* b = make_grid(ctx, 5, 3);
    step(a, 2);
    step(b, 2);
    for (float dt : {0.0f, -0.01f, 1.5f, 1e-9f}) {
        INFO("dt " << dt);
        const Snapshot sb = snapshot(b);
        TC_CHECK_FAILS_UNCHANGED(a, tc_context_step(ctx, dt), TC_ERROR_INVALID_ARGUMENT);
        check_same(sb, snapshot(b));
    }
    for (float dt : {kNaN, kInf}) TC_CHECK_FAILS_UNCHANGED(a, tc_context_step(ctx, dt), TC_ERROR_NON_FINITE);
    TC_CHECK_OK(tc_context_step(ctx, 1.0f));
}

TEST_CASE("tc_context_step puts back a cloth that diverges and steps the others", "[context_step]") {
    Context ctx;
    tc_cloth_desc wild = cloth_desc();
    wild.max_speed = 0.01f;  // one step of gravity passes it
    std::vector<tc_cloth*> cloths;
    for (int k = 0; k < 6; ++k) cloths.push_back(make_grid(ctx, 6, 6, k == 4 ? &wild : nullptr));
    std::vector<Snapshot> before;
    for (tc_cloth* c : cloths) before.push_back(snapshot(c));
    TC_CHECK_FAILS(tc_context_step(ctx, 1.0f / 60.0f), TC_ERROR_DIVERGED);
    CHECK(mentions(last_error(), "1 of 6"));
    CHECK(mentions(last_error(), "cloth 4"));
    for (size_t i = 0; i < cloths.size(); ++i) {
        INFO("cloth " << i);
        tc_status s = TC_OK;
        TC_REQUIRE_OK(tc_cloth_last_step_status(cloths[i], &s));
        if (i == 4) {
            CHECK(St{s} == St{TC_ERROR_DIVERGED});
            check_same(before[i], snapshot(cloths[i]));
        } else {
            CHECK(St{s} == St{TC_OK});
            CHECK(max_abs_diff(positions(cloths[i]), before[i].x) > 1e-4);  // it fell
        }
    }
    wild.max_speed = 1000.0f;
    TC_REQUIRE_OK(tc_cloth_set_desc(cloths[4], &wild));
    TC_CHECK_OK(tc_context_step(ctx, 1.0f / 60.0f));
    tc_status s = TC_ERROR_INTERNAL;
    TC_REQUIRE_OK(tc_cloth_last_step_status(cloths[4], &s));
    CHECK(St{s} == St{TC_OK});
}

TEST_CASE("tc_cloth_step records its status too", "[context_step]") {
    Context ctx;
    tc_cloth_desc wild = cloth_desc();
    wild.max_speed = 0.01f;
    tc_cloth* c = make_grid(ctx, 4, 4, &wild);
    tc_status s = TC_ERROR_INTERNAL;
    TC_REQUIRE_OK(tc_cloth_last_step_status(c, &s));
    CHECK(St{s} == St{TC_OK});  // before any step
    TC_CHECK_FAILS(tc_cloth_step(c, 1.0f / 60.0f), TC_ERROR_DIVERGED);
    TC_REQUIRE_OK(tc_cloth_last_step_status(c, &s));
    CHECK(St{s} == St{TC_ERROR_DIVERGED});
    TC_CHECK_FAILS(tc_cloth_step(c, -1.0f), TC_ERROR_INVALID_ARGUMENT);  // refused: not a step
    TC_REQUIRE_OK(tc_cloth_last_step_status(c, &s));
    CHECK(St{s} == St{TC_ERROR_DIVERGED});
}

TEST_CASE("tc_context_step and tc_cloth_last_step_status check their handles", "[context_step]") {
    TC_CHECK_FAILS(tc_context_step(nullptr, 0.01f), TC_ERROR_NULL_POINTER);
    tc_context* dead = nullptr;
    {
        const tc_context_desc d = test_context_desc();
        TC_REQUIRE_OK(tc_context_create(&d, &dead));
    }
    TC_CHECK_OK(tc_context_step(dead, 0.01f));  // no cloths: nothing to do
    tc_cloth* c = make_grid(dead, 3, 3);
    tc_context_destroy(dead);
    TC_CHECK_FAILS(tc_context_step(dead, 0.01f), TC_ERROR_INVALID_HANDLE);
    tc_status s;
    TC_CHECK_FAILS(tc_cloth_last_step_status(c, &s), TC_ERROR_INVALID_HANDLE);
    TC_CHECK_FAILS(tc_cloth_last_step_status(nullptr, &s), TC_ERROR_NULL_POINTER);
    Context ctx;
    tc_cloth* live = make_grid(ctx, 3, 3);
    TC_CHECK_FAILS(tc_cloth_last_step_status(live, nullptr), TC_ERROR_NULL_POINTER);
}

TEST_CASE("tc_context_step_cloths steps the listed cloths and leaves the others", "[context_step]") {
    Twin t;
    tc_cloth_desc torn = cloth_desc();
    torn.tear_strain = 1.1f;
    for (uint32_t k = 0; k < 6; ++k) t.add(5 + 2 * k, 6 + k, k == 3 ? &torn : nullptr);
    const float pull[3] = {0.0f, -300.0f, 0.0f};
    TC_REQUIRE_OK(tc_cloth_pull(t.in_a[3], 0, pull));
    TC_REQUIRE_OK(tc_cloth_pull(t.in_b[3], 0, pull));
    for (size_t i = 0; i < t.in_a.size(); ++i) t.pin_top_left(i, 5 + 2 * uint32_t(i));
    std::vector<int> steps(t.in_a.size(), 0);
    for (int f = 0; f < 24; ++f) {
        INFO("frame " << f);
        if (f == 7) {
            const float knife[6] = {-0.1f, 0.4f, 0.0f, 1.1f, 0.55f, 0.0f};
            TC_REQUIRE_OK(tc_cloth_cut_rest(t.in_a[2], knife, 2, kUp, nullptr));
            TC_REQUIRE_OK(tc_cloth_cut_rest(t.in_b[2], knife, 2, kUp, nullptr));
        }
        // a different few each frame (one, some, all), listed in a shuffled order
        std::vector<tc_cloth*> list_a;
        std::vector<size_t> listed;
        for (size_t i = 0; i < t.in_a.size(); ++i)
            if ((i * 7 + size_t(f) * 3) % 5 < size_t(1 + f % 4)) listed.push_back(i);
        if (f % 2) std::reverse(listed.begin(), listed.end());
        for (size_t i : listed) list_a.push_back(t.in_a[i]);
        std::vector<Snapshot> before;
        for (tc_cloth* c : t.in_a) before.push_back(snapshot(c));
        TC_REQUIRE_OK(tc_context_step_cloths(t.a, list_a.data(), uint32_t(list_a.size()), 1.0f / 60.0f));
        for (size_t i : listed) {
            TC_REQUIRE_OK(tc_cloth_step(t.in_b[i], 1.0f / 60.0f));
            ++steps[i];
        }
        for (size_t i = 0; i < t.in_a.size(); ++i) {
            INFO("cloth " << i << ", listed " << (std::find(listed.begin(), listed.end(), i) != listed.end()));
            check_same(snapshot(t.in_a[i]), snapshot(t.in_b[i]));
            if (std::find(listed.begin(), listed.end(), i) == listed.end()) check_same(before[i], snapshot(t.in_a[i]));
        }
    }
    for (size_t i = 0; i < steps.size(); ++i) {
        INFO("cloth " << i);
        CHECK(steps[i] > 3);
        CHECK(steps[i] < 24);  // every cloth sat out some frames
    }
    tc_cloth_events e{};
    e.struct_size = sizeof e;
    TC_REQUIRE_OK(tc_cloth_read_events(t.in_a[3], &e));
    CHECK(e.tears > 0);
}

TEST_CASE("tc_context_step_cloths refuses a bad list and steps none", "[context_step]") {
    Context ctx, other;
    std::vector<tc_cloth*> cloths;
    for (int k = 0; k < 4; ++k) cloths.push_back(make_grid(ctx, 4 + k, 4));
    tc_cloth* foreign = make_grid(other, 4, 4);
    tc_cloth* dead = make_grid(ctx, 3, 3);
    tc_cloth_destroy(dead);
    for (tc_cloth* c : cloths) step(c, 2);
    std::vector<Snapshot> before;
    for (tc_cloth* c : cloths) before.push_back(snapshot(c));
    auto none_stepped = [&] {
        for (size_t i = 0; i < cloths.size(); ++i) {
            INFO("cloth " << i);
            check_same(before[i], snapshot(cloths[i]));
        }
    };
    const float dt = 1.0f / 60.0f;
    {
        tc_cloth* list[3] = {cloths[0], dead, cloths[1]};
        TC_CHECK_FAILS(tc_context_step_cloths(ctx, list, 3, dt), TC_ERROR_INVALID_HANDLE);
        CHECK(mentions(last_error(), "cloths[1]"));
        none_stepped();
    }
    {
        tc_cloth* list[3] = {cloths[0], cloths[1], foreign};
        TC_CHECK_FAILS(tc_context_step_cloths(ctx, list, 3, dt), TC_ERROR_INVALID_HANDLE);
        CHECK(mentions(last_error(), "another context"));
        none_stepped();
    }
    {
        tc_cloth* list[3] = {cloths[2], nullptr, cloths[1]};
        TC_CHECK_FAILS(tc_context_step_cloths(ctx, list, 3, dt), TC_ERROR_NULL_POINTER);
        none_stepped();
    }
    {
        tc_cloth* list[4] = {cloths[3], cloths[1], cloths[2], cloths[1]};
        TC_CHECK_FAILS(tc_context_step_cloths(ctx, list, 4, dt), TC_ERROR_INVALID_ARGUMENT);
        CHECK(mentions(last_error(), "cloths[1] and cloths[3]"));
        none_stepped();
    }
    TC_CHECK_FAILS(tc_context_step_cloths(ctx, nullptr, 2, dt), TC_ERROR_NULL_POINTER);
    TC_CHECK_FAILS(tc_context_step_cloths(ctx, cloths.data(), 4, -dt), TC_ERROR_INVALID_ARGUMENT);
    TC_CHECK_FAILS(tc_context_step_cloths(ctx, cloths.data(), 4, kNaN), TC_ERROR_NON_FINITE);
    TC_CHECK_FAILS(tc_context_step_cloths(nullptr, cloths.data(), 4, dt), TC_ERROR_NULL_POINTER);
    none_stepped();
    TC_CHECK_OK(tc_context_step_cloths(ctx, nullptr, 0, dt));  // an empty list: nothing to do
    none_stepped();
    // the same cloths, listed well, step
    TC_CHECK_OK(tc_context_step_cloths(ctx, cloths.data(), 4, dt));
    for (size_t i = 0; i < cloths.size(); ++i) CHECK(max_abs_diff(positions(cloths[i]), before[i].x) > 1e-5);
}

TEST_CASE("tc_context_step_cloths names a failure by its place in the list", "[context_step]") {
    Context ctx;
    tc_cloth_desc wild = cloth_desc();
    wild.max_speed = 0.01f;
    std::vector<tc_cloth*> cloths;
    for (int k = 0; k < 5; ++k) cloths.push_back(make_grid(ctx, 5, 5, k == 0 ? &wild : nullptr));
    tc_cloth* list[3] = {cloths[3], cloths[0], cloths[4]};
    const Snapshot wild_before = snapshot(cloths[0]), idle_before = snapshot(cloths[1]);
    TC_CHECK_FAILS(tc_context_step_cloths(ctx, list, 3, 1.0f / 60.0f), TC_ERROR_DIVERGED);
    CHECK(mentions(last_error(), "tc_context_step_cloths: 1 of 3"));
    CHECK(mentions(last_error(), "cloth 1 in the list"));
    check_same(wild_before, snapshot(cloths[0]));
    check_same(idle_before, snapshot(cloths[1]));
    tc_status s = TC_OK;
    TC_REQUIRE_OK(tc_cloth_last_step_status(cloths[0], &s));
    CHECK(St{s} == St{TC_ERROR_DIVERGED});
    TC_REQUIRE_OK(tc_cloth_last_step_status(cloths[3], &s));
    CHECK(St{s} == St{TC_OK});
}
