#!/usr/bin/env bash
# Monte Carlo campaigns (issue 13, item 5): sweep --seeds and --uncertain, statistics.csv,
# determinism across -j, the drawn values in the points' scenarios, collect, bad options.
#   montecarlo_tests.sh UAVMPC SOURCE_DIR
set -u
uavmpc=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli/checks.sh"
turb=$src/configs/paper_fig4_turbulence.yaml
mc=(--seeds 1:12 --uncertain "plant.transfer_function.numerator[0]=normal:1.1965:0.1" --grid controller.move_weight=0.5,2 --no-traces)

check campaign-j1 0 "$uavmpc" sweep "$turb" "${mc[@]}" -j 1 -o "$tmp/j1"
check campaign-j2 0 "$uavmpc" sweep "$turb" "${mc[@]}" -j 2 -o "$tmp/j2"
# (apart from the rows of the documented wall-clock KPIs, controller_step_time_us.*)
[ "$(grep -v time_us "$tmp/j1/statistics.csv")" = "$(grep -v time_us "$tmp/j2/statistics.csv")" ] && ok || bad "campaign: statistics.csv differs between -j 1 and -j 2"
[ "$(grep -c . "$tmp/j1/statistics.csv")" -gt 20 ] && ok || bad "campaign: statistics.csv has too few rows"
# 2 groups (move_weight) × the KPIs; the counts say 12 runs, 12 ok per group.
[ "$(csv_col "$tmp/j1/statistics.csv" runs | sort -u)" = "12" ] && ok || bad "campaign: runs per group $(csv_col "$tmp/j1/statistics.csv" runs | sort -u | tr '\n' ' ')"
[ "$(csv_col "$tmp/j1/statistics.csv" controller.move_weight | sort -u | tr '\n' ' ')" = "0.5 2 " ] && ok || bad "campaign: groups"
# The seed is the last axis, the drawn value a column; each point's scenario carries that value.
head -n 1 "$tmp/j1/summary.csv" | grep -q '^index,point,controller.move_weight,seed,plant.transfer_function.numerator\[0\],status,' && ok || bad "campaign: summary header $(head -n 1 "$tmp/j1/summary.csv" | cut -c1-120)"
drawn=$(csv_col "$tmp/j1/summary.csv" 'plant.transfer_function.numerator[0]' | sed -n 3p)
grep -q -- "numerator: \[$drawn\]" "$tmp/j1/points/0002/scenario.yaml" && ok || bad "campaign: point 2's scenario lacks the drawn numerator $drawn"
# The same seed draws the same value in both groups (the draw depends on the seed only).
[ "$(csv_col "$tmp/j1/summary.csv" 'plant.transfer_function.numerator[0]' | sed -n 1p)" = "$(csv_col "$tmp/j1/summary.csv" 'plant.transfer_function.numerator[0]' | sed -n 13p)" ] && ok || bad "campaign: seed 1 drew different values in the two groups"
# The mean of p.iae over a group equals the mean of its 12 rows (independent: awk).
col=$(head -n 1 "$tmp/j1/summary.csv" | tr ',' '\n' | grep -nx 'p.iae' | cut -d: -f1)
want=$(awk -F, -v c="$col" 'NR > 1 && NR <= 13 { s += $c } END { printf "%.9g", s / 12 }' "$tmp/j1/summary.csv")
got=$(awk -F, '$2 == "p.iae" && $1 == "0.5" { printf "%.9g", $9 }' "$tmp/j1/statistics.csv")
[ -n "$want" ] && [ "$want" = "$got" ] && ok || bad "campaign: mean p.iae $got, expected $want"
# collect rebuilds the same table and statistics.
cp "$tmp/j1/statistics.csv" "$tmp/stats.orig"; rm "$tmp/j1/statistics.csv"
check collect 0 "$uavmpc" collect "$tmp/j1"
cmp -s "$tmp/j1/statistics.csv" "$tmp/stats.orig" && ok || bad "collect: statistics.csv differs"  # same table: same bytes
# --- Campaigns beyond one machine (item 6): the same campaign as jobs -------------------------
# Under GNU parallel (README command 2 installs it): the same statistics as the direct sweep.
if command -v parallel >/dev/null; then
  "$uavmpc" sweep "$turb" "${mc[@]}" -o "$tmp/gp" --emit-jobs >"$tmp/gp.jobs" 2>"$tmp/err"
  [ "$(grep -c . "$tmp/gp.jobs")" = 24 ] && ok || bad "parallel: $(grep -c . "$tmp/gp.jobs") job lines, expected 24"
  parallel -j 2 <"$tmp/gp.jobs" >/dev/null 2>&1
  check parallel-collect 0 "$uavmpc" collect --require-complete "$tmp/gp"
  [ "$(grep -v time_us "$tmp/gp/statistics.csv")" = "$(grep -v time_us "$tmp/j1/statistics.csv")" ] && ok || bad "parallel: statistics differ from the direct sweep"
else
  bad "GNU parallel is not installed (README command 2 installs it)"
fi
# As a Slurm job array: the script's tasks, run here one by one as Slurm would, then collect.
"$uavmpc" sweep "$turb" "${mc[@]}" -o "$tmp/sl" --emit-jobs --slurm >"$tmp/sl.sh" 2>"$tmp/err"
grep -q '^#SBATCH --array=1-24$' "$tmp/sl.sh" && ok || bad "slurm: no array directive for 24 tasks"
grep -q 'collect --require-complete' "$tmp/sl.sh" && ok || bad "slurm: no collect step"
for i in $(seq 1 24); do SLURM_ARRAY_TASK_ID=$i bash "$tmp/sl.sh" >/dev/null 2>&1; done
check slurm-collect 0 "$uavmpc" collect --require-complete "$tmp/sl"
[ "$(grep -v time_us "$tmp/sl/statistics.csv")" = "$(grep -v time_us "$tmp/j1/statistics.csv")" ] && ok || bad "slurm: statistics differ from the direct sweep"
# A job that never ran: collect names it, --require-complete exits 7, --resume --emit-jobs lists it.
rm "$tmp/sl/points/0005/summary.json"
check collect-missing 7 "$uavmpc" collect --require-complete "$tmp/sl"
contains collect-missing "$tmp/err" "missing: $tmp/sl/points/{0005}"
check collect-missing-lenient 0 "$uavmpc" collect "$tmp/sl"
"$uavmpc" sweep "$turb" "${mc[@]}" -o "$tmp/sl" --resume --emit-jobs >"$tmp/rerun.jobs" 2>/dev/null
[ "$(grep -c . "$tmp/rerun.jobs")" = 1 ] && grep -q "points/0005/scenario.yaml" "$tmp/rerun.jobs" && ok || bad "resume --emit-jobs: $(cat "$tmp/rerun.jobs")"
# A Slurm array is at most 1000 tasks: 2500 runs are 834 tasks of 3.
"$uavmpc" sweep "$turb" --seeds 1:2500 --no-traces -o "$tmp/big" --emit-jobs --slurm >"$tmp/big.sh" 2>/dev/null
grep -q '^#SBATCH --array=1-834$' "$tmp/big.sh" && ok || bad "slurm: $(grep array "$tmp/big.sh")"
check slurm-without-jobs 64 "$uavmpc" sweep "$turb" --seeds 1:3 --slurm -o "$tmp/x5"

# The 1000-run campaign of issue 13 item 7 completes (its timing is in docs/performance.md).
check campaign-1000 0 "$uavmpc" sweep "$turb" --seeds 1:1000 --no-traces -j 2 -q -o "$tmp/k"
[ "$(csv_col "$tmp/k/statistics.csv" ok | sort -u)" = "1000" ] && ok || bad "campaign-1000: ok count"
# A campaign with a diverging draw: counted apart, the statistics over the others.
check campaign-diverged 0 "$uavmpc" sweep "$src/configs/paper_fig4.yaml" --seeds 1:20 \
  --set "controller.model={transfer_function: {numerator: [1.1965], denominator: [0.0502, 1]}}" \
  --uncertain "plant.transfer_function.numerator[0]=uniform:-1.5:1.5" -q -o "$tmp/div"
d=$(awk -F, 'NR == 2 { print $5 }' "$tmp/div/statistics.csv"); o=$(awk -F, 'NR == 2 { print $3 }' "$tmp/div/statistics.csv")
[ "$d" -gt 0 ] && [ "$o" -gt 0 ] && ok || bad "campaign-diverged: $o ok, $d diverged"
# The same parameters from a YAML file: the same draws as on the command line.
cat >"$tmp/unc.yaml" <<'YAML'
# one draw per seed
- {key: "plant.transfer_function.numerator[0]", distribution: normal, mean: 1.1965, std: 0.1}
YAML
check uncertain-file 0 "$uavmpc" sweep "$turb" --seeds 1:12 --uncertain-file "$tmp/unc.yaml" --grid controller.move_weight=0.5,2 --no-traces -o "$tmp/uf"
[ "$(csv_col "$tmp/uf/summary.csv" 'plant.transfer_function.numerator[0]')" = "$(csv_col "$tmp/j1/summary.csv" 'plant.transfer_function.numerator[0]')" ] && ok || bad "uncertain-file: other draws than --uncertain"
printf -- '- {key: a, distribution: normal, mean: 1, sd: 2}\n' >"$tmp/unc-bad.yaml"
check uncertain-file-bad 64 "$uavmpc" sweep "$turb" --seeds 1:2 --uncertain-file "$tmp/unc-bad.yaml" -o "$tmp/x6"
contains uncertain-file-bad "$tmp/err" "unc-bad.yaml:1: [0].sd: unknown key"
# tune over seeds: a statistic of the runs as the objective, the seeds in the report.
check tune-seeds 0 "$uavmpc" tune "$turb" --param controller.move_weight=0.01:10:log --seeds 1:5 \
  --uncertain "plant.transfer_function.numerator[0]=normal:1.1965:0.1" --minimize p.iae:p95 --max-evals 8 \
  --report "$tmp/tune.json" -q
contains tune-seeds "$tmp/tune.json" '"count": 5'
check tune-bad-metric 64 "$uavmpc" tune "$turb" --param controller.move_weight=0.01:10:log --seeds 1:3 --minimize p.iae:p99 -q
contains tune-bad-metric "$tmp/err" "unknown metric 'p.iae:p99'"
check tune-uncertain-alone 64 "$uavmpc" tune "$turb" --param controller.move_weight=0.01:10:log --minimize p.iae \
  --uncertain "controller.move_weight=uniform:1:2" -q
# Bad options: exit 64 and a message naming them.
check no-seeds 64 "$uavmpc" sweep "$turb" --uncertain "controller.move_weight=uniform:1:2" --grid seed=1,2 -o "$tmp/x1"
contains no-seeds "$tmp/err" "--uncertain needs --seeds"
check bad-dist 64 "$uavmpc" sweep "$turb" --seeds 1:3 --uncertain "controller.move_weight=gamma:1:2" -o "$tmp/x2"
contains bad-dist "$tmp/err" "unknown distribution 'gamma'"
check bad-seeds 64 "$uavmpc" sweep "$turb" --seeds 5:1 -o "$tmp/x3"
contains bad-seeds "$tmp/err" "--seeds 5:1: expected FIRST:LAST"
check seed-twice 64 "$uavmpc" sweep "$turb" --seeds 1:3 --grid seed=1,2 -o "$tmp/x4"
contains seed-twice "$tmp/err" "the grid already has a seed axis"
[ -e "$tmp/x1" ] || [ -e "$tmp/x2" ] || [ -e "$tmp/x3" ] || [ -e "$tmp/x4" ] || [ -e "$tmp/x5" ] || [ -e "$tmp/x6" ] && bad "bad options: a directory was made" || ok
# --resume of a campaign with other uncertain parameters is another sweep.
check resume-other 64 "$uavmpc" sweep "$turb" "${mc[@]:0:2}" --uncertain "plant.transfer_function.numerator[0]=normal:1.1965:0.2" \
  --grid controller.move_weight=0.5,2 --no-traces --resume -o "$tmp/j1"
contains resume-other "$tmp/err" "not the same sweep: uncertain differs"

echo "montecarlo: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
