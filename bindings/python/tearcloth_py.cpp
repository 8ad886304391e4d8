// tearcloth_py.cpp - the `tearcloth` Python module: a thin pybind11 layer over
// the public C API (tearcloth.h) and nothing else, so that Python exercises the
// same ABI that game engines call. This file binds the module; the objects
// are py_context.h, py_cloth.h and py_create.h, the conversions py_arrays.h,
// py_desc.h and py_errors.h.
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

#include "py_cloth.h"
#include "py_context.h"
#include "py_create.h"
#include "py_desc.h"

namespace {

using namespace tcpy;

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
    m.def("mesh_reorder", &mesh_reorder, py::arg("positions"), py::arg("indices"), py::arg("uvs") = py::none(),
          "tc_mesh_reorder on copies: a mesh renumbered so that neighbours sit near each other in memory, for a "
          "faster step. Returns (positions, indices, uvs or None, new_index), new_index[i] the new index of old "
          "vertex i.");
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
        .def(
            "step",
            [](Context& self, double dt, const py::object& cloths) {
                if (cloths.is_none()) return self.step(dt, nullptr);
                std::vector<tc_cloth*> listed;
                for (const py::handle& item : cloths) listed.push_back(item.cast<Cloth&>().handle());
                self.step(dt, &listed);
            },
            py::arg("dt"), py::arg("cloths") = py::none(),
            "Steps every cloth of the context by dt seconds (tc_context_step), or only the cloths listed "
            "(an iterable of this context's Cloth objects, each once: tc_context_step_cloths), each as "
            "Cloth.step would. A cloth that fails is left as it was and the others step; the first "
            "failure is raised (see Cloth.last_step_status).")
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
        .def_property_readonly("last_step_status", &Cloth::last_step_status,
                               "How the last step (Cloth.step or Context.step) ended: a tc_status value, 0 = OK.")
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
        .def("map_buffers", &Cloth::map_buffers,
             "Where the render data lie in the backend's own memory: dict of memory ('host' or 'cuda'), "
             "vertex_count, index_count, positions_ptr, normals_ptr, indices_ptr (integers: float32 xyz, "
             "float32 xyz, uint32), cuda_stream, cuda_device, topology_version. Valid until the next call "
             "that changes the cloth; the memory is the library's.")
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
