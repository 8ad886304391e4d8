// math.h - small fixed-size vector types used by every kernel, host and device.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/hd.h"

namespace tc {

// fmaxf and fminf as the library uses them: a NaN argument gives the other
// one. Written out because without -ffinite-math-only the host compiler
// calls libm for fmaxf (a call a use, in loops of the cut and the
// constraints' build); the same expression on both backends keeps them
// bit for bit alike (even in the sign of a zero).
TC_HD TC_INLINE float maxf(float a, float b) { return (a > b || b != b) ? a : b; }
TC_HD TC_INLINE float minf(float a, float b) { return (a < b || b != b) ? a : b; }

struct vec2 {
    float x, y;
};
struct vec3 {
    float x, y, z;
};

static_assert(sizeof(vec2) == 8 && sizeof(vec3) == 12, "vectors must pack like float arrays");

TC_HD TC_INLINE vec3 operator+(vec3 a, vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
TC_HD TC_INLINE vec3 operator-(vec3 a, vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
TC_HD TC_INLINE vec3 operator-(vec3 a) { return {-a.x, -a.y, -a.z}; }
TC_HD TC_INLINE vec3 operator*(vec3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
TC_HD TC_INLINE vec3 operator*(float s, vec3 a) { return {a.x * s, a.y * s, a.z * s}; }
TC_HD TC_INLINE vec3& operator+=(vec3& a, vec3 b) {
    a.x += b.x;
    a.y += b.y;
    a.z += b.z;
    return a;
}
TC_HD TC_INLINE vec3& operator-=(vec3& a, vec3 b) {
    a.x -= b.x;
    a.y -= b.y;
    a.z -= b.z;
    return a;
}
TC_HD TC_INLINE float dot(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
TC_HD TC_INLINE vec3 cross(vec3 a, vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
TC_HD TC_INLINE float length(vec3 a) { return sqrtf(dot(a, a)); }

// sin^2 of a triangle's smallest angle (the one between its two longer
// sides): 4 A^2 / (product of those sides' squared lengths); 0 if degenerate.
TC_HD TC_INLINE float smallest_angle_sin2(vec3 p, vec3 q, vec3 r) {
    const vec3 n = cross(q - p, r - p);
    const float lpq = dot(q - p, q - p), lqr = dot(r - q, r - q), lrp = dot(p - r, p - r);
    const float m = maxf(lpq * lqr, maxf(lqr * lrp, lrp * lpq));
    return m > 0.0f ? dot(n, n) / m : 0.0f;
}
TC_HD TC_INLINE vec3 lerp(vec3 a, vec3 b, float t) { return a + (b - a) * t; }

TC_HD TC_INLINE vec2 operator+(vec2 a, vec2 b) { return {a.x + b.x, a.y + b.y}; }
TC_HD TC_INLINE vec2 operator-(vec2 a, vec2 b) { return {a.x - b.x, a.y - b.y}; }
TC_HD TC_INLINE vec2 operator*(vec2 a, float s) { return {a.x * s, a.y * s}; }
TC_HD TC_INLINE vec2 lerp(vec2 a, vec2 b, float t) { return a + (b - a) * t; }

TC_HD TC_INLINE bool is_finite(float f) { return f - f == 0.0f; }
TC_HD TC_INLINE bool is_finite(vec3 a) { return is_finite(a.x) && is_finite(a.y) && is_finite(a.z); }

// NaN-safe: a NaN lands on lo, never passes through.
TC_HD TC_INLINE float clampf(float v, float lo, float hi) { return v >= lo ? (v <= hi ? v : hi) : lo; }

}  // namespace tc
