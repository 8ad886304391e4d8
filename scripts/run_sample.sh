#!/usr/bin/env bash
# Builds tearcloth and runs the sample host on the default scene: a curtain
# pinned at its top corners falling for a few seconds; writes out/curtain.obj
# and out/curtain.png and prints frame timings. Extra arguments go to the sample.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
BUILD=${BUILD_DIR:-build-release}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTC_BUILD_TESTS=OFF -DTC_BUILD_PYTHON=OFF
cmake --build "$BUILD" -j "$(nproc)" --target tearcloth_sample
"$BUILD"/sample_host/tearcloth_sample --out out "$@"
