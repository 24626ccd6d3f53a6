#!/usr/bin/env bash
# "octave: live cross-check": regenerate the Octave oracle from the current build and compare
# uavmpc's margins and modes with it (the committed data/octave/margin_oracle.json is checked by
# the unit test on every run; this reruns Octave itself). Skipped (exit 77) without octave-cli.
#   usage: octave_live.sh UAVMPC_BUILD_DIR UNIT_TEST_BINARY SOURCE_DIR
set -euo pipefail
build=$1; unit=$2; src=$3
if ! command -v octave-cli >/dev/null || ! octave-cli --eval 'pkg load control' >/dev/null 2>&1; then
  echo "SKIP: octave-cli with the control package is not installed (apt-get install octave-control)"
  exit 77
fi
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
bash "$src/data/octave/regenerate.sh" "$build" "$tmp/oracle.json"
UAVMPC_ORACLE="$tmp/oracle.json" "$unit" "analysis: margins and closed-loop modes agree with the Octave oracle"
UAVMPC_BODE_ORACLE="$tmp/bode_oracle.json" "$unit" "analysis: the Bode curves agree with the Octave oracle"
