// api_guard.h - the C API's shared plumbing: the thread-local error message,
// the handle registry, and guarded(), which turns every C++ exception into a
// status so that none crosses the ABI.
#pragma once

#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <unordered_set>
#include <vector>

#include "core/cloth.h"
#include "core/error.h"
#include "tearcloth.h"

struct tc_context {
    std::unique_ptr<tc::Backend> backend;
    std::unordered_set<tc_cloth*> cloths;
};

struct tc_cloth {
    tc_context* ctx = nullptr;
    std::unique_ptr<tc::Cloth> impl;
};

namespace tc::api {

void set_error(const std::string& message);
void clear_error();

// Live-handle registry (thread-safe). A handle is only dereferenced after
// it has been found here.
void register_context(tc_context* c);
void unregister_context(tc_context* c);
bool context_live(const tc_context* c);
void register_cloth(tc_cloth* c);
void unregister_cloth(tc_cloth* c);
bool cloth_live(const tc_cloth* c);

inline tc_status error(tc_status s, const std::string& message) {
    set_error(message);
    return s;
}

template <class F>
tc_status guarded(F&& f) noexcept {
    try {
        const tc_status s = f();
        if (s == TC_OK) clear_error();
        return s;
    } catch (const tc::Error& e) {
        return error(e.status(), e.what());
    } catch (const std::bad_alloc&) {
        return error(TC_ERROR_OUT_OF_MEMORY, "host memory ran out");
    } catch (const std::exception& e) {
        return error(TC_ERROR_INTERNAL, std::string("internal error: ") + e.what());
    } catch (...) {
        return error(TC_ERROR_INTERNAL, "internal error: unknown exception");
    }
}

#define TC_REQUIRE_PTR(p)                                                                        \
    do {                                                                                         \
        if (!(p)) return ::tc::api::error(TC_ERROR_NULL_POINTER, std::string(__func__) + ": " #p \
                                                                     " is NULL");                \
    } while (0)

#define TC_REQUIRE_CLOTH(c)                                                                                    \
    do {                                                                                                       \
        if (!(c)) return ::tc::api::error(TC_ERROR_NULL_POINTER, std::string(__func__) + ": cloth is NULL");   \
        if (!::tc::api::cloth_live(c))                                                                         \
            return ::tc::api::error(TC_ERROR_INVALID_HANDLE,                                                   \
                                    std::string(__func__) + ": the cloth handle is not live (destroyed or never made)"); \
    } while (0)

// Copies a versioned desc: the host's struct_size bytes over the defaults.
template <class T>
tc_status read_desc(const T* in, T& out, void (*defaults)(T*), const char* name) {
    defaults(&out);
    if (!in) return TC_OK;
    if (in->struct_size < sizeof(T))
        return error(TC_ERROR_STRUCT_SIZE, std::string(name) + ".struct_size is " + std::to_string(in->struct_size) +
                                               ", smaller than version 1's " + std::to_string(sizeof(T)) +
                                               " bytes: fill it with its _default() function first");
    std::memcpy(&out, in, sizeof(T));
    out.struct_size = sizeof(T);
    return TC_OK;
}

bool finite3(const float* p);

}  // namespace tc::api
