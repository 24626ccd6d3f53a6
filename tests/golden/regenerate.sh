#!/usr/bin/env bash
# Regenerates tests/golden/<name>.csv from every configs/<name>.yaml with the built uavmpc.
#   tests/golden/regenerate.sh [BUILD_DIR [NAME...]]   (default: build; NAME: only configs/NAME.yaml)
# Do this only on purpose: the commit that changes golden files must say why the numbers changed.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-build}
case $build in /*) ;; *) build="$root/$build" ;; esac
shift || true
if [ $# -gt 0 ]; then configs=(); for n in "$@"; do configs+=("$root/configs/$n.yaml"); done
else configs=("$root"/configs/*.yaml); fi
for config in "${configs[@]}"; do
  [ -f "$config" ] || { echo "no such config: $config" >&2; exit 64; }
  name=$(basename "$config" .yaml)
  "$build/uavmpc" run "$config" -o "$root/tests/golden/$name.csv"
  # The sidecars beside a trace (a mission's geometry, every run's meta) are not goldens.
  rm -f "$root/tests/golden/$name.geometry.json" "$root/tests/golden/$name.meta.json"
  echo "regenerated tests/golden/$name.csv"
done
