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

const char* backend_name(tc_backend b) {
    switch (b) {
        case TC_BACKEND_CPU: return "cpu";
        case TC_BACKEND_CUDA: return "cuda";
        case TC_BACKEND_AUTO: return "auto";
        default: return "unknown";
    }
}

tc_backend parse_backend(const py::object& b) {
    if (py::isinstance<py::str>(b)) {
        std::string s = b.cast<std::string>();
        std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (s == "auto") return TC_BACKEND_AUTO;
        if (s == "cpu") return TC_BACKEND_CPU;
        if (s == "cuda" || s == "gpu") return TC_BACKEND_CUDA;
        throw py::value_error("backend must be 'auto', 'cpu' or 'cuda', got '" + s + "'");
    }
    if (PyLong_Check(b.ptr())) return static_cast<tc_backend>(b.cast<int32_t>());  // the C API checks the value
    throw py::type_error("backend must be a string ('auto', 'cpu', 'cuda') or a BACKEND_* constant");
}

class Cloth;

class Context {
public:
    Context(const py::object& backend, int64_t threads, int32_t device) {
        if (threads < 0 || threads > std::numeric_limits<uint32_t>::max())
            throw py::value_error("threads must be >= 0 (0 = all hardware threads)");
        tc_context_desc d;
        tc_context_desc_default(&d);
        d.backend = parse_backend(backend);
        d.cpu_thread_count = static_cast<uint32_t>(threads);
        d.cuda_device = device;
        tc_context* h = nullptr;
        check(tc_context_create(&d, &h));
        h_ = h;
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
        std::lock_guard<std::mutex> l(mu_);
        tc_backend b = TC_BACKEND_AUTO;
        check(tc_context_backend(handle(), &b));
        return backend_name(b);
    }
    std::string device_name() {
        std::lock_guard<std::mutex> l(mu_);
        std::vector<char> buf(256);
        for (;;) {
            const tc_status s = tc_context_device_name(handle(), buf.data(), static_cast<uint32_t>(buf.size()));
            if (s == TC_ERROR_CAPACITY_TOO_SMALL && buf.size() < (1u << 20)) {
                buf.resize(buf.size() * 4);
                continue;
            }
            check(s);
            return std::string(buf.data());
        }
    }

    void attach(Cloth* c) { cloths_.push_back(c); }
    void detach(Cloth* c) { cloths_.erase(std::remove(cloths_.begin(), cloths_.end(), c), cloths_.end()); }

private:
    tc_context* h_ = nullptr;
    std::mutex mu_;
    std::vector<Cloth*> cloths_;  // wrappers of cloths alive in this context
};

class Cloth {
public:
    // Takes ownership of h; ctx_obj is the Python Context (kept alive).
    Cloth(py::object ctx_obj, tc_cloth* h, const tc_cloth_desc& d)
        : ctx_obj_(std::move(ctx_obj)), ctx_(ctx_obj_.cast<Context*>()), h_(h), desc_(d) {
        ctx_->attach(this);
    }
    Cloth(const Cloth&) = delete;
    Cloth& operator=(const Cloth&) = delete;
    ~Cloth() { close(); }

    void close() {
        std::lock_guard<std::mutex> l(ctx_->mutex());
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
        const float fdt = static_cast<float>(dt);
        check(without_gil([&](tc_cloth* h) { return tc_cloth_step(h, fdt); }));
    }

    void pin(int64_t v, const py::object& target) {
        std::lock_guard<std::mutex> l(ctx_->mutex());
        tc_cloth* h = handle();
        const uint32_t vi = vertex_index(v);
        std::array<float, 3> t;
        if (target.is_none()) {
            // at the vertex's current position
            const uint32_t n = counts_locked().first;
            if (vi >= n) check(tc_cloth_pin(h, vi, std::array<float, 3>{0, 0, 0}.data()));  // the library's error
            std::vector<float> x(3 * size_t(n));
            check(tc_cloth_read_positions(h, x.data(), n));
            t = {x[3 * vi], x[3 * vi + 1], x[3 * vi + 2]};
        } else {
            t = as_vec3(target, "target");
        }
        check(tc_cloth_pin(h, vi, t.data()));
    }
    void unpin(int64_t v) {
        std::lock_guard<std::mutex> l(ctx_->mutex());
        check(tc_cloth_unpin(handle(), vertex_index(v)));
    }
    void pull(int64_t v, const py::object& force) {
        const std::array<float, 3> f = as_vec3(force, "force");
        std::lock_guard<std::mutex> l(ctx_->mutex());
        check(tc_cloth_pull(handle(), vertex_index(v), f.data()));
    }
    void set_pins(const py::object& vertices, const py::object& targets) {
        py::ssize_t n = 0;
        farray t = as_rows(targets, 3, "targets", &n);
        auto v = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(vertices);
        if (!v || v.ndim() != 1 || v.shape(0) != n)
            throw py::value_error("vertices must be a 1-D integer array with one entry per target row");
        std::vector<uint32_t> vi(static_cast<size_t>(n));
        for (py::ssize_t k = 0; k < n; ++k) vi[size_t(k)] = vertex_index(v.at(k));
        std::lock_guard<std::mutex> l(ctx_->mutex());
        check(tc_cloth_set_pins(handle(), n ? vi.data() : nullptr, n ? t.data() : nullptr, as_u32_count(n, "pin count")));
    }
    uint32_t topology_version() {
        std::lock_guard<std::mutex> l(ctx_->mutex());
        uint32_t v = 0;
        check(tc_cloth_topology_version(handle(), &v));
        return v;
    }
    // positions, normals, uvs and indices from one call (one wait on the GPU)
    py::dict mesh() {
        std::lock_guard<std::mutex> l(ctx_->mutex());
        const auto [nv, ni] = counts_locked();
        py::array_t<float> x({py::ssize_t(nv), py::ssize_t(3)}), n({py::ssize_t(nv), py::ssize_t(3)}),
            uv({py::ssize_t(nv), py::ssize_t(2)});
        py::array_t<uint32_t> idx({py::ssize_t(ni / 3), py::ssize_t(3)});
        tc_mesh_buffers b;
        tc_mesh_buffers_init(&b, sizeof b);
        b.vertex_capacity = nv;
        b.index_capacity = ni;
        b.positions_xyz = x.mutable_data();
        b.normals_xyz = n.mutable_data();
        b.uvs = uv.mutable_data();
        b.indices = idx.mutable_data();
        uint32_t version = 0;
        check(tc_cloth_read_mesh(handle(), &b, nullptr, nullptr, &version));
        py::dict d;
        d["positions"] = x;
        d["normals"] = n;
        d["uvs"] = uv;
        d["indices"] = idx;
        d["topology_version"] = version;
        return d;
    }
    void set_spheres(const py::object& spheres) {
        farray a;
        py::ssize_t n = 0;
        if (!spheres.is_none()) a = as_rows(spheres, 4, "spheres", &n);
        std::lock_guard<std::mutex> l(ctx_->mutex());
        check(tc_cloth_set_spheres(handle(), n ? a.data() : nullptr, as_u32_count(n, "sphere count")));
    }
    void set_heat_sources(const py::object& sources) {
        farray a;
        py::ssize_t n = 0;
        if (!sources.is_none()) a = as_rows(sources, 5, "sources", &n);
        std::lock_guard<std::mutex> l(ctx_->mutex());
        check(tc_cloth_set_heat_sources(handle(), n ? a.data() : nullptr, as_u32_count(n, "heat source count")));
    }
    void set_temperatures(const py::object& values) {
        farray a = farray::ensure(values);
        if (!a || a.ndim() != 1) {
            PyErr_Clear();
            throw py::value_error("temperatures must be a 1-D array of one value per vertex");
        }
        std::lock_guard<std::mutex> l(ctx_->mutex());
        check(tc_cloth_set_temperatures(handle(), a.data(), as_u32_count(a.shape(0), "temperature count")));
    }
    py::array_t<float> temperatures() {
        std::lock_guard<std::mutex> l(ctx_->mutex());
        const uint32_t n = counts_locked().first;
        py::array_t<float> out(static_cast<py::ssize_t>(n));
        check(tc_cloth_read_temperatures(handle(), out.mutable_data(), n));
        return out;
    }
    void set_desc(const py::kwargs& kw) {
        tc_cloth_desc d = desc_;
        apply_desc_kwargs(d, kw);
        std::lock_guard<std::mutex> l(ctx_->mutex());
        check(tc_cloth_set_desc(handle(), &d));
        desc_ = d;  // only after the library took it
    }
    py::dict desc() const { return desc_to_dict(desc_); }

    std::pair<uint32_t, uint32_t> counts() {
        std::lock_guard<std::mutex> l(ctx_->mutex());
        return counts_locked();
    }

    using ReadF = tc_status (*)(const tc_cloth*, float*, uint32_t);
    py::array_t<float> read_vertices(ReadF fn, py::ssize_t cols) {
        std::lock_guard<std::mutex> l(ctx_->mutex());
        const uint32_t n = counts_locked().first;
        py::array_t<float> out({static_cast<py::ssize_t>(n), cols});
        check(fn(handle(), out.mutable_data(), n));
        return out;
    }
    py::array_t<uint32_t> indices() {
        std::lock_guard<std::mutex> l(ctx_->mutex());
        const uint32_t n = counts_locked().second;
        py::array_t<uint32_t> out({static_cast<py::ssize_t>(n / 3), py::ssize_t(3)});
        check(tc_cloth_read_indices(handle(), out.mutable_data(), n));
        return out;
    }

    uint32_t cut(const py::object& points, const py::object& blade, bool rest) {
        py::ssize_t n = 0;
        farray p = as_rows(points, 3, "points", &n);
        const std::array<float, 3> b = as_vec3(blade, "blade");
        const uint32_t count = as_u32_count(n, "point count");
        const float* pp = p.data();
        uint32_t faces = 0;
        check(without_gil([&](tc_cloth* h) {
            return rest ? tc_cloth_cut_rest(h, pp, count, b.data(), &faces)
                        : tc_cloth_cut(h, pp, count, b.data(), &faces);
        }));
        return faces;
    }

    uint32_t cut_screen(const py::object& view_proj, const py::object& points_ndc) {
        const std::array<float, 16> m = column_major(view_proj);
        py::ssize_t n = 0;
        farray p = as_rows(points_ndc, 2, "points_ndc", &n);
        const uint32_t count = as_u32_count(n, "point count");
        const float* pp = p.data();
        uint32_t faces = 0;
        check(without_gil([&](tc_cloth* h) { return tc_cloth_cut_screen(h, m.data(), pp, count, &faces); }));
        return faces;
    }

    py::dict events() {
        std::lock_guard<std::mutex> l(ctx_->mutex());
        tc_cloth_events e{};
        e.struct_size = sizeof e;
        check(tc_cloth_read_events(handle(), &e));
        py::dict d;
        d["cuts"] = e.cuts;
        d["tears"] = e.tears;
        d["melts"] = e.melts;
        d["topology_changes"] = e.topology_changes;
        d["pieces"] = e.pieces;
        d["faces_cut"] = e.faces_cut;
        return d;
    }

    uint32_t piece_count() {
        std::lock_guard<std::mutex> l(ctx_->mutex());
        uint32_t n = 0;
        check(tc_cloth_piece_count(handle(), &n));
        return n;
    }
    py::array_t<uint32_t> piece_ids() {
        std::lock_guard<std::mutex> l(ctx_->mutex());
        const uint32_t n = counts_locked().first;
        py::array_t<uint32_t> out(static_cast<py::ssize_t>(n));
        check(tc_cloth_read_piece_ids(handle(), out.mutable_data(), n));
        return out;
    }

    // view_proj as the camera matrix M of the math convention (clip = M @ [x,y,z,1],
    // M[row, col]), a numpy (4, 4); or 16 numbers already in the C API's
    // column-major (OpenGL) order.
    static std::array<float, 16> column_major(const py::object& obj) {
        farray a = farray::ensure(obj);
        if (!a) {
            PyErr_Clear();
            throw py::type_error("view_proj must be a (4, 4) array or 16 numbers");
        }
        std::array<float, 16> m{};
        const float* p = a.data();
        if (a.ndim() == 2 && a.shape(0) == 4 && a.shape(1) == 4) {
            for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c) m[4 * c + r] = p[4 * r + c];
        } else if (a.ndim() == 1 && a.shape(0) == 16) {
            std::copy(p, p + 16, m.begin());
        } else {
            throw py::value_error("view_proj must be a (4, 4) array or 16 numbers");
        }
        return m;
    }

private:
    // Runs f(handle) with the GIL released and the context's mutex held. The
    // mutex is taken and let go inside the GIL-free region: a thread waiting
    // for it while holding the GIL can then never deadlock against us. The
    // handle is read under the mutex, so a concurrent close() is seen.
    template <class F>
    tc_status without_gil(F&& f) {
        tc_status s = TC_OK;
        bool closed = false;
        {
            py::gil_scoped_release nogil;
            std::lock_guard<std::mutex> l(ctx_->mutex());
            if (!h_)
                closed = true;
            else
                s = f(h_);
        }
        if (closed) throw_closed("cloth");
        return s;
    }

    std::pair<uint32_t, uint32_t> counts_locked() {
        uint32_t v = 0, i = 0;
        check(tc_cloth_counts(handle(), &v, &i));
        return {v, i};
    }
    static uint32_t vertex_index(int64_t v) {
        // Negative or huge indices are the library's TC_ERROR_OUT_OF_RANGE too.
        if (v < 0 || v > static_cast<int64_t>(std::numeric_limits<uint32_t>::max()))
            throw_status(TC_ERROR_OUT_OF_RANGE, "vertex " + std::to_string(v) + " is not a vertex index");
        return static_cast<uint32_t>(v);
    }

    py::object ctx_obj_;
    Context* ctx_;
    tc_cloth* h_;
    tc_cloth_desc desc_;
};

void Context::close() {
    std::lock_guard<std::mutex> l(mu_);
    if (!h_) return;
    for (Cloth* c : cloths_) c->invalidate();
    cloths_.clear();
    tc_context_destroy(h_);
    h_ = nullptr;
}

std::unique_ptr<Cloth> make_cloth(const py::object& ctx_obj, const tc_cloth_desc& d,
                                  const std::function<tc_status(tc_context*, tc_cloth**)>& create) {
    Context& ctx = ctx_obj.cast<Context&>();
    tc_cloth* h = nullptr;
    {
        std::lock_guard<std::mutex> l(ctx.mutex());
        check(create(ctx.handle(), &h));
    }
    try {
        return std::make_unique<Cloth>(ctx_obj, h, d);
    } catch (...) {
        tc_cloth_destroy(h);
        throw;
    }
}

std::unique_ptr<Cloth> create_grid(const py::object& ctx_obj, double width, double height, int64_t res_u,
                                   int64_t res_v, const py::object& origin, const py::object& axis_u,
                                   const py::object& axis_v, const py::kwargs& kw) {
    tc_grid_desc g;
    tc_grid_desc_default(&g);
    g.width = static_cast<float>(width);
    g.height = static_cast<float>(height);
    if (res_u < 0 || res_v < 0 || res_u > std::numeric_limits<uint32_t>::max() ||
        res_v > std::numeric_limits<uint32_t>::max())
        throw py::value_error("res_u and res_v must lie in [1, 2^32)");
    g.res_u = static_cast<uint32_t>(res_u);
    g.res_v = static_cast<uint32_t>(res_v);
    const auto o = as_vec3(origin, "origin"), u = as_vec3(axis_u, "axis_u"), v = as_vec3(axis_v, "axis_v");
    std::copy(o.begin(), o.end(), g.origin);
    std::copy(u.begin(), u.end(), g.axis_u);
    std::copy(v.begin(), v.end(), g.axis_v);
    tc_cloth_desc d = default_cloth_desc();
    apply_desc_kwargs(d, kw);
    return make_cloth(ctx_obj, d, [&](tc_context* c, tc_cloth** out) { return tc_cloth_create_grid(c, &d, &g, out); });
}

std::unique_ptr<Cloth> create_mesh(const py::object& ctx_obj, const py::object& positions, const py::object& indices,
                                   const py::object& uvs, const py::kwargs& kw) {
    py::ssize_t nv = 0, nuv = 0;
    farray x = as_rows(positions, 3, "positions", &nv);
    auto idx = as_indices(indices);
    farray uv;
    if (!uvs.is_none()) {
        uv = as_rows(uvs, 2, "uvs", &nuv);
        if (nuv != nv) throw py::value_error("uvs must have one (u, v) pair per vertex");
    }
    tc_cloth_desc d = default_cloth_desc();
    apply_desc_kwargs(d, kw);
    const uint32_t vc = as_u32_count(nv, "vertex count"), ic = as_u32_count(idx.size(), "index count");
    // Never hand the library a NULL for an empty array: emptiness is its
    // TC_ERROR_INVALID_MESH to report.
    static const float kNoFloat[3] = {0, 0, 0};
    static const uint32_t kNoIndex[3] = {0, 0, 0};
    const float* xp = nv ? x.data() : kNoFloat;
    const uint32_t* ip = ic ? idx.data() : kNoIndex;
    const float* up = uvs.is_none() ? nullptr : (nv ? uv.data() : kNoFloat);
    return make_cloth(ctx_obj, d, [&](tc_context* c, tc_cloth** out) {
        return tc_cloth_create_mesh(c, &d, xp, vc, ip, ic, up, out);
    });
}

}  // namespace

PYBIND11_MODULE(tearcloth, m) {
    m.doc() =
        "tearcloth: GPU/CPU cloth simulation with cutting and tearing (Python binding of the C API).\n\n"
        "Arrays in are converted to float32 (positions (N,3), uvs (N,2), spheres (N,4)) and uint32\n"
        "(indices (F,3)); arrays out are fresh numpy arrays. Failures raise tearcloth.Error.";

    // tearcloth.Error(RuntimeError) with .status, .status_name, .message
    py::dict ns;
    ns["__builtins__"] = py::module_::import("builtins");
    ns["__name__"] = "tearcloth";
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
             ns);
    py::object error_type = ns["Error"];
    g_error_type = error_type.inc_ref().ptr();
    m.attr("Error") = error_type;

    m.def(
        "version",
        []() {
            const uint32_t v = tc_version();
            return py::make_tuple((v >> 16) & 0xffff, (v >> 8) & 0xff, v & 0xff);
        },
        "The library's version as (major, minor, patch).");
    m.attr("HEADER_VERSION") = py::make_tuple(TC_VERSION_MAJOR, TC_VERSION_MINOR, TC_VERSION_PATCH);
    m.def(
        "status_string", [](int32_t s) { return std::string(tc_status_string(s)); }, py::arg("status"),
        "tc_status_string: the name of a status value.");
    m.def(
        "cloth_desc_defaults", []() { return desc_to_dict(default_cloth_desc()); },
        "The default tc_cloth_desc as a dict of field name to value.");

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

    // Test hook: calls tc_cloth_step on an arbitrary handle value, to check
    // the C API's promise that a handle that is not live is answered with
    // TC_ERROR_INVALID_HANDLE and never dereferenced. Not for normal use.
    m.def(
        "_raw_step",
        [](uintptr_t handle, double dt) { check(tc_cloth_step(reinterpret_cast<tc_cloth*>(handle), float(dt))); },
        py::arg("handle"), py::arg("dt"));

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

    py::class_<Cloth>(m, "Cloth", "A cloth in a Context (made by Context.create_grid / create_mesh).")
        .def_property_readonly("context", &Cloth::context)
        .def_property_readonly("closed", &Cloth::closed)
        .def("close", &Cloth::close)
        .def("__enter__", [](py::object self) { return self; })
        .def("__exit__", [](Cloth& self, py::args) { self.close(); })
        .def("step", &Cloth::step, py::arg("dt"), "Advances by dt seconds (0 < dt <= 1).")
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
        .def_property_readonly("desc", &Cloth::desc, "The current tc_cloth_desc as a dict.")
        .def_property_readonly("counts", &Cloth::counts, "(vertex_count, index_count)")
        .def_property_readonly("vertex_count", [](Cloth& c) { return c.counts().first; })
        .def_property_readonly("face_count", [](Cloth& c) { return c.counts().second / 3; })
        .def_property_readonly(
            "positions", [](Cloth& c) { return c.read_vertices(tc_cloth_read_positions, 3); }, "(V,3) float32")
        .def_property_readonly(
            "rest_positions", [](Cloth& c) { return c.read_vertices(tc_cloth_read_rest_positions, 3); },
            "(V,3) float32")
        .def_property_readonly(
            "velocities", [](Cloth& c) { return c.read_vertices(tc_cloth_read_velocities, 3); }, "(V,3) float32")
        .def_property_readonly(
            "normals", [](Cloth& c) { return c.read_vertices(tc_cloth_read_normals, 3); },
            "(V,3) float32 unit area-weighted vertex normals")
        .def_property_readonly(
            "uvs", [](Cloth& c) { return c.read_vertices(tc_cloth_read_uvs, 2); }, "(V,2) float32")
        .def_property_readonly("indices", &Cloth::indices, "(F,3) uint32")
        .def(
            "cut", [](Cloth& c, py::object points, py::object blade) { return c.cut(points, blade, false); },
            py::arg("points"), py::arg("blade"),
            "Cuts the current (world) shape with the polyline points (N,3) swept by +/- blade (3,). Returns the "
            "number of faces cut.")
        .def(
            "cut_rest", [](Cloth& c, py::object points, py::object blade) { return c.cut(points, blade, true); },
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
        .def_property_readonly("_handle", &Cloth::raw_handle, "The raw tc_cloth* (0 once closed); for tests.")
        .def("__repr__", [](Cloth& self) {
            if (self.closed()) return std::string("<tearcloth.Cloth closed>");
            const auto n = self.counts();
            return "<tearcloth.Cloth vertices=" + std::to_string(n.first) + " faces=" + std::to_string(n.second / 3) +
                   ">";
        });
}
