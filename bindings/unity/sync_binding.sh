#!/bin/sh
# Copies the engine-neutral C# binding into the package (Runtime/Binding/),
# where Unity compiles it into the TearCloth.Runtime assembly. Run before
# opening the package in Unity and before packing a release: the copies are
# not tracked, so bindings/csharp stays the only source.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../csharp" && pwd)
dst="$here/Runtime/Binding"
mkdir -p "$dst"
# cp over the old copies rather than replacing the folder, so that the .meta
# files Unity wrote beside them (and their GUIDs) survive a sync.
cp "$src/TearCloth.Native.cs" "$src/TearCloth.cs" "$dst/"
echo "synced $src/TearCloth.Native.cs and TearCloth.cs into $dst"
