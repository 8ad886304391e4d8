#!/usr/bin/env bash
# Fuzzes the C API for TC_FUZZ_SECONDS (default 90), or for TC_FUZZ_RUNS
# programs from a fixed seed, with libFuzzer, on a
# Clang build of the CPU backend under AddressSanitizer and
# UndefinedBehaviorSanitizer (tests/fuzz/fuzz_capi.cpp checks the contract and
# the mesh invariants after every call). New inputs go to the build folder's
# corpus, not the seeds; a crash leaves its input there as crash-*, to become
# a regression test. CI runs this after the other suites.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
command -v clang++ >/dev/null || {
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q clang
}
dpkg -s libclang-rt-dev >/dev/null 2>&1 || ls /usr/lib/llvm-*/lib/clang/*/lib/*/libclang_rt.fuzzer*.a >/dev/null 2>&1 || {
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q libclang-rt-dev
}
BUILD=${BUILD_DIR:-build-fuzz}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTC_WITH_CUDA=OFF \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DTC_SANITIZE=address,undefined -DTC_FUZZ=ON \
  -DTC_BUILD_PYTHON=OFF -DTC_BUILD_CSHARP=OFF -DTC_BUILD_SAMPLES=OFF
cmake --build "$BUILD" -j "$(nproc)" --target fuzz_capi
mkdir -p "$BUILD/corpus"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# TC_FUZZ_RUNS: a fixed number of programs from a fixed seed (what CI runs:
# the same run every time); else TC_FUZZ_SECONDS of fresh exploration.
if [ -n "${TC_FUZZ_RUNS:-}" ]; then
  rm -rf "$BUILD/corpus" && mkdir -p "$BUILD/corpus"
  limit=(-runs="$TC_FUZZ_RUNS" -seed=1)
else
  limit=(-max_total_time="${TC_FUZZ_SECONDS:-90}")
fi
"$BUILD/tests/fuzz/fuzz_capi" "${limit[@]}" -rss_limit_mb=4096 -timeout=30 \
  -artifact_prefix="$BUILD/" -print_final_stats=1 "$BUILD/corpus" tests/fuzz/corpus
