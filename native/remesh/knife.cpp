// knife.cpp - building the cutting ribbon from a blade or a screen-space drag,
// and trimming it to the cloth (knife_bounds.h).
#include "remesh/knife.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "remesh/knife_bounds.h"

namespace tc {

Knife knife_from_blade(const vec3* points, uint32_t count, vec3 blade) {
    Knife k;
    k.a.reserve(count);
    k.b.reserve(count);
    for (uint32_t i = 0; i < count; ++i) {
        k.a.push_back(points[i] - blade);
        k.b.push_back(points[i] + blade);
    }
    k.given.assign(points, points + count);
    return k;
}

Knife without_repeats(const Knife& k) {
    Knife out = k;
    out.a.clear();
    out.b.clear();
    std::vector<vec3> given;
    // a pair repeats the one before if its middle and its half-blade do (the
    // ends alone would not tell two points apart on a blade of 1e12)
    auto mid = [](vec3 a, vec3 b) { return a * 0.5f + b * 0.5f; };
    auto half = [](vec3 a, vec3 b) { return b * 0.5f - a * 0.5f; };
    for (uint32_t j = 0; j < k.size(); ++j) {
        if (!out.a.empty() && same_point(mid(out.a.back(), out.b.back()), mid(k.a[j], k.b[j])) &&
            same_point(half(out.a.back(), out.b.back()), half(k.a[j], k.b[j]))) {
            // a repeat: dropped, but the knife's last pair replaces the one
            // it repeats (unless that is the first: then it is a point)
            if (j + 1 < k.size() || out.a.size() == 1) continue;
            out.a.pop_back();
            out.b.pop_back();
            if (!given.empty()) given.pop_back();
        }
        out.a.push_back(k.a[j]);
        out.b.push_back(k.b[j]);
        if (j < k.given.size()) given.push_back(k.given[j]);
    }
    if (!k.given.empty()) {
        given.front() = k.given.front();
        given.back() = k.given.back();
    }
    out.given = given.size() == out.a.size() ? given : k.given;
    return out;
}

namespace {
// Inverse of a 4x4 matrix (column-major) by cofactors, in double.
bool invert4(const float m[16], double inv[16]) {
    double a[16];
    for (int i = 0; i < 16; ++i) a[i] = m[i];
    inv[0] = a[5] * a[10] * a[15] - a[5] * a[11] * a[14] - a[9] * a[6] * a[15] + a[9] * a[7] * a[14] +
             a[13] * a[6] * a[11] - a[13] * a[7] * a[10];
    inv[4] = -a[4] * a[10] * a[15] + a[4] * a[11] * a[14] + a[8] * a[6] * a[15] - a[8] * a[7] * a[14] -
             a[12] * a[6] * a[11] + a[12] * a[7] * a[10];
    inv[8] = a[4] * a[9] * a[15] - a[4] * a[11] * a[13] - a[8] * a[5] * a[15] + a[8] * a[7] * a[13] +
             a[12] * a[5] * a[11] - a[12] * a[7] * a[9];
    inv[12] = -a[4] * a[9] * a[14] + a[4] * a[10] * a[13] + a[8] * a[5] * a[14] - a[8] * a[6] * a[13] -
              a[12] * a[5] * a[10] + a[12] * a[6] * a[9];
    inv[1] = -a[1] * a[10] * a[15] + a[1] * a[11] * a[14] + a[9] * a[2] * a[15] - a[9] * a[3] * a[14] -
             a[13] * a[2] * a[11] + a[13] * a[3] * a[10];
    inv[5] = a[0] * a[10] * a[15] - a[0] * a[11] * a[14] - a[8] * a[2] * a[15] + a[8] * a[3] * a[14] +
             a[12] * a[2] * a[11] - a[12] * a[3] * a[10];
    inv[9] = -a[0] * a[9] * a[15] + a[0] * a[11] * a[13] + a[8] * a[1] * a[15] - a[8] * a[3] * a[13] -
             a[12] * a[1] * a[11] + a[12] * a[3] * a[9];
    inv[13] = a[0] * a[9] * a[14] - a[0] * a[10] * a[13] - a[8] * a[1] * a[14] + a[8] * a[2] * a[13] +
              a[12] * a[1] * a[10] - a[12] * a[2] * a[9];
    inv[2] = a[1] * a[6] * a[15] - a[1] * a[7] * a[14] - a[5] * a[2] * a[15] + a[5] * a[3] * a[14] +
             a[13] * a[2] * a[7] - a[13] * a[3] * a[6];
    inv[6] = -a[0] * a[6] * a[15] + a[0] * a[7] * a[14] + a[4] * a[2] * a[15] - a[4] * a[3] * a[14] -
             a[12] * a[2] * a[7] + a[12] * a[3] * a[6];
    inv[10] = a[0] * a[5] * a[15] - a[0] * a[7] * a[13] - a[4] * a[1] * a[15] + a[4] * a[3] * a[13] +
              a[12] * a[1] * a[7] - a[12] * a[3] * a[5];
    inv[14] = -a[0] * a[5] * a[14] + a[0] * a[6] * a[13] + a[4] * a[1] * a[14] - a[4] * a[2] * a[13] -
              a[12] * a[1] * a[6] + a[12] * a[2] * a[5];
    inv[3] = -a[1] * a[6] * a[11] + a[1] * a[7] * a[10] + a[5] * a[2] * a[11] - a[5] * a[3] * a[10] -
             a[9] * a[2] * a[7] + a[9] * a[3] * a[6];
    inv[7] = a[0] * a[6] * a[11] - a[0] * a[7] * a[10] - a[4] * a[2] * a[11] + a[4] * a[3] * a[10] +
             a[8] * a[2] * a[7] - a[8] * a[3] * a[6];
    inv[11] = -a[0] * a[5] * a[11] + a[0] * a[7] * a[9] + a[4] * a[1] * a[11] - a[4] * a[3] * a[9] -
              a[8] * a[1] * a[7] + a[8] * a[3] * a[5];
    inv[15] = a[0] * a[5] * a[10] - a[0] * a[6] * a[9] - a[4] * a[1] * a[10] + a[4] * a[2] * a[9] +
              a[8] * a[1] * a[6] - a[8] * a[2] * a[5];
    const double det = a[0] * inv[0] + a[1] * inv[4] + a[2] * inv[8] + a[3] * inv[12];
    if (!(std::fabs(det) > 1e-30) || !std::isfinite(det)) return false;
    for (int i = 0; i < 16; ++i) inv[i] /= det;
    return true;
}

// The homogeneous point of NDC (x, y, z): its w is positive in front of the
// camera (for any projection whose clip w grows with the distance ahead).
void unproject_h(const double inv[16], double x, double y, double z, double r[4]) {
    const double c[4] = {x, y, z, 1.0};
    for (int row = 0; row < 4; ++row)
        r[row] = inv[row] * c[0] + inv[4 + row] * c[1] + inv[8 + row] * c[2] + inv[12 + row] * c[3];
}

bool unproject(const double inv[16], double x, double y, double z, vec3& out) {
    double r[4];
    unproject_h(inv, x, y, z, r);
    if (!(std::fabs(r[3]) > 1e-30)) return false;
    out = vec3{float(r[0] / r[3]), float(r[1] / r[3]), float(r[2] / r[3])};
    return is_finite(out);
}
}  // namespace

bool knife_from_screen(const float view_proj[16], const vec2* pts, uint32_t count, Knife& out) {
    double inv[16];
    if (!invert4(view_proj, inv)) return false;
    Knife k;
    for (uint32_t i = 0; i < count; ++i) {
        // The ray's near end is the depth end with the larger w (z = -1 for a
        // usual matrix, 1 for a reversed-Z one). A far end at or past infinity
        // (an infinite far plane: w = 0 there) is brought in to where w is
        // kFarW of the near end's: kFarW^-1 times the near distance away.
        constexpr double kFarW = 1e-4;
        double h0[4], h1[4];
        unproject_h(inv, pts[i].x, pts[i].y, -1.0, h0);
        unproject_h(inv, pts[i].x, pts[i].y, 1.0, h1);
        const bool near_first = h0[3] >= h1[3];
        const double zn = near_first ? -1.0 : 1.0, wn = near_first ? h0[3] : h1[3], wf = near_first ? h1[3] : h0[3];
        if (!(wn > 0.0)) return false;  // the ray has no point in front of the camera
        double zf = -zn;
        if (!(wf > kFarW * wn)) zf = zn + (zf - zn) * ((1.0 - kFarW) * wn / (wn - wf));
        vec3 n, f;
        if (!unproject(inv, pts[i].x, pts[i].y, zn, n) || !unproject(inv, pts[i].x, pts[i].y, zf, f)) return false;
        k.a.push_back(n);
        k.b.push_back(f);
        k.given.push_back(vec3{pts[i].x, pts[i].y, 0.0f});
    }
    k.screen = true;
    out = std::move(k);
    return true;
}

InnerSegments knife_inner_segments(const Knife& k) {
    InnerSegments s;
    const uint32_t n = k.size();
    if (n < 2) return s;
    auto line = [&](uint32_t j) {
        s.p.push_back(k.a[j]);
        s.q.push_back(k.b[j]);
    };
    auto normal = [&](uint32_t j) {
        const vec3 d = (k.a[j + 1] + k.b[j + 1]) * 0.5f - (k.a[j] + k.b[j]) * 0.5f;
        const vec3 c = cross(k.b[j] - k.a[j], d);
        const float l = length(c);
        return l > 0.0f ? c * (1.0f / l) : c;
    };
    if (k.start_vertex == kNone) {
        s.start_line = uint32_t(s.p.size());
        line(0);
    }
    for (uint32_t j = 1; j + 1 < n; ++j)
        if (dot(normal(j - 1), normal(j)) < 0.99996f) line(j);  // turns by more than about half a degree
    if (k.end_vertex == kNone) {
        s.end_line = uint32_t(s.p.size());
        line(n - 1);
    }
    for (uint32_t j = 0; j + 1 < n; ++j) {
        s.p.push_back(k.a[j]);
        s.q.push_back(k.a[j + 1]);
        s.p.push_back(k.b[j]);
        s.q.push_back(k.b[j + 1]);
    }
    return s;
}

bool knife_lines_parallel(const Knife& k) {
    if (k.size() == 0) return false;
    // halves, and their components compared one by one: a blade near FLT_MAX
    // must not overflow on the way
    const vec3 h0 = k.b[0] * 0.5f - k.a[0] * 0.5f;
    const float tol = 1e-5f * maxf(fabsf(h0.x), maxf(fabsf(h0.y), fabsf(h0.z)));
    for (uint32_t j = 1; j < k.size(); ++j) {
        const vec3 e = (k.b[j] * 0.5f - k.a[j] * 0.5f) - h0;
        if (!(fabsf(e.x) <= tol && fabsf(e.y) <= tol && fabsf(e.z) <= tol)) return false;  // the same blade, to rounding
    }
    return true;
}

bool clip_knife_to_box(Knife& k, const Box& box) {
    // In double, about each line's middle m_j = (a_j + b_j) / 2 (exact for a
    // blade knife, however long the blade) along the unit blade direction u:
    // the line spans s in [-L, L] and comes nearest the box's centre c at
    // s_j = (c - m_j).u, so only s within R of [min s_j, max s_j] matters.
    const double c[3] = {0.5 * (double(box.lo.x) + box.hi.x), 0.5 * (double(box.lo.y) + box.hi.y),
                         0.5 * (double(box.lo.z) + box.hi.z)};
    const double ex = double(box.hi.x) - box.lo.x, ey = double(box.hi.y) - box.lo.y, ez = double(box.hi.z) - box.lo.z;
    const double R = 0.5 * std::sqrt(ex * ex + ey * ey + ez * ez) * 1.01 + 1e-6;
    const double h[3] = {0.5 * (double(k.b[0].x) - k.a[0].x), 0.5 * (double(k.b[0].y) - k.a[0].y),
                         0.5 * (double(k.b[0].z) - k.a[0].z)};
    const double L = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    if (!(L > 0.0) || !std::isfinite(L)) return false;
    const double u[3] = {h[0] / L, h[1] / L, h[2] / L};
    std::vector<double> m(3 * k.size());
    double lo = 1e300, hi = -1e300;
    for (uint32_t j = 0; j < k.size(); ++j) {
        m[3 * j] = 0.5 * (double(k.a[j].x) + k.b[j].x);
        m[3 * j + 1] = 0.5 * (double(k.a[j].y) + k.b[j].y);
        m[3 * j + 2] = 0.5 * (double(k.a[j].z) + k.b[j].z);
        const double s = (c[0] - m[3 * j]) * u[0] + (c[1] - m[3 * j + 1]) * u[1] + (c[2] - m[3 * j + 2]) * u[2];
        lo = std::min(lo, s - R);
        hi = std::max(hi, s + R);
    }
    lo = std::max(lo, -L);
    hi = std::min(hi, L);
    if (!(lo < hi)) return false;
    for (uint32_t j = 0; j < k.size(); ++j) {
        auto at = [&](double s) {
            return vec3{float(m[3 * j] + s * u[0]), float(m[3 * j + 1] + s * u[1]), float(m[3 * j + 2] + s * u[2])};
        };
        k.a[j] = at(lo);
        k.b[j] = at(hi);
    }
    return true;
}

}  // namespace tc
