// gather_vertices.h - out[i] = in[src[i]] for every per-vertex attribute: how
// a remesh (a cut, a melt) builds its final vertex arrays in one pass.
//
// In:  VertexAttributes in, #N source ids into it.
// Out: out allocated to N vertices and filled.
#pragma once

#include "core/cloth_state.h"
#include "core/hd.h"

namespace tc {

template <class Ex>
void gather_vertices(Ex& ex, const VertexAttributes& in, const uint32_t* src, uint32_t n, VertexAttributes& out) {
    out.allocate(ex.memory(), n);
    const vec3 *x = in.x.data(), *v = in.v.data(), *r = in.rest.data(), *tg = in.pin_target.data(),
               *fo = in.force.data();
    const vec2* uv = in.uv.data();
    const uint32_t* pin = in.pinned.data();
    const float *T = in.temperature.data(), *S = in.shrink.data();
    vec3 *ox = out.x.data(), *ov = out.v.data(), *orr = out.rest.data(), *otg = out.pin_target.data(),
         *of = out.force.data();
    vec2* ouv = out.uv.data();
    uint32_t* opin = out.pinned.data();
    float *oT = out.temperature.data(), *oS = out.shrink.data();
    ex.for_each(n, [=] TC_HD(uint32_t i) {
        const uint32_t s = src[i];
        ox[i] = x[s];
        ov[i] = v[s];
        orr[i] = r[s];
        ouv[i] = uv[s];
        opin[i] = pin[s];
        otg[i] = tg[s];
        of[i] = fo[s];
        oT[i] = T[s];
        oS[i] = S[s];
    });
}

}  // namespace tc
