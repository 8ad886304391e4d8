// api_guard.h - the C API's shared plumbing: the thread-local error message,
// the handle registry, and guarded(), which turns every C++ exception into a
// status so that none crosses the ABI.
#pragma once

#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "backends/cloth.h"
#include "core/error.h"
#include "tearcloth.h"

namespace tc::api {

// The objects behind the handles.
struct ContextObj {
    std::unique_ptr<tc::Backend> backend;
    std::vector<tc_cloth*> cloths;  // in creation order (tc_context_step's)
};
struct ClothObj {
    tc_context* ctx = nullptr;
    std::unique_ptr<tc::Cloth> impl;
    tc_status last_step = 0;  // TC_OK (tc_cloth_last_step_status)
};

void set_error(const std::string& message);

// Handles are not addresses: each is a slot index and a generation, so a
// destroyed handle stays invalid even when a new object takes its slot.
// The tables are thread-safe; find() returns nullptr for a handle that is
// not live, and the handle is never dereferenced.
tc_context* add_context(std::unique_ptr<ContextObj> obj);
ContextObj* find_context(const tc_context* h);
std::unique_ptr<ContextObj> remove_context(const tc_context* h);
tc_cloth* add_cloth(std::unique_ptr<ClothObj> obj);
ClothObj* find_cloth(const tc_cloth* h);
std::unique_ptr<ClothObj> remove_cloth(const tc_cloth* h);

inline tc_status error(tc_status s, const std::string& message) {
    set_error(message);
    return s;
}

// The C function being served on this thread, for messages (guarded() sets
// it: __func__ inside the lambda would name the lambda).
const char* current_function();
void set_current_function(const char* name);

// The native status as the C API's: the same numbers, checked one by one.
inline tc_status to_c(tc::Status s) { return static_cast<tc_status>(s); }
#define TC_SAME_STATUS(c, native) static_assert(c == static_cast<int32_t>(tc::Status::native), #c)
TC_SAME_STATUS(TC_OK, ok);
TC_SAME_STATUS(TC_ERROR_NULL_POINTER, null_pointer);
TC_SAME_STATUS(TC_ERROR_INVALID_HANDLE, invalid_handle);
TC_SAME_STATUS(TC_ERROR_INVALID_ARGUMENT, invalid_argument);
TC_SAME_STATUS(TC_ERROR_NON_FINITE, non_finite);
TC_SAME_STATUS(TC_ERROR_OUT_OF_RANGE, out_of_range);
TC_SAME_STATUS(TC_ERROR_CAPACITY_TOO_SMALL, capacity_too_small);
TC_SAME_STATUS(TC_ERROR_STRUCT_SIZE, struct_size);
TC_SAME_STATUS(TC_ERROR_INVALID_MESH, invalid_mesh);
TC_SAME_STATUS(TC_ERROR_DEGENERATE_TRIANGLE, degenerate_triangle);
TC_SAME_STATUS(TC_ERROR_NON_MANIFOLD, non_manifold);
TC_SAME_STATUS(TC_ERROR_BACKEND_UNAVAILABLE, backend_unavailable);
TC_SAME_STATUS(TC_ERROR_OUT_OF_MEMORY, out_of_memory);
TC_SAME_STATUS(TC_ERROR_DIVERGED, diverged);
TC_SAME_STATUS(TC_ERROR_DEVICE, device);
TC_SAME_STATUS(TC_ERROR_INTERNAL, internal);
TC_SAME_STATUS(TC_ERROR_BUDGET, budget);
#undef TC_SAME_STATUS

template <class F>
tc_status guarded(const char* function, F&& f) noexcept {
    set_current_function(function);
    tc_status result = 0;
    const tc::Outcome o = tc::outcome_of([&] { result = f(); });
    return o.status == tc::Status::ok ? result : error(to_c(o.status), o.message);
}

#define TC_REQUIRE_PTR(p)                                                                        \
    do {                                                                                         \
        if (!(p)) return ::tc::api::error(TC_ERROR_NULL_POINTER, std::string(::tc::api::current_function()) + ": " #p \
                                                                     " is NULL");                \
    } while (0)

// Checks a cloth handle and binds its object to `obj`.
#define TC_REQUIRE_CLOTH(c, obj)                                                                             \
    if (!(c)) return ::tc::api::error(TC_ERROR_NULL_POINTER, std::string(::tc::api::current_function()) + ": cloth is NULL");     \
    ::tc::api::ClothObj* obj = ::tc::api::find_cloth(c);                                                     \
    if (!obj)                                                                                                \
        return ::tc::api::error(TC_ERROR_INVALID_HANDLE,                                                     \
                                std::string(::tc::api::current_function()) +                                \
                                    ": the cloth handle is not live (destroyed or never made)");             \
    obj->impl->activate()

// Checks a context handle and binds its object to `obj`.
#define TC_REQUIRE_CONTEXT(c, obj)                                                                           \
    if (!(c)) return ::tc::api::error(TC_ERROR_NULL_POINTER, std::string(::tc::api::current_function()) + ": ctx is NULL");       \
    ::tc::api::ContextObj* obj = ::tc::api::find_context(c);                                                 \
    if (!obj)                                                                                                \
    return ::tc::api::error(TC_ERROR_INVALID_HANDLE,                                                         \
                            std::string(::tc::api::current_function()) + ": the context handle is not live (destroyed or never made)")

// Copies a versioned desc: the host's struct_size bytes (at least the
// struct's 1.0 size, min_size) over the defaults, so that an older host's
// smaller struct gets the defaults of the fields it does not know and a newer
// host's bigger one is read as far as this library knows it.
template <class T>
tc_status read_desc(const T* in, T& out, void (*defaults)(T*), const char* name, size_t min_size = sizeof(T)) {
    defaults(&out);
    if (!in) return TC_OK;
    if (in->struct_size < min_size)
        return error(TC_ERROR_STRUCT_SIZE, std::string(name) + ".struct_size is " + std::to_string(in->struct_size) +
                                               ", smaller than version 1.0's " + std::to_string(min_size) +
                                               " bytes: fill it with its _default() function first");
    std::memcpy(&out, in, in->struct_size < sizeof(T) ? in->struct_size : sizeof(T));
    out.struct_size = sizeof(T);
    return TC_OK;
}

bool finite3(const float* p);

// The _init functions' rule: the first struct_size bytes of full (at most its
// own size) land in *out, with struct_size set to what was written, so that
// no library writes past an older header's struct.
template <class T>
void write_struct_prefix(T* out, T full, uint32_t struct_size) {
    if (!out || struct_size < sizeof(uint32_t)) return;
    const uint32_t n = struct_size < sizeof full ? struct_size : uint32_t(sizeof full);
    full.struct_size = n;
    std::memcpy(out, &full, n);
}

// Checks that a struct a host hands in or out is at least as big as in the
// version that brought the call (min_size): a smaller one comes from a header
// older than the call, or was never filled in.
inline tc_status check_struct_size(uint32_t struct_size, uint32_t min_size, const char* fn, const char* type,
                                   const char* version, const char* hint = nullptr) {
    if (struct_size >= min_size) return TC_OK;
    std::string m = std::string(fn) + ": struct_size " + std::to_string(struct_size) + " is smaller than " + type +
                    " of version " + version + " (" + std::to_string(min_size) + ")";
    if (hint) m += std::string(": ") + hint;
    return error(TC_ERROR_STRUCT_SIZE, m);
}

// A host's struct as far as both sides know it: its first struct_size bytes
// (at most sizeof(T)) over a zeroed T.
template <class T>
T read_struct_prefix(const T* in) {
    T v{};
    std::memcpy(&v, in, in->struct_size < sizeof v ? in->struct_size : sizeof v);
    return v;
}

// Hands v back in the host's struct: at most its struct_size bytes, so that
// an older host's struct is not written past and a newer one keeps its tail;
// struct_size stays the host's.
template <class T>
void write_struct_out(T* out, T v) {
    const uint32_t size = out->struct_size;
    v.struct_size = size;
    std::memcpy(out, &v, size < sizeof v ? size : sizeof v);
}

inline tc_status check_capacity(uint32_t have, uint32_t need, const char* fn, const char* what) {
    if (have < need)
        return error(TC_ERROR_CAPACITY_TOO_SMALL, std::string(fn) + ": capacity " + std::to_string(have) + " " + what +
                                                      " is less than the " + std::to_string(need) + " needed");
    return TC_OK;
}

}  // namespace tc::api
