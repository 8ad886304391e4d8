// fuzz_capi.cpp - a libFuzzer target over the C API: the input bytes are a
// program of calls (create, cut in world, rest and screen space, pin, pull,
// spheres, heat, desc changes, steps, read-backs) with arguments taken from
// the bytes as they come, NaN, infinities and huge values included. After
// every call it checks the contract: a failing call returns a status with a
// message and leaves the cloth bit-identical; after a successful one the mesh
// holds every invariant (indices in range, each directed edge once, no face
// creation would refuse, every number finite, rest area conserved by cuts).
// A violation aborts, which libFuzzer reports with the input that made it.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <utility>
#include <vector>

#include "tearcloth.h"

namespace {

// Reads the program's bytes; past the end, zeros.
struct Bytes {
    const uint8_t* p;
    size_t n, at = 0;
    uint8_t u8() { return at < n ? p[at++] : 0; }
    uint32_t u32() {
        uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v |= uint32_t(u8()) << (8 * i);
        return v;
    }
    // Mostly sane numbers, sometimes raw bits (NaN, inf, FLT_MAX, denormals).
    float f32(float scale = 1.0f) {
        const uint8_t kind = u8();
        if (kind < 200) return (float(int8_t(u8())) / 64.0f) * scale;
        if (kind < 230) return (float(int16_t(u8() | (u8() << 8))) / 256.0f) * scale;
        const uint32_t bits = u32();
        float f;
        std::memcpy(&f, &bits, sizeof f);
        return f;
    }
    bool done() const { return at >= n; }
};

[[noreturn]] void violation(const char* what) {
    std::fprintf(stderr, "contract violation: %s (last error: %s)\n", what, tc_last_error());
    std::abort();
}

struct State {
    uint32_t vertices = 0, indices = 0;
    std::vector<float> x, rest, uv;
    std::vector<uint32_t> idx;
};

State read_state(const tc_cloth* c) {
    State s;
    if (tc_cloth_counts(c, &s.vertices, &s.indices) != TC_OK) violation("tc_cloth_counts failed on a live cloth");
    s.x.resize(3 * size_t(s.vertices));
    s.rest.resize(3 * size_t(s.vertices));
    s.uv.resize(2 * size_t(s.vertices));
    s.idx.resize(s.indices);
    if (s.vertices && (tc_cloth_read_positions(c, s.x.data(), s.vertices) != TC_OK ||
                       tc_cloth_read_rest_positions(c, s.rest.data(), s.vertices) != TC_OK ||
                       tc_cloth_read_uvs(c, s.uv.data(), s.vertices) != TC_OK))
        violation("a read-back failed on a live cloth");
    if (s.indices && tc_cloth_read_indices(c, s.idx.data(), s.indices) != TC_OK) violation("tc_cloth_read_indices failed");
    return s;
}

template <class T>
bool bit_equal(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same(const State& a, const State& b) {
    return a.vertices == b.vertices && a.indices == b.indices && bit_equal(a.x, b.x) && bit_equal(a.rest, b.rest) &&
           bit_equal(a.uv, b.uv) && a.idx == b.idx;
}

double rest_area(const State& s) {
    double sum = 0;
    for (size_t f = 0; f + 2 < s.idx.size(); f += 3) {
        const float *a = &s.rest[3 * s.idx[f]], *b = &s.rest[3 * s.idx[f + 1]], *c = &s.rest[3 * s.idx[f + 2]];
        const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
        const double v[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
        const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        sum += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
    return sum;
}

void check_invariants(const State& s) {
    if (s.indices % 3) violation("index count not a multiple of 3");
    for (float v : s.x)
        if (!std::isfinite(v)) violation("a non-finite position");
    for (float v : s.rest)
        if (!std::isfinite(v)) violation("a non-finite rest position");
    for (float v : s.uv)
        if (!std::isfinite(v)) violation("a non-finite uv");
    std::set<std::pair<uint32_t, uint32_t>> directed;
    for (size_t f = 0; f + 2 < s.idx.size(); f += 3) {
        for (int k = 0; k < 3; ++k) {
            if (s.idx[f + k] >= s.vertices) violation("an index out of range");
            if (!directed.insert({s.idx[f + k], s.idx[f + (k + 1) % 3]}).second) violation("an edge wound twice");
        }
        const float *a = &s.rest[3 * s.idx[f]], *b = &s.rest[3 * s.idx[f + 1]], *c = &s.rest[3 * s.idx[f + 2]];
        const float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        const float a2 = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        const float l2 = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2] + e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2];
        if (!(a2 > 1e-7f * l2)) violation("a face creation would refuse");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    Bytes in{data, size};
    tc_context_desc cd;
    tc_context_desc_default(&cd);
    cd.backend = TC_BACKEND_CPU;
    cd.cpu_thread_count = 1;
    tc_context* ctx = nullptr;
    if (tc_context_create(&cd, &ctx) != TC_OK) violation("no CPU context");
    tc_grid_desc g;
    tc_grid_desc_default(&g);
    g.res_u = 2 + in.u8() % 10;
    g.res_v = 2 + in.u8() % 10;
    tc_cloth_desc d;
    tc_cloth_desc_init(&d, sizeof d);
    d.tear_strain = (in.u8() & 1) ? 1.1f + float(in.u8() % 64) / 64.0f : 0.0f;
    d.max_faces = 4096;
    tc_cloth* c = nullptr;
    if (tc_cloth_create_grid(ctx, &d, &g, &c) != TC_OK) violation("a default grid was refused");
    tc_cloth* company[3] = {};  // for tc_context_step, enough for a batch on one thread
    for (tc_cloth*& other : company) {
        tc_grid_desc small;
        tc_grid_desc_default(&small);
        small.res_u = small.res_v = 3;
        if (tc_cloth_create_grid(ctx, nullptr, &small, &other) != TC_OK) violation("a small grid was refused");
    }
    for (int call = 0; call < 64 && !in.done(); ++call) {
        const State before = read_state(c);
        const uint8_t op = in.u8() % 14;
        const uint32_t vertex = in.u32() % (before.vertices + 2);  // sometimes out of range
        uint32_t out = 0;
        bool is_cut = false;
        tc_status s = TC_OK;
        switch (op) {
            case 0:
            case 1:
            case 2: {  // a knife in world (0), rest (1) or screen space (2)
                const uint32_t n = 2 + in.u8() % 5;
                std::vector<float> pts(3 * n);
                for (float& v : pts) v = 0.5f + in.f32(1.0f);
                const float blade[3] = {in.f32(0.1f), in.f32(0.1f), in.f32(2.0f)};
                is_cut = true;
                if (op == 0) s = tc_cloth_cut(c, pts.data(), n, blade, &out);
                if (op == 1) s = tc_cloth_cut_rest(c, pts.data(), n, blade, &out);
                if (op == 2) {
                    float m[16];
                    for (int i = 0; i < 16; ++i) m[i] = (i % 5 == 0 ? 1.0f : 0.0f) + in.f32(0.5f);
                    std::vector<float> ndc(2 * n);
                    for (uint32_t i = 0; i < n; ++i) {
                        ndc[2 * i] = pts[3 * i] - 0.5f;
                        ndc[2 * i + 1] = pts[3 * i + 1] - 0.5f;
                    }
                    s = tc_cloth_cut_screen(c, m, ndc.data(), n, &out);
                }
                break;
            }
            case 3: {
                const float t[3] = {in.f32(), in.f32(), in.f32()};
                s = tc_cloth_pin(c, vertex, t);
                break;
            }
            case 4: s = tc_cloth_unpin(c, vertex); break;
            case 5: {
                const float f[3] = {in.f32(20.0f), in.f32(20.0f), in.f32(20.0f)};
                s = tc_cloth_pull(c, vertex, f);
                break;
            }
            case 6: {
                const float sp[4] = {in.f32(), in.f32(), in.f32(), in.f32(0.5f)};
                s = tc_cloth_set_spheres(c, sp, in.u8() % 2);
                break;
            }
            case 7: {
                const float h[5] = {in.f32(), in.f32(), in.f32(), in.f32(0.5f), in.f32(4000.0f)};
                s = tc_cloth_set_heat_sources(c, h, in.u8() % 2);
                break;
            }
            case 8: {
                tc_cloth_desc nd = d;
                nd.stretch_stiffness = in.f32(4000.0f);
                nd.substeps = in.u8() % 20;
                nd.tear_strain = in.f32(2.0f);
                s = tc_cloth_set_desc(c, &nd);
                break;
            }
            case 9: {  // several pins at once, sometimes a repeat or one out of range
                const uint32_t n = in.u8() % 5;
                uint32_t vs[4];
                float ts[12];
                for (uint32_t k = 0; k < n; ++k) vs[k] = in.u32() % (before.vertices + 1);
                for (float& t : ts) t = in.f32();
                s = tc_cloth_set_pins(c, vs, ts, n);
                break;
            }
            case 10: {  // the one-call read must agree with the single reads
                const uint32_t cap = before.vertices ? before.vertices + (in.u8() % 3) - 1 : 0;
                std::vector<float> x(3 * size_t(cap) + 3), uv(2 * size_t(cap) + 2), n(3 * size_t(cap) + 3);
                std::vector<uint32_t> idx(before.idx.size() + 3);
                tc_mesh_buffers b;
                tc_mesh_buffers_init(&b, sizeof b);
                b.vertex_capacity = cap;
                b.index_capacity = uint32_t(before.idx.size());
                b.positions_xyz = x.data();
                b.uvs = uv.data();
                b.normals_xyz = (in.u8() & 1) ? n.data() : nullptr;
                b.indices = idx.data();
                uint32_t nv = 0, ni = 0;
                s = tc_cloth_read_mesh(c, &b, &nv, &ni, nullptr);
                if (nv != before.vertices || ni != before.idx.size()) violation("read_mesh gave other counts");
                if (s == TC_OK && before.vertices &&
                    (std::memcmp(x.data(), before.x.data(), before.x.size() * sizeof(float)) ||
                     std::memcmp(idx.data(), before.idx.data(), before.idx.size() * sizeof(uint32_t))))
                    violation("read_mesh disagrees with the single reads");
                // and the buffers in place hold the same (host memory on the CPU backend)
                tc_mapped_buffers m;
                tc_mapped_buffers_init(&m, sizeof m);
                if (tc_cloth_map_buffers(c, &m) != TC_OK || m.vertex_count != before.vertices ||
                    m.index_count != before.idx.size())
                    violation("map_buffers failed or gave other counts");
                if (m.memory == TC_MEMORY_HOST && before.vertices &&
                    (std::memcmp(m.positions_xyz, before.x.data(), before.x.size() * sizeof(float)) ||
                     std::memcmp(m.indices, before.idx.data(), before.idx.size() * sizeof(uint32_t))))
                    violation("map_buffers disagrees with the reads");
                break;
            }
            case 11: {  // new pieces: ids of live pieces, ascending, fewer than the pieces; read marks them
                uint32_t pieces = 0, n = 0, again = 1;
                std::vector<uint32_t> ids(16);
                const uint32_t cap = in.u8() % 17;
                s = tc_cloth_read_new_pieces(c, ids.data(), cap, &n);
                if (tc_cloth_piece_count(c, &pieces) != TC_OK) violation("piece_count failed");
                if (s == TC_OK) {
                    if (n > cap || (pieces && n >= pieces)) violation("more new pieces than could be");
                    for (uint32_t k = 0; k < n; ++k)
                        if (ids[k] >= pieces || (k && ids[k] <= ids[k - 1])) violation("a new piece id out of order");
                    if (tc_cloth_read_new_pieces(c, nullptr, 0, &again) != TC_OK || again != 0)
                        violation("pieces read as new stay new");
                } else if (s != TC_ERROR_CAPACITY_TOO_SMALL || n <= cap) {
                    violation("read_new_pieces failed with room enough");
                }
                break;
            }
            case 12: {  // every cloth of the context: the same rules as a step of its own
                // every cloth, or a list: the cloth with some company in any
                // order, or a bad list (the cloth twice, a NULL) that steps none
                const uint8_t how = in.u8();
                tc_cloth* list[5] = {c, company[0], company[1], company[2], nullptr};
                const uint32_t n = 1 + how / 4 % 4;
                std::swap(list[0], list[how / 16 % n]);
                if (how % 4 >= 2) list[n] = how % 4 == 2 ? c : nullptr;
                const float dt = in.f32(0.05f);
                s = how % 4 == 0 ? tc_context_step(ctx, dt) : tc_context_step_cloths(ctx, list, n + (how % 4 >= 2), dt);
                // (a bad dt may be what refuses it first)
                const bool dt_refused = s == TC_ERROR_INVALID_ARGUMENT || s == TC_ERROR_NON_FINITE;
                if (how % 4 == 2 && !dt_refused) violation("a list with a cloth twice was not refused");
                if (how % 4 == 3 && s != TC_ERROR_NULL_POINTER && !dt_refused) violation("a list with a NULL was not refused");
                tc_status last = TC_ERROR_INTERNAL;
                if (tc_cloth_last_step_status(c, &last) != TC_OK) violation("last_step_status failed");
                if (s == TC_OK && last != TC_OK) violation("a context step that passed left a failed status");
                if (s != TC_OK && s != TC_ERROR_INVALID_ARGUMENT && s != TC_ERROR_NON_FINITE &&
                    s != TC_ERROR_NULL_POINTER && last != s)
                    violation("a context step's failure is not its one cloth's status");
                break;
            }
            default: s = tc_cloth_step(c, in.f32(0.05f)); break;
        }
        const State after = read_state(c);
        if (s != TC_OK) {
            if (!tc_last_error() || !*tc_last_error()) violation("a failure without a message");
            if (s != TC_ERROR_DIVERGED && !same(before, after)) violation("a failing call changed the cloth");
            if (s == TC_ERROR_DIVERGED && !same(before, after)) violation("a diverged step was not rolled back");
            continue;
        }
        check_invariants(after);
        if (is_cut && after.indices != before.indices) {
            const double a0 = rest_area(before), a1 = rest_area(after);
            if (!(std::fabs(a1 - a0) <= 1e-4 * a0 + 1e-9)) violation("a cut changed the rest area");
        }
    }
    tc_cloth_destroy(c);
    tc_context_destroy(ctx);
    return 0;
}
