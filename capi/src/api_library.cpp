// api_library.cpp - version, status strings, the per-thread error message and
// the handle registry.
#include <cmath>
#include <mutex>

#include "api_guard.h"

namespace tc::api {

namespace {
thread_local std::string g_last_error;
thread_local const char* g_current_function = "";

// Slot tables of live objects. A handle value is kind | generation | slot + 1:
// the top bit tells contexts (1) from cloths (0), then 31 bits of generation
// and 32 of slot (on 32-bit targets 11 and 20). Never 0, and a handle of one
// kind is never a live handle of the other.
template <class T, unsigned Kind>
class HandleTable {
public:
    uintptr_t add(std::unique_ptr<T> obj) {
        std::lock_guard<std::mutex> l(mutex_);
        uint32_t i;
        if (!free_.empty()) {
            i = free_.back();
            free_.pop_back();
        } else {
            i = uint32_t(slots_.size());
            if (i + 1 >= kMaxSlots) throw std::bad_alloc();
            slots_.emplace_back();
        }
        Slot& s = slots_[i];
        s.obj = std::move(obj);
        s.gen = (s.gen + 1) & kGenMask;
        if (s.gen == 0) s.gen = 1;
        return kKindBit | (uintptr_t(s.gen) << kSlotBits) | uintptr_t(i + 1);
    }
    T* find(const void* h) {
        std::lock_guard<std::mutex> l(mutex_);
        Slot* s = slot(h);
        return s ? s->obj.get() : nullptr;
    }
    std::unique_ptr<T> remove(const void* h) {
        std::lock_guard<std::mutex> l(mutex_);
        Slot* s = slot(h);
        if (!s) return nullptr;
        free_.push_back(uint32_t(s - slots_.data()));
        return std::move(s->obj);
    }

private:
    static constexpr unsigned kSlotBits = sizeof(uintptr_t) >= 8 ? 32 : 20;
    static constexpr uint64_t kMaxSlots = uint64_t(1) << kSlotBits;
    static constexpr uint32_t kGenMask = sizeof(uintptr_t) >= 8 ? 0x7fffffffu : 0x7ffu;
    static constexpr uintptr_t kKindBit = uintptr_t(Kind) << (sizeof(uintptr_t) * 8 - 1);
    struct Slot {
        std::unique_ptr<T> obj;
        uint32_t gen = 0;
    };
    Slot* slot(const void* h) {
        const uintptr_t v = reinterpret_cast<uintptr_t>(h);
        if ((v & (uintptr_t(1) << (sizeof(uintptr_t) * 8 - 1))) != kKindBit) return nullptr;
        const uintptr_t i = (v & (uintptr_t(kMaxSlots) - 1)) - 1;
        const uint32_t gen = uint32_t(v >> kSlotBits) & kGenMask;
        if (i >= slots_.size()) return nullptr;
        Slot& s = slots_[i];
        return (s.obj && s.gen == gen) ? &s : nullptr;
    }
    std::mutex mutex_;
    std::vector<Slot> slots_;
    std::vector<uint32_t> free_;
};

HandleTable<ContextObj, 1>& contexts() {
    static HandleTable<ContextObj, 1> t;
    return t;
}
HandleTable<ClothObj, 0>& cloths() {
    static HandleTable<ClothObj, 0> t;
    return t;
}
}  // namespace

void set_error(const std::string& m) { g_last_error = m; }
const char* current_function() { return g_current_function; }
void set_current_function(const char* name) { g_current_function = name; }

tc_context* add_context(std::unique_ptr<ContextObj> o) { return reinterpret_cast<tc_context*>(contexts().add(std::move(o))); }
ContextObj* find_context(const tc_context* h) { return contexts().find(h); }
std::unique_ptr<ContextObj> remove_context(const tc_context* h) { return contexts().remove(h); }
tc_cloth* add_cloth(std::unique_ptr<ClothObj> o) { return reinterpret_cast<tc_cloth*>(cloths().add(std::move(o))); }
ClothObj* find_cloth(const tc_cloth* h) { return cloths().find(h); }
std::unique_ptr<ClothObj> remove_cloth(const tc_cloth* h) { return cloths().remove(h); }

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
        case TC_ERROR_BUDGET: return "TC_ERROR_BUDGET";
        default: return "TC_ERROR_UNKNOWN_STATUS";
    }
}

TC_API const char* tc_last_error(void) { return tc::api::g_last_error.c_str(); }

}  // extern "C"
