// backend_none.cpp - stands in for the CUDA backend in builds without nvcc.
#include "backends/cloth.h"
#include "core/error.h"

namespace tc {

bool cuda_backend_available() { return false; }

std::unique_ptr<Backend> make_cuda_backend(int) {
    fail(Status::backend_unavailable, "this build of tearcloth has no CUDA backend");
}

}  // namespace tc
