// tearcloth_render_obj: an OBJ cloth (as hello.c or the samples write it) into
// a PNG with the samples' rasterizer, for the docs' pictures.
//   tearcloth_render_obj in.obj out.png [size]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "obj_io.h"
#include "render_png.h"

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s in.obj out.png [size]\n", argv[0]);
        return 2;
    }
    TriMesh m;
    std::string err;
    if (!load_obj(argv[1], m, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 1;
    }
    // area-weighted vertex normals (the OBJ may carry none)
    std::vector<float> n(m.positions.size(), 0.0f);
    for (size_t f = 0; f + 2 < m.indices.size(); f += 3) {
        const float* a = &m.positions[3 * m.indices[f]];
        const float* b = &m.positions[3 * m.indices[f + 1]];
        const float* c = &m.positions[3 * m.indices[f + 2]];
        const float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const float fn[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        for (int k = 0; k < 3; ++k)
            for (int d = 0; d < 3; ++d) n[3 * m.indices[f + k] + d] += fn[d];
    }
    for (size_t i = 0; i < n.size(); i += 3) {
        const float l = std::sqrt(n[i] * n[i] + n[i + 1] * n[i + 1] + n[i + 2] * n[i + 2]);
        if (l > 0)
            for (int d = 0; d < 3; ++d) n[i + d] /= l;
    }
    RenderInput in;
    in.positions = &m.positions;
    in.normals = &n;
    in.uvs = m.uvs.empty() ? nullptr : &m.uvs;
    in.indices = &m.indices;
    in.view_min[1] = -0.6f;  // room below for what falls
    const int size = argc > 3 ? std::atoi(argv[3]) : 600;
    if (!render_png(argv[2], size, size, in, err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 1;
    }
    return 0;
}
