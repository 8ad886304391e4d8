// pd_step.h - one projective-dynamics time step (Bouaziz et al. 2014) solved by
// Jacobi iterations with Chebyshev semi-iterative acceleration (Wang 2015).
//
// Each iteration is two launches over the current iterate:
//   faces + edges: the force terms w_f (P(F_f) - F_f) G_k of stretch (P clamps
//            singular values) and w_e K_k (p(q_e) - q_e) of bending, each
//            written where its vertex will find it (Constraints::*_slot)
//   vertices: sum its terms in one contiguous run, Jacobi update
//            x + r / diag, Chebyshev blend, colliders
// Each vertex sums its terms in a fixed order, so the result does not depend
// on thread count or backend. Pinned vertices are held exactly.
#pragma once

#include "core/cloth_state.h"
#include "core/error.h"
#include "core/params.h"
#include "solver/element_math.h"

namespace tc {

// Per-cloth work arrays of the step, kept between steps.
struct StepScratch {
    Array<vec3> s, x0, xa, xb, xc;    // inertial target, substep start, Chebyshev iterates
    Array<vec3> x_frame, v_frame;     // the state before the frame, for a rollback
    Array<vec3> corner_force;  // #F by 3, in vertex order (Constraints::corner_slot)
    Array<vec3> hinge_force;   // #hinge terms, in vertex order (Constraints::hinge_slot)
    Array<uint32_t> bad;       // #V divergence flags
    void ensure(Memory& m, uint32_t V, uint32_t F, uint32_t H) {
        if (s.size() != V) {
            s = Array<vec3>(m, V);
            x0 = Array<vec3>(m, V);
            x_frame = Array<vec3>(m, V);
            v_frame = Array<vec3>(m, V);
            xa = Array<vec3>(m, V);
            xb = Array<vec3>(m, V);
            xc = Array<vec3>(m, V);
            bad = Array<uint32_t>(m, V);
        }
        if (corner_force.size() != 3 * size_t(F)) corner_force = Array<vec3>(m, 3 * size_t(F));
        if (hinge_force.size() != H) hinge_force = Array<vec3>(m, H);
    }
};

struct Colliders {
    const Sphere* spheres = nullptr;  // in the backend's memory
    uint32_t sphere_count = 0;
};

TC_HD TC_INLINE vec3 collide(vec3 x, const SolverParams& p, const Colliders& col) {
    if (p.ground_enabled && x.y < p.ground_height + p.collision_margin) x.y = p.ground_height + p.collision_margin;
    for (uint32_t i = 0; i < col.sphere_count; ++i) {
        const Sphere sp = col.spheres[i];
        const vec3 d = x - sp.c;
        const float r = sp.r + p.collision_margin;
        const float l2 = dot(d, d);
        if (l2 < r * r) {
            const float l = sqrtf(l2);
            x = l > 1e-12f ? sp.c + d * (r / l) : sp.c + vec3{0.0f, r, 0.0f};
        }
    }
    return x;
}

// Chebyshev weight of iteration k (0-based) given the previous one.
inline float chebyshev_omega(uint32_t k, uint32_t delay, float rho, float prev) {
    if (rho <= 0.0f || k < delay) return 1.0f;
    if (k == delay) return 2.0f / (2.0f - rho * rho);
    return 4.0f / (4.0f - rho * rho * prev);
}

// One substep of dt. Vertices whose position turns non-finite or whose speed
// passes p.max_speed are flagged in w.bad (which the caller clears and checks
// once per frame: see pd_check). Launches only kernels, so that a whole frame
// of substeps can be captured as one CUDA graph. w.ensure() must have run.
template <class Ex>
void pd_substep(Ex& ex, ClothState& st, StepScratch& w, const SolverParams& p, float dt, Colliders col) {
    const uint32_t V = st.vertex_count, F = st.face_count, E = st.topo.edge_count;

    vec3* x = st.x.data();
    vec3* v = st.v.data();
    const uint32_t* pinned = st.pinned.data();
    const vec3* target = st.pin_target.data();
    const vec3* force = st.force.data();
    const uint32_t* faces = st.faces.data();
    const uint32_t* edges = st.topo.edges.data();
    const uint32_t* coff = st.topo.corner_offsets.data();
    const uint32_t* cslot = st.con.corner_slot.data();
    const uint32_t* hoff = st.con.hinge_offsets.data();
    const uint32_t* hslot = st.con.hinge_slot.data();
    const float* dinv = st.con.face_dinv.data();
    const float* fw = st.con.face_weight.data();
    const float* hk = st.con.hinge_k.data();
    const uint32_t* hopp = st.con.hinge_opposite.data();
    const float* hrest = st.con.hinge_rest.data();
    const float* hw = st.con.hinge_weight.data();
    const float* mass = st.con.mass.data();
    const float* diag = st.con.diag.data();
    vec3* s = w.s.data();
    vec3* x0 = w.x0.data();
    vec3* cforce = w.corner_force.data();
    vec3* hforce = w.hinge_force.data();
    uint32_t* bad = w.bad.data();
    vec3* prev = w.xa.data();
    vec3* cur = w.xb.data();
    vec3* next = w.xc.data();
    const float inv_dt2 = 1.0f / (dt * dt);

    ex.for_each(V, [=] TC_HD(uint32_t i) {
        x0[i] = x[i];
        vec3 si;
        if (pinned[i]) {
            si = target[i];
        } else {
            vec3 acc = p.gravity;
            if (mass[i] > 0.0f) acc += force[i] * (1.0f / mass[i]);
            si = collide(x[i] + v[i] * dt + acc * (dt * dt), p, col);
        }
        s[i] = si;
        cur[i] = si;
        prev[i] = si;
    });

    float omega = 1.0f;
    for (uint32_t k = 0; k < p.iterations; ++k) {
        omega = chebyshev_omega(k, p.chebyshev_delay, p.chebyshev_rho, omega);
        const float om = omega, gamma = p.relaxation;
        const vec3* xc = cur;
        // Force terms of the faces (stretch) and edges (bending) in one
        // launch, threads [0, F) faces and [F, F + E) edges, each written to
        // the place its vertex gathers it from.
        ex.for_each(F + E, [=] TC_HD(uint32_t id) {
            if (id < F) {
                const uint32_t f = id;
                vec2 G[3];
                triangle_gradients(dinv + 4 * f, G);
                const vec3 xs[3] = {xc[faces[3 * f]], xc[faces[3 * f + 1]], xc[faces[3 * f + 2]]};
                vec3 c0, c1, p0, p1;
                deformation(xs, G, c0, c1);
                project_strain(c0, c1, p.strain_min, p.strain_max, p0, p1);
                const vec3 r0 = (p0 - c0) * fw[f], r1 = (p1 - c1) * fw[f];
                for (uint32_t k = 0; k < 3; ++k) cforce[cslot[3 * f + k]] = r0 * G[k].x + r1 * G[k].y;
                return;
            }
            const uint32_t e = id - F;
            if (hw[e] == 0.0f) return;  // a boundary edge: no terms
            const uint32_t hv[4] = {edges[2 * e], edges[2 * e + 1], hopp[2 * e], hopp[2 * e + 1]};
            const vec3 q = xc[hv[0]] * hk[4 * e] + xc[hv[1]] * hk[4 * e + 1] + xc[hv[2]] * hk[4 * e + 2] +
                           xc[hv[3]] * hk[4 * e + 3];
            const float l = length(q);
            // keep the rest curvature's length, along the current direction
            const vec3 h = (l > 1e-12f ? q * (hrest[e] / l) : q) - q;
            for (uint32_t k = 0; k < 4; ++k)
                if (hslot[4 * e + k] != kNone) hforce[hslot[4 * e + k]] = h * (hw[e] * hk[4 * e + k]);
        });
        const vec3* xp = prev;
        vec3* xn = next;
        ex.for_each(V, [=] TC_HD(uint32_t i) {
            if (pinned[i]) {
                xn[i] = target[i];
                return;
            }
            const float mi = mass[i] * inv_dt2;
            vec3 r = (s[i] - xc[i]) * mi;
            for (uint32_t n = coff[i]; n < coff[i + 1]; ++n) r += cforce[n];
            for (uint32_t n = hoff[i]; n < hoff[i + 1]; ++n) r += hforce[n];
            const float d = mi + diag[i];
            const vec3 jac = d > 0.0f ? xc[i] + r * (1.0f / d) : xc[i];
            const vec3 blended = (jac - xc[i]) * (om * gamma) + (xc[i] - xp[i]) * om + xp[i];
            xn[i] = collide(blended, p, col);
        });
        vec3* t = prev;
        prev = cur;
        cur = next;
        next = t;
    }

    const vec3* xf = cur;
    const float keep = powf(1.0f - p.damping, dt);
    ex.for_each(V, [=] TC_HD(uint32_t i) {
        const vec3 xi = xf[i];
        vec3 vi = (xi - x0[i]) * (1.0f / dt) * keep;
        if (pinned[i]) vi = vec3{0.0f, 0.0f, 0.0f};
        const float reach = p.collision_margin * 1.01f;
        if (p.ground_enabled && xi.y <= p.ground_height + reach) {
            if (vi.y < 0.0f) vi.y = 0.0f;
            vi.x *= 1.0f - p.friction;
            vi.z *= 1.0f - p.friction;
        }
        for (uint32_t k = 0; k < col.sphere_count; ++k) {
            const Sphere sp = col.spheres[k];
            const vec3 d = xi - sp.c;
            const float l = length(d);
            if (l > 1e-12f && l <= sp.r + reach) {
                const vec3 nrm = d * (1.0f / l);
                const float vn = dot(vi, nrm);
                const vec3 vt = vi - nrm * vn;
                vi = vt * (1.0f - p.friction) + nrm * (vn > 0.0f ? vn : 0.0f);
            }
        }
        x[i] = xi;
        v[i] = vi;
        if (!is_finite(xi) || !is_finite(vi) || dot(vi, vi) > p.max_speed * p.max_speed) bad[i] = 1u;
    });
}

// Before a frame's substeps: keeps the state to roll back to and clears the
// divergence flags.
template <class Ex>
void pd_begin(Ex& ex, ClothState& st, StepScratch& w) {
    w.ensure(ex.memory(), st.vertex_count, st.face_count, st.con.hinge_terms);
    w.x_frame.copy_from(st.x, st.vertex_count);
    w.v_frame.copy_from(st.v, st.vertex_count);
    w.bad.set_zero();
}

// After a frame's substeps: throws TC_ERROR_DIVERGED, with the state as it was
// before the frame, if any vertex was flagged. The one host sync of a step.
template <class Ex>
void pd_check(Ex& ex, ClothState& st, StepScratch& w) {
    const uint32_t V = st.vertex_count;
    if (ex.reduce_max(w.bad.data(), V) == 0) return;
    st.x.copy_from(w.x_frame, V);
    st.v.copy_from(w.v_frame, V);
    ex.sync();
    fail(TC_ERROR_DIVERGED, "the step diverged (a position became non-finite or a speed passed max_speed); "
                            "the cloth was restored to its state before the step");
}

}  // namespace tc
