// vertex_normals.h - unit, area-weighted vertex normals of the current shape,
// gathered per vertex over its corners (#V normals out, backend memory).
#pragma once

#include "core/cloth_state.h"

namespace tc {

template <class Ex>
void vertex_normals(Ex& ex, const ClothState& st, vec3* out) {
    const vec3* x = st.x.data();
    const uint32_t* faces = st.faces.data();
    const uint32_t* coff = st.topo.corner_offsets.data();
    const uint32_t* corners = st.topo.corners.data();
    ex.for_each(st.vertex_count, [=] TC_HD(uint32_t v) {
        vec3 n{0.0f, 0.0f, 0.0f};
        for (uint32_t i = coff[v]; i < coff[v + 1]; ++i) {
            const uint32_t f = corners[i] / 3;
            const vec3 a = x[faces[3 * f]], b = x[faces[3 * f + 1]], c = x[faces[3 * f + 2]];
            n += cross(b - a, c - a);
        }
        const float l = length(n);
        out[v] = l > 1e-30f ? n * (1.0f / l) : vec3{0.0f, 0.0f, 1.0f};
    });
}

}  // namespace tc
