// new_pieces.h - which pieces came off since the host last asked. Every vertex
// carries the piece it belonged to then (VertexAttributes::piece_tag; cuts,
// tears and melts hand it on to the vertices they make, and never join
// pieces, so each piece now holds one tag). Where several pieces now hold one
// tag, the one with the most vertices (the lower id on a tie) is the piece it
// was, and every other is new: the flap torn off a curtain is new, the
// curtain is not.
//
// In:  #V piece ids now (0 .. pieces - 1), #V tags.
// Out: the ids of the new pieces, ascending.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace tc {

inline std::vector<uint32_t> pieces_that_came_off(const std::vector<uint32_t>& piece, const std::vector<uint32_t>& tag,
                                                  uint32_t pieces) {
    std::vector<uint32_t> size(pieces, 0), piece_tag(pieces, 0);
    for (size_t v = 0; v < piece.size(); ++v) {
        ++size[piece[v]];
        piece_tag[piece[v]] = tag[v];
    }
    std::unordered_map<uint32_t, uint32_t> kept;  // tag -> the piece that is still the one it was
    for (uint32_t p = 0; p < pieces; ++p) {
        auto it = kept.find(piece_tag[p]);
        if (it == kept.end() || size[p] > size[it->second]) kept[piece_tag[p]] = p;  // ascending p: ties keep the lower
    }
    std::vector<uint32_t> fresh;
    for (uint32_t p = 0; p < pieces; ++p)
        if (kept[piece_tag[p]] != p) fresh.push_back(p);
    return fresh;
}

}  // namespace tc
