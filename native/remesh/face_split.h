// face_split.h - the split pattern of one face (paper section 3.3) as a pure
// function of its code: up to 6 sub-triangles in local ids (see cut_codes.h),
// counter-clockwise like their parent, each with a 3-bit mask of the sides
// that are CutEdges inside the face (bit j: the side opposite corner j).
//
//   face CutPoint:           a fan around it, 3 to 6 faces
//   no face CutPoint:        the boundary polygon (nodes and edge CutPoints)
//                            split along the face's single CutEdge, if any,
//                            then each part fanned from one of its edge
//                            CutPoints: 1 to 4 faces. Three edge CutPoints
//                            without an edge-node CutEdge give the central
//                            triangle and three corners.
// A fan from an edge CutPoint never makes a degenerate triangle: the only
// collinear triples are a node, a CutPoint and a node of one edge, and the
// fan's apex lies on none of the sides it spans.
#pragma once

#include <cstdint>

#include "remesh/cut_codes.h"

namespace tc {

struct FaceSplit {
    uint8_t tri[6][3];
    uint8_t cut[6];
    uint32_t count;
};

namespace split_detail {

TC_HD TC_INLINE bool is_cp(uint32_t id) { return id >= 3 && id <= 5; }

TC_HD TC_INLINE void emit(FaceSplit& s, uint32_t a, uint32_t b, uint32_t c, uint32_t d0, uint32_t d1) {
    const uint32_t n = s.count++;
    s.tri[n][0] = uint8_t(a);
    s.tri[n][1] = uint8_t(b);
    s.tri[n][2] = uint8_t(c);
    uint32_t m = 0;
    const uint32_t v[3] = {a, b, c};
    for (uint32_t j = 0; j < 3; ++j) {
        const uint32_t p = v[(j + 1) % 3], q = v[(j + 2) % 3];
        if (d0 != 0xffu && ((p == d0 && q == d1) || (p == d1 && q == d0))) m |= 1u << j;
    }
    s.cut[n] = uint8_t(m);
}

// Fans the polygon poly[0..n) from its first edge CutPoint (or takes it as
// the triangle it is), marking the diagonal (d0, d1) where it appears.
TC_HD TC_INLINE void fan(FaceSplit& s, const uint32_t* poly, uint32_t n, uint32_t d0, uint32_t d1) {
    uint32_t apex = 0;
    for (uint32_t i = 0; i < n; ++i)
        if (is_cp(poly[i])) {
            apex = i;
            break;
        }
    for (uint32_t i = 1; i + 1 < n; ++i)
        emit(s, poly[apex], poly[(apex + i) % n], poly[(apex + i + 1) % n], d0, d1);
}

}  // namespace split_detail

TC_HD TC_INLINE void split_face(uint32_t code, FaceSplit& s) {
    using namespace split_detail;
    s.count = 0;
    const uint32_t cps = FaceCode::cp_mask(code);
    // boundary polygon, counter-clockwise: N0 [CP2] N1 [CP0] N2 [CP1]
    uint32_t poly[6];
    uint32_t n = 0;
    poly[n++] = 0;
    if (cps & 4u) poly[n++] = 5;
    poly[n++] = 1;
    if (cps & 1u) poly[n++] = 3;
    poly[n++] = 2;
    if (cps & 2u) poly[n++] = 4;

    if (FaceCode::face_cp(code)) {
        const uint32_t ports = FaceCode::node_ports(code);
        for (uint32_t i = 0; i < n; ++i) {
            const uint32_t p = poly[i], q = poly[(i + 1) % n];
            FaceSplit& t = s;
            const uint32_t k = t.count++;
            t.tri[k][0] = uint8_t(p);
            t.tri[k][1] = uint8_t(q);
            t.tri[k][2] = 6;
            // side opposite corner 0 is (q, 6), opposite corner 1 is (6, p)
            const bool pq = is_cp(q) || (q < 3 && ((ports >> q) & 1u));
            const bool pp = is_cp(p) || (p < 3 && ((ports >> p) & 1u));
            t.cut[k] = uint8_t((pq ? 1u : 0u) | (pp ? 2u : 0u));
        }
        return;
    }

    const uint32_t single = FaceCode::single(code);
    uint32_t d0 = 0xffu, d1 = 0xffu;
    if (single >= 1 && single <= 3) {
        const uint32_t k = single - 1;
        d0 = 3 + (k + 1) % 3;
        d1 = 3 + (k + 2) % 3;
    } else if (single >= 4 && single <= 6) {
        const uint32_t k = single - 4;
        d0 = 3 + k;
        d1 = k;
    }
    if (cps == 7u && !(single >= 4)) {
        // central triangle and three corners: holds every CutPoint-CutPoint side
        emit(s, 3, 4, 5, d0, d1);
        emit(s, 0, 5, 4, d0, d1);
        emit(s, 1, 3, 5, d0, d1);
        emit(s, 2, 4, 3, d0, d1);
        return;
    }
    if (d0 == 0xffu) {
        fan(s, poly, n, d0, d1);
        return;
    }
    // split the polygon along the diagonal, fan each part
    uint32_t i0 = 0, i1 = 0;
    for (uint32_t i = 0; i < n; ++i) {
        if (poly[i] == d0) i0 = i;
        if (poly[i] == d1) i1 = i;
    }
    uint32_t a[6], b[6], na = 0, nb = 0;
    for (uint32_t i = i0;; i = (i + 1) % n) {
        a[na++] = poly[i];
        if (i == i1) break;
    }
    for (uint32_t i = i1;; i = (i + 1) % n) {
        b[nb++] = poly[i];
        if (i == i0) break;
    }
    fan(s, a, na, d0, d1);
    fan(s, b, nb, d0, d1);
}

// The old edge a side (p, q) of a sub-face lies on: returns true with the
// local edge k and the vote bit(s) of the part it covers (see FaceCode).
TC_HD TC_INLINE bool side_on_edge(uint32_t p, uint32_t q, uint32_t& k, uint32_t& part) {
    if (p < 3 && q < 3) {
        k = 3 - p - q;
        part = 3u;
        return true;
    }
    if (p > q) {
        const uint32_t t = p;
        p = q;
        q = t;
    }
    // p is a node, q a CutPoint (3 + k) of an edge through p
    if (p < 3 && q >= 3 && q <= 5) {
        const uint32_t e = q - 3;
        if (e == p) return false;  // the node opposite: an interior side
        k = e;
        part = (p == (e + 1) % 3) ? 1u : 2u;
        return true;
    }
    return false;
}

}  // namespace tc
