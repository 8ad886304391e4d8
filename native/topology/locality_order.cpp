// locality_order.cpp - see locality_order.h.
#include "topology/locality_order.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tc {

namespace {

// The 10 bits of v spread to every third bit.
uint32_t spread_bits(uint32_t v) {
    v &= 0x3ffu;
    v = (v | (v << 16)) & 0x030000ffu;
    v = (v | (v << 8)) & 0x0300f00fu;
    v = (v | (v << 4)) & 0x030c30c3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
}

// The cell of t along an axis of 1024 (anything outside, or NaN, in cell 0:
// positions near float's range overflow the box's extent).
uint32_t cell(float t) { return t >= 0.0f && t <= 1023.0f ? uint32_t(t) : 0u; }

}  // namespace

void locality_order(const std::vector<vec3>& positions, const std::vector<uint32_t>& faces,
                    std::vector<uint32_t>& new_index, std::vector<uint32_t>& face_order) {
    const size_t V = positions.size(), F = faces.size() / 3;
    vec3 lo = V ? positions[0] : vec3{0, 0, 0}, hi = lo;
    for (const vec3& p : positions) {
        lo = vec3{std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = vec3{std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    // one scale for all axes, so that the curve's cells are cubes
    const float extent = std::max(hi.x - lo.x, std::max(hi.y - lo.y, hi.z - lo.z));
    const float scale = extent > 0.0f ? 1023.0f / extent : 0.0f;
    std::vector<uint32_t> code(V);
    for (size_t i = 0; i < V; ++i) {
        const vec3 q = (positions[i] - lo) * scale;
        code[i] = spread_bits(cell(q.x)) | (spread_bits(cell(q.y)) << 1) | (spread_bits(cell(q.z)) << 2);
    }
    std::vector<uint32_t> order(V);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return code[a] < code[b]; });
    new_index.assign(V, 0u);
    for (size_t k = 0; k < V; ++k) new_index[order[k]] = uint32_t(k);
    std::vector<uint32_t> lowest(F);
    for (size_t f = 0; f < F; ++f)
        lowest[f] = std::min(new_index[faces[3 * f]], std::min(new_index[faces[3 * f + 1]], new_index[faces[3 * f + 2]]));
    face_order.resize(F);
    std::iota(face_order.begin(), face_order.end(), 0u);
    std::stable_sort(face_order.begin(), face_order.end(), [&](uint32_t a, uint32_t b) { return lowest[a] < lowest[b]; });
}

std::vector<uint32_t> reorder_for_locality(HostMesh& m) {
    std::vector<uint32_t> new_index, face_order;
    locality_order(m.positions, m.faces, new_index, face_order);
    HostMesh r = m;
    const bool has_uvs = m.uvs.size() == m.positions.size();
    for (size_t i = 0; i < new_index.size(); ++i) {
        r.positions[new_index[i]] = m.positions[i];
        if (has_uvs) r.uvs[new_index[i]] = m.uvs[i];
    }
    for (size_t k = 0; k < face_order.size(); ++k)
        for (int c = 0; c < 3; ++c) r.faces[3 * k + c] = new_index[m.faces[3 * size_t(face_order[k]) + c]];
    m = std::move(r);
    return new_index;
}

}  // namespace tc
