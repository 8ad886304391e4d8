// test_out_of_memory.cpp - every call is all or nothing when memory runs out.
// An allocation fault (core/memory.h) is set to strike at the k-th allocation
// of a call, for k = 0, 1, 2, ... until the call gets through. Each failure
// must report Status::out_of_memory (TC_ERROR_OUT_OF_MEMORY at the C API)
// and leave the cloth bit for bit as it was, counters included; the call
// that finally succeeds, and the step after it, must give exactly what the
// same calls give on a cloth that never failed (so no hidden state, such as
// crack tips or the tear budget, was left behind by a failure).
#include <cstring>
#include <functional>

#include "core/error.h"
#include "core/memory.h"
#include "remesh_support.h"
#include "tearcloth.h"

using namespace tct;

namespace {

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expect_same_state(tc::Cloth& a, tc::Cloth& b, const std::string& where) {
    const tc::ClothSnapshot s = a.snapshot(), t = b.snapshot();
#define TC_SAME(field) EXPECT_TRUE(same_bytes(s.field, t.field)) << where << ": " #field " differs"
    TC_SAME(x);
    TC_SAME(v);
    TC_SAME(rest);
    TC_SAME(uv);
    TC_SAME(faces);
    TC_SAME(pinned);
    TC_SAME(pin_target);
    TC_SAME(force);
    TC_SAME(edges);
    TC_SAME(edge_faces);
    TC_SAME(face_edges);
    TC_SAME(mass);
    TC_SAME(temperature);
    TC_SAME(shrink);
    TC_SAME(tether_anchor);
    TC_SAME(tether_length);
#undef TC_SAME
    EXPECT_EQ(a.tears(), b.tears()) << where;
    EXPECT_EQ(a.melts(), b.melts()) << where;
    EXPECT_EQ(a.cuts(), b.cuts()) << where;
    EXPECT_EQ(a.faces_cut_total(), b.faces_cut_total()) << where;
}

struct FaultCleared {
    ~FaultCleared() { tc::set_allocation_fault(-1); }
};

// Runs op on a cloth from make() with the fault at every allocation in turn
// (see the file comment); returns how many times op failed.
int sweep_allocation_faults(const std::string& what, const std::function<std::unique_ptr<tc::Cloth>()>& make,
                            const std::function<void(tc::Cloth&)>& op) {
    FaultCleared cleared;
    auto want = make();
    op(*want);
    want->step(1.0f / 60.0f);
    auto c = make();
    auto before = make();  // c's state before op, to compare with after each failure
    int failures = 0;
    for (long long k = 0;; ++k) {
        bool failed = false;
        tc::set_allocation_fault(k);
        try {
            op(*c);
        } catch (const tc::Error& e) {
            tc::set_allocation_fault(-1);
            EXPECT_EQ(e.status(), tc::Status::out_of_memory) << what << ", fault at allocation " << k << ": " << e.what();
            failed = true;
        }
        tc::set_allocation_fault(-1);
        if (!failed) break;
        ++failures;
        expect_same_state(*c, *before, what + ", fault at allocation " + std::to_string(k));
        if (::testing::Test::HasFailure() || k > 100000) break;
    }
    c->step(1.0f / 60.0f);
    expect_same_state(*c, *want, what + ", after the call got through and one more step");
    return failures;
}

// A jittered strip, its left edge pinned, its right edge pulled out 4 mm a
// frame (as Tear.StripPulledApartTearsAcrossThePull).
struct Strip {
    static constexpr uint32_t nu = 24, nv = 8;
    tc::HostMesh mesh = grid_mesh(nu, nv, 0.2f, 4, 1.0f, 0.4f);
    tc::SolverParams params() const {
        tc::SolverParams sp;
        sp.gravity = vec3{0, 0, 0};
        sp.tear_strain = 1.25f;
        sp.tear_per_step = 4;  // a step tears on after its first tear: faults after a commit
        sp.tear_speed = 100.0f;
        return sp;
    }
    void pins(tc::Cloth& c, int k) const {
        for (uint32_t j = 0; j <= nv; ++j) {
            const uint32_t l = j * (nu + 1), r = l + nu;
            c.pin(l, mesh.positions[l]);
            c.pin(r, mesh.positions[r] + vec3{0.004f * float(k + 1), 0, 0});
        }
    }
    void frame(tc::Cloth& c, int k) const {
        pins(c, k);
        c.step(1.0f / 60.0f);
    }
    // The frame of the strip's first tear (-1: none in 400 frames).
    int first_tear(tc::Backend& be) const {
        auto c = be.create_cloth(mesh, params(), tc::CutParams{});
        for (int k = 0; k < 400; ++k) {
            frame(*c, k);
            if (c->tears() > 0) return k;
        }
        return -1;
    }
    // A strip whose next step is that of its first tear.
    std::unique_ptr<tc::Cloth> about_to_tear(tc::Backend& be, int first) const {
        auto c = be.create_cloth(mesh, params(), tc::CutParams{});
        for (int k = 0; k < first; ++k) frame(*c, k);
        pins(*c, first);
        return c;
    }
};

}  // namespace

TEST(OutOfMemory, CreationFailsCleanlyAtEveryAllocation) {
    FaultCleared cleared;
    auto be = backend_under_test();
    const tc::HostMesh m = grid_mesh(16, 16, 0.2f, 3);
    be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});  // the backend's own work space, once
    const size_t bytes0 = be->stats().bytes_in_use;
    int failures = 0;
    for (long long k = 0;; ++k) {
        tc::set_allocation_fault(k);
        try {
            auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
            tc::set_allocation_fault(-1);
            EXPECT_EQ(c->face_count(), m.faces.size() / 3);
            break;
        } catch (const tc::Error& e) {
            tc::set_allocation_fault(-1);
            ASSERT_EQ(e.status(), tc::Status::out_of_memory) << e.what();
            ++failures;
        }
        ASSERT_EQ(be->stats().bytes_in_use, bytes0) << "a creation that failed at allocation " << k << " kept memory";
        ASSERT_LT(k, 100000);
    }
    EXPECT_GT(failures, 10);
    EXPECT_EQ(be->stats().bytes_in_use, bytes0);
}

TEST(OutOfMemory, ACutAndAStrokeOnFromItsTipAreAllOrNothing) {
    auto be = backend_under_test();
    const tc::HostMesh m = grid_mesh(16, 16, 0.2f, 3);
    auto make = [&] {
        auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
        const vec3 first[2] = {vec3{-0.1f, 0.52f, 0}, vec3{0.43f, 0.52f, 0}};
        c->cut(tc::knife_from_blade(first, 2, vec3{0, 0, 0.1f}), true);  // a crack ending inside
        return c;
    };
    int cut_faces = 0;
    const int failures = sweep_allocation_faults("a stroke on from a crack tip", make, [&](tc::Cloth& c) {
        const vec3 on[2] = {vec3{0.43f, 0.52f, 0}, vec3{1.1f, 0.61f, 0}};
        cut_faces = int(c.cut(tc::knife_from_blade(on, 2, vec3{0, 0, 0.1f}), true));
    });
    EXPECT_GT(cut_faces, 0);
    EXPECT_GT(failures, 20);
    auto c = make();
    const vec3 on[2] = {vec3{0.43f, 0.52f, 0}, vec3{1.1f, 0.61f, 0}};
    c->cut(tc::knife_from_blade(on, 2, vec3{0, 0, 0.1f}), true);
    EXPECT_EQ(c->pieces(nullptr), 2u) << "the stroke went on from the tip and separated the grid";
}

TEST(OutOfMemory, AStepThatTearsIsAllOrNothing) {
    auto be = backend_under_test();
    const Strip strip;
    // the frame of the first tear
    const int first_tear = strip.first_tear(*be);
    ASSERT_GE(first_tear, 0) << "the strip never tore";
    auto make = [&] { return strip.about_to_tear(*be, first_tear); };
    uint32_t tears = 0;
    const int failures = sweep_allocation_faults("a step that tears", make, [&](tc::Cloth& c) {
        c.step(1.0f / 60.0f);
        tears = c.tears();
    });
    EXPECT_GT(tears, 1u) << "the step should tear more than once";
    EXPECT_GT(failures, 20);
}

// Many cloths stepped at once (Backend::step_cloths), the strip's tearing
// step among them: wherever memory runs out (the first allocations one by
// one, then a sample), each cloth whose step reports
// out_of_memory is as it was, each that reports ok is as its own step leaves
// it, and the batch that gets through gives every cloth its own step's result.
TEST(OutOfMemory, ABatchOfClothsIsAllOrNothingForEachCloth) {
    FaultCleared cleared;
    auto be = backend_under_test();
    const Strip strip;
    const int first_tear = strip.first_tear(*be);
    ASSERT_GE(first_tear, 0) << "the strip never tore";
    const tc::HostMesh small = grid_mesh(5, 4, 0.1f, 7);
    // cloth 2 is the strip about to tear, the others small grids pinned at a corner
    auto make = [&](size_t i) {
        if (i == 2) return strip.about_to_tear(*be, first_tear);
        auto c = be->create_cloth(small, tc::SolverParams{}, tc::CutParams{});
        c->pin(0, small.positions[0]);
        for (int k = 0; k < 2; ++k) c->step(1.0f / 60.0f);
        return c;
    };
    const size_t n = 5;
    auto make_all = [&] {
        std::vector<std::unique_ptr<tc::Cloth>> v;
        for (size_t i = 0; i < n; ++i) v.push_back(make(i));
        return v;
    };
    auto want = make_all();  // each stepped alone, no fault
    for (auto& c : want) c->step(1.0f / 60.0f);
    const auto before = make_all();  // what a fresh set is, to compare a refused cloth with
    int failures = 0;
    // every allocation of the first 32, then a third further each time (a tearing
    // step allocates thousands, and each try makes the cloths again)
    long long last_k = 0;
    for (long long k = 0;; k = k < 32 ? k + 1 : k + k / 3) {
        last_k = k;
        auto c = make_all();
        std::vector<tc::Cloth*> list;
        for (auto& p : c) list.push_back(p.get());
        std::vector<tc::StepOutcome> out(n);
        tc::set_allocation_fault(k);
        be->step_cloths(list.data(), uint32_t(n), 1.0f / 60.0f, out.data());
        tc::set_allocation_fault(-1);
        bool all_ok = true;
        for (size_t i = 0; i < n; ++i) {
            const std::string where = "fault at allocation " + std::to_string(k) + ", cloth " + std::to_string(i);
            if (out[i].status == tc::Status::ok) {
                expect_same_state(*c[i], *want[i], where + " (stepped)");
                continue;
            }
            all_ok = false;
            EXPECT_EQ(out[i].status, tc::Status::out_of_memory) << where << ": " << out[i].message;
            expect_same_state(*c[i], *before[i], where + " (refused)");
        }
        if (all_ok) break;
        ++failures;
        if (::testing::Test::HasFailure() || k > 100000) break;
    }
    std::printf("%d tries refused somewhere, the last fault at allocation %lld\n", failures, last_k);
    EXPECT_GT(want[2]->tears(), 0u) << "the strip's step should tear";
    EXPECT_GT(failures, 32);
}

TEST(OutOfMemory, AStepThatHeatsShrinksAndMeltsIsAllOrNothing) {
    auto be = backend_under_test();
    tc::SolverParams p;
    p.heat_diffusivity = 1e-3f;
    p.heat_cooling = 0.1f;
    p.shrink_temperature = 150;
    p.melt_temperature = 250;
    p.shrink_max = 0.2f;
    const tc::HostMesh m = grid_mesh(20, 20, 0.2f, 11);
    auto make = [&] {
        auto c = be->create_cloth(m, p, tc::CutParams{});
        c->pin(20 * 21, m.positions[20 * 21]);
        c->step(1.0f / 60.0f);  // cool: builds the tethers
        std::vector<float> t(c->vertex_count());
        for (size_t i = 0; i < t.size(); ++i)  // hot in the middle: a ring shrinks, the disc melts
            t[i] = 250.0f + 1000.0f * float(0.2 - std::hypot(m.positions[i].x - 0.5, m.positions[i].y - 0.5));
        c->set_temperatures(t.data());
        return c;
    };
    uint32_t melts = 0;
    const int failures = sweep_allocation_faults("a step that melts", make, [&](tc::Cloth& c) {
        c.step(1.0f / 60.0f);
        melts = c.melts();
    });
    EXPECT_EQ(melts, 1u);
    EXPECT_GT(failures, 20);
}

// The same through the C API: the status, and the buffers the host reads.
TEST(OutOfMemory, TheCApiReportsItAndChangesNothing) {
    FaultCleared cleared;
    tc_context_desc cd;
    tc_context_desc_init(&cd, sizeof cd);
    const char* b = std::getenv("TC_TEST_BACKEND");
    cd.backend = b && std::string(b) == "cuda" ? TC_BACKEND_CUDA : TC_BACKEND_CPU;
    tc_context* ctx = nullptr;
    ASSERT_EQ(tc_context_create(&cd, &ctx), TC_OK);
    tc_cloth_desc desc;
    tc_cloth_desc_init(&desc, sizeof desc);
    desc.tear_strain = 1.1f;
    tc_grid_desc grid;
    tc_grid_desc_init(&grid, sizeof grid);
    grid.res_u = grid.res_v = 12;
    tc_cloth* cloth = nullptr;
    tc::set_allocation_fault(3);
    EXPECT_EQ(tc_cloth_create_grid(ctx, &desc, &grid, &cloth), TC_ERROR_OUT_OF_MEMORY);
    tc::set_allocation_fault(-1);
    EXPECT_EQ(cloth, nullptr);
    ASSERT_EQ(tc_cloth_create_grid(ctx, &desc, &grid, &cloth), TC_OK);
    const float corner[3] = {0, 1, 0};
    ASSERT_EQ(tc_cloth_pin(cloth, 12 * 13, corner), TC_OK);
    const float pull[3] = {0, -40, 0};
    ASSERT_EQ(tc_cloth_pull(cloth, 6, pull), TC_OK);
    for (int k = 0; k < 5; ++k) ASSERT_EQ(tc_cloth_step(cloth, 1.0f / 60.0f), TC_OK);
    uint32_t V = 0, V1 = 0;
    ASSERT_EQ(tc_cloth_counts(cloth, &V, nullptr), TC_OK);
    std::vector<float> x0(3 * V), x1(3 * V);
    ASSERT_EQ(tc_cloth_read_positions(cloth, x0.data(), V), TC_OK);
    for (long long k : {0LL, 2LL, 5LL}) {
        tc::set_allocation_fault(k);
        const tc_status s = tc_cloth_step(cloth, 1.0f / 60.0f);
        tc::set_allocation_fault(-1);
        if (s == TC_OK) break;  // the step needed fewer allocations
        EXPECT_EQ(s, TC_ERROR_OUT_OF_MEMORY) << tc_last_error();
        EXPECT_NE(std::strstr(tc_last_error(), "injected"), nullptr) << tc_last_error();
        ASSERT_EQ(tc_cloth_counts(cloth, &V1, nullptr), TC_OK);
        ASSERT_EQ(V1, V);
        ASSERT_EQ(tc_cloth_read_positions(cloth, x1.data(), V), TC_OK);
        EXPECT_TRUE(same_bytes(x0, x1)) << "positions changed by a failed step";
    }
    tc_cloth_destroy(cloth);
    tc_context_destroy(ctx);
}
