#!/usr/bin/env bash
# A short GPU check for a machine held only a few minutes: builds the native
# and cut suites and the bench for this GPU, runs both suites on the CUDA
# backend (with the CPU-against-GPU parity tests) and a shortened benchmark.
# scripts/gpu_validate.sh is the full run.
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-gpu-out}
mkdir -p "$OUT"
DEPS=${TC_DEPS_DIR:-$PWD/.deps}
SCENES=${TC_SCENES_DIR:-$DEPS/scenes}
BUILD=${BUILD_DIR:-build-gpu}
s=$OUT/summary.txt
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader > "$s" 2>&1
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTC_WITH_CUDA=ON -DTC_CUDA_ARCHITECTURES=native \
  -DTC_DEPS_DIR="$DEPS" -DTC_SCENES_DIR="$SCENES" -DTC_BUILD_PYTHON=OFF >"$OUT/build.txt" 2>&1 &&
  cmake --build "$BUILD" -j "$(nproc)" --target remesh_tests native_tests tearcloth_bench >>"$OUT/build.txt" 2>&1 ||
  { echo "BUILD FAILED" >>"$s"; grep -E "error" -A3 "$OUT/build.txt" | head -40 >>"$s"; exit 1; }
echo "built" >>"$s"
export TC_SCENES_DIR=$SCENES TC_TEST_BACKEND=cuda
"$BUILD/tests/remesh/remesh_tests" --gtest_filter='CutParity*:FacePatterns*:CutBasic*:CutProperties*' >"$OUT/remesh_cuda.txt" 2>&1
echo "remesh_tests (cuda): exit $? $(grep -E '^\[  (PASSED|FAILED)' "$OUT/remesh_cuda.txt" | tr '\n' ' ')" >>"$s"
"$BUILD/tests/native/native_tests" --gtest_filter='BackendParity*:ConnectedPieces*:Topology*:SolverPhysics.Hanging*:SolverPhysics.Divergence*' >"$OUT/native_cuda.txt" 2>&1
echo "native_tests (cuda): exit $? $(grep -E '^\[  (PASSED|FAILED)' "$OUT/native_cuda.txt" | tr '\n' ' ')" >>"$s"
"$BUILD/bench/tearcloth_bench" --backend cuda --reps 2 --frames 40 --sweep-max 1000000 --scenes "$SCENES" \
  --json "$OUT/bench_cuda.json" >"$OUT/bench.txt" 2>&1
echo "bench: exit $?" >>"$s"
cat "$s"
