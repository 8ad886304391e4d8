// api_library.cpp - version, status strings, the per-thread error message and
// the handle registry.
#include <cmath>
#include <mutex>

#include "api_guard.h"

namespace tc::api {

namespace {
thread_local std::string g_last_error;
std::mutex g_mutex;
std::unordered_set<const void*>& live_contexts() {
    static std::unordered_set<const void*> s;
    return s;
}
std::unordered_set<const void*>& live_cloths() {
    static std::unordered_set<const void*> s;
    return s;
}
}  // namespace

void set_error(const std::string& m) { g_last_error = m; }
void clear_error() {}

void register_context(tc_context* c) {
    std::lock_guard<std::mutex> l(g_mutex);
    live_contexts().insert(c);
}
void unregister_context(tc_context* c) {
    std::lock_guard<std::mutex> l(g_mutex);
    live_contexts().erase(c);
}
bool context_live(const tc_context* c) {
    std::lock_guard<std::mutex> l(g_mutex);
    return live_contexts().count(c) != 0;
}
void register_cloth(tc_cloth* c) {
    std::lock_guard<std::mutex> l(g_mutex);
    live_cloths().insert(c);
}
void unregister_cloth(tc_cloth* c) {
    std::lock_guard<std::mutex> l(g_mutex);
    live_cloths().erase(c);
}
bool cloth_live(const tc_cloth* c) {
    std::lock_guard<std::mutex> l(g_mutex);
    return live_cloths().count(c) != 0;
}

bool finite3(const float* p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

}  // namespace tc::api

extern "C" {

TC_API uint32_t tc_version(void) {
    return (uint32_t(TC_VERSION_MAJOR) << 16) | (uint32_t(TC_VERSION_MINOR) << 8) | uint32_t(TC_VERSION_PATCH);
}

TC_API const char* tc_status_string(tc_status s) {
    switch (s) {
        case TC_OK: return "TC_OK";
        case TC_ERROR_NULL_POINTER: return "TC_ERROR_NULL_POINTER";
        case TC_ERROR_INVALID_HANDLE: return "TC_ERROR_INVALID_HANDLE";
        case TC_ERROR_INVALID_ARGUMENT: return "TC_ERROR_INVALID_ARGUMENT";
        case TC_ERROR_NON_FINITE: return "TC_ERROR_NON_FINITE";
        case TC_ERROR_OUT_OF_RANGE: return "TC_ERROR_OUT_OF_RANGE";
        case TC_ERROR_CAPACITY_TOO_SMALL: return "TC_ERROR_CAPACITY_TOO_SMALL";
        case TC_ERROR_STRUCT_SIZE: return "TC_ERROR_STRUCT_SIZE";
        case TC_ERROR_INVALID_MESH: return "TC_ERROR_INVALID_MESH";
        case TC_ERROR_DEGENERATE_TRIANGLE: return "TC_ERROR_DEGENERATE_TRIANGLE";
        case TC_ERROR_NON_MANIFOLD: return "TC_ERROR_NON_MANIFOLD";
        case TC_ERROR_BACKEND_UNAVAILABLE: return "TC_ERROR_BACKEND_UNAVAILABLE";
        case TC_ERROR_OUT_OF_MEMORY: return "TC_ERROR_OUT_OF_MEMORY";
        case TC_ERROR_DIVERGED: return "TC_ERROR_DIVERGED";
        case TC_ERROR_DEVICE: return "TC_ERROR_DEVICE";
        case TC_ERROR_INTERNAL: return "TC_ERROR_INTERNAL";
        default: return "TC_ERROR_UNKNOWN_STATUS";
    }
}

TC_API const char* tc_last_error(void) { return tc::api::g_last_error.c_str(); }

}  // extern "C"
