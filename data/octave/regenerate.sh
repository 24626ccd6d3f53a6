#!/usr/bin/env bash
# Regenerate data/octave/margin_oracle.json: the Octave control package's margin() and damp() on
# the loops that `uavmpc analyze --json --loop-matrices` exports; and bode_oracle.json beside it
# (bode() and the sensitivities of two configs' loops, for `uavmpc plot --bode`). A deliberate step, run by hand
# when the analysed configs or the loop model change (needs: apt-get install octave-control);
# the unit test "analysis: margins and closed-loop modes agree with the Octave oracle" compares
# uavmpc against the committed file, and "octave: live cross-check" reruns this when Octave exists.
#   usage: data/octave/regenerate.sh BUILD_DIR [OUTPUT]   (OUTPUT default: data/octave/margin_oracle.json)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
build=${1:?usage: regenerate.sh BUILD_DIR [OUTPUT]}
out=${2:-$here/margin_oracle.json}
command -v octave-cli >/dev/null || { echo "octave-cli not found (apt-get install octave-control)" >&2; exit 77; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
files=()
while read -r cfg; do
  [ -z "$cfg" ] && continue
  "$build/uavmpc" analyze "$src/configs/$cfg.yaml" --json --loop-matrices > "$tmp/$cfg.json"
  files+=("$tmp/$cfg.json")
done < "$here/oracle_configs.txt"
octave-cli --no-gui --quiet "$here/margin_oracle.m" "${files[@]}" > "$tmp/oracle.json"
mv "$tmp/oracle.json" "$out"
echo "wrote $out" >&2
# The Bode curves (uavmpc plot --bode) of a SISO and a two-input loop, beside the margin oracle.
bode_out=$(dirname "$out")/bode_oracle.json
bode_files=()
for cfg in paper_fig4 trainer60_bank_lqr; do
  "$build/uavmpc" analyze "$src/configs/$cfg.yaml" --json --loop-matrices > "$tmp/bode_$cfg.json"
  bode_files+=("$tmp/bode_$cfg.json")
done
octave-cli --no-gui --quiet "$here/bode_oracle.m" "${bode_files[@]}" > "$tmp/bode.json"
mv "$tmp/bode.json" "$bode_out"
echo "wrote $bode_out" >&2
