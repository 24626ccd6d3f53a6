#!/usr/bin/env bash
# Reliability of the command line (issue 18): outputs never destroy special files or inputs, all
# outputs appear together or not at all, and hostile inputs end in a clear error, never a crash.
#   reliability_tests.sh UAVMPC SOURCE_DIR
set -u
uavmpc=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli/checks.sh"
fig4=$tmp/s.yaml
cp "$src/configs/paper_fig4.yaml" "$fig4"
cp "$fig4" "$tmp/s.orig"

# --- Outputs -----------------------------------------------------------------------------------
# A FIFO (like /dev/null, a special file) is written in place, never replaced by a regular file.
mkfifo "$tmp/fifo"
cat "$tmp/fifo" >"$tmp/from_fifo" &
reader=$!
check fifo 0 "$uavmpc" run "$fig4" -o "$tmp/fifo"
wait $reader
[ -p "$tmp/fifo" ] && ok || bad "fifo: the FIFO was replaced by a regular file"
check fifo-reference 0 "$uavmpc" run "$fig4" -o "$tmp/regular.csv"
cmp -s "$tmp/from_fifo" "$tmp/regular.csv" && ok || bad "fifo: the reader got other bytes than the regular file"
# A character device: /dev/null, both outputs at once (harmless), stays a device.
check devnull 0 "$uavmpc" run "$fig4" -o /dev/null --summary /dev/null
[ -c /dev/null ] && ok || bad "devnull: /dev/null is no longer a character device"

# An output that is an input is refused (exit 2), also through a symbolic or hard link; the input survives.
check out-is-input 2 "$uavmpc" run "$fig4" -o "$fig4";           contains out-is-input "$tmp/err" "is the input file"
ln -s "$fig4" "$tmp/link.yaml"; ln "$fig4" "$tmp/hard.yaml"
check out-is-input-symlink 2 "$uavmpc" run "$fig4" -o "$tmp/link.yaml"
check out-is-input-hardlink 2 "$uavmpc" run "$fig4" --summary "$tmp/hard.yaml"
check out-is-input-relative 2 bash -c "cd '$tmp' && '$uavmpc' run s.yaml -o ./../$(basename "$tmp")/s.yaml"
cmp -s "$fig4" "$tmp/s.orig" && ok || bad "out-is-input: the scenario was modified"
# A table file the scenario reads is an input too.
mkdir "$tmp/tab"
printf 't,p\n0,0\n1,5\n6,5\n' >"$tmp/tab/ref.csv"
sed 's/^  p: {type: step.*$/  p: {type: table, file: ref.csv, column: p}/' "$src/configs/paper_fig4.yaml" >"$tmp/tab/s.yaml"
grep -q "type: table" "$tmp/tab/s.yaml" && ok || bad "table: the test scenario was not made"
check table-runs 0 "$uavmpc" run "$tmp/tab/s.yaml" -o "$tmp/tab/out.csv"
check out-is-table 2 "$uavmpc" run "$tmp/tab/s.yaml" -o "$tmp/tab/ref.csv"; contains out-is-table "$tmp/err" "ref.csv"
# Two outputs into one file, or both to stdout: refused before the run.
check same-outputs 2 "$uavmpc" run "$fig4" -o "$tmp/a.csv" --summary "$tmp/./a.csv"
check two-stdout 2 "$uavmpc" run "$fig4" -o - --summary -;        contains two-stdout "$tmp/err" "standard output"
[ -e "$tmp/a.csv" ] && bad "same-outputs: a file was written" || ok
# A directory, or a missing directory: exit 4 before the run, no output at all.
mkdir "$tmp/dir"
check out-dir 4 "$uavmpc" run "$fig4" -o "$tmp/dir";              contains out-dir "$tmp/err" "is a directory"
check summary-unwritable 4 "$uavmpc" run "$fig4" -o "$tmp/t.csv" --summary "$tmp/none/s.json"
[ -e "$tmp/t.csv" ] && bad "summary-unwritable: the trace was written although the summary failed" || ok
# Replacing a regular file keeps its permission bits and follows a link to it.
"$uavmpc" run "$fig4" -o "$tmp/keep.csv" >/dev/null 2>&1; chmod 640 "$tmp/keep.csv"; ln -s keep.csv "$tmp/keep-link.csv"
check through-link 0 "$uavmpc" run "$fig4" -o "$tmp/keep-link.csv" --set controller.move_weight=2
[ -L "$tmp/keep-link.csv" ] && ok || bad "through-link: the link was replaced"
[ "$(stat -c %a "$tmp/keep.csv")" = 640 ] && ok || bad "through-link: mode $(stat -c %a "$tmp/keep.csv"), expected 640"
cmp -s "$tmp/keep.csv" "$tmp/regular.csv" && bad "through-link: the target was not rewritten" || ok
ls "$tmp" | grep -q '\.tmp-' && bad "a temporary file was left: $(ls "$tmp")" || ok

# --- Hostile inputs: a clear error (exit 2, or 3 for a run that diverges), never a crash or exit 70 --
# An absurd list index in --set (std::stoul threw out_of_range: exit 70).
check set-huge-index 2 "$uavmpc" run "$fig4" --set plant.inputs.99999999999999999999.unit=rad -o "$tmp/x.csv"
contains set-huge-index "$tmp/err" "--set plant.inputs.99999999999999999999.unit=rad: plant.inputs: has no element"
# An unknown constraint signal made by --set is located at the --set text.
check set-unknown-constraint 2 "$uavmpc" validate "$fig4" --set controller.constraints.foo.min=1
contains set-unknown-constraint "$tmp/err" "error: --set controller.constraints.foo.min=1: controller.constraints.foo: unknown signal"
# A 100 kB value (one argument holds at most 128 kB) is not echoed back whole.
check huge-value 2 "$uavmpc" validate "$fig4" --set "controller.type=$(head -c 100000 /dev/zero | tr '\0' x)"
[ "$(wc -c <"$tmp/err")" -lt 2000 ] && ok || bad "huge-value: the error is $(wc -c <"$tmp/err") bytes long"
# Dead times that overflowed an int (a wild heap write): refused at load.
for d in 1e9 2147483647 1e308; do
  check dead-time-$d 2 "$uavmpc" run "$fig4" --set plant.transfer_function.dead_time=$d -o "$tmp/x.csv"
done
# A huge Laguerre pole: the quadrature count overflowed an int; now a design error.
check laguerre-huge-pole 2 "$uavmpc" run "$src/configs/laguerre_roll_angle.yaml" --set controller.pole=1e14 -o "$tmp/x.csv"
contains laguerre-huge-pole "$tmp/err" "the quadrature would need more than 10^5 intervals"
# A diverging loop (run health, docs/robustness.md) ends with exit 6 and says when and where, on
# both integrators, before inf or NaN reach the numerics; the trace and summary up to then are
# written, the summary says "diverged".
for m in zoh bdf; do
  check diverges-$m 6 "$uavmpc" run "$fig4" --set simulation.duration=200 --set "plant.transfer_function.denominator=[-0.0502, 1]" \
    --set simulation.integrator.method=$m -o "$tmp/div-$m.csv" --summary "$tmp/div-$m.json"
  contains diverges-$m "$tmp/err" "diverged: $fig4: the closed loop diverged at t = "
  contains diverges-$m "$tmp/err" "simulation.divergence_bound = 1e+08"
  contains diverges-$m "$tmp/div-$m.json" '"run_status": "diverged"'
  last=$(tail -n 1 "$tmp/div-$m.csv" | cut -d, -f1)
  awk -v t="$last" 'BEGIN { exit !(t > 0 && t < 10) }' && ok || bad "diverges-$m: the trace ends at t = $last, expected early"
done
# The bound is the scenario's: a lower one trips earlier; a healthy run says "ok".
check diverges-bound 6 "$uavmpc" run "$fig4" --set "plant.transfer_function.denominator=[-0.0502, 1]" \
  --set simulation.divergence_bound=100 -o "$tmp/div-b.csv"
contains diverges-bound "$tmp/err" "|value| > simulation.divergence_bound = 100"
check healthy 0 "$uavmpc" run "$fig4" -o "$tmp/ok.csv" --summary "$tmp/ok.json"
contains healthy "$tmp/ok.json" '"run_status": "ok"'
# A sweep records a diverged point as "diverged", never "ok", with its message; --resume keeps it.
# (the controller's model fixed, the plant's gain sign swept: the second point is unstable)
check sweep-diverged 0 "$uavmpc" sweep "$fig4" --set "controller.model={transfer_function: {numerator: [1.1965], denominator: [0.0502, 1]}}" \
  --grid "plant.transfer_function.numerator=[1.1965];[-1.1965]" -o "$tmp/divsweep"
[ "$(csv_col "$tmp/divsweep/summary.csv" status | tr '\n' ' ')" = "ok diverged " ] && ok || bad "sweep-diverged: statuses $(csv_col "$tmp/divsweep/summary.csv" status | tr '\n' ' ')"
[ "$(csv_col "$tmp/divsweep/summary.csv" exit_code | tr '\n' ' ')" = "0 6 " ] && ok || bad "sweep-diverged: exit codes"
grep -q "diverged: the closed loop diverged at t = " "$tmp/divsweep/summary.csv" && ok || bad "sweep-diverged: no message in the table"
contains sweep-diverged "$tmp/err" "0 failed and 1 diverged"
check collect-diverged 0 "$uavmpc" collect "$tmp/divsweep" -o "$tmp/divsweep/again.csv"
[ "$(csv_col "$tmp/divsweep/again.csv" status | tr '\n' ' ')" = "ok diverged " ] && ok || bad "collect-diverged: statuses"
# Sizes: a scenario file over the size limit is refused before it is read; so is a list over the
# list limit (yaml-cpp took 1.45 GB for a 10^6-element list).
{ cat "$fig4"; printf '# %s\n' "$(head -c 4200000 /dev/zero | tr '\0' x)"; } >"$tmp/big.yaml"
check file-too-large 2 "$uavmpc" validate "$tmp/big.yaml";   contains file-too-large "$tmp/err" "the file has more than 4194304 bytes"
{ cat "$fig4"; printf 'extra: [%s0]\n' "$(yes 0, | head -n 100001 | tr -d '\n')"; } >"$tmp/list.yaml"
check list-too-long 2 "$uavmpc" validate "$tmp/list.yaml";   contains list-too-long "$tmp/err" "a list has at most 100000"
check scenario-is-dir 2 "$uavmpc" validate "$tmp";            contains scenario-is-dir "$tmp/err" "is a directory"

# --- --print-config is idempotent for every shipped scenario and the fuzzer's regression inputs
# (its first findings: an output without a reference was emitted as 0, which reads back as a
# constant and is emitted otherwise; an unset optional state name was emitted as "").
cp -r "$src/configs" "$tmp/configs"   # a copy: table paths are relative to the scenario
cp "$src"/tests/fuzz/regressions/*.yaml "$tmp/configs/long/"   # and the fuzzer's round-trip findings
for f in "$tmp"/configs/*.yaml "$tmp"/configs/long/*.yaml; do
  "$uavmpc" run "$f" --print-config >"$tmp/e1.yaml" 2>/dev/null || { bad "print-config: $f"; continue; }
  cp "$tmp/e1.yaml" "$(dirname "$f")/.roundtrip.yaml"
  "$uavmpc" run "$(dirname "$f")/.roundtrip.yaml" --print-config >"$tmp/e2.yaml" 2>/dev/null
  cmp -s "$tmp/e1.yaml" "$tmp/e2.yaml" && ok || { bad "print-config is not idempotent for $f"; diff "$tmp/e1.yaml" "$tmp/e2.yaml" | head -5; }
done

# --- Determinism and crash safety --------------------------------------------------------------
# strip_timing JSON: the summary without its documented wall-clock fields (controller_step_time_us).
strip_timing() { python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); j.pop("controller_step_time_us",None); print(json.dumps(j,sort_keys=True))' "$1"; }
# untimed CSV: summary.csv without the columns of those fields.
untimed() { python3 -c '
import csv,sys
rows=list(csv.reader(open(sys.argv[1])))
keep=[i for i,h in enumerate(rows[0]) if "time_us" not in h]
for r in rows: print(",".join(r[i] for i in keep))' "$1"; }
turb=$src/configs/mission_route_mpc_turbulent.yaml   # turbulence + sensor noise from the seed
for k in 1 2; do  # the same command line in two directories (the summary records it)
  mkdir "$tmp/det$k"
  (cd "$tmp/det$k" && "$uavmpc" run "$turb" --set seed=7 --set simulation.duration=30 -o det.csv --summary det.json) >/dev/null 2>&1
done
[ -s "$tmp/det1/det.csv" ] && cmp -s "$tmp/det1/det.csv" "$tmp/det2/det.csv" && ok || bad "determinism: two runs of seed 7 differ"
[ "$(strip_timing "$tmp/det1/det.json")" = "$(strip_timing "$tmp/det2/det.json")" ] && ok || bad "determinism: two summaries differ"
"$uavmpc" run "$turb" --set seed=8 --set simulation.duration=30 -o "$tmp/det8.csv" >/dev/null 2>&1
cmp -s "$tmp/det1/det.csv" "$tmp/det8.csv" && bad "determinism: seeds 7 and 8 gave the same trace" || ok
# Across -j levels: the same traces byte for byte, the same summary table.
grid=(--grid seed=1,2,3,4 --set simulation.duration=10)
check sweep-j1 0 "$uavmpc" sweep "$turb" "${grid[@]}" -j 1 -o "$tmp/j1"
check sweep-j2 0 "$uavmpc" sweep "$turb" "${grid[@]}" -j 2 -o "$tmp/j2"
for p in 0000 0001 0002 0003; do
  cmp -s "$tmp/j1/points/$p/trace.csv" "$tmp/j2/points/$p/trace.csv" && ok || bad "determinism: point $p differs between -j 1 and -j 2"
done
[ "$(untimed "$tmp/j1/summary.csv")" = "$(untimed "$tmp/j2/summary.csv")" ] && ok || bad "determinism: summary.csv differs between -j 1 and -j 2"
# kill -9 of a run: the outputs are either absent or whole (never truncated under the final name).
long=$src/configs/long/trainer60_bank_mpc_600s.yaml
slow=(--set simulation.integrator.method=bdf)   # about 6 s: the kill lands mid-run
"$uavmpc" run "$long" "${slow[@]}" --set simulation.duration=60 -o "$tmp/ref60.csv" >/dev/null 2>&1
"$uavmpc" run "$long" "${slow[@]}" --set simulation.duration=60 -o "$tmp/k.csv" --summary "$tmp/k.json" >/dev/null 2>&1 &
victim=$!
sleep 0.3; kill -9 $victim 2>/dev/null; wait $victim 2>/dev/null
if [ -e "$tmp/k.csv" ]; then cmp -s "$tmp/k.csv" "$tmp/ref60.csv" && ok || bad "kill -9: a truncated trace under its final name"; else ok; fi
[ -e "$tmp/k.json" ] && [ ! -e "$tmp/k.csv" ] && bad "kill -9: the summary without the trace" || ok
# kill -9 of a sweep, then --resume: the same summary as the sweep that was never interrupted.
# Each point about 0.6 s (release build, 2 cores): the kill at 1.2 s and the --timeout of 1 s cut the
# six-point sweep early on any machine this runs on (10 s points finished inside the limit).
sgrid=(--grid seed=1:1:6 --set simulation.duration=60 --set simulation.integrator.method=bdf)
check sweep-whole 0 "$uavmpc" sweep "$turb" "${sgrid[@]}" -j 1 -o "$tmp/whole"
"$uavmpc" sweep "$turb" "${sgrid[@]}" -j 1 -o "$tmp/cut" >/dev/null 2>&1 &
victim=$!
sleep 1.2; kill -9 $victim 2>/dev/null; wait $victim 2>/dev/null
for f in "$tmp"/cut/points/*/trace.csv; do
  [ -e "$f" ] || continue
  cmp -s "$f" "$tmp/whole/points/$(basename "$(dirname "$f")")/trace.csv" && ok || bad "kill -9 sweep: a truncated $f"
done
check sweep-resume-after-kill 0 "$uavmpc" sweep "$turb" "${sgrid[@]}" -j 1 -o "$tmp/cut" --resume
[ "$(untimed "$tmp/cut/summary.csv")" = "$(untimed "$tmp/whole/summary.csv")" ] && ok || bad "kill -9 sweep: --resume gave another summary"

# --- --timeout: exit 124, nothing under a final name, no temporary left -------------------------
check timeout-run 124 "$uavmpc" run "$long" "${slow[@]}" -o "$tmp/to.csv" --summary "$tmp/to.json" --timeout 0.3
contains timeout-run "$tmp/err" "the time limit of 0.3 s (--timeout) was reached; no output was written"
[ -e "$tmp/to.csv" ] || [ -e "$tmp/to.json" ] && bad "timeout-run: an output was written" || ok
check timeout-tune 124 "$uavmpc" tune "$long" "${slow[@]}" --param controller.move_weight=0.01:10:log --minimize phi.iae \
  --report "$tmp/tr.json" -o "$tmp/tuned.yaml" --timeout 0.3
[ -e "$tmp/tr.json" ] || [ -e "$tmp/tuned.yaml" ] && bad "timeout-tune: an output was written" || ok
check timeout-sweep 124 "$uavmpc" sweep "$turb" "${sgrid[@]}" -j 1 -o "$tmp/tcut" --timeout 1
contains timeout-sweep "$tmp/err" "--resume continues the sweep"
check timeout-sweep-resume 0 "$uavmpc" sweep "$turb" "${sgrid[@]}" -j 1 -o "$tmp/tcut" --resume
[ "$(untimed "$tmp/tcut/summary.csv")" = "$(untimed "$tmp/whole/summary.csv")" ] && ok || bad "timeout-sweep: --resume gave another summary"
# No temporary is left anywhere, not even by the kill -9 of the run and of the sweep above: outputs
# are staged in unnamed files (O_TMPFILE) that get a name only in the commit (lib/io/staged_file.hpp).
left=$(find "$tmp" -name '*.tmp-*')
[ -n "$left" ] && bad "temporary files left: $left" || ok

# --- --max-memory: what a run holds that grows with its length ---------------------------------
# `run` streams the trace to its file and spills the summary's record (docs/performance.md), so
# the ten-minute mission holds nothing that grows with it and fits a 5 MB budget; what still grows,
# the disturbance inputs sampled over the run (turbulence), is refused before the run starts.
check max-memory-streamed 0 "$uavmpc" run "$long" -o "$tmp/mm.csv" --summary "$tmp/mm.json" --max-memory 5
turb=$src/configs/paper_fig4_turbulence.yaml
check max-memory 2 "$uavmpc" run "$turb" --set simulation.duration=20000 -o "$tmp/mm2.csv" --max-memory 1
contains max-memory "$tmp/err" "the run would hold 16 MB of disturbance samples in memory, above the budget of 1 MB"
[ -e "$tmp/mm2.csv" ] && bad "max-memory: an output was written" || ok
check max-memory-enough 0 "$uavmpc" run "$turb" --set simulation.duration=600 -o "$tmp/mm2.csv" --max-memory 1
check max-memory-sweep 0 "$uavmpc" sweep "$turb" --grid simulation.duration=6,60000 --max-memory 1 -o "$tmp/mms"
[ "$(csv_col "$tmp/mms/summary.csv" exit_code | tr '\n' ' ')" = "0 2 " ] && ok || bad "max-memory-sweep: exit codes $(csv_col "$tmp/mms/summary.csv" exit_code | tr '\n' ' ')"

echo "reliability: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
