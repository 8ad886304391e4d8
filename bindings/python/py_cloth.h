// py_cloth.h - tearcloth.Cloth: owns a tc_cloth, holds its Context alive, and
// turns every C API call into a method with numpy arrays in and out, under the
// context's mutex (the GIL released in step and the cuts).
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
#include "py_context.h"
#include "py_desc.h"
#include "py_errors.h"

namespace tcpy {

class Cloth {
public:
    // Takes ownership of cloth; ctx_obj is the Python Context (kept alive).
    Cloth(py::object ctx_obj, tc_cloth* cloth, const tc_cloth_desc& cloth_desc)
        : ctx_obj_(std::move(ctx_obj)), ctx_(ctx_obj_.cast<Context*>()), h_(cloth), desc_(cloth_desc) {
        ctx_->attach(this);
    }
    Cloth(const Cloth&) = delete;
    Cloth& operator=(const Cloth&) = delete;
    ~Cloth() { close(); }

    void close() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        if (!h_) return;
        tc_cloth_destroy(h_);
        h_ = nullptr;
        ctx_->detach(this);
    }
    // Called by Context::close (under the context's mutex): the library is
    // about to destroy the cloth with the context.
    void invalidate() { h_ = nullptr; }
    bool closed() const { return h_ == nullptr; }
    py::object context() const { return ctx_obj_; }
    uintptr_t raw_handle() const { return reinterpret_cast<uintptr_t>(h_); }

    tc_cloth* handle() const {
        if (!h_) throw_closed("cloth");
        return h_;
    }

    void step(double dt) {
        const float dt_f32 = static_cast<float>(dt);
        check(without_gil([&](tc_cloth* cloth) { return tc_cloth_step(cloth, dt_f32); }));
    }

    // tc_cloth_last_step_status
    int32_t last_step_status() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        tc_status s = TC_OK;
        check(tc_cloth_last_step_status(handle(), &s));
        return s;
    }

    void pin(int64_t vertex, const py::object& target) {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        tc_cloth* cloth = handle();
        const uint32_t index = vertex_index(vertex);
        std::array<float, 3> target_xyz;
        if (target.is_none()) {
            // at the vertex's current position
            const uint32_t vertex_count = counts_locked().first;
            if (index >= vertex_count)
                check(tc_cloth_pin(cloth, index, std::array<float, 3>{0, 0, 0}.data()));  // the library's error
            std::vector<float> positions(3 * size_t(vertex_count));
            check(tc_cloth_read_positions(cloth, positions.data(), vertex_count));
            target_xyz = {positions[3 * index], positions[3 * index + 1], positions[3 * index + 2]};
        } else {
            target_xyz = as_vec3(target, "target");
        }
        check(tc_cloth_pin(cloth, index, target_xyz.data()));
    }
    void unpin(int64_t vertex) {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        check(tc_cloth_unpin(handle(), vertex_index(vertex)));
    }
    void pull(int64_t vertex, const py::object& force) {
        const std::array<float, 3> force_xyz = as_vec3(force, "force");
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        check(tc_cloth_pull(handle(), vertex_index(vertex), force_xyz.data()));
    }
    void set_pins(const py::object& vertices, const py::object& targets) {
        py::ssize_t pin_count = 0;
        farray target_rows = as_rows(targets, 3, "targets", &pin_count);
        auto vertex_array = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(vertices);
        if (!vertex_array || vertex_array.ndim() != 1 || vertex_array.shape(0) != pin_count)
            throw py::value_error("vertices must be a 1-D integer array with one entry per target row");
        std::vector<uint32_t> vertex_indices(static_cast<size_t>(pin_count));
        for (py::ssize_t k = 0; k < pin_count; ++k) vertex_indices[size_t(k)] = vertex_index(vertex_array.at(k));
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        check(tc_cloth_set_pins(handle(), pin_count ? vertex_indices.data() : nullptr,
                                pin_count ? target_rows.data() : nullptr, as_u32_count(pin_count, "pin count")));
    }
    uint32_t topology_version() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        uint32_t version = 0;
        check(tc_cloth_topology_version(handle(), &version));
        return version;
    }
    // positions, normals, uvs and indices from one call (one wait on the GPU)
    py::dict mesh() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        const auto [vertex_count, index_count] = counts_locked();
        py::array_t<float> positions({py::ssize_t(vertex_count), py::ssize_t(3)}),
            normals({py::ssize_t(vertex_count), py::ssize_t(3)}), uvs({py::ssize_t(vertex_count), py::ssize_t(2)});
        py::array_t<uint32_t> triangles({py::ssize_t(index_count / 3), py::ssize_t(3)});
        tc_mesh_buffers buffers;
        tc_mesh_buffers_init(&buffers, sizeof buffers);
        buffers.vertex_capacity = vertex_count;
        buffers.index_capacity = index_count;
        buffers.positions_xyz = positions.mutable_data();
        buffers.normals_xyz = normals.mutable_data();
        buffers.uvs = uvs.mutable_data();
        buffers.indices = triangles.mutable_data();
        uint32_t version = 0;
        check(tc_cloth_read_mesh(handle(), &buffers, nullptr, nullptr, &version));
        py::dict result;
        result["positions"] = positions;
        result["normals"] = normals;
        result["uvs"] = uvs;
        result["indices"] = triangles;
        result["topology_version"] = version;
        return result;
    }
    // where the render data lie in the backend's memory (tc_cloth_map_buffers),
    // the pointers as integers (for CuPy's UnownedMemory, or ctypes)
    py::dict map_buffers() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        tc_mapped_buffers m;
        tc_mapped_buffers_init(&m, sizeof m);
        check(tc_cloth_map_buffers(handle(), &m));
        py::dict result;
        result["memory"] = m.memory == TC_MEMORY_CUDA_DEVICE ? "cuda" : "host";
        result["vertex_count"] = m.vertex_count;
        result["index_count"] = m.index_count;
        result["positions_ptr"] = reinterpret_cast<uintptr_t>(m.positions_xyz);
        result["normals_ptr"] = reinterpret_cast<uintptr_t>(m.normals_xyz);
        result["indices_ptr"] = reinterpret_cast<uintptr_t>(m.indices);
        result["cuda_stream"] = reinterpret_cast<uintptr_t>(m.cuda_stream);
        result["cuda_device"] = m.cuda_device;
        result["topology_version"] = m.topology_version;
        return result;
    }
    void set_spheres(const py::object& spheres) {
        farray rows;
        py::ssize_t count = 0;
        if (!spheres.is_none()) rows = as_rows(spheres, 4, "spheres", &count);
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        check(tc_cloth_set_spheres(handle(), count ? rows.data() : nullptr, as_u32_count(count, "sphere count")));
    }
    void set_heat_sources(const py::object& sources) {
        farray rows;
        py::ssize_t count = 0;
        if (!sources.is_none()) rows = as_rows(sources, 5, "sources", &count);
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        check(tc_cloth_set_heat_sources(handle(), count ? rows.data() : nullptr,
                                        as_u32_count(count, "heat source count")));
    }
    void set_temperatures(const py::object& values) {
        farray per_vertex = farray::ensure(values);
        if (!per_vertex || per_vertex.ndim() != 1) {
            PyErr_Clear();
            throw py::value_error("temperatures must be a 1-D array of one value per vertex");
        }
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        check(tc_cloth_set_temperatures(handle(), per_vertex.data(),
                                        as_u32_count(per_vertex.shape(0), "temperature count")));
    }
    py::array_t<float> temperatures() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        const uint32_t vertex_count = counts_locked().first;
        py::array_t<float> out(static_cast<py::ssize_t>(vertex_count));
        check(tc_cloth_read_temperatures(handle(), out.mutable_data(), vertex_count));
        return out;
    }
    void set_desc(const py::kwargs& kw) {
        tc_cloth_desc changed = desc_;
        apply_desc_kwargs(changed, kw);
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        check(tc_cloth_set_desc(handle(), &changed));
        desc_ = changed;  // only after the library took it
    }
    py::dict desc() const { return desc_to_dict(desc_); }

    std::pair<uint32_t, uint32_t> counts() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        return counts_locked();
    }

    using ReadF = tc_status (*)(const tc_cloth*, float*, uint32_t);
    py::array_t<float> read_vertices(ReadF fn, py::ssize_t cols) {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        const uint32_t vertex_count = counts_locked().first;
        py::array_t<float> out({static_cast<py::ssize_t>(vertex_count), cols});
        check(fn(handle(), out.mutable_data(), vertex_count));
        return out;
    }
    py::array_t<uint32_t> indices() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        const uint32_t index_count = counts_locked().second;
        py::array_t<uint32_t> out({static_cast<py::ssize_t>(index_count / 3), py::ssize_t(3)});
        check(tc_cloth_read_indices(handle(), out.mutable_data(), index_count));
        return out;
    }

    uint32_t cut(const py::object& points, const py::object& blade, bool rest) {
        py::ssize_t rows = 0;
        farray point_rows = as_rows(points, 3, "points", &rows);
        const std::array<float, 3> blade_xyz = as_vec3(blade, "blade");
        const uint32_t point_count = as_u32_count(rows, "point count");
        const float* points_xyz = point_rows.data();
        uint32_t faces_cut = 0;
        check(without_gil([&](tc_cloth* cloth) {
            return rest ? tc_cloth_cut_rest(cloth, points_xyz, point_count, blade_xyz.data(), &faces_cut)
                        : tc_cloth_cut(cloth, points_xyz, point_count, blade_xyz.data(), &faces_cut);
        }));
        return faces_cut;
    }

    uint32_t cut_screen(const py::object& view_proj, const py::object& points_ndc) {
        const std::array<float, 16> view_proj_cm = column_major(view_proj);
        py::ssize_t rows = 0;
        farray point_rows = as_rows(points_ndc, 2, "points_ndc", &rows);
        const uint32_t point_count = as_u32_count(rows, "point count");
        const float* points_xy = point_rows.data();
        uint32_t faces_cut = 0;
        check(without_gil([&](tc_cloth* cloth) {
            return tc_cloth_cut_screen(cloth, view_proj_cm.data(), points_xy, point_count, &faces_cut);
        }));
        return faces_cut;
    }

    py::dict events() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        tc_cloth_events counters{};
        counters.struct_size = sizeof counters;
        check(tc_cloth_read_events(handle(), &counters));
        py::dict result;
        result["cuts"] = counters.cuts;
        result["tears"] = counters.tears;
        result["melts"] = counters.melts;
        result["topology_changes"] = counters.topology_changes;
        result["pieces"] = counters.pieces;
        result["faces_cut"] = counters.faces_cut;
        return result;
    }

    uint32_t piece_count() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        uint32_t pieces = 0;
        check(tc_cloth_piece_count(handle(), &pieces));
        return pieces;
    }
    py::array_t<uint32_t> piece_ids() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        const uint32_t vertex_count = counts_locked().first;
        py::array_t<uint32_t> out(static_cast<py::ssize_t>(vertex_count));
        check(tc_cloth_read_piece_ids(handle(), out.mutable_data(), vertex_count));
        return out;
    }
    py::array_t<uint32_t> new_pieces() {
        std::lock_guard<std::mutex> lock(ctx_->mutex());
        uint32_t count = 0;
        check(tc_cloth_read_new_pieces(handle(), nullptr, 0, &count));
        py::array_t<uint32_t> out(static_cast<py::ssize_t>(count));
        check(tc_cloth_read_new_pieces(handle(), count ? out.mutable_data() : nullptr, count, &count));
        return out;
    }

    // view_proj as the camera matrix M of the math convention (clip = M @ [x,y,z,1],
    // M[row, col]), a numpy (4, 4); or 16 numbers already in the C API's
    // column-major (OpenGL) order.
    static std::array<float, 16> column_major(const py::object& obj) {
        farray matrix = farray::ensure(obj);
        if (!matrix) {
            PyErr_Clear();
            throw py::type_error("view_proj must be a (4, 4) array or 16 numbers");
        }
        std::array<float, 16> out{};
        const float* in = matrix.data();
        if (matrix.ndim() == 2 && matrix.shape(0) == 4 && matrix.shape(1) == 4) {
            for (int row = 0; row < 4; ++row)
                for (int col = 0; col < 4; ++col) out[4 * col + row] = in[4 * row + col];
        } else if (matrix.ndim() == 1 && matrix.shape(0) == 16) {
            std::copy(in, in + 16, out.begin());
        } else {
            throw py::value_error("view_proj must be a (4, 4) array or 16 numbers");
        }
        return out;
    }

private:
    // Runs f(handle) with the GIL released and the context's mutex held. The
    // mutex is taken and let go inside the GIL-free region: a thread waiting
    // for it while holding the GIL can then never deadlock against us. The
    // handle is read under the mutex, so a concurrent close() is seen.
    template <class F>
    tc_status without_gil(F&& f) {
        tc_status status = TC_OK;
        bool closed = false;
        {
            py::gil_scoped_release nogil;
            std::lock_guard<std::mutex> lock(ctx_->mutex());
            if (!h_)
                closed = true;
            else
                status = f(h_);
        }
        if (closed) throw_closed("cloth");
        return status;
    }

    std::pair<uint32_t, uint32_t> counts_locked() {
        uint32_t vertex_count = 0, index_count = 0;
        check(tc_cloth_counts(handle(), &vertex_count, &index_count));
        return {vertex_count, index_count};
    }
    static uint32_t vertex_index(int64_t vertex) {
        // Negative or huge indices are the library's TC_ERROR_OUT_OF_RANGE too.
        if (vertex < 0 || vertex > static_cast<int64_t>(std::numeric_limits<uint32_t>::max()))
            throw_status(TC_ERROR_OUT_OF_RANGE, "vertex " + std::to_string(vertex) + " is not a vertex index");
        return static_cast<uint32_t>(vertex);
    }

    py::object ctx_obj_;
    Context* ctx_;
    tc_cloth* h_;
    tc_cloth_desc desc_;
};

inline void Context::close() {
    std::lock_guard<std::mutex> lock(mu_);
    if (!h_) return;
    for (Cloth* cloth : cloths_) cloth->invalidate();
    cloths_.clear();
    tc_context_destroy(h_);
    h_ = nullptr;
}

}  // namespace tcpy
