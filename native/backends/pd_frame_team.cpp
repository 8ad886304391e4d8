// pd_frame_team.cpp - the faces' stretch terms in batches (pd_frame_team.h).
#include "backends/pd_frame_team.h"

namespace tc {

// Where the loader picks a function's version by the CPU (GNU ifunc: Linux on
// x86-64), the batches are also compiled for AVX2, eight faces an
// instruction: the same operations in the same order (no FMA: contraction is
// off for the library), so the same bits as the SSE2 version. 9k faces, 2
// threads: about 10% off a step.
#if defined(__GNUC__) && !defined(__clang__) && defined(__linux__) && defined(__x86_64__)
#define TC_WIDE_VECTORS __attribute__((target_clones("avx2", "default")))
#else
#define TC_WIDE_VECTORS
#endif

TC_WIDE_VECTORS void face_terms_batched(const SubstepView& q, const vec3* xc, uint32_t b, uint32_t e) {
    alignas(64) float x[9][kTermBatch], d[4][kTermBatch], w[kTermBatch], out[9][kTermBatch];
    alignas(64) float regular[kTermBatch];  // 1 or 0: a float, since a bool stored from the loop keeps it from vectorising
    const float smin = q.p.strain_min, smax = q.p.strain_max;
    for (uint32_t f0 = b; f0 < e; f0 += kTermBatch) {
        const uint32_t n = e - f0 < kTermBatch ? e - f0 : kTermBatch;
        for (uint32_t j = 0; j < n; ++j) {
            const uint32_t f = f0 + j;
            for (uint32_t k = 0; k < 3; ++k) {
                const vec3 p = xc[q.faces[3 * f + k]];
                x[3 * k][j] = p.x;
                x[3 * k + 1][j] = p.y;
                x[3 * k + 2][j] = p.z;
            }
            for (uint32_t k = 0; k < 4; ++k) d[k][j] = q.dinv[4 * f + k];
            w[j] = q.fw[f];
        }
        for (uint32_t j = 0; j < n; ++j) {
            const vec3 xs[3] = {{x[0][j], x[1][j], x[2][j]}, {x[3][j], x[4][j], x[5][j]}, {x[6][j], x[7][j], x[8][j]}};
            const float dj[4] = {d[0][j], d[1][j], d[2][j], d[3][j]};
            vec3 o[3];
            regular[j] = stretch_terms_regular(xs, dj, w[j], smin, smax, o) ? 1.0f : 0.0f;
            for (uint32_t k = 0; k < 3; ++k) {
                out[3 * k][j] = o[k].x;
                out[3 * k + 1][j] = o[k].y;
                out[3 * k + 2][j] = o[k].z;
            }
        }
        for (uint32_t j = 0; j < n; ++j) {
            const uint32_t f = f0 + j;
            if (regular[j] == 0.0f) {
                face_terms(q, xc, f);
                continue;
            }
            for (uint32_t k = 0; k < 3; ++k)
                q.cforce[q.cslot[3 * f + k]] = vec3{out[3 * k][j], out[3 * k + 1][j], out[3 * k + 2][j]};
        }
    }
}

}  // namespace tc
