// test_solver_direct.cpp - the library's projective-dynamics step (Jacobi +
// Chebyshev, through Cloth::step) against an independent direct solution of
// the same implicit step (reference_model.h: Eigen, local-global iteration with
// a sparse LDLT of the constant global matrix), and the convergence of plain
// Jacobi versus Chebyshev towards it.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "reference_model.h"
#include "test_support.h"

using namespace tc_test;

namespace {

constexpr float kDt = 1.0f / 60.0f;

// Parameters of a compared step: the default material, one implicit step per
// Cloth::step (substeps = 1: the reference solves one step of dt), no damping
// (it only scales the velocities written after the solve).
tc::SolverParams direct_params() {
    tc::SolverParams p;
    p.damping = 0.0f;
    p.substeps = 1;
    return p;
}

// The warm-up steps only need to leave a deformed, moving state; kept cheap
// because the convergence scan replays them for every run.
tc::SolverParams warmup_params() {
    tc::SolverParams p = direct_params();
    p.iterations = 20;
    return p;
}

struct Scene {
    tc::HostMesh mesh;
    tc::SolverParams pre;   // parameters of the warm-up steps
    tc::SolverParams test;  // parameters of the compared step
    uint32_t pins[2];
    uint32_t pulled[3];
};

// A 6x6 jittered grid with a curved rest shape (so hinges carry rest
// curvature; with bulge 0 it is flat and every hinge folds into the
// vertices' stencils, solver/bend_stencil.h), pinned at the two top corners with targets moved off the rest
// shape, pulled at a few vertices for a few warm-up steps so that the compared
// step starts from a deformed, moving state, with different forces then.
Scene make_scene(const tc::SolverParams& test, float bulge = 0.05f) {
    Scene sc;
    const uint32_t res = 6, n = res + 1;
    sc.mesh = jittered_grid(res, 0.25f, 7, bulge);
    sc.pre = warmup_params();
    sc.test = test;
    sc.pins[0] = res * n;
    sc.pins[1] = res * n + res;  // top corners
    sc.pulled[0] = 3;
    sc.pulled[1] = 17;
    sc.pulled[2] = 24;
    return sc;
}

// The same on an irregular disc (3 rings, 37 vertices) with its vertices
// renumbered at random, pinned at two boundary vertices far apart.
Scene make_disc_scene(const tc::SolverParams& test) {
    Scene sc;
    tc::HostMesh d = shuffled(irregular_disc(3, 21), 5);
    // stand the disc up (gravity along -y acts in its plane and out of it)
    for (vec3& x : d.positions) x = vec3{x.x, 0.8f * x.y + 0.1f * x.x * x.x, 0.6f * x.y};
    sc.mesh = d;
    sc.pre = warmup_params();
    sc.test = test;
    // boundary vertices with the largest and smallest x among the top half
    uint32_t a = 0, b = 0;
    for (uint32_t i = 0; i < d.positions.size(); ++i) {
        const vec3 x = d.positions[i];
        if (x.y < 0.2f) continue;
        if (x.x > d.positions[a].x || d.positions[a].y < 0.2f) a = i;
        if (x.x < d.positions[b].x || d.positions[b].y < 0.2f) b = i;
    }
    sc.pins[0] = a;
    sc.pins[1] = b;
    uint32_t low = 0;
    for (uint32_t i = 0; i < d.positions.size(); ++i)
        if (d.positions[i].y < d.positions[low].y) low = i;
    sc.pulled[0] = low;
    sc.pulled[1] = (low + 7) % uint32_t(d.positions.size());
    sc.pulled[2] = (low + 13) % uint32_t(d.positions.size());
    return sc;
}

std::unique_ptr<tc::Cloth> prepare(tc::Backend& be, const Scene& sc) {
    auto cloth = be.create_cloth(sc.mesh, sc.pre, tc::CutParams{});
    cloth->pin(sc.pins[0], sc.mesh.positions[sc.pins[0]] + vec3{0.05f, -0.02f, 0.03f});
    cloth->pin(sc.pins[1], sc.mesh.positions[sc.pins[1]] + vec3{-0.04f, 0.0f, -0.02f});
    cloth->pull(sc.pulled[0], vec3{0.0f, 0.02f, -0.06f});
    cloth->pull(sc.pulled[1], vec3{0.03f, 0.0f, 0.04f});
    for (int i = 0; i < 6; ++i) cloth->step(kDt);
    cloth->pull(sc.pulled[0], vec3{0.0f, 0.0f, 0.0f});
    cloth->pull(sc.pulled[2], vec3{-0.04f, 0.01f, 0.05f});
    cloth->set_params(sc.test);
    return cloth;
}

// Positions after the compared step with iterations / rho overridden.
std::vector<vec3> step_with(tc::Backend& be, const Scene& sc, uint32_t iterations, float rho) {
    Scene s2 = sc;
    s2.test.iterations = iterations;
    s2.test.chebyshev_rho = rho;
    auto cloth = prepare(be, s2);
    cloth->step(kDt);
    return cloth->snapshot().x;
}

double l2_diff(const std::vector<vec3>& a, const std::vector<Eigen::Vector3d>& b) { return l2_norm_diff(a, b); }
double l2_diff(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
    double m = 0;
    for (size_t i = 0; i < a.size(); ++i) m += (a[i] - b[i]).squaredNorm();
    return std::sqrt(m);
}

struct Reference {
    tc::ClothSnapshot s0;
    std::vector<Eigen::Vector3d> s, xstar;
    RefModel::Solution sol;
};

Reference compute_reference(tc::Backend& be, const Scene& sc) {
    Reference r;
    auto cloth = prepare(be, sc);
    r.s0 = cloth->snapshot();
    RefModel model(sc.mesh, sc.test);
    r.s = model.inertial_target(r.s0, sc.test, kDt);
    r.sol = model.solve_step(r.s, r.s0.pinned, kDt);
    r.xstar = r.sol.x;
    return r;
}

// The reference does not depend on the iteration settings; the scene with the
// default material is shared by two tests, so its solution is kept.
Reference reference_for(tc::Backend& be, const Scene& sc) {
    tc::SolverParams key = sc.test;
    key.iterations = 0;
    key.chebyshev_rho = 0;
    const tc::SolverParams def = [] {
        tc::SolverParams d = direct_params();
        d.iterations = 0;
        d.chebyshev_rho = 0;
        return d;
    }();
    if (std::memcmp(&key, &def, sizeof key) != 0) return compute_reference(be, sc);
    static const Reference cached = compute_reference(be, sc);
    return cached;
}

void check_against_direct(const Scene& sc, const char* name, double rel_tol) {
    const tc::SolverParams& params = sc.test;
    auto be = make_test_backend();
    const Reference ref = reference_for(*be, sc);
    ASSERT_LT(ref.sol.last_change, 1e-9) << "the reference did not converge";

    // Independent masses agree with the library's.
    const RefModel model(sc.mesh, sc.test);
    for (size_t i = 0; i < model.mass.size(); ++i) EXPECT_NEAR(ref.s0.mass[i], model.mass[i], 1e-6 * model.mass[i]);

    auto cloth = prepare(*be, sc);
    cloth->step(kDt);
    const tc::ClothSnapshot s1 = cloth->snapshot();

    const std::vector<Eigen::Vector3d> x0 = to_eigen(ref.s0.x);
    const double from_s = max_abs_diff(ref.xstar, ref.s), from_x0 = max_abs_diff(ref.xstar, x0);
    const double err = max_abs_diff(s1.x, ref.xstar);

    // How much each energy term moves the solution: the comparison must be
    // sensitive to them.
    RefModel no_bend = model, no_stretch = model;
    no_bend.use_bend = false;
    no_stretch.use_stretch = false;
    const double d_bend = max_abs_diff(no_bend.solve_step(ref.s, ref.s0.pinned, kDt).x, ref.xstar);
    const double d_stretch = max_abs_diff(no_stretch.solve_step(ref.s, ref.s0.pinned, kDt).x, ref.xstar);

    std::printf(
        "[ direct %s ] reference: %d local-global iterations, |grad| %.2e; max|x*-s| = %.4e m, max|x*-x0| = %.4e m;\n"
        "               term sensitivity: without bending %.3e m, without stretch %.3e m;\n"
        "               library (%u iterations, rho %.3f, relaxation %.2f): max|x-x*| = %.3e m (%.2e of max|x*-s|)\n",
        name, ref.sol.iterations, ref.sol.gradient_norm, from_s, from_x0, d_bend, d_stretch, params.iterations,
        params.chebyshev_rho, params.relaxation, err, err / from_s);

    // A non-trivial step: the solution is far from both the inertial target and the start.
    EXPECT_GT(from_s, 5e-3);
    EXPECT_GT(from_x0, 5e-3);
    EXPECT_LT(err, rel_tol * from_s);
    EXPECT_LT(err, 0.1 * d_bend) << "the comparison does not resolve the bending term";
    EXPECT_LT(err, 0.1 * d_stretch);
    // pinned vertices exactly at their targets
    for (size_t i = 0; i < s1.x.size(); ++i)
        if (s1.pinned[i]) {
            EXPECT_EQ(s1.x[i].x, s1.pin_target[i].x);
            EXPECT_EQ(s1.x[i].y, s1.pin_target[i].y);
            EXPECT_EQ(s1.x[i].z, s1.pin_target[i].z);
        }
}

}  // namespace

TEST(SolverDirect, DefaultMaterialMatchesDirectSolve) {
    tc::SolverParams p = direct_params();
    p.iterations = 3000;
    p.chebyshev_rho = 0.99f;
    check_against_direct(make_scene(p), "default material", 1e-3);
}

TEST(SolverDirect, FlatRestShapeMatchesDirectSolve) {
    // every hinge flat: bending as the vertices' linear stencils
    tc::SolverParams p = direct_params();
    p.bend_stiffness = 0.05f;
    p.iterations = 3000;
    p.chebyshev_rho = 0.99f;
    check_against_direct(make_scene(p, 0.0f), "flat rest shape", 1e-3);
}

TEST(SolverDirect, SoftBendyStrainLimitedMatchesDirectSolve) {
    tc::SolverParams p = direct_params();
    p.stretch_stiffness = 300.0f;
    p.bend_stiffness = 0.05f;
    p.strain_min = 0.95f;
    p.strain_max = 1.05f;
    p.iterations = 3000;
    p.chebyshev_rho = 0.98f;
    check_against_direct(make_scene(p), "soft/bendy/strain-limited", 1e-3);
}

TEST(SolverDirect, IrregularShuffledDiscMatchesDirectSolve) {
    tc::SolverParams p = direct_params();
    p.bend_stiffness = 0.02f;
    p.strain_max = 1.03f;
    p.iterations = 3000;
    p.chebyshev_rho = 0.99f;
    check_against_direct(make_disc_scene(p), "irregular disc", 1e-3);
}

TEST(SolverDirect, ChebyshevConvergesFasterThanJacobi) {
    auto be = make_test_backend();
    tc::SolverParams p = direct_params();
    const Scene sc = make_scene(p);
    const Reference ref = reference_for(*be, sc);
    ASSERT_LT(ref.sol.last_change, 1e-9);
    const double e0 = l2_diff(ref.s, ref.xstar);
    const double target = 1e-3 * e0;

    // Iteration counts on a geometric grid (ratio 1.12). The count reported is
    // the first grid value from which the error stays below target for all
    // grid values up to 1.6 times that count (Chebyshev errors oscillate).
    std::vector<uint32_t> grid_n;
    const uint32_t n_max = 8000;
    for (double n = 4; n <= n_max; n *= 1.12) {
        const uint32_t k = uint32_t(std::lround(n));
        if (grid_n.empty() || grid_n.back() != k) grid_n.push_back(k);
    }
    auto iterations_to_target = [&](float rho, double* final_err) -> uint32_t {
        uint32_t first_ok = 0;
        double last = 0;
        for (uint32_t n : grid_n) {
            if (first_ok && n > 1.6 * first_ok) break;
            const double err = l2_diff(step_with(*be, sc, n, rho), ref.xstar);
            last = err;
            if (!(err < target))
                first_ok = 0;
            else if (first_ok == 0)
                first_ok = n;
        }
        if (final_err) *final_err = last;
        return first_ok;  // 0: not reached
    };

    double jac_final = 0;
    const uint32_t n_jacobi = iterations_to_target(0.0f, &jac_final);
    std::printf("[ convergence ] relaxation %.2f, Chebyshev delay %u; e0 = |s - x*| = %.3e, target %.3e; Jacobi: %u "
                "iterations (last error %.3e)\n",
                p.relaxation, p.chebyshev_delay, e0, target, n_jacobi, jac_final);
    uint32_t best_n = 0;
    float best_rho = 0;
    for (float rho : {0.8f, 0.9f, 0.95f, 0.98f, 0.99f, 0.995f}) {
        double fin = 0;
        const uint32_t n = iterations_to_target(rho, &fin);
        std::printf("[ convergence ] Chebyshev rho %.3f: %u iterations (last error %.3e)\n", rho, n, fin);
        if (n && (best_n == 0 || n < best_n)) {
            best_n = n;
            best_rho = rho;
        }
    }
    std::printf("[ convergence ] best Chebyshev rho %.3f: %u iterations vs Jacobi %u\n", best_rho, best_n, n_jacobi);
    ASSERT_NE(n_jacobi, 0u) << "plain Jacobi did not reach 1e-3 of the initial error in " << n_max << " iterations";
    ASSERT_NE(best_n, 0u) << "Chebyshev did not reach 1e-3 of the initial error";
    EXPECT_LE(2 * best_n, n_jacobi);
}
