// py_desc.h - tc_cloth_desc fields by name, for keyword arguments and desc dictionaries.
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
#include "cloth_desc_fields.h"
#include "py_arrays.h"
#include "tearcloth.h"

namespace py = pybind11;

namespace tcpy {


enum class FieldKind { F32, U32, VEC3 };
struct Field {
    const char* name;
    FieldKind kind;
    size_t offset;
};

// the fields and their kinds come from the C layer's one table of them
#define TC_PY_FIELD(kind, field, native, rule, says) Field{#field, FieldKind::kind, offsetof(tc_cloth_desc, field)},
inline const Field kClothFields[] = {TC_CLOTH_DESC_FIELDS(TC_PY_FIELD)};
#undef TC_PY_FIELD

inline const Field* find_field(const std::string& name) {
    for (const Field& f : kClothFields)
        if (name == f.name) return &f;
    return nullptr;
}

inline std::string field_names() {
    std::string s;
    for (const Field& f : kClothFields) {
        if (!s.empty()) s += ", ";
        s += f.name;
    }
    return s;
}

// Writes the keyword arguments over `d`. Unknown names raise TypeError (as a
// Python function does for an unexpected keyword); values the C struct cannot
// hold (a negative count, a non-number) raise TypeError/ValueError. Range
// checks are the library's: tc_cloth_set_desc / create answer them.
inline void apply_desc_kwargs(tc_cloth_desc& d, const py::dict& kw) {
    for (auto item : kw) {
        const std::string key = py::str(item.first);
        const Field* f = find_field(key);
        if (!f)
            throw py::type_error("unexpected keyword argument '" + key + "' (cloth desc fields are: " + field_names() +
                                 ")");
        char* base = reinterpret_cast<char*>(&d) + f->offset;
        const py::handle v = item.second;
        switch (f->kind) {
            case FieldKind::F32: {
                if (!PyNumber_Check(v.ptr()) || PyComplex_Check(v.ptr()))
                    throw py::type_error(key + " must be a number");
                const float x = static_cast<float>(py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>());
                std::memcpy(base, &x, sizeof x);
                break;
            }
            case FieldKind::U32: {
                // int, bool or a numpy integer (anything with __index__), not a float
                if (!PyIndex_Check(v.ptr())) throw py::type_error(key + " must be an integer (or bool)");
                const py::int_ x = py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()));
                if (!x) throw py::error_already_set();
                if (x < py::int_(0) || x > py::int_(std::numeric_limits<uint32_t>::max()))
                    throw py::value_error(key + " must lie in [0, 2^32)");
                const uint32_t u = x.cast<uint32_t>();
                std::memcpy(base, &u, sizeof u);
                break;
            }
            case FieldKind::VEC3: {
                const std::array<float, 3> g = as_vec3(v, key.c_str());
                std::memcpy(base, g.data(), sizeof(float) * 3);
                break;
            }
        }
    }
}

inline py::dict desc_to_dict(const tc_cloth_desc& d) {
    py::dict out;
    for (const Field& f : kClothFields) {
        const char* base = reinterpret_cast<const char*>(&d) + f.offset;
        switch (f.kind) {
            case FieldKind::F32: {
                float x;
                std::memcpy(&x, base, sizeof x);
                out[f.name] = x;
                break;
            }
            case FieldKind::U32: {
                uint32_t x;
                std::memcpy(&x, base, sizeof x);
                out[f.name] = x;
                break;
            }
            case FieldKind::VEC3: {
                float g[3];
                std::memcpy(g, base, sizeof g);
                out[f.name] = py::make_tuple(g[0], g[1], g[2]);
                break;
            }
        }
    }
    return out;
}

inline tc_cloth_desc default_cloth_desc() {
    tc_cloth_desc d;
    tc_cloth_desc_init(&d, sizeof d);
    return d;
}


}  // namespace tcpy
