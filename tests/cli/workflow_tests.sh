#!/usr/bin/env bash
# End-to-end tests of the engineer's workflow: sweep, resume, emit-jobs + collect, compare, plot,
# and the example shell sweeps in configs/sweeps/. Small grids: the suite also runs under ASan.
#   workflow_tests.sh UAVMPC SOURCE_DIR
set -u
uavmpc=$1; src=$2
fig4=$src/configs/paper_fig4.yaml
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/checks.sh"  # pass/fail counters, check, contains, lacks
rows() { echo $(( $(wc -l < "$1") - 1 )); }

# --- sweep ------------------------------------------------------------------------------------
check sweep-help 0 "$uavmpc" sweep --help;        contains sweep-help "$tmp/out" "--emit-jobs"
s=$tmp/s1
check sweep 0 "$uavmpc" sweep "$fig4" --grid controller.prediction_horizon=10,20 --grid controller.move_weight=0.5:0.5:1.5 -j 2 -o "$s"
[ -s "$tmp/err" ] && bad "sweep: printed on stderr (not a TTY)" || ok
[ -s "$tmp/out" ] && bad "sweep: printed on stdout" || ok
[ "$(rows "$s/summary.csv")" -eq 6 ] && ok || bad "sweep: expected 6 rows"
head -n 1 "$s/summary.csv" | grep -q '^index,point,controller.prediction_horizon,controller.move_weight,status,exit_code,warnings,p\.' && ok || { bad "sweep: header"; head -n1 "$s/summary.csv"; }
contains sweep-kpi "$s/summary.csv" "p.settling_time"
contains sweep-kpi "$s/summary.csv" "delta_a.control_effort"
contains sweep-kpi "$s/summary.csv" "qp.solved"
[ "$(csv_col "$s/summary.csv" controller.move_weight | tr '\n' ' ')" = "0.5 1 1.5 0.5 1 1.5 " ] && ok || bad "sweep: order (last grid fastest)"
[ "$(csv_col "$s/summary.csv" status | sort -u)" = "ok" ] && ok || bad "sweep: all ok"
for f in scenario.yaml trace.csv summary.json; do [ -s "$s/points/0004/$f" ] && ok || bad "sweep: points/0004/$f"; done
grep -q "prediction_horizon: 20" "$s/points/0004/scenario.yaml" && grep -q "delta_a: 1$" "$s/points/0004/scenario.yaml" && ok || bad "sweep: scenario as run"
# the point's scenario reproduces its trace
check sweep-reproduce 0 "$uavmpc" run "$s/points/0004/scenario.yaml" -o "$tmp/p4.csv"
cmp -s "$tmp/p4.csv" "$s/points/0004/trace.csv" && ok || bad "sweep: point 4 does not reproduce"
# Files and directories get 0666 / 0777 less the umask, also from two threads: the umask is read
# once, never set and restored (which raced with the other thread's files: some came out
# world-writable in a 1000-point sweep).
sm=$tmp/s_mode
(umask 022 && "$uavmpc" sweep "$fig4" --grid controller.move_weight=0.01:0.01:2 -j 2 -o "$sm" --quiet) >/dev/null 2>&1 && ok || bad "sweep-mode: the sweep failed"
[ -z "$(find "$sm" -perm /022 -print -quit)" ] && ok || bad "sweep-mode: group/other-writable: $(find "$sm" -perm /022 | head -3)"
[ "$(stat -c %a "$sm/points/0100/summary.json")" = 644 ] && [ "$(stat -c %a "$sm/points/0100")" = 755 ] && ok || bad "sweep-mode: modes"
rm -rf "$sm"
# the settling time differs with the move weight (the override took effect)
[ "$(csv_col "$s/summary.csv" p.settling_time | sort -u | wc -l)" -ge 3 ] && ok || bad "sweep: KPIs do not vary"

# never overwrite; --resume of another grid is refused
check sweep-nonempty 64 "$uavmpc" sweep "$fig4" --grid controller.prediction_horizon=10,20 -o "$s"; contains sweep-nonempty "$tmp/err" "not empty"
check sweep-resume-other 64 "$uavmpc" sweep "$fig4" --grid controller.prediction_horizon=10,30 --grid controller.move_weight=0.5:0.5:1.5 -o "$s" --resume
contains sweep-resume-other "$tmp/err" "not the same sweep"
# --resume reruns exactly the unfinished points
rm "$s/points/0002/summary.json" "$s/points/0002/trace.csv"; rm "$s/summary.csv"
cp "$s/points/0003/trace.csv" "$tmp/t3.csv"; touch -d '2001-01-01' "$s/points/0003/trace.csv"
check sweep-resume 0 "$uavmpc" sweep "$fig4" --grid controller.prediction_horizon=10,20 --grid controller.move_weight=0.5:0.5:1.5 -o "$s" --resume -v
contains sweep-resume "$tmp/err" "5 resumed"
[ -s "$s/points/0002/trace.csv" ] && [ "$(rows "$s/summary.csv")" -eq 6 ] && ok || bad "sweep-resume: point 2 not rerun"
[ "$(stat -c %Y "$s/points/0003/trace.csv")" -lt 1000000000 ] && ok || bad "sweep-resume: a finished point was rerun"

# failing points are marked, the sweep goes on (exit 0, a warning)
check sweep-fail 0 "$uavmpc" sweep "$fig4" --grid controller.prediction_horizon=0,10 --set simulation.integrator.method=bdf --grid simulation.integrator.max_steps=1,100000 -o "$tmp/s2"
contains sweep-fail "$tmp/err" "warning: of 4 point(s), 3 failed and 0 diverged"
[ "$(csv_col "$tmp/s2/summary.csv" exit_code | tr '\n' ' ')" = "2 2 3 0 " ] && ok || { bad "sweep-fail: exit codes"; cat "$tmp/s2/summary.csv" | cut -c1-100; }
contains sweep-fail "$tmp/s2/summary.csv" "CV_TOO_MUCH_WORK"
contains sweep-fail "$tmp/s2/points/0000/error.txt" "must be >= 1"
[ "$(cat "$tmp/s2/points/0002/exit_code")" = 3 ] && ok || bad "sweep-fail: exit_code file"
# a typo fails every point: one error, exit 2, nothing written
check sweep-typo 2 "$uavmpc" sweep "$fig4" --grid controller.move_weigth=1,2 -o "$tmp/s3"
contains sweep-typo "$tmp/err" "did you mean 'move_weight'?"
[ -e "$tmp/s3" ] && bad "sweep-typo: wrote the directory" || ok
# usage errors
check sweep-no-grid 64 "$uavmpc" sweep "$fig4" -o "$tmp/s4";                      contains sweep-no-grid "$tmp/err" "at least one --grid"
check sweep-bad-range 64 "$uavmpc" sweep "$fig4" --grid controller.move_weight=1:0:2 -o "$tmp/s4"
contains sweep-bad-range "$tmp/err" "--grid 'controller.move_weight=1:0:2': range '1:0:2': the step is 0"
check sweep-bad-spec 64 "$uavmpc" sweep "$fig4" --grid controller.move_weight -o "$tmp/s4"
check sweep-missing-scenario 2 "$uavmpc" sweep "$tmp/none.yaml" --grid a=1 -o "$tmp/s4"
# MATLAB ranges, lists as values, a sweep file, no traces, -j 0
check sweep-range 0 "$uavmpc" sweep "$fig4" --grid controller.move_weight=0.1:0.1:1 --no-traces -j 0 -o "$tmp/s5"
[ "$(rows "$tmp/s5/summary.csv")" -eq 10 ] && ok || bad "sweep-range: 0.1:0.1:1 must give 10 points"
[ "$(csv_col "$tmp/s5/summary.csv" controller.move_weight | sed -n 3p)" = "0.3" ] && ok || bad "sweep-range: 0.3 printed exactly"
[ -e "$tmp/s5/points/0000/trace.csv" ] && bad "sweep --no-traces wrote a trace" || ok
check sweep-lists 0 "$uavmpc" sweep "$fig4" --grid "controller.control_horizon=[1,2],[2,3]" -o "$tmp/s6"
contains sweep-lists "$tmp/s6/summary.csv" '"[1,2]"'
grep -q "control_horizon: \[2, 3\]" "$tmp/s6/points/0001/scenario.yaml" && ok || bad "sweep-lists: blocks not applied"
check sweep-file 0 "$uavmpc" sweep "$fig4" --sweep-file "$src/configs/sweeps/fig4_weights.grid" --set simulation.duration=2 -o "$tmp/s7" --no-traces
[ "$(rows "$tmp/s7/summary.csv")" -eq 8 ] && ok || bad "sweep-file: 2 x 4 points"
grep -q "duration: 2$" "$tmp/s7/points/0000/scenario.yaml" && ok || bad "sweep --set not applied"
# a progress bar on a terminal only (util-linux script gives a pseudo-terminal)
if command -v script > /dev/null; then
  script -qec "'$uavmpc' sweep '$fig4' --grid controller.move_weight=0.01:0.01:4 -j 1 -o '$tmp/s8' --no-traces" /dev/null > "$tmp/tty" 2>&1
  contains progress "$tmp/tty" "400/400"
  contains progress "$tmp/tty" "runs/s"
  script -qec "'$uavmpc' sweep '$fig4' --grid controller.move_weight=0.1:0.1:2 -o '$tmp/s9' --no-traces --quiet" /dev/null > "$tmp/tty" 2>&1
  [ -s "$tmp/tty" ] && bad "progress: --quiet printed" || ok
fi

# --- emit-jobs + collect ------------------------------------------------------------------------
check emit 0 "$uavmpc" sweep "$fig4" --grid controller.prediction_horizon=0,10,20 --grid controller.move_weight=0.5,1 -o "$tmp/j" --emit-jobs
cp "$tmp/out" "$tmp/jobs.txt"
[ "$(wc -l < "$tmp/jobs.txt")" -eq 4 ] && ok || bad "emit: 4 jobs (P = 0 does not load)"
contains emit "$tmp/err" "uavmpc collect"
head -n 1 "$tmp/jobs.txt" | grep -q " run .*/points/0002/scenario.yaml -o .*/points/0002/trace.csv --summary .*/points/0002/summary.json$" && ok || { bad "emit: job line"; head -n1 "$tmp/jobs.txt"; }
check collect-before 0 "$uavmpc" collect "$tmp/j";  contains collect-before "$tmp/err" "4 missing"
[ "$(csv_col "$tmp/j/summary.csv" status | tr '\n' ' ')" = "failed failed missing missing missing missing " ] && ok || bad "collect: statuses before the jobs"
while read -r job; do eval "$job" || bad "job failed: $job"; done < "$tmp/jobs.txt"
check collect 0 "$uavmpc" collect "$tmp/j"
[ "$(csv_col "$tmp/j/summary.csv" status | tr '\n' ' ')" = "failed failed ok ok ok ok " ] && ok || bad "collect: statuses after the jobs"
# the jobs give the same KPIs as the in-process sweep
check sweep-same 0 "$uavmpc" sweep "$fig4" --grid controller.prediction_horizon=0,10,20 --grid controller.move_weight=0.5,1 -o "$tmp/jin"
[ "$(csv_col "$tmp/j/summary.csv" p.iae)" = "$(csv_col "$tmp/jin/summary.csv" p.iae)" ] && ok || bad "emit-jobs and sweep disagree"
check collect-stdout 0 "$uavmpc" collect "$tmp/jin" -o -;  contains collect-stdout "$tmp/out" "index,point,"
cmp -s "$tmp/out" "$tmp/jin/summary.csv" && ok || bad "collect: differs from the streamed summary.csv"
check collect-not-sweep 64 "$uavmpc" collect "$tmp";  contains collect-not-sweep "$tmp/err" "not a sweep directory"

# --- compare ------------------------------------------------------------------------------------
check compare 0 "$uavmpc" compare "$fig4" "$src/configs/paper_fig4_constrained.yaml" -o "$tmp/cmp" --all
head -n 1 "$tmp/out" | grep -q "^kpi  *paper_fig4  *paper_fig4_constrained  *unit$" && ok || { bad "compare: table header"; head -n 2 "$tmp/out"; }
contains compare "$tmp/out" "p.rise_time"
grep "^p.rise_time " "$tmp/out" | grep -q "0.203379 *0.379977" && ok || bad "compare: rise times on the dense output (README: 0.20 s and 0.38 s)"
grep "^p.at_samples.rise_time " "$tmp/out" | grep -q "0.206625 *0.36696" && ok || bad "compare: rise times between samples (README: 0.21 s and 0.37 s)"
# The default table is the headline set (no integrator statistics, no at_samples), with a hint.
check compare-headline 0 "$uavmpc" compare "$fig4" "$src/configs/paper_fig4_constrained.yaml" --no-plot
contains compare-headline "$tmp/out" "p.rise_time"; contains compare-headline "$tmp/out" "delta_a.time_in_saturation"
lacks compare-headline "$tmp/out" "integrator."; lacks compare-headline "$tmp/out" "p.at_samples"
contains compare-headline "$tmp/err" "more KPIs: --all"
# Units in the table: from the KPI's name and its signal's unit (deg, deg/s in Fig. 4).
grep -q "^p.settling_time  .*  s$" "$tmp/out" && grep -q "^delta_a.control_effort  .*  deg²·s$" "$tmp/out" && grep -q "^p.iae  .*  deg/s·s$" "$tmp/out" && ok || bad "compare: units column"
[ "$(wc -l < "$tmp/out")" -lt 30 ] && ok || bad "compare: the headline table has $(wc -l < "$tmp/out") rows"
# Round-off is printed as 0: Fig. 4's overshoot is 0 within 1e-11 %.
grep "^p.overshoot_percent " "$tmp/out" | grep -q " 0  *0  *%$" && ok || bad "compare: overshoot round-off not printed as 0"
for f in compare.csv compare.json paper_fig4/trace.csv paper_fig4_constrained/summary.json compare.svg; do [ -s "$tmp/cmp/$f" ] && ok || bad "compare: $f"; done
contains compare-csv "$tmp/cmp/compare.csv" "kpi,paper_fig4,paper_fig4_constrained"
contains compare-json "$tmp/cmp/compare.json" '"label": "paper_fig4_constrained"'
contains compare-svg "$tmp/cmp/compare.svg" "paper_fig4_constrained"; contains compare-svg "$tmp/cmp/compare.svg" "limit"
# variants of one scenario: own columns, own directories, same-task check, usage errors
check compare-variant 0 "$uavmpc" compare "$fig4" --variant "P10:controller.prediction_horizon=10" --variant "M1 R0.1:controller.control_horizon=1;controller.move_weight=0.1" --kpi p.rise_time -o "$tmp/cmpv"
head -n 1 "$tmp/out" | grep -q "^kpi  *paper_fig4  *P10  *M1_R0.1  *unit$" && ok || bad "compare --variant: table header"
[ -s "$tmp/cmpv/P10/trace.csv" ] && [ -s "$tmp/cmpv/M1_R0.1/summary.json" ] && ok || bad "compare --variant: per-variant directories"
grep -q "^ *control_horizon: 1$" "$tmp/cmpv/M1_R0.1/scenario.yaml" && grep -q "^ *delta_a: 0.1$" "$tmp/cmpv/M1_R0.1/scenario.yaml" && ok || bad "compare --variant: both overrides applied"
check compare-variant-task 2 "$uavmpc" compare "$fig4" --variant "short:simulation.duration=3";  contains compare-variant-task "$tmp/err" "simulation.duration: 6 vs 3"
check compare-variant-usage 64 "$uavmpc" compare "$fig4" --variant "nolabel";  contains compare-variant-usage "$tmp/err" "no ':' after the label"
check compare-variant-bad-key 2 "$uavmpc" compare "$fig4" --variant "x:controller.nonsense=1";  contains compare-variant-bad-key "$tmp/err" "nonsense"
check compare-kpi 0 "$uavmpc" compare "$fig4" "$fig4" --kpi qp.;   lacks compare-kpi "$tmp/out" "p.rise_time"; contains compare-kpi "$tmp/out" "paper_fig4-2"
check compare-mismatch 2 "$uavmpc" compare "$fig4" "$src/configs/paper_fig4_disturbance.yaml"
contains compare-mismatch "$tmp/err" "paper_fig4_disturbance.yaml: disturbances: the task differs from that of"
"$uavmpc" run "$fig4" --set simulation.duration=5 --print-config > "$tmp/short.yaml"
check compare-mismatch3 2 "$uavmpc" compare "$fig4" "$tmp/short.yaml";  contains compare-mismatch3 "$tmp/err" "differs from that of $fig4 in 1 place"; contains compare-mismatch3 "$tmp/err" "  simulation.duration: 6 vs 5"
# Another plant: every differing key named with both values, the key only one side has once.
check compare-mismatch-plant 2 "$uavmpc" compare "$fig4" "$src/configs/trainer60_bank_pid.yaml"
contains compare-mismatch-plant "$tmp/err" "  plant.transfer_function: only in the first ({numerator: [1.1965]"
contains compare-mismatch-plant "$tmp/err" "  plant.outputs[0].name: p vs phi"
lacks compare-mismatch-plant "$tmp/err" "(a map) vs (a map)"

# --- plot ---------------------------------------------------------------------------------------
png_ok() { [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
svg_ok() {  # XML-ish: declaration, one <svg> element closed at the end, balanced groups
  [ -s "$1" ] && head -n 1 "$1" | grep -q '^<?xml' && grep -q '<svg' "$1" && tail -n 2 "$1" | grep -q '</svg>' &&
    [ "$(grep -o '<g[ >]' "$1" | wc -l)" -eq "$(grep -o '</g>' "$1" | wc -l)" ]
}
if ! command -v gnuplot > /dev/null; then bad "gnuplot is not installed (apt-get install gnuplot-nox): the plot tests need it"; fi
t=$s/points/0000/trace.csv
check plot-png 0 "$uavmpc" plot "$t" -o "$tmp/f.png";                 png_ok "$tmp/f.png" && ok || bad "plot-png: not a PNG"
check plot-svg 0 "$uavmpc" plot "$t" -o "$tmp/f.svg";                 svg_ok "$tmp/f.svg" && ok || bad "plot-svg: not SVG"
# Units from the trace's sidecar on the axes, readable legend labels, the scenario as the title.
for series in "p [deg/s]" "delta_a [deg]" ">reference<" ">p<" ">delta_a<" "paper_fig4: Paper Fig. 4"; do contains plot-svg "$tmp/f.svg" "$series"; done
[ -s "$tmp/err" ] && bad "plot-svg: gnuplot warned: $(cat "$tmp/err")" || ok
# The input axis includes 0 (Fig. 4's u starts at 0, its first move is 3 deg): the range starts below 0.
"$uavmpc" plot "$t" -o "$tmp/g.svg" --script - | grep "set yrange" | tail -n 1 | grep -q "set yrange \[-" && ok || bad "plot: the input axis does not include 0"
# Without the sidecar (a CSV from elsewhere) the plot still works, with bare names.
cp "$t" "$tmp/bare.csv"; check plot-bare 0 "$uavmpc" plot "$tmp/bare.csv" -o "$tmp/bare.svg"; contains plot-bare "$tmp/bare.svg" ">p<"
ls "$tmp" | grep -q '\.tmp-' && bad "plot left a temporary file" || ok
check plot-script 0 "$uavmpc" plot "$t" -o "$tmp/g.svg" --script "$tmp/stairs.gp"
contains plot-script "$tmp/stairs.gp" "with steps";  [ -e "$tmp/g.svg" ] && bad "--script rendered" || ok
check plot-lines 0 "$uavmpc" plot "$t" -o "$tmp/g.svg" --style lines --script -;  lacks plot-lines "$tmp/out" "with steps"
check plot-overlay 0 "$uavmpc" plot "$s/points/0000/trace.csv" "$s/points/0005/trace.csv" --label "P 10" --label "P 20" -o "$tmp/o.svg"
svg_ok "$tmp/o.svg" && ok || bad "plot-overlay: not SVG"
contains plot-overlay "$tmp/o.svg" ">P 10<"; contains plot-overlay "$tmp/o.svg" ">P 20<"; contains plot-overlay "$tmp/o.svg" "P 10 vs P 20"
check plot-compare-dir 0 "$uavmpc" plot "$tmp/cmp" -o "$tmp/c.png";  png_ok "$tmp/c.png" && ok || bad "plot-compare-dir"
check plot-sweep 0 "$uavmpc" plot "$s" --x controller.move_weight --y p.settling_time -o "$tmp/k.svg"
svg_ok "$tmp/k.svg" && ok || bad "plot-sweep: not SVG"
contains plot-sweep "$tmp/k.svg" "prediction_horizon=10"; contains plot-sweep "$tmp/k.svg" "prediction_horizon=20"
contains plot-sweep "$tmp/k.svg" "p.settling_time [s]"; [ -s "$tmp/err" ] && bad "plot-sweep: gnuplot warned: $(cat "$tmp/err")" || ok
# Log-spaced x: a log axis by default, not with --log-x off, never for the linear grid above.
"$uavmpc" plot "$s" --y p.settling_time -o "$tmp/k.svg" --script - | grep -q "set logscale x" && bad "plot: log axis on a linear grid" || ok
check sweep-log 0 "$uavmpc" sweep "$fig4" --grid controller.prediction_horizon=10,20,30,40 --grid controller.control_horizon=1:1:8 --grid controller.move_weight=0.01,0.1,1,10 -o "$tmp/slog" -q
"$uavmpc" plot "$tmp/slog" --x controller.move_weight --y p.settling_time -o "$tmp/k.svg" --script "$tmp/log.gp"
grep -q "set logscale x" "$tmp/log.gp" && ok || bad "plot: no log axis for a log-spaced grid"
"$uavmpc" plot "$tmp/slog" --x controller.move_weight --y p.settling_time -o "$tmp/k.svg" --log-x off --script - | grep -q "set logscale x" && bad "plot --log-x off: log axis" || ok
# 32 series: 32 distinct colour and dash pairs, every one in the legend; two KPIs: two panels.
[ "$(grep -o "lc rgb '#[0-9a-f]*' dt [0-9]" "$tmp/log.gp" | sort -u | wc -l)" -eq 32 ] && ok || bad "plot: the 32 series do not have 32 distinct styles"
check plot-sweep-many 0 "$uavmpc" plot "$tmp/slog" --x controller.move_weight --y p.settling_time --y p.overshoot_percent -o "$tmp/many.svg"
[ -s "$tmp/err" ] && bad "plot-sweep-many: gnuplot warned: $(cat "$tmp/err")" || ok
contains plot-sweep-many "$tmp/many.svg" "prediction_horizon=40, control_horizon=8"; contains plot-sweep-many "$tmp/many.svg" "p.overshoot_percent [%]"
check plot-sweep-png 0 "$uavmpc" plot "$s" --y p.settling_time --y p.rise_time -o "$tmp/k.png";  png_ok "$tmp/k.png" && ok || bad "plot-sweep-png"
check plot-sweep-lists 0 "$uavmpc" plot "$tmp/s6" --y p.iae -o "$tmp/l.svg";  contains plot-sweep-lists "$tmp/l.svg" "[1,2]"
# Frequency-domain figure of the sampled loop: margins in the legend, marked on the curves.
check plot-bode 0 "$uavmpc" plot --bode "$fig4" -o "$tmp/bode.svg"; svg_ok "$tmp/bode.svg" && ok || bad "plot --bode: not SVG"
[ -s "$tmp/err" ] && bad "plot --bode: gnuplot warned: $(cat "$tmp/err")" || ok
for t in "input delta_a: GM 10.7 dB, PM 69.7 deg, Ms 3.01 dB" "critical point" "|S| (solid), |T| (dashed) [dB]" "phase of L [deg]"; do contains plot-bode "$tmp/bode.svg" "$t"; done
check plot-bode-mimo 0 "$uavmpc" plot --bode "$src/configs/trainer60_spiral_mpc_kalman.yaml" -o "$tmp/bode2.png" --set controller.move_weight=2
png_ok "$tmp/bode2.png" && ok || bad "plot --bode (MIMO): not a PNG"
"$uavmpc" plot --bode "$src/configs/trainer60_spiral_mpc_kalman.yaml" -o "$tmp/b.svg" --script - > "$tmp/bode.gp"
for t in "input delta_a:" "input delta_r:" "output phi:" "output r:"; do contains plot-bode-mimo "$tmp/bode.gp" "$t"; done
check plot-bode-path 64 "$uavmpc" plot --bode "$src/configs/mission_route_mpc.yaml" -o "$tmp/n.svg"
contains plot-bode-path "$tmp/err" "controller type 'path_mpc' provides no equivalent linear model"
check plot-bode-x 64 "$uavmpc" plot --bode "$fig4" --x a -o "$tmp/n.svg"
check plot-set-trace 64 "$uavmpc" plot "$t" --set a=1 -o "$tmp/n.svg"; contains plot-set-trace "$tmp/err" "--set applies to --bode"
check plot-bad-kpi 64 "$uavmpc" plot "$s" --y p.settle -o "$tmp/k.svg";  contains plot-bad-kpi "$tmp/err" "--y p.settle: no such column"
check plot-bad-ext 64 "$uavmpc" plot "$t" -o "$tmp/f.jpg";  contains plot-bad-ext "$tmp/err" ".png or .svg"
check plot-bad-trace 4 "$uavmpc" plot "$tmp/none.csv" -o "$tmp/n.svg"
check plot-xy-trace 64 "$uavmpc" plot "$t" --y p.iae -o "$tmp/n.svg"
check plot-unwritable 4 "$uavmpc" plot "$t" -o "$tmp/no/such/dir/f.svg"
check plot-no-gnuplot 69 env PATH=/nonexistent "$uavmpc" plot "$t" -o "$tmp/n.svg"
contains plot-no-gnuplot "$tmp/err" "gnuplot is not installed"; [ -e "$tmp/n.svg" ] && bad "plot-no-gnuplot wrote" || ok
check compare-no-gnuplot 0 env PATH=/nonexistent "$uavmpc" compare "$fig4" "$fig4" -o "$tmp/cmp2"
contains compare-no-gnuplot "$tmp/err" "warning: gnuplot is not installed"

# --- the example shell sweeps -------------------------------------------------------------------
for script in "$src"/configs/sweeps/*.sh; do
  name=$(basename "$script" .sh)
  check "example $name" 0 env UAVMPC="$uavmpc" bash "$script" "$tmp/ex_$name"
  cp "$tmp/out" "$tmp/ex_$name.out"
done
contains fig4_cluster "$tmp/ex_fig4_cluster.out" "6 of 6 jobs ok"
[ "$(wc -l < "$tmp/ex_fig4_horizon_loop/summaries.jsonl")" -eq 3 ] && ok || bad "fig4_horizon_loop: 3 one-line summaries"
[ "$(wc -l < "$tmp/ex_fig4_weights/settling.txt")" -eq 8 ] && ok || bad "fig4_weights: 8 points"
svg_ok "$tmp/ex_fig4_weights/settling.svg" && ok || bad "fig4_weights: plot"
[ "$(grep -c ',ok,0,' "$tmp/ex_fig4_cluster/sweep/summary.csv")" -eq 6 ] && ok || bad "fig4_cluster: 6 ok points"

echo "workflow: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
