// element_math.h - per-element projective-dynamics math shared by the solver
// kernels, the tests and the direct reference solver: the stretch operator of
// a triangle, its projection onto clamped singular values, and the bending
// hinge weights. Plain functions of their arguments, host and device.
#pragma once

#include "core/math.h"

namespace tc {

// Rest frame of a triangle: returns the inverse of its 2x2 edge matrix
// (row-major, out_dinv[4]) and its area. Shapes: three rest positions in.
TC_HD TC_INLINE float triangle_rest_frame(vec3 X0, vec3 X1, vec3 X2, float out_dinv[4]) {
    const vec3 e1 = X1 - X0, e2 = X2 - X0;
    const vec3 n = cross(e1, e2);
    const float twice_area = length(n);
    const float l1 = length(e1);
    if (!(twice_area > 0.0f) || !(l1 > 0.0f)) {
        out_dinv[0] = out_dinv[1] = out_dinv[2] = out_dinv[3] = 0.0f;
        return 0.0f;
    }
    const vec3 u = e1 * (1.0f / l1);
    const vec3 w = cross(n * (1.0f / twice_area), u);
    // Dm = [[l1, e2.u], [0, e2.w]]
    const float a = l1, b = dot(e2, u), d = dot(e2, w);
    const float inv_det = 1.0f / (a * d);
    out_dinv[0] = d * inv_det;
    out_dinv[1] = -b * inv_det;
    out_dinv[2] = 0.0f;
    out_dinv[3] = a * inv_det;
    return 0.5f * twice_area;
}

// Gradient rows G[j] (2-vectors) of the deformation F = sum_j x_j G[j]^T.
TC_HD TC_INLINE void triangle_gradients(const float dinv[4], vec2 G[3]) {
    G[1] = vec2{dinv[0], dinv[1]};
    G[2] = vec2{dinv[2], dinv[3]};
    G[0] = vec2{-(dinv[0] + dinv[2]), -(dinv[1] + dinv[3])};
}

// F (3x2, as two columns c0, c1) of the triangle's current positions.
TC_HD TC_INLINE void deformation(const vec3 x[3], const vec2 G[3], vec3& c0, vec3& c1) {
    c0 = x[0] * G[0].x + x[1] * G[1].x + x[2] * G[2].x;
    c1 = x[0] * G[0].y + x[1] * G[1].y + x[2] * G[2].y;
}

// Largest singular value s1 of F = [c0 c1] and its right singular vector
// (vx, vy), the principal stretch direction in the rest frame, from the
// eigen-decomposition of F^T F.
TC_HD TC_INLINE float principal_stretch(vec3 c0, vec3 c1, float& vx, float& vy) {
    const float a = dot(c0, c0), b = dot(c0, c1), c = dot(c1, c1);
    const float half_tr = 0.5f * (a + c);
    const float hd = 0.5f * (a - c);
    const float disc = sqrtf(hd * hd + b * b);
    if (disc > 1e-20f) {
        if (hd >= 0.0f) {
            vx = hd + disc;
            vy = b;
        } else {
            vx = b;
            vy = disc - hd;
        }
        const float inv = 1.0f / sqrtf(vx * vx + vy * vy);
        vx *= inv;
        vy *= inv;
    } else {
        vx = 1.0f;
        vy = 0.0f;
    }
    return sqrtf(half_tr + disc);
}

// Projection of a thin F = [c0 c1] (s2 at most a hundredth of s1), by its
// singular vectors, whose error does not grow with s1 / s2 as that of
// project_strain's product form would; a (nearly) collapsed F does not tell
// u2, and any unit vector orthogonal to u1 will do.
TC_HD TC_INLINE void project_strain_thin(vec3 c0, vec3 c1, float smin, float smax, vec3& p0, vec3& p1) {
    float vx, vy;
    const float s1 = principal_stretch(c0, c1, vx, vy);
    // s2 from |c0 x c1| = s1 s2 rather than sqrt(l2): half_tr - disc cancels
    // when the triangle is nearly collapsed, and the noise would pass for a
    // singular value
    const float s2 = s1 > 1e-12f ? length(cross(c0, c1)) / s1 : 0.0f;
    // u1 = F v1 / s1; u2 = F v2 / |F v2| with v2 = (-vy, vx)
    const vec3 f1 = c0 * vx + c1 * vy;
    const vec3 f2 = c0 * (-vy) + c1 * vx;
    vec3 u1, u2;
    if (s1 > 1e-12f) {
        u1 = f1 * (1.0f / length(f1));
    } else {
        u1 = vec3{1.0f, 0.0f, 0.0f};
    }
    const float lf2 = length(f2);
    if (s2 > 1e-5f * s1 && lf2 > 1e-12f) {
        u2 = f2 - u1 * dot(f2, u1);  // orthogonal to u1 to rounding
        u2 = u2 * (1.0f / length(u2));
    } else {
        const vec3 axis = (fabsf(u1.x) < 0.577f) ? vec3{1.0f, 0.0f, 0.0f}
                          : (fabsf(u1.y) < 0.577f) ? vec3{0.0f, 1.0f, 0.0f}
                                                   : vec3{0.0f, 0.0f, 1.0f};
        const vec3 t = cross(u1, axis);
        u2 = t * (1.0f / length(t));
    }
    const float t1 = clampf(s1, smin, smax), t2 = clampf(s2, smin, smax);
    // P = t1 u1 v1^T + t2 u2 v2^T
    p0 = u1 * (t1 * vx) + u2 * (t2 * -vy);
    p1 = u1 * (t1 * vy) + u2 * (t2 * vx);
}

// Projection of F = [c0 c1] onto deformations whose singular values lie in
// [smin, smax]: P = U clamp(S) V^T, computed as P = F M with the symmetric
// 2x2 M = V diag(t1 / s1, t2 / s2) V^T = k2 I + (k1 - k2) v1 v1^T, and
// v1 v1^T = (F^T F - s2^2 I) / (s1^2 - s2^2): three square roots and no
// singular vector, the inner loop of the solver. Its error grows with s1 / s2
// (k2 - k1 times the rounding of v1 v1^T), so it answers false for a thin F
// (s2 at most a hundredth of s1), which takes project_strain_thin. Without a
// branch (every choice a select), so that the CPU backend's batches of faces
// vectorise (backends/pd_frame_team.h); p0 and p1 are garbage where false.
TC_HD TC_INLINE bool project_strain_regular(vec3 c0, vec3 c1, float smin, float smax, vec3& p0, vec3& p1) {
    const float a = dot(c0, c0), b = dot(c0, c1), c = dot(c1, c1);
    const float half_tr = 0.5f * (a + c), hd = 0.5f * (a - c);
    const float disc = sqrtf(hd * hd + b * b);
    const float s1 = sqrtf(half_tr + disc);
    // s2 from |c0 x c1| = s1 s2 rather than sqrt(half_tr - disc), which
    // cancels when the triangle is nearly collapsed, and the noise would pass
    // for a singular value
    // every division is made whatever the branch, by a divisor that cannot
    // be 0 (s1_or_1, s2_or_1, disc_or_1), and its result then selected
    const bool open = s1 > 1e-12f;
    const float s1_or_1 = open ? s1 : 1.0f;
    const float s2 = open ? length(cross(c0, c1)) / s1_or_1 : 0.0f;
    const bool regular = s2 > 1e-2f * s1;
    const float k1 = clampf(s1, smin, smax) / s1_or_1;
    const float s2_or_1 = regular ? s2 : 1.0f;
    const float k2 = clampf(s2, smin, smax) / s2_or_1;
    // v1 v1^T; with s1 = s2 any unit v1 will do, and k1 = k2 there
    const bool distinct = disc > 1e-20f;
    const float disc_or_1 = distinct ? disc : 1.0f;
    const float inv = 0.5f / disc_or_1;
    const float dk = k1 - k2;
    const float m00 = k2 + dk * (distinct ? (hd + disc) * inv : 1.0f);
    const float m01 = dk * (distinct ? b * inv : 0.0f);
    const float m11 = k2 + dk * (distinct ? (disc - hd) * inv : 0.0f);
    p0 = c0 * m00 + c1 * m01;
    p1 = c0 * m01 + c1 * m11;
    return regular;
}

TC_HD TC_INLINE void project_strain(vec3 c0, vec3 c1, float smin, float smax, vec3& p0, vec3& p1) {
    if (!project_strain_regular(c0, c1, smin, smax, p0, p1)) project_strain_thin(c0, c1, smin, smax, p0, p1);
}

// The deformation F = [c0 c1] of a face from its corner positions xs[3] and
// rest frame dinv[4], with the gradient rows G[3] it was built from.
TC_HD TC_INLINE void face_deformation(const vec3 xs[3], const float dinv[4], vec2 G[3], vec3& c0, vec3& c1) {
    triangle_gradients(dinv, G);
    deformation(xs, G, c0, c1);
}

// The stretch terms w (P - F) G_k of a face's three corners, P = [p0 p1].
TC_HD TC_INLINE void corner_terms(const vec2 G[3], vec3 c0, vec3 c1, vec3 p0, vec3 p1, float w, vec3 out[3]) {
    const vec3 r0 = (p0 - c0) * w, r1 = (p1 - c1) * w;
    for (int k = 0; k < 3; ++k) out[k] = r0 * G[k].x + r1 * G[k].y;
}

// The stretch terms of a face for its three corners, from its corner
// positions xs[3], rest frame dinv[4] and weight w. The _regular form has no
// branch and answers false (garbage out) where F is thin; stretch_terms gives
// the same terms wherever that one answers true.
TC_HD TC_INLINE bool stretch_terms_regular(const vec3 xs[3], const float dinv[4], float w, float smin, float smax,
                                           vec3 out[3]) {
    vec2 G[3];
    vec3 c0, c1, p0, p1;
    face_deformation(xs, dinv, G, c0, c1);
    const bool regular = project_strain_regular(c0, c1, smin, smax, p0, p1);
    corner_terms(G, c0, c1, p0, p1, w, out);
    return regular;
}

TC_HD TC_INLINE void stretch_terms(const vec3 xs[3], const float dinv[4], float w, float smin, float smax,
                                   vec3 out[3]) {
    vec2 G[3];
    vec3 c0, c1, p0, p1;
    face_deformation(xs, dinv, G, c0, c1);
    project_strain(c0, c1, smin, smax, p0, p1);
    corner_terms(G, c0, c1, p0, p1, w, out);
}

// The bending terms w K_k (p(q) - q) of a hinge for its four vertices, from
// their positions xs[4], the hinge weights K[4], the rest curvature's length
// and the weight w: p keeps the rest length along the current curvature
// vector q = sum K_k x_k.
TC_HD TC_INLINE void bending_terms(const vec3 xs[4], const float K[4], float rest, float w, vec3 out[4]) {
    const vec3 qv = xs[0] * K[0] + xs[1] * K[1] + xs[2] * K[2] + xs[3] * K[3];
    const float l = length(qv);
    const vec3 h = (l > 1e-12f ? qv * (rest / l) : qv) - qv;
    for (int k = 0; k < 4; ++k) out[k] = h * (w * K[k]);
}

TC_HD TC_INLINE float cotangent(vec3 a, vec3 b) {
    const float s = length(cross(a, b));
    const float c = dot(a, b);
    const float cot = c / maxf(s, 1e-20f);
    return clampf(cot, -1e3f, 1e3f);
}

// Isometric bending hinge (Bergou et al. 2006) over edge x0-x1 with opposite
// vertices x2 (first face) and x3 (second face): weights K[4] such that
// sum K_i x_i is the discrete curvature vector; returns the two faces' area sum.
TC_HD TC_INLINE float hinge_weights(vec3 x0, vec3 x1, vec3 x2, vec3 x3, float K[4]) {
    const vec3 e0 = x1 - x0, e1 = x2 - x0, e2 = x3 - x0, e3 = x2 - x1, e4 = x3 - x1;
    const float c01 = cotangent(e0, e1), c02 = cotangent(e0, e2);
    const float c03 = cotangent(-e0, e3), c04 = cotangent(-e0, e4);
    K[0] = c03 + c04;
    K[1] = c01 + c02;
    K[2] = -c01 - c03;
    K[3] = -c02 - c04;
    return 0.5f * (length(cross(e0, e1)) + length(cross(e0, e2)));
}

}  // namespace tc
