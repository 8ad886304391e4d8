#!/bin/sh
# Compile check of the Unity package without Unity: the engine-neutral binding,
# stubs of the UnityEngine members the package uses (UnityEngineStubs.cs), the
# package's runtime scripts and its sample, built as one library with mcs,
# once as for desktop players and once as for iOS (the "__Internal" import).
# Any compiler error fails the check.
#
# Then, when the native library is found (TEARCLOTH_LIB_DIR, else
# <repo>/build), SmokeTest.cs runs the behaviour and the sample over the
# stubs against it (TC_TEST_BACKEND=cpu|cuda|auto, default cpu).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=$(mktemp -d "${TMPDIR:-/tmp}/tearcloth_unity_check.XXXXXX")
trap 'rm -rf "$out"' EXIT

sources="$root/bindings/csharp/TearCloth.Native.cs $root/bindings/csharp/TearCloth.cs $here/UnityEngineStubs.cs"
sources="$sources $(ls "$root"/bindings/unity/Runtime/*.cs) $(ls "$root"/bindings/unity/Samples~/DragCut/*.cs)"
flags="-langversion:latest -unsafe -r:System.Numerics.dll -define:UNITY_5_3_OR_NEWER"

echo "== compile (desktop)"
# shellcheck disable=SC2086
mcs $flags -target:library -out:"$out/TearCloth.Unity.dll" $sources
echo "== compile (iOS player: UNITY_IOS)"
# shellcheck disable=SC2086
mcs $flags -define:UNITY_IOS -target:library -out:"$out/TearCloth.Unity.iOS.dll" $sources

lib_dir=${TEARCLOTH_LIB_DIR:-$root/build}
if [ ! -e "$lib_dir/libtearcloth.so" ]; then
    echo "== smoke test skipped: no libtearcloth.so in $lib_dir (set TEARCLOTH_LIB_DIR)"
    exit 0
fi
echo "== smoke test against $lib_dir/libtearcloth.so"
# shellcheck disable=SC2086
mcs $flags -target:exe -out:"$out/smoke.exe" $sources "$here/SmokeTest.cs"
LD_LIBRARY_PATH="$lib_dir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" TC_TEST_BACKEND=${TC_TEST_BACKEND:-cpu} \
    mono --debug "$out/smoke.exe"
