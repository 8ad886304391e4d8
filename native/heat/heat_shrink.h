// heat_shrink.h - thermal shrinking. Per vertex the rest-size factor falls
// as the temperature passes shrink_temperature, linearly down to
// 1 - shrink_max at melt_temperature, and never grows back (the fibres set).
// Per face, the count of faces whose factor fell more than 1 % below the one
// their constraints hold tells the caller to rebuild them.
//
// In:  ClothState (temperature, shrink, faces, con.face_scale), parameters.
// Out: shrink updated; returns the number of faces that need new frames.
#pragma once

#include "core/cloth_state.h"
#include "core/params.h"

namespace tc {

template <class Ex>
uint32_t heat_shrink(Ex& ex, ClothState& st, Array<uint32_t>& flags, const SolverParams& p) {
    const uint32_t V = st.vertex_count, F = st.face_count;
    if (p.shrink_max <= 0.0f || F == 0) return 0;
    const float t0 = p.shrink_temperature, span = p.melt_temperature - p.shrink_temperature, smax = p.shrink_max;
    const float* T = st.temperature.data();
    float* S = st.shrink.data();
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        const float u = fminf(fmaxf((T[v] - t0) / span, 0.0f), 1.0f);
        S[v] = fminf(S[v], 1.0f - smax * u);
    });
    if (flags.size() < F) flags = Array<uint32_t>(ex.memory(), F);
    uint32_t* fl = flags.data();
    const uint32_t* faces = st.faces.data();
    const float* built = st.con.face_scale.data();
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        const float sc = (S[faces[3 * f]] + S[faces[3 * f + 1]] + S[faces[3 * f + 2]]) * (1.0f / 3.0f);
        fl[f] = sc < built[f] * 0.99f ? 1u : 0u;
    });
    return ex.reduce_sum(fl, F);
}

}  // namespace tc
