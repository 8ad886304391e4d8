// api_context.cpp - contexts: backend choice and lifetime.
#include "api_guard.h"

using namespace tc::api;

extern "C" {

TC_API void tc_context_desc_default(tc_context_desc* d) {
    if (!d) return;
    *d = tc_context_desc{};
    d->struct_size = sizeof(tc_context_desc);
    d->backend = TC_BACKEND_AUTO;
    d->cpu_thread_count = 0;
    d->cuda_device = 0;
}

TC_API tc_status tc_context_create(const tc_context_desc* desc_or_null, tc_context** out_ctx) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_PTR(out_ctx);
        tc_context_desc d;
        if (tc_status s = read_desc(desc_or_null, d, tc_context_desc_default, "tc_context_desc")) return s;
        if (d.backend != TC_BACKEND_AUTO && d.backend != TC_BACKEND_CPU && d.backend != TC_BACKEND_CUDA)
            return error(TC_ERROR_INVALID_ARGUMENT, "tc_context_desc.backend " + std::to_string(d.backend) +
                                                        " is not a tc_backend value");
        if (d.cpu_thread_count > 1024)
            return error(TC_ERROR_INVALID_ARGUMENT, "tc_context_desc.cpu_thread_count must be at most 1024");
        auto ctx = std::make_unique<ContextObj>();
        if (d.backend == TC_BACKEND_CUDA) {
            ctx->backend = tc::make_cuda_backend(d.cuda_device);
        } else if (d.backend == TC_BACKEND_AUTO && tc::cuda_backend_available()) {
            try {
                ctx->backend = tc::make_cuda_backend(d.cuda_device);
            } catch (const tc::Error&) {
                ctx->backend = tc::make_cpu_backend(static_cast<int>(d.cpu_thread_count));
            }
        } else {
            ctx->backend = tc::make_cpu_backend(static_cast<int>(d.cpu_thread_count));
        }
        *out_ctx = add_context(std::move(ctx));
        return TC_OK;
    });
}

TC_API void tc_context_destroy(tc_context* ctx) {
    std::unique_ptr<ContextObj> obj = remove_context(ctx);
    if (!obj) return;
    for (tc_cloth* c : obj->cloths) remove_cloth(c);  // each released before the backend
}

TC_API tc_status tc_context_backend(const tc_context* ctx, tc_backend* out_backend) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CONTEXT(ctx, obj);
        TC_REQUIRE_PTR(out_backend);
        *out_backend = obj->backend->kind() == tc::BackendKind::cuda ? TC_BACKEND_CUDA : TC_BACKEND_CPU;
        return TC_OK;
    });
}

TC_API tc_status tc_context_device_name(const tc_context* ctx, char* out_name, uint32_t capacity) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CONTEXT(ctx, obj);
        TC_REQUIRE_PTR(out_name);
        const std::string n = obj->backend->device_name();
        if (capacity < n.size() + 1)
            return error(TC_ERROR_CAPACITY_TOO_SMALL,
                         "tc_context_device_name: needs " + std::to_string(n.size() + 1) + " bytes");
        std::memcpy(out_name, n.c_str(), n.size() + 1);
        return TC_OK;
    });
}

}  // extern "C"
