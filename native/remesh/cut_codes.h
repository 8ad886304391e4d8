// cut_codes.h - the per-element cut information (the paper's CutInfo) and its
// bit layout, shared by every remesh stage.
//
// Local ids inside a face: nodes N0 N1 N2 are 0..2, the CutPoint of edge Ek
// (the edge opposite Nk, from N(k+1) to N(k+2)) is 3 + k, the face's own
// CutPoint is 6.
#pragma once

#include <cstdint>

#include "core/hd.h"

namespace tc {

// Edge crossing status (one per edge, from edge_crossings).
enum : uint32_t {
    kEdgeUncut = 0,
    kEdgeSnapLo = 1,  // the knife passes through the edge's lower-index node
    kEdgeSnapHi = 2,  // ... through its higher-index node
    kEdgeCutPoint = 3,  // the edge has a CutPoint at parameter t from its lower node
};

// Face code, 16 bits:
//   bits 0-2   edge k has a CutPoint (the face is split there, cut or not)
//   bit  3     the face has its own CutPoint, joined to every port (a star)
//   bits 4-6   node k is a port (the knife passes through it)
//   bits 7-9   the single CutEdge of a face without CutPoint:
//              0 none, 1 + k edge-edge between the CutPoints of the two edges
//              other than Ek, 4 + k edge-node from the CutPoint of Ek to Nk
//   bits 10-15 edge votes, 2 bits per local edge k: bit 0 the part of Ek at
//              N(k+1) is a CutEdge, bit 1 the part at N(k+2); an edge without
//              CutPoint is voted whole (both bits)
//   bits 16-17 the knife's start (16) or end (17) lies in the face: its face
//              CutPoint is the tip a later stroke goes on from
//   bits 18-19 the knife's start (18) or end (19) lies in the face too near
//              its sides for a CutPoint: the face is not cut, and its one
//              port (an edge CutPoint, or the node in bits 4-6) is the tip;
//              or, in a face of two ports cut straight between them, the
//              port in bits 20-22 is the tip
//   bits 20-22 (kFaceTipPort) 1 + the local id of the port that is the tip
//              of such a two-port face (0 where bits 18-19 name the one port)
enum : uint32_t {
    kFaceTipStart = 1u << 16,
    kFaceTipEnd = 1u << 17,
    kFaceTipStartAtPort = 1u << 18,
    kFaceTipEndAtPort = 1u << 19,
    kFaceTipPortShift = 20,
    kFaceTipPort = 7u << kFaceTipPortShift,
};
struct FaceCode {
    TC_HD static uint32_t cp_mask(uint32_t c) { return c & 7u; }
    TC_HD static bool face_cp(uint32_t c) { return (c >> 3) & 1u; }
    TC_HD static uint32_t node_ports(uint32_t c) { return (c >> 4) & 7u; }
    TC_HD static uint32_t single(uint32_t c) { return (c >> 7) & 7u; }
    TC_HD static uint32_t votes(uint32_t c, uint32_t k) { return (c >> (10 + 2 * k)) & 3u; }
    // True if the face holds a CutEdge of its own (votes on its edges count
    // only where the edge accepts them: see edge_cut_bits).
    TC_HD static bool has_inner_cut(uint32_t c) {
        const bool star = face_cp(c) && (node_ports(c) | cp_mask(c)) != 0;
        return star || single(c) != 0;
    }
};

// Edge cut bits (per edge, in the edge's own orientation lo -> hi):
// bit 0 the part from the lower node to the CutPoint (or the whole edge
// without one) is a CutEdge, bit 1 the part from the CutPoint to the higher node.
enum : uint32_t { kEdgeCutLoPart = 1, kEdgeCutHiPart = 2 };

}  // namespace tc
