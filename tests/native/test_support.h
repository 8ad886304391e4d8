// test_support.h - shared helpers of the native test suite: the backend under
// test, a few meshes (grid, jittered grid, irregular disc, shuffled, merged)
// and small conversions.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "backends/cloth.h"
#include "core/error.h"
#include "core/host_mesh.h"
#include "core/math.h"
#include "core/params.h"

namespace tc_test {

using tc::vec2;
using tc::vec3;

// The backend the suite runs on: env TC_TEST_BACKEND = "cpu" (default) or "cuda".
inline std::string test_backend_name() {
    const char* e = std::getenv("TC_TEST_BACKEND");
    return (e && std::string(e) == "cuda") ? "cuda" : "cpu";
}

inline std::unique_ptr<tc::Backend> make_test_backend() {
    if (test_backend_name() == "cuda") return tc::make_cuda_backend(0);
    return tc::make_cpu_backend(2);
}

inline Eigen::Vector3d E(vec3 a) { return Eigen::Vector3d(a.x, a.y, a.z); }
inline vec3 V3(const Eigen::Vector3d& a) { return vec3{float(a.x()), float(a.y()), float(a.z())}; }

inline double max_abs_diff(const std::vector<vec3>& a, const std::vector<vec3>& b) {
    double m = 0.0;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i)
        m = std::max({m, std::fabs(double(a[i].x) - b[i].x), std::fabs(double(a[i].y) - b[i].y),
                      std::fabs(double(a[i].z) - b[i].z)});
    return m;
}

inline tc::HostMesh grid(uint32_t res_u, uint32_t res_v, float w = 1.0f, float h = 1.0f) {
    return tc::make_grid(w, h, res_u, res_v, vec3{0, 0, 0}, vec3{1, 0, 0}, vec3{0, 1, 0});
}

// A grid whose interior vertices are moved in-plane by up to `jitter` of a
// cell, with an optional smooth bulge out of plane (so the rest shape is
// curved and bending hinges have a non-zero rest curvature).
inline tc::HostMesh jittered_grid(uint32_t res, float jitter, uint32_t seed, float bulge = 0.0f) {
    tc::HostMesh m = grid(res, res);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> U(-1.0f, 1.0f);
    const float cell = 1.0f / float(res);
    for (uint32_t j = 0; j <= res; ++j)
        for (uint32_t i = 0; i <= res; ++i) {
            vec3& p = m.positions[j * (res + 1) + i];
            if (i > 0 && i < res) p.x += jitter * cell * U(rng);
            if (j > 0 && j < res) p.y += jitter * cell * U(rng);
            p.z += bulge * std::sin(3.0f * p.x) * std::cos(2.0f * p.y);
        }
    return m;
}

// An irregular disc of radius 1 in the XY plane: a centre vertex and `rings`
// rings of 6r vertices each, rotated randomly against each other, joined by a
// greedy strip between consecutive rings. All triangles wound counter-clockwise.
inline tc::HostMesh irregular_disc(uint32_t rings, uint32_t seed) {
    tc::HostMesh m;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const double pi = 3.14159265358979323846;
    std::vector<uint32_t> start(rings + 1), count(rings + 1);
    std::vector<double> offset(rings + 1, 0.0);
    m.positions.push_back(vec3{0, 0, 0});
    start[0] = 0;
    count[0] = 1;
    for (uint32_t r = 1; r <= rings; ++r) {
        start[r] = uint32_t(m.positions.size());
        count[r] = 6 * r;
        offset[r] = U(rng) * 2.0 * pi / count[r];
        for (uint32_t k = 0; k < count[r]; ++k) {
            const double a = offset[r] + 2.0 * pi * k / count[r];
            const double rad = (double(r) + (r < rings ? 0.25 * (U(rng) - 0.5) : 0.0)) / rings;
            m.positions.push_back(vec3{float(rad * std::cos(a)), float(rad * std::sin(a)), 0.0f});
        }
    }
    auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
        const vec3 pa = m.positions[a], pb = m.positions[b], pc = m.positions[c];
        const double s = (double(pb.x) - pa.x) * (double(pc.y) - pa.y) - (double(pb.y) - pa.y) * (double(pc.x) - pa.x);
        if (s > 0)
            m.faces.insert(m.faces.end(), {a, b, c});
        else
            m.faces.insert(m.faces.end(), {a, c, b});
    };
    for (uint32_t k = 0; k < count[1]; ++k) add(0, start[1] + k, start[1] + (k + 1) % count[1]);
    for (uint32_t r = 2; r <= rings; ++r) {
        const uint32_t ni = count[r - 1], no = count[r];
        auto ang_in = [&](uint32_t i) { return offset[r - 1] + 2.0 * pi * i / ni; };
        auto ang_out = [&](uint32_t j) { return offset[r] + 2.0 * pi * j / no; };
        uint32_t i = 0, j = 0;
        while (i < ni || j < no) {
            const bool adv_in = i < ni && (j == no || ang_in(i + 1) < ang_out(j + 1));
            const uint32_t a = start[r - 1] + i % ni, b = start[r] + j % no;
            if (adv_in) {
                add(a, b, start[r - 1] + (i + 1) % ni);
                ++i;
            } else {
                add(a, b, start[r] + (j + 1) % no);
                ++j;
            }
        }
    }
    m.uvs.resize(m.positions.size());
    for (size_t v = 0; v < m.positions.size(); ++v) m.uvs[v] = vec2{m.positions[v].x, m.positions[v].y};
    return m;
}

// The same surface with vertices renumbered, faces reordered and each face's
// corners rotated (winding kept).
inline tc::HostMesh shuffled(const tc::HostMesh& in, uint32_t seed) {
    std::mt19937 rng(seed);
    const size_t V = in.positions.size(), F = in.faces.size() / 3;
    std::vector<uint32_t> perm(V), order(F);
    std::iota(perm.begin(), perm.end(), 0u);
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(perm.begin(), perm.end(), rng);
    std::shuffle(order.begin(), order.end(), rng);
    tc::HostMesh m;
    m.positions.resize(V);
    m.uvs.resize(in.uvs.size() == V ? V : 0);
    for (size_t v = 0; v < V; ++v) {
        m.positions[perm[v]] = in.positions[v];
        if (!m.uvs.empty()) m.uvs[perm[v]] = in.uvs[v];
    }
    for (size_t f = 0; f < F; ++f) {
        const uint32_t* t = &in.faces[3 * order[f]];
        const uint32_t rot = rng() % 3;
        for (uint32_t k = 0; k < 3; ++k) m.faces.push_back(perm[t[(k + rot) % 3]]);
    }
    return m;
}

// Both meshes in one, b's vertices after a's and moved by `shift`.
inline tc::HostMesh merged(const tc::HostMesh& a, const tc::HostMesh& b, vec3 shift) {
    tc::HostMesh m = a;
    const uint32_t base = uint32_t(a.positions.size());
    for (const vec3& p : b.positions) m.positions.push_back(p + shift);
    if (a.uvs.size() == a.positions.size() && b.uvs.size() == b.positions.size())
        m.uvs.insert(m.uvs.end(), b.uvs.begin(), b.uvs.end());
    else
        m.uvs.clear();
    for (uint32_t i : b.faces) m.faces.push_back(base + i);
    return m;
}

// Per-vertex lumped masses, computed independently: density * (sum of
// incident rest areas) / 3.
inline std::vector<double> lumped_masses(const tc::HostMesh& m, double density) {
    std::vector<double> mass(m.positions.size(), 0.0);
    for (size_t f = 0; f < m.faces.size() / 3; ++f) {
        const Eigen::Vector3d a = E(m.positions[m.faces[3 * f]]), b = E(m.positions[m.faces[3 * f + 1]]),
                              c = E(m.positions[m.faces[3 * f + 2]]);
        const double area = 0.5 * (b - a).cross(c - a).norm();
        for (int k = 0; k < 3; ++k) mass[m.faces[3 * f + k]] += density * area / 3.0;
    }
    return mass;
}

}  // namespace tc_test
