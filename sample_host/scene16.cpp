// tearcloth_scene16: the paper's scene 16. A curtain hanging from its top
// corners is cut through the centre in six directions, one cut a frame,
// planned on the rest shape; the slits then open under gravity. Prints each
// cut's time, faces cut and piece count; writes a PNG of the end state.
// Uses only the public header.
#include <tearcloth.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "obj_io.h"
#include "render_png.h"
#include "sample_util.h"

#ifndef TC_SAMPLE_SCENES_DIR
#define TC_SAMPLE_SCENES_DIR ""
#endif

int main(int argc, char** argv) {
    std::string scene = std::string(TC_SAMPLE_SCENES_DIR) + "/cloth_9022.obj", backend_arg = "auto", out = "out";
    int settle = 60, after = 120;
    CLI::App app{"tearcloth scene 16: a hanging cloth cut in six directions"};
    app.add_option("--scene", scene, "OBJ scene (1 m x 1 m in the XY plane)")->check(CLI::ExistingFile);
    app.add_option("--backend", backend_arg, "auto, cpu or cuda")->check(CLI::IsMember({"auto", "cpu", "cuda"}));
    app.add_option("--settle", settle, "frames before the first cut");
    app.add_option("--after", after, "frames after the last cut");
    app.add_option("--out", out, "output folder");
    CLI11_PARSE(app, argc, argv);

    tc_context_desc cd;
    tc_context_desc_default(&cd);
    cd.backend = backend_arg == "cpu" ? TC_BACKEND_CPU : backend_arg == "cuda" ? TC_BACKEND_CUDA : TC_BACKEND_AUTO;
    tc_context* ctx = nullptr;
    TC_CHECK(tc_context_create(&cd, &ctx));
    char device[256];
    TC_CHECK(tc_context_device_name(ctx, device, sizeof device));

    TriMesh mesh;
    std::string err;
    if (!load_obj(scene, mesh, err)) fail(err);
    tc_cloth* cloth = nullptr;
    TC_CHECK(tc_cloth_create_mesh(ctx, nullptr, mesh.positions.data(), mesh.vertex_count(), mesh.indices.data(),
                                  uint32_t(mesh.indices.size()), mesh.uvs.empty() ? nullptr : mesh.uvs.data(), &cloth));
    std::vector<float> markers;
    std::vector<uint32_t> pinned;
    for (const std::array<float, 3>& corner : {std::array<float, 3>{0, 1, 0}, std::array<float, 3>{1, 1, 0}}) {
        const uint32_t v = nearest_vertex(mesh.positions, corner);
        TC_CHECK(tc_cloth_pin(cloth, v, &mesh.positions[3 * v]));
        pinned.push_back(v);
        markers.insert(markers.end(), &mesh.positions[3 * v], &mesh.positions[3 * v] + 3);
    }
    std::printf("scene 16 on %s: %u faces, device %s\n", scene.c_str(), uint32_t(mesh.indices.size() / 3), device);
    const float dt = 1.0f / 60.0f;
    for (int f = 0; f < settle; ++f) TC_CHECK(tc_cloth_step(cloth, dt));

    const float pi = 3.14159265f, blade[3] = {0, 0, 0.1f};
    for (int k = 0; k < 6; ++k) {
        const float a = pi * float(k) / 6.0f, c = std::cos(a), s = std::sin(a);
        const float pts[6] = {0.5f - 0.35f * c, 0.5f - 0.35f * s, 0, 0.5f + 0.35f * c, 0.5f + 0.35f * s, 0};
        uint32_t faces_cut = 0, pieces = 0, vertices = 0, indices = 0;
        const auto t0 = std::chrono::steady_clock::now();
        TC_CHECK(tc_cloth_cut_rest(cloth, pts, 2, blade, &faces_cut));
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        TC_CHECK(tc_cloth_piece_count(cloth, &pieces));
        TC_CHECK(tc_cloth_counts(cloth, &vertices, &indices));
        std::printf("cut %d at %3d deg: %5u faces cut in %7.3f ms -> %u vertices, %u faces, %u piece(s)\n", k,
                    30 * k, faces_cut, ms, vertices, indices / 3, pieces);
        TC_CHECK(tc_cloth_step(cloth, dt));
    }
    // push the lower middle out of the plane for a moment, so that the cut
    // flaps open in 3-D rather than only sliding in the plane
    const uint32_t pushed = nearest_vertex(mesh.positions, {0.5f, 0.25f, 0.0f});
    const float push[3] = {0, 0, 0.02f}, none[3] = {0, 0, 0};
    TC_CHECK(tc_cloth_pull(cloth, pushed, push));
    for (int f = 0; f < after; ++f) {
        if (f == after / 3) TC_CHECK(tc_cloth_pull(cloth, pushed, none));
        TC_CHECK(tc_cloth_step(cloth, dt));
    }

    uint32_t V = 0, I = 0;
    TC_CHECK(tc_cloth_counts(cloth, &V, &I));
    std::vector<float> pos(3 * size_t(V)), nrm(3 * size_t(V)), uv(2 * size_t(V));
    std::vector<uint32_t> idx(I);
    TC_CHECK(tc_cloth_read_positions(cloth, pos.data(), V));
    TC_CHECK(tc_cloth_read_normals(cloth, nrm.data(), V));
    TC_CHECK(tc_cloth_read_uvs(cloth, uv.data(), V));
    TC_CHECK(tc_cloth_read_indices(cloth, idx.data(), I));
    RenderInput ri;
    ri.positions = &pos;
    ri.normals = &nrm;
    ri.uvs = &uv;
    ri.indices = &idx;
    ri.markers = markers;
    for (int k = 0; k < 3; ++k) {
        ri.view_min[k] = 1e30f;
        ri.view_max[k] = -1e30f;
    }
    // the camera frames the piece(s) still hanging from the pins; pieces cut
    // free fall out of the picture
    std::vector<uint32_t> piece(V);
    TC_CHECK(tc_cloth_read_piece_ids(cloth, piece.data(), V));
    std::vector<char> hanging(V + 1, 0);
    for (uint32_t v : pinned) hanging[piece[v]] = 1;
    for (uint32_t v = 0; v < V; ++v) {
        if (!hanging[piece[v]]) continue;
        for (int k = 0; k < 3; ++k) {
            ri.view_min[k] = std::min(ri.view_min[k], pos[3 * v + k]);
            ri.view_max[k] = std::max(ri.view_max[k], pos[3 * v + k]);
        }
    }
    std::filesystem::create_directories(out);
    const std::string png = out + "/scene16_" + std::to_string(mesh.indices.size() / 3) + ".png";
    if (!render_png(png, 800, 800, ri, err)) fail(err);
    std::printf("wrote %s\n", png.c_str());
    tc_context_destroy(ctx);
    return 0;
}
