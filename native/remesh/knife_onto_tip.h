// knife_onto_tip.h - a knife moved onto the crack tip it goes on from (see
// crack_tips.h): the ribbon's end line shifted to pass through the tip's
// vertex, where the cloth is now, and the knife's turns a hair from the tip
// dropped.
//
// In:  a Knife ribbon (#N line pairs a[j], b[j]), the tip's position p.
#pragma once

#include <cstdint>

#include "core/math.h"
#include "remesh/knife.h"

namespace tc {

// Squared distance from p to the line of the ribbon's pair j.
inline float line_distance2(const Knife& k, uint32_t j, vec3 p) {
    const vec3 u = k.b[j] - k.a[j], r = p - k.a[j];
    const float uu = dot(u, u);
    const vec3 off = uu > 0.0f ? r - u * (dot(r, u) / uu) : r;
    return dot(off, off);
}

// True if every line of the knife's ribbon passes within d of p.
inline bool knife_within(const Knife& k, vec3 p, float d) {
    for (uint32_t j = 0; j < k.size(); ++j)
        if (!(line_distance2(k, j, p) < d * d)) return false;
    return true;
}

// Drops the knife's inner pairs within d of a tip it starts (end 0) or
// ends (end 1) at: a turn a hair from the tip vertex would put a face
// CutPoint beside it, and the margin moves that point off the knife.
inline void drop_turns_near(Knife& k, int end, vec3 p, float d) {
    while (k.size() > 2) {
        const uint32_t j = end == 0 ? 1 : k.size() - 2;
        if (!(line_distance2(k, j, p) < d * d)) break;
        k.a.erase(k.a.begin() + j);
        k.b.erase(k.b.begin() + j);
        if (j < k.given.size()) k.given.erase(k.given.begin() + j);
    }
}

// A turn a hair from an end the knife stops at (one matched to no crack tip:
// from[end] < 0) would be a second point of the knife in the crack tip's
// face: the tip rules, which read one, then could not end the crack at a
// port beside it, and its CutPoint would be kept off the knife, a sliver by
// the port. Turns within d of such an end are dropped; the path moves by
// less than d where it turned.
inline void drop_turns_by_free_ends(Knife& k, const int from[2], float d) {
    for (int end = 0; end < 2; ++end)
        if (from[end] < 0) {
            const uint32_t j = end == 0 ? 0 : k.size() - 1;
            drop_turns_near(k, end, (k.a[j] + k.b[j]) * 0.5f, d);
        }
}

// How far line j of the ribbon moves to pass through a tip at p. A blade
// line is centred on it. A camera ray (a screen knife, near plane to far
// plane) only moves across itself: centring it would slide it metres along
// its length, and the ribbon between it and the next ray, which still starts
// at the near plane, would fold over and miss the cloth.
inline vec3 shift_onto_tip(const Knife& k, uint32_t j, vec3 p) {
    const vec3 shift = p - (k.a[j] + k.b[j]) * 0.5f, u = k.b[j] - k.a[j];
    const float uu = dot(u, u), s = uu > 0.0f ? dot(p - k.a[j], u) / uu : -1.0f;
    if (!k.screen || !(s > 0.0f && s < 1.0f)) return shift;
    return shift - u * (dot(shift, u) / uu);
}

}  // namespace tc
