// knife_boxes.h - the knife's pieces (ribbon quads, inner segments) in
// bounding boxes of 16 consecutive pieces and of 256, so that an edge or a
// face tests only the pieces near it: a loop drawn as one stroke of 1000
// points would otherwise cost every edge and face of the cloth 1000 tests in
// each of the cut's passes over them. A knife is a polyline, so consecutive
// pieces lie close together and their boxes stay small.
//
// The pieces are visited in their own order and each at most once, and every
// piece that can meet the query lies in a box that overlaps the query's (both
// grown beyond the predicate's tolerance), so that a pass gives the same
// result, to the bit, as one over every piece.
//
// Layout (in the backend's memory): #B block boxes, then #S super boxes, each
// box two points (lo, hi); B = ceil(items / 16), S = ceil(B / 16).
#pragma once

#include <vector>

#include "core/math.h"

namespace tc {

constexpr uint32_t kKnifeBoxSpan = 16;

struct KnifeBoxes {
    const vec3* box = nullptr;  // null: no boxes, every piece is visited
};

TC_HD TC_INLINE uint32_t min_u32(uint32_t a, uint32_t b) { return a < b ? a : b; }

TC_HD TC_INLINE uint32_t knife_box_blocks(uint32_t items) { return (items + kKnifeBoxSpan - 1) / kKnifeBoxSpan; }

// A box grown by a thousandth of its size and a millionth of its distance
// from the origin: segment_triangle accepts a hit up to 1e-5 of the pieces'
// sizes outside them, and float rounding scales with the coordinates.
TC_HD TC_INLINE void grow_box(vec3& lo, vec3& hi) {
    const float ext = maxf(hi.x - lo.x, maxf(hi.y - lo.y, hi.z - lo.z));
    const float mag = maxf(maxf(fabsf(lo.x), fabsf(hi.x)), maxf(maxf(fabsf(lo.y), fabsf(hi.y)), maxf(fabsf(lo.z), fabsf(hi.z))));
    const float r = 1e-3f * ext + 1e-6f * mag + 1e-30f;
    lo = vec3{lo.x - r, lo.y - r, lo.z - r};
    hi = vec3{hi.x + r, hi.y + r, hi.z + r};
}

TC_HD TC_INLINE void add_to_box(vec3& lo, vec3& hi, vec3 p) {
    lo = vec3{minf(lo.x, p.x), minf(lo.y, p.y), minf(lo.z, p.z)};
    hi = vec3{maxf(hi.x, p.x), maxf(hi.y, p.y), maxf(hi.z, p.z)};
}

// True unless the boxes are apart on some axis; a NaN anywhere overlaps, so
// that the predicate itself decides.
TC_HD TC_INLINE bool boxes_overlap(vec3 alo, vec3 ahi, vec3 blo, vec3 bhi) {
    return !(alo.x > bhi.x || blo.x > ahi.x || alo.y > bhi.y || blo.y > ahi.y || alo.z > bhi.z || blo.z > ahi.z);
}

// Calls visit(i) for every piece i whose block could meet the box [lo, hi]
// (grown here), in increasing i; visit returns false to stop.
template <class Visit>
TC_HD TC_INLINE void visit_knife_near(const KnifeBoxes& kb, uint32_t items, vec3 lo, vec3 hi, Visit&& visit) {
    if (!kb.box) {
        for (uint32_t i = 0; i < items; ++i)
            if (!visit(i)) return;
        return;
    }
    grow_box(lo, hi);
    const uint32_t B = knife_box_blocks(items), S = knife_box_blocks(B);
    const vec3* super_box = kb.box + 2 * B;
    for (uint32_t s = 0; s < S; ++s) {
        if (!boxes_overlap(lo, hi, super_box[2 * s], super_box[2 * s + 1])) continue;
        const uint32_t b_end = min_u32(B, (s + 1) * kKnifeBoxSpan);
        for (uint32_t b = s * kKnifeBoxSpan; b < b_end; ++b) {
            if (!boxes_overlap(lo, hi, kb.box[2 * b], kb.box[2 * b + 1])) continue;
            const uint32_t i_end = min_u32(items, (b + 1) * kKnifeBoxSpan);
            for (uint32_t i = b * kKnifeBoxSpan; i < i_end; ++i)
                if (!visit(i)) return;
        }
    }
}

// Host: appends the boxes of `items` pieces to out (the layout above);
// piece_box(i, lo, hi) gives piece i's own box.
template <class PieceBox>
void append_knife_boxes(std::vector<vec3>& out, uint32_t items, PieceBox&& piece_box) {
    const uint32_t B = knife_box_blocks(items), S = knife_box_blocks(B);
    const size_t first = out.size();
    for (uint32_t b = 0; b < B; ++b) {
        vec3 lo, hi;
        piece_box(b * kKnifeBoxSpan, lo, hi);
        for (uint32_t i = b * kKnifeBoxSpan + 1; i < min_u32(items, (b + 1) * kKnifeBoxSpan); ++i) {
            vec3 l, h;
            piece_box(i, l, h);
            add_to_box(lo, hi, l);
            add_to_box(lo, hi, h);
        }
        grow_box(lo, hi);
        out.push_back(lo);
        out.push_back(hi);
    }
    for (uint32_t s = 0; s < S; ++s) {
        vec3 lo = out[first + 2 * s * kKnifeBoxSpan], hi = out[first + 2 * s * kKnifeBoxSpan + 1];
        for (uint32_t b = s * kKnifeBoxSpan + 1; b < min_u32(B, (s + 1) * kKnifeBoxSpan); ++b) {
            add_to_box(lo, hi, out[first + 2 * b]);
            add_to_box(lo, hi, out[first + 2 * b + 1]);
        }
        out.push_back(lo);
        out.push_back(hi);
    }
}

}  // namespace tc
