// py_errors.h - tearcloth.Error and the status checks of the Python module.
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

namespace py = pybind11;

namespace tcpy {


using farray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// tearcloth.Error, set at import; deliberately never released (a global
// py::object would be decref'd after the interpreter is gone).
inline PyObject* g_error_type = nullptr;

[[noreturn]] inline void throw_status(tc_status s, const std::string& message) {
    py::object type = py::reinterpret_borrow<py::object>(g_error_type);
    py::object err = type(static_cast<int>(s), std::string(tc_status_string(s)), message);
    PyErr_SetObject(g_error_type, err.ptr());
    throw py::error_already_set();
}

// Raises tearcloth.Error for a failing status, with this thread's tc_last_error().
inline void check(tc_status s) {
    if (s != TC_OK) throw_status(s, std::string(tc_last_error()));
}

[[noreturn]] inline void throw_closed(const char* what) {
    throw_status(TC_ERROR_INVALID_HANDLE, std::string("the ") + what + " was closed");
}


}  // namespace tcpy
