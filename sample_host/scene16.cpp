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

namespace {

struct Options {
    std::string scene_path = std::string(TC_SAMPLE_SCENES_DIR) + "/cloth_9022.obj", backend_arg = "auto",
                out_dir = "out";
    int settle_frames = 60, after_frames = 120;
};

void add_options(CLI::App& app, Options& options) {
    app.add_option("--scene", options.scene_path, "OBJ scene (1 m x 1 m in the XY plane)")->check(CLI::ExistingFile);
    app.add_option("--backend", options.backend_arg, "auto, cpu or cuda")
        ->check(CLI::IsMember({"auto", "cpu", "cuda"}));
    app.add_option("--settle", options.settle_frames, "frames before the first cut");
    app.add_option("--after", options.after_frames, "frames after the last cut");
    app.add_option("--out", options.out_dir, "output folder");
}

tc_context* create_context(const std::string& backend_arg) {
    tc_context_desc cd;
    tc_context_desc_default(&cd);
    cd.backend = backend_arg == "cpu" ? TC_BACKEND_CPU : backend_arg == "cuda" ? TC_BACKEND_CUDA : TC_BACKEND_AUTO;
    tc_context* ctx = nullptr;
    TC_CHECK(tc_context_create(&cd, &ctx));
    return ctx;
}

std::string device_name(tc_context* ctx) {
    char device[256];
    TC_CHECK(tc_context_device_name(ctx, device, sizeof device));
    return device;
}

// The scene's cloth, pinned where its top corners (0,1,0) and (1,1,0) rest.
struct Curtain {
    tc_cloth* cloth = nullptr;
    std::vector<uint32_t> pinned;
    std::vector<float> markers;  // xyz per pin, drawn in the picture
};

Curtain hang_curtain(tc_context* ctx, const TriMesh& mesh) {
    tc_cloth* cloth = nullptr;
    TC_CHECK(tc_cloth_create_mesh(ctx, nullptr, mesh.positions.data(), mesh.vertex_count(), mesh.indices.data(),
                                  uint32_t(mesh.indices.size()), mesh.uvs.empty() ? nullptr : mesh.uvs.data(), &cloth));
    Curtain curtain;
    curtain.cloth = cloth;
    for (const std::array<float, 3>& corner : {std::array<float, 3>{0, 1, 0}, std::array<float, 3>{1, 1, 0}}) {
        const uint32_t v = nearest_vertex(mesh.positions, corner);
        TC_CHECK(tc_cloth_pin(cloth, v, &mesh.positions[3 * v]));
        curtain.pinned.push_back(v);
        curtain.markers.insert(curtain.markers.end(), &mesh.positions[3 * v], &mesh.positions[3 * v] + 3);
    }
    return curtain;
}

void step_frames(tc_cloth* cloth, int frames, float dt) {
    for (int frame = 0; frame < frames; ++frame) TC_CHECK(tc_cloth_step(cloth, dt));
}

// Through the centre, 30 degrees apart, one cut a frame, each 0.7 m long.
void cut_six_directions(tc_cloth* cloth, float dt) {
    const float pi = 3.14159265f, blade[3] = {0, 0, 0.1f};
    for (int cut = 0; cut < 6; ++cut) {
        const float angle = pi * float(cut) / 6.0f, cos_angle = std::cos(angle), sin_angle = std::sin(angle);
        const float pts[6] = {0.5f - 0.35f * cos_angle, 0.5f - 0.35f * sin_angle, 0,
                              0.5f + 0.35f * cos_angle, 0.5f + 0.35f * sin_angle, 0};
        uint32_t faces_cut = 0, pieces = 0, vertices = 0, indices = 0;
        const auto cut_start = std::chrono::steady_clock::now();
        TC_CHECK(tc_cloth_cut_rest(cloth, pts, 2, blade, &faces_cut));
        const double cut_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - cut_start).count();
        TC_CHECK(tc_cloth_piece_count(cloth, &pieces));
        TC_CHECK(tc_cloth_counts(cloth, &vertices, &indices));
        std::printf("cut %d at %3d deg: %5u faces cut in %7.3f ms -> %u vertices, %u faces, %u piece(s)\n", cut,
                    30 * cut, faces_cut, cut_ms, vertices, indices / 3, pieces);
        TC_CHECK(tc_cloth_step(cloth, dt));
    }
}

// Pushes the lower middle out of the plane for the first third of the
// frames, so that the cut flaps open in 3-D rather than only sliding in the
// plane.
void push_cut_open(tc_cloth* cloth, const TriMesh& mesh, int frames, float dt) {
    const uint32_t pushed = nearest_vertex(mesh.positions, {0.5f, 0.25f, 0.0f});
    const float push[3] = {0, 0, 0.02f}, none[3] = {0, 0, 0};
    TC_CHECK(tc_cloth_pull(cloth, pushed, push));
    for (int frame = 0; frame < frames; ++frame) {
        if (frame == frames / 3) TC_CHECK(tc_cloth_pull(cloth, pushed, none));
        TC_CHECK(tc_cloth_step(cloth, dt));
    }
}

// The end state as the picture needs it: the mesh, and each vertex's piece.
struct EndState {
    std::vector<float> pos, nrm, uv;
    std::vector<uint32_t> idx, piece;

    void read(tc_cloth* cloth) {
        uint32_t V = 0, I = 0;
        TC_CHECK(tc_cloth_counts(cloth, &V, &I));
        pos.resize(3 * size_t(V)), nrm.resize(3 * size_t(V)), uv.resize(2 * size_t(V));
        idx.resize(I);
        TC_CHECK(tc_cloth_read_positions(cloth, pos.data(), V));
        TC_CHECK(tc_cloth_read_normals(cloth, nrm.data(), V));
        TC_CHECK(tc_cloth_read_uvs(cloth, uv.data(), V));
        TC_CHECK(tc_cloth_read_indices(cloth, idx.data(), I));
        piece.resize(V);
        TC_CHECK(tc_cloth_read_piece_ids(cloth, piece.data(), V));
    }
};

// The camera frames the piece(s) still hanging from the pins; pieces cut
// free fall out of the picture.
void frame_hanging_pieces(RenderInput& picture, const EndState& end, const std::vector<uint32_t>& pinned) {
    for (int axis = 0; axis < 3; ++axis) {
        picture.view_min[axis] = 1e30f;
        picture.view_max[axis] = -1e30f;
    }
    const uint32_t vertex_count = uint32_t(end.piece.size());
    std::vector<char> hanging(vertex_count + 1, 0);
    for (uint32_t v : pinned) hanging[end.piece[v]] = 1;
    for (uint32_t v = 0; v < vertex_count; ++v) {
        if (!hanging[end.piece[v]]) continue;
        for (int axis = 0; axis < 3; ++axis) {
            picture.view_min[axis] = std::min(picture.view_min[axis], end.pos[3 * v + axis]);
            picture.view_max[axis] = std::max(picture.view_max[axis], end.pos[3 * v + axis]);
        }
    }
}

// out_dir/scene16_<faces of the scene>.png
void write_picture(tc_cloth* cloth, const Curtain& curtain, const std::string& out_dir, size_t scene_faces) {
    EndState end;
    end.read(cloth);
    RenderInput picture;
    picture.positions = &end.pos;
    picture.normals = &end.nrm;
    picture.uvs = &end.uv;
    picture.indices = &end.idx;
    picture.markers = curtain.markers;
    frame_hanging_pieces(picture, end, curtain.pinned);
    std::filesystem::create_directories(out_dir);
    const std::string png_path = out_dir + "/scene16_" + std::to_string(scene_faces) + ".png";
    std::string err;
    if (!render_png(png_path, 800, 800, picture, err)) fail(err);
    std::printf("wrote %s\n", png_path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
    Options options;
    CLI::App app{"tearcloth scene 16: a hanging cloth cut in six directions"};
    add_options(app, options);
    CLI11_PARSE(app, argc, argv);

    tc_context* ctx = create_context(options.backend_arg);
    const std::string device = device_name(ctx);
    TriMesh mesh;
    std::string err;
    if (!load_obj(options.scene_path, mesh, err)) fail(err);
    const Curtain curtain = hang_curtain(ctx, mesh);
    std::printf("scene 16 on %s: %u faces, device %s\n", options.scene_path.c_str(), uint32_t(mesh.indices.size() / 3),
                device.c_str());

    const float dt = 1.0f / 60.0f;
    step_frames(curtain.cloth, options.settle_frames, dt);
    cut_six_directions(curtain.cloth, dt);
    push_cut_open(curtain.cloth, mesh, options.after_frames, dt);
    write_picture(curtain.cloth, curtain, options.out_dir, mesh.indices.size() / 3);
    tc_context_destroy(ctx);
    return 0;
}
