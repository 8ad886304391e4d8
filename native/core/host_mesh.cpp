// host_mesh.cpp - the grid generator.
#include "core/host_mesh.h"

namespace tc {

HostMesh make_grid(float width, float height, uint32_t res_u, uint32_t res_v, vec3 origin, vec3 axis_u,
                   vec3 axis_v) {
    HostMesh m;
    const uint32_t nu = res_u + 1, nv = res_v + 1;
    m.positions.reserve(size_t(nu) * nv);
    m.uvs.reserve(size_t(nu) * nv);
    for (uint32_t j = 0; j < nv; ++j)
        for (uint32_t i = 0; i < nu; ++i) {
            const float u = float(i) / float(res_u), v = float(j) / float(res_v);
            m.positions.push_back(origin + axis_u * (u * width) + axis_v * (v * height));
            m.uvs.push_back(vec2{u, v});
        }
    m.faces.reserve(size_t(res_u) * res_v * 6);
    for (uint32_t j = 0; j < res_v; ++j)
        for (uint32_t i = 0; i < res_u; ++i) {
            const uint32_t a = j * nu + i, b = a + 1, c = a + nu, d = c + 1;
            if ((i + j) % 2 == 0) {
                m.faces.insert(m.faces.end(), {a, b, d, a, d, c});
            } else {
                m.faces.insert(m.faces.end(), {a, b, c, b, d, c});
            }
        }
    return m;
}

}  // namespace tc
