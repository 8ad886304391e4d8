// bench_scenes.cpp - see bench_scenes.h.
#include "bench_scenes.h"

#include <cmath>

#include "obj_io.h"
#include "topology/locality_order.h"

namespace tcb {

bool load_scene_mesh(const std::string& path, tc::HostMesh& out, bool reorder) {
    TriMesh m;
    std::string err;
    if (!load_obj(path, m, err)) return false;
    const uint32_t V = m.vertex_count();
    out.positions.resize(V);
    out.uvs.assign(V, tc::vec2{0, 0});
    for (uint32_t i = 0; i < V; ++i) {
        out.positions[i] = tc::vec3{m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]};
        if (m.uvs.size() == 2 * size_t(V)) out.uvs[i] = tc::vec2{m.uvs[2 * i], m.uvs[2 * i + 1]};
    }
    out.faces = m.indices;
    if (reorder) tc::reorder_for_locality(out);
    return true;
}

tc::HostMesh grid_with_faces(uint32_t faces) {
    const uint32_t n = std::max<uint32_t>(1, uint32_t(std::lround(std::sqrt(faces / 2.0))));
    return tc::make_grid(1.0f, 1.0f, n, n, tc::vec3{0, 0, 0}, tc::vec3{1, 0, 0}, tc::vec3{0, 1, 0});
}

std::vector<uint32_t> top_corners(const tc::HostMesh& m) {
    std::vector<uint32_t> best(2, 0);
    const tc::vec3 corner[2] = {{0, 1, 0}, {1, 1, 0}};
    for (int k = 0; k < 2; ++k) {
        float d = 1e30f;
        for (uint32_t i = 0; i < m.positions.size(); ++i) {
            const float di = tc::length(m.positions[i] - corner[k]);
            if (di < d) {
                d = di;
                best[k] = i;
            }
        }
    }
    return best;
}

tc::Knife scene16_knife(int k) {
    const float a = 3.14159265f * float(k) / 6.0f;
    const tc::vec3 d{std::cos(a), std::sin(a), 0}, c{0.5f, 0.5f, 0};
    const tc::vec3 p[2] = {c - d * 0.35f, c + d * 0.35f};
    return tc::knife_from_blade(p, 2, tc::vec3{0, 0, 0.1f});
}

tc::Knife vertical_knife(float x) {
    const tc::vec3 p[2] = {{x, -0.1f, 0}, {x, 1.1f, 0}};
    return tc::knife_from_blade(p, 2, tc::vec3{0, 0, 0.1f});
}

}  // namespace tcb
