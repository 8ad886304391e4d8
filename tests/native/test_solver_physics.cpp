// test_solver_physics.cpp - physical behaviour of Cloth::step on the backend
// under test: a hanging cloth settles with bounded stretch and exact pins, a
// free cloth's centre of mass moves uniformly, the total energy does not grow,
// and a blow-up is either avoided or rolled back with TC_ERROR_DIVERGED.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "reference_model.h"
#include "test_support.h"

using namespace tc_test;

namespace {

constexpr float kDt = 1.0f / 60.0f;

double max_speed(const std::vector<vec3>& v) {
    double m = 0;
    for (const vec3& a : v) m = std::max(m, E(a).norm());
    return m;
}

// max over edges of current length / rest length, and the min.
std::pair<double, double> stretch_range(const tc::ClothSnapshot& s) {
    double hi = 0, lo = 1e30;
    for (size_t e = 0; e < s.edges.size() / 2; ++e) {
        const uint32_t a = s.edges[2 * e], b = s.edges[2 * e + 1];
        const double r = (E(s.x[a]) - E(s.x[b])).norm() / (E(s.rest[a]) - E(s.rest[b])).norm();
        hi = std::max(hi, r);
        lo = std::min(lo, r);
    }
    return {lo, hi};
}

Eigen::Vector3d centre_of_mass(const tc::ClothSnapshot& s, const std::vector<vec3>& x) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    double m = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        c += double(s.mass[i]) * E(x[i]);
        m += s.mass[i];
    }
    return c / m;
}

Eigen::Vector3d momentum(const tc::ClothSnapshot& s) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < s.v.size(); ++i) p += double(s.mass[i]) * E(s.v[i]);
    return p;
}

// Kinetic + gravitational + elastic energy (elastic from the reference model).
double total_energy(const RefModel& model, const tc::ClothSnapshot& s, const tc::SolverParams& p) {
    double e = 0;
    for (size_t i = 0; i < s.x.size(); ++i) {
        e += 0.5 * model.mass[i] * E(s.v[i]).squaredNorm();
        e -= model.mass[i] * E(p.gravity).dot(E(s.x[i]));
    }
    return e + model.elastic_energy(to_eigen(s.x));
}

void expect_pins_exact(const tc::ClothSnapshot& s) {
    for (size_t i = 0; i < s.x.size(); ++i)
        if (s.pinned[i]) {
            EXPECT_EQ(s.x[i].x, s.pin_target[i].x) << "pin " << i;
            EXPECT_EQ(s.x[i].y, s.pin_target[i].y) << "pin " << i;
            EXPECT_EQ(s.x[i].z, s.pin_target[i].z) << "pin " << i;
            EXPECT_EQ(E(s.v[i]).norm(), 0.0) << "pin " << i;
        }
}

}  // namespace

TEST(SolverPhysics, HangingClothSettles) {
    auto be = make_test_backend();
    const uint32_t res = 16, n = res + 1;
    const tc::HostMesh m = grid(res, res);  // XY plane, gravity along -y
    const tc::SolverParams p;               // defaults
    auto cloth = be->create_cloth(m, p, tc::CutParams{});
    const uint32_t tl = res * n, tr = res * n + res;
    cloth->pin(tl, m.positions[tl]);
    cloth->pin(tr, m.positions[tr]);
    double peak_speed = 0, peak_stretch = 0;
    std::vector<double> speed;
    for (int k = 0; k < 180; ++k) {
        cloth->step(kDt);
        const tc::ClothSnapshot s = cloth->snapshot();
        speed.push_back(max_speed(s.v));
        peak_speed = std::max(peak_speed, speed.back());
        peak_stretch = std::max(peak_stretch, stretch_range(s).second);
        expect_pins_exact(s);
    }
    const tc::ClothSnapshot s = cloth->snapshot();
    const auto range = stretch_range(s);
    double sag = 0;
    for (size_t i = 0; i < s.x.size(); ++i) sag = std::max(sag, double(m.positions[i].y) - s.x[i].y);
    std::printf(
        "[ hanging ] after 3 s: max speed %.4g m/s (peak %.3g, at 1 s %.3g, 2 s %.3g), edge length / rest in "
        "[%.4f, %.4f] (peak max %.4f), max drop %.3f m\n",
        speed.back(), peak_speed, speed[59], speed[119], range.first, range.second, peak_stretch, sag);
    EXPECT_LT(speed.back(), 0.01) << "the cloth has not come to rest";
    EXPECT_LT(speed.back(), 0.02 * peak_speed);
    EXPECT_GT(peak_speed, 0.1) << "the cloth did not fall";
    // The cloth hangs in its own plane, so it can drop only by stretching:
    // the stretch is what gravity does here.
    EXPECT_GT(sag, 0.0);
    EXPECT_LT(range.second, 1.2);
    EXPECT_LT(peak_stretch, 1.2);
    for (const vec3& x : s.x) EXPECT_TRUE(tc::is_finite(x));
}

namespace {
// Relative deviation of the centre of mass from its straight line over 100
// steps after a uniform kick (forces proportional to mass for one step).
double free_flight_deviation(const tc::SolverParams& base, const char* name) {
    auto be = make_test_backend();
    // A curved, jittered sheet (not aligned with anything), no gravity, no pins.
    const tc::HostMesh m = jittered_grid(10, 0.25f, 3, 0.08f);
    tc::SolverParams p = base;
    p.gravity = vec3{0, 0, 0};
    p.damping = 0.0f;
    auto cloth = be->create_cloth(m, p, tc::CutParams{});
    const std::vector<float> mass = cloth->snapshot().mass;
    const vec3 a{40.0f, -25.0f, 15.0f};
    for (uint32_t i = 0; i < mass.size(); ++i) cloth->pull(i, a * mass[i]);
    cloth->step(kDt);
    for (uint32_t i = 0; i < mass.size(); ++i) cloth->pull(i, vec3{0, 0, 0});
    const tc::ClothSnapshot s0 = cloth->snapshot();
    const Eigen::Vector3d c0 = centre_of_mass(s0, s0.x);
    double M = 0;
    for (float mi : s0.mass) M += mi;
    const Eigen::Vector3d v0 = momentum(s0) / M;
    EXPECT_LT((v0 - kDt * E(a)).norm(), 1e-3 * kDt * E(a).norm()) << "the kick is not a * dt";
    double worst = 0;
    for (int k = 1; k <= 100; ++k) {
        cloth->step(kDt);
        const tc::ClothSnapshot s = cloth->snapshot();
        worst = std::max(worst, (centre_of_mass(s, s.x) - (c0 + (k * double(kDt)) * v0)).norm());
    }
    const double distance = 100 * kDt * v0.norm();
    std::printf("[ free flight %s ] |v| %.3f m/s: max |com - line| = %.3g m = %.3g of the %.3f m travelled\n", name,
                v0.norm(), worst, worst / distance, distance);
    return worst / distance;
}
}  // namespace

// The centre of mass of a free cloth moves on a straight line at constant
// speed. Plain Jacobi keeps it within 3e-5 of the distance travelled (float
// rounding of the rest shape; 1.2e-5 measured). With the
// default Chebyshev acceleration the rounding-level residual of the rest shape
// (|F^T F - I| ~ 1e-6 in float) feeds the slow rigid modes and the centre of
// mass drifts by ~3e-5 m per 100 steps whatever the speed (a cloth at rest
// drifts the same), so the bound there is 1e-4.
TEST(SolverPhysics, FreeCentreOfMassMovesUniformly) {
    tc::SolverParams jacobi;
    jacobi.chebyshev_rho = 0.0f;
    EXPECT_LT(free_flight_deviation(jacobi, "Jacobi"), 3e-5);
    EXPECT_LT(free_flight_deviation(tc::SolverParams{}, "default"), 1e-4);
}

namespace {
// Largest change of linear momentum of a spinning free cloth over 40 steps,
// relative to sum m|v|.
double spinning_momentum_error(uint32_t iterations, float rho) {
    auto be = make_test_backend();
    const tc::HostMesh m = jittered_grid(8, 0.25f, 4, 0.05f);
    tc::SolverParams p;
    p.gravity = vec3{0, 0, 0};
    p.damping = 0.0f;
    p.substeps = 1;
    p.iterations = iterations;
    p.chebyshev_rho = rho;
    auto cloth = be->create_cloth(m, p, tc::CutParams{});
    const tc::ClothSnapshot r = cloth->snapshot();
    // A kick of (nearly) zero sum: a torque about z through the sheet's centre.
    const Eigen::Vector3d centre(0.5, 0.5, 0);
    for (uint32_t i = 0; i < r.x.size(); ++i) {
        const Eigen::Vector3d d = E(r.x[i]) - centre;
        cloth->pull(i, V3(40.0 * r.mass[i] * Eigen::Vector3d(-d.y(), d.x(), 0.0)));
    }
    cloth->step(kDt);
    for (uint32_t i = 0; i < r.x.size(); ++i) cloth->pull(i, vec3{0, 0, 0});
    const tc::ClothSnapshot s0 = cloth->snapshot();
    const Eigen::Vector3d p0 = momentum(s0);
    double scale = 0;
    for (size_t i = 0; i < s0.v.size(); ++i) scale += s0.mass[i] * E(s0.v[i]).norm();
    double worst = 0;
    for (int k = 1; k <= 40; ++k) {
        cloth->step(kDt);
        worst = std::max(worst, (momentum(cloth->snapshot()) - p0).norm() / scale);
    }
    return worst;
}
}  // namespace

// Linear momentum of a spinning, flexing free cloth. The internal forces sum
// to zero, but a Jacobi update moves each vertex by r_i / d_i, which is not
// momentum-neutral, so momentum is kept only as the step converges: the error
// must shrink with the iteration count.
TEST(SolverPhysics, FreeSpinningClothKeepsMomentumAsTheStepConverges) {
    const double e100 = spinning_momentum_error(100, 0.99f), e1000 = spinning_momentum_error(1000, 0.995f);
    std::printf("[ spinning ] max |dP| / sum m|v|: %.3g at 100 iterations, %.3g at 1000\n", e100, e1000);
    EXPECT_LT(e1000, 5e-4);
    EXPECT_LT(e1000, 0.2 * e100);
}

// With a converged step (implicit Euler), the total energy of a cloth released
// from rest never increases, and the cloth is nearly inextensible.
TEST(SolverPhysics, HangingClothConvergedIsInextensibleAndDissipative) {
    auto be = make_test_backend();
    const uint32_t res = 8, n = res + 1;
    const tc::HostMesh m = grid(res, res);
    tc::SolverParams p;
    p.damping = 0.0f;
    p.substeps = 1;
    p.iterations = 300;
    p.chebyshev_rho = 0.99f;
    p.gravity = vec3{0.0f, -9.81f, -3.0f};  // out of plane: the cloth swings and flexes in 3-D
    const RefModel model(m, p);
    auto cloth = be->create_cloth(m, p, tc::CutParams{});
    cloth->pin(res * n, m.positions[res * n]);
    cloth->pin(res * n + res, m.positions[res * n + res]);
    const double e0 = total_energy(model, cloth->snapshot(), p);
    double prev = e0, worst_increase = -1e30, peak_stretch = 0, emin = e0;
    for (int k = 0; k < 100; ++k) {
        cloth->step(kDt);
        const tc::ClothSnapshot s = cloth->snapshot();
        const double e = total_energy(model, s, p);
        worst_increase = std::max(worst_increase, e - prev);
        emin = std::min(emin, e);
        prev = e;
        peak_stretch = std::max(peak_stretch, stretch_range(s).second);
        expect_pins_exact(s);
    }
    std::printf("[ converged hanging ] E0 %.5f J, largest step-to-step change %+.3g J, E drop %.3g J, peak stretch %.4f\n",
                e0, worst_increase, e0 - emin, peak_stretch);
    EXPECT_LE(worst_increase, 1e-6 * e0);
    EXPECT_GT(e0 - emin, 1e-3) << "nothing moved";
    EXPECT_LT(peak_stretch, 1.02);
}

// With the default (unconverged) solver, energy is not monotone - the solve
// is effectively softer than the material, so the cloth stretches and then
// stores elastic energy at the real stiffness - but it must stay bounded: no
// growth trend over a long run.
TEST(SolverPhysics, EnergyStaysBoundedWithDefaults) {
    auto be = make_test_backend();
    {
        const uint32_t res = 12, n = res + 1;
        const tc::HostMesh m = grid(res, res);
        tc::SolverParams p;
        p.damping = 0.0f;
        p.gravity = vec3{0.0f, -9.81f, -3.0f};
        const RefModel model(m, p);
        auto cloth = be->create_cloth(m, p, tc::CutParams{});
        cloth->pin(res * n, m.positions[res * n]);
        cloth->pin(res * n + res, m.positions[res * n + res]);
        const double e0 = total_energy(model, cloth->snapshot(), p);
        double M = 0;
        for (double mi : model.mass) M += mi;
        std::vector<double> e;
        for (int k = 0; k < 300; ++k) {
            cloth->step(kDt);
            e.push_back(total_energy(model, cloth->snapshot(), p));
        }
        const double first = *std::max_element(e.begin(), e.begin() + 100);
        const double last = *std::max_element(e.end() - 100, e.end());
        std::printf("[ energy ] hanging, defaults: E0 %.4f J, max E - E0 over steps 1-100 %.3g J, 201-300 %.3g J\n",
                    e0, first - e0, last - e0);
        EXPECT_LT(first - e0, M * E(p.gravity).norm() * 1.0) << "more than the work of gravity over the cloth's size";
        EXPECT_LE(last, first);
        for (double x : e) ASSERT_TRUE(std::isfinite(x));
    }
    {
        // A free cloth set spinning and flapping, no gravity.
        const tc::HostMesh m = jittered_grid(10, 0.2f, 9, 0.05f);
        tc::SolverParams p;
        p.damping = 0.0f;
        p.gravity = vec3{0, 0, 0};
        const RefModel model(m, p);
        auto cloth = be->create_cloth(m, p, tc::CutParams{});
        const tc::ClothSnapshot r = cloth->snapshot();
        for (uint32_t i = 0; i < r.x.size(); ++i) {
            const Eigen::Vector3d d = E(r.x[i]) - Eigen::Vector3d(0.5, 0.5, 0);
            cloth->pull(i, V3(r.mass[i] * Eigen::Vector3d(-60 * d.y(), 60 * d.x(), 200 * d.x() * d.y())));
        }
        cloth->step(kDt);
        for (uint32_t i = 0; i < r.x.size(); ++i) cloth->pull(i, vec3{0, 0, 0});
        const double e1 = total_energy(model, cloth->snapshot(), p);
        std::vector<double> e;
        for (int k = 0; k < 240; ++k) {
            cloth->step(kDt);
            e.push_back(total_energy(model, cloth->snapshot(), p));
        }
        const double first = *std::max_element(e.begin(), e.begin() + 80);
        const double last = *std::max_element(e.end() - 80, e.end());
        std::printf("[ energy ] free, defaults: E after kick %.4g J, max over steps 1-80 %.4g J, 161-240 %.4g J\n", e1,
                    first, last);
        EXPECT_GT(e1, 0.0);
        EXPECT_LT(first, 3.0 * e1);
        EXPECT_LE(last, first);
        EXPECT_LE(last, 1.2 * e1);
    }
}

TEST(SolverPhysics, DivergenceIsRolledBack) {
    auto be = make_test_backend();
    const tc::HostMesh m = grid(8, 8);
    const tc::SolverParams p;
    auto cloth = be->create_cloth(m, p, tc::CutParams{});
    cloth->pin(72, m.positions[72]);
    for (int k = 0; k < 5; ++k) cloth->step(kDt);

    auto expect_same_state = [](const tc::ClothSnapshot& a, const tc::ClothSnapshot& b) {
        ASSERT_EQ(a.x.size(), b.x.size());
        for (size_t i = 0; i < a.x.size(); ++i) {
            EXPECT_EQ(std::memcmp(&a.x[i], &b.x[i], sizeof(vec3)), 0) << "x of vertex " << i;
            EXPECT_EQ(std::memcmp(&a.v[i], &b.v[i], sizeof(vec3)), 0) << "v of vertex " << i;
        }
        EXPECT_EQ(a.faces, b.faces);
        EXPECT_EQ(a.pinned, b.pinned);
    };
    // A force that must blow the step up (speed far past max_speed), then a
    // non-finite one: either the state stays finite or the step throws
    // TC_ERROR_DIVERGED and leaves the state exactly as before.
    for (vec3 f : {vec3{0.0f, 0.0f, 1e7f}, vec3{std::nanf(""), 0.0f, 0.0f}, vec3{0.0f, INFINITY, 0.0f}}) {
        cloth->pull(40, f);
        const tc::ClothSnapshot before = cloth->snapshot();
        bool threw = false;
        try {
            cloth->step(kDt);
        } catch (const tc::Error& e) {
            threw = true;
            EXPECT_EQ(e.status(), tc::Status::diverged) << e.what();
        }
        const tc::ClothSnapshot after = cloth->snapshot();
        if (threw) {
            expect_same_state(before, after);
        } else {
            for (size_t i = 0; i < after.x.size(); ++i) {
                EXPECT_TRUE(tc::is_finite(after.x[i]) && tc::is_finite(after.v[i]));
                EXPECT_LE(E(after.v[i]).norm(), p.max_speed);
            }
        }
        EXPECT_TRUE(threw) << "force (" << f.x << ", " << f.y << ", " << f.z << ") did not diverge";
    }
    // Once the force is gone, the cloth steps on normally.
    cloth->pull(40, vec3{0, 0, 0});
    EXPECT_NO_THROW(for (int k = 0; k < 5; ++k) cloth->step(kDt));
    for (const vec3& x : cloth->snapshot().x) EXPECT_TRUE(tc::is_finite(x));

    // Large but survivable forces over many steps: every step either keeps the
    // state finite and under max_speed or rolls back.
    int rolled_back = 0;
    cloth->pull(40, vec3{0.0f, 0.0f, 5.0f});
    for (int k = 0; k < 60; ++k) {
        const tc::ClothSnapshot before = cloth->snapshot();
        try {
            cloth->step(kDt);
        } catch (const tc::Error& e) {
            ASSERT_EQ(e.status(), tc::Status::diverged);
            expect_same_state(before, cloth->snapshot());
            ++rolled_back;
            cloth->pull(40, vec3{0, 0, 0});
            continue;
        }
        for (const vec3& v : cloth->snapshot().v) {
            EXPECT_TRUE(tc::is_finite(v));
            EXPECT_LE(E(v).norm(), p.max_speed);
        }
    }
    std::printf("[ divergence ] 5 N pull: %d of 60 steps rolled back\n", rolled_back);
}
