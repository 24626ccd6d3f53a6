#!/usr/bin/env bash
# Regenerates apps/uavmpc/link_order.txt, the order in which the static-PIE `uavmpc` lays out its
# functions (lld --symbol-ordering-file; apps/uavmpc/CMakeLists.txt, docs/performance.md "Whole
# process"). On the project's VM every first touch of a 64 KiB block of the executable's code costs
# about 20 µs (a page fault that maps the block), so a run that executes functions scattered over
# 7 MB of code pays for a hundred such blocks; packed together, the same functions fill a few.
#
#   apps/uavmpc/link_order.sh BUILD_DIR      (needs valgrind: apt-get install valgrind)
#
# It runs the built tool under callgrind, which lists every function a process executes, and writes
# their mangled names in the order of these workloads, each function where it is first needed:
#   1. `uavmpc --version`;
#   2. `uavmpc run configs/paper_fig4.yaml -o CSV` (issue 16's process-start case), then with --summary;
#   3. `validate` and `analyze` of the same scenario;
#   4. `uavmpc run` of every other shipped scenario (configs/*.yaml).
# Within a workload the names are sorted (callgrind's own order varies from run to run; sorted, a
# regenerated file differs only where the code did). A function the file does not name (new code, or a
# path no workload runs) is placed after all of them, so a stale file costs speed, never
# correctness; rebuild after regenerating, and commit the file with the reason.
set -euo pipefail
build=$(cd "${1:?usage: link_order.sh BUILD_DIR}" && pwd)
src=$(cd "$(dirname "$0")/../.." && pwd)
tool=$build/uavmpc
command -v valgrind > /dev/null || { echo "link_order.sh: valgrind is needed (apt-get install valgrind)" >&2; exit 69; }
[[ -x "$tool" ]] || { echo "link_order.sh: $tool not built" >&2; exit 66; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT

profile() {  # profile NAME ARGS...: the functions one process of the tool executes, in $work/NAME.fns
  local name=$1; shift
  (cd "$work" && valgrind --tool=callgrind --demangle=no --compress-strings=no --compress-pos=no --dump-instr=no \
     --callgrind-out-file="$work/$name.cg" "$tool" "$@" > /dev/null 2> "$work/$name.log") ||
    { cat "$work/$name.log" >&2; echo "link_order.sh: uavmpc $* failed" >&2; exit 1; }
  # callgrind marks recursion depths as NAME'2 and names startup code "(below main)".
  sed -n "s/^fn=//p" "$work/$name.cg" | sed "s/'[0-9]*\$//" | grep -v '^(' > "$work/$name.fns"
}

fig4=$src/configs/paper_fig4.yaml
profile 1-version --version
profile 2a-run run "$fig4" -o "$work/fig4.csv"
profile 2b-run-summary run "$fig4" -o "$work/fig4.csv" --summary "$work/fig4.json"
profile 3a-validate validate "$fig4"
profile 3b-analyze analyze "$fig4"
for cfg in "$src"/configs/*.yaml; do
  name=$(basename "$cfg" .yaml)
  [[ "$name" == paper_fig4 ]] || profile "4-$name" run "$cfg" -o "$work/$name.csv"
done

# In workload order (the file names sort so), each name once, sorted within its workload; only
# names the linker can match (not callgrind's "0x…" addresses of code without a symbol).
out=$src/apps/uavmpc/link_order.txt
: > "$work/order.txt"
for f in "$work"/*.fns; do
  grep -v '^0x' "$f" | LC_ALL=C sort -u > "$work/names.txt"
  if [[ -s "$work/order.txt" ]]; then grep -vxFf "$work/order.txt" "$work/names.txt" || true; else cat "$work/names.txt"; fi \
    >> "$work/order.txt"
done
mv "$work/order.txt" "$out"
echo "link_order.sh: $(wc -l < "$out") functions; --version $(sort -u "$work/1-version.fns" | wc -l), run of the paper's example $(cat "$work"/1-version.fns "$work"/2a-run.fns | sort -u | wc -l)"
