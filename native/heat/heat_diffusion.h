// heat_diffusion.h - one backward-Euler step of heat over the cloth's rest
// shape, per vertex i:
//   A_i (T_i - T0_i) / dt = D sum_j w_ij (T_j - T_i) + A_i (q_i - c (T_i - T_amb))
// w_ij the cotangent weights of the rest triangles (clamped at 0, so that the
// step keeps the maximum principle), A_i the lumped area, q_i the heat
// sources at the current positions. The system is diagonally dominant, so
// Jacobi iterations converge for any dt; each vertex gathers over its corners
// in a fixed order (the same result on every backend and thread count).
// The sums run in double: every float input (temperatures, rates, ambient,
// diffusivity, cooling, areas up to float range) then has products that fit,
// and the result saturates at +-kTemperatureLimit, so that no finite input
// makes a non-finite temperature.
//
// In:  ClothState (rest, x, faces, corners, con.face_area, temperature),
//      #S heat sources in the backend's memory.
// Out: temperature advanced by dt; work arrays in HeatScratch.
#pragma once

#include "core/cloth_state.h"
#include "core/params.h"

namespace tc {

// Temperatures saturate here (degrees).
constexpr float kTemperatureLimit = 1e30f;

// NaN-safe: anything not in range (NaN included) lands on a bound.
TC_HD TC_INLINE float saturate_temperature(double t) {
    return t >= -double(kTemperatureLimit) ? (t <= double(kTemperatureLimit) ? float(t) : kTemperatureLimit)
                                           : -kTemperatureLimit;
}

struct HeatScratch {
    Array<float> cot;           // #F by 3: half the clamped cotangent at each corner
    Array<float> t0, ta, tb;    // #V: the step's start and the Jacobi iterates
    Array<float> source;        // #V: heat sources' rate at each vertex
    // each array checked on its own: an allocation that failed halfway
    // must not leave a short array behind for the next step
    void ensure(Memory& m, uint32_t V, uint32_t F) {
        if (cot.size() != 3 * size_t(F)) cot = Array<float>(m, 3 * size_t(F));
        for (Array<float>* a : {&t0, &ta, &tb, &source})
            if (a->size() != V) *a = Array<float>(m, V);
    }
};

struct HeatSourcesView {
    const HeatSource* s = nullptr;  // in the backend's memory
    uint32_t count = 0;
};

TC_HD TC_INLINE float half_cot(vec3 apex, vec3 p, vec3 q) {
    const vec3 a = p - apex, b = q - apex;
    const float s = length(cross(a, b));
    const float c = dot(a, b);
    // capped: a sliver's cotangent must not overflow the sums
    return s > 0.0f ? minf(maxf(0.5f * c / s, 0.0f), 1e6f) : 0.0f;
}

template <class Ex>
void heat_diffusion(Ex& ex, ClothState& st, HeatScratch& hs, HeatSourcesView src, const SolverParams& p, float dt) {
    const uint32_t V = st.vertex_count, F = st.face_count;
    hs.ensure(ex.memory(), V, F);
    const vec3* X = st.rest.data();
    const vec3* x = st.x.data();
    const uint32_t* faces = st.faces.data();
    const uint32_t* coff = st.topo.corner_offsets.data();
    const uint32_t* corners = st.topo.corners.data();
    const float* farea = st.con.face_area.data();
    float* cot = hs.cot.data();
    float* t0 = hs.t0.data();
    float* q = hs.source.data();
    float* T = st.temperature.data();

    ex.for_each(F, [=] TC_HD(uint32_t f) {
        const vec3 a = X[faces[3 * f]], b = X[faces[3 * f + 1]], c = X[faces[3 * f + 2]];
        cot[3 * f] = half_cot(a, b, c);
        cot[3 * f + 1] = half_cot(b, c, a);
        cot[3 * f + 2] = half_cot(c, a, b);
    });
    ex.for_each(V, [=] TC_HD(uint32_t v) {
        t0[v] = T[v];
        double rate = 0.0;
        for (uint32_t i = 0; i < src.count; ++i) {
            const HeatSource s = src.s[i];
            const double dx = double(x[v].x) - s.c.x, dy = double(x[v].y) - s.c.y, dz = double(x[v].z) - s.c.z;
            const double u = (dx * dx + dy * dy + dz * dz) / (double(s.r) * s.r);
            if (u < 1.0) rate += double(s.rate) * (1.0 - u) * (1.0 - u);
        }
        q[v] = saturate_temperature(rate);
    });

    const double D = p.heat_diffusivity, c = p.heat_cooling, amb = p.ambient_temperature, inv_dt = 1.0 / dt;
    const uint32_t n = p.heat_iterations ? p.heat_iterations : 1;
    const float* in = t0;
    for (uint32_t it = 0; it < n; ++it) {
        // the last iterate lands in the temperature array itself
        float* out = (it + 1 == n) ? T : ((it & 1u) ? hs.tb.data() : hs.ta.data());
        ex.for_each(V, [=] TC_HD(uint32_t v) {
            double area = 0.0, w = 0.0, wt = 0.0;
            for (uint32_t i = coff[v]; i < coff[v + 1]; ++i) {
                const uint32_t cn = corners[i], f = cn / 3, k = cn % 3;
                const uint32_t k1 = (k + 1) % 3, k2 = (k + 2) % 3;
                area += double(farea[f]) * (1.0 / 3.0);
                // the edge to corner k1 is opposite corner k2, and the reverse
                const double w1 = cot[3 * f + k2], w2 = cot[3 * f + k1];
                w += w1 + w2;
                wt += w1 * in[faces[3 * f + k1]] + w2 * in[faces[3 * f + k2]];
            }
            const double num = area * (t0[v] * inv_dt + q[v] + c * amb) + D * wt;
            const double den = area * (inv_dt + c) + D * w;
            const double t = den > 0.0 ? num / den : double(t0[v]);
            out[v] = t == t ? saturate_temperature(t) : t0[v];  // inf / inf (a face area past float) keeps t0
        });
        in = out;
    }
}

}  // namespace tc
