#!/usr/bin/env bash
# Installs every package the build and the tests need: Debian's packages with
# apt-get, Python's with pip. Safe to run again; skips what is present.
set -euo pipefail

apt_packages=(cmake ninja-build g++ pkg-config
  libeigen3-dev libgtest-dev googletest catch2
  libtinyobjloader-dev libstb-dev libcli11-dev nlohmann-json3-dev
  python3-dev python3-pip
  mono-mcs mono-runtime)  # the C# binding and its test
missing=()
for p in "${apt_packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${missing[@]}"
fi

PY=${PYTHON:-python3}
if ! $PY -c "import pybind11, numpy, pytest, scikit_build_core" >/dev/null 2>&1; then
  # a distribution's own Python may refuse pip (PEP 668): then say it is meant
  $PY -m pip install -q pybind11 numpy pytest scikit-build-core ||
    $PY -m pip install -q --break-system-packages pybind11 numpy pytest scikit-build-core
fi
