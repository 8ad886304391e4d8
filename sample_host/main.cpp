// tearcloth_sample: a curtain pinned at its two top corners falls under
// gravity. Times every frame (step + the read-back a renderer would do) and
// writes the last frame as OBJ and PNG.
#include <tearcloth.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "frame_stats.h"
#include "obj_io.h"
#include "render_png.h"
#include "sample_util.h"

#ifndef TC_SAMPLE_DEFAULT_SCENE
#define TC_SAMPLE_DEFAULT_SCENE ""
#endif

namespace {

struct Options {
    std::string scene_path, backend_arg = "auto", out_dir = "out";
    uint32_t grid_resolution = 0, iterations = 0, threads = 0;
    int image_size = 800;
    double seconds = 3.0, dt = 1.0 / 60.0;
    // whether --scene, --grid and --iterations were given
    CLI::Option* scene_option = nullptr;
    CLI::Option* grid_option = nullptr;
    CLI::Option* iterations_option = nullptr;
};

void add_options(CLI::App& app, Options& options) {
    options.scene_option =
        app.add_option("--scene", options.scene_path, "OBJ scene (a cloth in the XY plane, top edge at max y)")
            ->check(CLI::ExistingFile);
    options.grid_option = app.add_option("--grid", options.grid_resolution, "use an N x N quad grid instead of a scene")
                              ->check(CLI::Range(1u, 4096u));
    options.grid_option->excludes(options.scene_option);
    app.add_option("--seconds", options.seconds, "simulated time (s)")->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_option("--dt", options.dt, "time step per frame (s), (0, 1]")->capture_default_str()
        ->check(CLI::Range(1e-6, 1.0));
    app.add_option("--backend", options.backend_arg, "auto, cpu or cuda")
        ->capture_default_str()->check(CLI::IsMember({"auto", "cpu", "cuda"}, CLI::ignore_case));
    options.iterations_option =
        app.add_option("--iterations", options.iterations, "Jacobi iterations per step (overrides the default)")
            ->check(CLI::Range(1u, 100000u));
    app.add_option("--out", options.out_dir, "output folder")->capture_default_str();
    app.add_option("--threads", options.threads, "CPU backend worker threads (0 = all)")->capture_default_str();
    app.add_option("--image", options.image_size, "PNG width and height (pixels)")->capture_default_str()
        ->check(CLI::Range(16, 8192));
}

bool all_finite(const std::vector<float>& values) {
    for (float value : values)
        if (!std::isfinite(value)) return false;
    return true;
}

void print_version() {
    const uint32_t version = tc_version();
    std::printf("tearcloth %u.%u.%u\n", version >> 16, (version >> 8) & 0xff, version & 0xff);
}

// Prints the backend and device the context got, which can differ from the
// one asked for (auto).
tc_context* create_context(const Options& options) {
    const std::string& backend_arg = options.backend_arg;
    tc_context_desc cdesc;
    tc_context_desc_default(&cdesc);
    cdesc.backend = backend_arg == "cpu" ? TC_BACKEND_CPU : backend_arg == "cuda" ? TC_BACKEND_CUDA : TC_BACKEND_AUTO;
    cdesc.cpu_thread_count = options.threads;
    tc_context* ctx = nullptr;
    TC_CHECK(tc_context_create(&cdesc, &ctx));
    tc_backend backend = TC_BACKEND_AUTO;
    TC_CHECK(tc_context_backend(ctx, &backend));
    char device[256] = {0};
    TC_CHECK(tc_context_device_name(ctx, device, sizeof device));
    std::printf("backend: %s (requested %s), device: %s\n", backend_name(backend), backend_arg.c_str(), device);
    return ctx;
}

tc_cloth_desc solver_desc(const Options& options) {
    tc_cloth_desc desc;
    tc_cloth_desc_init(&desc, sizeof desc);
    if (*options.iterations_option) desc.iterations = options.iterations;
    return desc;
}

struct Bounds {
    float min_corner[3] = {INFINITY, INFINITY, INFINITY};
    float max_corner[3] = {-INFINITY, -INFINITY, -INFINITY};
};

Bounds bounds_of(const std::vector<float>& xyz) {
    Bounds bounds;
    for (size_t i = 0; i < xyz.size() / 3; ++i)
        for (int axis = 0; axis < 3; ++axis) {
            bounds.min_corner[axis] = std::min(bounds.min_corner[axis], xyz[3 * i + axis]);
            bounds.max_corner[axis] = std::max(bounds.max_corner[axis], xyz[3 * i + axis]);
        }
    return bounds;
}

// The cloth and what its pins hold it to.
struct Curtain {
    tc_cloth* cloth = nullptr;
    std::vector<uint32_t> pins;
    std::vector<float> targets;  // xyz per pin
    Bounds rest_bounds;          // the camera starts from these
    uint32_t vertex_count = 0, face_count = 0;
};

// A grid in the XY plane; its top corners are the ends of its last row of
// vertices.
tc_cloth* create_grid_cloth(tc_context* ctx, const tc_cloth_desc& desc, const Options& options,
                            std::vector<uint32_t>& pins) {
    tc_grid_desc grid;
    tc_grid_desc_default(&grid);
    if (*options.grid_option) grid.res_u = grid.res_v = options.grid_resolution;
    else std::printf("note: default scene %s not found, using a grid\n", TC_SAMPLE_DEFAULT_SCENE);
    const float origin[3] = {0, 0, 0}, axis_u[3] = {1, 0, 0}, axis_v[3] = {0, 1, 0};
    for (int axis = 0; axis < 3; ++axis)
        grid.origin[axis] = origin[axis], grid.axis_u[axis] = axis_u[axis], grid.axis_v[axis] = axis_v[axis];
    tc_cloth* cloth = nullptr;
    TC_CHECK(tc_cloth_create_grid(ctx, &desc, &grid, &cloth));
    const uint32_t top_row = grid.res_v * (grid.res_u + 1);
    pins = {top_row + 0, top_row + grid.res_u};
    std::printf("scene: grid %u x %u quads, %g m x %g m in the XY plane\n", grid.res_u, grid.res_v,
                double(grid.width), double(grid.height));
    return cloth;
}

tc_cloth* create_scene_cloth(tc_context* ctx, const tc_cloth_desc& desc, const std::string& scene_path) {
    TriMesh mesh;
    std::string err;
    if (!load_obj(scene_path, mesh, err)) fail(err);
    // once at import: neighbours near each other in memory, a faster step (the
    // pins below are found by position, so the new numbering is all there is)
    TC_CHECK(tc_mesh_reorder(mesh.positions.data(), mesh.vertex_count(), mesh.indices.data(),
                             uint32_t(mesh.indices.size()), mesh.uvs.empty() ? nullptr : mesh.uvs.data(), nullptr));
    tc_cloth* cloth = nullptr;
    TC_CHECK(tc_cloth_create_mesh(ctx, &desc, mesh.positions.data(), mesh.vertex_count(), mesh.indices.data(),
                                  uint32_t(mesh.indices.size()), mesh.uvs.empty() ? nullptr : mesh.uvs.data(),
                                  &cloth));
    std::printf("scene: %s (reordered for locality)\n", scene_path.c_str());
    return cloth;
}

// The top corners of the rest shape's bounds: (0,1,0) and (1,1,0) for the scenes.
std::vector<uint32_t> top_corner_vertices(const std::vector<float>& rest, const Bounds& bounds) {
    const float mid_z = 0.5f * (bounds.min_corner[2] + bounds.max_corner[2]);
    return {nearest_vertex(rest, {bounds.min_corner[0], bounds.max_corner[1], mid_z}),
            nearest_vertex(rest, {bounds.max_corner[0], bounds.max_corner[1], mid_z})};
}

// Returns the targets, xyz per pin.
std::vector<float> pin_where_they_rest(tc_cloth* cloth, const std::vector<float>& rest,
                                       const std::vector<uint32_t>& pins) {
    std::vector<float> targets;
    for (uint32_t p : pins) {
        const float* t = &rest[3 * size_t(p)];
        TC_CHECK(tc_cloth_pin(cloth, p, t));
        targets.insert(targets.end(), t, t + 3);
        std::printf("pin: vertex %u at (%g, %g, %g)\n", p, double(t[0]), double(t[1]), double(t[2]));
    }
    return targets;
}

// The scene's cloth, or a grid where no scene was given and the default one
// is missing; pinned where its two top corners rest.
Curtain create_curtain(tc_context* ctx, const tc_cloth_desc& desc, const Options& options) {
    const bool use_grid =
        *options.grid_option || (!*options.scene_option && !std::filesystem::exists(TC_SAMPLE_DEFAULT_SCENE));
    const std::string scene_path = *options.scene_option ? options.scene_path : TC_SAMPLE_DEFAULT_SCENE;
    Curtain curtain;
    tc_cloth* cloth = use_grid ? create_grid_cloth(ctx, desc, options, curtain.pins)
                               : create_scene_cloth(ctx, desc, scene_path);
    uint32_t nv = 0, ni = 0;
    TC_CHECK(tc_cloth_counts(cloth, &nv, &ni));
    std::vector<float> rest(size_t(nv) * 3);
    TC_CHECK(tc_cloth_read_rest_positions(cloth, rest.data(), nv));
    curtain.cloth = cloth;
    curtain.rest_bounds = bounds_of(rest);
    if (!use_grid) curtain.pins = top_corner_vertices(rest, curtain.rest_bounds);
    curtain.targets = pin_where_they_rest(cloth, rest, curtain.pins);
    curtain.vertex_count = nv;
    curtain.face_count = ni / 3;
    return curtain;
}

void print_mesh_and_solver(const Curtain& curtain, const tc_cloth_desc& desc) {
    std::printf("mesh: %u vertices, %u faces\n", curtain.vertex_count, curtain.face_count);
    std::printf("solver: %u iterations, %u substeps, stretch %g N/m, strain [%g, %g], damping %g\n", desc.iterations,
                desc.substeps, double(desc.stretch_stiffness), double(desc.strain_min), double(desc.strain_max),
                double(desc.damping));
}

// What a renderer reads back after a frame (read), and what the outputs and
// the sanity check add for the last one (read_uvs_and_velocities).
struct FrameMesh {
    uint32_t nv = 0, ni = 0;  // vertex and index counts
    std::vector<float> pos, nrm, uv, vel;
    std::vector<uint32_t> idx;

    void read(tc_cloth* cloth) {
        TC_CHECK(tc_cloth_counts(cloth, &nv, &ni));
        pos.resize(size_t(nv) * 3);
        nrm.resize(size_t(nv) * 3);
        idx.resize(ni);
        TC_CHECK(tc_cloth_read_positions(cloth, pos.data(), nv));
        TC_CHECK(tc_cloth_read_normals(cloth, nrm.data(), nv));
        TC_CHECK(tc_cloth_read_indices(cloth, idx.data(), ni));
    }
    void read_uvs_and_velocities(tc_cloth* cloth) {
        uv.assign(size_t(nv) * 2, 0.0f);
        vel.assign(size_t(nv) * 3, 0.0f);
        TC_CHECK(tc_cloth_read_uvs(cloth, uv.data(), nv));
        TC_CHECK(tc_cloth_read_velocities(cloth, vel.data(), nv));
    }
};

// Wall time per frame (ms).
struct FrameTimes {
    std::vector<double> frame_ms, step_ms, read_ms;  // frame = step + read-back
};

constexpr size_t kWarmupFrames = 5;

// False, having said so, at the first frame that leaves a position
// non-finite.
bool simulate(tc_cloth* cloth, long frames, double dt, FrameMesh& mesh, FrameTimes& times) {
    using clock = std::chrono::steady_clock;
    const auto to_ms = [](clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
    for (long frame = 0; frame < frames; ++frame) {
        const auto step_start = clock::now();
        TC_CHECK(tc_cloth_step(cloth, float(dt)));
        const auto step_end = clock::now();
        mesh.read(cloth);
        const auto read_end = clock::now();
        times.frame_ms.push_back(to_ms(read_end - step_start));
        times.step_ms.push_back(to_ms(step_end - step_start));
        times.read_ms.push_back(to_ms(read_end - step_end));
        if (!all_finite(mesh.pos)) {
            std::fprintf(stderr, "error: non-finite position after frame %ld\n", frame);
            return false;
        }
    }
    return true;
}

void print_stats_row(const char* name, const FrameStats& stats) {
    std::printf("  %-10s median %8.3f ms  mean %8.3f ms  p95 %8.3f ms  min %8.3f ms  max %8.3f ms\n", name,
                stats.median, stats.mean, stats.p95, stats.min, stats.max);
}

void print_frame_times(const FrameTimes& times, long frames, double dt) {
    const FrameStats frame_summary = frame_stats(times.frame_ms, kWarmupFrames),
                     step_summary = frame_stats(times.step_ms, kWarmupFrames),
                     read_summary = frame_stats(times.read_ms, kWarmupFrames);
    std::printf("frame time (step + read-back of positions, normals, indices), %zu frames%s:\n", frame_summary.count,
                times.frame_ms.size() > kWarmupFrames ? " after 5 warm-up frames" : " (too few to skip warm-up)");
    print_stats_row("frame", frame_summary);
    print_stats_row("step", step_summary);
    print_stats_row("read-back", read_summary);
    std::printf("  simulated %.3f s in %.3f s of frame time (%.2fx real time at the mean)\n", double(frames) * dt,
                std::accumulate(times.frame_ms.begin(), times.frame_ms.end(), 0.0) / 1000.0,
                dt * 1000.0 / frame_summary.mean);
}

// The camera is fitted to the rest shape's bounds, widened to the last
// frame's where the cloth has left them (so that all of it is in view).
// Returns whether it had to be widened.
bool fit_view(RenderInput& picture, const Bounds& rest_bounds, const std::vector<float>& pos) {
    bool widened = false;
    for (int axis = 0; axis < 3; ++axis) {
        picture.view_min[axis] = rest_bounds.min_corner[axis], picture.view_max[axis] = rest_bounds.max_corner[axis];
        for (size_t i = 0; i < pos.size() / 3; ++i) {
            const float coord = pos[3 * i + axis];
            widened |= coord < picture.view_min[axis] || coord > picture.view_max[axis];
            picture.view_min[axis] = std::min(picture.view_min[axis], coord);
            picture.view_max[axis] = std::max(picture.view_max[axis], coord);
        }
    }
    return widened;
}

// out_dir/curtain.obj and out_dir/curtain.png, the pins drawn as markers.
void write_outputs(const std::string& out_dir, int image_size, const FrameMesh& mesh, const Curtain& curtain) {
    std::error_code mkdir_error;
    std::filesystem::create_directories(out_dir, mkdir_error);
    if (mkdir_error) fail("cannot create " + out_dir + ": " + mkdir_error.message());
    const std::string obj_path = (std::filesystem::path(out_dir) / "curtain.obj").string();
    const std::string png_path = (std::filesystem::path(out_dir) / "curtain.png").string();
    std::string err;
    if (!write_obj(obj_path, mesh.pos, mesh.uv, mesh.nrm, mesh.idx, err)) fail(err);
    RenderInput picture;
    picture.positions = &mesh.pos, picture.normals = &mesh.nrm, picture.uvs = &mesh.uv, picture.indices = &mesh.idx;
    picture.markers = curtain.targets;
    if (fit_view(picture, curtain.rest_bounds, mesh.pos))
        std::printf("note: the cloth left the rest shape's bounds; the picture's view is widened to hold it\n");
    if (!render_png(png_path, image_size, image_size, picture, err)) fail(err);
    std::printf("wrote %s and %s\n", obj_path.c_str(), png_path.c_str());
}

// Prints the last frame's height range, top speed and each pin's distance
// from its target; returns the largest of those distances.
double report_sanity(const FrameMesh& mesh, const Curtain& curtain) {
    const std::vector<float>& pos = mesh.pos;
    const std::vector<float>& vel = mesh.vel;
    float y_min = INFINITY, y_max = -INFINITY;
    double max_speed = 0;
    for (uint32_t i = 0; i < mesh.nv; ++i) {
        y_min = std::min(y_min, pos[3 * i + 1]);
        y_max = std::max(y_max, pos[3 * i + 1]);
        max_speed = std::max(max_speed, std::sqrt(double(vel[3 * i]) * vel[3 * i] +
                                                  double(vel[3 * i + 1]) * vel[3 * i + 1] +
                                                  double(vel[3 * i + 2]) * vel[3 * i + 2]));
    }
    std::printf("sanity: y in [%.4f, %.4f] m, max speed %.4f m/s, pinned vertices off target by", double(y_min),
                double(y_max), max_speed);
    double worst_pin_offset = 0;
    for (size_t pin = 0; pin < curtain.pins.size(); ++pin) {
        double offset_squared = 0;
        for (int axis = 0; axis < 3; ++axis) {
            const double delta = double(pos[3 * size_t(curtain.pins[pin]) + axis]) - curtain.targets[3 * pin + axis];
            offset_squared += delta * delta;
        }
        worst_pin_offset = std::max(worst_pin_offset, std::sqrt(offset_squared));
        std::printf(" %g", std::sqrt(offset_squared));
    }
    std::printf(" m\n");
    return worst_pin_offset;
}

}  // namespace

int main(int argc, char** argv) {
    Options options;
    CLI::App app{"tearcloth sample host: a curtain pinned at its two top corners falls under gravity"};
    add_options(app, options);
    CLI11_PARSE(app, argc, argv);
    for (auto& ch : options.backend_arg) ch = char(std::tolower((unsigned char)ch));

    print_version();
    tc_context* ctx = create_context(options);
    const tc_cloth_desc desc = solver_desc(options);
    const Curtain curtain = create_curtain(ctx, desc, options);
    print_mesh_and_solver(curtain, desc);

    const double dt = options.dt;
    const long frames = std::max(1L, std::lround(options.seconds / dt));
    std::printf("simulating %ld frames of dt = %g s (%g s)\n", frames, dt, double(frames) * dt);
    FrameMesh last_frame;
    FrameTimes times;
    if (!simulate(curtain.cloth, frames, dt, last_frame, times)) return 2;
    print_frame_times(times, frames, dt);

    last_frame.read_uvs_and_velocities(curtain.cloth);
    write_outputs(options.out_dir, options.image_size, last_frame, curtain);
    const double worst_pin_offset = report_sanity(last_frame, curtain);
    tc_context_destroy(ctx);  // also destroys the cloth
    if (!all_finite(last_frame.pos)) {
        std::fprintf(stderr, "error: non-finite positions\n");
        return 2;
    }
    if (worst_pin_offset != 0) {
        std::fprintf(stderr, "error: a pinned vertex left its target (by %g m)\n", worst_pin_offset);
        return 3;
    }
    return 0;
}
