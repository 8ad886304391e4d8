// tearcloth_py.cpp - the `tearcloth` Python module: a thin pybind11 layer over
// the public C API (tearcloth.h) and nothing else, so that Python exercises the
// same ABI that game engines call.
//
// Lifetime model
// - Context owns a tc_context*; Cloth owns a tc_cloth* and holds a Python
//   reference to its Context, so a context is never destroyed (by the garbage
//   collector) while one of its cloths is alive.
// - close() on either is explicit and idempotent. Closing a Context destroys
//   every cloth still alive in it (tc_context_destroy does); the binding marks
//   those Cloth wrappers closed first, so they never hand a stale pointer to
//   the library (whose allocator could have reused the address for a new
//   cloth). Using a closed object raises tearcloth.Error with status
//   TC_ERROR_INVALID_HANDLE, the status the C API gives for a dead handle.
//
// Threading: the C API wants one thread at a time per context. The binding
// serialises all calls on a context (and its cloths) with a per-context mutex
// and releases the GIL during step() and the cuts, so that other Python
// threads (and other contexts) keep running.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tearcloth.h"

namespace py = pybind11;

#include "py_desc.h"

namespace {

using namespace tcpy;

// ------------------------------------------------------------------ objects

const char* backend_name(tc_backend backend) {
    switch (backend) {
        case TC_BACKEND_CPU: return "cpu";
        case TC_BACKEND_CUDA: return "cuda";
        case TC_BACKEND_AUTO: return "auto";
        default: return "unknown";
    }
}

tc_backend parse_backend(const py::object& backend) {
    if (py::isinstance<py::str>(backend)) {
        std::string name = backend.cast<std::string>();
        std::transform(name.begin(), name.end(), name.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
        if (name == "auto") return TC_BACKEND_AUTO;
        if (name == "cpu") return TC_BACKEND_CPU;
        if (name == "cuda" || name == "gpu") return TC_BACKEND_CUDA;
        throw py::value_error("backend must be 'auto', 'cpu' or 'cuda', got '" + name + "'");
    }
    // a BACKEND_* constant: the C API checks the value
    if (PyLong_Check(backend.ptr())) return static_cast<tc_backend>(backend.cast<int32_t>());
    throw py::type_error("backend must be a string ('auto', 'cpu', 'cuda') or a BACKEND_* constant");
}

class Cloth;

class Context {
public:
    Context(const py::object& backend, int64_t threads, int32_t device) {
        if (threads < 0 || threads > std::numeric_limits<uint32_t>::max())
            throw py::value_error("threads must be >= 0 (0 = all hardware threads)");
        tc_context_desc context_desc;
        tc_context_desc_default(&context_desc);
        context_desc.backend = parse_backend(backend);
        context_desc.cpu_thread_count = static_cast<uint32_t>(threads);
        context_desc.cuda_device = device;
        tc_context* created = nullptr;
        check(tc_context_create(&context_desc, &created));
        h_ = created;
    }
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;
    ~Context() { close(); }

    void close();
    bool closed() const { return h_ == nullptr; }

    tc_context* handle() const {
        if (!h_) throw_closed("context");
        return h_;
    }
    std::mutex& mutex() { return mu_; }

    std::string backend() {
        std::lock_guard<std::mutex> lock(mu_);
        tc_backend in_use = TC_BACKEND_AUTO;
        check(tc_context_backend(handle(), &in_use));
        return backend_name(in_use);
    }
    std::string device_name() {
        std::lock_guard<std::mutex> lock(mu_);
        std::vector<char> name(256);
        for (;;) {
            const tc_status status = tc_context_device_name(handle(), name.data(), static_cast<uint32_t>(name.size()));
            if (status == TC_ERROR_CAPACITY_TOO_SMALL && name.size() < (1u << 20)) {
                name.resize(name.size() * 4);
                continue;
            }
            check(status);
            return std::string(name.data());
        }
    }

    void attach(Cloth* cloth) { cloths_.push_back(cloth); }
    void detach(Cloth* cloth) { cloths_.erase(std::remove(cloths_.begin(), cloths_.end(), cloth), cloths_.end()); }

private:
    tc_context* h_ = nullptr;
    std::mutex mu_;
    std::vector<Cloth*> cloths_;  // wrappers of cloths alive in this context
};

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

void Context::close() {
    std::lock_guard<std::mutex> lock(mu_);
    if (!h_) return;
    for (Cloth* cloth : cloths_) cloth->invalidate();
    cloths_.clear();
    tc_context_destroy(h_);
    h_ = nullptr;
}

std::unique_ptr<Cloth> make_cloth(const py::object& ctx_obj, const tc_cloth_desc& cloth_desc,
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

std::unique_ptr<Cloth> create_grid(const py::object& ctx_obj, double width, double height, int64_t res_u,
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

std::unique_ptr<Cloth> create_mesh(const py::object& ctx_obj, const py::object& positions, const py::object& indices,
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

// ------------------------------------------------------------------ module

// tearcloth.Error(RuntimeError) with .status, .status_name, .message
void bind_error(py::module_& m) {
    py::dict error_namespace;
    error_namespace["__builtins__"] = py::module_::import("builtins");
    error_namespace["__name__"] = "tearcloth";
    py::exec(R"PY(
class Error(RuntimeError):
    """A tearcloth C API call failed.

    Attributes: status (int, a tc_status value), status_name (tc_status_string,
    e.g. "TC_ERROR_INVALID_ARGUMENT") and message (tc_last_error()).
    """
    def __init__(self, status, status_name, message):
        super().__init__(f"{status_name}: {message}" if message else status_name)
        self.status = status
        self.status_name = status_name
        self.message = message

    def __reduce__(self):
        return (type(self), (self.status, self.status_name, self.message))
)PY",
             error_namespace);
    py::object error_type = error_namespace["Error"];
    g_error_type = error_type.inc_ref().ptr();
    m.attr("Error") = error_type;
}

void bind_library_info(py::module_& m) {
    m.def(
        "version",
        []() {
            const uint32_t version = tc_version();
            return py::make_tuple((version >> 16) & 0xffff, (version >> 8) & 0xff, version & 0xff);
        },
        "The library's version as (major, minor, patch).");
    m.attr("HEADER_VERSION") = py::make_tuple(TC_VERSION_MAJOR, TC_VERSION_MINOR, TC_VERSION_PATCH);
    m.def(
        "status_string", [](int32_t status) { return std::string(tc_status_string(status)); }, py::arg("status"),
        "tc_status_string: the name of a status value.");
    m.def(
        "cloth_desc_defaults", []() { return desc_to_dict(default_cloth_desc()); },
        "The default tc_cloth_desc as a dict of field name to value.");
}

void bind_constants(py::module_& m) {
    m.attr("BACKEND_AUTO") = static_cast<int>(TC_BACKEND_AUTO);
    m.attr("BACKEND_CPU") = static_cast<int>(TC_BACKEND_CPU);
    m.attr("BACKEND_CUDA") = static_cast<int>(TC_BACKEND_CUDA);
#define TC_STATUS_CONST(name) m.attr(#name) = static_cast<int>(TC_##name)
    TC_STATUS_CONST(OK);
    TC_STATUS_CONST(ERROR_NULL_POINTER);
    TC_STATUS_CONST(ERROR_INVALID_HANDLE);
    TC_STATUS_CONST(ERROR_INVALID_ARGUMENT);
    TC_STATUS_CONST(ERROR_NON_FINITE);
    TC_STATUS_CONST(ERROR_OUT_OF_RANGE);
    TC_STATUS_CONST(ERROR_CAPACITY_TOO_SMALL);
    TC_STATUS_CONST(ERROR_STRUCT_SIZE);
    TC_STATUS_CONST(ERROR_INVALID_MESH);
    TC_STATUS_CONST(ERROR_DEGENERATE_TRIANGLE);
    TC_STATUS_CONST(ERROR_NON_MANIFOLD);
    TC_STATUS_CONST(ERROR_BACKEND_UNAVAILABLE);
    TC_STATUS_CONST(ERROR_OUT_OF_MEMORY);
    TC_STATUS_CONST(ERROR_DIVERGED);
    TC_STATUS_CONST(ERROR_DEVICE);
    TC_STATUS_CONST(ERROR_INTERNAL);
    TC_STATUS_CONST(ERROR_BUDGET);
#undef TC_STATUS_CONST
}

// Calls tc_cloth_step on an arbitrary handle value, to check the C API's
// promise that a handle that is not live is answered with
// TC_ERROR_INVALID_HANDLE and never dereferenced. Not for normal use.
void bind_test_hooks(py::module_& m) {
    m.def(
        "_raw_step",
        [](uintptr_t handle, double dt) { check(tc_cloth_step(reinterpret_cast<tc_cloth*>(handle), float(dt))); },
        py::arg("handle"), py::arg("dt"));
}

void bind_context(py::module_& m) {
    py::class_<Context>(m, "Context",
                        "A simulation context on one backend. Cloths made from it hold a reference to it.\n"
                        "close() destroys the context and every cloth still alive in it.")
        .def(py::init<const py::object&, int64_t, int32_t>(), py::arg("backend") = "auto", py::arg("threads") = 0,
             py::arg("device") = 0,
             "backend: 'auto' | 'cpu' | 'cuda' (or a BACKEND_* constant); threads: CPU worker threads, 0 = all; "
             "device: CUDA device ordinal.")
        .def_property_readonly("backend", &Context::backend, "The backend in use: 'cpu' or 'cuda'.")
        .def_property_readonly("device_name", &Context::device_name)
        .def_property_readonly("closed", &Context::closed)
        .def("close", &Context::close)
        .def("__enter__", [](py::object self) { return self; })
        .def("__exit__", [](Context& self, py::args) { self.close(); })
        .def(
            "create_grid",
            [](py::object self, double width, double height, int64_t res_u, int64_t res_v, py::object origin,
               py::object axis_u, py::object axis_v, py::kwargs kw) {
                return create_grid(self, width, height, res_u, res_v, origin, axis_u, axis_v, kw);
            },
            py::arg("width") = 1.0, py::arg("height") = 1.0, py::arg("res_u") = 32, py::arg("res_v") = 32,
            py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0), py::arg("axis_u") = py::make_tuple(1.0, 0.0, 0.0),
            py::arg("axis_v") = py::make_tuple(0.0, 1.0, 0.0),
            "A res_u x res_v grid cloth (tc_cloth_create_grid). Further keywords are tc_cloth_desc fields.")
        .def(
            "create_mesh",
            [](py::object self, py::object positions, py::object indices, py::object uvs, py::kwargs kw) {
                return create_mesh(self, positions, indices, uvs, kw);
            },
            py::arg("positions"), py::arg("indices"), py::arg("uvs") = py::none(),
            "A cloth from a triangle mesh: positions (V,3), indices (F,3), uvs (V,2) or None. Further keywords "
            "are tc_cloth_desc fields.")
        .def("__repr__", [](Context& self) {
            if (self.closed()) return std::string("<tearcloth.Context closed>");
            return "<tearcloth.Context backend='" + self.backend() + "' device='" + self.device_name() + "'>";
        });
}

using ClothClass = py::class_<Cloth>;

void bind_cloth_lifetime(ClothClass& cloth_class) {
    cloth_class.def_property_readonly("context", &Cloth::context)
        .def_property_readonly("closed", &Cloth::closed)
        .def("close", &Cloth::close)
        .def("__enter__", [](py::object self) { return self; })
        .def("__exit__", [](Cloth& self, py::args) { self.close(); });
}

// What the simulation is given: the step, pins, forces, colliders, heat and
// the desc.
void bind_cloth_inputs(ClothClass& cloth_class) {
    cloth_class.def("step", &Cloth::step, py::arg("dt"), "Advances by dt seconds (0 < dt <= 1).")
        .def("pin", &Cloth::pin, py::arg("vertex"), py::arg("target") = py::none(),
             "Pins a vertex at target (x, y, z); None pins it where it is now.")
        .def("set_pins", &Cloth::set_pins, py::arg("vertices"), py::arg("targets"),
             "Pins (or moves) many vertices at once: vertices (N,) distinct, targets (N,3). All or nothing.")
        .def("unpin", &Cloth::unpin, py::arg("vertex"))
        .def("pull", &Cloth::pull, py::arg("vertex"), py::arg("force"),
             "Holds an external force (N) on a vertex until changed; zero releases.")
        .def("set_spheres", &Cloth::set_spheres, py::arg("spheres"),
             "Sphere colliders (N,4) rows (cx, cy, cz, r); None or empty removes all.")
        .def("set_heat_sources", &Cloth::set_heat_sources, py::arg("sources"),
             "Heat sources (N,5) rows (cx, cy, cz, radius, rate in degrees/s); None or empty removes all. "
             "Turns heat on: steps then diffuse, shrink and melt (melting removes vertices).")
        .def("set_temperatures", &Cloth::set_temperatures, py::arg("temperatures"),
             "Sets one temperature per vertex and turns heat on.")
        .def("temperatures", &Cloth::temperatures, "Per-vertex temperatures, shape (V,).")
        .def("set_desc", &Cloth::set_desc,
             "Changes tc_cloth_desc fields by keyword; the others keep their current values.")
        .def_property_readonly("desc", &Cloth::desc, "The current tc_cloth_desc as a dict.");
}

void bind_cloth_arrays(ClothClass& cloth_class) {
    cloth_class.def_property_readonly("counts", &Cloth::counts, "(vertex_count, index_count)")
        .def_property_readonly("vertex_count", [](Cloth& cloth) { return cloth.counts().first; })
        .def_property_readonly("face_count", [](Cloth& cloth) { return cloth.counts().second / 3; })
        .def_property_readonly(
            "positions", [](Cloth& cloth) { return cloth.read_vertices(tc_cloth_read_positions, 3); },
            "(V,3) float32")
        .def_property_readonly(
            "rest_positions", [](Cloth& cloth) { return cloth.read_vertices(tc_cloth_read_rest_positions, 3); },
            "(V,3) float32")
        .def_property_readonly(
            "velocities", [](Cloth& cloth) { return cloth.read_vertices(tc_cloth_read_velocities, 3); },
            "(V,3) float32")
        .def_property_readonly(
            "normals", [](Cloth& cloth) { return cloth.read_vertices(tc_cloth_read_normals, 3); },
            "(V,3) float32 unit area-weighted vertex normals")
        .def_property_readonly(
            "uvs", [](Cloth& cloth) { return cloth.read_vertices(tc_cloth_read_uvs, 2); }, "(V,2) float32")
        .def_property_readonly("indices", &Cloth::indices, "(F,3) uint32");
}

// The cuts and what changes with the topology: pieces, versions, events.
void bind_cloth_cuts_and_topology(ClothClass& cloth_class) {
    cloth_class
        .def(
            "cut",
            [](Cloth& cloth, py::object points, py::object blade) { return cloth.cut(points, blade, false); },
            py::arg("points"), py::arg("blade"),
            "Cuts the current (world) shape with the polyline points (N,3) swept by +/- blade (3,). Returns the "
            "number of faces cut.")
        .def(
            "cut_rest",
            [](Cloth& cloth, py::object points, py::object blade) { return cloth.cut(points, blade, true); },
            py::arg("points"), py::arg("blade"), "As cut(), against the rest (material) shape.")
        .def("cut_screen", &Cloth::cut_screen, py::arg("view_proj"), py::arg("points_ndc"),
             "Screen-space cut. view_proj: a numpy (4, 4) matrix in the math (row-major) convention, "
             "clip = view_proj @ (x, y, z, 1) -- it is transposed into the C API's column-major layout; or 16 "
             "numbers already column-major (OpenGL order). points_ndc: (N,2) in [-1, 1].")
        .def("piece_count", &Cloth::piece_count)
        .def("topology_version", &Cloth::topology_version,
             "Changes whenever a cut, tear or melt added or removed vertices or faces, and only then.")
        .def("mesh", &Cloth::mesh,
             "dict of positions (V,3), normals (V,3), uvs (V,2), indices (F,3) and topology_version, read in one call.")
        .def("events", &Cloth::events,
             "What happened since creation: dict of cuts, tears, melts, topology_changes, pieces, faces_cut.")
        .def("piece_ids", &Cloth::piece_ids, "(V,) uint32 connected-piece id per vertex.")
        .def("new_pieces", &Cloth::new_pieces,
             "(N,) uint32 ids (as piece_ids numbers them now) of the pieces that came off since the last call: "
             "of the parts of a split piece, the one with the most vertices stays the piece it was.");
}

void bind_cloth(py::module_& m) {
    ClothClass cloth_class(m, "Cloth", "A cloth in a Context (made by Context.create_grid / create_mesh).");
    bind_cloth_lifetime(cloth_class);
    bind_cloth_inputs(cloth_class);
    bind_cloth_arrays(cloth_class);
    bind_cloth_cuts_and_topology(cloth_class);
    cloth_class.def_property_readonly("_handle", &Cloth::raw_handle, "The raw tc_cloth* (0 once closed); for tests.")
        .def("__repr__", [](Cloth& self) {
            if (self.closed()) return std::string("<tearcloth.Cloth closed>");
            const auto counts = self.counts();
            return "<tearcloth.Cloth vertices=" + std::to_string(counts.first) +
                   " faces=" + std::to_string(counts.second / 3) + ">";
        });
}

}  // namespace

PYBIND11_MODULE(tearcloth, m) {
    m.doc() =
        "tearcloth: GPU/CPU cloth simulation with cutting and tearing (Python binding of the C API).\n\n"
        "Arrays in are converted to float32 (positions (N,3), uvs (N,2), spheres (N,4)) and uint32\n"
        "(indices (F,3)); arrays out are fresh numpy arrays. Failures raise tearcloth.Error.";
    bind_error(m);
    bind_library_info(m);
    bind_constants(m);
    bind_test_hooks(m);
    bind_context(m);
    bind_cloth(m);
}
