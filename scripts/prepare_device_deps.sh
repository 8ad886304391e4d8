#!/usr/bin/env bash
# Gathers the header-only dependencies, the GoogleTest sources and the scene
# meshes into .deps/ (git-ignored), for a GPU machine that has a CUDA toolkit
# but none of these packages and no network. Run it here after
# scripts/install_deps.sh; then copy the checkout with .deps/ to that machine.
set -euo pipefail
cd "$(dirname "$0")/.."
rm -rf .deps && mkdir -p .deps/stb
cp -r /usr/include/eigen3 .deps/eigen3
cp -r /usr/include/catch2 .deps/catch2
cp -r /usr/src/googletest .deps/googletest
cp -r /usr/include/CLI .deps/CLI
cp /usr/include/stb/stb_image_write.h .deps/stb/
cp /usr/include/tiny_obj_loader.h .deps/
cp -r /usr/include/nlohmann .deps/nlohmann
# tests/interop: the EGL, Khronos and Vulkan headers, and the GL and Vulkan
# loaders for a GPU machine whose image has the NVIDIA driver but not them
# (unpacked there with dpkg -x, see docs/gpu-validation.md)
mkdir -p .deps/gfx/debs .deps/gfx/root
(cd .deps/gfx/debs && apt-get download libvulkan-dev libvulkan1 libegl-dev libgl-dev libegl1 libglvnd0 \
   libopengl0 libgl1 libglx0 libgles2 2>&1 | tail -1) || echo "no GL or Vulkan packages: tests/interop is not built"
for f in .deps/gfx/debs/*-dev_*.deb; do [ -f "$f" ] && dpkg -x "$f" .deps/gfx/root; done
rm -rf .deps/gfx/root/usr/share
scenes=${TC_SCENES_DIR:-../shared/scenes}
if [ -d "$scenes" ]; then cp -r "$scenes" .deps/scenes; fi
du -sh .deps
