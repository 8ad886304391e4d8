// bench_main.cpp - tearcloth_bench: the paper's Table 2 scenes and a scale
// sweep, on the CUDA and CPU backends, per frame and per phase, each GPU
// figure beside its floor (compulsory bytes over measured copy bandwidth) and
// its launch count. Prints a table and writes JSON.
//
//   tearcloth_bench [--backend cuda|cpu|both] [--threads N] [--iterations N]
//                   [--frames N] [--sweep-max FACES] [--cpu-sweep-max FACES]
//                   [--many N] [--cpu-many N] [--many-faces FACES]
//                   [--only 16,17,18,19,many,sweep]
//                   [--scenes DIR] [--json FILE]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bench_scenes.h"
#include "bench_stats.h"
#include "backends/cloth.h"
#include "tearcloth.h"
#include "core/error.h"

using nlohmann::json;
using tcb::Summary;

namespace {

struct Options {
    std::string backend = "both", scenes = "", json_path = "bench.json";
    int threads = 0, iterations = 8, frames = 120, reps = 5;
    int cpu_frames = 20, cpu_reps = 1;  // the CPU is a thousand times slower: fewer samples
    uint32_t sweep_max = 2000000, cpu_sweep_max = 160000;
    uint32_t many = 100, cpu_many = 8, many_faces = 10000;  // the many-cloths scene: cloths and faces each
    std::string only;  // comma-separated scene groups to run (16,17,18,19,many,sweep); empty: all
    bool reorder = true;  // the scene meshes renumbered as tc_mesh_reorder does, as a host would on import
};

// Bytes a phase must move at the least: its inputs read once, its outputs
// written once. The state of V vertices, F faces and E edges: attributes
// (x, v, rest, uv, pin, target, force: 72 B), topology (corner lists 12 B/F +
// 4 B/V, edges and their faces 16 B/E, face edges 12 B/F, faces 12 B/F) and
// constraints (24 B/F, 32 B/E, 8 B/V).
double state_bytes(double V, double F, double E) { return V * (72 + 4 + 8) + F * (12 + 12 + 12 + 24) + E * (16 + 32); }

// One solver iteration must read the positions and the constraint and
// topology data it uses and write the positions. The scenes are flat cloths,
// whose hinges are the vertices' stencils (solver/bend_stencil.h): a count a
// vertex and 8 B an entry, one entry per vertex, per edge end and per corner.
double step_iteration_bytes(double V, double F, double E) {
    return V * (12 + 12 + 12 + 12 + 4 + 4) + F * (12 + 16 + 4 + 12 + 12) + 8 * (V + 2 * E + 3 * F);
}

json summary_json(const Summary& s) { return json{{"median_ms", s.median * 1e3}, {"p10_ms", s.p10 * 1e3}, {"p90_ms", s.p90 * 1e3}, {"n", s.n}}; }

struct CutSamples {
    std::vector<double> total, crossings, cutinfo, scans, nodes, faces, mapping, rebuild;
    std::vector<double> launches, waits;
    void add(const tc::CutTimings& t, double launches_delta, double waits_delta) {
        waits.push_back(waits_delta);
        total.push_back(t.total);
        crossings.push_back(t.crossings);
        cutinfo.push_back(t.cutinfo);
        scans.push_back(t.counts_scans);
        nodes.push_back(t.new_nodes);
        faces.push_back(t.new_faces);
        mapping.push_back(t.mapping);
        rebuild.push_back(t.rebuild);
        launches.push_back(launches_delta);
    }
    json to_json() const {
        return json{{"total", summary_json(tcb::summarize(total))},
                    {"crossings", summary_json(tcb::summarize(crossings))},
                    {"cutinfo", summary_json(tcb::summarize(cutinfo))},
                    {"counts_scans", summary_json(tcb::summarize(scans))},
                    {"new_nodes", summary_json(tcb::summarize(nodes))},
                    {"new_faces", summary_json(tcb::summarize(faces))},
                    {"mapping", summary_json(tcb::summarize(mapping))},
                    {"topology_constraint_rebuild", summary_json(tcb::summarize(rebuild))},
                    {"launches", tcb::summarize(launches).median},
                    {"host_waits", tcb::summarize(waits).median}};
    }
};

// The smallest corner angle (degrees) of a mesh's faces, in rest positions.
double smallest_angle_deg(const std::vector<tc::vec3>& p, const std::vector<uint32_t>& f) {
    double best = 180;
    for (size_t i = 0; i + 2 < f.size(); i += 3)
        for (int k = 0; k < 3; ++k) {
            const tc::vec3 a = p[f[i + k]], b = p[f[i + (k + 1) % 3]], c = p[f[i + (k + 2) % 3]];
            const tc::vec3 u = b - a, v = c - a;
            const double cr = tc::length(tc::cross(u, v)), d = tc::dot(u, v);
            best = std::min(best, std::atan2(cr, d) * 180.0 / 3.14159265358979);
        }
    return best;
}

struct Bench {
    Options opt;
    std::unique_ptr<tc::Backend> be;
    std::string name;
    double bandwidth = 0;
    json out = json::array();

    tc::SolverParams params() const {
        tc::SolverParams p;
        p.iterations = uint32_t(opt.iterations);
        return p;
    }

    std::unique_ptr<tc::Cloth> curtain(const tc::HostMesh& m) {
        auto c = be->create_cloth(m, params(), tc::CutParams{});
        for (uint32_t v : tcb::top_corners(m)) c->pin(v, m.positions[v]);
        return c;
    }

    // host waits of the steps timed since the scene began (step_waits.clear())
    std::vector<double> step_waits;

    // The solve's time; a tethers' rebuild (after a cut) is added to tethers.
    double timed_step(tc::Cloth& c, std::vector<double>& launches, std::vector<double>* tethers = nullptr) {
        const tc::BackendStats s0 = be->stats();
        c.step(1.0f / 60.0f);
        launches.push_back(double(be->stats().launches - s0.launches));
        step_waits.push_back(double(be->stats().host_waits - s0.host_waits));
        if (tethers && c.last_tether_seconds() > 0) tethers->push_back(c.last_tether_seconds());
        return c.last_step_seconds();
    }

    double timed_cut(tc::Cloth& c, const tc::Knife& k, bool rest, CutSamples& cs) {
        const tc::BackendStats s0 = be->stats();
        const uint32_t n = c.cut(k, rest);
        if (n)
            cs.add(c.last_cut_timings(), double(be->stats().launches - s0.launches),
                   double(be->stats().host_waits - s0.host_waits));
        return n ? c.last_cut_timings().total : 0.0;
    }

    // The host syncs (CUDA) a step and a cut make, medians: the cut's are what
    // sizes its arrays, the step's its divergence check and any repair.
    void print_waits(const CutSamples& cs) const {
        std::printf("%-6s %-22s %9s host waits: %.0f a step, %.0f a cut\n", name.c_str(), "", "",
                    tcb::summarize(step_waits).median, tcb::summarize(cs.waits).median);
    }

    void print_row(const std::string& scene, uint32_t faces, const Summary& step, const Summary* cut,
                   const Summary* frame, double step_floor, double launches) {
        std::printf("%-6s %-22s %9u %10.3f %10.3f %10.3f %10.4f %8.0f\n", name.c_str(), scene.c_str(), faces,
                    step.median * 1e3, cut ? cut->median * 1e3 : 0.0, frame ? frame->median * 1e3 : 0.0,
                    step_floor * 1e3, launches);
    }

    // What a scene's cuts or tears left: pieces and the smallest angle, beside
    // the input mesh's own smallest angle.
    void print_quality(tc::Cloth& c, const tc::HostMesh& m) {
        const tc::ClothSnapshot s = c.snapshot();
        std::printf("%-6s %-22s %9s (%u piece(s), smallest angle %.2f deg; the input's %.2f deg)\n", name.c_str(), "", "",
                    c.pieces(nullptr), smallest_angle_deg(s.rest, s.faces), smallest_angle_deg(m.positions, m.faces));
    }

    // Paper scene 16: the curtain cut in six directions, one cut a frame.
    void scene16(const std::string& file, const std::string& label) {
        tc::HostMesh m;
        if (!tcb::load_scene_mesh(opt.scenes + "/" + file, m, opt.reorder)) {
            std::printf("%-6s %-22s (missing %s)\n", name.c_str(), label.c_str(), file.c_str());
            return;
        }
        std::vector<double> steps, cuts, frames, launches, tethers;
        CutSamples cs;
        step_waits.clear();
        uint32_t faces = uint32_t(m.faces.size() / 3), V = 0, E = 0;
        for (int r = 0; r < opt.reps; ++r) {
            auto c = curtain(m);
            for (int w = 0; w < 5; ++w) c->step(1.0f / 60.0f);
            for (int f = 0; f < 6 + 20; ++f) {
                const double s = timed_step(*c, launches, f > 0 ? &tethers : nullptr);
                steps.push_back(s);
                // a frame: the tethers' rebuild the previous cut asked for, the
                // step, this frame's cut
                if (f > 0 && f <= 6) frames.back() += c->last_tether_seconds();
                if (f < 6) {
                    const double k = timed_cut(*c, tcb::scene16_knife(f), true, cs);
                    cuts.push_back(k);
                    frames.push_back(s + k);
                }
            }
            V = c->vertex_count();
            E = uint32_t(c->snapshot().edges.size() / 2);
            if (r + 1 == opt.reps) print_quality(*c, m);
        }
        const Summary st = tcb::summarize(steps), ct = tcb::summarize(cuts), fr = tcb::summarize(frames),
                      te = tcb::summarize(tethers);
        const double floor = double(params().substeps) * opt.iterations * step_iteration_bytes(V, faces, E) / bandwidth;
        print_row(label, faces, st, &ct, &fr, floor, tcb::summarize(launches).median);
        std::printf("%-6s %-22s %9s tethers' rebuild after a cut: %.3f ms\n", name.c_str(), "", "", te.median * 1e3);
        print_waits(cs);
        out.push_back(json{{"backend", name},
                           {"scene", label},
                           {"faces", faces},
                           {"iterations", opt.iterations}, {"substeps", params().substeps},
                           {"step", summary_json(st)},
                           {"step_launches", tcb::summarize(launches).median},
                           {"step_host_waits", tcb::summarize(step_waits).median},
                           {"step_floor_ms", floor * 1e3},
                           {"cut", cs.to_json()},
                           {"cut_floor_ms", 2 * state_bytes(V, faces, E) / bandwidth * 1e3},
                           {"tether_rebuild", summary_json(te)},
                           {"frame_with_cut", summary_json(fr)}});
    }

    // Beside scene 16: a disc cut out of the curtain by one stroke of many
    // points (a lasso tool, a mouse path handed over whole), timed per cut
    // on a fresh curtain each time; the cut tests only the knife's pieces
    // near each edge and face (remesh/knife_boxes.h).
    void loop_cut(const std::string& file, uint32_t points) {
        tc::HostMesh m;
        if (!tcb::load_scene_mesh(opt.scenes + "/" + file, m, opt.reorder)) return;
        std::vector<tc::vec3> loop(points + 1);
        for (uint32_t i = 0; i <= points; ++i) {
            const float a = 2.0f * 3.14159265f * float(i % points) / float(points);
            loop[i] = tc::vec3{0.5f + 0.3f * std::cos(a), 0.5f + 0.3f * std::sin(a), 0.0f};
        }
        const tc::Knife k = tc::knife_from_blade(loop.data(), points + 1, tc::vec3{0, 0, 0.1f});
        std::vector<double> cuts;
        CutSamples cs;
        std::unique_ptr<tc::Cloth> c;
        for (int r = 0; r < 1 + opt.reps; ++r) {  // the first is warm-up
            c = curtain(m);
            const double t = timed_cut(*c, k, true, cs);
            if (r > 0) cuts.push_back(t);
        }
        const std::string label = "16d loop, " + std::to_string(points) + " pts";
        const uint32_t faces = uint32_t(m.faces.size() / 3);
        const Summary ct = tcb::summarize(cuts);
        std::printf("%-6s %-22s %9u %10s %10.3f\n", name.c_str(), label.c_str(), faces, "", ct.median * 1e3);
        print_quality(*c, m);  // two pieces: the disc is out
        out.push_back(json{{"backend", name},
                           {"scene", label},
                           {"faces", faces},
                           {"knife_points", points + 1},
                           {"pieces", c->pieces(nullptr)},
                           {"cut", cs.to_json()}});
    }

    // Paper scene 17: a horizontal drag cutting a little further every frame
    // through the moving cloth (world space).
    void scene17(const std::string& file) {
        tc::HostMesh m;
        if (!tcb::load_scene_mesh(opt.scenes + "/" + file, m, opt.reorder)) return;
        auto c = curtain(m);
        for (int w = 0; w < 30; ++w) c->step(1.0f / 60.0f);
        std::vector<double> steps, cuts, frames, launches;
        CutSamples cs;
        step_waits.clear();
        const int F = opt.frames;
        std::vector<tc::vec3> pos;
        std::vector<double> tethers;
        tc::vec3 last{0.05f, 0.0f, 0.0f};  // the drag's last point: the next stroke starts there
        for (int f = 0; f < F; ++f) {
            const double s = timed_step(*c, launches, &tethers) + c->last_tether_seconds();
            // the drag follows the cloth: at the height of its middle, as the
            // user would aim (one read-back, as a renderer does every frame)
            pos.resize(c->vertex_count());
            c->read_positions(pos.data());
            std::vector<float> ys(pos.size());
            for (size_t i = 0; i < pos.size(); ++i) ys[i] = pos[i].y;
            std::nth_element(ys.begin(), ys.begin() + ys.size() / 2, ys.end());
            const float y = ys[ys.size() / 2];
            const float x1 = 0.05f + 0.9f * (f + 1) / F;
            if (f == 0) last.y = y;
            const tc::vec3 p[2] = {last, {x1, y, 0.0f}};
            last = p[1];
            const double k = timed_cut(*c, tc::knife_from_blade(p, 2, tc::vec3{0, 0, 1.0f}), false, cs);
            steps.push_back(s);
            cuts.push_back(k);
            frames.push_back(s + k);
        }
        const uint32_t faces = uint32_t(m.faces.size() / 3);
        const Summary st = tcb::summarize(steps), ct = tcb::summarize(cuts), fr = tcb::summarize(frames);
        print_row("17 drag cut", faces, st, &ct, &fr, 0, tcb::summarize(launches).median);
        // a drag from 0.05 to 0.95 stays inside: one piece, however many strokes
        print_quality(*c, m);
        print_waits(cs);
        std::printf("%-6s %-22s %9s (step includes the tethers' rebuild after each cut: %.3f ms)\n", name.c_str(), "",
                    "", tcb::summarize(tethers).median * 1e3);
        out.push_back(json{{"backend", name},
                           {"scene", "17 drag cut"},
                           {"faces", faces},
                           {"iterations", opt.iterations}, {"substeps", params().substeps},
                           {"frames", F},
                           {"step_with_tether_rebuild", summary_json(st)},
                           {"step_host_waits", tcb::summarize(step_waits).median},
                           {"tether_rebuild", summary_json(tcb::summarize(tethers))},
                           {"cut", cs.to_json()},
                           {"frame_with_cut", summary_json(fr)}});
    }

    // Paper scene 18: a picked vertex pulled until the cloth tears; the tear
    // runs inside the step, so frames are timed on the host clock (the step
    // ends with a sync anyway).
    void scene18(const std::string& file, const std::string& label) {
        tc::HostMesh m;
        if (!tcb::load_scene_mesh(opt.scenes + "/" + file, m, opt.reorder)) return;
        tc::SolverParams p = params();
        p.tear_strain = 1.5f;
        auto c = be->create_cloth(m, p, tc::CutParams{});
        for (uint32_t v : tcb::top_corners(m)) c->pin(v, m.positions[v]);
        uint32_t picked = 0;
        float best = 1e30f;
        for (uint32_t i = 0; i < m.positions.size(); ++i) {
            const float d = tc::length(m.positions[i] - tc::vec3{0.5f, 0.0f, 0.0f});
            if (d < best) best = d, picked = i;
        }
        std::vector<double> plain, torn;
        for (int f = 0; f < opt.frames; ++f) {
            c->pull(picked, tc::vec3{0.0f, -0.02f * float(f), 0.3f});  // a growing pull, down and out
            const uint32_t t0 = c->tears();
            const auto w0 = std::chrono::steady_clock::now();
            c->step(1.0f / 60.0f);
            const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
            (c->tears() > t0 ? torn : plain).push_back(w);
        }
        const Summary sp = tcb::summarize(plain), st = tcb::summarize(torn);
        std::printf("%-6s %-22s %9u %10.3f %10s %10.3f %10s %8s  (%u tears, %u pieces)\n", name.c_str(),
                    label.c_str(), uint32_t(m.faces.size() / 3), sp.median * 1e3, "-", st.median * 1e3, "-", "-",
                    c->tears(), c->pieces(nullptr));
        print_quality(*c, m);
        out.push_back(json{{"backend", name},
                           {"scene", label},
                           {"faces", uint32_t(m.faces.size() / 3)},
                           {"tear_strain", p.tear_strain},
                           {"tears", c->tears()},
                           {"frame_without_tear", summary_json(sp)},
                           {"frame_with_tear", summary_json(st)}});
    }

    // Paper scene 19: a heat source under the hanging cloth; heat diffuses,
    // the cloth shrinks and melts through. Timed on the host clock (a melt
    // remeshes inside the step); the heat phase's device time is reported
    // on its own.
    void scene19(const std::string& file, const std::string& label) {
        tc::HostMesh m;
        if (!tcb::load_scene_mesh(opt.scenes + "/" + file, m, opt.reorder)) return;
        auto c = curtain(m);
        const tc::vec3 centre{0.5f, 0.35f, 0.0f};
        c->set_heat_sources({tc::HeatSource{centre, 0.25f, 1500.0f}});
        std::vector<double> plain, melted, heat;
        for (int f = 0; f < opt.frames; ++f) {
            const uint32_t m0 = c->melts();
            const auto w0 = std::chrono::steady_clock::now();
            c->step(1.0f / 60.0f);
            const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
            (c->melts() > m0 ? melted : plain).push_back(w);
            heat.push_back(c->last_heat_seconds());
        }
        const Summary sp = tcb::summarize(plain), sm = tcb::summarize(melted), sh = tcb::summarize(heat);
        std::printf("%-6s %-22s %9u %10.3f %10s %10.3f %10s %8s  (%u melts, %u faces now, heat %.3f ms)\n",
                    name.c_str(), label.c_str(), uint32_t(m.faces.size() / 3), sp.median * 1e3, "-",
                    sm.median * 1e3, "-", "-", c->melts(), c->face_count(), sh.median * 1e3);
        out.push_back(json{{"backend", name},
                           {"scene", label},
                           {"faces", uint32_t(m.faces.size() / 3)},
                           {"faces_after", c->face_count()},
                           {"melts", c->melts()},
                           {"frame_without_melt", summary_json(sp)},
                           {"frame_with_melt", summary_json(sm)},
                           {"heat_phase", summary_json(sh)}});
    }

    // Many small cloths, as a game has them: count curtains of `faces` faces
    // each, stepped together (Backend::step_cloths, as tc_context_step does)
    // and, for comparison, the same cloths one by one. Host clock: the batch
    // ends with its host wait, so the device's work is in it.
    void many_cloths(uint32_t count, uint32_t faces) {
        if (count == 0) return;
        const tc::HostMesh m = tcb::grid_with_faces(faces);
        std::vector<std::unique_ptr<tc::Cloth>> cloths;
        std::vector<tc::Cloth*> list;
        for (uint32_t i = 0; i < count; ++i) {
            cloths.push_back(curtain(m));
            list.push_back(cloths.back().get());
        }
        std::vector<tc::StepOutcome> outcomes(count);
        auto batch = [&] { be->step_cloths(list.data(), count, 1.0f / 60.0f, outcomes.data()); };
        auto alone = [&] {
            for (tc::Cloth* c : list) c->step(1.0f / 60.0f);
        };
        for (int w = 0; w < 3; ++w) batch(), alone();
        std::vector<double> together, apart, waits;
        const int frames = std::max(5, opt.frames / 2);
        for (int f = 0; f < frames; ++f) {
            const tc::BackendStats s0 = be->stats();
            auto t0 = std::chrono::steady_clock::now();
            batch();
            together.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            waits.push_back(double(be->stats().host_waits - s0.host_waits));
            t0 = std::chrono::steady_clock::now();
            alone();
            apart.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        uint32_t failed = 0;
        for (const tc::StepOutcome& o : outcomes) failed += o.status != tc::Status::ok;
        const Summary tg = tcb::summarize(together), ap = tcb::summarize(apart);
        const std::string label = std::to_string(count) + " cloths x " + std::to_string(m.faces.size() / 3);
        std::printf("%-6s %-22s %9zu %10.3f %10s %10.3f %10s %8s  (together; one by one %.3f ms, %.0f host wait(s), %u failed)\n",
                    name.c_str(), label.c_str(), size_t(count) * (m.faces.size() / 3), tg.median * 1e3, "-",
                    tg.median * 1e3, "-", "-", ap.median * 1e3, tcb::summarize(waits).median, failed);
        out.push_back(json{{"backend", name},
                           {"scene", "many cloths"},
                           {"cloths", count},
                           {"faces_each", uint32_t(m.faces.size() / 3)},
                           {"iterations", opt.iterations}, {"substeps", params().substeps},
                           {"frame_together", summary_json(tg)},
                           {"frame_one_by_one", summary_json(ap)},
                           {"host_waits_together", tcb::summarize(waits).median},
                           {"failed", failed}});
    }

    void sweep(uint32_t max_faces) {
        for (uint32_t target : {10000u, 40000u, 160000u, 640000u, 1000000u, 2000000u}) {
            if (target > max_faces) break;
            const tc::HostMesh m = tcb::grid_with_faces(target);
            be->reset_peak();
            const size_t base = be->stats().bytes_in_use;
            auto c = curtain(m);
            const uint32_t faces = c->face_count(), V = c->vertex_count();
            const uint32_t E = uint32_t(c->snapshot().edges.size() / 2);
            std::vector<double> steps, launches;
            CutSamples cs;
            for (int w = 0; w < 3; ++w) c->step(1.0f / 60.0f);
            for (int i = 0; i < 10; ++i) steps.push_back(timed_step(*c, launches));
            std::vector<double> cuts;
            for (float x : {0.31f, 0.52f, 0.73f}) cuts.push_back(timed_cut(*c, tcb::vertical_knife(x), true, cs));
            const size_t peak = be->stats().peak_bytes - base;
            const Summary st = tcb::summarize(steps), ct = tcb::summarize(cuts);
            const double floor = double(params().substeps) * opt.iterations * step_iteration_bytes(V, faces, E) / bandwidth;
            print_row("sweep", faces, st, &ct, nullptr, floor, tcb::summarize(launches).median);
            out.push_back(json{{"backend", name},
                               {"scene", "sweep"},
                               {"faces", faces},
                               {"vertices", V},
                               {"iterations", opt.iterations}, {"substeps", params().substeps},
                               {"step", summary_json(st)},
                               {"step_floor_ms", floor * 1e3},
                               {"step_launches", tcb::summarize(launches).median},
                               {"cut", cs.to_json()},
                               {"cut_floor_ms", 2 * state_bytes(V, faces, E) / bandwidth * 1e3},
                               {"peak_bytes", peak},
                               {"peak_bytes_per_face", double(peak) / faces}});
        }
    }
};

}  // namespace

int main(int argc, char** argv) {
    Options opt;
    CLI::App app{"tearcloth benchmark: the paper's Table 2 scenes and a scale sweep"};
    app.add_option("--backend", opt.backend, "cuda, cpu or both")->check(CLI::IsMember({"cuda", "cpu", "both"}));
    app.add_option("--threads", opt.threads, "CPU backend threads (0 = all)");
    app.add_option("--iterations", opt.iterations, "solver iterations per substep (10 substeps a frame)");
    app.add_option("--frames", opt.frames, "frames of the drag-cut scene");
    app.add_option("--reps", opt.reps, "repetitions of scene 16");
    app.add_option("--cpu-frames", opt.cpu_frames, "frames of the drag-cut scene on the CPU");
    app.add_option("--cpu-reps", opt.cpu_reps, "repetitions of scene 16 on the CPU");
    app.add_option("--sweep-max", opt.sweep_max, "largest sweep size on the GPU (faces)");
    app.add_option("--cpu-sweep-max", opt.cpu_sweep_max, "largest sweep size on the CPU (faces)");
    app.add_option("--many", opt.many, "cloths of the many-cloths scene on the GPU (0: none)");
    app.add_option("--cpu-many", opt.cpu_many, "cloths of the many-cloths scene on the CPU (0: none)");
    app.add_option("--many-faces", opt.many_faces, "faces of each cloth of the many-cloths scene");
    app.add_option("--only", opt.only, "run only these scene groups, comma-separated: 16,17,18,19,many,sweep");
    app.add_option("--scenes", opt.scenes, "folder with cloth_*.obj");
    app.add_option("--json", opt.json_path, "where to write the results");
    app.add_flag("--reorder,!--no-reorder", opt.reorder,
                 "renumber the scene meshes for locality (tc_mesh_reorder) before use (default), or keep the files' order");
    CLI11_PARSE(app, argc, argv);
    if (opt.scenes.empty()) opt.scenes = TC_BENCH_SCENES_DIR;

    json all;
    try {
        std::vector<std::string> backends;
        if (opt.backend != "cpu") backends.push_back("cuda");
        if (opt.backend != "cuda") backends.push_back("cpu");
        std::printf("%-6s %-22s %9s %10s %10s %10s %10s %8s\n", "", "scene", "faces", "step ms", "cut ms",
                    "frame ms", "floor ms", "launch");
        for (const std::string& b : backends) {
            Bench bench;
            bench.opt = opt;
            bench.name = b;
            if (b == "cpu") {
                bench.opt.frames = opt.cpu_frames;
                bench.opt.reps = opt.cpu_reps;
            }
            if (b == "cuda") {
                if (!tc::cuda_backend_available()) {
                    std::printf("cuda   (no CUDA device: skipped)\n");
                    continue;
                }
                bench.be = tc::make_cuda_backend(0);
            } else {
                bench.be = tc::make_cpu_backend(opt.threads);
            }
            bench.bandwidth = bench.be->copy_bandwidth();
            std::printf("# %s: %s, copy bandwidth %.0f GB/s (read + write); scene meshes %s\n", b.c_str(),
                        bench.be->device_name().c_str(), bench.bandwidth * 1e-9,
                        opt.reorder ? "reordered (tc_mesh_reorder)" : "in their files' order");
            auto wanted = [&](const char* group) {
                return opt.only.empty() || ("," + opt.only + ",").find("," + std::string(group) + ",") != std::string::npos;
            };
            if (wanted("16")) {
                bench.scene16("cloth_2822.obj", "16a six cuts");
                bench.scene16("cloth_9022.obj", "16b six cuts");
                bench.scene16("cloth_38298.obj", "16c six cuts");
                bench.loop_cut("cloth_38298.obj", 1024);
            }
            if (wanted("17")) bench.scene17("cloth_38298.obj");
            if (wanted("18")) {
                bench.scene18("cloth_2822.obj", "18a pull tear");
                bench.scene18("cloth_9022.obj", "18b pull tear");
            }
            if (wanted("19")) {
                bench.scene19("cloth_2822.obj", "19a heat melt");
                bench.scene19("cloth_9022.obj", "19b heat melt");
            }
            if (wanted("many")) {
                bench.many_cloths(b == "cuda" ? opt.many : opt.cpu_many, opt.many_faces);
                // On CUDA a batched cloth is one block of one multiprocessor:
                // two mid-size curtains show whether that loses to their own
                // steps across the whole card, where a batch gains least.
                if (b == "cuda" && opt.many) bench.many_cloths(2, 9000);
            }
            if (wanted("sweep")) bench.sweep(b == "cuda" ? opt.sweep_max : opt.cpu_sweep_max);
            all[b] = json{{"device", bench.be->device_name()},
                          {"copy_bandwidth_GBps", bench.bandwidth * 1e-9},
                          {"meshes_reordered", opt.reorder},
                          {"results", bench.out}};
        }
    } catch (const tc::Error& e) {
        std::fprintf(stderr, "tearcloth_bench: %s (%s)\n", e.what(), tc_status_string(static_cast<tc_status>(e.status())));
        return 1;
    }
    std::ofstream(opt.json_path) << all.dump(2) << "\n";
    std::printf("wrote %s\n", opt.json_path.c_str());
    return 0;
}
