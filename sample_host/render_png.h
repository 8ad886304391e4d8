// A small software rasterizer: the cloth from a fixed camera, into a PNG.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

struct RenderInput {
    const std::vector<float>* positions = nullptr;  // xyz per vertex
    const std::vector<float>* normals = nullptr;    // xyz per vertex (unit)
    const std::vector<float>* uvs = nullptr;        // uv per vertex (checker texture)
    const std::vector<uint32_t>* indices = nullptr; // three per triangle
    std::vector<float> markers;                     // xyz points drawn as red dots (pins)
    float view_min[3] = {0, 0, 0};                  // box the camera is fitted to
    float view_max[3] = {1, 1, 0};                  //   (the rest shape's bounds)
};

// Perspective camera in front of the box (+z side), a little to the right and
// above, looking at its centre; z-buffered triangles with Lambert shading
// from the vertex normals, lit on both faces (front warm, back blue), and a
// 10 x 10 checker from the uvs. Returns false and fills error on failure.
bool render_png(const std::string& path, int width, int height, const RenderInput& in,
                std::string& error);
