// test_frame_team.cpp - the CPU backend's frame job (backends/pd_frame_team.h:
// every thread walks the substep schedule between barriers, the faces' terms
// in vectorised batches) against pd_substeps (one parallel loop a phase, each
// element on its own), which the CUDA graph path runs too: the positions and
// velocities after a frame must agree bit for bit, for any thread count, with
// thin and collapsed faces (the batches' fallback), strain limits, pins,
// pulls, a sphere and the ground in play.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "backends/cloth_setup.h"
#include "backends/pd_frame_team.h"
#include "test_support.h"

using namespace tc_test;

namespace {

struct Frame {
    std::vector<vec3> x, v;
};

tc::SolverParams limited_params() {
    tc::SolverParams p;
    p.strain_min = 0.9f;
    p.strain_max = 1.1f;
    p.substeps = 3;
    p.iterations = 6;
    p.ground_enabled = 1;
    p.ground_height = -0.6f;
    return p;
}

// The jittered grid, some faces squashed flat in the current shape, two pins,
// a pull; one frame through either driver.
Frame run_frame(const tc::HostMesh& m, const tc::SolverParams& p, int threads, bool team, uint32_t* thin_faces) {
    tc::CpuExec ex(threads);
    tc::ClothState st = tc::upload_state(ex, m, p, tc::vec3{0.0f, 0.0f, 0.0f});
    const uint32_t n = uint32_t(std::sqrt(double(st.vertex_count)) + 0.5);  // vertices a row
    // every 97th face squashed: its first corner moved onto (or a hair off)
    // the line of the other two, so that it collapses (or turns thin)
    vec3* x = st.x.data();
    for (uint32_t f = 40; f < st.face_count; f += 97) {
        const uint32_t* t = st.faces.data() + 3 * f;
        x[t[0]] = tc::lerp(x[t[1]], x[t[2]], 0.4f) + vec3{0.0f, 0.0f, f % 2 ? 1e-4f : 0.0f};
    }
    st.pinned.data()[n * (n - 1)] = 1;
    st.pin_target.data()[n * (n - 1)] = st.x.data()[n * (n - 1)] + vec3{-0.05f, 0.02f, 0.0f};
    st.pinned.data()[n * n - 1] = 1;
    st.pin_target.data()[n * n - 1] = st.x.data()[n * n - 1];
    st.force.data()[n / 2] = vec3{0.0f, -0.5f, 0.3f};
    if (thin_faces) {
        *thin_faces = 0;
        for (uint32_t f = 0; f < st.face_count; ++f) {
            const uint32_t* t = st.faces.data() + 3 * f;
            const vec3 xs[3] = {st.x.data()[t[0]], st.x.data()[t[1]], st.x.data()[t[2]]};
            vec3 out[3];
            if (!tc::stretch_terms_regular(xs, st.con.face_dinv.data() + 4 * f, 1.0f, p.strain_min, p.strain_max,
                                           out))
                ++*thin_faces;
        }
    }
    tc::Sphere sphere{vec3{0.5f, 0.4f, 0.05f}, 0.15f};
    tc::Colliders col{&sphere, 1};
    tc::StepScratch w;
    tc::pd_begin(ex, st, w);
    const float h = (1.0f / 60.0f) / float(p.substeps);
    if (team)
        tc::pd_frame_persistent(ex, st, w, p, h, p.substeps, col, nullptr);
    else
        tc::pd_substeps(ex, st, w, p, h, p.substeps, col, nullptr);
    Frame fr;
    fr.x.assign(st.x.data(), st.x.data() + st.vertex_count);
    fr.v.assign(st.v.data(), st.v.data() + st.vertex_count);
    return fr;
}

bool bitwise_equal(const std::vector<vec3>& a, const std::vector<vec3>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(vec3)) == 0;
}

}  // namespace

TEST(FrameTeam, MatchesOneLoopAPhaseBitForBit) {
    const tc::HostMesh m = jittered_grid(40, 0.25f, 11, 0.03f);  // 3,200 faces: several batches a thread
    for (const tc::SolverParams& p : {tc::SolverParams{}, limited_params()}) {
        uint32_t thin = 0;
        const Frame ref = run_frame(m, p, 1, false, &thin);
        ASSERT_GT(thin, 5u) << "the squashed faces must take the batches' fallback";
        for (int threads : {1, 2, 3, 5}) {
            const Frame team = run_frame(m, p, threads, true, nullptr);
            EXPECT_TRUE(bitwise_equal(ref.x, team.x)) << threads << " threads, strain in [" << p.strain_min << ", "
                                                      << p.strain_max << "]";
            EXPECT_TRUE(bitwise_equal(ref.v, team.v)) << threads << " threads";
        }
        const Frame loops2 = run_frame(m, p, 2, false, nullptr);
        EXPECT_TRUE(bitwise_equal(ref.x, loops2.x));
        // the frame moved the cloth: equal because both computed the same, not
        // because neither did anything
        double moved = 0;
        for (size_t i = 0; i < ref.x.size(); ++i) moved = std::max(moved, double(tc::length(ref.x[i] - m.positions[i])));
        EXPECT_GT(moved, 1e-4);
    }
}
