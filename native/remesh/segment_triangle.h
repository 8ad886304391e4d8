// segment_triangle.h - the one geometric predicate of the cut: where a segment
// crosses a triangle (Moller-Trumbore), with a small tolerance so that a
// crossing on a shared edge of two knife triangles is seen by at least one.
#pragma once

#include "core/math.h"

namespace tc {

// Segment p -> q against triangle (a, b, c). On a hit returns true with t in
// [0, 1] along the segment and (u, v) the barycentric weights of b and c.
TC_HD TC_INLINE bool segment_triangle(vec3 p, vec3 q, vec3 a, vec3 b, vec3 c, float& t, float& u, float& v) {
    const float tol = 1e-5f;
    const vec3 d = q - p;
    const vec3 e1 = b - a, e2 = c - a;
    const vec3 h = cross(d, e2);
    const float det = dot(e1, h);
    const float scale = length(d) * length(e1) * length(e2);
    if (!(fabsf(det) > 1e-7f * scale)) return false;  // parallel or degenerate
    const float inv = 1.0f / det;
    const vec3 s = p - a;
    u = dot(s, h) * inv;
    // written as "inside" tests, so that a NaN (an overflow upstream) misses
    if (!(u >= -tol && u <= 1.0f + tol)) return false;
    const vec3 qq = cross(s, e1);
    v = dot(d, qq) * inv;
    if (!(v >= -tol && u + v <= 1.0f + tol)) return false;
    t = dot(e2, qq) * inv;
    if (!(t >= -tol && t <= 1.0f + tol)) return false;
    t = clampf(t, 0.0f, 1.0f);
    return true;
}

}  // namespace tc
