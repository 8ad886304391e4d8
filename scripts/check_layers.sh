#!/usr/bin/env bash
# Fails when a file of native/ includes a layer above its own, or the public
# header (docs/architecture.md has the picture). A layer may include itself
# and any layer below it; heat and tear sit side by side.
set -euo pipefail
cd "$(dirname "$0")/.."
rank() {
  case "$1" in
    core) echo 0 ;; exec) echo 1 ;; topology) echo 2 ;; solver) echo 3 ;; remesh) echo 4 ;;
    tear|heat) echo 5 ;; backends) echo 6 ;; *) echo 99 ;;
  esac
}
bad=0
while IFS= read -r line; do
  file=${line%%:*}
  inc=$(sed -E 's/.*#include "([^"]+)".*/\1/' <<<"$line")
  layer=$(cut -d/ -f2 <<<"$file")
  if [ "$inc" = tearcloth.h ]; then
    echo "check_layers: $file includes the public header; only capi/ may"; bad=1; continue
  fi
  [[ "$inc" == */* ]] || continue  # a system or same-folder header
  target=${inc%%/*}
  if [ "$(rank "$target")" -gt "$(rank "$layer")" ]; then
    echo "check_layers: $file ($layer) includes $inc ($target, a higher layer)"; bad=1
  fi
done < <(grep -rn --include='*.h' --include='*.cpp' --include='*.cu' --include='*.cuh' '#include "' native)
[ $bad = 0 ] && echo "check_layers: every include in native/ goes down (core < exec < topology < solver < remesh < tear, heat < backends)"
exit $bad
