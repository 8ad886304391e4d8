// test_render_targets.cpp - tc_cloth_add_render_target and its kin, as far
// as no graphics API is needed: the desc's defaults, every bad input refused
// with the cloth unchanged (on both backends), the CPU backend's refusal of a
// good one, and on CUDA the refusals that come from CUDA itself. The writes
// into real OpenGL and Vulkan buffers are tests/interop (a GPU with EGL and
// Vulkan).
#include <cstring>

#include "capi_test_util.h"

using namespace tct;

namespace {

tc_render_target_desc gl_desc(uint32_t buffer, uint32_t capacity) {
    tc_render_target_desc d;
    tc_render_target_desc_init(&d, sizeof d);
    d.kind = TC_RENDER_TARGET_GL_BUFFER;
    d.gl_buffer = buffer;
    d.capacity_vertices = capacity;
    return d;
}

}  // namespace

TEST_CASE("tc_render_target_desc_init fills the defaults: interleaved position and normal", "[render]") {
    tc_render_target_desc d;
    std::memset(&d, 0x5a, sizeof d);
    tc_render_target_desc_init(&d, sizeof d);
    CHECK(d.struct_size == sizeof d);
    CHECK(d.kind == uint32_t(TC_RENDER_TARGET_GL_BUFFER));
    CHECK(d.gl_buffer == 0u);
    CHECK(d.memory_fd == -1);
    CHECK(d.memory_win32_handle == nullptr);
    CHECK(d.memory_size == 0u);
    CHECK(d.capacity_vertices == 0u);
    CHECK(d.stride_bytes == 24u);
    CHECK(d.positions_offset_bytes == 0u);
    CHECK(d.normals_offset_bytes == 12u);
    // an older, shorter struct: only its prefix is written
    unsigned char bytes[sizeof d];
    std::memset(bytes, 0x5a, sizeof bytes);
    tc_render_target_desc_init(reinterpret_cast<tc_render_target_desc*>(bytes), 8);
    CHECK(reinterpret_cast<tc_render_target_desc*>(bytes)->struct_size == 8u);
    for (size_t k = 8; k < sizeof bytes; ++k) CHECK(bytes[k] == 0x5a);
    tc_render_target_desc_init(nullptr, sizeof d);  // ignored
}

TEST_CASE("tc_cloth_add_render_target refuses bad input and changes nothing", "[render]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 6, 6);
    step(c, 2);
    const uint32_t V = vertex_count(c);
    uint32_t id = 77;
    const tc_render_target_desc good = gl_desc(5, V);

    TC_CHECK_FAILS(tc_cloth_add_render_target(nullptr, &good, &id), TC_ERROR_NULL_POINTER);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, nullptr, &id), TC_ERROR_NULL_POINTER);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, &good, nullptr), TC_ERROR_NULL_POINTER);

    tc_render_target_desc d = good;
    d.struct_size = 16;  // a header older than the call
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, &d, &id), TC_ERROR_STRUCT_SIZE);

    struct Bad {
        const char* what;
        void (*spoil)(tc_render_target_desc&);
        const char* word;  // the message names it
    };
    const Bad bad[] = {
        {"an unknown kind", [](tc_render_target_desc& b) { b.kind = 99; }, "kind"},
        {"no capacity", [](tc_render_target_desc& b) { b.capacity_vertices = 0; }, "capacity"},
        {"neither attribute",
         [](tc_render_target_desc& b) { b.positions_offset_bytes = b.normals_offset_bytes = TC_RENDER_NO_ATTRIBUTE; },
         "neither"},
        {"a stride that is not whole floats", [](tc_render_target_desc& b) { b.stride_bytes = 26; }, "multiples of 4"},
        {"a misaligned normal", [](tc_render_target_desc& b) { b.normals_offset_bytes = 14; }, "multiples of 4"},
        {"overlapping attributes", [](tc_render_target_desc& b) { b.normals_offset_bytes = 8; }, "overlap"},
        {"a normal past the stride", [](tc_render_target_desc& b) { b.stride_bytes = 20; }, "past stride"},
        {"packed, yet the normal reaches past 24 bytes",
         [](tc_render_target_desc& b) {
             b.stride_bytes = 0;
             b.normals_offset_bytes = 16;
         }, "past stride"},
    };
    for (const Bad& b : bad) {
        INFO(b.what);
        d = good;
        b.spoil(d);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, &d, &id), TC_ERROR_INVALID_ARGUMENT);
        CHECK(mentions(last_error(), b.word));
    }
    CHECK(id == 77u);  // never written

    // no render target to remove; writing none is nothing to do
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_remove_render_target(c, 1), TC_ERROR_OUT_OF_RANGE);
    TC_CHECK_FAILS(tc_cloth_remove_render_target(nullptr, 1), TC_ERROR_NULL_POINTER);
    TC_CHECK_OK(tc_cloth_write_render_targets(c));
    TC_CHECK_FAILS(tc_cloth_write_render_targets(nullptr), TC_ERROR_NULL_POINTER);

    tc_cloth_destroy(c);
    TC_CHECK_FAILS(tc_cloth_add_render_target(c, &good, &id), TC_ERROR_INVALID_HANDLE);
    TC_CHECK_FAILS(tc_cloth_remove_render_target(c, 1), TC_ERROR_INVALID_HANDLE);
    TC_CHECK_FAILS(tc_cloth_write_render_targets(c), TC_ERROR_INVALID_HANDLE);
}

TEST_CASE("a good render target is the CPU backend's refusal, or CUDA's own", "[render]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 6, 6);
    const uint32_t V = vertex_count(c);
    uint32_t id = 77;
    if (test_backend() != TC_BACKEND_CUDA) {
        // the layout is right: what is missing is the GPU
        tc_render_target_desc d = gl_desc(5, V);
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, &d, &id), TC_ERROR_BACKEND_UNAVAILABLE);
        CHECK(mentions(last_error(), "tc_cloth_map_buffers"));
        d.kind = TC_RENDER_TARGET_OPAQUE_FD;
        d.memory_fd = 1000;
        d.memory_size = 1 << 20;
        TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, &d, &id), TC_ERROR_BACKEND_UNAVAILABLE);
        CHECK(id == 77u);
        return;
    }
    // CUDA: what it can tell without a graphics API
    tc_render_target_desc d = gl_desc(0, V);
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, &d, &id), TC_ERROR_INVALID_ARGUMENT);
    CHECK(mentions(last_error(), "gl_buffer"));
    d = gl_desc(12345, V);  // no GL context on this thread
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, &d, &id), TC_ERROR_DEVICE);
    CHECK(mentions(last_error(), "cudaGraphicsGLRegisterBuffer"));
    d = gl_desc(0, V);
    d.kind = TC_RENDER_TARGET_OPAQUE_FD;
    d.memory_fd = -1;
    d.memory_size = 1 << 20;
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, &d, &id), TC_ERROR_INVALID_ARGUMENT);
    d.memory_fd = 1000;
    d.memory_size = 24u * V - 1;  // one byte short of the layout
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, &d, &id), TC_ERROR_CAPACITY_TOO_SMALL);
    d.memory_size = 1 << 20;
    d.memory_offset = (1 << 20) - 24u * V + 4;
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, &d, &id), TC_ERROR_CAPACITY_TOO_SMALL);
    d.kind = TC_RENDER_TARGET_OPAQUE_WIN32;
    d.memory_offset = 0;
    TC_CHECK_FAILS_UNCHANGED(c, tc_cloth_add_render_target(c, &d, &id), TC_ERROR_INVALID_ARGUMENT);
    CHECK(mentions(last_error(), "memory_win32_handle"));
    CHECK(id == 77u);
    // the cloth works on after every refusal
    step(c, 2);
    CHECK(all_finite(positions(c)));
}
