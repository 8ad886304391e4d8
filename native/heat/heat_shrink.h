// heat_shrink.h - thermal shrinking, per vertex: the rest-size factor falls
// as the temperature passes shrink_temperature, linearly down to
// 1 - shrink_max at melt_temperature, and never grows back (the fibres set).
// Whether faces need new rest frames for it is heat_pending's question.
//
// In:  ClothState (temperature, shrink), parameters.
// Out: shrink updated.
#pragma once

#include "core/cloth_state.h"
#include "core/params.h"

namespace tc {

template <class Ex>
void heat_shrink(Ex& ex, ClothState& st, const SolverParams& p) {
    if (p.shrink_max <= 0.0f) return;
    const float t0 = p.shrink_temperature, span = p.melt_temperature - p.shrink_temperature, smax = p.shrink_max;
    const float* T = st.temperature.data();
    float* S = st.shrink.data();
    ex.for_each(st.vertex_count, [=] TC_HD(uint32_t v) {
        const float u = minf(maxf((T[v] - t0) / span, 0.0f), 1.0f);
        S[v] = minf(S[v], 1.0f - smax * u);
    });
}

}  // namespace tc
