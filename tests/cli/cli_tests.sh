#!/usr/bin/env bash
# End-to-end tests of the command line: help, version, every exit code, --set, --print-config.
#   cli_tests.sh UAVMPC SOURCE_DIR
set -u
uavmpc=$1; src=$2
fig4=$src/configs/paper_fig4.yaml
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
check() {  # check NAME EXPECTED_RC COMMAND...  (stdout+stderr in $tmp/out)
  local name=$1 want=$2; shift 2
  "$@" >"$tmp/out" 2>&1; local rc=$?
  if [ "$rc" -eq "$want" ]; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL $name: exit $rc, expected $want"; cat "$tmp/out"; fi
}
contains() {  # contains NAME TEXT: the last command's output contains TEXT
  if grep -qF -- "$2" "$tmp/out"; then pass=$((pass+1)); else fail=$((fail+1)); echo "FAIL $1: output lacks '$2'"; cat "$tmp/out"; fi
}

check help 0 "$uavmpc" --help;                   contains help "run"; contains help "Exit codes"
check run-help 0 "$uavmpc" run --help;           contains run-help "--print-config"
check version 0 "$uavmpc" --version;             contains version "uavmpc 0."
check no-subcommand 64 "$uavmpc";               contains no-subcommand "error: a command is required: one of run, validate"
check unknown-option 64 "$uavmpc" run "$fig4" --no-such-option
contains unknown-option "error: uavmpc run: The following argument was not expected: --no-such-option"
# A mistyped command or option: the `error:` form of every other error, with the nearest name.
check typo-command 64 "$uavmpc" runn "$fig4";    contains typo-command "error: unknown command 'runn'; did you mean 'run'?"
check far-command 64 "$uavmpc" frobnicate;       contains far-command "the commands are run, validate, info"
check typo-option 64 "$uavmpc" run "$fig4" --sumary "$tmp/s.json"; contains typo-option "did you mean '--summary'?"
check typo-option-eq 64 "$uavmpc" compare "$fig4" --kpii=qp.; contains typo-option-eq "did you mean '--kpi'?"
check two-stdout 2 "$uavmpc" run "$fig4" -o - --summary -; contains two-stdout "two outputs are '-' (standard output)"
check missing-file 2 "$uavmpc" run "$tmp/none.yaml" -o "$tmp/x.csv"; contains missing-file "cannot open"

# run writes a trace and a summary, prints nothing on success.
check run 0 "$uavmpc" run "$fig4" -o "$tmp/fig4.csv" --summary "$tmp/fig4.json"
[ -s "$tmp/out" ] && { fail=$((fail+1)); echo "FAIL run: printed output"; cat "$tmp/out"; } || pass=$((pass+1))
[ "$(wc -l < "$tmp/fig4.csv")" -eq 62 ] && pass=$((pass+1)) || { fail=$((fail+1)); echo "FAIL run: expected 61 rows + header"; }
head -n 1 "$tmp/fig4.csv" | grep -qx 't,r_p,y_p,u_delta_a,du_delta_a,qp_status,qp_iterations,qp_active' &&
  pass=$((pass+1)) || { fail=$((fail+1)); echo "FAIL run: header"; head -n 1 "$tmp/fig4.csv"; }
grep -q '"settling_time"' "$tmp/fig4.json" && grep -q '"git_revision"' "$tmp/fig4.json" && pass=$((pass+1)) ||
  { fail=$((fail+1)); echo "FAIL run: summary content"; }

# trace to stdout
check stdout 0 "$uavmpc" run "$fig4" -o -;       contains stdout "t,r_p,y_p"

# validate
check validate 0 "$uavmpc" validate "$fig4";     contains validate "valid"

# Design review: a step model that has not settled is a warning, not an error.
check short-model 0 "$uavmpc" validate "$fig4" --set controller.model_horizon=3
contains short-model "warning: $fig4: controller.model_horizon: the step response from delta_a to p has not settled at N = 3"

# --set goes through the same validation, and changes the run.
check set-ok 0 "$uavmpc" run "$fig4" --set controller.prediction_horizon=30 -o "$tmp/p30.csv"
cmp -s "$tmp/p30.csv" "$tmp/fig4.csv" && { fail=$((fail+1)); echo "FAIL set-ok: trace unchanged"; } || pass=$((pass+1))
check set-bad-value 2 "$uavmpc" run "$fig4" --set controller.prediction_horizon=-3 -o "$tmp/bad.csv"
contains set-bad-value "--set controller.prediction_horizon=-3: controller.prediction_horizon: must be >= 1 (got '-3')"
check set-unknown-key 2 "$uavmpc" run "$fig4" --set controller.move_weigth=2 -o "$tmp/bad.csv"
contains set-unknown-key "did you mean 'move_weight'?"
check set-malformed 2 "$uavmpc" run "$fig4" --set controller.prediction_horizon -o "$tmp/bad.csv"
check set-list 0 "$uavmpc" run "$fig4" --set "controller.control_horizon=[1, 2, 2]" -o "$tmp/blocks.csv"
[ -e "$tmp/bad.csv" ] && { fail=$((fail+1)); echo "FAIL: an output file was written after an error"; } || pass=$((pass+1))

# --print-config: every default filled in, and it loads back to the same configuration.
check print-config 0 "$uavmpc" run "$fig4" --print-config; contains print-config "rtol:"
contains print-config "fallback: hold"
cp "$tmp/out" "$tmp/effective.yaml"
check print-config-roundtrip 0 "$uavmpc" run "$tmp/effective.yaml" --print-config
cmp -s "$tmp/out" "$tmp/effective.yaml" && pass=$((pass+1)) || { fail=$((fail+1)); echo "FAIL: --print-config does not round-trip"; diff "$tmp/out" "$tmp/effective.yaml"; }
check effective-run 0 "$uavmpc" run "$tmp/effective.yaml" -o "$tmp/eff.csv"
cmp -s "$tmp/eff.csv" "$tmp/fig4.csv" && pass=$((pass+1)) || { fail=$((fail+1)); echo "FAIL: the effective scenario runs differently"; }

# I/O error: exit 4, nothing left behind.
check io-error 4 "$uavmpc" run "$fig4" -o "$tmp/no/such/dir/x.csv";  contains io-error "cannot write"
# Numerical failure: exit 3 (the integrator may take only one step per sample).
check numerical 3 "$uavmpc" run "$fig4" --set simulation.integrator.method=bdf --set simulation.integrator.max_steps=1 -o "$tmp/num.csv"
contains numerical "CV_TOO_MUCH_WORK"
[ -e "$tmp/num.csv" ] && { fail=$((fail+1)); echo "FAIL numerical: output written"; } || pass=$((pass+1))

# info: the design report, as text and JSON, for both controller types.
lag=$src/configs/laguerre_roll_angle.yaml
check info-laguerre 0 "$uavmpc" info "$lag";          contains info-laguerre "nominal closed-loop eigenvalues"
contains info-laguerre "||K_mpc - K_lqr|| / ||K_lqr||"
check info-laguerre-json 0 "$uavmpc" info "$lag" --json
contains info-laguerre-json '"gain"'; contains info-laguerre-json '"eigenvalues"'; contains info-laguerre-json '"lqr_gain"'
check info-dmc 0 "$uavmpc" info "$fig4";               contains info-dmc "step-response (DMC) MPC"
check info-observer 0 "$uavmpc" info "$src/configs/laguerre_roll_rate.yaml"; contains info-observer "observer eigenvalues"
check info-warning 0 "$uavmpc" info "$lag" --set controller.horizon=30;   contains info-warning "warning: p·Tp = 90 is large"
# The Laguerre --print-config round trip.
check lag-print 0 "$uavmpc" run "$src/configs/laguerre_roll_rate.yaml" --print-config
cp "$tmp/out" "$tmp/lag.yaml"
check lag-print-again 0 "$uavmpc" run "$tmp/lag.yaml" --print-config
cmp -s "$tmp/out" "$tmp/lag.yaml" && pass=$((pass+1)) || { fail=$((fail+1)); echo "FAIL: laguerre --print-config does not round-trip"; diff "$tmp/out" "$tmp/lag.yaml"; }
check lag-hildreth 0 "$uavmpc" run "$src/configs/laguerre_roll_angle_constrained.yaml" --set controller.solver=hildreth -o "$tmp/h.csv"

# Laguerre with α: the stable weighting (Q + 2αP∞) by default, the plain one (Q) on request.
check lag-alpha-stable 0 "$uavmpc" run "$lag" --set controller.alpha=1 -o "$tmp/ls.csv"
check lag-alpha-plain 0 "$uavmpc" run "$lag" --set controller.alpha=1 --set controller.exponential_weighting=plain -o "$tmp/lp.csv"
cmp -s "$tmp/ls.csv" "$tmp/lp.csv" && { fail=$((fail+1)); echo "FAIL: lag-alpha-plain: the plain weighting changed nothing"; } || pass=$((pass+1))
check lag-alpha-print 0 "$uavmpc" run "$lag" --set controller.alpha=1 --set controller.exponential_weighting=plain --print-config
contains lag-alpha-print "exponential_weighting: plain"

# A zero move weight (legacy uwt = 0, Wang's r_w = 0): accepted while the Hessian stays positive
# definite, a design error naming the condition number otherwise, no output written.
bank=$src/configs/trainer60_bank_mpc.yaml
check zero-move-weight-dmc 0 "$uavmpc" run "$fig4" --set controller.move_weight=0 -o "$tmp/zw.csv"
check zero-move-weight-mpc 0 "$uavmpc" run "$bank" --set controller.move_weight=0 -o "$tmp/zw.csv"
rm -f "$tmp/zw.csv"
check zero-move-weight-singular 2 "$uavmpc" run "$bank" --set controller.move_weight=0 --set controller.output_weight.r=0 -o "$tmp/zw.csv"
contains zero-move-weight-singular "the Hessian is not numerically positive definite (condition number"
[ -e "$tmp/zw.csv" ] && { fail=$((fail+1)); echo "FAIL: zero-move-weight-singular wrote its output"; } || pass=$((pass+1))
check negative-move-weight 2 "$uavmpc" run "$fig4" --set controller.move_weight=-1
contains negative-move-weight "move weights must be >= 0"

echo "cli: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
