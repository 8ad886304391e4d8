// heat_pending.h - what a heat step leaves to do, in one reduction (one host
// sync a frame): a melt, once some face's centre has passed the melt
// isoline (melt.h), else new rest frames, once some face has shrunk more
// than 1 % below the factor its constraints were built with. A melt builds
// new constraints anyway, so it answers for both. (Remeshing whenever the
// isoline crossed an edge anywhere would slice the rim faces again every
// frame as the heat creeps on, and grow the mesh without end.)
//
// In:  ClothState (faces, temperature, shrink, con.face_scale), parameters.
// Out: kHeatNothing, kHeatNewFrames or kHeatMelt; #F work flags.
#pragma once

#include "core/cloth_state.h"
#include "core/params.h"
#include "heat/melt.h"

namespace tc {

enum : uint32_t { kHeatNothing = 0, kHeatNewFrames = 1, kHeatMelt = 2 };

template <class Ex>
uint32_t heat_pending(Ex& ex, const ClothState& st, Array<uint32_t>& flags, const SolverParams& p) {
    const uint32_t F = st.face_count;
    if (F == 0) return kHeatNothing;
    if (flags.size() < F) flags = Array<uint32_t>(ex.memory(), F);
    uint32_t* fl = flags.data();
    const uint32_t* faces = st.faces.data();
    const float* T = st.temperature.data();
    const float* S = st.shrink.data();
    const float* built = st.con.face_scale.data();
    const float tm = melt_isoline(p.melt_temperature);
    const bool shrinks = p.shrink_max > 0.0f;
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        const uint32_t a = faces[3 * f], b = faces[3 * f + 1], c = faces[3 * f + 2];
        uint32_t due = kHeatNothing;
        if ((T[a] + T[b] + T[c]) * (1.0f / 3.0f) > tm)
            due = kHeatMelt;
        else if (shrinks && (S[a] + S[b] + S[c]) * (1.0f / 3.0f) < built[f] * 0.99f)
            due = kHeatNewFrames;
        fl[f] = due;
    });
    return ex.reduce_max(fl, F);
}

}  // namespace tc
