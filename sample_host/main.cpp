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

bool all_finite(const std::vector<float>& v) {
    for (float x : v)
        if (!std::isfinite(x)) return false;
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    // ------------------------------------------------------------ options
    std::string scene_path, backend_arg = "auto", out_dir = "out";
    uint32_t grid_n = 0, iterations = 0, threads = 0;
    int image_size = 800;
    double seconds = 3.0, dt = 1.0 / 60.0;
    CLI::App app{"tearcloth sample host: a curtain pinned at its two top corners falls under gravity"};
    auto* scene_opt = app.add_option("--scene", scene_path, "OBJ scene (a cloth in the XY plane, top edge at max y)")
                          ->check(CLI::ExistingFile);
    auto* grid_opt = app.add_option("--grid", grid_n, "use an N x N quad grid instead of a scene")
                         ->check(CLI::Range(1u, 4096u));
    grid_opt->excludes(scene_opt);
    app.add_option("--seconds", seconds, "simulated time (s)")->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--dt", dt, "time step per frame (s), (0, 1]")->capture_default_str()->check(CLI::Range(1e-6, 1.0));
    app.add_option("--backend", backend_arg, "auto, cpu or cuda")
        ->capture_default_str()->check(CLI::IsMember({"auto", "cpu", "cuda"}, CLI::ignore_case));
    auto* iter_opt = app.add_option("--iterations", iterations, "Jacobi iterations per step (overrides the default)")
                         ->check(CLI::Range(1u, 100000u));
    app.add_option("--out", out_dir, "output folder")->capture_default_str();
    app.add_option("--threads", threads, "CPU backend worker threads (0 = all)")->capture_default_str();
    app.add_option("--image", image_size, "PNG width and height (pixels)")->capture_default_str()
        ->check(CLI::Range(16, 8192));
    CLI11_PARSE(app, argc, argv);
    for (auto& c : backend_arg) c = char(std::tolower((unsigned char)c));

    const uint32_t v = tc_version();
    std::printf("tearcloth %u.%u.%u\n", v >> 16, (v >> 8) & 0xff, v & 0xff);

    // ------------------------------------------------------------ context
    tc_context_desc cdesc;
    tc_context_desc_default(&cdesc);
    cdesc.backend = backend_arg == "cpu" ? TC_BACKEND_CPU : backend_arg == "cuda" ? TC_BACKEND_CUDA : TC_BACKEND_AUTO;
    cdesc.cpu_thread_count = threads;
    tc_context* ctx = nullptr;
    TC_CHECK(tc_context_create(&cdesc, &ctx));
    tc_backend backend = TC_BACKEND_AUTO;
    TC_CHECK(tc_context_backend(ctx, &backend));
    char device[256] = {0};
    TC_CHECK(tc_context_device_name(ctx, device, sizeof device));
    std::printf("backend: %s (requested %s), device: %s\n", backend_name(backend), backend_arg.c_str(), device);

    // ------------------------------------------------------------ cloth
    tc_cloth_desc desc;
    tc_cloth_desc_init(&desc, sizeof desc);
    if (*iter_opt) desc.iterations = iterations;

    const bool use_grid = *grid_opt || (!*scene_opt && !std::filesystem::exists(TC_SAMPLE_DEFAULT_SCENE));
    if (!*scene_opt && !*grid_opt) scene_path = TC_SAMPLE_DEFAULT_SCENE;
    tc_cloth* cloth = nullptr;
    std::vector<uint32_t> pins;
    if (use_grid) {
        tc_grid_desc grid;
        tc_grid_desc_default(&grid);
        if (*grid_opt) grid.res_u = grid.res_v = grid_n;
        else std::printf("note: default scene %s not found, using a grid\n", TC_SAMPLE_DEFAULT_SCENE);
        const float origin[3] = {0, 0, 0}, au[3] = {1, 0, 0}, av[3] = {0, 1, 0};
        for (int k = 0; k < 3; ++k) grid.origin[k] = origin[k], grid.axis_u[k] = au[k], grid.axis_v[k] = av[k];
        TC_CHECK(tc_cloth_create_grid(ctx, &desc, &grid, &cloth));
        const uint32_t top = grid.res_v * (grid.res_u + 1);
        pins = {top + 0, top + grid.res_u};
        std::printf("scene: grid %u x %u quads, %g m x %g m in the XY plane\n", grid.res_u, grid.res_v,
                    double(grid.width), double(grid.height));
    } else {
        TriMesh mesh;
        std::string err;
        if (!load_obj(scene_path, mesh, err)) fail(err);
        TC_CHECK(tc_cloth_create_mesh(ctx, &desc, mesh.positions.data(), mesh.vertex_count(), mesh.indices.data(),
                                      uint32_t(mesh.indices.size()), mesh.uvs.empty() ? nullptr : mesh.uvs.data(),
                                      &cloth));
        std::printf("scene: %s\n", scene_path.c_str());
    }

    uint32_t nv = 0, ni = 0;
    TC_CHECK(tc_cloth_counts(cloth, &nv, &ni));
    std::vector<float> rest(size_t(nv) * 3);
    TC_CHECK(tc_cloth_read_rest_positions(cloth, rest.data(), nv));
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t i = 0; i < nv; ++i)
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], rest[3 * i + k]), hi[k] = std::max(hi[k], rest[3 * i + k]);
    if (!use_grid) {
        // The top corners of the rest shape's bounds: (0,1,0) and (1,1,0) for the scenes.
        const float zc = 0.5f * (lo[2] + hi[2]);
        pins = {nearest_vertex(rest, {lo[0], hi[1], zc}), nearest_vertex(rest, {hi[0], hi[1], zc})};
    }
    std::vector<float> targets;
    for (uint32_t p : pins) {
        const float* t = &rest[3 * size_t(p)];
        TC_CHECK(tc_cloth_pin(cloth, p, t));
        targets.insert(targets.end(), t, t + 3);
        std::printf("pin: vertex %u at (%g, %g, %g)\n", p, double(t[0]), double(t[1]), double(t[2]));
    }
    std::printf("mesh: %u vertices, %u faces\n", nv, ni / 3);
    std::printf("solver: %u iterations, %u substeps, stretch %g N/m, strain [%g, %g], damping %g\n", desc.iterations,
                desc.substeps, double(desc.stretch_stiffness), double(desc.strain_min), double(desc.strain_max),
                double(desc.damping));

    // ------------------------------------------------------------ frames
    const long frames = std::max(1L, std::lround(seconds / dt));
    const size_t warmup = 5;
    std::printf("simulating %ld frames of dt = %g s (%g s)\n", frames, dt, double(frames) * dt);
    std::vector<float> pos, nrm;
    std::vector<uint32_t> idx;
    std::vector<double> frame_ms, step_ms, read_ms;
    using clock = std::chrono::steady_clock;
    const auto ms = [](clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
    for (long f = 0; f < frames; ++f) {
        const auto t0 = clock::now();
        TC_CHECK(tc_cloth_step(cloth, float(dt)));
        const auto t1 = clock::now();
        TC_CHECK(tc_cloth_counts(cloth, &nv, &ni));
        pos.resize(size_t(nv) * 3);
        nrm.resize(size_t(nv) * 3);
        idx.resize(ni);
        TC_CHECK(tc_cloth_read_positions(cloth, pos.data(), nv));
        TC_CHECK(tc_cloth_read_normals(cloth, nrm.data(), nv));
        TC_CHECK(tc_cloth_read_indices(cloth, idx.data(), ni));
        const auto t2 = clock::now();
        frame_ms.push_back(ms(t2 - t0));
        step_ms.push_back(ms(t1 - t0));
        read_ms.push_back(ms(t2 - t1));
        if (!all_finite(pos)) {
            std::fprintf(stderr, "error: non-finite position after frame %ld\n", f);
            return 2;
        }
    }
    const FrameStats fs = frame_stats(frame_ms, warmup), ss = frame_stats(step_ms, warmup),
                     rs = frame_stats(read_ms, warmup);
    std::printf("frame time (step + read-back of positions, normals, indices), %zu frames%s:\n", fs.count,
                frame_ms.size() > warmup ? " after 5 warm-up frames" : " (too few to skip warm-up)");
    const auto row = [](const char* name, const FrameStats& s) {
        std::printf("  %-10s median %8.3f ms  mean %8.3f ms  p95 %8.3f ms  min %8.3f ms  max %8.3f ms\n", name,
                    s.median, s.mean, s.p95, s.min, s.max);
    };
    row("frame", fs);
    row("step", ss);
    row("read-back", rs);
    std::printf("  simulated %.3f s in %.3f s of frame time (%.2fx real time at the mean)\n", double(frames) * dt,
                std::accumulate(frame_ms.begin(), frame_ms.end(), 0.0) / 1000.0, dt * 1000.0 / fs.mean);

    // ------------------------------------------------------------ outputs
    std::vector<float> uv(size_t(nv) * 2), vel(size_t(nv) * 3);
    TC_CHECK(tc_cloth_read_uvs(cloth, uv.data(), nv));
    TC_CHECK(tc_cloth_read_velocities(cloth, vel.data(), nv));
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) fail("cannot create " + out_dir + ": " + ec.message());
    const std::string obj_path = (std::filesystem::path(out_dir) / "curtain.obj").string();
    const std::string png_path = (std::filesystem::path(out_dir) / "curtain.png").string();
    std::string err;
    if (!write_obj(obj_path, pos, uv, nrm, idx, err)) fail(err);
    RenderInput ri;
    ri.positions = &pos, ri.normals = &nrm, ri.uvs = &uv, ri.indices = &idx, ri.markers = targets;
    // The camera is fitted to the rest shape's bounds, widened to the last
    // frame's where the cloth has left them (so that all of it is in view).
    bool widened = false;
    for (int k = 0; k < 3; ++k) {
        ri.view_min[k] = lo[k], ri.view_max[k] = hi[k];
        for (uint32_t i = 0; i < nv; ++i) {
            widened |= pos[3 * i + k] < ri.view_min[k] || pos[3 * i + k] > ri.view_max[k];
            ri.view_min[k] = std::min(ri.view_min[k], pos[3 * i + k]);
            ri.view_max[k] = std::max(ri.view_max[k], pos[3 * i + k]);
        }
    }
    if (widened)
        std::printf("note: the cloth left the rest shape's bounds; the picture's view is widened to hold it\n");
    if (!render_png(png_path, image_size, image_size, ri, err)) fail(err);
    std::printf("wrote %s and %s\n", obj_path.c_str(), png_path.c_str());

    // ------------------------------------------------------------ sanity
    float ymin = INFINITY, ymax = -INFINITY;
    double vmax = 0;
    for (uint32_t i = 0; i < nv; ++i) {
        ymin = std::min(ymin, pos[3 * i + 1]);
        ymax = std::max(ymax, pos[3 * i + 1]);
        vmax = std::max(vmax, std::sqrt(double(vel[3 * i]) * vel[3 * i] + double(vel[3 * i + 1]) * vel[3 * i + 1] +
                                        double(vel[3 * i + 2]) * vel[3 * i + 2]));
    }
    std::printf("sanity: y in [%.4f, %.4f] m, max speed %.4f m/s, pinned vertices off target by", double(ymin),
                double(ymax), vmax);
    double pin_err = 0;
    for (size_t p = 0; p < pins.size(); ++p) {
        double d2 = 0;
        for (int k = 0; k < 3; ++k) {
            const double d = double(pos[3 * size_t(pins[p]) + k]) - targets[3 * p + k];
            d2 += d * d;
        }
        pin_err = std::max(pin_err, std::sqrt(d2));
        std::printf(" %g", std::sqrt(d2));
    }
    std::printf(" m\n");
    tc_context_destroy(ctx);  // also destroys the cloth
    if (!all_finite(pos)) {
        std::fprintf(stderr, "error: non-finite positions\n");
        return 2;
    }
    if (pin_err != 0) {
        std::fprintf(stderr, "error: a pinned vertex left its target (by %g m)\n", pin_err);
        return 3;
    }
    return 0;
}
