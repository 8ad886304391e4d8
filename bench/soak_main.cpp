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

// The backend under test, as the other suites take it (TC_TEST_BACKEND).
std::string default_backend() {
    const char* env_backend = std::getenv("TC_TEST_BACKEND");
    return env_backend && std::string(env_backend) == "cuda" ? "cuda" : "cpu";
}

struct Options {
    std::string scene = std::string(TC_BENCH_SCENES_DIR) + "/cloth_9022.obj";
    int frames = 2000, threads = 0;
    unsigned seed = 1;
    std::string backend = default_backend();
};

void add_options(CLI::App& app, Options& options) {
    app.add_option("--scene", options.scene, "OBJ cloth in the XY plane over [0, 1]^2");
    app.add_option("--frames", options.frames, "frames of 1/60 s");
    app.add_option("--seed", options.seed, "random seed");
    app.add_option("--threads", options.threads, "CPU threads (0 = all)");
    app.add_option("--backend", options.backend, "cpu or cuda")->check(CLI::IsMember({"cpu", "cuda"}));
}

long peak_rss_kb() {
    FILE* status_file = std::fopen("/proc/self/status", "r");
    if (!status_file) return -1;
    char line[256];
    long kb = -1;
    while (std::fgets(line, sizeof line, status_file))
        if (std::sscanf(line, "VmHWM: %ld kB", &kb) == 1) break;
    std::fclose(status_file);
    return kb;
}

// Null, having said why, if there is none.
tc_context* create_context(const Options& options) {
    tc_context_desc context_desc;
    tc_context_desc_default(&context_desc);
    context_desc.backend = options.backend == "cuda" ? TC_BACKEND_CUDA : TC_BACKEND_CPU;
    context_desc.cpu_thread_count = uint32_t(options.threads);
    tc_context* ctx = nullptr;
    if (tc_context_create(&context_desc, &ctx) != TC_OK) {
        std::fprintf(stderr, "no context: %s\n", tc_last_error());
        return nullptr;
    }
    return ctx;
}

// The mesh with tearing on, pinned along its top edge (y = 1); null, having
// said why, if the library refuses it.
tc_cloth* create_hanging_cloth(tc_context* ctx, const TriMesh& mesh) {
    tc_cloth_desc cloth_desc;
    tc_cloth_desc_init(&cloth_desc, sizeof cloth_desc);
    cloth_desc.tear_strain = 1.4f;
    tc_cloth* cloth = nullptr;
    const uint32_t vertex_count = mesh.vertex_count();
    if (tc_cloth_create_mesh(ctx, &cloth_desc, mesh.positions.data(), vertex_count, mesh.indices.data(),
                             uint32_t(mesh.indices.size()), mesh.uvs.empty() ? nullptr : mesh.uvs.data(),
                             &cloth) != TC_OK) {
        std::fprintf(stderr, "create: %s\n", tc_last_error());
        return nullptr;
    }
    for (uint32_t i = 0; i < vertex_count; ++i)
        if (mesh.positions[3 * i + 1] > 1.0f - 1e-4f) tc_cloth_pin(cloth, i, &mesh.positions[3 * i]);
    return cloth;
}

// Uniform in [0, 1), from the seeded engine: the whole run follows from the seed.
struct RandomUnit {
    std::mt19937 engine;
    std::uniform_real_distribution<float> distribution{0.0f, 1.0f};
    float operator()() { return distribution(engine); }
};

// What the run has seen so far; violation() prints the first ten.
struct Tally {
    int diverged = 0, violations = 0, cuts_made = 0;
    uint32_t faces_max = 0, pieces = 1;
    std::vector<double> frame_ms;

    void violation(int frame, const char* what) {
        if (violations++ < 10) std::printf("frame %d: %s\n", frame, what);
    }
};

constexpr uint32_t kNoVertex = 0xffffffffu;

// A gentle random pull on one vertex, the previous one (if still there)
// released; returns the vertex now pulled.
uint32_t pull_random_vertex(tc_cloth* cloth, uint32_t previous, RandomUnit& random_unit) {
    uint32_t vertex_count = 0, index_count = 0;
    tc_cloth_counts(cloth, &vertex_count, &index_count);
    if (previous != kNoVertex && previous < vertex_count) {
        const float zero[3] = {0, 0, 0};
        tc_cloth_pull(cloth, previous, zero);
    }
    const uint32_t pulled = uint32_t(random_unit() * float(vertex_count)) % vertex_count;
    const float force[3] = {(random_unit() - 0.5f) * 0.04f, -random_unit() * 0.02f, (random_unit() - 0.5f) * 0.04f};
    tc_cloth_pull(cloth, pulled, force);
    return pulled;
}

// A short stroke somewhere on the cloth, in rest or world space in turns.
void cut_random_stroke(tc_cloth* cloth, int frame, RandomUnit& random_unit, Tally& tally) {
    const float start_x = random_unit(), start_y = random_unit(), angle = random_unit() * 6.2831853f,
                length = 0.05f + 0.2f * random_unit();
    const float stroke[6] = {start_x, start_y, 0.0f, start_x + length * std::cos(angle),
                             start_y + length * std::sin(angle), 0.0f};
    const float blade[3] = {0.0f, 0.0f, 0.5f};
    uint32_t faces_cut = 0;
    const tc_status status = (frame / 10) % 2 ? tc_cloth_cut_rest(cloth, stroke, 2, blade, &faces_cut)
                                              : tc_cloth_cut(cloth, stroke, 2, blade, &faces_cut);
    if (status == TC_OK && faces_cut > 0) ++tally.cuts_made;
    if (status != TC_OK && status != TC_ERROR_BUDGET && status != TC_ERROR_DEGENERATE_TRIANGLE)
        tally.violation(frame, tc_last_error());
}

// The cloth as read after a frame; kept from frame to frame so that the reads
// reuse their buffers.
struct Readback {
    std::vector<float> positions, rest;
    std::vector<uint32_t> indices;
};

bool all_finite(const Readback& readback) {
    for (size_t i = 0; i < readback.positions.size(); ++i)
        if (!std::isfinite(readback.positions[i]) || !std::isfinite(readback.rest[i])) return false;
    return true;
}

// The test creation applies (validate_mesh): twice the area not above 1e-7
// of the summed squared lengths of the two edges from a.
bool face_creation_would_refuse(const float* a, const float* b, const float* c) {
    const float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const float normal[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                             e1[0] * e2[1] - e1[1] * e2[0]};
    const float twice_area = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
    return !(twice_area > 1e-7f * (e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2] + e2[0] * e2[0] + e2[1] * e2[1] +
                                   e2[2] * e2[2]));
}

bool any_face_creation_would_refuse(const Readback& readback) {
    const std::vector<float>& rest = readback.rest;
    const std::vector<uint32_t>& indices = readback.indices;
    for (size_t k = 0; k + 2 < indices.size(); k += 3)
        if (face_creation_would_refuse(&rest[3 * indices[k]], &rest[3 * indices[k + 1]], &rest[3 * indices[k + 2]]))
            return true;
    return false;
}

void check_invariants(tc_cloth* cloth, int frame, Readback& readback, Tally& tally) {
    uint32_t vertex_count = 0, index_count = 0;
    tc_cloth_counts(cloth, &vertex_count, &index_count);
    tally.faces_max = std::max(tally.faces_max, index_count / 3);
    readback.positions.resize(3 * size_t(vertex_count));
    readback.rest.resize(3 * size_t(vertex_count));
    readback.indices.resize(index_count);
    tc_cloth_read_positions(cloth, readback.positions.data(), vertex_count);
    tc_cloth_read_rest_positions(cloth, readback.rest.data(), vertex_count);
    tc_cloth_read_indices(cloth, readback.indices.data(), index_count);
    if (!all_finite(readback)) tally.violation(frame, "a non-finite coordinate");
    if (any_face_creation_would_refuse(readback)) tally.violation(frame, "a face creation would refuse");
    tc_cloth_piece_count(cloth, &tally.pieces);
}

Tally run_soak(tc_cloth* cloth, const Options& options) {
    RandomUnit random_unit{std::mt19937(options.seed)};
    Tally tally;
    Readback readback;
    uint32_t pulled = kNoVertex;
    for (int frame = 0; frame < options.frames; ++frame) {
        pulled = pull_random_vertex(cloth, pulled, random_unit);
        const auto frame_start = std::chrono::steady_clock::now();
        if (frame % 10 == 5) cut_random_stroke(cloth, frame, random_unit, tally);
        const tc_status status = tc_cloth_step(cloth, 1.0f / 60.0f);
        tally.frame_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame_start).count());
        if (status == TC_ERROR_DIVERGED && tally.diverged++ == 0)
            std::printf("frame %d: the first diverged step\n", frame);
        if (status != TC_OK && status != TC_ERROR_DIVERGED) tally.violation(frame, tc_last_error());
        check_invariants(cloth, frame, readback, tally);
    }
    return tally;
}

// Flat if nothing piles up over the run.
void print_median_by_tenth(const std::vector<double>& frame_ms) {
    std::printf("median frame ms by tenth of the run:");
    for (int tenth = 0; tenth < 10; ++tenth) {
        const size_t begin = frame_ms.size() * tenth / 10, end = frame_ms.size() * (tenth + 1) / 10;
        std::vector<double> part(frame_ms.begin() + long(begin), frame_ms.begin() + long(end));
        if (part.empty()) continue;
        std::nth_element(part.begin(), part.begin() + long(part.size() / 2), part.end());
        std::printf(" %.2f", part[part.size() / 2]);
    }
    std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"tearcloth soak: tearing, pulls and cuts for many frames, invariants after every frame"};
    Options options;
    add_options(app, options);
    CLI11_PARSE(app, argc, argv);

    TriMesh mesh;
    std::string err;
    if (!load_obj(options.scene, mesh, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 2;
    }
    tc_context* ctx = create_context(options);
    if (!ctx) return 2;
    tc_cloth* cloth = create_hanging_cloth(ctx, mesh);
    if (!cloth) return 2;

    const Tally tally = run_soak(cloth, options);
    std::printf("%s, %d frames, seed %u: %d cuts made, %u pieces, %u faces at most (from %zu), %d diverged steps, "
                "%d violations, peak RSS %ld MB\n",
                options.scene.c_str(), options.frames, options.seed, tally.cuts_made, tally.pieces, tally.faces_max,
                mesh.indices.size() / 3, tally.diverged, tally.violations, peak_rss_kb() / 1024);
    print_median_by_tenth(tally.frame_ms);
    // every cut can add at most two pieces (a stroke meeting two cracks);
    // tears are bounded by the tear speed; more than that is shredding
    const bool shredded = tally.pieces > uint32_t(2 * tally.cuts_made + 8);
    if (shredded) std::printf("more pieces than the cuts explain: shredding\n");
    tc_cloth_destroy(cloth);
    tc_context_destroy(ctx);
    return (tally.diverged || tally.violations || shredded) ? 1 : 0;
}
