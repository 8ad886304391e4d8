// pd_step.h - one projective-dynamics time step (Bouaziz et al. 2014) solved by
// Jacobi iterations with Chebyshev semi-iterative acceleration (Wang 2015).
//
// Each iteration is two launches over the current iterate:
//   faces + edges: the force terms w_f (P(F_f) - F_f) G_k of stretch (P clamps
//            singular values) and w_e K_k (p(q_e) - q_e) of curved bending
//            hinges, each written where its vertex will find it
//            (Constraints::*_slot)
//   vertices: sum its terms in one contiguous run and its flat hinges'
//            linear stencil (bend_stencil.h), Jacobi update x + r / diag,
//            Chebyshev blend, colliders
// Each vertex sums its terms in a fixed order, so the result does not depend
// on thread count or backend. Pinned vertices are held exactly.
#pragma once

#include "core/cloth_state.h"
#include "core/error.h"
#include "core/params.h"
#include "solver/bend_stencil.h"
#include "solver/element_math.h"
#include "solver/tethers.h"

namespace tc {

// Per-cloth work arrays of the step, kept between steps.
struct StepScratch {
    Array<vec3> s, x0, xa, xb, xc;    // inertial target, substep start, Chebyshev iterates
    Array<vec3> x_frame, v_frame;     // the state before the frame, for a rollback
    Array<vec3> corner_force;  // #F by 3, in vertex order (Constraints::corner_slot)
    Array<vec3> hinge_force;   // #hinge terms, in vertex order (Constraints::hinge_slot)
    Array<uint32_t> bad;       // #V divergence flags
    void ensure(Memory& m, uint32_t V, uint32_t F, uint32_t H) {
        // each array checked on its own: an allocation that failed halfway
        // must not leave a short array behind for the next step
        for (Array<vec3>* a : {&s, &x0, &x_frame, &v_frame, &xa, &xb, &xc})
            if (a->size() != V) *a = Array<vec3>(m, V);
        if (bad.size() != V) bad = Array<uint32_t>(m, V);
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
TC_HD TC_INLINE float chebyshev_omega(uint32_t k, uint32_t delay, float rho, float prev) {
    if (rho <= 0.0f || k < delay) return 1.0f;
    if (k == delay) return 2.0f / (2.0f - rho * rho);
    return 4.0f / (4.0f - rho * rho * prev);
}

// Everything a substep's element functions read and write, by value (it is
// passed to kernels whole).
struct SubstepView {
    vec3 *x, *v;
    const uint32_t* pinned;
    const vec3 *target, *force;
    const uint32_t *faces, *edges, *coff, *cslot, *hoff, *hslot, *hopp, *bcount, *bvert;
    const float* bweight;
    const float *dinv, *fw, *hk, *hrest, *hw, *mass, *diag;
    vec3 *s, *x0, *cforce, *hforce;
    vec3* buf[3];  // the Chebyshev iterates, rotated (see iterate_buffers)
    uint32_t* bad;
    const uint32_t* tether_anchor;  // null: no tethers
    const float* tether_length;
    float tether_scale;
    uint32_t V, F, E;  // E: the edges whose hinges the element phase visits (0 or all)
    SolverParams p;
    Colliders col;
    float dt, inv_dt2, keep;
};

inline SubstepView substep_view(ClothState& st, StepScratch& w, const SolverParams& p, float dt, Colliders col,
                                const Tethers* tethers) {
    SubstepView q;
    q.tether_anchor = tethers ? tethers->anchor.data() : nullptr;
    q.tether_length = tethers ? tethers->length.data() : nullptr;
    q.tether_scale = p.tether_scale * (p.tear_strain > 1.0f ? p.tear_strain : 1.0f);
    q.x = st.x.data();
    q.v = st.v.data();
    q.pinned = st.pinned.data();
    q.target = st.pin_target.data();
    q.force = st.force.data();
    q.faces = st.faces.data();
    q.edges = st.topo.edges.data();
    q.coff = st.topo.corner_offsets.data();
    q.cslot = st.con.corner_slot.data();
    q.hoff = st.con.hinge_offsets.data();
    q.hslot = st.con.hinge_slot.data();
    q.hopp = st.con.hinge_opposite.data();
    q.bcount = st.con.bend_count.data();
    q.bvert = st.con.bend_vertex.data();
    q.bweight = st.con.bend_weight.data();
    q.dinv = st.con.face_dinv.data();
    q.fw = st.con.face_weight.data();
    q.hk = st.con.hinge_k.data();
    q.hrest = st.con.hinge_rest.data();
    q.hw = st.con.hinge_weight.data();
    q.mass = st.con.mass.data();
    q.diag = st.con.diag.data();
    q.s = w.s.data();
    q.x0 = w.x0.data();
    q.cforce = w.corner_force.data();
    q.hforce = w.hinge_force.data();
    q.buf[0] = w.xa.data();
    q.buf[1] = w.xb.data();
    q.buf[2] = w.xc.data();
    q.bad = w.bad.data();
    q.V = st.vertex_count;
    q.F = st.face_count;
    // the edges the element phase visits: none where no hinge is curved (a
    // flat rest shape: every hinge is in the vertices' stencils), so that
    // the phase does not walk thousands of edges only to skip each
    q.E = st.con.hinge_terms ? st.topo.edge_count : 0u;
    q.p = p;
    q.col = col;
    q.dt = dt;
    q.inv_dt2 = 1.0f / (dt * dt);
    q.keep = powf(1.0f - p.damping, dt);
    return q;
}

// Iteration k reads buf[cur], buf[prev] and writes buf[next]; the substep's
// start writes cur and prev, its end reads cur after the last iteration.
TC_HD TC_INLINE void iterate_buffers(uint32_t k, uint32_t& prev, uint32_t& cur, uint32_t& next) {
    prev = k % 3u;
    cur = (k + 1u) % 3u;
    next = (k + 2u) % 3u;
}

// The substep's start, per vertex: the inertial target (and the first iterate).
TC_HD TC_INLINE void substep_begin(const SubstepView& q, uint32_t i) {
    const SolverParams& p = q.p;
    q.x0[i] = q.x[i];
    vec3 si;
    if (q.pinned[i]) {
        si = q.target[i];
    } else {
        vec3 acc = p.gravity;
        const float m = maxf(q.mass[i], p.pull_mass_floor);
        if (m > 0.0f) acc += q.force[i] * (1.0f / m);
        si = collide(q.x[i] + q.v[i] * q.dt + acc * (q.dt * q.dt), p, q.col);
    }
    q.s[i] = si;
    q.buf[0][i] = si;
    q.buf[1][i] = si;
}

// Stretch terms of face f, each written where its vertex will gather it.
TC_HD TC_INLINE void face_terms(const SubstepView& q, const vec3* xc, uint32_t f) {
    const uint32_t* faces = q.faces;
    const vec3 xs[3] = {xc[faces[3 * f]], xc[faces[3 * f + 1]], xc[faces[3 * f + 2]]};
    vec3 out[3];
    stretch_terms(xs, q.dinv + 4 * f, q.fw[f], q.p.strain_min, q.p.strain_max, out);
    for (uint32_t k = 0; k < 3; ++k) q.cforce[q.cslot[3 * f + k]] = out[k];
}

// Bending terms of edge e, each written where its vertex will gather it.
TC_HD TC_INLINE void hinge_terms(const SubstepView& q, const vec3* xc, uint32_t e) {
    if (!hinge_is_curved(q.hw, q.hrest, e)) return;  // a boundary edge, or flat: in the vertices' stencil
    const vec3 xs[4] = {xc[q.edges[2 * e]], xc[q.edges[2 * e + 1]], xc[q.hopp[2 * e]], xc[q.hopp[2 * e + 1]]};
    vec3 out[4];
    bending_terms(xs, q.hk + 4 * e, q.hrest[e], q.hw[e], out);
    for (uint32_t k = 0; k < 4; ++k) {
        const uint32_t slot = q.hslot[4 * e + k];
        if (slot != kNone) q.hforce[slot] = out[k];
    }
}

// The element phase's item id: face id (id < F), else edge id - F.
TC_HD TC_INLINE void element_terms(const SubstepView& q, const vec3* xc, uint32_t id) {
    if (id < q.F)
        face_terms(q, xc, id);
    else
        hinge_terms(q, xc, id - q.F);
}

// Per vertex: gather its terms, Jacobi update, Chebyshev blend, colliders.
TC_HD TC_INLINE void vertex_update(const SubstepView& q, const vec3* xc, const vec3* xp, vec3* xn, float om,
                                   uint32_t i) {
    if (q.pinned[i]) {
        xn[i] = q.target[i];
        return;
    }
    const float mi = q.mass[i] * q.inv_dt2;
    // four sums, not one chain of some twenty dependent adds (a few per cent
    // of a CPU step on 9k faces); the order is fixed, so every backend
    // adds the same way
    vec3 rc = (q.s[i] - xc[i]) * mi, rh{0.0f, 0.0f, 0.0f}, rb0{0.0f, 0.0f, 0.0f}, rb1{0.0f, 0.0f, 0.0f};
    for (uint32_t n = q.coff[i]; n < q.coff[i + 1]; ++n) rc += q.cforce[n];
    for (uint32_t n = q.hoff[i]; n < q.hoff[i + 1]; ++n) rh += q.hforce[n];
    const uint32_t b = 3 * q.coff[i] + i, be = b + q.bcount[i];  // the flat hinges (bend_stencil.h)
    uint32_t n = b;
    for (; n + 1 < be; n += 2) {
        rb0 += xc[q.bvert[n]] * q.bweight[n];
        rb1 += xc[q.bvert[n + 1]] * q.bweight[n + 1];
    }
    if (n < be) rb0 += xc[q.bvert[n]] * q.bweight[n];
    const vec3 r = (rc + rh) + (rb0 + rb1);
    const float d = mi + q.diag[i];
    const vec3 jac = d > 0.0f ? xc[i] + r * (1.0f / d) : xc[i];
    const vec3 blended = (jac - xc[i]) * (om * q.p.relaxation) + (xc[i] - xp[i]) * om + xp[i];
    xn[i] = collide(blended, q.p, q.col);
}

// The substep's end, per vertex: velocity, contact friction, divergence flag.
TC_HD TC_INLINE void substep_end(const SubstepView& q, const vec3* xf, uint32_t i) {
    const SolverParams& p = q.p;
    vec3 xi = xf[i];
    if (q.tether_anchor && !q.pinned[i] && q.tether_anchor[i] != kNone) {
        const vec3 c = q.target[q.tether_anchor[i]];
        const vec3 d = xi - c;
        const float l = length(d), lim = q.tether_length[i] * q.tether_scale;
        if (l > lim) xi = c + d * (lim / l);  // pulled back onto the tether's sphere
    }
    vec3 vi = (xi - q.x0[i]) * (1.0f / q.dt) * q.keep;
    if (q.pinned[i]) vi = vec3{0.0f, 0.0f, 0.0f};
    const float reach = p.collision_margin * 1.01f;
    if (p.ground_enabled && xi.y <= p.ground_height + reach) {
        if (vi.y < 0.0f) vi.y = 0.0f;
        vi.x *= 1.0f - p.friction;
        vi.z *= 1.0f - p.friction;
    }
    for (uint32_t k = 0; k < q.col.sphere_count; ++k) {
        const Sphere sp = q.col.spheres[k];
        const vec3 d = xi - sp.c;
        const float l = length(d);
        if (l > 1e-12f && l <= sp.r + reach) {
            const vec3 nrm = d * (1.0f / l);
            const float vn = dot(vi, nrm);
            const vec3 vt = vi - nrm * vn;
            vi = vt * (1.0f - p.friction) + nrm * (vn > 0.0f ? vn : 0.0f);
        }
    }
    q.x[i] = xi;
    q.v[i] = vi;
    if (!is_finite(xi) || !is_finite(vi) || dot(vi, vi) > p.max_speed * p.max_speed) q.bad[i] = 1u;
}

// The substep schedule, written once: the phases of a frame in order, each
// over all its items, with a barrier after each. Per substep: begin (over the
// vertices), then per iteration the element terms (faces and edges) and the
// vertex update, then end (vertices). Both drivers walk it: pd_substeps (one
// launch a phase, recorded as one CUDA graph a frame on CUDA) and the CUDA
// frame kernel (backends/pd_frame_persistent.cuh: grid-stride loops between
// grid-wide barriers). Whether a backend has a frame kernel is its
// executor's kHasFrameKernel.
enum class SubstepPhase : uint8_t { begin, elements, vertices, end };

struct PhaseStep {
    SubstepPhase phase;
    uint32_t prev, cur, next;  // the Chebyshev iterates it reads and writes (iterate_buffers)
    float omega;               // the Chebyshev weight of the iteration (vertices)
};

class SubstepSchedule {
public:
    TC_HD SubstepSchedule(const SolverParams& p, uint32_t substeps)
        : iterations_(p.iterations), delay_(p.chebyshev_delay), rho_(p.chebyshev_rho), substeps_(substeps) {}
    // The next phase; false after the last substep's end.
    TC_HD bool next(PhaseStep& out) {
        if (substep_ >= substeps_) return false;
        out.omega = omega_;
        if (stage_ == kBegin) {
            out.phase = SubstepPhase::begin;
            iterate_buffers(0, out.prev, out.cur, out.next);
            omega_ = 1.0f;
            iteration_ = 0;
            stage_ = kElements;
        } else if (iteration_ < iterations_ && stage_ == kElements) {
            omega_ = chebyshev_omega(iteration_, delay_, rho_, omega_);
            out.phase = SubstepPhase::elements;
            out.omega = omega_;
            iterate_buffers(iteration_, out.prev, out.cur, out.next);
            stage_ = kVertices;
        } else if (iteration_ < iterations_) {
            out.phase = SubstepPhase::vertices;
            iterate_buffers(iteration_, out.prev, out.cur, out.next);
            stage_ = kElements;
            ++iteration_;
        } else {
            out.phase = SubstepPhase::end;
            iterate_buffers(iterations_, out.prev, out.cur, out.next);
            stage_ = kBegin;
            ++substep_;
        }
        return true;
    }

private:
    enum : uint8_t { kBegin, kElements, kVertices };
    uint32_t iterations_, delay_;
    float rho_;
    uint32_t substeps_, substep_ = 0, iteration_ = 0;
    float omega_ = 1.0f;
    uint8_t stage_ = kBegin;
};

// The items a phase runs over.
TC_HD TC_INLINE uint32_t phase_items(const SubstepView& q, SubstepPhase ph) {
    return ph == SubstepPhase::elements ? q.F + q.E : q.V;
}

// Item i of a phase (the frame kernel's dispatch; pd_substeps launches each
// phase's function on its own).
TC_HD TC_INLINE void run_phase_item(const SubstepView& q, const PhaseStep& s, uint32_t i) {
    switch (s.phase) {
        case SubstepPhase::begin: substep_begin(q, i); break;
        case SubstepPhase::elements: element_terms(q, q.buf[s.cur], i); break;
        case SubstepPhase::vertices: vertex_update(q, q.buf[s.cur], q.buf[s.prev], q.buf[s.next], s.omega, i); break;
        case SubstepPhase::end: substep_end(q, q.buf[s.cur], i); break;
    }
}

// A frame of substeps of dt each, as a sequence of launches (one per phase of
// SubstepSchedule), so that a whole frame can be captured as one CUDA graph.
// Vertices whose position turns non-finite or whose speed passes
// p.max_speed are flagged in w.bad (which the caller clears and checks once
// per frame: see pd_diverged). w.ensure() must have run.
template <class Ex>
void pd_substeps(Ex& ex, ClothState& st, StepScratch& w, const SolverParams& p, float dt, uint32_t substeps,
                 Colliders col, const Tethers* tethers = nullptr) {
    const SubstepView q = substep_view(st, w, p, dt, col, tethers);
    SubstepSchedule schedule(p, substeps);
    for (PhaseStep s; schedule.next(s);) {
        const vec3 *xc = q.buf[s.cur], *xp = q.buf[s.prev];
        vec3* xn = q.buf[s.next];
        const float om = s.omega;
        const uint32_t n = phase_items(q, s.phase);
        switch (s.phase) {
            case SubstepPhase::begin: ex.for_each(n, [=] TC_HD(uint32_t i) { substep_begin(q, i); }); break;
            case SubstepPhase::elements: ex.for_each(n, [=] TC_HD(uint32_t id) { element_terms(q, xc, id); }); break;
            case SubstepPhase::vertices:
                ex.for_each(n, [=] TC_HD(uint32_t i) { vertex_update(q, xc, xp, xn, om, i); });
                break;
            case SubstepPhase::end: ex.for_each(n, [=] TC_HD(uint32_t i) { substep_end(q, xc, i); }); break;
        }
    }
}

// The work arrays of a frame, sized for the cloth as it is now.
template <class Ex>
void pd_prepare(Ex& ex, ClothState& st, StepScratch& w) {
    w.ensure(ex.memory(), st.vertex_count, st.face_count, st.con.hinge_terms);
}

// Before a frame's substeps: keeps the state to roll back to and clears the
// divergence flags.
template <class Ex>
void pd_begin(Ex& ex, ClothState& st, StepScratch& w) {
    pd_prepare(ex, st, w);
    w.x_frame.copy_from(st.x, st.vertex_count);
    w.v_frame.copy_from(st.v, st.vertex_count);
    w.bad.set_zero();
}

// A frame of a batch of cloths (backends/step_cloths.h): its substeps' view,
// and where pd_begin would keep x and v. The team that runs the frame makes
// pd_begin's copies itself (keep_vertex), so that a batch costs no copy or
// clear of its own per cloth.
struct BatchedFrame {
    SubstepView q;
    vec3 *x_keep, *v_keep;
    uint32_t substeps;
};

inline BatchedFrame batched_frame(ClothState& st, StepScratch& w, const SolverParams& p, float dt, uint32_t substeps,
                                  Colliders col, const Tethers* tethers) {
    return BatchedFrame{substep_view(st, w, p, dt, col, tethers), w.x_frame.data(), w.v_frame.data(), substeps};
}

// Vertex i's part of pd_begin, before any phase of the frame.
TC_HD TC_INLINE void keep_vertex(const BatchedFrame& b, uint32_t i) {
    b.x_keep[i] = b.q.x[i];
    b.v_keep[i] = b.q.v[i];
    b.q.bad[i] = 0;
}

// After a frame's substeps: whether any vertex was flagged (the caller puts
// the state back: StepScratch::x_frame, v_frame). The one host sync of a step.
template <class Ex>
bool pd_diverged(Ex& ex, ClothState& st, StepScratch& w) {
    return ex.reduce_max(w.bad.data(), st.vertex_count) != 0;
}

// What a diverged step says (Status::diverged).
constexpr const char* kDivergedMessage =
    "the step diverged (a position became non-finite or a speed passed max_speed); "
    "the cloth was restored to its state before the step";

}  // namespace tc
