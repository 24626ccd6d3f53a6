#!/usr/bin/env bash
# uavmpc tune: help, usage errors (exit 64, a message, no output files), a feasible and an infeasible
# problem on paper_fig4, the tuned scenario reproducing the reported objective through `uavmpc run`,
# determinism, a frequency-domain requirement. Few evaluations: the suite also runs under ASan.
#   tune_tests.sh UAVMPC SOURCE_DIR FORWARDS(0|1: uavmpc hands tune to uavmpc-tune, UAVMPC_STATIC_PIE)
set -u
uavmpc=$1; src=$2; forwards=${3:-0}
fig4=$src/configs/paper_fig4.yaml
tmp=$(cd "$(mktemp -d)" && pwd -P); trap 'rm -rf "$tmp"' EXIT  # pwd -P: the tool names real paths
. "$(dirname "$0")/checks.sh"  # pass/fail counters, check, contains, lacks
json() {  # json FILE PYTHON-EXPR: prints the expression of the parsed JSON j
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print($2)" "$1"
}

check help 0 "$uavmpc" tune --help
for opt in --param --minimize --require --algorithm --max-evals --report --history; do contains help "$tmp/out" "$opt"; done

# --- usage errors: exit 64, a message naming the problem, no output files ---
out=$tmp/u
usage() {  # usage NAME MESSAGE ARGS...
  local name=$1 msg=$2; shift 2
  rm -rf "$out"; mkdir -p "$out"
  check "$name" 64 "$uavmpc" tune "$fig4" -o "$out/t.yaml" --report "$out/r.json" --history "$out/h.csv" "$@"
  contains "$name" "$tmp/err" "$msg"
  [ -z "$(ls -A "$out")" ] && ok || { bad "$name: wrote $(ls "$out")"; }
}
mw=controller.move_weight=0.01:10:log
usage unknown-key "controller.no_such_key: unknown key" --param controller.no_such_key=0:1 --minimize p.iae
usage non-numeric "controller.type is not numeric" --param controller.type=0:1 --minimize p.iae
usage lo-ge-hi "LO must be below HI" --param controller.move_weight=2:1 --minimize p.iae
usage log-lo "a log scale needs LO > 0" --param controller.move_weight=0:1:log --minimize p.iae
usage start-outside "outside [LO, HI]" --param controller.move_weight=1:2@3 --minimize p.iae
usage bad-requirement "must read METRIC<=VALUE or METRIC>=VALUE" --param "$mw" --minimize p.iae --require "p.overshoot_percent<2"
usage bad-bound "not a finite number" --param "$mw" --minimize p.iae --require "p.overshoot_percent<=two"
usage unknown-metric "unknown metric 'p.iea' (available: " --param "$mw" --minimize p.iea
contains unknown-metric-lists "$tmp/err" "p.overshoot_percent"
contains unknown-metric-lists "$tmp/err" "margins.gain_margin_db"
usage unknown-requirement-metric "unknown metric 'p.nope'" --param "$mw" --minimize p.iae --require "p.nope<=1"
usage unknown-algorithm "unknown algorithm 'lbfgs' (available: cobyla, bobyqa, neldermead, sbplx)" --param "$mw" --minimize p.iae --algorithm lbfgs
usage no-constraints "takes no constraints" --param "$mw" --minimize p.iae --algorithm bobyqa --require "p.overshoot_percent<=2"
usage max-evals "--max-evals must be at least 1" --param "$mw" --minimize p.iae --max-evals 0
usage duplicate "is given twice" --param "$mw" --param controller.move_weight=1:2 --minimize p.iae
check no-param 64 "$uavmpc" tune "$fig4" --minimize p.iae
check missing-scenario 2 "$uavmpc" tune "$tmp/none.yaml" --param "$mw" --minimize p.iae

# --- a feasible problem: the largest aileron move ≤ 4 deg is active (near move_weight 0.49) ---
t=$tmp/t
mkdir -p "$t"
check tune 0 "$uavmpc" tune "$fig4" --param "$mw" --minimize p.iae --require "p.overshoot_percent<=2" \
  --require "delta_a.largest_move<=4" --max-evals 30 -o "$t/tuned.yaml" --report "$t/r.json" --history "$t/h.csv"
contains tune-stdout "$tmp/out" "cobyla (NLOPT_LN_COBYLA)"
contains tune-stdout "$tmp/out" "require delta_a.largest_move<=4: delta_a.largest_move = "
[ "$(json "$t/r.json" 'j["feasible"]')" = True ] && ok || bad "tune: report not feasible"
[ "$(json "$t/r.json" 'all(r["met"] for r in j["requirements"])')" = True ] && ok || bad "tune: a requirement not met"
[ "$(json "$t/r.json" 'j["nlopt_result"]["name"].startswith("NLOPT_")')" = True ] && ok || bad "tune: nlopt result name"
[ "$(json "$t/r.json" 'len(j["history"]) == j["evaluations"] <= 30')" = True ] && ok || bad "tune: history length"
w=$(json "$t/r.json" 'j["parameters"][0]["best"]')
python3 -c "import sys; w=float(sys.argv[1]); sys.exit(0 if 0.45 < w < 0.53 else 1)" "$w" && ok || bad "tune: best weight $w"
head -n 1 "$t/h.csv" | grep -qx 'evaluation,controller.move_weight,p.iae,p.overshoot_percent<=2,delta_a.largest_move<=4,feasible,error' \
  && ok || { bad "tune: history header"; head -n 1 "$t/h.csv"; }
[ $(( $(wc -l < "$t/h.csv") - 1 )) -eq "$(json "$t/r.json" 'j["evaluations"]')" ] && ok || bad "tune: history rows"
# `uavmpc run tuned.yaml` reproduces the best objective and the requirement (the summary's values).
check run-tuned 0 "$uavmpc" run "$t/tuned.yaml" -o "$t/trace.csv" --summary "$t/s.json"
[ "$(json "$t/s.json" 'repr(j["outputs"]["p"]["iae"])')" = "$(json "$t/r.json" 'repr(j["objective"]["best"])')" ] && ok \
  || bad "run tuned.yaml: p.iae $(json "$t/s.json" 'j["outputs"]["p"]["iae"]') != reported $(json "$t/r.json" 'j["objective"]["best"]')"
[ "$(json "$t/s.json" 'j["inputs"]["delta_a"]["largest_move"] <= 4')" = True ] && ok || bad "run tuned.yaml: largest move"
# Deterministic: the same history again; --quiet prints nothing.
check tune-again 0 "$uavmpc" tune "$fig4" --param "$mw" --minimize p.iae --require "p.overshoot_percent<=2" \
  --require "delta_a.largest_move<=4" --max-evals 30 --history "$t/h2.csv" --quiet
cmp -s "$t/h.csv" "$t/h2.csv" && ok || bad "tune: not deterministic"
[ -s "$tmp/out" ] && bad "tune --quiet printed" || ok

# --- no feasible point (the smallest largest move is 0.73 deg, at move_weight 10): exit 5, report written ---
check infeasible 5 "$uavmpc" tune "$fig4" --param "$mw" --minimize p.iae --require "delta_a.largest_move<=0.1" \
  --max-evals 8 --report "$t/r5.json" -o "$t/t5.yaml"
contains infeasible "$tmp/out" "NO evaluated point meets every requirement"
[ "$(json "$t/r5.json" 'j["feasible"]')" = False ] && ok || bad "infeasible: report says feasible"
[ -s "$t/t5.yaml" ] && ok || bad "infeasible: the least-violating point's scenario not written"

# --- a point that fails is recorded and skipped: the prediction horizon below the control horizon (5) ---
check failing-points 0 "$uavmpc" tune "$fig4" --param controller.prediction_horizon=1:60@3 --minimize p.iae \
  --algorithm neldermead --max-evals 6 --report "$t/rf.json"
[ "$(json "$t/rf.json" 'j["history"][0]["feasible"] is False and "control_horizon" in j["history"][0]["error"]')" = True ] && ok \
  || { bad "failing point not recorded"; json "$t/rf.json" 'j["history"][0]'; }
[ "$(json "$t/rf.json" 'j["parameters"][0]["integer"]')" = True ] && ok || bad "prediction_horizon not integer"

# --- --maximize: the reported best is the largest objective of the history (NLopt minimises its negative) ---
check maximize 0 "$uavmpc" tune "$fig4" --param controller.move_weight=0.1:10:log --maximize margins.gain_margin_db \
  --algorithm bobyqa --max-evals 2 --report "$t/rx.json"
contains maximize "$tmp/out" "maximise margins.gain_margin_db = "
[ "$(json "$t/rx.json" 'j["objective"]["sense"] == "maximize" and j["objective"]["best"] == max(h["objective"] for h in j["history"])')" = True ] \
  && ok || bad "maximize: the best is not the largest gain margin"
usage both-senses "exactly one of --minimize METRIC and --maximize METRIC" --param "$mw" --minimize p.iae --maximize p.iae
usage no-sense "exactly one of --minimize METRIC and --maximize METRIC" --param "$mw"

# --- a frequency-domain requirement (the analysis runs per evaluation: few of them) ---
check margins 0 "$uavmpc" tune "$fig4" --param "$mw" --minimize p.iae --require "margins.gain_margin_db>=8" \
  --max-evals 2 --report "$t/rm.json"
[ "$(json "$t/rm.json" 'j["requirements"][0]["value"] >= 8')" = True ] && ok || bad "margins requirement"

# The static-PIE tool (UAVMPC_STATIC_PIE) runs tune in uavmpc-tune beside it: with the tool alone
# in a directory, tune says what is missing (exit 69, nothing written), and the other commands run.
if [ "$forwards" = 1 ]; then
  mkdir -p "$tmp/alone" && cp "$uavmpc" "$tmp/alone/uavmpc"
  check helper-missing 69 "$tmp/alone/uavmpc" tune "$fig4" --param "$mw" --minimize p.iae -o "$tmp/alone/t.yaml"
  contains helper-missing "$tmp/err" "uavmpc tune runs $tmp/alone/uavmpc-tune"
  contains helper-missing "$tmp/err" "No such file or directory"
  [ ! -e "$tmp/alone/t.yaml" ] && ok || bad "helper-missing: wrote t.yaml"
  check alone-run 0 "$tmp/alone/uavmpc" run "$fig4" -o "$tmp/alone/trace.csv"
  # Through a symbolic link elsewhere, the helper is still found beside the real executable.
  ln -s "$(cd "$(dirname "$uavmpc")" && pwd -P)/$(basename "$uavmpc")" "$tmp/alone/link"
  check helper-via-link 0 "$tmp/alone/link" tune --help
  contains helper-via-link "$tmp/out" "--param"
  # A copy of the static tool installed as uavmpc-tune would hand tune over again: refused.
  cp "$uavmpc" "$tmp/alone/uavmpc-tune"
  check helper-is-a-copy 69 "$tmp/alone/uavmpc" tune --help
  contains helper-is-a-copy "$tmp/err" "hands tune over again"
  # The helper parses exactly what was typed: `--` before the scenario, options after it.
  check helper-double-dash 0 "$uavmpc" tune --param "$mw" --minimize p.iae --max-evals 1 -o "$tmp/dd.yaml" -- "$fig4"
  [ -s "$tmp/dd.yaml" ] && ok || bad "helper-double-dash: no tuned scenario"
fi

echo "tune tests: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
