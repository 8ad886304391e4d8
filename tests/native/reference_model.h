// reference_model.h - an independent double-precision model of the energy the
// projective-dynamics solver minimises, built from the rest mesh with Eigen
// only (no library code): lumped masses, per-face stretch operators with their
// own in-plane frame, cotangent bending hinges, the elastic energy, and the
// exact minimiser of one implicit step by local-global iteration with a
// sparse Cholesky factorisation of the constant global matrix.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <map>
#include <utility>
#include <vector>

#include "test_support.h"

namespace tc_test {

struct RefModel {
    using Mat32 = Eigen::Matrix<double, 3, 2>;
    struct Face {
        int v[3];
        Eigen::Vector2d G[3];  // F = sum_j x_j G_j^T
        double area, weight;
    };
    struct Hinge {
        int v[4];  // edge endpoints, then the two opposite vertices
        double K[4];
        double rest_len, weight;
    };
    int V = 0;
    std::vector<Face> faces;
    std::vector<Hinge> hinges;
    std::vector<double> mass;
    double smin = 1, smax = 1;
    // Terms switched on in the energy (for sensitivity checks).
    bool use_stretch = true, use_bend = true;

    RefModel(const tc::HostMesh& m, const tc::SolverParams& p) {
        V = int(m.positions.size());
        smin = p.strain_min;
        smax = p.strain_max;
        mass = lumped_masses(m, p.density);
        const int F = int(m.faces.size() / 3);
        std::map<std::pair<int, int>, std::vector<int>> edge_faces;
        for (int f = 0; f < F; ++f) {
            Face fc;
            Eigen::Vector3d X[3];
            for (int k = 0; k < 3; ++k) {
                fc.v[k] = int(m.faces[3 * f + k]);
                X[k] = E(m.positions[fc.v[k]]);
            }
            // Own frame: first axis along X2 - X0 (the library uses X1 - X0;
            // the energy does not depend on the in-plane frame).
            const Eigen::Vector3d d1 = X[1] - X[0], d2 = X[2] - X[0];
            const Eigen::Vector3d n = d1.cross(d2);
            fc.area = 0.5 * n.norm();
            const Eigen::Vector3d ax = d2.normalized(), ay = n.normalized().cross(ax);
            Eigen::Matrix2d Dm;
            Dm << d1.dot(ax), d2.dot(ax), d1.dot(ay), d2.dot(ay);
            const Eigen::Matrix2d Di = Dm.inverse();  // F = [x1-x0, x2-x0] Di
            fc.G[1] = Di.row(0).transpose();
            fc.G[2] = Di.row(1).transpose();
            fc.G[0] = -(fc.G[1] + fc.G[2]);
            fc.weight = p.stretch_stiffness * fc.area;
            faces.push_back(fc);
            for (int k = 0; k < 3; ++k) {
                int a = fc.v[(k + 1) % 3], b = fc.v[(k + 2) % 3];
                if (a > b) std::swap(a, b);
                edge_faces[{a, b}].push_back(f);
            }
        }
        auto cot_at = [](const Eigen::Vector3d& p0, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
            const Eigen::Vector3d a = q - p0, b = r - p0;
            return a.dot(b) / a.cross(b).norm();
        };
        for (const auto& kv : edge_faces) {
            if (kv.second.size() != 2) continue;
            Hinge h;
            h.v[0] = kv.first.first;
            h.v[1] = kv.first.second;
            for (int s = 0; s < 2; ++s) {
                const Face& fc = faces[kv.second[s]];
                for (int k = 0; k < 3; ++k)
                    if (fc.v[k] != h.v[0] && fc.v[k] != h.v[1]) h.v[2 + s] = fc.v[k];
            }
            Eigen::Vector3d X[4];
            for (int i = 0; i < 4; ++i) X[i] = E(m.positions[h.v[i]]);
            const double a1 = cot_at(X[0], X[1], X[2]), b1 = cot_at(X[1], X[0], X[2]);
            const double a2 = cot_at(X[0], X[1], X[3]), b2 = cot_at(X[1], X[0], X[3]);
            h.K[0] = b1 + b2;
            h.K[1] = a1 + a2;
            h.K[2] = -a1 - b1;
            h.K[3] = -a2 - b2;
            Eigen::Vector3d q = Eigen::Vector3d::Zero();
            for (int i = 0; i < 4; ++i) q += h.K[i] * X[i];
            h.rest_len = q.norm();
            const double area_sum = faces[kv.second[0]].area + faces[kv.second[1]].area;
            h.weight = p.bend_stiffness * 3.0 / area_sum;
            hinges.push_back(h);
        }
    }

    Mat32 deformation(const Face& f, const std::vector<Eigen::Vector3d>& x) const {
        Mat32 F = Mat32::Zero();
        for (int j = 0; j < 3; ++j) F += x[f.v[j]] * f.G[j].transpose();
        return F;
    }
    Mat32 project(const Mat32& F) const {
        // (full U, V: Eigen's thin ones need a dynamic-size matrix)
        Eigen::JacobiSVD<Mat32> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Eigen::Vector2d s = svd.singularValues();
        for (int i = 0; i < 2; ++i) s[i] = std::min(std::max(s[i], smin), smax);
        return svd.matrixU().leftCols<2>() * s.asDiagonal() * svd.matrixV().transpose();
    }
    Eigen::Vector3d curvature(const Hinge& h, const std::vector<Eigen::Vector3d>& x) const {
        Eigen::Vector3d q = Eigen::Vector3d::Zero();
        for (int i = 0; i < 4; ++i) q += h.K[i] * x[h.v[i]];
        return q;
    }
    Eigen::Vector3d project(const Hinge& h, const Eigen::Vector3d& q) const {
        const double l = q.norm();
        return l > 1e-12 ? Eigen::Vector3d(q * (h.rest_len / l)) : q;
    }

    double stretch_energy(const std::vector<Eigen::Vector3d>& x) const {
        double e = 0;
        for (const Face& f : faces) {
            const Mat32 F = deformation(f, x);
            e += 0.5 * f.weight * (F - project(F)).squaredNorm();
        }
        return e;
    }
    double bend_energy(const std::vector<Eigen::Vector3d>& x) const {
        double e = 0;
        for (const Hinge& h : hinges) {
            const Eigen::Vector3d q = curvature(h, x);
            e += 0.5 * h.weight * (q - project(h, q)).squaredNorm();
        }
        return e;
    }
    double elastic_energy(const std::vector<Eigen::Vector3d>& x) const {
        return (use_stretch ? stretch_energy(x) : 0.0) + (use_bend ? bend_energy(x) : 0.0);
    }

    // Inertial target s = x + dt v + dt^2 (g + f/m); pinned vertices: their target.
    std::vector<Eigen::Vector3d> inertial_target(const tc::ClothSnapshot& s0, const tc::SolverParams& p,
                                                 double dt) const {
        std::vector<Eigen::Vector3d> s(V);
        for (int i = 0; i < V; ++i) {
            if (s0.pinned[i]) {
                s[i] = E(s0.pin_target[i]);
                continue;
            }
            const Eigen::Vector3d acc = E(p.gravity) + E(s0.force[i]) / mass[i];
            s[i] = E(s0.x[i]) + dt * E(s0.v[i]) + dt * dt * acc;
        }
        return s;
    }

    // Minimiser of sum m/(2dt^2)|x - s|^2 + elastic_energy(x) over the free
    // vertices (pinned ones held at s), by local-global iteration from s.
    struct Solution {
        std::vector<Eigen::Vector3d> x;
        int iterations = 0;
        double last_change = 0;
        double gradient_norm = 0;  // |dE/dx| over free vertices at the result
    };
    Solution solve_step(const std::vector<Eigen::Vector3d>& s, const std::vector<uint32_t>& pinned, double dt,
                        double tol = 1e-9, int max_iter = 200000) const {
        const double inv_dt2 = 1.0 / (dt * dt);
        // Free-vertex numbering.
        std::vector<int> idx(V, -1);
        int n = 0;
        for (int i = 0; i < V; ++i)
            if (!pinned[i]) idx[i] = n++;
        // Constant global matrix (the same for x, y and z) over all vertices.
        std::vector<Eigen::Triplet<double>> trip;
        for (int i = 0; i < V; ++i) trip.emplace_back(i, i, mass[i] * inv_dt2);
        if (use_stretch)
            for (const Face& f : faces)
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b) trip.emplace_back(f.v[a], f.v[b], f.weight * f.G[a].dot(f.G[b]));
        if (use_bend)
            for (const Hinge& h : hinges)
                for (int a = 0; a < 4; ++a)
                    for (int b = 0; b < 4; ++b) trip.emplace_back(h.v[a], h.v[b], h.weight * h.K[a] * h.K[b]);
        Eigen::SparseMatrix<double> A(V, V);
        A.setFromTriplets(trip.begin(), trip.end());
        // Partition into free-free (factorised) and free-pinned blocks.
        std::vector<Eigen::Triplet<double>> tff, tfp;
        for (int k = 0; k < A.outerSize(); ++k)
            for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it) {
                const int r = int(it.row()), c = int(it.col());
                if (idx[r] < 0) continue;
                if (idx[c] >= 0)
                    tff.emplace_back(idx[r], idx[c], it.value());
                else
                    tfp.emplace_back(idx[r], c, it.value());
            }
        Eigen::SparseMatrix<double> Aff(n, n), Afp(n, V);
        Aff.setFromTriplets(tff.begin(), tff.end());
        Afp.setFromTriplets(tfp.begin(), tfp.end());
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Aff);
        Solution sol;
        sol.x = s;
        if (ldlt.info() != Eigen::Success) return sol;
        Eigen::MatrixXd Xp = Eigen::MatrixXd::Zero(V, 3);  // pinned positions
        for (int i = 0; i < V; ++i)
            if (idx[i] < 0) Xp.row(i) = s[i].transpose();
        const Eigen::MatrixXd pin_rhs = Afp * Xp;

        std::vector<Eigen::Vector3d>& x = sol.x;
        for (int it = 0; it < max_iter; ++it) {
            const Eigen::MatrixXd b = rhs(s, x, inv_dt2);  // V x 3
            Eigen::MatrixXd bf(n, 3);
            for (int i = 0; i < V; ++i)
                if (idx[i] >= 0) bf.row(idx[i]) = b.row(i);
            const Eigen::MatrixXd xf = ldlt.solve(bf - pin_rhs);
            double change = 0;
            for (int i = 0; i < V; ++i)
                if (idx[i] >= 0) {
                    const Eigen::Vector3d xn = xf.row(idx[i]).transpose();
                    change = std::max(change, (xn - x[i]).cwiseAbs().maxCoeff());
                    x[i] = xn;
                }
            sol.iterations = it + 1;
            sol.last_change = change;
            if (change < tol) break;
        }
        // Gradient of the full energy at the result (envelope theorem: the
        // projections are held fixed).
        const std::vector<Eigen::Vector3d> g = gradient(s, x, inv_dt2);
        double gn = 0;
        for (int i = 0; i < V; ++i)
            if (idx[i] >= 0) gn += g[i].squaredNorm();
        sol.gradient_norm = std::sqrt(gn);
        return sol;
    }

    // Right-hand side M/dt^2 s + sum w A^T p of the global step, projections at x.
    Eigen::MatrixXd rhs(const std::vector<Eigen::Vector3d>& s, const std::vector<Eigen::Vector3d>& x,
                        double inv_dt2) const {
        Eigen::MatrixXd b(V, 3);
        for (int i = 0; i < V; ++i) b.row(i) = (mass[i] * inv_dt2 * s[i]).transpose();
        if (use_stretch)
            for (const Face& f : faces) {
                const Mat32 P = project(deformation(f, x));
                for (int a = 0; a < 3; ++a) b.row(f.v[a]) += (f.weight * (P * f.G[a])).transpose();
            }
        if (use_bend)
            for (const Hinge& h : hinges) {
                const Eigen::Vector3d pq = project(h, curvature(h, x));
                for (int a = 0; a < 4; ++a) b.row(h.v[a]) += (h.weight * h.K[a] * pq).transpose();
            }
        return b;
    }

    std::vector<Eigen::Vector3d> gradient(const std::vector<Eigen::Vector3d>& s,
                                          const std::vector<Eigen::Vector3d>& x, double inv_dt2) const {
        std::vector<Eigen::Vector3d> g(V);
        for (int i = 0; i < V; ++i) g[i] = mass[i] * inv_dt2 * (x[i] - s[i]);
        if (use_stretch)
            for (const Face& f : faces) {
                const Mat32 F = deformation(f, x);
                const Mat32 R = F - project(F);
                for (int a = 0; a < 3; ++a) g[f.v[a]] += f.weight * (R * f.G[a]);
            }
        if (use_bend)
            for (const Hinge& h : hinges) {
                const Eigen::Vector3d q = curvature(h, x);
                const Eigen::Vector3d r = q - project(h, q);
                for (int a = 0; a < 4; ++a) g[h.v[a]] += h.weight * h.K[a] * r;
            }
        return g;
    }
};

inline std::vector<Eigen::Vector3d> to_eigen(const std::vector<vec3>& a) {
    std::vector<Eigen::Vector3d> r(a.size());
    for (size_t i = 0; i < a.size(); ++i) r[i] = E(a[i]);
    return r;
}

inline double max_abs_diff(const std::vector<vec3>& a, const std::vector<Eigen::Vector3d>& b) {
    double m = 0;
    for (size_t i = 0; i < a.size(); ++i) m = std::max(m, (E(a[i]) - b[i]).cwiseAbs().maxCoeff());
    return m;
}
inline double max_abs_diff(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
    double m = 0;
    for (size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).cwiseAbs().maxCoeff());
    return m;
}
inline double l2_norm_diff(const std::vector<vec3>& a, const std::vector<Eigen::Vector3d>& b) {
    double m = 0;
    for (size_t i = 0; i < a.size(); ++i) m += (E(a[i]) - b[i]).squaredNorm();
    return std::sqrt(m);
}

}  // namespace tc_test
