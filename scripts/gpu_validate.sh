#!/usr/bin/env bash
# Runs every test suite on the CUDA backend of a real GPU, compares the CPU
# and GPU backends, checks memory with compute-sanitizer and runs the
# benchmark and the sample on the GPU. For any CUDA machine: needs nvcc,
# CMake, ninja and Python with numpy, pybind11 and pytest; the other
# dependencies come from the system or from TC_DEPS_DIR
# (scripts/prepare_device_deps.sh fills .deps/ for machines without them).
#
#   OUT=gpu-out scripts/gpu_validate.sh     # logs and results under $OUT
#   TC_VALIDATE_STEPS="racecheck soak" ...   # only some of: ctest bench memcheck racecheck soak cpu
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-gpu-out}
mkdir -p "$OUT"
LOGS=${LOGS:-${BUILD_DIR:-build-gpu}-logs}  # bulky logs stay here; $OUT gets the summary and results
DEPS=${TC_DEPS_DIR:-$PWD/.deps}
SCENES=${TC_SCENES_DIR:-$DEPS/scenes}
[ -d "$SCENES" ] || SCENES=$PWD/../shared/scenes
ARCH=${TC_CUDA_ARCHITECTURES:-native}
BUILD=${BUILD_DIR:-build-gpu}
mkdir -p "$LOGS"
summary=$OUT/summary.txt
: >"$summary"
note() { echo "$*" | tee -a "$summary"; }
STEPS=" ${TC_VALIDATE_STEPS:-ctest bench memcheck racecheck soak cpu} "
want() { [[ "$STEPS" == *" $1 "* ]]; }

note "== $(date -u) commit ${TC_COMMIT:-$(git rev-parse --short HEAD 2>/dev/null || echo unknown)} (set TC_COMMIT where the copy has no history of its own)"
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2>&1 | sed 's/^/gpu: /' | tee -a "$summary"
nvcc --version | tail -1 | sed 's/^/nvcc: /' | tee -a "$summary"

t0=$(date +%s)
if ! { cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTC_WITH_CUDA=ON \
        -DTC_CUDA_ARCHITECTURES="$ARCH" -DTC_DEPS_DIR="$DEPS" -DTC_SCENES_DIR="$SCENES" \
        -DPython_EXECUTABLE="$(command -v python3)" &&
       cmake --build "$BUILD" -j "$(nproc)"; } >"$LOGS/build.log" 2>&1; then
  note "BUILD FAILED"
  grep -E "error|Error" -A3 "$LOGS/build.log" | head -60 | tee -a "$summary"
  exit 1
fi
note "build: $(( $(date +%s) - t0 )) s"

export TC_SCENES_DIR=$SCENES
status=0
run_ctest() {  # backend
  TC_TEST_BACKEND=$1 ctest --test-dir "$BUILD" --output-on-failure --timeout ${CTEST_TIMEOUT:-150} >"$OUT/ctest_$1.log" 2>&1 || status=1
  note "ctest ($1 backend): $(grep -E 'tests passed|tests failed' "$OUT/ctest_$1.log" | tail -1)"
  grep -hE "^ *[0-9]+/[0-9]+ Test|SKIPPED|FAILED|Failure" "$OUT/ctest_$1.log" | head -30 >>"$summary"
}
want ctest && run_ctest cuda

if want bench; then
"$BUILD/bench/tearcloth_bench" --backend cuda --scenes "$SCENES" --json "$OUT/bench_cuda.json" \
  >"$OUT/bench.txt" 2>&1 || status=1
cat "$OUT/bench.txt" | tee -a "$summary"

"$BUILD/sample_host/tearcloth_scene16" --backend cuda --scene "$SCENES/cloth_38298.obj" --out "$OUT" \
  >"$LOGS/scene16.txt" 2>&1 || status=1
cat "$LOGS/scene16.txt" | tee -a "$summary"
"$BUILD/sample_host/tearcloth_sample" --backend cuda --scene "$SCENES/cloth_38298.obj" --out "$LOGS" \
  >"$LOGS/sample.txt" 2>&1 || status=1
grep -E "device|frame|step|sanity" "$LOGS/sample.txt" | tee -a "$summary"
fi

if want memcheck && command -v compute-sanitizer >/dev/null; then
  # memcheck is slow: a handful of cuts and steps on the GPU
  TC_TEST_BACKEND=cuda compute-sanitizer --tool memcheck --error-exitcode 9 \
    "$BUILD/tests/remesh/remesh_tests" --gtest_filter='FacePatterns*:CutBasic*:CutProperties.ClosedLoop*:CutSimulation.CutThroughAPinned*' \
    >"$OUT/sanitizer.log" 2>&1
  r1=$?
  TC_TEST_BACKEND=cuda compute-sanitizer --tool memcheck --error-exitcode 9 \
    "$BUILD/tests/native/native_tests" --gtest_filter='SolverPhysics.DivergenceIsRolledBack:ConnectedPieces*' \
    >>"$OUT/sanitizer.log" 2>&1
  note "compute-sanitizer memcheck (cuts, steps, pieces on the GPU): exit $r1 and $? ($(grep -cE 'ERROR SUMMARY: 0 errors' "$OUT/sanitizer.log") clean summaries)"
fi
if want racecheck && command -v compute-sanitizer >/dev/null; then
  # racecheck (shared-memory hazards) and synccheck (barrier misuse) over the
  # cut, tear, melt and step paths; each tool serialises the kernels, so the
  # cases are small
  for tool in racecheck synccheck; do
    : >"$OUT/$tool.log"
    for cmd in \
      "remesh/remesh_tests --gtest_filter=CutBasic.*:Strokes.ACrackEndingInside*:Tear.StripPulledApart*:Heat.ARadialField*:Heat.CpuAndGpuMelt*" \
      "native/native_tests --gtest_filter=SolverPhysics.HangingClothSettles:SolverPhysics.DivergenceIsRolledBack:ConnectedPieces*:Tethers*"; do
      TC_TEST_BACKEND=cuda timeout ${SANITIZER_TIMEOUT:-240} compute-sanitizer --tool $tool --error-exitcode 9 \
        "$BUILD/tests/"$cmd >>"$OUT/$tool.log" 2>&1
      echo "exit $? for $cmd" >>"$OUT/$tool.log"
    done
    note "compute-sanitizer $tool: $(grep -E '^exit' "$OUT/$tool.log" | tr '\n' ' ')| $(grep -hE 'ERROR SUMMARY|RACECHECK SUMMARY' "$OUT/$tool.log" | tr '\n' ' ')"
  done
fi
# the soak through the C API on the GPU: tearing, pulls and cuts, invariants every frame
if want soak && [ -f "$SCENES/cloth_9022.obj" ]; then
  "$BUILD/bench/tearcloth_soak" --backend cuda --scene "$SCENES/cloth_9022.obj" --frames ${SOAK_FRAMES:-2000} \
    >"$OUT/soak_cuda.txt" 2>&1 || status=1
  note "soak (cuda, 9022): $(tail -3 "$OUT/soak_cuda.txt" | tr '\n' ' ')"
fi
want cpu || { note "== done, status $status (steps:$STEPS)"; exit $status; }
run_ctest cpu
[ "${TC_VALIDATE_CPU_BENCH:-1}" = 0 ] && { note "== done, status $status (CPU bench skipped)"; exit $status; }
# the CPU backend's figures, with the thread count of a 2-core machine
"$BUILD/bench/tearcloth_bench" --backend cpu --threads "${BENCH_CPU_THREADS:-2}" --cpu-sweep-max 40000 \
  --scenes "$SCENES" --json "$LOGS/bench_cpu.json" >>"$OUT/bench.txt" 2>&1 || status=1
tail -8 "$OUT/bench.txt" | tee -a "$summary"
note "== done, status $status"
exit $status
