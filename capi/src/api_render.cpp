// api_render.cpp - render targets: a renderer's vertex buffers that the cloth
// writes into on the GPU (native/backends/render_targets.h).
#include "api_guard.h"

using namespace tc::api;

extern "C" {

TC_API void tc_render_target_desc_init(tc_render_target_desc* d, uint32_t struct_size) {
    tc_render_target_desc full{};
    full.kind = TC_RENDER_TARGET_GL_BUFFER;
    full.memory_fd = -1;
    full.stride_bytes = 24;
    full.positions_offset_bytes = 0;
    full.normals_offset_bytes = 12;
    write_struct_prefix(d, full, struct_size);
}

TC_API tc_status tc_cloth_add_render_target(tc_cloth* cloth, const tc_render_target_desc* desc,
                                            uint32_t* out_target) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(desc);
        TC_REQUIRE_PTR(out_target);
        constexpr uint32_t kSize16 = uint32_t(sizeof(tc_render_target_desc));
        if (tc_status s = check_struct_size(desc->struct_size, kSize16, "tc_cloth_add_render_target",
                                            "tc_render_target_desc", "1.6",
                                            "fill it with tc_render_target_desc_init first"))
            return s;
        const tc_render_target_desc in = read_struct_prefix(desc);
        tc::RenderTargetDesc d;
        switch (in.kind) {
        case TC_RENDER_TARGET_GL_BUFFER: d.kind = tc::RenderTargetDesc::Kind::gl_buffer; break;
        case TC_RENDER_TARGET_OPAQUE_FD: d.kind = tc::RenderTargetDesc::Kind::opaque_fd; break;
        case TC_RENDER_TARGET_OPAQUE_WIN32: d.kind = tc::RenderTargetDesc::Kind::opaque_win32; break;
        case TC_RENDER_TARGET_D3D12_RESOURCE: d.kind = tc::RenderTargetDesc::Kind::d3d12_resource; break;
        default:
            return error(TC_ERROR_INVALID_ARGUMENT, "tc_cloth_add_render_target: kind " + std::to_string(in.kind) +
                                                        " is not a tc_render_target_kind");
        }
        d.gl_buffer = in.gl_buffer;
        d.fd = in.memory_fd;
        d.win32_handle = in.memory_win32_handle;
        d.memory_size = in.memory_size;
        d.memory_offset = in.memory_offset;
        d.dedicated = in.dedicated != 0;
        d.capacity = in.capacity_vertices;
        d.stride = in.stride_bytes;
        d.positions_offset = in.positions_offset_bytes;
        d.normals_offset = in.normals_offset_bytes;
        tc::check_render_layout(d, "tc_cloth_add_render_target");  // the same answer on every backend
        *out_target = co->impl->add_render_target(d);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_remove_render_target(tc_cloth* cloth, uint32_t target) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        co->impl->remove_render_target(target);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_write_render_targets(tc_cloth* cloth) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        co->impl->write_render_targets();
        return TC_OK;
    });
}

}  // extern "C"
