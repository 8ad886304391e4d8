// knife_bounds.h - a knife brought to the size of the cloth before its
// crossings are computed. A blade far longer than the cloth (1e12 m, say)
// puts its ribbon's corners so far apart that float crossings lose every
// digit and a knife through the cloth cuts nothing. Its ribbon lines are
// cut down, in double precision on the host, to the part that can reach the
// cloth's bounding box; the cut surface within the box stays the same.
//
// bounding_box: #N positions in the backend's memory -> their box (one host
// read). clip_knife_to_box: a knife whose ribbon lines are all the same
// vector (a blade knife) -> the same knife with every line trimmed to one
// common parameter range; false if no part of it comes near the box.
#pragma once

#include <cstring>

#include "core/math.h"
#include "core/topology.h"
#include "exec/atomics.h"
#include "remesh/knife.h"

namespace tc {

struct Box {
    vec3 lo, hi;
};

// Floats as unsigned keys in the same order, so that atomic minima find them.
TC_HD TC_INLINE uint32_t order_key(float f) {
    uint32_t b;
    std::memcpy(&b, &f, sizeof b);
    return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}
inline float from_order_key(uint32_t k) {
    const uint32_t b = (k & 0x80000000u) ? (k & 0x7fffffffu) : ~k;
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
}

struct BoxKeys {
    uint32_t lo[3], hi_inverted[3];  // minima of the keys, and of their complements
};

template <class Ex>
Box bounding_box(Ex& ex, uint32_t n, const vec3* p) {
    Array<BoxKeys> keys(ex.memory(), 1);
    BoxKeys* k = keys.data();
    ex.for_each(1, [=] TC_HD(uint32_t) {
        for (int c = 0; c < 3; ++c) k->lo[c] = k->hi_inverted[c] = kNone;
    });
    ex.for_each(n, [=] TC_HD(uint32_t i) {
        const float v[3] = {p[i].x, p[i].y, p[i].z};
        for (int c = 0; c < 3; ++c) {
            atomic_min(&k->lo[c], order_key(v[c]));
            atomic_min(&k->hi_inverted[c], ~order_key(v[c]));
        }
    });
    const BoxKeys h = ex.read(k);
    return Box{vec3{from_order_key(h.lo[0]), from_order_key(h.lo[1]), from_order_key(h.lo[2])},
               vec3{from_order_key(~h.hi_inverted[0]), from_order_key(~h.hi_inverted[1]),
                    from_order_key(~h.hi_inverted[2])}};
}

// True if every ribbon line of the knife is the same vector, to rounding (a
// blade knife).
bool knife_lines_parallel(const Knife& k);

// Every ribbon line trimmed to the one stretch along the blade within which
// any point of the ribbon can lie in the box (grown by a hundredth of its
// size); false if there is none.
bool clip_knife_to_box(Knife& k, const Box& box);

}  // namespace tc
