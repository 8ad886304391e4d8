// py_create.h - Context.grid and Context.mesh: a cloth made through the C API
// and wrapped, destroyed again if the wrapper cannot be made.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tearcloth.h"

#include "py_arrays.h"
#include "py_cloth.h"
#include "py_desc.h"

namespace tcpy {

inline std::unique_ptr<Cloth> make_cloth(const py::object& ctx_obj, const tc_cloth_desc& cloth_desc,
                                  const std::function<tc_status(tc_context*, tc_cloth**)>& create) {
    Context& ctx = ctx_obj.cast<Context&>();
    tc_cloth* cloth = nullptr;
    {
        std::lock_guard<std::mutex> lock(ctx.mutex());
        check(create(ctx.handle(), &cloth));
    }
    try {
        return std::make_unique<Cloth>(ctx_obj, cloth, cloth_desc);
    } catch (...) {
        tc_cloth_destroy(cloth);
        throw;
    }
}

inline std::unique_ptr<Cloth> create_grid(const py::object& ctx_obj, double width, double height, int64_t res_u,
                                   int64_t res_v, const py::object& origin, const py::object& axis_u,
                                   const py::object& axis_v, const py::kwargs& kw) {
    tc_grid_desc grid;
    tc_grid_desc_default(&grid);
    grid.width = static_cast<float>(width);
    grid.height = static_cast<float>(height);
    if (res_u < 0 || res_v < 0 || res_u > std::numeric_limits<uint32_t>::max() ||
        res_v > std::numeric_limits<uint32_t>::max())
        throw py::value_error("res_u and res_v must lie in [1, 2^32)");
    grid.res_u = static_cast<uint32_t>(res_u);
    grid.res_v = static_cast<uint32_t>(res_v);
    const auto origin_xyz = as_vec3(origin, "origin"), axis_u_xyz = as_vec3(axis_u, "axis_u"),
               axis_v_xyz = as_vec3(axis_v, "axis_v");
    std::copy(origin_xyz.begin(), origin_xyz.end(), grid.origin);
    std::copy(axis_u_xyz.begin(), axis_u_xyz.end(), grid.axis_u);
    std::copy(axis_v_xyz.begin(), axis_v_xyz.end(), grid.axis_v);
    tc_cloth_desc cloth_desc = default_cloth_desc();
    apply_desc_kwargs(cloth_desc, kw);
    return make_cloth(ctx_obj, cloth_desc, [&](tc_context* ctx, tc_cloth** out) {
        return tc_cloth_create_grid(ctx, &cloth_desc, &grid, out);
    });
}

inline std::unique_ptr<Cloth> create_mesh(const py::object& ctx_obj, const py::object& positions, const py::object& indices,
                                   const py::object& uvs, const py::kwargs& kw) {
    py::ssize_t vertex_rows = 0, uv_rows = 0;
    farray position_rows = as_rows(positions, 3, "positions", &vertex_rows);
    auto index_array = as_indices(indices);
    farray uv_array;
    if (!uvs.is_none()) {
        uv_array = as_rows(uvs, 2, "uvs", &uv_rows);
        if (uv_rows != vertex_rows) throw py::value_error("uvs must have one (u, v) pair per vertex");
    }
    tc_cloth_desc cloth_desc = default_cloth_desc();
    apply_desc_kwargs(cloth_desc, kw);
    const uint32_t vertex_count = as_u32_count(vertex_rows, "vertex count"),
                   index_count = as_u32_count(index_array.size(), "index count");
    // Never hand the library a NULL for an empty array: emptiness is its
    // TC_ERROR_INVALID_MESH to report.
    static const float kNoFloat[3] = {0, 0, 0};
    static const uint32_t kNoIndex[3] = {0, 0, 0};
    const float* positions_xyz = vertex_rows ? position_rows.data() : kNoFloat;
    const uint32_t* index_data = index_count ? index_array.data() : kNoIndex;
    const float* uvs_or_null = uvs.is_none() ? nullptr : (vertex_rows ? uv_array.data() : kNoFloat);
    return make_cloth(ctx_obj, cloth_desc, [&](tc_context* ctx, tc_cloth** out) {
        return tc_cloth_create_mesh(ctx, &cloth_desc, positions_xyz, vertex_count, index_data, index_count,
                                    uvs_or_null, out);
    });
}

// tc_mesh_reorder on copies: (positions (V, 3), indices (F, 3), uvs (V, 2) or
// None, new_index (V,)), new_index[i] the new index of old vertex i.
inline py::tuple mesh_reorder(const py::object& positions, const py::object& indices, const py::object& uvs) {
    py::ssize_t vertex_rows = 0, uv_rows = 0;
    const farray position_rows = as_rows(positions, 3, "positions", &vertex_rows);
    const auto index_array = as_indices(indices);
    const uint32_t vertex_count = as_u32_count(vertex_rows, "vertex count"),
                   index_count = as_u32_count(index_array.size(), "index count");
    py::array_t<float> pos_out({vertex_rows, py::ssize_t(3)});
    std::copy(position_rows.data(), position_rows.data() + 3 * vertex_rows, pos_out.mutable_data());
    auto idx_out = py::array_t<uint32_t>(py::ssize_t(index_count));
    std::copy(index_array.data(), index_array.data() + index_count, idx_out.mutable_data());
    py::object uv_result = py::none();
    float* uv_data = nullptr;
    if (!uvs.is_none()) {
        const farray uv_rows_in = as_rows(uvs, 2, "uvs", &uv_rows);
        if (uv_rows != vertex_rows) throw py::value_error("uvs must have one (u, v) pair per vertex");
        py::array_t<float> uv_out({vertex_rows, py::ssize_t(2)});
        std::copy(uv_rows_in.data(), uv_rows_in.data() + 2 * vertex_rows, uv_out.mutable_data());
        uv_data = uv_out.mutable_data();
        uv_result = uv_out;
    }
    py::array_t<uint32_t> new_index(vertex_rows);
    // never a NULL for an empty array: emptiness is the library's to report
    float no_float[3] = {0, 0, 0};
    uint32_t no_index[3] = {0, 0, 0}, no_map[1] = {0};
    check(tc_mesh_reorder(vertex_rows ? pos_out.mutable_data() : no_float, vertex_count,
                          index_count ? idx_out.mutable_data() : no_index, index_count, uv_data,
                          vertex_rows ? new_index.mutable_data() : no_map));
    return py::make_tuple(pos_out, idx_out.reshape({py::ssize_t(index_count / 3), py::ssize_t(3)}), uv_result,
                          new_index);
}

}  // namespace tcpy
