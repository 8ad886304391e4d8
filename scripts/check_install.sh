#!/usr/bin/env bash
# Installs the built plugin to a temporary prefix and builds the sample host
# on its own against it, through find_package(tearcloth CONFIG), as a host
# project would; then runs it for a moment on the CPU backend.
#   scripts/check_install.sh            # after scripts/run_tests.sh (uses build/)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD_DIR:-build}
PREFIX=$(mktemp -d)
trap 'rm -rf "$PREFIX"' EXIT
cmake --install "$BUILD" --prefix "$PREFIX/usr" >/dev/null
test -f "$PREFIX/usr/include/tearcloth.h"
ls "$PREFIX"/usr/lib*/cmake/tearcloth/tearclothConfig.cmake >/dev/null
cmake -S sample_host -B "$PREFIX/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$PREFIX/usr" >/dev/null
cmake --build "$PREFIX/build" -j "$(nproc)" --target tearcloth_sample >/dev/null
# linked against the installed library, not the build tree's. ldd's output is
# kept before it is searched: "ldd | grep -q" under pipefail fails whenever
# grep exits before ldd has written its last line.
LINKED=$(ldd "$PREFIX/build/tearcloth_sample")
grep "$PREFIX/usr/lib.*/libtearcloth.so" <<<"$LINKED" >/dev/null ||
  { echo "check_install: the sample is not linked to the installed plugin"; echo "$LINKED"; exit 1; }
"$PREFIX/build/tearcloth_sample" --grid 16 --seconds 0.2 --backend cpu --threads 2 --out "$PREFIX/out" >/dev/null
echo "check_install: find_package(tearcloth CONFIG) and the sample host built against the install: OK"
