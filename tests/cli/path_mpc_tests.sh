#!/usr/bin/env bash
# The MPC path follower from YAML (controller type path_mpc, issue 11 items 3a and 4): the shipped
# path-MPC missions run, record the path errors and separations, keep clear of their keep-out
# regions (the inflated boundary to within 1 m: at least 4 m outside the 5 m margin's
# obstacle or protected zone), pass on the side the rule gives; `compare` sets the path MPC
# against the L1 cascade on one route with the mission metrics as rows; in moderate turbulence, 20
# gust realisations each of the head-on and crossing encounters stay out of the protected zone; a
# scripted intruder track flies like the constant-velocity one; validate and info describe the
# designs. The figures are printed.
#   path_mpc_tests.sh UAVMPC SOURCE_DIR
set -u
uavmpc=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/checks.sh"  # pass/fail counters, check, contains, lacks
json() { python3 -c "import json,sys; d=json.load(open('$1')); print(eval('d' + sys.argv[1]))" "$2"; }
# column CSV NAME: the values of one column (one per line)
column() { awk -F, -v n="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == n) c = i; next } { print $c }' "$1"; }

for m in route mast headon crossing; do
  check "$m" 0 "$uavmpc" run "$src/configs/mission_${m}_mpc.yaml" -o "$tmp/$m.csv" --summary "$tmp/$m.json"
  head -n 1 "$tmp/$m.csv" | grep -q ',north,east,heading,course,' && ok || bad "$m: the plant's mission columns"
  head -n 1 "$tmp/$m.csv" | grep -q 'cross_track,heading_error,along_track' && ok || bad "$m: the path columns"
  lacks "$m-no-l1" "$tmp/$m.csv" "bank_command"
  [ -s "$tmp/$m.geometry.json" ] && ok || bad "$m: no geometry sidecar"
  contains "$m-summary" "$tmp/$m.json" '"capture_time"'
  # every QP solved (qp_status 1), no fallback
  n_bad=$(column "$tmp/$m.csv" qp_status | awk '$1 != 1' | wc -l)
  [ "$n_bad" -eq 0 ] && ok || bad "$m: $n_bad samples without a solved QP"
done

# The predicted paths at prediction_times are in the sidecars (30 points: the keep-out samples of a
# 6 s horizon), and the top view draws them (when gnuplot is installed).
for m in mast headon crossing; do
  python3 -c "
import json; g=json.load(open('$tmp/$m.geometry.json')); p=g['predictions']
assert len(p) == 2 and all(len(x['north']) == 30 == len(x['east']) for x in p), p" && ok ||
    bad "$m: the sidecar's predictions: $(head -c 300 "$tmp/$m.geometry.json")"
done
if command -v gnuplot >/dev/null; then
  check topview 0 "$uavmpc" plot --top-view "$tmp/headon.csv" -o "$tmp/headon.svg"
  contains topview-prediction "$tmp/headon.svg" "MPC prediction"
fi

# Keep-out: minimum separation from the inflated boundary and the side passed (e_y > 0: right).
for m in mast:mast headon:intruder crossing:intruder; do
  name=${m%%:*} region=${m##*:}
  sep=$(json "$tmp/$name.json" "['mission']['separation']['$region']['min']")
  at=$(json "$tmp/$name.json" "['mission']['separation']['$region']['min_time']")
  side=$(awk -F, -v t="$at" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["t"] + 0 == t + 0 { print ($c["cross_track"] > 0 ? "right" : "left") }' "$tmp/$name.csv")
  echo "path MPC, $name: minimum separation from the inflated $region $sep m at t = $at s, passed on the $side"
  python3 -c "import sys; sys.exit(0 if $sep > -1.0 else 1)" && ok || bad "$name: separation $sep m"
  [ "$side" = right ] && ok || bad "$name: passed on the $side, expected right"
done

# Moderate Dryden turbulence (the block of mission_route_mpc_turbulent.yaml), 20 gust realisations
# (seeds 1-20) of the head-on and crossing encounters: the aircraft must never enter the intruder's
# protected zone itself (separation from the zone + 5 m margin > -5 m). The worst is printed.
turbulence='turbulence={model: dryden_8785c, severity: moderate, altitude: 100, airspeed: 19, wingspan: 2, fade_in: 1, coupling: {v: {state: v}, p: {state: p, exclude: [phi]}, r: {state: r, exclude: [v, phi]}}}'
# The 40 runs use the integrator method zoh (the lateral model exact, the kinematics by RK4; a tenth
# of CVODE's time); seed 1 of each is also run with CVODE: the same separation to 1e-4 m.
for m in headon crossing; do
  worst=1e9; list=""
  for seed in $(seq 1 20); do
    check "turbulent-$m-$seed" 0 "$uavmpc" run "$src/configs/mission_${m}_mpc.yaml" --set "$turbulence" --set seed=$seed \
      --set simulation.integrator.method=zoh --summary "$tmp/turb.json"
    if [ "$seed" = 1 ]; then
      check "turbulent-$m-cvode" 0 "$uavmpc" run "$src/configs/mission_${m}_mpc.yaml" --set "$turbulence" --set seed=1 \
        --set simulation.integrator.method=bdf --summary "$tmp/turb_cvode.json"
      a=$(json "$tmp/turb.json" "['mission']['separation']['intruder']['min']")
      b=$(json "$tmp/turb_cvode.json" "['mission']['separation']['intruder']['min']")
      python3 -c "import sys; sys.exit(0 if abs($a - $b) < 1e-4 else 1)" && ok || bad "turbulent $m: zoh $a m, CVODE $b m"
    fi
    sep=$(json "$tmp/turb.json" "['mission']['separation']['intruder']['min']")
    list="$list $(printf '%.2f' "$sep")"
    worst=$(python3 -c "print(min($worst, $sep))")
  done
  echo "path MPC, $m in moderate turbulence, seeds 1-20: minimum separation from the zone + margin (m):$list; worst $worst m"
  python3 -c "import sys; sys.exit(0 if $worst > -5.0 else 1)" && ok || bad "turbulent $m: worst separation $worst m enters the zone"
done

# A scripted intruder track (mission.intruders[].track) along the head-on intruder's straight line
# flies the same encounter: the same minimum separation to 1e-6 m.
check scripted 0 "$uavmpc" run "$src/configs/mission_headon_mpc.yaml" \
  --set 'mission.intruders=[{name: intruder, track: {times: [0, 40], positions: [[600, 0], [-160, 0]]}, radius: 40, margin: 5}]' \
  -o "$tmp/scripted.csv" --summary "$tmp/scripted.json"
sep_s=$(json "$tmp/scripted.json" "['mission']['separation']['intruder']['min']")
sep_c=$(json "$tmp/headon.json" "['mission']['separation']['intruder']['min']")
echo "scripted head-on track: minimum separation $sep_s m (constant velocity: $sep_c m)"
python3 -c "import sys; sys.exit(0 if abs($sep_s - ($sep_c)) < 1e-6 else 1)" && ok || bad "scripted: $sep_s vs $sep_c"
python3 -c "import json; g=json.load(open('$tmp/scripted.geometry.json')); print(len(g['intruders']))" | grep -qx 1 && ok ||
  bad "scripted: the sidecar lacks the intruder"
# The same track from a CSV file (mission.intruders[].track.file): the same trace.
printf 't,north,east\n0,600,0\n40,-160,0\n' > "$tmp/track.csv"
check track-file 0 "$uavmpc" run "$src/configs/mission_headon_mpc.yaml" \
  --set "mission.intruders=[{name: intruder, track: {file: $tmp/track.csv}, radius: 40, margin: 5}]" -o "$tmp/file.csv"
cmp -s "$tmp/file.csv" "$tmp/scripted.csv" && ok || bad "track file: the trace differs from the inline track's"
printf 't,north\n0,600\n' > "$tmp/bad_track.csv"
check track-file-bad 2 "$uavmpc" run "$src/configs/mission_headon_mpc.yaml" \
  --set "mission.intruders=[{name: intruder, track: {file: $tmp/bad_track.csv}, radius: 40}]" -o "$tmp/bad.csv"
contains track-file-bad-msg "$tmp/err" "the header has no value column 'east'"
[ ! -e "$tmp/bad.csv" ] && ok || bad "track file: output written after an error"

# The route: captured sooner than the L1 cascade on the same route; compare puts them side by side.
check compare 0 "$uavmpc" compare "$src/configs/mission_route_l1.yaml" "$src/configs/mission_route_mpc.yaml" \
  --kpi mission. -o "$tmp/cmp" --no-plot
cp "$tmp/out" "$tmp/compare.txt"
contains compare-capture "$tmp/compare.txt" "mission.capture_time"
contains compare-rms "$tmp/compare.txt" "mission.cross_track.rms"
l1=$(python3 -c "import json; d=json.load(open('$tmp/cmp/compare.json')); e=[x for x in d['controllers'] if x['label']=='mission_route_l1'][0]; print(e['kpis']['mission.capture_time'])")
mpc=$(python3 -c "import json; d=json.load(open('$tmp/cmp/compare.json')); e=[x for x in d['controllers'] if x['label']=='mission_route_mpc'][0]; print(e['kpis']['mission.capture_time'])")
echo "route capture (|e_y| <= 1 m from then on): L1 + LQR $l1 s, path MPC $mpc s"
python3 -c "import sys; sys.exit(0 if $mpc < $l1 else 1)" && ok || bad "route: path MPC capture $mpc s not before L1 $l1 s"

# A different task is still refused (the mission belongs to the task).
check compare-task 2 "$uavmpc" compare "$src/configs/mission_route_mpc.yaml" "$src/configs/mission_mast_mpc.yaml" --no-plot
contains compare-task-msg "$tmp/err" "differs from"

# validate and info describe the designs (one per path curvature: straight legs and the 80 m arcs).
check validate 0 "$uavmpc" validate "$src/configs/mission_route_mpc.yaml"
contains validate-designs "$tmp/out" "path MPC: 2 design(s)"
check info 0 "$uavmpc" info "$src/configs/mission_route_mpc.yaml" --json
python3 -c "import json; d=json.load(open('$tmp/out')); c=d['controller']; assert c['type']=='path_mpc' and len(c['designs'])==2 and abs(c['designs'][1]['radius']-80)<1e-9, c" &&
  ok || bad "info --json: $(head -c 600 "$tmp/out")"

echo "path_mpc: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
