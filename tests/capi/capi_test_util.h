// capi_test_util.h - shared helpers of the C API contract tests: the backend
// choice (TC_TEST_BACKEND), RAII contexts, grid and mesh makers, a snapshot of
// a cloth's observable state, status printing and the assertion macros that
// check a failing call leaves the cloth exactly as it was.
//
// The suite is a pure consumer of the public header: only tearcloth.h.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "tearcloth.h"

namespace tct {

// ------------------------------------------------------------------ status

// A status that prints as its name in Catch2's failure messages.
struct St {
    tc_status v;
    bool operator==(const St& o) const { return v == o.v; }
    bool operator!=(const St& o) const { return v != o.v; }
};
inline std::ostream& operator<<(std::ostream& os, const St& s) {
    const char* n = tc_status_string(s.v);
    return os << (n ? n : "(null)") << " (" << s.v << ")";
}

inline std::string last_error() {
    const char* e = tc_last_error();
    return e ? std::string(e) : std::string("<tc_last_error returned NULL>");
}

inline std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}
inline bool mentions(const std::string& haystack, const std::string& needle) {
    return lower(haystack).find(lower(needle)) != std::string::npos;
}

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

// ----------------------------------------------------------------- backend

// The backend every context of the suite uses: TC_TEST_BACKEND = "cpu" (the
// default) or "cuda".
inline tc_backend test_backend() {
    const char* e = std::getenv("TC_TEST_BACKEND");
    const std::string s = e ? lower(e) : std::string();
    if (s.empty() || s == "cpu") return TC_BACKEND_CPU;
    if (s == "cuda") return TC_BACKEND_CUDA;
    FAIL("TC_TEST_BACKEND must be \"cpu\" or \"cuda\", not \"" << e << "\"");
    return TC_BACKEND_CPU;
}

inline const char* backend_name(tc_backend b) {
    switch (b) {
        case TC_BACKEND_AUTO: return "auto";
        case TC_BACKEND_CPU: return "cpu";
        case TC_BACKEND_CUDA: return "cuda";
        default: return "?";
    }
}

inline tc_context_desc test_context_desc() {
    tc_context_desc d;
    tc_context_desc_default(&d);
    d.backend = test_backend();
    d.cpu_thread_count = 2;  // small grids; keep the CPU backend modest
    return d;
}

// Whether this machine and build can make a CUDA context (found by trying).
inline bool cuda_available() {
    tc_context_desc d;
    tc_context_desc_default(&d);
    d.backend = TC_BACKEND_CUDA;
    tc_context* c = nullptr;
    const tc_status s = tc_context_create(&d, &c);
    if (s == TC_OK) tc_context_destroy(c);
    return s == TC_OK;
}

// A context on the test backend, destroyed at scope exit.
class Context {
public:
    Context() {
        const tc_context_desc d = test_context_desc();
        const tc_status s = tc_context_create(&d, &ctx_);
        INFO("tc_context_create(" << backend_name(d.backend) << "): " << last_error());
        REQUIRE(St{s} == St{TC_OK});
        REQUIRE(ctx_ != nullptr);
    }
    ~Context() { tc_context_destroy(ctx_); }
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;
    tc_context* get() const { return ctx_; }
    operator tc_context*() const { return ctx_; }

private:
    tc_context* ctx_ = nullptr;
};

// ------------------------------------------------------------------- vectors

struct V3 {
    double x = 0, y = 0, z = 0;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(V3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double length(V3 a) { return std::sqrt(dot(a, a)); }
inline V3 v3(const float* p) { return {p[0], p[1], p[2]}; }
inline V3 at(const std::vector<float>& xyz, uint32_t i) { return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}; }

inline bool all_finite(const std::vector<float>& a) {
    for (float f : a)
        if (!std::isfinite(f)) return false;
    return true;
}

// Mean of the xyz triples.
inline V3 mean(const std::vector<float>& xyz) {
    V3 m;
    const size_t n = xyz.size() / 3;
    for (size_t i = 0; i < n; ++i) m = m + at(xyz, static_cast<uint32_t>(i));
    return n ? m * (1.0 / double(n)) : m;
}

// Largest |a - b| over two equally long float arrays.
inline double max_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
    REQUIRE(a.size() == b.size());
    double m = 0;
    for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(double(a[i]) - double(b[i])));
    return m;
}

template <class T>
bool bit_equal(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// ------------------------------------------------------------------- descs

inline tc_cloth_desc cloth_desc() {
    tc_cloth_desc d;
    tc_cloth_desc_init(&d, sizeof d);
    return d;
}
inline tc_cloth_desc no_gravity_desc() {
    tc_cloth_desc d = cloth_desc();
    d.gravity[0] = d.gravity[1] = d.gravity[2] = 0.0f;
    return d;
}

// A res_u x res_v grid, 1 m x 1 m in the XY plane from the origin.
inline tc_grid_desc grid_desc(uint32_t res_u = 8, uint32_t res_v = 8) {
    tc_grid_desc g;
    tc_grid_desc_default(&g);
    g.res_u = res_u;
    g.res_v = res_v;
    return g;
}

// A horizontal grid (normal +y) of side `size`, centred over (cx, cz) at height y.
inline tc_grid_desc horizontal_grid(float y, float size = 1.0f, uint32_t res = 8, float cx = 0.0f, float cz = 0.0f) {
    tc_grid_desc g = grid_desc(res, res);
    g.width = g.height = size;
    g.origin[0] = cx - 0.5f * size;
    g.origin[1] = y;
    g.origin[2] = cz + 0.5f * size;
    g.axis_u[0] = 1.0f, g.axis_u[1] = 0.0f, g.axis_u[2] = 0.0f;
    g.axis_v[0] = 0.0f, g.axis_v[1] = 0.0f, g.axis_v[2] = -1.0f;  // u x v = +y
    return g;
}

// Makes a grid cloth (REQUIREs success). The context owns it.
inline tc_cloth* make_grid(tc_context* ctx, const tc_grid_desc& g, const tc_cloth_desc* d = nullptr) {
    tc_cloth* c = nullptr;
    const tc_status s = tc_cloth_create_grid(ctx, d, &g, &c);
    INFO("tc_cloth_create_grid: " << last_error());
    REQUIRE(St{s} == St{TC_OK});
    REQUIRE(c != nullptr);
    return c;
}
inline tc_cloth* make_grid(tc_context* ctx, uint32_t res_u = 8, uint32_t res_v = 8, const tc_cloth_desc* d = nullptr) {
    return make_grid(ctx, grid_desc(res_u, res_v), d);
}

// The unit quad in the XY plane as two counter-clockwise triangles.
struct QuadMesh {
    std::vector<float> pos{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    std::vector<uint32_t> idx{0, 1, 2, 0, 2, 3};
    std::vector<float> uv{0, 0, 1, 0, 1, 1, 0, 1};
};

// ---------------------------------------------------------------- read-back

inline uint32_t vertex_count(const tc_cloth* c) {
    uint32_t v = 0, i = 0;
    REQUIRE(St{tc_cloth_counts(c, &v, &i)} == St{TC_OK});
    return v;
}
inline uint32_t index_count(const tc_cloth* c) {
    uint32_t v = 0, i = 0;
    REQUIRE(St{tc_cloth_counts(c, &v, &i)} == St{TC_OK});
    return i;
}

using ReadFloats = tc_status (*)(const tc_cloth*, float*, uint32_t);

inline std::vector<float> read_floats(const tc_cloth* c, ReadFloats fn, uint32_t per_vertex) {
    const uint32_t n = vertex_count(c);
    std::vector<float> out(size_t(n) * per_vertex, kNaN);
    const tc_status s = fn(c, out.data(), n);
    INFO("read-back: " << last_error());
    REQUIRE(St{s} == St{TC_OK});
    return out;
}
inline std::vector<float> positions(const tc_cloth* c) { return read_floats(c, tc_cloth_read_positions, 3); }
inline std::vector<float> rest_positions(const tc_cloth* c) { return read_floats(c, tc_cloth_read_rest_positions, 3); }
inline std::vector<float> velocities(const tc_cloth* c) { return read_floats(c, tc_cloth_read_velocities, 3); }
inline std::vector<float> normals(const tc_cloth* c) { return read_floats(c, tc_cloth_read_normals, 3); }
inline std::vector<float> uvs(const tc_cloth* c) { return read_floats(c, tc_cloth_read_uvs, 2); }
inline std::vector<uint32_t> indices(const tc_cloth* c) {
    const uint32_t n = index_count(c);
    std::vector<uint32_t> out(n, 0xdeadbeefu);
    const tc_status s = tc_cloth_read_indices(c, out.data(), n);
    INFO("tc_cloth_read_indices: " << last_error());
    REQUIRE(St{s} == St{TC_OK});
    return out;
}
inline std::vector<uint32_t> piece_ids(const tc_cloth* c) {
    const uint32_t n = vertex_count(c);
    std::vector<uint32_t> out(n, 0xdeadbeefu);
    const tc_status s = tc_cloth_read_piece_ids(c, out.data(), n);
    INFO("tc_cloth_read_piece_ids: " << last_error());
    REQUIRE(St{s} == St{TC_OK});
    return out;
}
inline uint32_t piece_count(const tc_cloth* c) {
    uint32_t n = 0xdeadbeefu;
    const tc_status s = tc_cloth_piece_count(c, &n);
    INFO("tc_cloth_piece_count: " << last_error());
    REQUIRE(St{s} == St{TC_OK});
    return n;
}

inline void step(tc_cloth* c, int steps, float dt = 1.0f / 60.0f) {
    for (int k = 0; k < steps; ++k) {
        const tc_status s = tc_cloth_step(c, dt);
        INFO("tc_cloth_step #" << k << ": " << last_error());
        REQUIRE(St{s} == St{TC_OK});
    }
}

// ----------------------------------------------------------------- snapshot

// Everything about a cloth the API lets a host observe.
struct Snapshot {
    uint32_t vertices = 0, index_count = 0;
    std::vector<float> x, rest, v, uv;
    std::vector<uint32_t> idx;
};

inline Snapshot snapshot(const tc_cloth* c) {
    Snapshot s;
    REQUIRE(St{tc_cloth_counts(c, &s.vertices, &s.index_count)} == St{TC_OK});
    s.x = positions(c);
    s.rest = rest_positions(c);
    s.v = velocities(c);
    s.uv = uvs(c);
    s.idx = indices(c);
    return s;
}

inline void check_same(const Snapshot& a, const Snapshot& b) {
    CHECK(a.vertices == b.vertices);
    CHECK(a.index_count == b.index_count);
    CHECK(bit_equal(a.x, b.x));
    CHECK(bit_equal(a.rest, b.rest));
    CHECK(bit_equal(a.v, b.v));
    CHECK(bit_equal(a.uv, b.uv));
    CHECK(bit_equal(a.idx, b.idx));
}

}  // namespace tct

// ------------------------------------------------------------------ macros

// REQUIREs TC_OK, printing tc_last_error() otherwise.
#define TC_REQUIRE_OK(call)                                                   \
    do {                                                                      \
        const tc_status tc_s_ = (call);                                       \
        INFO(#call << " -> " << ::tct::last_error());                         \
        REQUIRE(::tct::St{tc_s_} == ::tct::St{TC_OK});                        \
    } while (0)

#define TC_CHECK_OK(call)                                                     \
    do {                                                                      \
        const tc_status tc_s_ = (call);                                       \
        INFO(#call << " -> " << ::tct::last_error());                         \
        CHECK(::tct::St{tc_s_} == ::tct::St{TC_OK});                          \
    } while (0)

// A failing call: the expected status and a non-empty tc_last_error().
#define TC_CHECK_FAILS(call, expected)                                        \
    do {                                                                      \
        const tc_status tc_s_ = (call);                                       \
        INFO(#call << " -> " << ::tct::last_error());                         \
        CHECK(::tct::St{tc_s_} == ::tct::St{(expected)});                     \
        CHECK(!::tct::last_error().empty());                                  \
    } while (0)

// A failing call on a live cloth: as TC_CHECK_FAILS, and the cloth's
// counts, positions, rest positions, velocities, uvs and indices are
// bit-for-bit what they were before the call.
#define TC_CHECK_FAILS_UNCHANGED(cloth, call, expected)                       \
    do {                                                                      \
        const ::tct::Snapshot tc_before_ = ::tct::snapshot(cloth);            \
        TC_CHECK_FAILS(call, expected);                                       \
        const ::tct::Snapshot tc_after_ = ::tct::snapshot(cloth);             \
        INFO("cloth state after the failing call " #call);                    \
        ::tct::check_same(tc_before_, tc_after_);                             \
    } while (0)
