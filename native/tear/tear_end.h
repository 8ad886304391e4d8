// tear_end.h - where a crack's step ends. A crack runs about one mean edge
// a tear, along its tear line, but neither is exact, and where its end lands
// decides the faces about the new tip: an end a hair from a side of its face
// (or from the border) makes a face CutPoint beside that side and a sliver
// between them. So ends a little shorter or longer, and turned a little, are
// tried, in order of how far they stray from one step straight on, and the
// first that lies well inside its face (kTipWellInside) is taken; where none
// does, the one deepest inside its face. A step whose end lies past the
// cloth's boundary stays as it is: the crack runs through. (A longer one that
// would run through instead of ending badly is no choice: it would cut off
// what lies between, a corner as often as not.)
//
// In:  ClothState (#F by 3 faces, #V rest positions), the crack's start, unit
//      direction and the rest shape's unit normal there, the step (a mean
//      edge).
// Out: the crack's end. One read of kTearEnds scores (a host sync).
#pragma once

#include <cstring>

#include "core/cloth_state.h"
#include "exec/atomics.h"

namespace tc {

constexpr uint32_t kTearLengths = 11, kTearTurns = 5, kTearEnds = kTearLengths * kTearTurns;
// The lengths tried, in steps, and the turns, in degrees: index i strays i
// places from one step straight on.
TC_HD TC_INLINE float tear_length_factor(uint32_t i) {
    const float f[kTearLengths] = {1.0f, 0.9f, 1.1f, 0.8f, 1.2f, 0.7f, 1.3f, 0.6f, 1.4f, 0.5f, 1.5f};
    return f[i];
}
constexpr float kTearTurnDegrees[kTearTurns] = {0.0f, -10.0f, 10.0f, -20.0f, 20.0f};
// An end whose smallest barycentric weight in its face is at least this lies
// well inside: no face about the tip is a sliver.
constexpr float kTipWellInside = 0.2f;

struct TearEnds {
    vec3 p[kTearEnds];  // end i * kTearTurns + j: length i, turn j
};

template <class Ex>
vec3 tear_end(Ex& ex, const ClothState& st, vec3 start, vec3 dir, vec3 normal, float step) {
    TearEnds ends;
    for (uint32_t j = 0; j < kTearTurns; ++j) {
        const float a = kTearTurnDegrees[j] * 0.01745329f;
        const vec3 d = dir * cosf(a) + cross(normal, dir) * sinf(a);
        for (uint32_t i = 0; i < kTearLengths; ++i) ends.p[i * kTearTurns + j] = start + d * (step * tear_length_factor(i));
    }
    Array<uint32_t> score(ex.memory(), kTearEnds);  // per end: 0 past the boundary, else bits of 1 + weight
    score.set_zero();
    uint32_t* sc = score.data();
    const uint32_t* faces = st.faces.data();
    const vec3* X = st.rest.data();
    const float reach = 1.5f * step;
    ex.for_each(st.face_count, [=] TC_HD(uint32_t f) {
        const vec3 A = X[faces[3 * f]], B = X[faces[3 * f + 1]], C = X[faces[3 * f + 2]];
        const vec3 e1 = B - A, e2 = C - A;
        const float size = maxf(length(e1), length(e2));
        if (length(A - start) > reach + size) return;  // no end can lie in it
        const vec3 n = cross(e1, e2);
        const float n2 = dot(n, n);
        if (!(n2 > 0.0f)) return;
        for (uint32_t k = 0; k < kTearEnds; ++k) {
            const vec3 d = ends.p[k] - A;
            if (fabsf(dot(d, n)) > 0.5f * size * sqrtf(n2)) continue;  // off the face's plane
            const float u = dot(cross(d, e2), n) / n2, v = dot(cross(e1, d), n) / n2;
            const float w = minf(1.0f - u - v, minf(u, v));
            if (!(w >= -1e-4f)) continue;
            const float s = 1.0f + maxf(w, 0.0f);
            uint32_t bits;
            memcpy(&bits, &s, sizeof bits);
            atomic_max(&sc[k], bits);
        }
    });
    const std::vector<uint32_t> h = score.to_vector();
    if (!h[0]) return ends.p[0];  // one step straight on runs past the boundary: the crack runs through
    // in order of straying: length index plus turn index, the length first
    uint32_t best = 0;
    float deepest = -1.0f;
    for (uint32_t stray = 0; stray < kTearLengths + kTearTurns - 1; ++stray)
        for (uint32_t j = 0; j < kTearTurns; ++j) {
            if (stray < j || stray - j >= kTearLengths) continue;
            const uint32_t k = (stray - j) * kTearTurns + j;
            if (!h[k]) continue;  // past the boundary: see above
            float s;
            memcpy(&s, &h[k], sizeof s);
            s -= 1.0f;
            if (s >= kTipWellInside) return ends.p[k];
            if (s > deepest) {
                deepest = s;
                best = k;
            }
        }
    return ends.p[best];
}

}  // namespace tc
