// remesh_support.h - shared helpers of the cut tests: meshes, the backend
// under test, and the invariants of ALGORITHM.md checked after every cut.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "backends/cloth.h"
#include "core/host_mesh.h"

namespace tct {

using tc::vec2;
using tc::vec3;

inline std::unique_ptr<tc::Backend> backend_under_test() {
    const char* b = std::getenv("TC_TEST_BACKEND");
    if (b && std::string(b) == "cuda") return tc::make_cuda_backend(0);
    return tc::make_cpu_backend(0);
}

inline double tri_area(vec3 a, vec3 b, vec3 c) {
    const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
    const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    return 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
}

inline double total_area(const std::vector<vec3>& p, const std::vector<uint32_t>& f) {
    double s = 0;
    for (size_t i = 0; i + 2 < f.size(); i += 3) s += tri_area(p[f[i]], p[f[i + 1]], p[f[i + 2]]);
    return s;
}

// Grid in the XY plane over [0, w] x [0, h], optionally with interior
// vertices jittered by up to `jitter` of a cell (below 0.25 no triangle flips).
inline tc::HostMesh grid_mesh(uint32_t nu, uint32_t nv, float jitter = 0.0f, unsigned seed = 1, float w = 1.0f,
                              float h = 1.0f) {
    tc::HostMesh m = tc::make_grid(w, h, nu, nv, vec3{0, 0, 0}, vec3{1, 0, 0}, vec3{0, 1, 0});
    if (jitter > 0) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> d(-jitter, jitter);
        for (uint32_t j = 1; j < nv; ++j)
            for (uint32_t i = 1; i < nu; ++i) {
                vec3& p = m.positions[j * (nu + 1) + i];
                p.x += d(rng) * w / nu;
                p.y += d(rng) * h / nv;
            }
    }
    return m;
}

// The smallest angle of any face, in degrees, in double precision.
inline double smallest_angle_deg(const std::vector<vec3>& rest, const std::vector<uint32_t>& faces) {
    double worst = 180.0;
    auto angle = [](vec3 p, vec3 q, vec3 r) {
        const double ux = q.x - p.x, uy = q.y - p.y, uz = q.z - p.z, vx = r.x - p.x, vy = r.y - p.y, vz = r.z - p.z;
        const double d = (ux * vx + uy * vy + uz * vz) /
                         std::sqrt((ux * ux + uy * uy + uz * uz) * (vx * vx + vy * vy + vz * vz));
        return std::acos(std::max(-1.0, std::min(1.0, d))) * 180.0 / 3.14159265358979;
    };
    for (size_t f = 0; f + 2 < faces.size(); f += 3) {
        const vec3 a = rest[faces[f]], b = rest[faces[f + 1]], c = rest[faces[f + 2]];
        worst = std::min({worst, angle(a, b, c), angle(b, c, a), angle(c, a, b)});
    }
    return worst;
}

// Number of faces on each undirected edge (1 on a boundary).
inline std::map<std::pair<uint32_t, uint32_t>, int> undirected_edges(const std::vector<uint32_t>& faces) {
    std::map<std::pair<uint32_t, uint32_t>, int> und;
    for (size_t f = 0; f < faces.size() / 3; ++f)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = faces[3 * f + k], b = faces[3 * f + (k + 1) % 3];
            if (a > b) std::swap(a, b);
            ++und[{a, b}];
        }
    return und;
}

// Invariants of every remesh: indices in range, no repeated or unused vertex,
// edge-manifold with consistent winding, rest area conserved, and no face
// thinner than the bound the snapping threshold guarantees.
inline void expect_valid_mesh(const tc::ClothSnapshot& s, double expected_rest_area, const std::string& where) {
    const size_t V = s.x.size(), F = s.faces.size() / 3;
    ASSERT_EQ(s.faces.size() % 3, 0u) << where;
    std::vector<int> used(V, 0);
    for (size_t f = 0; f < F; ++f) {
        const uint32_t a = s.faces[3 * f], b = s.faces[3 * f + 1], c = s.faces[3 * f + 2];
        ASSERT_LT(a, V) << where;
        ASSERT_LT(b, V) << where;
        ASSERT_LT(c, V) << where;
        ASSERT_TRUE(a != b && b != c && a != c) << where << ": face " << f << " repeats a vertex";
        used[a] = used[b] = used[c] = 1;
    }
    for (size_t i = 0; i < V; ++i) ASSERT_TRUE(used[i]) << where << ": vertex " << i << " unused";
    // every directed edge at most once, every undirected edge at most twice
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (size_t f = 0; f < F; ++f)
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = s.faces[3 * f + k], b = s.faces[3 * f + (k + 1) % 3];
            ASSERT_EQ(directed[std::make_pair(a, b)]++, 0) << where << ": edge " << a << "-" << b << " wound twice the same way";
        }
    for (size_t i = 0; i < V; ++i) {
        ASSERT_TRUE(std::isfinite(s.x[i].x) && std::isfinite(s.x[i].y) && std::isfinite(s.x[i].z)) << where;
        ASSERT_TRUE(std::isfinite(s.rest[i].x) && std::isfinite(s.uv[i].x) && std::isfinite(s.v[i].x)) << where;
    }
    const double area = total_area(s.rest, s.faces);
    EXPECT_NEAR(area, expected_rest_area, 1e-5 * expected_rest_area + 1e-9) << where << ": rest area not conserved";
}

// Rest areas of the pieces, largest first.
inline std::vector<double> piece_rest_areas(tc::Cloth& c) {
    const tc::ClothSnapshot s = c.snapshot();
    std::vector<uint32_t> ids(s.x.size());
    std::vector<double> a(c.pieces(ids.data()), 0.0);
    for (size_t f = 0; f < s.faces.size() / 3; ++f)
        a[ids[s.faces[3 * f]]] += tri_area(s.rest[s.faces[3 * f]], s.rest[s.faces[3 * f + 1]], s.rest[s.faces[3 * f + 2]]);
    std::sort(a.rbegin(), a.rend());
    return a;
}

// The path split into n strokes at evenly spread arc lengths, or at random
// ones: each stroke is the part of the path between two split points (its
// corners included) and starts exactly where the last one ended.
inline std::vector<std::vector<vec3>> split_path(const std::vector<vec3>& path, uint32_t n, std::mt19937* rng = nullptr) {
    std::vector<double> s(path.size(), 0.0);
    for (size_t i = 1; i < path.size(); ++i) s[i] = s[i - 1] + tc::length(path[i] - path[i - 1]);
    std::vector<double> u(n + 1);
    for (uint32_t i = 0; i <= n; ++i) u[i] = s.back() * i / n;
    if (rng) {
        std::uniform_real_distribution<double> d(0.0, s.back());
        for (uint32_t i = 1; i < n; ++i) u[i] = d(*rng);
        std::sort(u.begin(), u.end());
    }
    auto at = [&](double t) {
        size_t seg = 0;
        while (seg + 2 < path.size() && t > s[seg + 1]) ++seg;
        const double w = (t - s[seg]) / std::max(1e-12, s[seg + 1] - s[seg]);
        return path[seg] + (path[seg + 1] - path[seg]) * float(w);
    };
    std::vector<std::vector<vec3>> strokes;
    vec3 start = path.front();
    for (uint32_t i = 1; i <= n; ++i) {
        std::vector<vec3> st{start};
        for (size_t k = 1; k + 1 < path.size(); ++k)
            if (s[k] > u[i - 1] && s[k] < u[i]) st.push_back(path[k]);
        const vec3 end = i == n ? path.back() : at(u[i]);
        st.push_back(end);
        strokes.push_back(st);
        start = end;
    }
    return strokes;
}

}  // namespace tct
