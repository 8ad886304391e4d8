#!/usr/bin/env bash
# Builds the API reference (Doxygen, from tearcloth.h's comments) into
# build-docs/html; any Doxygen warning fails the build. Installs doxygen from
# Debian when missing.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v doxygen >/dev/null; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q doxygen
fi
rm -rf build-docs
doxygen docs/api/Doxyfile
test -f build-docs/html/tearcloth_8h.html
echo "API reference: build-docs/html/index.html ($(ls build-docs/html/*.html | wc -l) pages, no warnings)"
