#!/usr/bin/env bash
# The Windows DLL: cross-compiles the CPU backend with mingw-w64
# (cmake/toolchains/mingw-w64-x86_64.cmake) to tearcloth.dll, checks that it
# exports only tc_* and needs only Windows system DLLs, and runs the C API
# suite (Catch2), cross-compiled the same way, under wine64. Installs
# g++-mingw-w64-x86-64-posix and wine64 from Debian when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
need=()
command -v x86_64-w64-mingw32-g++-posix >/dev/null || need+=(g++-mingw-w64-x86-64-posix)
[ -x /usr/lib/wine/wine64 ] || need+=(wine64)
dpkg -s catch2 >/dev/null 2>&1 || need+=(catch2)
if [ ${#need[@]} -gt 0 ]; then
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${need[@]}"
fi
BUILD=${BUILD_DIR:-build-win}
# Catch2 is header-only; it goes in by path, never the build machine's /usr/include
mkdir -p "$BUILD/deps"
rm -rf "$BUILD/deps/catch2" && cp -r /usr/include/catch2 "$BUILD/deps/"
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/mingw-w64-x86_64.cmake \
  -DCMAKE_BUILD_TYPE=Release -DTC_WITH_CUDA=OFF -DTC_BUILD_PYTHON=OFF -DTC_BUILD_CSHARP=OFF -DTC_BUILD_SAMPLES=OFF \
  -DTC_CATCH2_DIR="$PWD/$BUILD/deps" >"$BUILD/configure.log"
cmake --build "$BUILD" -j "$(nproc)" --target tearcloth capi_tests
dll="$BUILD/tearcloth.dll"
objdump=x86_64-w64-mingw32-objdump
exports=$($objdump -p "$dll" | sed -n '/\[Ordinal\/Name Pointer\] Table/,/^$/p' | awk 'NR > 1 && NF {print $NF}')
other=$(echo "$exports" | grep -v '^tc_' || true)
[ -z "$other" ] || { echo "check_windows: tearcloth.dll exports more than tc_*:"; echo "$other"; exit 1; }
imports=$($objdump -p "$dll" | awk '/DLL Name:/ {print $3}')
for d in $imports; do
  case "${d,,}" in kernel32.dll|msvcrt.dll|ucrtbase.dll|api-ms-win-*|advapi32.dll|user32.dll|ntdll.dll) ;;
    *) echo "check_windows: tearcloth.dll needs $d, not a Windows system DLL"; exit 1 ;;
  esac
done
echo "check_windows: tearcloth.dll exports $(echo "$exports" | wc -l) functions, all tc_*; needs only $(echo $imports)"
cp "$dll" "$BUILD/tests/capi/"
export WINEDEBUG=-all WINEPREFIX=${WINEPREFIX:-$PWD/$BUILD/wineprefix}
/usr/lib/wine/wine64 "$BUILD/tests/capi/capi_tests.exe" 2>&1 | grep -v "^wine: " | tail -4
