#!/usr/bin/env bash
# A GPU check for a machine held only a few minutes: builds the native, cut,
# C API and interop suites and the bench for this GPU, runs every suite on
# the CUDA backend (the CPU-against-GPU parity tests among them), the render
# targets through EGL and Vulkan, a shortened benchmark and a soak. At most
# eight files under $OUT (the summary first). scripts/gpu_validate.sh is the
# full run, with compute-sanitizer and the CPU pass.
#
#   OUT=gpu-out scripts/gpu_quick.sh
#   QUICK_STEPS="bench soak" ...   # only some of: capi interop remesh native bench
#                                  # bench_files_order baseline soak
#                                  # (the build is incremental, so a second call on
#                                  # a warm machine reuses the first one's)
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-gpu-out}
mkdir -p "$OUT"
DEPS=${TC_DEPS_DIR:-$PWD/.deps}
SCENES=${TC_SCENES_DIR:-$DEPS/scenes}
BUILD=${BUILD_DIR:-build-gpu}
s=$OUT/summary.txt
note() { echo "$*" >>"$s"; }
: >"$s"
note "commit ${TC_COMMIT:-$(git rev-parse --short HEAD 2>/dev/null || echo unknown)}"
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader >>"$s" 2>&1
# the GL and Vulkan loaders, where the image has only the driver (.deps/gfx/debs
# from scripts/prepare_device_deps.sh)
LOADERS=$(ldconfig -p)
if ! grep libvulkan.so.1 <<<"$LOADERS" >/dev/null || ! grep libEGL.so.1 <<<"$LOADERS" >/dev/null; then
  for f in "$DEPS"/gfx/debs/lib{vulkan1,egl1,glvnd0,opengl0,gl1,glx0,gles2}_*.deb; do
    [ -f "$f" ] && dpkg -x "$f" /
  done
  ldconfig
fi
for f in /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json /usr/share/vulkan/icd.d/nvidia_icd.json; do
  [ -f "$f" ] && { export VK_DRIVER_FILES=${VK_DRIVER_FILES:-$f}; break; }
done
for f in /usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json /usr/share/glvnd/egl_vendor.d/10_nvidia.json; do
  [ -f "$f" ] && { export __EGL_VENDOR_LIBRARY_FILENAMES=${__EGL_VENDOR_LIBRARY_FILENAMES:-$f}; break; }
done
note "vulkan icd: ${VK_DRIVER_FILES:-none found}; egl vendor: ${__EGL_VENDOR_LIBRARY_FILENAMES:-none found}"

t=$(date +%s)
log=$(mktemp)
if ! { cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTC_WITH_CUDA=ON -DTC_CUDA_ARCHITECTURES=native \
         -DTC_DEPS_DIR="$DEPS" -DTC_SCENES_DIR="$SCENES" -DTC_BUILD_PYTHON=OFF -DTC_BUILD_CSHARP=OFF &&
       cmake --build "$BUILD" -j "$(nproc)" --target native_tests remesh_tests capi_tests interop_tests \
         tearcloth_bench tearcloth_soak; } >"$log" 2>&1; then
  note "BUILD FAILED"
  grep -E "error|Error" -A3 "$log" | head -60 >>"$s"
  exit 1
fi
note "build: $(( $(date +%s) - t )) s"
export TC_SCENES_DIR=$SCENES
status=0
STEPS=" ${QUICK_STEPS:-capi interop remesh native bench soak} "
run() {  # name seconds command...
  local name=$1 limit=$2
  shift 2
  [[ "$STEPS" == *" $name "* ]] || return 0
  local t0=$(date +%s)
  timeout "$limit" "$@" >"$OUT/$name.txt" 2>&1
  local rc=$?
  [ $rc = 0 ] || status=1
  note "$name: exit $rc in $(( $(date +%s) - t0 )) s: $(grep -E '^\[  (PASSED|FAILED)|^test cases|^All tests|SKIPPED:' "$OUT/$name.txt" | sort -u | tr '\n' ' ')"
  grep -E '^\[  FAILED  \]|^[^ ].*FAILED:' "$OUT/$name.txt" | head -20 >>"$s"
}
TC_TEST_BACKEND=cuda run capi ${CAPI_LIMIT:-150} "$BUILD/tests/capi/capi_tests"
TC_TEST_BACKEND=cuda run interop 60 "$BUILD/tests/interop/interop_tests"
# REMESH_FILTER, NATIVE_FILTER: gtest filters for a shorter run; BENCH_EXTRA:
# more bench arguments (--only 16,many)
TC_TEST_BACKEND=cuda run remesh ${REMESH_LIMIT:-240} "$BUILD/tests/remesh/remesh_tests" --gtest_filter="${REMESH_FILTER:-*}"
TC_TEST_BACKEND=cuda run native ${NATIVE_LIMIT:-150} "$BUILD/tests/native/native_tests" --gtest_filter="${NATIVE_FILTER:-*}"
run bench ${BENCH_LIMIT:-200} "$BUILD/bench/tearcloth_bench" --backend cuda --reps 2 --frames 40 \
  --sweep-max ${SWEEP_MAX:-1000000} --scenes "$SCENES" --json "$OUT/bench_cuda.json" ${BENCH_EXTRA:-}
# BASELINE_DIR: an older tree (git archive of a commit) whose bench runs
# beside this one's, same card, same arguments: bench_base.json
if [ -n "${BASELINE_DIR:-}" ] && [[ "$STEPS" == *" baseline "* ]]; then
  t=$(date +%s)
  if (cd "$BASELINE_DIR" && cmake -S . -B build-base -G Ninja -DCMAKE_BUILD_TYPE=Release -DTC_WITH_CUDA=ON \
        -DTC_CUDA_ARCHITECTURES=native -DTC_DEPS_DIR="$DEPS" -DTC_SCENES_DIR="$SCENES" -DTC_BUILD_PYTHON=OFF \
        -DTC_BUILD_CSHARP=OFF && cmake --build build-base -j "$(nproc)" --target tearcloth_bench) >"$log" 2>&1; then
    note "baseline build: $(( $(date +%s) - t )) s"
    run baseline ${BENCH_LIMIT:-200} "$BASELINE_DIR/build-base/bench/tearcloth_bench" --backend cuda --reps 2 --frames 40 \
      --sweep-max ${SWEEP_MAX:-1000000} --scenes "$SCENES" --json "$OUT/bench_base.json"
  else
    note "BASELINE BUILD FAILED"
    grep -E "error|Error" -A3 "$log" | head -20 >>"$s"
  fi
fi
# the bench once more with the files' order, to part the reordering's share
run bench_files_order ${BENCH_LIMIT:-200} "$BUILD/bench/tearcloth_bench" --backend cuda --reps 2 --frames 40 \
  --sweep-max ${SWEEP_MAX:-1000000} --scenes "$SCENES" --no-reorder --json "$OUT/bench_files_order.json"
run soak 90 "$BUILD/bench/tearcloth_soak" --backend cuda --scene "$SCENES/cloth_9022.obj" --frames ${SOAK_FRAMES:-2000}
[[ "$STEPS" == *" soak "* ]] && note "soak: $(tail -3 "$OUT/soak.txt" | tr '\n' ' ')"
note "== done, status $status"
exit $status
