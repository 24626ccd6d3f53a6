#!/usr/bin/env bash
# Issue 18 item 3 for the options the scenario fuzzer does not reach: hostile values for every
# option of sweep, compare, metrics, plot, collect and tune (grids and ranges, seeds, uncertain
# parameters, job counts, nan and inf, empty and binary files, huge titles and sizes, wrong
# directories). None may end in exit 70 (internal error), a signal or a hang; the ones that did
# before are checked for their exit code and message.
#   usage: hostile_options_tests.sh UAVMPC SOURCE_DIR
set -u
u=$(readlink -f "$1"); src=$(cd "$2" && pwd)
w=$(mktemp -d); trap 'rm -rf "$w"' EXIT
cfg=$src/configs/paper_fig4.yaml
cd "$w"
printf 't,y_p,u_delta_a\n0,0,1\n0.1,1,2\n' > ok.csv
printf 't,y_p\n' > header_only.csv
printf '' > empty.csv
printf 't,y_p\n0,nan\n0.1,inf\n' > nonfinite.csv
printf 't,y_p\n0,a\n0.1,b\n' > text.csv
printf 't,y_p\n1,0\n0,1\n' > backwards.csv
printf 't,t,y_p\n0,0,1\n' > dupcol.csv
printf 'x,y\n1,2\n' > no_t.csv
head -c 3000 /dev/urandom > binary.csv
printf 'controller.move_weight=\n' > sf_bad.txt
printf -- '- {key: controller.move_weight, distribution: normal, mean: 1}\n' > unc_bad.yaml
printf 'garbage: [\n' > unc_yaml.yaml
fails=0
count=0
# Every command: no exit 70 (internal error), no signal, no 60 s hang; its exit code kept for the
# expectations below.
run() {
  local rc
  timeout 60 "$@" > /dev/null 2> err.txt
  rc=$?
  count=$((count + 1))
  last_rc=$rc
  last_err=$(head -c 300 err.txt | tr '\n' ' ')
  if [ $rc -eq 70 ] || [ $rc -ge 124 ]; then
    echo "FAIL (exit $rc): $* -- $last_err"
    fails=$((fails + 1))
  fi
}
# The exit code and message of the last command.
expect() {  # CODE TEXT
  if [ "$last_rc" -ne "$1" ] || [[ "$last_err" != *"$2"* ]]; then
    echo "FAIL: expected exit $1 with '$2', got $last_rc: $last_err"
    fails=$((fails + 1))
  fi
}
n=0
for g in "controller.move_weight=" "=1,2" "controller.move_weight=1:0:5" "controller.move_weight=1:-1:5" \
         "controller.move_weight=5:1:1" "controller.move_weight=1:1e-300:2" "controller.move_weight=1e308:1e308:1e308" \
         "controller.move_weight=nan,1" "controller.move_weight=inf:1:5" "nokey" "controller.nope=1,2" \
         "controller.move_weight=1;2;" "controller.move_weight=[1,2" "controller.move_weight=1:1:5:log" \
         "plant.inputs.99999999999999999999.unit=a,b" "controller.move_weight=0.1:2:1e9"; do
  n=$((n+1)); rm -rf sw$n; run "$u" sweep "$cfg" --grid "$g" -o sw$n --no-traces -q
done
for opt in "--seeds 5:1" "--seeds a:b" "--seeds 1:1e12" "--seeds 1:99999999999" "--seeds -1:2" "--seeds 1" \
           "--seeds 1:2 --uncertain controller.move_weight=normal:1" "--seeds 1:2 --uncertain controller.move_weight=normal:1:-1" \
           "--seeds 1:2 --uncertain controller.move_weight=uniform:2:1" "--seeds 1:2 --uncertain x=normal:1:1" \
           "--seeds 1:2 --uncertain-file unc_bad.yaml" "--seeds 1:2 --uncertain-file unc_yaml.yaml" "--seeds 1:2 --uncertain-file /nonexistent" \
           "--seeds 1:2 --uncertain-file /tmp" "-j 100000" "-j -1" "--timeout nan" "--timeout -1" "--max-memory 0" "--max-memory nan" \
           "--sweep-file /nonexistent" "--sweep-file /tmp" "--sweep-file sf_bad.txt" "--sweep-file binary.csv" "--emit-jobs --slurm" \
           "--resume" "--grid controller.move_weight=1,2 --grid controller.move_weight=3"; do
  n=$((n+1)); rm -rf sw$n; run "$u" sweep "$cfg" --grid controller.move_weight=1,2 $opt -o sw$n -q
done
for opt in --timeout --max-memory; do
  for v in nan inf -inf; do
    rm -rf swn; run "$u" sweep "$cfg" --grid controller.move_weight=1,2 "$opt" "$v" -o swn -q
    expect 64 "$opt: must be a finite number"
  done
done
run "$u" run "$cfg" -o r.csv --timeout nan
expect 64 "--timeout: must be a finite number"
run "$u" sweep "$cfg" --grid controller.move_weight=1,2 -o /dev/null -q
run "$u" sweep "$cfg" --grid controller.move_weight=1,2 -o ok.csv -q
run "$u" sweep "$cfg" --grid controller.move_weight=1,2 -o "" -q
expect 64 "the sweep directory must not be empty"
[ -e points ] || [ -e summary.csv ] && { echo "FAIL: sweep -o '' wrote into the working directory"; fails=$((fails + 1)); }
for v in "A:controller.move_weight=2" "A" ":controller.move_weight=2" "A:" "A:controller.nope=1" "A:controller.type=pid" \
         "A:controller.move_weight=2;B:x" "$(printf 'A%.0s' {1..5000}):controller.move_weight=2" "A:controller.move_weight=2;;"; do
  n=$((n+1)); rm -rf c$n; run "$u" compare "$cfg" --variant "$v" -o c$n --no-plot -q
done
run "$u" compare "$cfg" "$src/configs/trainer60_bank_lqr.yaml" -o cmix --no-plot -q
run "$u" compare "$cfg" --kpi "" -o ck --no-plot -q
run "$u" compare "$cfg" --kpi "nonexistent." -o ck2 --no-plot -q
run "$u" compare "$cfg" "$cfg" -o cdup --no-plot -q
run "$u" compare -o cnone --no-plot -q
run "$u" compare "$cfg" -o ok.csv --no-plot -q
for f in ok.csv header_only.csv empty.csv nonfinite.csv text.csv backwards.csv dupcol.csv no_t.csv binary.csv /nonexistent /tmp; do
  run "$u" metrics "$f" --output y_p
  run "$u" metrics "$f" --output y_p --json --input u_delta_a --reference y_p
  run "$u" plot "$f" -o p.png -q
  run "$u" plot "$f" -o p.svg --script - -q
done
run "$u" metrics nonfinite.csv --output y_p
expect 64 "column y_p is not finite at row 2 (t = 0): nan"
run "$u" plot nonfinite.csv -o p.png -q
expect 64 "column y_p has no finite value to plot"
run "$u" plot header_only.csv -o p.png -q
expect 64 "no data rows to plot"
run "$u" metrics ok.csv --output nope
run "$u" metrics ok.csv --output y_p --final nan
expect 64 "--final must be a finite number"
run "$u" metrics ok.csv --output y_p --rise-limits 0.9 0.1
run "$u" metrics ok.csv --output y_p --rise-limits nan 1
run "$u" metrics ok.csv --output y_p --initial inf
expect 64 "--initial must be a finite number"
run "$u" plot ok.csv -o p.gif
run "$u" plot ok.csv -o p.png --size 0x0
run "$u" plot ok.csv -o p.png --size 99999999x99999999
run "$u" plot ok.csv -o p.png --size abc
run "$u" plot ok.csv -o p.png --top-view
run "$u" plot ok.csv -o p.png --top-view --geometry binary.csv
run "$u" plot ok.csv -o p.png --time-marks -1 --top-view
run "$u" plot ok.csv -o p.png --x nope --y nope
run "$u" plot ok.csv -o p.png --label a --label b --label c
run "$u" plot ok.csv -o p.png --title "$(head -c 100000 /dev/zero | tr '\0' x)"
run "$u" plot ok.csv -o /dev/null
run "$u" plot ok.csv -o ok.csv
run "$u" plot sw1 -o p.png
run "$u" collect /nonexistent
run "$u" collect /tmp -q
run "$u" collect sw17 -o -
run "$u" collect ok.csv
for p in "controller.move_weight=" "controller.move_weight=1:0" "controller.move_weight=0:1:log" "controller.move_weight=-1:1:log" \
         "controller.move_weight=nan:1" "controller.move_weight=1:2@5" "controller.move_weight=1:2@x" "controller.nope=1:2" \
         "controller.type=1:2" "controller.move_weight=1e308:1e308"; do
  run "$u" tune "$cfg" --param "$p" --minimize p.iae --max-evals 3 -q
done
for m in "--minimize nope" "--minimize p.iae --maximize p.iae" "--require p.iae<<1" "--require nope<=1" "--max-evals 0" "--max-evals -5" \
         "--xtol nan" "--algorithm nope" "--algorithm bobyqa --require p.iae<=1" "--seeds 3:1" "--minimize margins.nope"; do
  run "$u" tune "$cfg" --param controller.move_weight=0.1:10 --minimize p.iae $m --max-evals 3 -q
done

if [ $fails -gt 0 ]; then echo "$fails of $count commands failed"; exit 1; fi
echo "ok: $count hostile command lines, no internal error, crash or hang"
