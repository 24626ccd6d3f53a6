#!/usr/bin/env bash
# Faults mid-run from the command line (issue 13, item 4): the degraded missions beside the nominal
# one with compare, a sweep over the fault time and its detection, the fault columns of the trace,
# --set on the faults block, and --print-config carrying it.
#   fault_tests.sh UAVMPC SOURCE_DIR
set -u
uavmpc=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli/checks.sh"
stuck=$src/configs/trainer60_bank_mpc_aileron_stuck.yaml
dropout=$src/configs/trainer60_bank_mpc_phi_dropout.yaml

# compare: the nominal mission (faults removed) and the undetected fault beside the detected one.
check compare-faults 0 "$uavmpc" compare "$stuck" --variant 'nominal:faults={}' \
  --variant 'undetected:faults.delta_a.detected=false' --kpi phi.iae --no-plot -o "$tmp/cmp"
iae=$(awk '$1 == "phi.iae" { print $2, $3, $4 }' "$tmp/out")
read -r told nominal blind <<<"$iae"
awk -v t="$told" -v n="$nominal" -v b="$blind" 'BEGIN { exit !(n < t && t < b) }' && ok ||
  bad "compare-faults: phi.iae nominal < detected < undetected fails: $iae"
# The nominal column's scenario has no faults; the others keep theirs.
lacks compare-nominal-scenario "$tmp/cmp/nominal/scenario.yaml" "faults:"
contains compare-undetected-scenario "$tmp/cmp/undetected/scenario.yaml" "detected: false"

# The trace's fault column: 0 before t_f, 1 after, 2 from the detection; never 2 when undetected.
check run-stuck 0 "$uavmpc" run "$stuck" -o "$tmp/s.csv"
[ "$(csv_col "$tmp/s.csv" fault_delta_a | uniq | tr '\n' ' ')" = "0 1 2 " ] && ok || bad "run-stuck: fault column $(csv_col "$tmp/s.csv" fault_delta_a | uniq | tr '\n' ' ')"
check run-undetected 0 "$uavmpc" run "$stuck" --set faults.delta_a.detected=false -o "$tmp/u.csv"
[ "$(csv_col "$tmp/u.csv" fault_delta_a | uniq | tr '\n' ' ')" = "0 1 " ] && ok || bad "run-undetected: fault column $(csv_col "$tmp/u.csv" fault_delta_a | uniq | tr '\n' ' ')"

# --set retypes the fault: a floating aileron applies 0 from t_f on, whatever the command.
check run-float 0 "$uavmpc" run "$stuck" --set faults.delta_a.type=float -o "$tmp/f.csv"
[ "$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "t") t = i; if ($i == "ua_delta_a") a = i }; next }
  $t >= 3 && $a != 0 { n++ } END { print n + 0 }' "$tmp/f.csv")" = 0 ] && ok || bad "run-float: the aileron applies a nonzero input after t_f"
# ... and a jam at a given position needs the position.
check set-stuck-no-position 2 "$uavmpc" run "$stuck" --set faults.delta_a.type=stuck -o "$tmp/x.csv"
contains set-stuck-no-position "$tmp/err" "faults.delta_a.position: is required with type stuck"
[ -e "$tmp/x.csv" ] && bad "set-stuck-no-position: a trace was written" || ok

# A sweep over the fault time and the detection: every point ok, one row each.
check sweep-faults 0 "$uavmpc" sweep "$dropout" --grid faults.phi.time=2,4 --grid faults.phi.detected=true,false \
  --no-traces -j 2 -o "$tmp/sw"
[ "$(csv_col "$tmp/sw/summary.csv" status | sort | uniq -c | awk '{ print $1, $2 }')" = "4 ok" ] && ok || bad "sweep-faults: statuses $(csv_col "$tmp/sw/summary.csv" status | tr '\n' ' ')"

# --print-config carries the block (and its default reading), and reruns to the same trace.
check print-config 0 "$uavmpc" run "$dropout" --print-config
contains print-config "$tmp/out" "faults:"
contains print-config "$tmp/out" "reading: 0"
cp "$tmp/out" "$tmp/effective.yaml"
check run-effective 0 "$uavmpc" run "$tmp/effective.yaml" -o "$tmp/e.csv"
check run-dropout 0 "$uavmpc" run "$dropout" -o "$tmp/d.csv"
cmp -s "$tmp/e.csv" "$tmp/d.csv" && ok || bad "print-config: the effective scenario flies another trace"

# validate says what each fault does and what the detection reconfigures.
check validate-stuck 0 "$uavmpc" validate "$stuck"
contains validate-stuck "$tmp/out" "fault delta_a: hold from 3 s; detected at 3.1 s: the MPC switches to its variant designed with delta_a's effectiveness 0, the Kalman filter is fed the surface's position"
check validate-dropout 0 "$uavmpc" validate "$dropout" --set faults.r.type=bias --set faults.r.bias=0.01 --set faults.r.time=5
contains validate-dropout "$tmp/out" "fault phi: dropout (reads 0) from 3 s; detected at 3 s: the Kalman filter continues on r, p; the controller receives its estimate of phi"
contains validate-dropout "$tmp/out" "fault r: bias +0.01 from 5 s; not detected (the loop flies it unannounced)"

echo "faults: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
