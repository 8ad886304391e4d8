#!/usr/bin/env bash
# Builds the CPU backend with AddressSanitizer (leaks included) and
# UndefinedBehaviorSanitizer and runs the native and C API suites under them:
# any report fails the run. The Python suite is left out here: the
# interpreter is not instrumented, so the module could only load with the
# sanitizer runtime preloaded into it, and so are the C# and Unity checks
# (Mono). CI runs this after scripts/run_tests.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
BUILD=${BUILD_DIR:-build-sanitized}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTC_WITH_CUDA=OFF \
  -DTC_SANITIZE=address,undefined -DTC_BUILD_PYTHON=OFF -DTC_BUILD_CSHARP=OFF -DTC_BUILD_SAMPLES=OFF
cmake --build "$BUILD" -j "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$BUILD" --output-on-failure --timeout 1200
