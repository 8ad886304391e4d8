// api_cut.cpp - cutting (world, rest and screen space) and piece queries.
#include <cmath>
#include <algorithm>
#include <cstring>

#include "api_guard.h"

using namespace tc::api;
using tc::vec2;
using tc::vec3;

namespace {

constexpr uint32_t kMaxKnifePoints = 1u << 16;

tc_status check_points(const float* pts, uint32_t count, uint32_t dims, const char* fn) {
    if (!pts) return error(TC_ERROR_NULL_POINTER, std::string(fn) + ": points is NULL");
    if (count < 2 || count > kMaxKnifePoints)
        return error(TC_ERROR_INVALID_ARGUMENT, std::string(fn) + ": point_count must lie in [2, 65536]");
    for (uint32_t i = 0; i < count * dims; ++i)
        if (!std::isfinite(pts[i]))
            return error(TC_ERROR_NON_FINITE, std::string(fn) + ": point " + std::to_string(i / dims) + " is not finite");
    return TC_OK;
}

tc_status blade_cut(tc_cloth* cloth, const float* pts, uint32_t count, const float* blade, uint32_t* out,
                    bool rest, const char* fn) {
    TC_REQUIRE_CLOTH(cloth, co);
    if (tc_status s = check_points(pts, count, 3, fn)) return s;
    if (!blade) return error(TC_ERROR_NULL_POINTER, std::string(fn) + ": blade is NULL");
    if (!finite3(blade)) return error(TC_ERROR_NON_FINITE, std::string(fn) + ": blade is not finite");
    const vec3 b{blade[0], blade[1], blade[2]};
    if (!(tc::length(b) > 0)) return error(TC_ERROR_INVALID_ARGUMENT, std::string(fn) + ": blade has zero length");
    std::vector<vec3> p(count);
    for (uint32_t i = 0; i < count; ++i) p[i] = vec3{pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]};
    const uint32_t n = co->impl->cut(tc::knife_from_blade(p.data(), count, b), rest);
    if (out) *out = n;
    return TC_OK;
}

}  // namespace

extern "C" {

TC_API tc_status tc_cloth_cut(tc_cloth* cloth, const float* points_xyz, uint32_t point_count, const float blade_xyz[3],
                              uint32_t* out_faces_cut_or_null) {
    return guarded(__func__,
        [&] { return blade_cut(cloth, points_xyz, point_count, blade_xyz, out_faces_cut_or_null, false, current_function()); });
}

TC_API tc_status tc_cloth_cut_rest(tc_cloth* cloth, const float* points_xyz, uint32_t point_count,
                                   const float blade_xyz[3], uint32_t* out_faces_cut_or_null) {
    return guarded(__func__,
        [&] { return blade_cut(cloth, points_xyz, point_count, blade_xyz, out_faces_cut_or_null, true, current_function()); });
}

TC_API tc_status tc_cloth_cut_screen(tc_cloth* cloth, const float view_proj[16], const float* points_ndc,
                                     uint32_t point_count, uint32_t* out_faces_cut_or_null) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(view_proj);
        for (int i = 0; i < 16; ++i)
            if (!std::isfinite(view_proj[i])) return error(TC_ERROR_NON_FINITE, "tc_cloth_cut_screen: view_proj is not finite");
        if (tc_status s = check_points(points_ndc, point_count, 2, current_function())) return s;
        std::vector<vec2> p(point_count);
        for (uint32_t i = 0; i < point_count; ++i) p[i] = vec2{points_ndc[2 * i], points_ndc[2 * i + 1]};
        tc::Knife k;
        if (!tc::knife_from_screen(view_proj, p.data(), point_count, k))
            return error(TC_ERROR_INVALID_ARGUMENT,
                         "tc_cloth_cut_screen: view_proj is singular, or a point's camera ray has no point in front "
                         "of the camera");
        const uint32_t n = co->impl->cut(k, false);
        if (out_faces_cut_or_null) *out_faces_cut_or_null = n;
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_read_events(const tc_cloth* cloth, tc_cloth_events* out_events) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(out_events);
        // the struct as 1.3 made it: a later, bigger one still takes the old hosts' size
        constexpr uint32_t kSize13 = uint32_t(offsetof(tc_cloth_events, faces_cut) + sizeof(uint64_t));
        if (tc_status s = check_struct_size(out_events->struct_size, kSize13, "tc_cloth_read_events",
                                            "tc_cloth_events", "1.3"))
            return s;
        tc_cloth_events e{};
        e.cuts = co->impl->cuts();
        e.tears = co->impl->tears();
        e.melts = co->impl->melts();
        e.topology_changes = co->impl->topology_changes();
        e.pieces = co->impl->pieces(nullptr);
        e.faces_cut = co->impl->faces_cut_total();
        write_struct_out(out_events, e);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_piece_count(const tc_cloth* cloth, uint32_t* out_pieces) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(out_pieces);
        *out_pieces = co->impl->pieces(nullptr);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_read_piece_ids(const tc_cloth* cloth, uint32_t* out_ids, uint32_t capacity_vertices) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(out_ids);
        const uint32_t n = co->impl->vertex_count();
        if (capacity_vertices < n)
            return error(TC_ERROR_CAPACITY_TOO_SMALL, "tc_cloth_read_piece_ids: capacity " +
                                                          std::to_string(capacity_vertices) + " is less than the " +
                                                          std::to_string(n) + " vertices");
        co->impl->pieces(out_ids);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_read_new_pieces(tc_cloth* cloth, uint32_t* out_ids, uint32_t capacity, uint32_t* out_count) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(out_count);
        const std::vector<uint32_t> fresh = co->impl->new_pieces();
        const uint32_t n = uint32_t(fresh.size());
        if (!out_ids) {
            if (capacity != 0)
                return error(TC_ERROR_NULL_POINTER, "tc_cloth_read_new_pieces: out_ids is NULL with capacity " +
                                                        std::to_string(capacity));
            *out_count = n;
            return TC_OK;
        }
        if (capacity < n) {
            *out_count = n;
            return error(TC_ERROR_CAPACITY_TOO_SMALL, "tc_cloth_read_new_pieces: capacity " + std::to_string(capacity) +
                                                          " is less than the " + std::to_string(n) + " new pieces");
        }
        co->impl->mark_pieces();
        std::copy(fresh.begin(), fresh.end(), out_ids);
        *out_count = n;
        return TC_OK;
    });
}

}  // extern "C"
