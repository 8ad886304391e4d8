// test_element_math.cpp - the per-element math of solver/element_math.h against
// double-precision Eigen computations (SVD, explicit frames, cotangents).
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include "solver/element_math.h"
#include "test_support.h"

using namespace tc_test;
using Mat32 = Eigen::Matrix<double, 3, 2>;

namespace {

struct Rng {
    std::mt19937 g;
    explicit Rng(uint32_t seed) : g(seed) {}
    double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
    Eigen::Vector3d vec(double a = -1, double b = 1) { return Eigen::Vector3d(uni(a, b), uni(a, b), uni(a, b)); }
    Eigen::Matrix3d rotation() {
        std::normal_distribution<double> n;
        Eigen::Quaterniond q(n(g), n(g), n(g), n(g));
        q.normalize();
        return q.toRotationMatrix();
    }
    Eigen::Matrix2d rotation2() {
        const double a = uni(0, 6.283185307179586);
        Eigen::Matrix2d r;
        r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
        if (uni(0, 1) < 0.5) r.col(1) *= -1.0;  // reflections too
        return r;
    }
};

Mat32 from_cols(vec3 c0, vec3 c1) {
    Mat32 m;
    m.col(0) = E(c0);
    m.col(1) = E(c1);
    return m;
}

Mat32 lib_project(const Mat32& F, float smin, float smax) {
    vec3 p0, p1;
    tc::project_strain(V3(F.col(0)), V3(F.col(1)), smin, smax, p0, p1);
    return from_cols(p0, p1);
}

// The reference projection: U clamp(S) V^T from Eigen's SVD, in double.
Mat32 svd_project(const Mat32& F, double smin, double smax) {
    // (full U, V: Eigen's thin ones need a dynamic-size matrix)
    Eigen::JacobiSVD<Mat32> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Vector2d s = svd.singularValues();
    for (int i = 0; i < 2; ++i) s[i] = std::min(std::max(s[i], smin), smax);
    return svd.matrixU().leftCols<2>() * s.asDiagonal() * svd.matrixV().transpose();
}

Eigen::Vector2d singular_values(const Mat32& F) { return Eigen::JacobiSVD<Mat32>(F).singularValues(); }

// Rounds to float and back, so that reference and library see the same input.
Mat32 as_float(const Mat32& F) { return F.cast<float>().cast<double>(); }

}  // namespace

TEST(ElementMath, ProjectStrainKeepsFWithSingularValuesInRange) {
    Rng r(1);
    double worst = 0;
    for (int n = 0; n < 500; ++n) {
        const Eigen::Matrix3d U = r.rotation();
        const Eigen::Matrix2d Vt = r.rotation2();
        const Eigen::Vector2d s(r.uni(0.85, 1.15), r.uni(0.85, 1.15));
        const Mat32 F = as_float(U.leftCols<2>() * s.asDiagonal() * Vt);
        const Mat32 P = lib_project(F, 0.8f, 1.2f);
        worst = std::max(worst, (P - F).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-5);
    // A pure rotation with smin = smax = 1 (the default) is kept.
    for (int n = 0; n < 200; ++n) {
        const Mat32 F = as_float(r.rotation().leftCols<2>() * r.rotation2());
        EXPECT_LT((lib_project(F, 1.0f, 1.0f) - F).cwiseAbs().maxCoeff(), 1e-5);
    }
    std::printf("[ project_strain ] in-range max |P - F| = %.3g\n", worst);
}

TEST(ElementMath, ProjectStrainMatchesSvd) {
    Rng r(2);
    const float ranges[][2] = {{1.0f, 1.0f}, {0.9f, 1.1f}, {0.5f, 2.0f}, {1.2f, 1.5f}};
    double worst = 0;
    int tested = 0;
    for (const auto& rg : ranges) {
        for (int n = 0; n < 2000; ++n) {
            Mat32 F;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 2; ++j) F(i, j) = r.uni(-1.5, 1.5);
            F = as_float(F);
            const Eigen::Vector2d sv = singular_values(F);
            // The projection is ill-conditioned only where the two singular
            // values straddle a clamp bound while nearly equal, or F nearly
            // rank-deficient with a clamped small singular value (its left
            // singular vector is then undetermined); keep F away from those.
            if (sv[1] < 0.1) continue;
            if (sv[0] - sv[1] < 1e-2) continue;
            ++tested;
            const Mat32 P = lib_project(F, rg[0], rg[1]);
            const Mat32 R = svd_project(F, rg[0], rg[1]);
            const double err = (P - R).cwiseAbs().maxCoeff() / std::max(1.0, F.norm());
            worst = std::max(worst, err);
            ASSERT_LT(err, 1e-5) << "F=\n" << F << "\nlib=\n" << P << "\nsvd=\n" << R << "\nrange " << rg[0] << " "
                                 << rg[1];
        }
    }
    EXPECT_GT(tested, 6000);
    std::printf("[ project_strain ] %d random F: max |P_lib - P_svd| / max(1,|F|) = %.3g\n", tested, worst);
}

namespace {
// F = s1 u1 v1^T + s2 u2 v2^T with random frames, rounded to float.
struct Thin {
    Mat32 F;
    Eigen::Vector3d u1, u2;
    Eigen::Vector2d v1, v2;
};
Thin thin_F(Rng& r, double s1, double s2) {
    const Eigen::Matrix3d U = r.rotation();
    const Eigen::Matrix2d W = r.rotation2();
    Thin t{as_float(s1 * U.col(0) * W.col(0).transpose() + s2 * U.col(1) * W.col(1).transpose()), U.col(0), U.col(1),
           W.col(0), W.col(1)};
    return t;
}
}  // namespace

// Thin (but not collapsed) triangles: still within 1e-4 of the SVD projection.
TEST(ElementMath, ProjectStrainThin) {
    Rng r(3);
    for (double ratio : {0.1, 0.03}) {
        double worst = 0;
        for (int n = 0; n < 500; ++n) {
            const double s1 = r.uni(0.5, 2.0);
            const Thin t = thin_F(r, s1, ratio * s1);
            worst = std::max(worst, (lib_project(t.F, 0.9f, 1.1f) - svd_project(t.F, 0.9, 1.1)).cwiseAbs().maxCoeff());
        }
        EXPECT_LT(worst, 1e-4) << "s2/s1 = " << ratio;
        std::printf("[ project_strain ] s2/s1 = %.2g: max |P_lib - P_svd| = %.3g\n", ratio, worst);
    }
    // F = 0: any frame, but finite with both singular values smin.
    const Mat32 P = lib_project(Mat32::Zero(), 1.0f, 1.0f);
    ASSERT_TRUE(P.allFinite());
    EXPECT_NEAR(singular_values(P)[0], 1.0, 1e-6);
    EXPECT_NEAR(singular_values(P)[1], 1.0, 1e-6);
}

// A (nearly) collapsed triangle: the smaller singular value must come out as
// smin, with u2 unit length and orthogonal to u1, so that the projection
// pushes the triangle back open (s2 must not be taken from sqrt(l2), which
// cancels: see project_strain).
TEST(ElementMath, ProjectStrainNearlyCollapsed) {
    Rng r(33);
    for (double ratio : {1e-3, 1e-4, 0.0}) {
        double worst_sv = 0, worst_svd = 0, worst_map = 0;
        for (int n = 0; n < 300; ++n) {
            const double s1 = r.uni(0.5, 2.0);
            const Thin t = thin_F(r, s1, ratio * s1);
            const Mat32 P = lib_project(t.F, 0.9f, 1.1f);
            ASSERT_TRUE(P.allFinite());
            const double t1 = std::min(std::max(s1, 0.9), 1.1);
            const Eigen::Vector2d sv = singular_values(P);
            // singular values {clamp(s1), clamp(s2) = smin}
            worst_sv = std::max({worst_sv, std::fabs(sv.maxCoeff() - std::max(t1, 0.9)),
                                 std::fabs(sv.minCoeff() - std::min(t1, 0.9))});
            // the kept direction maps as before, the other one orthogonally to it
            worst_map = std::max({worst_map, (P * t.v1 - t1 * t.u1).norm(), std::fabs((P * t.v2).dot(t.u1))});
            if (ratio > 0) worst_svd = std::max(worst_svd, (P - svd_project(t.F, 0.9, 1.1)).cwiseAbs().maxCoeff());
        }
        EXPECT_LT(worst_sv, 1e-3) << "s2/s1 = " << ratio;
        EXPECT_LT(worst_map, 1e-3) << "s2/s1 = " << ratio;
        if (ratio > 0) {
            EXPECT_LT(worst_svd, 1e-3) << "s2/s1 = " << ratio;
        }
        std::printf("[ project_strain ] s2/s1 = %.0e: singular value err %.3g, map err %.3g, svd err %.3g\n", ratio,
                    worst_sv, worst_map, worst_svd);
    }
}

TEST(ElementMath, RestFrameAndGradients) {
    Rng r(4);
    double worst_rest = 0, worst_sum = 0, worst_def = 0;
    for (int n = 0; n < 500; ++n) {
        Eigen::Vector3d X[3];
        double area = 0;
        do {
            for (auto& p : X) p = r.vec(-1, 1);
            area = 0.5 * (X[1] - X[0]).cross(X[2] - X[0]).norm();
        } while (area < 0.05);
        vec3 Xf[3];
        for (int j = 0; j < 3; ++j) {
            Xf[j] = V3(X[j]);
            X[j] = E(Xf[j]);
        }
        area = 0.5 * (X[1] - X[0]).cross(X[2] - X[0]).norm();
        float dinv[4];
        const float a = tc::triangle_rest_frame(Xf[0], Xf[1], Xf[2], dinv);
        EXPECT_NEAR(a, area, 1e-6 * std::max(1.0, area));
        vec2 G[3];
        tc::triangle_gradients(dinv, G);
        double gmax = 0;
        for (const vec2& g : G) gmax = std::max({gmax, std::fabs(double(g.x)), std::fabs(double(g.y))});
        worst_sum = std::max(worst_sum, (std::fabs(double(G[0].x) + G[1].x + G[2].x) +
                                         std::fabs(double(G[0].y) + G[1].y + G[2].y)) / gmax);

        // At rest, F is an isometry of the rest plane: F^T F = I.
        vec3 c0, c1;
        tc::deformation(Xf, G, c0, c1);
        const Mat32 F = from_cols(c0, c1);
        worst_rest = std::max(worst_rest, (F.transpose() * F - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff());

        // Under x = A X + t, F F^T = A Pi A^T with Pi the projector onto the
        // rest plane (independent of the in-plane frame chosen).
        const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() + 0.4 * Eigen::Matrix3d::Random();
        const Eigen::Vector3d t = r.vec(-3, 3);
        vec3 xf[3];
        for (int j = 0; j < 3; ++j) xf[j] = V3(A * X[j] + t);
        tc::deformation(xf, G, c0, c1);
        const Mat32 Fd = from_cols(c0, c1);
        const Eigen::Vector3d nrm = (X[1] - X[0]).cross(X[2] - X[0]).normalized();
        const Eigen::Matrix3d Pi = Eigen::Matrix3d::Identity() - nrm * nrm.transpose();
        worst_def = std::max(worst_def, (Fd * Fd.transpose() - A * Pi * A.transpose()).cwiseAbs().maxCoeff() /
                                            std::max(1.0, A.squaredNorm()));
    }
    EXPECT_LT(worst_rest, 1e-5);
    EXPECT_LT(worst_sum, 1e-6);
    EXPECT_LT(worst_def, 1e-4);
    std::printf("[ rest frame ] max |F^T F - I| at rest = %.3g, max |sum G|/|G| = %.3g, max deformed err = %.3g\n",
                worst_rest, worst_sum, worst_def);

    // A degenerate triangle gives area 0 and a zero frame (no NaN).
    float dinv[4] = {7, 7, 7, 7};
    EXPECT_EQ(tc::triangle_rest_frame(vec3{0, 0, 0}, vec3{1, 1, 1}, vec3{2, 2, 2}, dinv), 0.0f);
    for (float d : dinv) EXPECT_EQ(d, 0.0f);
}

namespace {
// cot of the angle at p in triangle (p, q, r), in double.
double cot_at(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
    const Eigen::Vector3d a = q - p, b = r - p;
    return a.dot(b) / a.cross(b).norm();
}
// Bergou et al. 2006 / Wardetzky et al. 2007 hinge weights over edge x0-x1.
void reference_hinge(const Eigen::Vector3d x[4], double K[4]) {
    const double a1 = cot_at(x[0], x[1], x[2]), b1 = cot_at(x[1], x[0], x[2]);  // face 1 at x0, x1
    const double a2 = cot_at(x[0], x[1], x[3]), b2 = cot_at(x[1], x[0], x[3]);  // face 2 at x0, x1
    K[0] = b1 + b2;
    K[1] = a1 + a2;
    K[2] = -a1 - b1;
    K[3] = -a2 - b2;
}
}  // namespace

TEST(ElementMath, HingeWeights) {
    Rng r(5);
    double worst_ref = 0, worst_sum = 0, worst_flat = 0;
    for (int n = 0; n < 500; ++n) {
        // A hinge over edge (0,0,0)-(1,0,0) (randomly placed), opposite vertices on
        // either side, folded by a random dihedral angle (0 = flat).
        const bool flat = n % 2 == 0;
        const double fold = flat ? 0.0 : r.uni(-2.5, 2.5);
        Eigen::Vector3d loc[4] = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                  Eigen::Vector3d(r.uni(-0.3, 1.3), r.uni(0.3, 1.2), 0),
                                  Eigen::Vector3d(r.uni(-0.3, 1.3), -r.uni(0.3, 1.2), 0)};
        loc[3] = Eigen::AngleAxisd(fold, Eigen::Vector3d::UnitX()) * loc[3];
        const Eigen::Matrix3d R = r.rotation();
        const Eigen::Vector3d t = r.vec(-2, 2);
        const double scale = r.uni(0.1, 2.0);
        Eigen::Vector3d x[4];
        vec3 xf[4];
        for (int i = 0; i < 4; ++i) {
            xf[i] = V3(R * (scale * loc[i]) + t);
            x[i] = E(xf[i]);
        }
        float K[4];
        const float area_sum = tc::hinge_weights(xf[0], xf[1], xf[2], xf[3], K);
        double Kr[4];
        reference_hinge(x, Kr);
        double kmax = 0;
        for (int i = 0; i < 4; ++i) {
            kmax = std::max(kmax, std::fabs(Kr[i]));
            worst_ref = std::max(worst_ref, std::fabs(K[i] - Kr[i]) / std::max(1.0, std::fabs(Kr[i])));
        }
        worst_sum = std::max(worst_sum, std::fabs(double(K[0]) + K[1] + K[2] + K[3]) / kmax);
        const double ref_area = 0.5 * ((x[1] - x[0]).cross(x[2] - x[0]).norm() + (x[1] - x[0]).cross(x[3] - x[0]).norm());
        EXPECT_NEAR(area_sum, ref_area, 1e-5 * ref_area);
        if (flat) {
            // sum K_i x_i = 0 for a flat hinge (relative to the size of the terms)
            Eigen::Vector3d q = Eigen::Vector3d::Zero();
            double mag = 0;
            for (int i = 0; i < 4; ++i) {
                q += double(K[i]) * (x[i] - x[0]);  // translation-free form
                mag += std::fabs(K[i]) * (x[i] - x[0]).norm();
            }
            worst_flat = std::max(worst_flat, q.norm() / mag);
            // the same with absolute positions: exact up to rounding of sum K
            Eigen::Vector3d qa = Eigen::Vector3d::Zero();
            for (int i = 0; i < 4; ++i) qa += double(K[i]) * x[i];
            EXPECT_LT(qa.norm(), 1e-5 * kmax * (1.0 + t.norm() + scale));
        } else {
            // A folded hinge has non-zero curvature, normal-ish to the edge.
            Eigen::Vector3d q = Eigen::Vector3d::Zero();
            for (int i = 0; i < 4; ++i) q += Kr[i] * x[i];
            EXPECT_GT(q.norm(), 1e-3 * scale * std::fabs(fold) * 0.1);
            EXPECT_LT(std::fabs(q.dot((x[1] - x[0]).normalized())), 1e-6 * (1 + q.norm()));
        }
    }
    EXPECT_LT(worst_ref, 1e-4);
    EXPECT_LT(worst_sum, 1e-6);
    EXPECT_LT(worst_flat, 1e-6);
    std::printf("[ hinge ] max rel |K - K_ref| = %.3g, max |sum K|/|K| = %.3g, flat |q|/sum|K||x| = %.3g\n",
                worst_ref, worst_sum, worst_flat);
}
