#include "render_png.h"

#if defined(__GNUC__)
#  pragma GCC diagnostic push
#  pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#  pragma GCC diagnostic ignored "-Wsign-compare"
#endif
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include "stb_image_write.h"
#if defined(__GNUC__)
#  pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <cmath>
#include <limits>

namespace {

struct V3 {
    float x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(V3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 normalize(V3 a) {
    const float l = std::sqrt(dot(a, a));
    return l > 0 ? a * (1.0f / l) : a;
}
V3 at(const std::vector<float>& v, uint32_t i) { return {v[3 * i], v[3 * i + 1], v[3 * i + 2]}; }

struct Camera {
    V3 eye, right, up, fwd;
    float focal, cx, cy;
    // Screen x, y (pixels, y down) and view depth.
    V3 project(V3 p) const {
        const V3 d = p - eye;
        const float z = dot(d, fwd);
        return {cx + focal * dot(d, right) / z, cy - focal * dot(d, up) / z, z};
    }
};

float edge(V3 a, V3 b, float px, float py) { return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x); }

}  // namespace

bool render_png(const std::string& path, int width, int height, const RenderInput& in,
                std::string& error) {
    const std::vector<float>& pos = *in.positions;
    const std::vector<uint32_t>& idx = *in.indices;
    const bool has_n = in.normals && in.normals->size() >= pos.size();
    const bool has_uv = in.uvs && in.uvs->size() / 2 >= pos.size() / 3;

    // Camera fitted to the sphere around the view box (with a margin for the
    // cloth swinging out of it).
    const V3 lo{in.view_min[0], in.view_min[1], in.view_min[2]};
    const V3 hi{in.view_max[0], in.view_max[1], in.view_max[2]};
    const V3 center = (lo + hi) * 0.5f;
    const float radius = std::max(0.6f * std::sqrt(dot(hi - lo, hi - lo)), 1e-3f);
    const float half_fov = 0.5f * 35.0f * 3.14159265f / 180.0f;
    Camera cam;
    const V3 to_eye = normalize(V3{0.45f, 0.3f, 1.0f});
    cam.eye = center + to_eye * (radius / std::sin(half_fov));
    cam.fwd = to_eye * -1.0f;
    cam.right = normalize(cross(cam.fwd, V3{0, 1, 0}));
    cam.up = cross(cam.right, cam.fwd);
    cam.focal = 0.5f * float(std::min(width, height)) / std::tan(half_fov);
    cam.cx = 0.5f * float(width);
    cam.cy = 0.5f * float(height);
    const V3 light = normalize(to_eye + V3{-0.4f, 0.6f, 0.0f});  // near the camera: lights both faces

    std::vector<unsigned char> rgb(size_t(width) * height * 3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float g = 235.0f - 50.0f * float(y) / float(height);
            for (int c = 0; c < 3; ++c) rgb[(size_t(y) * width + x) * 3 + c] = (unsigned char)g;
        }
    std::vector<float> depth(size_t(width) * height, std::numeric_limits<float>::infinity());

    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        const uint32_t vi[3] = {idx[t], idx[t + 1], idx[t + 2]};
        const V3 w[3] = {at(pos, vi[0]), at(pos, vi[1]), at(pos, vi[2])};
        const V3 s[3] = {cam.project(w[0]), cam.project(w[1]), cam.project(w[2])};
        if (s[0].z <= 1e-3f || s[1].z <= 1e-3f || s[2].z <= 1e-3f) continue;  // behind the camera
        const float area = edge(s[0], s[1], s[2].x, s[2].y);
        if (!(std::fabs(area) > 1e-12f)) continue;
        const V3 face_n = normalize(cross(w[1] - w[0], w[2] - w[0]));
        const bool front = dot(face_n, cam.eye - w[0]) > 0;  // counter-clockwise fronts
        const V3 to_viewer = front ? face_n : face_n * -1.0f;

        const int x0 = std::max(0, int(std::floor(std::min({s[0].x, s[1].x, s[2].x}))));
        const int x1 = std::min(width - 1, int(std::ceil(std::max({s[0].x, s[1].x, s[2].x}))));
        const int y0 = std::max(0, int(std::floor(std::min({s[0].y, s[1].y, s[2].y}))));
        const int y1 = std::min(height - 1, int(std::ceil(std::max({s[0].y, s[1].y, s[2].y}))));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const float px = float(x) + 0.5f, py = float(y) + 0.5f;
                const float l0 = edge(s[1], s[2], px, py) / area;
                const float l1 = edge(s[2], s[0], px, py) / area;
                const float l2 = edge(s[0], s[1], px, py) / area;
                if (l0 < 0 || l1 < 0 || l2 < 0) continue;
                // Perspective-correct barycentrics.
                const float q0 = l0 / s[0].z, q1 = l1 / s[1].z, q2 = l2 / s[2].z, qs = q0 + q1 + q2;
                const float z = 1.0f / qs;
                float& zb = depth[size_t(y) * width + x];
                if (z >= zb) continue;
                zb = z;
                const float b0 = q0 * z, b1 = q1 * z, b2 = q2 * z;

                V3 n = to_viewer;
                if (has_n) {
                    const V3 vn = normalize(at(*in.normals, vi[0]) * b0 + at(*in.normals, vi[1]) * b1 +
                                            at(*in.normals, vi[2]) * b2);
                    if (dot(vn, vn) > 0.5f) n = dot(vn, to_viewer) < 0 ? vn * -1.0f : vn;
                }
                const float shade = 0.25f + 0.75f * std::max(0.0f, dot(n, light));
                bool dark = false;
                if (has_uv) {
                    const std::vector<float>& uv = *in.uvs;
                    const float u = uv[2 * vi[0]] * b0 + uv[2 * vi[1]] * b1 + uv[2 * vi[2]] * b2;
                    const float v = uv[2 * vi[0] + 1] * b0 + uv[2 * vi[1] + 1] * b1 + uv[2 * vi[2] + 1] * b2;
                    dark = ((int(std::floor(u * 10.0f)) + int(std::floor(v * 10.0f))) & 1) != 0;
                }
                static const float kFront[2][3] = {{250, 228, 190}, {215, 110, 55}};
                static const float kBack[2][3] = {{195, 212, 245}, {60, 100, 190}};
                const float* col = front ? kFront[dark] : kBack[dark];
                unsigned char* out = &rgb[(size_t(y) * width + x) * 3];
                for (int c = 0; c < 3; ++c) out[c] = (unsigned char)std::min(255.0f, col[c] * shade + 0.5f);
            }
    }

    // Markers on top: red dots of radius 4 px.
    for (size_t m = 0; m + 2 < in.markers.size(); m += 3) {
        const V3 s = cam.project(V3{in.markers[m], in.markers[m + 1], in.markers[m + 2]});
        if (s.z <= 1e-3f) continue;
        for (int dy = -4; dy <= 4; ++dy)
            for (int dx = -4; dx <= 4; ++dx) {
                const int x = int(s.x) + dx, y = int(s.y) + dy;
                if (dx * dx + dy * dy > 16 || x < 0 || y < 0 || x >= width || y >= height) continue;
                unsigned char* out = &rgb[(size_t(y) * width + x) * 3];
                out[0] = 220, out[1] = 20, out[2] = 20;
            }
    }

    if (!stbi_write_png(path.c_str(), width, height, 3, rgb.data(), width * 3)) {
        error = "cannot write " + path;
        return false;
    }
    return true;
}
