// py_context.h - tearcloth.Context: owns a tc_context and knows the Cloth
// wrappers alive in it, so that closing it marks them closed before the
// library destroys their cloths (see tearcloth_py.cpp for the lifetime model).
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

#include "py_errors.h"

namespace tcpy {

namespace py = pybind11;

inline const char* backend_name(tc_backend backend) {
    switch (backend) {
        case TC_BACKEND_CPU: return "cpu";
        case TC_BACKEND_CUDA: return "cuda";
        case TC_BACKEND_AUTO: return "auto";
        default: return "unknown";
    }
}

inline tc_backend parse_backend(const py::object& backend) {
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

    // tc_context_step (listed: null) or tc_context_step_cloths (the listed
    // cloths only), the GIL released.
    void step(double dt, const std::vector<tc_cloth*>* listed) {
        const float dt_f32 = static_cast<float>(dt);
        tc_status status = TC_OK;
        bool closed = false;
        {
            py::gil_scoped_release nogil;
            std::lock_guard<std::mutex> lock(mu_);
            if (!h_)
                closed = true;
            else if (!listed)
                status = tc_context_step(h_, dt_f32);
            else
                status = tc_context_step_cloths(h_, listed->data(), static_cast<uint32_t>(listed->size()), dt_f32);
        }
        if (closed) throw_closed("context");
        check(status);
    }

    void attach(Cloth* cloth) { cloths_.push_back(cloth); }
    void detach(Cloth* cloth) { cloths_.erase(std::remove(cloths_.begin(), cloths_.end(), cloth), cloths_.end()); }

private:
    tc_context* h_ = nullptr;
    std::mutex mu_;
    std::vector<Cloth*> cloths_;  // wrappers of cloths alive in this context
};

}  // namespace tcpy
