#!/usr/bin/env bash
# Flight-path missions (issue 11) end to end: the shipped L1 missions run, write the mission columns,
# the geometry sidecar and the summary's mission metrics; the loiter radius error after capture is
# at most 1 m in calm air; a 60 m straight-line offset is captured by the L1 + LQR cascade (the
# figure is printed); the sidecar is what `plot --top-view` reads.
#   mission_tests.sh UAVMPC SOURCE_DIR
set -u
uavmpc=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/checks.sh"  # pass/fail counters, check, contains, lacks
json() { python3 -c "import json,sys; d=json.load(open('$1')); print(eval('d' + sys.argv[1]))" "$2"; }

for m in route loiter mast; do
  check "$m" 0 "$uavmpc" run "$src/configs/mission_${m}_l1.yaml" -o "$tmp/$m.csv" --summary "$tmp/$m.json"
  head -n 1 "$tmp/$m.csv" | grep -q ',north,east,heading,course,cross_track,heading_error,along_track,bank_command' &&
    ok || { bad "$m: the mission columns"; head -n 1 "$tmp/$m.csv"; }
  [ -s "$tmp/$m.geometry.json" ] && ok || bad "$m: no geometry sidecar"
  contains "$m-sidecar" "$tmp/$m.geometry.json" '"uavmpc-geometry-1"'
  contains "$m-summary" "$tmp/$m.json" '"capture_time"'
done
contains mast-column "$tmp/mast.csv" "separation_mast"
contains mast-summary "$tmp/mast.json" '"time_inside_keep_out"'
# The mast is 40 m right of the leg, 15 m of radius and margin: L1 holds the line, clear of it.
sep=$(json "$tmp/mast.json" "['mission']['separation']['mast']['min']")
python3 -c "import sys; sys.exit(0 if 20 < $sep < 30 else 1)" && ok || bad "mast: minimum separation $sep m, expected 20-30"

# Loiter: after capture (t >= 60 s) the distance from the centre (300, 0) stays within 1 m of 120 m.
worst=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  $c["t"] >= 60 { d = sqrt(($c["north"] - 300)^2 + ($c["east"])^2) - 120; if (d < 0) d = -d; if (d > w) w = d }
  END { printf "%.6f", w }' "$tmp/loiter.csv")
echo "loiter: radius error after 60 s at most $worst m"
python3 -c "import sys; sys.exit(0 if $worst <= 1.0 else 1)" && ok || bad "loiter: radius error $worst m > 1 m"

# 60 m straight-line offset: the mast mission without the mast, starting 60 m left of the line.
check offset 0 "$uavmpc" run "$src/configs/mission_mast_l1.yaml" --set mission.initial.east=-60 \
  --set 'mission.obstacles=[]' -o "$tmp/offset.csv" --summary "$tmp/offset.json"
capture=$(json "$tmp/offset.json" "['mission']['capture_time']")
overshoot=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } $c["cross_track"] > w { w = $c["cross_track"] }
  END { printf "%.3f", w }' "$tmp/offset.csv")
echo "L1 + LQR: 60 m offset captured (|e_y| <= 1 m from then on) at t = $capture s, overshoot $overshoot m"
python3 -c "import sys; sys.exit(0 if 8 < $capture < 25 and $overshoot < 5 else 1)" && ok ||
  bad "offset: capture $capture s, overshoot $overshoot m"

echo "mission: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
