// soak_main.cpp - tearcloth_soak: what a player does for minutes, through the
// C API: a cloth hanging from its top edge with tearing on, a random pull on
// a random vertex every frame, a random knife stroke every 10 frames (world
// or rest space in turns), and the invariants after every frame: no diverged
// step, no face creation would refuse, every number finite, no more pieces
// than the cuts and tears explain. It prints the frame time in each tenth of
// the run (flat if nothing piles up), the peak resident memory and the
// counts, and exits 1 on any violation.
//
//   tearcloth_soak --scene cloth_9022.obj --frames 2000 [--seed 1] [--threads 0]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "obj_io.h"
#include "tearcloth.h"

namespace {

long peak_rss_kb() {
    FILE* f = std::fopen("/proc/self/status", "r");
    if (!f) return -1;
    char line[256];
    long kb = -1;
    while (std::fgets(line, sizeof line, f))
        if (std::sscanf(line, "VmHWM: %ld kB", &kb) == 1) break;
    std::fclose(f);
    return kb;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"tearcloth soak: tearing, pulls and cuts for many frames, invariants after every frame"};
    std::string scene = std::string(TC_BENCH_SCENES_DIR) + "/cloth_9022.obj";
    int frames = 2000, threads = 0;
    unsigned seed = 1;
    // the backend under test, as the other suites take it (TC_TEST_BACKEND)
    const char* env_backend = std::getenv("TC_TEST_BACKEND");
    std::string backend = env_backend && std::string(env_backend) == "cuda" ? "cuda" : "cpu";
    app.add_option("--scene", scene, "OBJ cloth in the XY plane over [0, 1]^2");
    app.add_option("--frames", frames, "frames of 1/60 s");
    app.add_option("--seed", seed, "random seed");
    app.add_option("--threads", threads, "CPU threads (0 = all)");
    app.add_option("--backend", backend, "cpu or cuda")->check(CLI::IsMember({"cpu", "cuda"}));
    CLI11_PARSE(app, argc, argv);

    TriMesh mesh;
    std::string err;
    if (!load_obj(scene, mesh, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    tc_context_desc cd;
    tc_context_desc_default(&cd);
    cd.backend = backend == "cuda" ? TC_BACKEND_CUDA : TC_BACKEND_CPU;
    cd.cpu_thread_count = uint32_t(threads);
    tc_context* ctx = nullptr;
    if (tc_context_create(&cd, &ctx) != TC_OK) {
        std::fprintf(stderr, "no context: %s\n", tc_last_error());
        return 2;
    }
    tc_cloth_desc d;
    tc_cloth_desc_init(&d, sizeof d);
    d.tear_strain = 1.4f;
    tc_cloth* c = nullptr;
    const uint32_t V0 = mesh.vertex_count();
    if (tc_cloth_create_mesh(ctx, &d, mesh.positions.data(), V0, mesh.indices.data(), uint32_t(mesh.indices.size()),
                             mesh.uvs.empty() ? nullptr : mesh.uvs.data(), &c) != TC_OK) {
        std::fprintf(stderr, "create: %s\n", tc_last_error());
        return 2;
    }
    for (uint32_t i = 0; i < V0; ++i)
        if (mesh.positions[3 * i + 1] > 1.0f - 1e-4f) tc_cloth_pin(c, i, &mesh.positions[3 * i]);

    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u01(0.0f, 1.0f);
    int diverged = 0, violations = 0, cuts_made = 0;
    constexpr uint32_t kNoVertex = 0xffffffffu;
    uint32_t pulled = kNoVertex;
    std::vector<double> ms;
    std::vector<float> x, r;
    std::vector<uint32_t> idx;
    uint32_t faces_max = 0, pieces = 1;
    auto fail = [&](int frame, const char* what) {
        if (violations++ < 10) std::printf("frame %d: %s\n", frame, what);
    };
    for (int f = 0; f < frames; ++f) {
        uint32_t nv = 0, ni = 0;
        tc_cloth_counts(c, &nv, &ni);
        // a gentle random pull on one vertex (the last one released)
        if (pulled != kNoVertex && pulled < nv) {
            const float zero[3] = {0, 0, 0};
            tc_cloth_pull(c, pulled, zero);
        }
        pulled = uint32_t(u01(rng) * float(nv)) % nv;
        const float force[3] = {(u01(rng) - 0.5f) * 0.04f, -u01(rng) * 0.02f, (u01(rng) - 0.5f) * 0.04f};
        tc_cloth_pull(c, pulled, force);
        const auto t0 = std::chrono::steady_clock::now();
        if (f % 10 == 5) {
            // a short stroke somewhere on the cloth, in rest or world space
            const float px = u01(rng), py = u01(rng), a = u01(rng) * 6.2831853f, len = 0.05f + 0.2f * u01(rng);
            const float pts[6] = {px, py, 0.0f, px + len * std::cos(a), py + len * std::sin(a), 0.0f};
            const float blade[3] = {0.0f, 0.0f, 0.5f};
            uint32_t cut = 0;
            const tc_status s = (f / 10) % 2 ? tc_cloth_cut_rest(c, pts, 2, blade, &cut) : tc_cloth_cut(c, pts, 2, blade, &cut);
            if (s == TC_OK && cut > 0) ++cuts_made;
            if (s != TC_OK && s != TC_ERROR_BUDGET && s != TC_ERROR_DEGENERATE_TRIANGLE) fail(f, tc_last_error());
        }
        const tc_status s = tc_cloth_step(c, 1.0f / 60.0f);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (s == TC_ERROR_DIVERGED && diverged++ == 0) std::printf("frame %d: the first diverged step\n", f);
        if (s != TC_OK && s != TC_ERROR_DIVERGED) fail(f, tc_last_error());

        // the invariants
        tc_cloth_counts(c, &nv, &ni);
        faces_max = std::max(faces_max, ni / 3);
        x.resize(3 * size_t(nv));
        r.resize(3 * size_t(nv));
        idx.resize(ni);
        tc_cloth_read_positions(c, x.data(), nv);
        tc_cloth_read_rest_positions(c, r.data(), nv);
        tc_cloth_read_indices(c, idx.data(), ni);
        for (size_t i = 0; i < x.size(); ++i)
            if (!std::isfinite(x[i]) || !std::isfinite(r[i])) {
                fail(f, "a non-finite coordinate");
                break;
            }
        for (size_t k = 0; k + 2 < idx.size(); k += 3) {
            const float *a = &r[3 * idx[k]], *b = &r[3 * idx[k + 1]], *q = &r[3 * idx[k + 2]];
            const float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {q[0] - a[0], q[1] - a[1], q[2] - a[2]};
            const float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
            const float a2 = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            if (!(a2 > 1e-7f * (e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2] + e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]))) {
                fail(f, "a face creation would refuse");
                break;
            }
        }
        tc_cloth_piece_count(c, &pieces);
    }
    // every cut can add at most two pieces (a stroke meeting two cracks);
    // tears are bounded by the tear speed; more than that is shredding
    std::printf("%s, %d frames, seed %u: %d cuts made, %u pieces, %u faces at most (from %zu), %d diverged steps, "
                "%d violations, peak RSS %ld MB\n",
                scene.c_str(), frames, seed, cuts_made, pieces, faces_max, mesh.indices.size() / 3, diverged, violations,
                peak_rss_kb() / 1024);
    std::printf("median frame ms by tenth of the run:");
    for (int t = 0; t < 10; ++t) {
        const size_t b = ms.size() * t / 10, e = ms.size() * (t + 1) / 10;
        std::vector<double> part(ms.begin() + long(b), ms.begin() + long(e));
        if (part.empty()) continue;
        std::nth_element(part.begin(), part.begin() + long(part.size() / 2), part.end());
        std::printf(" %.2f", part[part.size() / 2]);
    }
    std::printf("\n");
    const bool shredded = pieces > uint32_t(2 * cuts_made + 8);
    if (shredded) std::printf("more pieces than the cuts explain: shredding\n");
    tc_cloth_destroy(c);
    tc_context_destroy(ctx);
    return (diverged || violations || shredded) ? 1 : 0;
}
