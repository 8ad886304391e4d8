// test_step_cloths.cpp - Backend::step_cloths, many cloths stepped at once,
// on the backend under test, against the same cloths stepped one by one on a
// second backend of the same kind:
// - every cloth ends with the same positions and velocities, to the bit,
//   frame after frame: small and large ones (a large one steps alone), with
//   pins moved, pulls, colliders, heat that melts and a pull that tears;
// - a cloth that diverges in the batch is put back as it was and reports
//   Status::diverged, and the others step as if it were not there;
// - a batch of small cloths waits for the device once, where stepping them
//   one by one waits once a cloth.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <vector>

#include "test_support.h"

using namespace tc_test;

namespace {

// One cloth's setup, applied to both copies: the mesh, the parameters and
// what the host does to it before each frame.
struct ClothSetup {
    tc::HostMesh mesh;
    tc::SolverParams sp;
    std::function<void(tc::Cloth&, int frame)> each_frame;
};

bool same_bits(const std::vector<vec3>& a, const std::vector<vec3>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(vec3)) == 0;
}

// Pins a grid's top row where it was made (a grid of res_u x res_v cells).
void pin_top_row(tc::Cloth& c, const tc::HostMesh& m, uint32_t res_u, uint32_t res_v) {
    for (uint32_t i = 0; i <= res_u; ++i) c.pin(res_v * (res_u + 1) + i, m.positions[res_v * (res_u + 1) + i]);
}

std::vector<ClothSetup> varied_cloths() {
    std::vector<ClothSetup> s;
    {  // a hanging grid, its top row pinned and swaying
        ClothSetup a;
        a.mesh = grid(12, 12);
        a.each_frame = [m = a.mesh](tc::Cloth& c, int f) {
            if (f == 0) pin_top_row(c, m, 12, 12);
            c.pin(12 * 13 + 6, m.positions[12 * 13 + 6] + vec3{0.01f * float(f % 7), 0, 0});
        };
        s.push_back(std::move(a));
    }
    {  // an irregular disc pinned at one vertex, pulled sideways, onto a sphere
        ClothSetup a;
        a.mesh = irregular_disc(8, 3);
        a.sp.substeps = 6;
        a.sp.iterations = 5;
        a.each_frame = [](tc::Cloth& c, int f) {
            if (f == 0) {
                c.pin(0, vec3{0, 0, 0});
                c.set_spheres({tc::Sphere{vec3{0.3f, -0.6f, 0.0f}, 0.3f}});
            }
            c.pull(c.vertex_count() - 1, vec3{0.02f, 0, 0.01f * float(f % 3)});
        };
        s.push_back(std::move(a));
    }
    {  // a curved jittered grid with bending, resting on the ground
        ClothSetup a;
        a.mesh = jittered_grid(10, 0.3f, 5, 0.1f);
        a.sp.bend_stiffness = 0.05f;
        a.sp.ground_enabled = 1;
        a.sp.ground_height = -0.2f;
        a.each_frame = [](tc::Cloth&, int) {};
        s.push_back(std::move(a));
    }
    {  // heated until it melts
        ClothSetup a;
        a.mesh = grid(16, 16);
        a.each_frame = [m = a.mesh](tc::Cloth& c, int f) {
            if (f != 0) return;
            pin_top_row(c, m, 16, 16);
            c.set_heat_sources({tc::HeatSource{vec3{0.5f, 0.5f, 0}, 0.25f, 6000.0f}});
        };
        s.push_back(std::move(a));
    }
    {  // a strip pulled apart until it tears
        ClothSetup a;
        a.mesh = grid(24, 8, 1.0f, 0.4f);
        a.sp.gravity = vec3{0, 0, 0};
        a.sp.tear_strain = 1.25f;
        a.each_frame = [m = a.mesh](tc::Cloth& c, int f) {
            for (uint32_t j = 0; j <= 8; ++j) {
                const uint32_t l = j * 25, r = l + 24;
                if (f == 0) c.pin(l, m.positions[l]);
                if (r < c.vertex_count()) c.pin(r, m.positions[r] + vec3{0.01f * float(f + 1), 0, 0});
            }
        };
        s.push_back(std::move(a));
    }
    {  // too large for one team (more than kBatchMaxElements): steps alone
        ClothSetup a;
        a.mesh = grid(100, 100);
        a.sp.substeps = 4;
        a.each_frame = [m = a.mesh](tc::Cloth& c, int f) {
            if (f == 0) pin_top_row(c, m, 100, 100);
        };
        s.push_back(std::move(a));
    }
    for (uint32_t k = 0; k < 3; ++k) {  // small plain ones, so that the CPU's batch has enough
        ClothSetup a;
        a.mesh = grid(6 + 2 * k, 5);
        a.sp.damping = 0.05f * float(k + 1);
        a.each_frame = [m = a.mesh](tc::Cloth& c, int f) {
            if (f == 0) c.pin(0, m.positions[0]);
        };
        s.push_back(std::move(a));
    }
    return s;
}

struct Pair {
    std::unique_ptr<tc::Backend> batched_be, alone_be;
    std::vector<std::unique_ptr<tc::Cloth>> batched, alone;
    std::vector<tc::Cloth*> list;
};

Pair make_pair_of(const std::vector<ClothSetup>& setups) {
    Pair p;
    p.batched_be = make_test_backend();
    p.alone_be = make_test_backend();
    for (const ClothSetup& s : setups) {
        p.batched.push_back(p.batched_be->create_cloth(s.mesh, s.sp, tc::CutParams{}));
        p.alone.push_back(p.alone_be->create_cloth(s.mesh, s.sp, tc::CutParams{}));
        p.list.push_back(p.batched.back().get());
    }
    return p;
}

}  // namespace

TEST(StepCloths, EveryClothEndsAsItsOwnStepLeavesIt) {
    const std::vector<ClothSetup> setups = varied_cloths();
    Pair p = make_pair_of(setups);
    const float dt = 1.0f / 60.0f;
    uint32_t melts = 0, tears = 0;
    for (int f = 0; f < 40; ++f) {
        for (size_t i = 0; i < setups.size(); ++i) {
            setups[i].each_frame(*p.batched[i], f);
            setups[i].each_frame(*p.alone[i], f);
        }
        std::vector<tc::StepOutcome> out(p.list.size());
        p.batched_be->step_cloths(p.list.data(), uint32_t(p.list.size()), dt, out.data());
        for (size_t i = 0; i < setups.size(); ++i) {
            ASSERT_EQ(out[i].status, tc::Status::ok) << "cloth " << i << " frame " << f << ": " << out[i].message;
            p.alone[i]->step(dt);
            const tc::ClothSnapshot a = p.batched[i]->snapshot(), b = p.alone[i]->snapshot();
            ASSERT_EQ(a.faces, b.faces) << "cloth " << i << " frame " << f;
            ASSERT_TRUE(same_bits(a.x, b.x)) << "cloth " << i << " frame " << f << ": positions differ by "
                                             << max_abs_diff(a.x, b.x);
            ASSERT_TRUE(same_bits(a.v, b.v)) << "cloth " << i << " frame " << f;
            ASSERT_EQ(p.batched[i]->tears(), p.alone[i]->tears());
            ASSERT_EQ(p.batched[i]->melts(), p.alone[i]->melts());
        }
    }
    melts = p.batched[3]->melts();
    tears = p.batched[4]->tears();
    EXPECT_GT(melts, 0u) << "the heated cloth should have melted: the test would not see the melt path";
    EXPECT_GT(tears, 0u) << "the strip should have torn: the test would not see the tear path";
    std::printf("%s: %u melts, %u tears, all %zu cloths the same bits as stepped alone\n",
                test_backend_name().c_str(), melts, tears, setups.size());
}

TEST(StepCloths, ADivergedClothIsPutBackAndTheOthersStep) {
    std::vector<ClothSetup> setups;
    for (uint32_t k = 0; k < 5; ++k) {
        ClothSetup a;
        a.mesh = grid(8, 8);
        a.each_frame = [m = a.mesh](tc::Cloth& c, int f) {
            if (f == 0) pin_top_row(c, m, 8, 8);
        };
        setups.push_back(std::move(a));
    }
    Pair p = make_pair_of(setups);
    const uint32_t bad = 2;
    for (size_t i = 0; i < setups.size(); ++i) {
        setups[i].each_frame(*p.batched[i], 0);
        setups[i].each_frame(*p.alone[i], 0);
    }
    p.batched[bad]->pull(5, vec3{1e12f, 0, 0});  // flung past max_speed at once
    const tc::ClothSnapshot before = p.batched[bad]->snapshot();
    std::vector<tc::StepOutcome> out(p.list.size());
    p.batched_be->step_cloths(p.list.data(), uint32_t(p.list.size()), 1.0f / 60.0f, out.data());
    for (size_t i = 0; i < setups.size(); ++i) {
        if (i == bad) {
            EXPECT_EQ(out[i].status, tc::Status::diverged) << out[i].message;
            const tc::ClothSnapshot after = p.batched[i]->snapshot();
            EXPECT_TRUE(same_bits(after.x, before.x));
            EXPECT_TRUE(same_bits(after.v, before.v));
            continue;
        }
        ASSERT_EQ(out[i].status, tc::Status::ok) << out[i].message;
        p.alone[i]->step(1.0f / 60.0f);
        EXPECT_TRUE(same_bits(p.batched[i]->snapshot().x, p.alone[i]->snapshot().x)) << "cloth " << i;
    }
    // released, it steps again
    p.batched[bad]->pull(5, vec3{0, 0, 0});
    p.batched_be->step_cloths(p.list.data(), uint32_t(p.list.size()), 1.0f / 60.0f, out.data());
    EXPECT_EQ(out[bad].status, tc::Status::ok) << out[bad].message;
}

TEST(StepCloths, ABatchWaitsOnceForAllItsCloths) {
    std::vector<ClothSetup> setups;
    for (uint32_t k = 0; k < 8; ++k) {
        ClothSetup a;
        a.mesh = irregular_disc(4 + k % 3, 10 + k);
        a.sp.tether_scale = 0.0f;  // no tethers: nothing due before a frame
        a.each_frame = [](tc::Cloth&, int) {};
        setups.push_back(std::move(a));
    }
    Pair p = make_pair_of(setups);
    std::vector<tc::StepOutcome> out(p.list.size());
    p.batched_be->step_cloths(p.list.data(), uint32_t(p.list.size()), 1.0f / 60.0f, out.data());  // first frame's setup
    for (auto& c : p.alone) c->step(1.0f / 60.0f);
    const uint64_t w0 = p.batched_be->stats().host_waits;
    p.batched_be->step_cloths(p.list.data(), uint32_t(p.list.size()), 1.0f / 60.0f, out.data());
    const uint64_t batched = p.batched_be->stats().host_waits - w0;
    const uint64_t a0 = p.alone_be->stats().host_waits;
    for (auto& c : p.alone) c->step(1.0f / 60.0f);
    const uint64_t alone = p.alone_be->stats().host_waits - a0;
    EXPECT_EQ(batched, 1u);
    EXPECT_EQ(alone, uint64_t(setups.size()));
    for (size_t i = 0; i < setups.size(); ++i) {
        EXPECT_EQ(out[i].status, tc::Status::ok);
        EXPECT_TRUE(same_bits(p.batched[i]->snapshot().x, p.alone[i]->snapshot().x)) << "cloth " << i;
    }
}
