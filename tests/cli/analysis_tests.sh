#!/usr/bin/env bash
# End-to-end tests of `uavmpc analyze` and `uavmpc metrics` (issue 6), and the run summary's indices.
#   analysis_tests.sh UAVMPC SOURCE_DIR
set -u
uavmpc=$1; src=$2
fig4=$src/configs/paper_fig4.yaml
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
check() {  # check NAME EXPECTED_RC COMMAND...  (stdout in $tmp/out, stderr in $tmp/err)
  local name=$1 want=$2; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" -eq "$want" ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL $name: exit $rc, expected $want"; cat "$tmp/out" "$tmp/err"; fi
}
contains() {  # contains NAME TEXT: the last command's stdout+stderr contains TEXT
  if cat "$tmp/out" "$tmp/err" | grep -qF -- "$2"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL $1: output lacks '$2'"; cat "$tmp/out" "$tmp/err"; fi
}
jq_num() {  # jq_num NAME FILE PYTHON-EXPR LO HI: a number in the JSON within [LO, HI]
  local name=$1 file=$2 expr=$3 lo=$4 hi=$5
  if python3 - "$file" "$expr" "$lo" "$hi" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
v = eval(sys.argv[2], {"j": j})
sys.exit(0 if v is not None and float(sys.argv[3]) <= float(v) <= float(sys.argv[4]) else 1)
PY
  then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL $name: $expr not in [$lo, $hi]"; fi
}

# analyze: tables.
check analyze 0 "$uavmpc" analyze "$fig4"
contains analyze "Time-domain indices (on the dense output"
contains analyze "Loop margins"
contains analyze "MIL-F-9490D"
contains analyze "Closed-loop poles"
contains analyze "0.217253 ± 0.0301"
# analyze --json: the same content, parseable.
check analyze-json 0 "$uavmpc" analyze "$fig4" --json
cp "$tmp/out" "$tmp/a.json"
jq_num gm "$tmp/a.json" 'j["linear"]["loops"][0]["gain_margin_db"]' 10.6 10.8
jq_num pm "$tmp/a.json" 'j["linear"]["loops"][0]["phase_margin_deg"]' 69.5 70.0
jq_num dm "$tmp/a.json" 'j["linear"]["loops"][0]["delay_margin_samples"]' 1.8 1.95
jq_num poles "$tmp/a.json" 'j["linear"]["closed_loop_poles_at_origin"]' 60 60
jq_num rise "$tmp/a.json" 'j["time_domain"]["outputs"]["p"]["rise_time"]' 0.20 0.21
jq_num dense "$tmp/a.json" 'j["time_domain"]["dense_output"]["subdivisions"]' 10 10
jq_num sampled "$tmp/a.json" 'j["time_domain"]["outputs"]["p"]["at_samples"]["rise_time"]' 0.2 0.22
jq_num stable "$tmp/a.json" '1 if j["linear"]["closed_loop_stable"] else 0' 1 1
# --set reaches the analysis: a finer dense grid; a longer horizon adds dead-beat poles only.
check analyze-set 0 "$uavmpc" analyze "$fig4" --json --set output.dense_subdivisions=50
jq_num dense50 "$tmp/out" 'j["time_domain"]["dense_output"]["points"]' 3001 3001
check analyze-bad-set 2 "$uavmpc" analyze "$fig4" --set output.dense_subdivisions=0
contains analyze-bad-set "output.dense_subdivisions: must be between 1 and 1000"
# Constraints: saturation time and violations are reported; the linear analysis says what it is.
check analyze-constrained 0 "$uavmpc" analyze "$src/configs/paper_fig4_constrained.yaml" --json
cp "$tmp/out" "$tmp/c.json"
jq_num saturation "$tmp/c.json" 'j["time_domain"]["inputs"]["delta_a"]["time_in_saturation"]' 0.0 6.0
jq_num umax "$tmp/c.json" 'j["time_domain"]["inputs"]["delta_a"]["limits"]["max"]["largest_violation"]' 0 0
jq_num move "$tmp/c.json" 'j["time_domain"]["inputs"]["delta_a"]["limits"]["move_max"]["violation_samples"]' 0 0
check analyze-output-limit 0 "$uavmpc" analyze "$src/configs/paper_fig4_output_limit.yaml" --json
jq_num ylimit "$tmp/out" 'j["time_domain"]["outputs"]["p"]["limits"]["max"]["limit"]' 4.8 4.8
# Flying qualities on the eq. 48 lateral model (open loop, declared states).
cat > "$tmp/lateral.yaml" <<'YAML'
name: lateral_eq48
plant:
  state_space:
    A: [[-0.7724, 0, -18.9671, 9.0867], [1.9247, -19.9149, 7.7565, 0], [69.1314, -23.8689, -2.5966, 0], [0, 1, 0, 0]]
    B: [[0], [-23.8289], [-11.7532], [0]]
    C: [[0, 1, 0, 0]]
  inputs: [{name: delta_a, unit: rad}]
  outputs: [{name: p, unit: rad/s}]
  states: [{name: v, unit: m/s}, {name: p, unit: rad/s}, {name: r, unit: rad/s}, {name: phi, unit: rad}]
simulation: {duration: 2, sample_time: 0.01}
controller: {type: dmc, model_horizon: 100, prediction_horizon: 20, control_horizon: 2}
references: {p: 0.5}
analysis:
  flying_qualities: {category: B, states: {v: v, p: p, r: r, phi: phi}}
YAML
check fq 0 "$uavmpc" analyze "$tmp/lateral.yaml" --json
cp "$tmp/out" "$tmp/fq.json"
jq_num fq-roll "$tmp/fq.json" 'j["flying_qualities"]["open_loop"]["roll_mode"]["time_constant"]' 0.0565 0.0575
jq_num fq-spiral "$tmp/fq.json" 'j["flying_qualities"]["open_loop"]["spiral"]["time_to_double"]' 3.61 3.63
jq_num fq-spiral-level "$tmp/fq.json" 'j["flying_qualities"]["open_loop"]["spiral"]["level"]' 4 4
jq_num fq-dr-level "$tmp/fq.json" 'j["flying_qualities"]["open_loop"]["dutch_roll"]["level"]' 2 2
jq_num fq-dr-wn "$tmp/fq.json" 'j["flying_qualities"]["open_loop"]["dutch_roll"]["natural_frequency"]' 38.28 38.30
check fq-table 0 "$uavmpc" analyze "$tmp/lateral.yaml"
contains fq-table "worse than Level 3"
contains fq-table "Froude-scale"
# Time to bank: graded only when the run commands a large enough bank change (category B: 60°).
check fq-bank-small 0 "$uavmpc" analyze "$tmp/lateral.yaml" --json
jq_num fq-bank-small-level "$tmp/out" 'j["flying_qualities"]["time_to_bank"]["level"]' 0 0
contains fq-bank-small "not graded: the run's largest bank change is 57.4"
# p = 1 rad/s held: 60° = π/3 rad after ≈ 1.047 s (perfect tracking), Level 1 needs ≤ 1.7 s.
check fq-bank 0 "$uavmpc" analyze "$tmp/lateral.yaml" --set references.p=1 --json
jq_num fq-bank-time "$tmp/out" 'j["flying_qualities"]["time_to_bank"]["time"]' 1.0 1.15
jq_num fq-bank-level "$tmp/out" 'j["flying_qualities"]["time_to_bank"]["level"]' 1 1
check fq-bad-state 2 "$uavmpc" analyze "$tmp/lateral.yaml" --set analysis.flying_qualities.states.phi=ph
contains fq-bad-state "analysis.flying_qualities.states.phi: unknown plant state 'ph'"
check fq-bad-category 2 "$uavmpc" analyze "$tmp/lateral.yaml" --set analysis.flying_qualities.category=D
contains fq-bad-category "must be A, B or C"
# The effective configuration round-trips with the new keys.
check print-config 0 "$uavmpc" run "$tmp/lateral.yaml" --print-config
cp "$tmp/out" "$tmp/eff.yaml"; contains print-config "dense_subdivisions: 10"; contains print-config "flying_qualities:"
check print-config-roundtrip 0 "$uavmpc" run "$tmp/eff.yaml" --print-config
cmp -s "$tmp/out" "$tmp/eff.yaml" && pass=$((pass+1)) || { fail=$((fail+1)); echo "FAIL: --print-config round trip"; diff "$tmp/out" "$tmp/eff.yaml"; }
check analyze-missing 2 "$uavmpc" analyze "$tmp/none.yaml"
check analyze-usage 64 "$uavmpc" analyze

# The run summary carries the indices (limits, saturation, source of the initial/final values).
check run-summary 0 "$uavmpc" run "$src/configs/paper_fig4_constrained.yaml" -o "$tmp/c.csv" --summary "$tmp/cs.json"
jq_num summary-sat "$tmp/cs.json" 'j["inputs"]["delta_a"]["time_in_saturation"]' 0.0 6.0
jq_num summary-move "$tmp/cs.json" 'j["inputs"]["delta_a"]["limits"]["move_max"]["limit"]' 1 1
jq_num summary-final "$tmp/cs.json" 'j["outputs"]["p"]["final_value"]' 5 5
check run-final 0 "$uavmpc" run "$fig4" --set "output.final_value={p: 4}" --summary "$tmp/f.json"
jq_num summary-given "$tmp/f.json" 'j["outputs"]["p"]["final_value"]' 4 4
jq_num summary-given-sse "$tmp/f.json" 'j["outputs"]["p"]["steady_state_error"]' -1.0000001 -0.9999999

# metrics: any CSV with a t column.
check run-trace 0 "$uavmpc" run "$fig4" -o "$tmp/f4.csv"
check metrics 0 "$uavmpc" metrics "$tmp/f4.csv" --output y_p --input u_delta_a
contains metrics "rise_time"; contains metrics "control effort"
check metrics-json 0 "$uavmpc" metrics "$tmp/f4.csv" --output p --json
jq_num metrics-rise "$tmp/out" 'j["rise_time"]' 0.2 0.22
jq_num metrics-final "$tmp/out" 'j["final_value"]' 5 5
# A MATLAB-style export: only t and one signal; a first-order lag y = 1 − e^{−t/T}, T = 0.5 s.
python3 -c "
import math
print('t,y')
for k in range(4001): t=k*0.001; print(f'{t},{1-math.exp(-t/0.5)!r}')" > "$tmp/matlab.csv"
check metrics-matlab 0 "$uavmpc" metrics "$tmp/matlab.csv" --output y --final 1 --json
jq_num lag-rise "$tmp/out" 'j["rise_time"]' 1.0985 1.0987
jq_num lag-settle "$tmp/out" 'j["settling_time"]' 1.9558 1.9562
jq_num lag-overshoot "$tmp/out" 'j["overshoot_percent"]' 0 0
check metrics-nan 0 "$uavmpc" metrics "$tmp/matlab.csv" --output y --final 2 --json
contains metrics-nan '"settling_time": null'
check metrics-unreadable 4 "$uavmpc" metrics "$tmp/none.csv" --output y
check metrics-no-column 64 "$uavmpc" metrics "$tmp/f4.csv" --output y_q
contains metrics-no-column "no column 'y_q'"
printf 'time,y\n0,1\n1,2\n' > "$tmp/not.csv"
check metrics-no-t 64 "$uavmpc" metrics "$tmp/not.csv" --output y
check metrics-both 64 "$uavmpc" metrics "$tmp/f4.csv" --output y_p --final 1 --reference r_p
check metrics-usage 64 "$uavmpc" metrics "$tmp/f4.csv"

# info --json shows the design for comparison with another tool (issue 15, item 6): the ZOH model
# against a Taylor series of e^{AΔt} (eq. 48, Δt = 10 ms), the move plan's first rows against the
# gain, and the DARE solution P against K = (R + ΓᵀPΓ)⁻¹ΓᵀPΦ.
check info-mpc-json 0 "$uavmpc" info "$src/configs/trainer60_bank_mpc.yaml" --json
cp "$tmp/out" "$tmp/mpc.json"
check info-lqr-json 0 "$uavmpc" info "$src/configs/trainer60_bank_lqr.yaml" --json
cp "$tmp/out" "$tmp/lqr.json"
if python3 - "$tmp/mpc.json" "$tmp/lqr.json" <<'PY'
import json, sys
mpc = json.load(open(sys.argv[1]))["controller"]; lqr = json.load(open(sys.argv[2]))["controller"]
def mul(a, b): return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))] for i in range(len(a))]
def add(a, b, s=1.0): return [[a[i][j] + s * b[i][j] for j in range(len(a[0]))] for i in range(len(a))]
def scale(a, s): return [[x * s for x in row] for row in a]
def T(a): return [list(r) for r in zip(*a)]
def inv(a):  # Gauss-Jordan, small matrices
    n = len(a); m = [list(r) + [float(i == j) for j in range(n)] for i, r in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c])); m[c], m[p] = m[p], m[c]
        d = m[c][c]; m[c] = [x / d for x in m[c]]
        for r in range(n):
            if r != c: m[r] = [x - m[r][c] * y for x, y in zip(m[r], m[c])]
    return [r[n:] for r in m]
def maxdiff(a, b): return max(abs(x - y) for ra, rb in zip(a, b) for x, y in zip(ra, rb))
A = [[-0.7724, 0, -18.9671, 9.0867], [1.9247, -19.9149, 7.7565, 0], [69.1314, -23.8689, -2.5966, 0], [0, 1, 0, 0]]
B = [[0, 2.2582], [-23.8289, 1.5015], [-11.7532, -15.2855], [0, 0]]
dm = mpc["discrete_model"]; dt = dm["sample_time"]
Phi = [[float(i == j) for j in range(4)] for i in range(4)]; term = [r[:] for r in Phi]
G = [[0.0] * 2 for _ in range(4)]; gterm = scale(B, dt)
for k in range(1, 30):
    G = add(G, gterm); gterm = scale(mul(A, gterm), dt / (k + 1))
    term = scale(mul(term, A), dt / k); Phi = add(Phi, term)
ok = maxdiff(Phi, dm["Phi"]) < 1e-12 and maxdiff(G, dm["Gamma"]) < 1e-12
plan = mpc["move_plan"]["state_gain"]
ok = ok and maxdiff(plan[:2], scale(mpc["gain"], -1.0)) < 1e-9
ptp = mpc["phi_t_phi"]; ok = ok and maxdiff(ptp, T(ptp)) < 1e-9
P, K, R = lqr["riccati_solution"], lqr["gain"], lqr["R"]
Ph, Ga = lqr["discrete_model"]["Phi"], lqr["discrete_model"]["Gamma"]
K2 = mul(inv(add(R, mul(mul(T(Ga), P), Ga))), mul(mul(T(Ga), P), Ph))
ok = ok and maxdiff(K, K2) < 1e-8 * max(abs(x) for r in K for x in r)
ok = ok and lqr["riccati_equation"] == "DARE" and "dare_residual" in lqr and "care_residual" not in lqr
sys.exit(0 if ok else 1)
PY
then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL info-json: the discrete model, move plan or Riccati solution disagrees"; fi

# The DMC model prediction in the trace (legacy ym): yhat_p = ŷ(k|k−1). With plant = model and no
# disturbance the prediction is exact (yhat_p = y_p at every sample); with the Y_d disturbance it is
# not, and y − yhat is the correction e.
check yhat-off 0 "$uavmpc" run "$fig4" -o "$tmp/y0.csv"
head -1 "$tmp/y0.csv" | grep -q yhat_ && { fail=$((fail+1)); echo "FAIL yhat-off: yhat_ columns without trace_prediction"; } || pass=$((pass+1))
for cfg in paper_fig4 paper_fig4_disturbance; do
  check yhat-$cfg 0 "$uavmpc" run "$src/configs/$cfg.yaml" --set controller.estimator.trace_prediction=true -o "$tmp/$cfg.csv"
done
if python3 - "$tmp/paper_fig4.csv" "$tmp/paper_fig4_disturbance.csv" <<'PY'
import csv, sys
def cols(f):
    rows = list(csv.DictReader(open(f)))
    return [float(r["y_p"]) for r in rows], [float(r["yhat_p"]) for r in rows]
y, yh = cols(sys.argv[1])
exact = max(abs(a - b) for a, b in zip(y, yh)) <= 1e-12
y, yh = cols(sys.argv[2])
corrected = max(abs(a - b) for a, b in zip(y, yh)) > 1e-3
sys.exit(0 if exact and corrected else 1)
PY
then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL yhat: the DMC model prediction column is wrong"; fi

# A flight-path mission is analysed on the plant it flies (was an internal error: the linear plant
# has no north/east states for the mission's hooks).
check analyze-mission 0 "$uavmpc" analyze "$src/configs/mission_route_mpc.yaml"
contains analyze-mission "provides no equivalent linear model"
check analyze-mission-l1 0 "$uavmpc" analyze "$src/configs/mission_route_l1.yaml"
contains analyze-mission-l1 "Loop margins"
# Per-manoeuvre indices (issue 14, item 4): the PID's 0 -> 30 deg -> 0 bank sequence has no net
# step (its whole-run step indices are null with a reason, never NaN in print) and two manoeuvres.
pid=$src/configs/trainer60_bank_pid.yaml
check pid-run 0 "$uavmpc" run "$pid" -o "$tmp/pid.csv" --summary "$tmp/pid.json" -v
contains pid-run-why "whole-run step indices not defined (no net step: the final value equals the initial value)"
contains pid-run-step "#2 step 0.5236 -> 0 rad at 5 s: rise"
if grep -q NaN "$tmp/err"; then fail=$((fail+1)); echo "FAIL pid-run: NaN printed"; else pass=$((pass+1)); fi
jq_num pid-maneuvers "$tmp/pid.json" 'len(j["outputs"]["phi"]["maneuvers"])' 2 2
jq_num pid-why "$tmp/pid.json" '1 if "no net step" in j["outputs"]["phi"]["not_defined"]["rise_time"] else 0' 1 1
jq_num pid-m2-start "$tmp/pid.json" 'j["outputs"]["phi"]["maneuvers"][1]["start_time"]' 5 5
jq_num pid-m2-rise "$tmp/pid.json" 'j["outputs"]["phi"]["maneuvers"][1]["rise_time"]' 0.9 1.0
# Saturation for every controller type (item 5): the PID's aileron sits at +-0.436 for 142 samples.
jq_num pid-sat "$tmp/pid.json" 'j["inputs"]["delta_a"]["time_in_saturation"]' 1.4199 1.4201
jq_num pid-sat-cmd "$tmp/pid.json" 'j["inputs"]["delta_a"]["saturation"]["command"]["max"]' 0.436 0.436
# metrics: the same manoeuvres from the trace alone; a window [5, 10] reproduces manoeuvre 2 of the
# whole trace bit for bit (the same samples, y_init = y(5 s), y_final = 0).
check pid-metrics 0 "$uavmpc" metrics "$tmp/pid.csv" --output phi --json
cp "$tmp/out" "$tmp/pm.json"
check pid-metrics-window 0 "$uavmpc" metrics "$tmp/pid.csv" --output phi --from 5 --to 10 --json
cp "$tmp/out" "$tmp/pw.json"
if python3 - "$tmp/pm.json" "$tmp/pw.json" "$tmp/pid.json" <<'PY'
import json, sys
whole, window, summary = (json.load(open(f)) for f in sys.argv[1:4])
m2 = whole["maneuvers"][1]
keys = ["rise_time", "settling_time", "overshoot_percent", "peak", "peak_time", "steady_state_error", "iae"]
same = all(m2[k] == window[k] for k in keys) and window["window"]["from"] == 5 and window["rows"] == 501
# The summary measures the manoeuvre on the dense record: the same to within a sample's share.
dense = summary["outputs"]["phi"]["maneuvers"][1]
close = abs(dense["rise_time"] - m2["rise_time"]) < 0.01 and abs(dense["overshoot_percent"] - m2["overshoot_percent"]) < 0.1
sys.exit(0 if same and close and len(whole["maneuvers"]) == 2 else 1)
PY
then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL pid-metrics-window: the window does not reproduce manoeuvre 2"; fi
check metrics-window-empty 64 "$uavmpc" metrics "$tmp/pid.csv" --output phi --from 9.999
contains metrics-window-empty "holds 1 rows of the trace"
check metrics-window-order 64 "$uavmpc" metrics "$tmp/pid.csv" --output phi --from 6 --to 5
contains metrics-window-order "--from must be below --to"
# A rate-limited actuator: the surface's rate saturation is counted (ua_ column, mean interval rate).
check rate-limited 0 "$uavmpc" run "$src/configs/avoidance_roll_light.yaml" --set actuators.delta_a.rate_max=0.5 -o "$tmp/rl.csv" --summary "$tmp/rl.json"
if python3 - "$tmp/rl.csv" "$tmp/rl.json" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
t = [float(r["t"]) for r in rows]; a = [float(r["ua_delta_a"]) for r in rows]
n = sum(1 for k in range(len(t) - 1) if abs(a[k + 1] - a[k]) / (t[k + 1] - t[k]) >= 0.5 * (1 - 1e-6))
rate = json.load(open(sys.argv[2]))["inputs"]["delta_a"]["saturation"]["rate"]
# the surface never moves faster than its limit, and the count matches the trace
fastest = max(abs(a[k + 1] - a[k]) / (t[k + 1] - t[k]) for k in range(len(t) - 1))
sys.exit(0 if rate["intervals"] == n > 100 and fastest <= 0.5 * (1 + 1e-9) else 1)
PY
then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL rate-limited: rate saturation count"; fi

echo "analysis: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
