#!/usr/bin/env bash
# Builds tearcloth and runs every test suite (native, C API, Python) on the
# CPU backend. The CUDA backend is compiled when nvcc is present (for one
# architecture here, to keep the build short); scripts/gpu_validate.sh runs
# the same suites on a GPU.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/check_layers.sh
BUILD=${BUILD_DIR:-build}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DTC_CUDA_ARCHITECTURES="${TC_CUDA_ARCHITECTURES:-75-real}" \
  -DPython_EXECUTABLE="$(command -v "${PYTHON:-python3}")"
cmake --build "$BUILD" -j "$(nproc)"
ctest --test-dir "$BUILD" --output-on-failure
