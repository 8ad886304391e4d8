// py_arrays.h - numpy arrays in: shapes and dtypes checked, converted to what the C API takes.
#pragma once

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
#include "py_errors.h"

namespace py = pybind11;

namespace tcpy {


// A float32 C-contiguous copy (or view) of `obj`, checked to be (N, cols) or,
// for convenience, flat with a length that is a multiple of cols. Returns N.
inline farray as_rows(const py::handle& obj, py::ssize_t cols, const char* name, py::ssize_t* rows) {
    farray a = farray::ensure(obj);
    if (!a) {
        PyErr_Clear();
        throw py::type_error(std::string(name) + " must be convertible to a float32 array");
    }
    if (a.ndim() == 2 && a.shape(1) == cols) {
        *rows = a.shape(0);
    } else if (a.ndim() == 1 && a.shape(0) % cols == 0) {
        *rows = a.shape(0) / cols;
    } else {
        throw py::value_error(std::string(name) + " must have shape (N, " + std::to_string(cols) + ")");
    }
    return a;
}

inline std::array<float, 3> as_vec3(const py::handle& obj, const char* name) {
    py::ssize_t n = 0;
    farray a = as_rows(obj, 3, name, &n);
    if (n != 1 || a.size() != 3) throw py::value_error(std::string(name) + " must be 3 numbers (x, y, z)");
    const float* p = a.data();
    return {p[0], p[1], p[2]};
}

inline uint32_t as_u32_count(py::ssize_t n, const char* name) {
    if (n < 0 || static_cast<unsigned long long>(n) > std::numeric_limits<uint32_t>::max())
        throw py::value_error(std::string(name) + " is too large for the C API's 32-bit counts");
    return static_cast<uint32_t>(n);
}

// Indices: any integer array of shape (F, 3) (or flat), range-checked before
// the cast to uint32 so that -1 does not silently become 4294967295.
inline py::array_t<uint32_t, py::array::c_style> as_indices(const py::handle& obj) {
    py::module_ np = py::module_::import("numpy");
    py::array a = np.attr("asarray")(obj);
    const char kind = a.dtype().kind();
    if (a.size() == 0) a = np.attr("asarray")(obj, "uint32");
    else if (kind != 'i' && kind != 'u')
        throw py::type_error("indices must be an integer array, got dtype " + py::str(a.dtype()).cast<std::string>());
    if (a.size() > 0) {
        // min/max as Python ints: exact for every integer dtype
        const py::int_ lo = a.attr("min")().attr("item")(), hi = a.attr("max")().attr("item")();
        if (lo < py::int_(0) || hi > py::int_(std::numeric_limits<uint32_t>::max()))
            throw py::value_error("indices must lie in [0, 2^32)");
    }
    if (!(a.ndim() == 2 && a.shape(1) == 3) && a.ndim() != 1)
        throw py::value_error("indices must have shape (F, 3)");
    return py::array_t<uint32_t, py::array::c_style>(np.attr("ascontiguousarray")(a, "uint32"));
}


}  // namespace tcpy
