// cloth_on.h - Cloth implemented once over an execution policy Ex (CpuExec or
// CudaExec). backend_cpu.cpp and backend_cuda.cu instantiate it; neither holds
// any algorithm of its own.
#pragma once

#include <chrono>
#include <cmath>
#include <string>

#include "backends/cloth.h"
#include "backends/cloth_buffers.h"
#include "backends/cloth_tethers.h"
#include "backends/cloth_setup.h"
#include "core/cloth_state.h"
#include "core/error.h"
#include "exec/stamps.h"
#include "heat/heat_diffusion.h"
#include "heat/heat_pending.h"
#include "heat/heat_shrink.h"
#include "heat/melt.h"
#include "remesh/crack_tips.h"
#include "remesh/knife_onto_tip.h"
#include "remesh/cut_mesh.h"
#include "remesh/knife_bounds.h"
#include "solver/build_constraints.h"
#include "solver/pd_step.h"
#include "solver/vertex_normals.h"
#include "tear/find_tear.h"
#include "tear/smallest_new_piece.h"
#include "tear/tear_knife.h"
#include "topology/build_topology.h"
#include "topology/connected_pieces.h"
#include "topology/new_pieces.h"

namespace tc {

// A pull accelerates a vertex as if it weighed at least this fraction of the
// cloth's mean vertex mass (as created).
constexpr float kPullMassFloor = 0.25f;

// A knife this many mean edges long may end its cracks on an edge (Knife::long_stroke).
constexpr float kLongStrokeEdges = 4.0f;
// A turn of the knife within this many mean edges of an end matched to no
// crack tip is dropped (drop_turns_by_free_ends).
constexpr float kTurnNearEnd = 0.15f;

// The length of the knife's middle line.
inline float polyline_length(const Knife& k) {
    float s = 0.0f;
    for (uint32_t j = 1; j < k.size(); ++j)
        s += length((k.a[j] * 0.5f + k.b[j] * 0.5f) - (k.a[j - 1] * 0.5f + k.b[j - 1] * 0.5f));
    return s;
}

// A blade longer than this many rest diagonals of the cloth is trimmed to
// the cloth before its crossings (knife_bounds.h).
constexpr float kLongBlade = 64.0f;

// A tear never cuts off a piece of less rest area than this many of the
// cloth's mean faces (as created).
constexpr uint32_t kMinTornPieceFaces = 12;

template <class T>
void write_one(Array<T>& a, uint32_t i, const T& value) {
    a.memory()->to_space(a.data() + i, &value, sizeof(T));
}
template <class T>
T read_one(const Array<T>& a, uint32_t i) {
    T value;
    a.memory()->to_host(&value, a.data() + i, sizeof(T));
    return value;
}

template <class Ex>
class ClothOn final : public Cloth {
    // What a step changes, kept until it has succeeded. x and v are kept by
    // pd_begin (StepScratch::x_frame, v_frame); temperatures and shrink,
    // which heat writes in place, are copied within the backend's memory
    // (no host sync); a state or constraints replaced by a melt, a tear or
    // new rest frames are moved aside, not copied; the rest are host values.
    struct StepUndo {
        bool state_kept = false, con_kept = false, heat_kept = false;
        bool frame_kept = true;  // StepScratch::x_frame, v_frame hold the frame's start
        ClothState state;  // the state before its first replacement this step
        Constraints con;   // the constraints before new rest frames replaced them
        CrackTips::Saved tips;
        uint64_t version;
        uint32_t tears, melts, fresh_limit;
        typename ClothTethers<Ex>::Due tethers;
        float tear_budget;
        vec3 refused_start;
    };

public:
    ClothOn(Ex& ex, const HostMesh& m, const SolverParams& sp, const CutParams& cp)
        : ex_(ex), sp_(sp), cp_(cp), anchor_(choose_anchor(m.positions)), st_(upload_state(ex, m, sp, anchor_)),
          edge_(mean_edge_length(m)), face_area_(mean_face_area(m)), fresh_limit_(st_.vertex_count),
          created_faces_(uint32_t(m.faces.size() / 3)), created_vertices_(uint32_t(m.positions.size())),
          rest_diagonal_(bounds_diagonal(m.positions)) {
        cp_.max_faces = face_budget(cp, created_faces_);
        cp_.max_vertices = vertex_budget(cp, created_vertices_);
        cp_.mean_edge = edge_;
        sp_.pull_mass_floor = pull_mass_floor();
        tips_.init(ex.memory());
    }

    void activate() const override { ex_.activate(); }
    uint32_t vertex_count() const override { return st_.vertex_count; }
    uint32_t face_count() const override { return st_.face_count; }

    void set_params(const SolverParams& p) override {
        Constraints c = build_constraints(ex_, st_, p);
        st_.con = std::move(c);
        sp_ = p;
        sp_.pull_mass_floor = pull_mass_floor();
        ++version_;
    }
    const SolverParams& params() const override { return sp_; }
    void set_cut_params(const CutParams& p) override {
        cp_ = p;
        cp_.max_faces = face_budget(p, created_faces_);
        cp_.max_vertices = vertex_budget(p, created_vertices_);
        cp_.mean_edge = edge_;
    }

    // A frame: its substeps run as one kernel where the backend has one for
    // a cloth of this size (pd_frame_persistent), else as one recorded
    // sequence of launches (one CUDA graph, re-recorded only when buffers, dt
    // or parameters change); then one check for divergence, the step's only
    // host sync; then heat and tears. All or nothing: a step that fails at
    // any point (divergence, out of memory in a melt or a tear, a device
    // error) leaves the cloth as it was before it (StepUndo).
    void step(float dt) override {
        if (st_.face_count == 0) return;  // everything melted
        const Frame f = open_frame(dt);
        bool diverged = false;
        try {
            bool framed = false;  // one kernel for the whole frame: only where the backend has one
            if constexpr (Ex::kHasFrameKernel)
                framed = pd_frame_persistent(ex_, st_, scratch_, f.p, f.h, f.substeps, f.col, f.tethers);
            if (!framed)
                ex_.run_graph(graph_, graph_key(f.h),
                              [&] { pd_substeps(ex_, st_, scratch_, f.p, f.h, f.substeps, f.col, f.tethers); });
            diverged = pd_diverged(ex_, st_, scratch_);
            ex_.stamp(kStepEnd);
            step_seconds_ = ex_.seconds(kStepBegin, kStepEnd);
        } catch (...) {
            roll_back(undo_);
            throw;
        }
        close_frame(dt, diverged);
    }

    // A step in three parts, so that the cloths of a batch
    // (backends/step_cloths.h) solve their substeps together in between:
    // open_frame does what comes before them, the caller runs them (as
    // batched_view says), close_frame does what comes after. Between open and
    // close the caller may run nothing else on this cloth.
    struct Frame {
        SolverParams p;  // in the local frame (ground height shifted)
        float h;         // the substep
        uint32_t substeps;
        Colliders col;
        const Tethers* tethers;  // null: none
    };
    // Nothing is changed if it throws. batched: the batch's teams keep x and
    // v and clear the flags (BatchedFrame, keep_vertex), and time the solve.
    Frame open_frame(float dt, bool batched = false) {
        Frame f;
        f.substeps = sp_.substeps ? sp_.substeps : 1;
        f.h = dt / float(f.substeps);
        f.col = Colliders{spheres_.data(), static_cast<uint32_t>(sphere_count_)};
        f.p = sp_;
        f.p.ground_height -= anchor_.y;
        bool new_tethers = false;  // timed on their own (last_tether_seconds); a failure changes nothing
        f.tethers = tethers_.for_step(ex_, st_, sp_.tether_scale > 0.0f, new_tethers);
        if (new_tethers) ++version_;
        if (batched) {
            pd_prepare(ex_, st_, scratch_);
        } else {
            ex_.stamp(kStepBegin);
            pd_begin(ex_, st_, scratch_);  // keeps x and v for a rollback
        }
        undo_ = begin_undo();
        undo_.frame_kept = !batched;  // a batch keeps them once its launch ran (close_frame)
        return f;
    }
    BatchedFrame batched_view(const Frame& f) {
        return batched_frame(st_, scratch_, f.p, f.h, f.substeps, f.col, f.tethers);
    }
    // diverged: what the substeps' flags said (the cloth is then restored and
    // Status::diverged thrown); else heat, tears and the render targets, all
    // or nothing as step().
    void close_frame(float dt, bool diverged) {
        undo_.frame_kept = true;  // the substeps ran, so x and v of the frame's start are kept
        try {
            if (diverged) fail(Status::diverged, kDivergedMessage);
            if (heat_on_) heat(dt, undo_);
            if (sp_.tear_strain > 0.0f && st_.face_count) tear(dt, undo_);
            write_render_targets();
        } catch (...) {
            roll_back(undo_);
            throw;
        }
        undo_ = StepUndo{};  // what a melt or a tear replaced goes now, not at the next step
    }
    // An opened frame whose batch failed: back to the state before it. ran:
    // the batch's frames ran to the end (what failed came after), so x and v
    // come back from what the batch kept; else they are as they were, and
    // what the batch kept of them cannot be trusted.
    void abandon_frame(bool ran) noexcept {
        undo_.frame_kept = ran;
        roll_back(undo_);
    }
    void set_step_seconds(double s) { step_seconds_ = s; }
    // Elements (faces + edges) the solve visits: what sizes a batch's teams.
    uint32_t solve_elements() const { return st_.face_count + st_.topo.edge_count; }

    // A quarter of the mean vertex mass at creation (SolverParams::pull_mass_floor).
    float pull_mass_floor() const {
        return created_vertices_ ? kPullMassFloor * sp_.density * face_area_ * float(created_faces_) / float(created_vertices_)
                                 : 0.0f;
    }

    // A melt, unless it would pass the face budget (then the hot part stays
    // until it fits: false).
    bool melt_within_budget(StepUndo& undo) {
        try {
            replace_state(melt(ex_, st_, sp_, cp_), undo);  // with new constraints for the shrink too
        } catch (const Error& e) {
            if (e.status() != Status::budget) throw;
            return false;
        }
        ++melts_;
        tips_.clear();  // vertex ids shifted
        fresh_limit_ = fresh_limit_ < st_.vertex_count ? fresh_limit_ : st_.vertex_count;
        return true;
    }

    // Diffusion and cooling, then shrinking, then what that leaves to do
    // (heat_pending: one host sync): a melt, or new rest frames.
    void heat(float dt, StepUndo& undo) {
        ex_.stamp(kHeatBegin);
        keep_heat(undo);
        heat_diffusion(ex_, st_, heat_, HeatSourcesView{heat_sources_.data(), uint32_t(heat_source_count_)}, sp_, dt);
        heat_shrink(ex_, st_, sp_);
        const uint32_t due = heat_pending(ex_, st_, heat_flags_, sp_);
        if ((due == kHeatMelt && !melt_within_budget(undo)) || due == kHeatNewFrames)
            replace_constraints(build_constraints(ex_, st_, sp_), undo);  // the shrink's new frames
        if (due != kHeatNothing) {
            ++version_;
            tethers_.pins_changed();  // new topology, or the paths shrank
        }
        ex_.stamp(kHeatEnd);
        heat_seconds_ = ex_.seconds(kHeatBegin, kHeatEnd);
    }
    uint32_t melts() const override { return melts_; }
    double last_tether_seconds() const override { return tethers_.last_seconds(); }
    void set_tether_repair(bool on) override { tethers_.set_repair(on); }
    double last_heat_seconds() const override { return heat_seconds_; }

    void set_heat_sources(const std::vector<HeatSource>& world) override {
        heat_sources_ = to_local(world);
        heat_source_count_ = world.size();
        heat_on_ = true;
    }
    void set_temperatures(const float* in) override {
        st_.temperature.upload(in, st_.vertex_count);
        heat_on_ = true;
    }
    void read_temperatures(float* out) const override { st_.temperature.download(out, st_.vertex_count); }

    // Tearing (tear/find_tear.h): while the budget of crack length allows
    // (tear_speed), the loaded crack tip runs on by one mean edge length, or,
    // where no tip is loaded, a new crack starts at the face stretched most.
    // Each tear is a cut in the rest shape (the local frame: no anchor shift)
    // from a vertex; its far end is the crack's new tip.
    void tear(float dt, StepUndo& undo) {
        const float step = edge_;
        const float cap = step * float(sp_.tear_per_step);
        tear_budget_ = minf(tear_budget_ + sp_.tear_speed * dt, cap);
        for (uint32_t i = 0; i < sp_.tear_per_step && tear_budget_ >= step; ++i) {
            Knife knife;
            int from = -1;
            const Held held = tethers_.held();
            if (!loaded_tip_knife(ex_, st_, tips_, held, sp_.tear_strain, step, knife, from) &&
                !find_new_tear(ex_, st_, sp_.tear_strain, fresh_limit_, held, step, knife))
                break;
            if (from < 0 && same_point(knife.given.front(), refused_start_)) break;  // refused before
            fit_tear_ends(ex_, st_, knife);
            const uint32_t pair = tips_.free_pair();
            CutResult r;
            try {
                r = cut_mesh(ex_, st_, knife, true, cp_, sp_, timings_, tips_.staged_pair());
            } catch (const Error& e) {
                if (e.status() != Status::budget) throw;
                break;  // the cloth has all the faces it may have: no more tears
            }
            if (from >= 0) tips_.consume(from);  // run on, or stuck: either way this tip is done
            if (r.faces_cut == 0) continue;
            // no crumbs and no face creation would refuse: such a tear is not made
            if (r.degenerate || smallest_new_piece(ex_, r.state, r.touched.data(), face_area_) < kMinTornPieceFaces * 256u) {
                if (from < 0) refused_start_ = knife.given.front();
                continue;
            }
            const uint32_t kept_ids = st_.vertex_count;
            replace_state(std::move(r.state), undo);
            tips_.record(pair, knife.start_vertex == kNone, vec3{0, 0, 0}, true, vec3{0, 0, 0}, TipSpace::tear);
            tear_budget_ -= step;
            ++version_;
            ++tears_;
            tethers_.cut(kept_ids);
        }
    }
    uint32_t tears() const override { return tears_; }
    uint32_t cuts() const override { return cuts_; }
    uint64_t faces_cut_total() const override { return faces_cut_total_; }
    uint32_t topology_changes() const override { return cuts_ + tears_ + melts_; }
    double last_step_seconds() const override { return step_seconds_; }

    void pin(uint32_t i, vec3 world_target) override {
        const vec3 target = world_target - anchor_;
        // a pin moved to a new target keeps its tethers (hosts move pins
        // every frame); a new pin changes them
        if (!read_one(st_.pinned, i)) tethers_.pins_changed();
        write_one(st_.pin_target, i, target);
        write_one(st_.pinned, i, 1u);
        write_one(st_.x, i, target);
        write_one(st_.v, i, vec3{0.0f, 0.0f, 0.0f});
    }
    void set_pins(const uint32_t* vertices, const vec3* world_targets, uint32_t count) override {
        if (count == 0) return;
        std::vector<vec3> local(world_targets, world_targets + count);
        for (vec3& t : local) t = t - anchor_;
        Memory& mem = ex_.memory();
        Array<uint32_t> av(mem, count), fresh(mem, 1);
        Array<vec3> at(mem, count);
        av.upload(vertices, count);
        at.upload(local);
        fresh.set_zero();
        const uint32_t* vs = av.data();
        const vec3* ts = at.data();
        uint32_t* pinned = st_.pinned.data();
        uint32_t* any_new = fresh.data();
        vec3* tg = st_.pin_target.data();
        vec3* x = st_.x.data();
        vec3* v = st_.v.data();
        // the vertices are distinct (the API checks), so no two threads write one
        ex_.for_each(count, [=] TC_HD(uint32_t k) {
            const uint32_t i = vs[k];
            if (!pinned[i]) atomic_or(any_new, 1u);
            tg[i] = ts[k];
            pinned[i] = 1u;
            x[i] = ts[k];
            v[i] = vec3{0.0f, 0.0f, 0.0f};
        });
        // as pin(): moved pins keep their tethers, new ones change them
        if (read_one(fresh, 0)) tethers_.pins_changed();
    }
    void unpin(uint32_t i) override {
        if (read_one(st_.pinned, i)) tethers_.pins_changed();
        write_one(st_.pinned, i, 0u);
    }
    void pull(uint32_t i, vec3 f) override { write_one(st_.force, i, f); }
    void set_spheres(const std::vector<Sphere>& world) override {
        spheres_ = to_local(world);
        sphere_count_ = world.size();
        ++version_;
    }

    void read_positions(vec3* out) const override { to_world(st_.x, out); }
    void read_rest_positions(vec3* out) const override { to_world(st_.rest, out); }
    void read_velocities(vec3* out) const override { st_.v.download(out, st_.vertex_count); }
    void read_normals(vec3* out) override {
        Array<vec3> n(ex_.memory(), st_.vertex_count);
        vertex_normals(ex_, st_, n.data());
        n.download(out, st_.vertex_count);
    }
    MappedBuffers map_buffers() override { return buffers_.map(ex_, st_, anchor_); }
    uint32_t add_render_target(const RenderTargetDesc& d) override { return buffers_.add_target(ex_, st_, anchor_, d); }
    void remove_render_target(uint32_t id) override { buffers_.remove_target(id); }
    void write_render_targets() override { buffers_.write_targets(ex_, st_, anchor_); }
    void read_uvs(vec2* out) const override { st_.uv.download(out, st_.vertex_count); }
    void read_indices(uint32_t* out) const override { st_.faces.download(out, 3 * size_t(st_.face_count)); }
    void read_mesh(vec3* x, vec3* normals, vec2* uv, uint32_t* indices) override {
        const uint32_t V = st_.vertex_count;
        Array<vec3> n;
        if (normals) {
            n = Array<vec3>(ex_.memory(), V);
            vertex_normals(ex_, st_, n.data());
        }
        if (x) st_.x.download_async(x, V);
        if (normals) n.download_async(normals, V);
        if (uv) st_.uv.download_async(uv, V);
        if (indices) st_.faces.download_async(indices, 3 * size_t(st_.face_count));
        ex_.memory().finish();
        if (x) shift_to_world(x);
    }

    // A cut, going on from the crack tips its ends were given at (see
    // remesh/crack_tips.h): such an end is moved onto the tip's vertex, where
    // the cloth is now. A stroke on from a tip that stays within half an edge
    // of it cuts nothing yet: the tip waits for the knife to move on.
    uint32_t cut(const Knife& world_knife, bool rest_space) override {
        Knife knife = without_repeats(world_knife);
        if (knife.size() < 2) return 0;
        for (vec3& q : knife.a) q = q - anchor_;
        for (vec3& q : knife.b) q = q - anchor_;
        // a blade far longer than the cloth is trimmed to it (knife_bounds.h)
        if (!knife.screen && knife_lines_parallel(knife) &&
            !(length((knife.b[0] - knife.a[0]) * 0.5f) <= kLongBlade * rest_diagonal_) &&  // (overflow: long)
            !clip_knife_to_box(knife, bounding_box(ex_, st_.vertex_count, rest_space ? st_.rest.data() : st_.x.data())))
            return 0;  // no part of it comes near the cloth
        const TipSpace space = knife.screen ? TipSpace::screen : rest_space ? TipSpace::rest : TipSpace::world;
        const uint32_t n = knife.size();
        vec3 first = knife.given.empty() ? vec3{0, 0, 0} : knife.given.front();
        const vec3 last = knife.given.empty() ? vec3{0, 0, 0} : knife.given.back();
        int from[2] = {knife.given.empty() ? -1 : tips_.match(first, space),
                       knife.given.empty() ? -1 : tips_.match(last, space)};
        for (int end = 0; end < 2; ++end) {
            if (from[end] < 0) continue;
            const TipAt t = read_tip(ex_, st_, tips_.slots(), uint32_t(from[end]), rest_space);
            if (t.vertex == kNone) {
                tips_.consume(from[end]);  // the end lay outside the cloth: never a tip
                from[end] = -1;
                continue;
            }
            const uint32_t j = end == 0 ? 0 : n - 1;
            const vec3 shift = shift_onto_tip(knife, j, t.at);
            knife.a[j] = knife.a[j] + shift;
            knife.b[j] = knife.b[j] + shift;
            (end == 0 ? knife.start_vertex : knife.end_vertex) = t.vertex;
            if (from[1 - end] < 0 && knife_within(knife, t.at, 0.5f * edge_)) {
                tips_.move(from[end], end == 0 ? last : first);
                return 0;
            }
            drop_turns_near(knife, end, t.at, 0.5f * edge_);
        }
        if (from[0] < 0) {
            tips_.prepend_held(knife, space);
            first = knife.given.front();
        }
        if (!knife.screen) drop_turns_by_free_ends(knife, from, kTurnNearEnd * edge_);
        knife.long_stroke = !knife.screen && polyline_length(knife) >= kLongStrokeEdges * edge_;
        const uint32_t pair = tips_.free_pair();
        CutResult r = cut_mesh(ex_, st_, knife, rest_space, cp_, sp_, timings_, tips_.staged_pair());
        if (r.degenerate)
            fail(Status::degenerate_triangle,
                 "the cut would leave a triangle of (near) zero rest area, where the knife folds back on itself "
                 "inside a face or meets the cloth twice at one material point; nothing was cut");
        if (r.faces_cut == 0) {
            // off the cloth, or back along the crack: the crack ends here;
            // a stroke from no tip is held for the next one
            for (int end = 0; end < 2; ++end)
                if (from[end] >= 0) tips_.consume(from[end]);
            if (from[0] < 0 && from[1] < 0)
                tips_.hold(knife, space);
            else
                tips_.drop_held();
            return 0;
        }
        tips_.drop_held();
        const uint32_t kept_ids = st_.vertex_count;
        st_ = std::move(r.state);  // the commit: the old state is released only now
        for (int end = 0; end < 2; ++end)
            if (from[end] >= 0) tips_.consume(from[end]);
        tips_.record(pair, from[0] < 0, first, from[1] < 0, last, space);
        ++cuts_;
        faces_cut_total_ += r.faces_cut;
        ++version_;
        tethers_.cut(kept_ids);
        try {
            write_render_targets();
        } catch (const Error& e) {
            fail(e.status(), std::string("the cut was made, but writing the render targets failed: ") + e.what());
        }
        return r.faces_cut;
    }
    const CutTimings& last_cut_timings() const override { return timings_; }

    uint32_t pieces(uint32_t* out) override {
        Array<uint32_t> ids(ex_.memory(), st_.vertex_count);
        const uint32_t n = connected_pieces(ex_, st_.topo, ids.data());
        if (out) ids.download(out, st_.vertex_count);
        return n;
    }
    std::vector<uint32_t> new_pieces() override {
        const uint32_t V = st_.vertex_count;
        Array<uint32_t> ids(ex_.memory(), V);
        const uint32_t n = connected_pieces(ex_, st_.topo, ids.data());
        std::vector<uint32_t> piece(V), tag(V);
        ids.download_async(piece.data(), V);
        st_.piece_tag.download_async(tag.data(), V);
        ex_.memory().finish();
        return pieces_that_came_off(piece, tag, n);
    }
    void mark_pieces() override { connected_pieces(ex_, st_.topo, st_.piece_tag.data()); }

    ClothSnapshot snapshot() const override {
        ClothSnapshot s;
        s.x = st_.x.to_vector();
        for (vec3& q : s.x) q = q + anchor_;
        s.v = st_.v.to_vector();
        s.rest = st_.rest.to_vector();
        for (vec3& q : s.rest) q = q + anchor_;
        s.uv = st_.uv.to_vector();
        s.faces = st_.faces.to_vector();
        s.pinned = st_.pinned.to_vector();
        s.pin_target = st_.pin_target.to_vector();
        for (vec3& q : s.pin_target) q = q + anchor_;
        s.force = st_.force.to_vector();
        s.edges = st_.topo.edges.to_vector();
        s.edge_faces = st_.topo.edge_faces.to_vector();
        s.face_edges = st_.topo.face_edges.to_vector();
        s.mass = st_.con.mass.to_vector();
        s.temperature = st_.temperature.to_vector();
        s.shrink = st_.shrink.to_vector();
        if (const Tethers* t = tethers_.current()) {
            s.tether_anchor = t->anchor.to_vector();
            s.tether_length = t->length.to_vector();
        }
        return s;
    }

private:
    StepUndo begin_undo() {
        StepUndo u;
        u.tips = tips_.save(sp_.tear_strain > 0.0f);  // the slots change only by tears
        u.version = version_;
        u.tears = tears_;
        u.melts = melts_;
        u.fresh_limit = fresh_limit_;
        u.tethers = tethers_.due();
        u.tear_budget = tear_budget_;
        u.refused_start = refused_start_;
        return u;
    }
    void replace_state(ClothState&& next, StepUndo& u) {
        if (!u.state_kept) {
            u.state = std::move(st_);
            u.state_kept = true;
        }
        st_ = std::move(next);
    }
    void replace_constraints(Constraints&& next, StepUndo& u) {
        if (!u.con_kept && !u.state_kept) {  // a kept state holds the constraints already
            u.con = std::move(st_.con);
            u.con_kept = true;
        }
        st_.con = std::move(next);
    }
    void keep_heat(StepUndo& u) {
        const uint32_t V = st_.vertex_count;
        if (heat_undo_.temperature.size() != V) heat_undo_.temperature = Array<float>(ex_.memory(), V);
        if (heat_undo_.shrink.size() != V) heat_undo_.shrink = Array<float>(ex_.memory(), V);
        heat_undo_.temperature.copy_from(st_.temperature, V);
        heat_undo_.shrink.copy_from(st_.shrink, V);
        u.heat_kept = true;
    }
    // Back to the state before the step. Only copies and moves of what was
    // kept: nothing here allocates.
    void roll_back(StepUndo& u) noexcept {
        try {
            if (u.state_kept) st_ = std::move(u.state);
            if (u.con_kept) st_.con = std::move(u.con);
            const uint32_t V = st_.vertex_count;
            if (u.heat_kept) {
                st_.temperature.copy_from(heat_undo_.temperature, V);
                st_.shrink.copy_from(heat_undo_.shrink, V);
            }
            if (u.frame_kept) {
                st_.x.copy_from(scratch_.x_frame, V);
                st_.v.copy_from(scratch_.v_frame, V);
            }
            tips_.restore(u.tips);
            ex_.sync();
        } catch (...) {
            // a device that fails even these copies has lost the context:
            // the error the step reports already says so
        }
        version_ = u.version;
        tears_ = u.tears;
        melts_ = u.melts;
        fresh_limit_ = u.fresh_limit;
        tethers_.restore(u.tethers);
        tear_budget_ = u.tear_budget;
        refused_start_ = u.refused_start;
    }

    // Objects with a centre c (colliders, heat sources) in the local frame,
    // uploaded.
    template <class T>
    Array<T> to_local(const std::vector<T>& world) {
        std::vector<T> s(world);
        for (T& q : s) q.c = q.c - anchor_;
        Array<T> a(ex_.memory(), s.size());
        a.upload(s);
        return a;
    }
    void to_world(const Array<vec3>& a, vec3* out) const {
        a.download(out, st_.vertex_count);
        shift_to_world(out);
    }
    void shift_to_world(vec3* out) const {
        if (anchor_.x != 0.0f || anchor_.y != 0.0f || anchor_.z != 0.0f)
            for (uint32_t i = 0; i < st_.vertex_count; ++i) out[i] = out[i] + anchor_;
    }

    // What a recorded step depends on: the buffers (version_ counts every
    // replacement: cuts, parameter changes, colliders), dt and the parameters.
    uint64_t graph_key(float h) const {
        uint64_t k = 1469598103934665603ull;
        auto mix = [&](const void* p, size_t n) {
            const unsigned char* b = static_cast<const unsigned char*>(p);
            for (size_t i = 0; i < n; ++i) k = (k ^ b[i]) * 1099511628211ull;
        };
        mix(&version_, sizeof(version_));
        mix(&h, sizeof(h));
        mix(&sp_, sizeof(sp_));
        mix(&sphere_count_, sizeof(sphere_count_));
        mix(&st_.vertex_count, sizeof(uint32_t));
        mix(&st_.face_count, sizeof(uint32_t));
        return k;
    }

    Ex& ex_;
    SolverParams sp_;
    CutParams cp_;
    vec3 anchor_;  // the local frame's origin in the world (see choose_anchor)
    ClothState st_;
    StepScratch scratch_;
    Array<Sphere> spheres_;
    size_t sphere_count_ = 0;
    CutTimings timings_;
    double step_seconds_ = 0;
    StepUndo undo_;  // of the step under way (open_frame to close_frame)
    typename Ex::GraphCache graph_;
    uint64_t version_ = 0;
    uint32_t tears_ = 0;
    uint32_t cuts_ = 0;
    uint64_t faces_cut_total_ = 0;
    HeatScratch heat_;
    struct {
        Array<float> temperature, shrink;
    } heat_undo_;  // temperatures and shrink before the step's heat (StepUndo)
    Array<HeatSource> heat_sources_;
    size_t heat_source_count_ = 0;
    Array<uint32_t> heat_flags_;
    bool heat_on_ = false;
    ClothTethers<Ex> tethers_;
    uint32_t melts_ = 0;
    double heat_seconds_ = 0;
    CrackTips tips_;
    float edge_;                 // mean rest edge length at creation: a crack's step
    float face_area_;            // mean rest face area at creation: a crumb's measure
    uint32_t fresh_limit_;       // vertices below it were not made by cuts or tears
    uint32_t created_faces_;     // the face count at creation (the default face budget's base)
    uint32_t created_vertices_;  // ... and the vertex count
    float rest_diagonal_;        // the rest shape's bounding-box diagonal at creation
    float tear_budget_ = 0.0f;   // crack length the tears may still run this step
    ClothBuffers<Ex> buffers_;   // map_buffers and the render targets
    vec3 refused_start_{1e30f, 1e30f, 1e30f};  // where a new crack was last refused
};

}  // namespace tc
