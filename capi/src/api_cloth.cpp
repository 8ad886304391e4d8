// api_cloth.cpp - cloth creation, stepping, pins and forces, read-back.
#include <cmath>
#include <algorithm>
#include <cstring>
#include <vector>

#include "topology/validate_mesh.h"
#include "api_desc.h"

using namespace tc::api;
using tc::vec2;
using tc::vec3;

namespace {

tc_status make_cloth(tc_context* ctx, ContextObj* cobj, const tc_cloth_desc* desc, const tc::HostMesh& mesh,
                     tc_cloth** out) {
    tc::SolverParams sp;
    tc::CutParams cp;
    if (tc_status s = params_from_desc(desc, sp, cp)) return s;
    tc::validate_mesh(mesh);
    auto c = std::make_unique<ClothObj>();
    c->ctx = ctx;
    c->impl = cobj->backend->create_cloth(mesh, sp, cp);
    cobj->cloths.reserve(cobj->cloths.size() + 1);  // so that the push below cannot throw
    tc_cloth* h = add_cloth(std::move(c));
    cobj->cloths.push_back(h);
    *out = h;
    return TC_OK;
}

tc_status check_dt(float dt, const char* fn) {
    if (!std::isfinite(dt)) return error(TC_ERROR_NON_FINITE, std::string(fn) + ": dt is not finite");
    if (!(dt >= 1e-6f && dt <= 1))
        return error(TC_ERROR_INVALID_ARGUMENT, std::string(fn) + ": dt must lie in [1e-6, 1] seconds");
    return TC_OK;
}

tc_status check_vertex(const ClothObj* c, uint32_t v, const char* fn) {
    const uint32_t n = c->impl->vertex_count();
    if (v >= n)
        return error(TC_ERROR_OUT_OF_RANGE, std::string(fn) + ": vertex " + std::to_string(v) +
                                                " is past the vertex count " + std::to_string(n));
    return TC_OK;
}


}  // namespace

extern "C" {

TC_API tc_status tc_cloth_create_grid(tc_context* ctx, const tc_cloth_desc* desc, const tc_grid_desc* grid,
                                      tc_cloth** out_cloth) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CONTEXT(ctx, cobj);
        TC_REQUIRE_PTR(grid);
        TC_REQUIRE_PTR(out_cloth);
        tc_grid_desc g;
        if (tc_status s = read_desc(grid, g, tc_grid_desc_default, "tc_grid_desc")) return s;
        const float fs[] = {g.width,     g.height,    g.origin[0], g.origin[1], g.origin[2], g.axis_u[0],
                            g.axis_u[1], g.axis_u[2], g.axis_v[0], g.axis_v[1], g.axis_v[2]};
        for (float f : fs)
            if (!std::isfinite(f)) return error(TC_ERROR_NON_FINITE, "tc_grid_desc holds a NaN or infinite number");
        if (!(g.width > 0 && g.height > 0))
            return error(TC_ERROR_INVALID_ARGUMENT, "tc_grid_desc.width and height must be > 0");
        if (g.res_u < 1 || g.res_v < 1 || uint64_t(g.res_u + 1) * (g.res_v + 1) > 0x3fffffffull ||
            uint64_t(g.res_u) * g.res_v > 0x1fffffffull)
            return error(TC_ERROR_INVALID_ARGUMENT, "tc_grid_desc.res_u and res_v must be >= 1 and the grid below 2^29 quads");
        const vec3 u{g.axis_u[0], g.axis_u[1], g.axis_u[2]}, v{g.axis_v[0], g.axis_v[1], g.axis_v[2]};
        if (!(std::fabs(tc::length(u) - 1) <= 1e-3f && std::fabs(tc::length(v) - 1) <= 1e-3f &&
              std::fabs(tc::dot(u, v)) <= 1e-3f))  // NaN-safe: huge axes overflow to inf, then NaN
            return error(TC_ERROR_INVALID_ARGUMENT, "tc_grid_desc.axis_u and axis_v must be orthogonal unit vectors");
        const tc::HostMesh m =
            tc::make_grid(g.width, g.height, g.res_u, g.res_v, vec3{g.origin[0], g.origin[1], g.origin[2]}, u, v);
        return make_cloth(ctx, cobj, desc, m, out_cloth);
    });
}

TC_API tc_status tc_cloth_create_mesh(tc_context* ctx, const tc_cloth_desc* desc, const float* positions_xyz,
                                      uint32_t vertex_count, const uint32_t* indices, uint32_t index_count,
                                      const float* uvs_or_null, tc_cloth** out_cloth) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CONTEXT(ctx, cobj);
        TC_REQUIRE_PTR(positions_xyz);
        TC_REQUIRE_PTR(indices);
        TC_REQUIRE_PTR(out_cloth);
        tc::HostMesh m;
        m.positions.resize(vertex_count);
        for (uint32_t i = 0; i < vertex_count; ++i)
            m.positions[i] = vec3{positions_xyz[3 * i], positions_xyz[3 * i + 1], positions_xyz[3 * i + 2]};
        m.uvs.assign(vertex_count, vec2{0.0f, 0.0f});
        if (uvs_or_null)
            for (uint32_t i = 0; i < vertex_count; ++i) m.uvs[i] = vec2{uvs_or_null[2 * i], uvs_or_null[2 * i + 1]};
        m.faces.assign(indices, indices + index_count);
        return make_cloth(ctx, cobj, desc, m, out_cloth);
    });
}

TC_API void tc_cloth_destroy(tc_cloth* cloth) {
    std::unique_ptr<ClothObj> obj = remove_cloth(cloth);
    if (!obj) return;
    if (ContextObj* c = find_context(obj->ctx)) {
        const auto it = std::find(c->cloths.begin(), c->cloths.end(), cloth);
        if (it != c->cloths.end()) c->cloths.erase(it);
    }
}

TC_API tc_status tc_cloth_set_desc(tc_cloth* cloth, const tc_cloth_desc* desc) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(desc);
        tc::SolverParams sp;
        tc::CutParams cp;
        if (tc_status s = params_from_desc(desc, sp, cp)) return s;
        co->impl->set_params(sp);
        co->impl->set_cut_params(cp);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_step(tc_cloth* cloth, float dt) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        if (tc_status s = check_dt(dt, current_function())) return s;
        co->last_step = TC_ERROR_INTERNAL;  // until it ends, so that a throw leaves no stale TC_OK
        const tc::Outcome o = tc::outcome_of([&] { co->impl->step(dt); });
        co->last_step = to_c(o.status);
        return o.status == tc::Status::ok ? TC_OK : error(to_c(o.status), o.message);
    });
}

namespace {

// Steps the listed cloths of one context together (Backend::step_cloths) and
// records each one's outcome; `order` names the order failures are counted
// in, for the message.
tc_status step_together(ContextObj* obj, const std::vector<ClothObj*>& cloths, float dt, const char* order) {
    if (cloths.empty()) return TC_OK;
    std::vector<tc::Cloth*> impls;
    impls.reserve(cloths.size());
    for (ClothObj* co : cloths) impls.push_back(co->impl.get());
    std::vector<tc::StepOutcome> out(impls.size());
    for (ClothObj* co : cloths) co->last_step = TC_ERROR_INTERNAL;  // until told, so that a throw leaves no stale TC_OK
    impls.front()->activate();
    obj->backend->step_cloths(impls.data(), uint32_t(impls.size()), dt, out.data());
    size_t failed = 0, first = 0;
    for (size_t i = 0; i < out.size(); ++i) {
        cloths[i]->last_step = to_c(out[i].status);
        if (out[i].status != tc::Status::ok && failed++ == 0) first = i;
    }
    if (failed == 0) return TC_OK;
    return error(to_c(out[first].status),
                 std::string(current_function()) + ": " + std::to_string(failed) + " of " +
                     std::to_string(out.size()) +
                     " cloths did not step (each is as it was before the call; the others stepped); the first, cloth " +
                     std::to_string(first) + " " + order + ": " + out[first].message);
}

}  // namespace

TC_API tc_status tc_context_step(tc_context* ctx, float dt) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CONTEXT(ctx, obj);
        if (tc_status s = check_dt(dt, current_function())) return s;
        std::vector<ClothObj*> cloths;
        cloths.reserve(obj->cloths.size());
        for (tc_cloth* h : obj->cloths)
            if (ClothObj* co = find_cloth(h)) cloths.push_back(co);
        return step_together(obj, cloths, dt, "in creation order");
    });
}

TC_API tc_status tc_context_step_cloths(tc_context* ctx, tc_cloth* const* cloths, uint32_t count, float dt) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CONTEXT(ctx, obj);
        if (count > 0) TC_REQUIRE_PTR(cloths);
        if (tc_status s = check_dt(dt, current_function())) return s;
        std::vector<ClothObj*> listed(count);
        for (uint32_t i = 0; i < count; ++i) {
            ClothObj* co = cloths[i] ? find_cloth(cloths[i]) : nullptr;
            if (!co)
                return error(cloths[i] ? TC_ERROR_INVALID_HANDLE : TC_ERROR_NULL_POINTER,
                             std::string(current_function()) + ": cloths[" + std::to_string(i) + "] is " +
                                 (cloths[i] ? "not live (destroyed or never made)" : "NULL") + "; nothing stepped");
            if (co->ctx != ctx)
                return error(TC_ERROR_INVALID_HANDLE,
                             std::string(current_function()) + ": cloths[" + std::to_string(i) + "] is a cloth of another context; nothing stepped");
            listed[i] = co;
        }
        // a cloth listed twice would step twice in one batch: refused
        std::vector<std::pair<ClothObj*, uint32_t>> sorted(count);
        for (uint32_t i = 0; i < count; ++i) sorted[i] = {listed[i], i};
        std::sort(sorted.begin(), sorted.end());
        for (uint32_t i = 1; i < count; ++i)
            if (sorted[i].first == sorted[i - 1].first)
                return error(TC_ERROR_INVALID_ARGUMENT, std::string(current_function()) + ": cloths[" + std::to_string(sorted[i - 1].second) +
                                                            "] and cloths[" + std::to_string(sorted[i].second) +
                                                            "] are the same cloth; nothing stepped");
        return step_together(obj, listed, dt, "in the list");
    });
}

TC_API tc_status tc_cloth_last_step_status(const tc_cloth* cloth, tc_status* out_status) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(out_status);
        *out_status = co->last_step;
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_pin(tc_cloth* cloth, uint32_t vertex, const float target_xyz[3]) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(target_xyz);
        if (tc_status s = check_vertex(co, vertex, current_function())) return s;
        if (!finite3(target_xyz)) return error(TC_ERROR_NON_FINITE, "tc_cloth_pin: target is not finite");
        co->impl->pin(vertex, vec3{target_xyz[0], target_xyz[1], target_xyz[2]});
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_set_pins(tc_cloth* cloth, const uint32_t* vertices, const float* targets_xyz,
                                   uint32_t count) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        if (count == 0) return TC_OK;
        TC_REQUIRE_PTR(vertices);
        TC_REQUIRE_PTR(targets_xyz);
        const uint32_t n = co->impl->vertex_count();
        std::vector<uint8_t> seen(n, 0);
        std::vector<vec3> targets(count);
        for (uint32_t k = 0; k < count; ++k) {
            const uint32_t v = vertices[k];
            if (v >= n)
                return error(TC_ERROR_OUT_OF_RANGE, "tc_cloth_set_pins: vertices[" + std::to_string(k) + "] = " +
                                                        std::to_string(v) + " is past the vertex count " +
                                                        std::to_string(n) + "; nothing was pinned");
            if (seen[v])
                return error(TC_ERROR_INVALID_ARGUMENT, "tc_cloth_set_pins: vertex " + std::to_string(v) +
                                                            " is listed twice; nothing was pinned");
            seen[v] = 1;
            if (!finite3(targets_xyz + 3 * size_t(k)))
                return error(TC_ERROR_NON_FINITE, "tc_cloth_set_pins: target " + std::to_string(k) +
                                                      " is not finite; nothing was pinned");
            targets[k] = vec3{targets_xyz[3 * k], targets_xyz[3 * k + 1], targets_xyz[3 * k + 2]};
        }
        co->impl->set_pins(vertices, targets.data(), count);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_unpin(tc_cloth* cloth, uint32_t vertex) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        if (tc_status s = check_vertex(co, vertex, current_function())) return s;
        co->impl->unpin(vertex);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_pull(tc_cloth* cloth, uint32_t vertex, const float force_xyz[3]) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(force_xyz);
        if (tc_status s = check_vertex(co, vertex, current_function())) return s;
        if (!finite3(force_xyz)) return error(TC_ERROR_NON_FINITE, "tc_cloth_pull: force is not finite");
        co->impl->pull(vertex, vec3{force_xyz[0], force_xyz[1], force_xyz[2]});
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_set_spheres(tc_cloth* cloth, const float* spheres_xyzr, uint32_t count) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        if (count > tc::kMaxSpheres)
            return error(TC_ERROR_INVALID_ARGUMENT, "tc_cloth_set_spheres: at most 64 spheres");
        if (count) TC_REQUIRE_PTR(spheres_xyzr);
        std::vector<tc::Sphere> s(count);
        for (uint32_t i = 0; i < count; ++i) {
            const float* q = spheres_xyzr + 4 * i;
            if (!finite3(q) || !std::isfinite(q[3]))
                return error(TC_ERROR_NON_FINITE, "tc_cloth_set_spheres: sphere " + std::to_string(i) + " is not finite");
            if (!(q[3] > 0))
                return error(TC_ERROR_INVALID_ARGUMENT,
                             "tc_cloth_set_spheres: sphere " + std::to_string(i) + " needs a radius > 0");
            s[i] = tc::Sphere{vec3{q[0], q[1], q[2]}, q[3]};
        }
        co->impl->set_spheres(s);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_counts(const tc_cloth* cloth, uint32_t* out_vertex_count, uint32_t* out_index_count) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        if (!out_vertex_count && !out_index_count)
            return error(TC_ERROR_NULL_POINTER, "tc_cloth_counts: both outputs are NULL");
        if (out_vertex_count) *out_vertex_count = co->impl->vertex_count();
        if (out_index_count) *out_index_count = 3 * co->impl->face_count();
        return TC_OK;
    });
}

#define TC_READ_VERTEX_BUFFER(fn, T, method)                                                            \
    TC_API tc_status fn(const tc_cloth* cloth, float* out, uint32_t capacity_vertices) {               \
        return guarded(__func__, [&]() -> tc_status {                                                             \
            TC_REQUIRE_CLOTH(cloth, co);                                                                    \
            TC_REQUIRE_PTR(out);                                                                        \
            if (tc_status s = check_capacity(capacity_vertices, co->impl->vertex_count(), #fn, "vertices")) \
                return s;                                                                               \
            co->impl->method(reinterpret_cast<T*>(out));                                             \
            return TC_OK;                                                                               \
        });                                                                                             \
    }

TC_READ_VERTEX_BUFFER(tc_cloth_read_positions, vec3, read_positions)
TC_READ_VERTEX_BUFFER(tc_cloth_read_rest_positions, vec3, read_rest_positions)
TC_READ_VERTEX_BUFFER(tc_cloth_read_velocities, vec3, read_velocities)
TC_READ_VERTEX_BUFFER(tc_cloth_read_normals, vec3, read_normals)
TC_READ_VERTEX_BUFFER(tc_cloth_read_uvs, vec2, read_uvs)

TC_API void tc_mesh_buffers_init(tc_mesh_buffers* b, uint32_t struct_size) {
    write_struct_prefix(b, tc_mesh_buffers{}, struct_size);
}

TC_API tc_status tc_cloth_read_mesh(const tc_cloth* cloth, const tc_mesh_buffers* buffers, uint32_t* out_vertex_count,
                                    uint32_t* out_index_count, uint32_t* out_topology_version) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(buffers);
        // the struct as 1.4 made it; a later one may grow past it
        constexpr uint32_t kSize14 = uint32_t(offsetof(tc_mesh_buffers, indices) + sizeof(uint32_t*));
        if (tc_status s = check_struct_size(buffers->struct_size, kSize14, "tc_cloth_read_mesh", "tc_mesh_buffers",
                                            "1.4", "fill it with tc_mesh_buffers_init first"))
            return s;
        const tc_mesh_buffers b = read_struct_prefix(buffers);
        const uint32_t nv = co->impl->vertex_count(), ni = 3 * co->impl->face_count();
        if (out_vertex_count) *out_vertex_count = nv;
        if (out_index_count) *out_index_count = ni;
        if (out_topology_version) *out_topology_version = co->impl->topology_changes();
        const bool vertex_buffers = b.positions_xyz || b.normals_xyz || b.uvs;
        if (vertex_buffers)
            if (tc_status s = check_capacity(b.vertex_capacity, nv, "tc_cloth_read_mesh", "vertices")) return s;
        if (b.indices)
            if (tc_status s = check_capacity(b.index_capacity, ni, "tc_cloth_read_mesh", "indices")) return s;
        co->impl->read_mesh(reinterpret_cast<vec3*>(b.positions_xyz), reinterpret_cast<vec3*>(b.normals_xyz),
                            reinterpret_cast<vec2*>(b.uvs), b.indices);
        return TC_OK;
    });
}

TC_API void tc_mapped_buffers_init(tc_mapped_buffers* b, uint32_t struct_size) {
    tc_mapped_buffers full{};
    full.cuda_device = -1;
    write_struct_prefix(b, full, struct_size);
}

TC_API tc_status tc_cloth_map_buffers(tc_cloth* cloth, tc_mapped_buffers* out) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(out);
        // the struct as 1.5 made it: a later, bigger one still takes the old hosts' size
        constexpr uint32_t kSize15 = uint32_t(offsetof(tc_mapped_buffers, topology_version) + sizeof(uint32_t));
        if (tc_status s = check_struct_size(out->struct_size, kSize15, "tc_cloth_map_buffers", "tc_mapped_buffers",
                                            "1.5", "fill it with tc_mapped_buffers_init first"))
            return s;
        const tc::MappedBuffers m = co->impl->map_buffers();
        tc_mapped_buffers b{};
        b.memory = m.device ? TC_MEMORY_CUDA_DEVICE : TC_MEMORY_HOST;
        b.vertex_count = m.vertex_count;
        b.index_count = 3 * m.face_count;
        b.positions_xyz = reinterpret_cast<const float*>(m.positions);
        b.normals_xyz = reinterpret_cast<const float*>(m.normals);
        b.indices = m.indices;
        b.cuda_stream = m.stream;
        b.cuda_device = m.device ? m.device_ordinal : -1;
        b.topology_version = co->impl->topology_changes();
        write_struct_out(out, b);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_topology_version(const tc_cloth* cloth, uint32_t* out_version) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(out_version);
        *out_version = co->impl->topology_changes();
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_read_indices(const tc_cloth* cloth, uint32_t* out_indices, uint32_t capacity_indices) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(out_indices);
        if (tc_status s = check_capacity(capacity_indices, 3 * co->impl->face_count(), current_function(), "indices")) return s;
        co->impl->read_indices(out_indices);
        return TC_OK;
    });
}

}  // extern "C"
