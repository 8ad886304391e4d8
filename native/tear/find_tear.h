// find_tear.h - where the cloth tears under load. A tear is a crack: it runs
// on from its tips (remesh/crack_tips.h) while the stress ahead of them passes
// the threshold, and a new crack starts only where no tip is loaded, at the
// face stretched most. Either way the crack goes through faces, perpendicular
// to the largest principal stretch, in the rest shape; the tear itself is a
// cut (remesh/cut_mesh.h) that starts at a vertex.
#pragma once

#include "core/cloth_state.h"
#include "exec/atomics.h"
#include "remesh/knife.h"
#include "solver/element_math.h"
#include "topology/boundary_vertices.h"

namespace tc {

// Face f's largest principal stretch and the rest-space direction of the
// line it would tear along (unit, perpendicular to the stretch, in the face's
// plane); 0 for a degenerate face.
TC_HD TC_INLINE float face_tear_line(uint32_t f, const uint32_t* faces, const vec3* x, const vec3* X,
                                     const float* dinv, vec3& line) {
    vec2 G[3];
    triangle_gradients(dinv + 4 * f, G);
    const uint32_t a = faces[3 * f], b = faces[3 * f + 1], c = faces[3 * f + 2];
    const vec3 xs[3] = {x[a], x[b], x[c]};
    vec3 c0, c1;
    deformation(xs, G, c0, c1);
    float vx, vy;
    const float s1 = principal_stretch(c0, c1, vx, vy);
    const vec3 e1 = X[b] - X[a], e2 = X[c] - X[a];
    const vec3 n = cross(e1, e2);
    const float nl = length(n), l1 = length(e1);
    line = vec3{0.0f, 0.0f, 0.0f};
    if (!(nl > 0.0f) || !(l1 > 0.0f) || !is_finite(s1)) return 0.0f;
    const vec3 nn = n * (1.0f / nl), u = e1 * (1.0f / l1), w = cross(nn, u);
    line = cross(nn, u * vx + w * vy);
    const float ll = length(line);
    if (!(ll > 0.0f)) return 0.0f;
    line = line * (1.0f / ll);
    return s1;
}

// Which vertices may tear: those a tether holds to a pin (a piece that came
// off every pin falls freely and tears no more), or all without tethers.
// Vertices at or past `count` (made since the tethers were built) may.
struct Held {
    const uint32_t* anchor = nullptr;  // #count tether anchors (kNone: free), or null
    uint32_t count = 0;
    TC_HD bool face(const uint32_t* faces, uint32_t f) const {
        if (!anchor) return true;
        for (uint32_t k = 0; k < 3; ++k) {
            const uint32_t v = faces[3 * f + k];
            if (v < count && anchor[v] == kNone) return false;
        }
        return true;
    }
};

// The load on one crack tip: the largest stretch of the faces within two
// rings of the tip vertex, the tear line there, pointing ahead of the crack
// (away from the crack's last edge), and the tip's rest position.
struct TipLoad {
    uint32_t vertex;  // the tip's vertex (kNone where the slot holds none)
    float stretch;    // 0 where the slot holds no tip
    vec3 at;
    vec3 line;
    vec3 normal;  // of the rest shape at the tip (unit)
};

// slots: #S tip vertex ids (kNone where empty), in the backend's memory.
template <class Ex>
void tip_loads(Ex& ex, const ClothState& st, const uint32_t* slots, uint32_t S, Held held, TipLoad* out) {
    const uint32_t V = st.vertex_count;
    const uint32_t* faces = st.faces.data();
    const uint32_t* off = st.topo.corner_offsets.data();
    const uint32_t* corners = st.topo.corners.data();
    const uint32_t* fe = st.topo.face_edges.data();
    const uint32_t* ef = st.topo.edge_faces.data();
    const vec3* x = st.x.data();
    const vec3* X = st.rest.data();
    const float* dinv = st.con.face_dinv.data();
    ex.for_each(S, [=] TC_HD(uint32_t s) {
        TipLoad r{kNone, 0.0f, vec3{0.0f, 0.0f, 0.0f}, vec3{0.0f, 0.0f, 0.0f}, vec3{0.0f, 0.0f, 0.0f}};
        const uint32_t v = slots[s];
        if (v >= V) {
            out[s] = r;
            return;
        }
        r.vertex = v;
        r.at = X[v];
        // behind the tip: the crack's last edge, whose far end sits on both
        // sides of the crack (two boundary edges from the tip)
        vec3 back{0.0f, 0.0f, 0.0f};
        for (uint32_t i = off[v]; i < off[v + 1]; ++i) {
            const uint32_t f = corners[i] / 3, k = corners[i] % 3;
            r.normal = r.normal + cross(X[faces[3 * f + 1]] - X[faces[3 * f]], X[faces[3 * f + 2]] - X[faces[3 * f]]);
            for (uint32_t side = 1; side <= 2; ++side) {
                const uint32_t e = fe[3 * f + (k + side) % 3];  // the side from v to corner k + 3 - side
                if (ef[2 * e + 1] == kNone) back = back + (X[faces[3 * f + (k + 3 - side) % 3]] - X[v]);
            }
        }
        const float bl = length(back);
        const vec3 fwd = bl > 0.0f ? back * (-1.0f / bl) : vec3{0.0f, 0.0f, 0.0f};
        // the load ahead of the tip: faces of its two rings not behind it
        float best = 0.0f;
        vec3 best_line{0.0f, 0.0f, 0.0f}, best_c{0.0f, 0.0f, 0.0f};
        for (uint32_t i = off[v]; i < off[v + 1]; ++i) {
            const uint32_t f = corners[i] / 3;
            for (uint32_t j = 0; j < 3; ++j) {
                const uint32_t w = faces[3 * f + j];
                for (uint32_t i2 = off[w]; i2 < off[w + 1]; ++i2) {
                    const uint32_t g = corners[i2] / 3;
                    if (!held.face(faces, g)) continue;
                    const vec3 c = (X[faces[3 * g]] + X[faces[3 * g + 1]] + X[faces[3 * g + 2]]) * (1.0f / 3.0f);
                    if (dot(c - X[v], fwd) < 0.0f) continue;
                    vec3 line;
                    const float s1 = face_tear_line(g, faces, x, X, dinv, line);
                    if (s1 > best) {
                        best = s1;
                        best_line = line;
                        best_c = c;
                    }
                }
            }
        }
        // ahead is away from the crack; without a crack edge (a stale slot),
        // towards the face loaded most
        const vec3 ahead = bl > 0.0f ? fwd : best_c - X[v];
        const float nl = length(r.normal);
        r.normal = nl > 0.0f ? r.normal * (1.0f / nl) : vec3{0.0f, 0.0f, 1.0f};
        r.stretch = best;
        r.line = dot(best_line, ahead) < 0.0f ? best_line * -1.0f : best_line;
        // a crack turns by at most 45 degrees a step: one that turned more
        // would curl back into itself and cut out crumbs
        const float c45 = 0.70710678f;
        if (bl > 0.0f && dot(r.line, fwd) < c45) {
            vec3 side = r.line - fwd * dot(r.line, fwd);
            const float sl = length(side);
            side = sl > 0.0f ? side * (1.0f / sl) : cross(r.normal, fwd);
            r.line = fwd * c45 + side * c45;
        }
        out[s] = r;
    });
}

// The face a new crack starts in, as find_new_tear reads it back.
struct TearFace {
    vec3 line, centre, corner[3];
    uint32_t vertex[3], on_boundary[3];
};

namespace tear_detail {

// #V flags: the vertices of faces that touch a vertex a cut or tear made (at
// or above fresh_limit). A new crack keeps a ring of faces away from the old
// ones, so no crumb is left between them.
template <class Ex>
void near_fresh_vertices(Ex& ex, const ClothState& st, uint32_t fresh_limit, Array<uint32_t>& near) {
    const uint32_t* faces = st.faces.data();
    uint32_t* nr = near.data();
    near.set_zero();
    ex.for_each(st.face_count, [=] TC_HD(uint32_t f) {
        if (faces[3 * f] < fresh_limit && faces[3 * f + 1] < fresh_limit && faces[3 * f + 2] < fresh_limit) return;
        for (uint32_t j = 0; j < 3; ++j) nr[faces[3 * f + j]] = 1u;  // the same value from every writer
    });
}

// The lowest-numbered face of the largest stretch past the threshold among
// held faces away from fresh ones (deterministic), left in *best (the
// backend's memory); false if none passes. Reads back the largest stretch:
// one host sync.
template <class Ex>
bool most_stretched_face(Ex& ex, const ClothState& st, float threshold, const uint32_t* near, Held held,
                         uint32_t* best) {
    Memory& mem = ex.memory();
    const uint32_t F = st.face_count;
    Array<uint32_t> key(mem, F);
    uint32_t* k = key.data();
    const vec3* x = st.x.data();
    const vec3* X = st.rest.data();
    const uint32_t* faces = st.faces.data();
    const float* dinv = st.con.face_dinv.data();
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        vec3 line;
        const float s1 = face_tear_line(f, faces, x, X, dinv, line);
        const bool fresh = !near[faces[3 * f]] && !near[faces[3 * f + 1]] && !near[faces[3 * f + 2]];
        // a stretch >= 0 orders like its float bits
        uint32_t bits;
        memcpy(&bits, &s1, sizeof bits);
        k[f] = (fresh && s1 > threshold && held.face(faces, f)) ? bits : 0u;
    });
    const uint32_t top = ex.reduce_max(k, F);
    if (top == 0) return false;
    ex.for_each(1, [=] TC_HD(uint32_t) { *best = kNone; });
    ex.for_each(F, [=] TC_HD(uint32_t f) {
        if (k[f] == top) atomic_min(best, f);
    });
    return true;
}

// Face *face's (in the backend's memory) tear line, centre and corners, and
// which corners lie on the boundary, in one read.
template <class Ex>
TearFace read_tear_face(Ex& ex, const ClothState& st, const uint32_t* face) {
    Memory& mem = ex.memory();
    const uint32_t V = st.vertex_count;
    const Array<uint32_t> boundary = boundary_vertices(ex, st.topo, V);
    const uint32_t* bd = boundary.data();
    Array<TearFace> found(mem, 1);
    TearFace* fo = found.data();
    const vec3* x = st.x.data();
    const vec3* X = st.rest.data();
    const uint32_t* faces = st.faces.data();
    const float* dinv = st.con.face_dinv.data();
    ex.for_each(1, [=] TC_HD(uint32_t) {
        const uint32_t f = *face;
        face_tear_line(f, faces, x, X, dinv, fo->line);
        fo->centre = vec3{0.0f, 0.0f, 0.0f};
        for (uint32_t i = 0; i < 3; ++i) {
            const uint32_t v = faces[3 * f + i];
            fo->vertex[i] = v;
            fo->corner[i] = X[v];
            fo->on_boundary[i] = bd[v];
            fo->centre = fo->centre + X[v] * (1.0f / 3.0f);
        }
    });
    return found.to_vector()[0];
}

// The knife of a new crack in face h: from the boundary corner nearest the
// line through the centre, inwards for step (the crack opens at once), or
// else a slit of step through the centre.
inline Knife new_crack_knife(const TearFace& h, float step) {
    const vec3 n = cross(h.corner[1] - h.corner[0], h.corner[2] - h.corner[0]);
    const vec3 blade = n * (step / maxf(length(n), 1e-30f));
    int from = -1;
    float nearest = 1e30f;
    for (int i = 0; i < 3; ++i) {
        if (!h.on_boundary[i]) continue;
        const vec3 r = h.corner[i] - h.centre;
        const float off = length(r - h.line * dot(r, h.line));
        if (off < nearest) {
            nearest = off;
            from = i;
        }
    }
    if (from < 0) {
        const vec3 pts[2] = {h.centre - h.line * (0.5f * step), h.centre + h.line * (0.5f * step)};
        return knife_from_blade(pts, 2, blade);
    }
    const vec3 p = h.corner[from];
    const vec3 dir = dot(h.centre - p, h.line) < 0.0f ? h.line * -1.0f : h.line;  // inwards
    const vec3 pts[2] = {p, p + dir * step};
    Knife k = knife_from_blade(pts, 2, blade);
    k.start_vertex = h.vertex[from];
    return k;
}

}  // namespace tear_detail

// Where a new crack starts: the face stretched most past the threshold among
// held faces of vertices below fresh_limit (faces a cut or tear made are left
// to their cracks' tips). The knife runs from a boundary vertex of the face (the
// crack then opens at once) inwards for `step`, or else is a slit of
// `step` through the face's centre; false if no face passes.
template <class Ex>
bool find_new_tear(Ex& ex, const ClothState& st, float threshold, uint32_t fresh_limit, Held held, float step,
                   Knife& out) {
    Array<uint32_t> near(ex.memory(), st.vertex_count), face(ex.memory(), 1);
    tear_detail::near_fresh_vertices(ex, st, fresh_limit, near);
    if (!tear_detail::most_stretched_face(ex, st, threshold, near.data(), held, face.data())) return false;
    const TearFace h = tear_detail::read_tear_face(ex, st, face.data());
    if (!(dot(h.line, h.line) > 0.0f)) return false;
    out = tear_detail::new_crack_knife(h, step);
    return true;
}

}  // namespace tc
