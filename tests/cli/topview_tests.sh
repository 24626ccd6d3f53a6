#!/usr/bin/env bash
# The top view of a mission (`uavmpc plot --top-view`, issue 11): a hand-built mission (a synthetic
# trace written by awk and its geometry sidecar as a heredoc), rendered to PNG and SVG; the SVG's
# series and regions, equal scales (from the SVG's coordinates and the script's ranges), errors, and
# an overlay of two L1 flights written by the hidden unit test case [.topview-demo].
#   topview_tests.sh UAVMPC UNIT_TESTS SOURCE_DIR
set -u
uavmpc=$1; unit_tests=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/checks.sh"  # pass/fail counters, check, contains, lacks
png_ok() { [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
svg_ok() {  # XML-ish: declaration, one <svg> element closed at the end, balanced groups
  [ -s "$1" ] && head -n 1 "$1" | grep -q '^<?xml' && grep -q '<svg' "$1" && tail -n 2 "$1" | grep -q '</svg>' &&
    [ "$(grep -o '<g[ >]' "$1" | wc -l)" -eq "$(grep -o '</g>' "$1" | wc -l)" ]
}
quiet() {  # quiet NAME: nothing on stderr (gnuplot's warnings are relayed there)
  if [ -s "$tmp/err" ]; then bad "$1: printed on stderr"; cat "$tmp/err"; else ok; fi
}
if ! command -v gnuplot > /dev/null; then bad "gnuplot is not installed (apt-get install gnuplot-nox): the plot tests need it"; fi

# --- a mission by hand ---------------------------------------------------------------------------
# The aircraft flies north along east = 0 at 20 m/s for 50 s (path: waypoint 0 → 1, one line); a
# mast (disc, radius 20 m, margin 10 m) at (500, 100), a block (rectangle 100 m north × 90 m east)
# west of the path, and a glider (zone radius 50 m) flying south-west, (1000, 400) − (20, 8)·t.
m=$tmp/mission; mkdir -p "$m"
awk 'BEGIN {
  print "t,north,east,heading,course,cross_track,heading_error,separation_mast,separation_block,separation_glider,u_phi"
  for (t = 0; t <= 50; t++) {
    n = 20 * t; gn = 1000 - 20 * t; ge = 400 - 8 * t
    mast = sqrt((n - 500)^2 + 100^2) - 30
    dn = (n < 200) ? 200 - n : (n > 300 ? n - 300 : 0); block = sqrt(dn^2 + 60^2)
    glider = sqrt((n - gn)^2 + ge^2) - 50
    printf "%d,%d,0,0,0,0,0,%.6f,%.6f,%.6f,0\n", t, n, mast, block, glider
  }
}' > "$m/run.csv"
circle() {  # circle N E R: the "north" and "east" arrays of a closed circle, 2° steps
  awk -v n="$1" -v e="$2" -v r="$3" 'BEGIN {
    pi = atan2(0, -1)
    for (i = 0; i <= 180; i++) { b = (i == 180 ? 0 : i) * pi / 90; N = N sep (n + r * cos(b)); E = E sep (e + r * sin(b)); sep = ", " }
    printf "{\"north\": [%s], \"east\": [%s]}", N, E
  }'
}
track() {  # the glider's track at the trace's times
  awk 'BEGIN { for (t = 0; t <= 50; t++) { T = T sep t; N = N sep (1000 - 20 * t); E = E sep (400 - 8 * t); sep = ", " }
    printf "{\"t\": [%s], \"north\": [%s], \"east\": [%s]}", T, N, E }'
}
cat > "$m/run.geometry.json" << EOF
{
  "format": "uavmpc-geometry-1",
  "path": {
    "closed": false,
    "waypoints": [{"north": 0, "east": 0, "turn": "fly-by", "radius": 0},
                  {"north": 1000, "east": 0, "turn": "fly-by", "radius": 0}],
    "segments": [{"kind": "line", "start": {"north": 0, "east": 0}, "end": {"north": 1000, "east": 0}}],
    "polyline": {"north": [0, 1000], "east": [0, 0]}
  },
  "obstacles": [
    {"name": "mast", "kind": "disc", "centre": {"north": 500, "east": 100}, "radius": 20, "margin": 10,
     "outline": $(circle 500 100 30)},
    {"name": "block", "kind": "polygon", "vertices": {"north": [200, 300, 300, 200], "east": [-150, -150, -60, -60]},
     "margin": 0, "outline": {"north": [200, 300, 300, 200, 200], "east": [-150, -150, -60, -60, -150]}}
  ],
  "intruders": [{"name": "glider", "radius": 50, "margin": 0, "track": $(track)}],
  "predictions": [{"t": 10, "north": [220, 240, 260, 280, 300], "east": [1, 3, 6, 10, 15]}]
}
EOF

check topview-png 0 "$uavmpc" plot --top-view "$m/run.csv" -o "$m/top.png";  quiet topview-png
png_ok "$m/top.png" && ok || bad "topview-png: not a PNG"
check topview-svg 0 "$uavmpc" plot --top-view "$m/run.csv" --label "hand-flown" -o "$m/top.svg";  quiet topview-svg
svg_ok "$m/top.svg" && ok || bad "topview-svg: not SVG"
for series in "keep-out region" "margin" "path" "waypoints" "intruder glider" "hand-flown" "MPC prediction" \
  "closest to glider at t = 26 s (separation 146.1 m)" "start" "mast" "block" "east [m]" "north [m]" "t = 10 s"; do
  contains topview-svg "$m/top.svg" ">$series<"
done
ls -A "$m" | grep -q 'tmp-' && bad "topview: left a temporary file" || ok

# The keep-out fill polygons in the SVG (fill rgb(246, 196, 196)), as "width height points" in pixels.
polygons() {
  awk '/<polygon fill = .rgb\(246, 196, 196\)/ { inside = 1; pts = "" }
    inside { pts = pts " " $0; if ($0 ~ /\/>/) { inside = 0;
      sub(/.*points = ./, "", pts); sub(/.\/>.*/, "", pts); n = split(pts, p, /[ ,\t]+/)
      x0 = y0 = 1e9; x1 = y1 = -1e9; k = 0
      for (i = 1; i < n; i += 2) { if (p[i] == "") { i--; continue } x = p[i] + 0; y = p[i + 1] + 0; k++
        if (x < x0) x0 = x; if (x > x1) x1 = x; if (y < y0) y0 = y; if (y > y1) y1 = y }
      printf "%.3f %.3f %d\n", x1 - x0, y1 - y0, k } }' "$1"
}
polygons "$m/top.svg" > "$tmp/polygons"
# the mast's disc (radius 20 m: as wide as high), the block (90 m east, 100 m north), the legend's sample
[ "$(wc -l < "$tmp/polygons")" -ge 3 ] && ok || { bad "topview-svg: expected the two regions' fills and the key's"; cat "$tmp/polygons"; }
check topview-script 0 "$uavmpc" plot --top-view "$m/run.csv" -o "$m/top.svg" --script "$tmp/top.gp"
scale=$(sed -n 's/^# equal scales: \([0-9.e+-]*\) m per pixel.*/\1/p' "$tmp/top.gp")
[ -n "$scale" ] && ok || bad "topview-script: no scale comment"
awk -v s="$scale" 'NR == 1 { d = 40 / s; if (($1 - d)^2 > 0.25 || ($2 - d)^2 > 0.25) { print "disc " $1 " x " $2 " px, expected " d; exit 1 } }
  NR == 2 { if (($1 - 90 / s)^2 > 0.25 || ($2 - 100 / s)^2 > 0.25) { print "block " $1 " x " $2 " px, expected " 90 / s " x " 100 / s; exit 1 } }' \
  "$tmp/polygons" && ok || bad "topview-svg: the regions are not drawn at one scale on both axes"
[ -e "$m/top.svg" ] && ok || bad "topview-script: removed the figure"

# Equal scales from the script: the ranges over the plot area (margins at screen fractions × size).
equal_scales() {  # equal_scales SCRIPT: x span / plot width = y span / plot height
  awk '{ gsub(/\[/, " "); gsub(/\]/, " "); gsub(/:/, " "); gsub(/,/, " ") }
    /^ *set terminal/ { for (i = 1; i <= NF; i++) if ($i == "size") { W = $(i + 1); H = $(i + 2) } }
    /^set xrange/ { x0 = $3; x1 = $4 } /^set yrange/ { y0 = $3; y1 = $4 }
    /^set lmargin at screen/ { l = $5 } /^set rmargin at screen/ { r = $5 }
    /^set tmargin at screen/ { t = $5 } /^set bmargin at screen/ { b = $5 }
    END { sx = (x1 - x0) / ((r - l) * W); sy = (y1 - y0) / ((t - b) * H)
      if (W == 0 || sx <= 0 || (sx - sy)^2 > (1e-9 * sx)^2) { print "x: " sx " m/px, y: " sy " m/px"; exit 1 } }' "$1"
}
equal_scales "$tmp/top.gp" && ok || bad "topview-script: unequal scales"
for size in 1200x500 500x1100 640x480; do
  check "topview-size-$size" 0 "$uavmpc" plot --top-view "$m/run.csv" -o "$m/s.png" --size "$size" --script "$tmp/s.gp"
  equal_scales "$tmp/s.gp" && ok || bad "topview --size $size: unequal scales"
  grep -q "size ${size/x/,} " "$tmp/s.gp" && ok || bad "topview --size $size: not the terminal size"
done
check topview-size-png 0 "$uavmpc" plot --top-view "$m/run.csv" -o "$m/wide.png" --size 1200x500 --time-marks 5
quiet topview-size-png;  png_ok "$m/wide.png" && ok || bad "topview --size: not a PNG"

# A compare directory: its controllers' traces, the geometry beside the first.
c=$tmp/cmp; mkdir -p "$c/mpc" "$c/l1"; echo '{}' > "$c/compare.json"; echo 'kpi,mpc,l1' > "$c/compare.csv"
cp "$m/run.csv" "$c/mpc/trace.csv"; cp "$m/run.geometry.json" "$c/mpc/trace.geometry.json"
awk -F, -v OFS=, 'NR > 1 { $3 = 5 } { print }' "$m/run.csv" > "$c/l1/trace.csv"
check topview-compare-dir 0 "$uavmpc" plot --top-view "$c" -o "$c/top.svg";  quiet topview-compare-dir
for series in ">mpc<" ">l1<" ">mpc vs l1<" ">l1: closest to glider at t = "; do contains topview-compare-dir "$c/top.svg" "$series"; done

# --- errors --------------------------------------------------------------------------------------
mkdir -p "$tmp/alone"; cp "$m/run.csv" "$tmp/alone/run.csv"
check topview-no-sidecar 4 "$uavmpc" plot --top-view "$tmp/alone/run.csv" -o "$tmp/alone/top.png"
contains topview-no-sidecar "$tmp/err" "$tmp/alone/run.geometry.json: no mission geometry beside $tmp/alone/run.csv"
contains topview-no-sidecar "$tmp/err" "--geometry FILE"
[ "$(ls -A "$tmp/alone")" = "run.csv" ] && ok || { bad "topview-no-sidecar: wrote something"; ls -A "$tmp/alone"; }
check topview-geometry 0 "$uavmpc" plot --top-view "$tmp/alone/run.csv" --geometry "$m/run.geometry.json" -o "$tmp/alone/top.svg"
quiet topview-geometry;  contains topview-geometry "$tmp/alone/top.svg" ">intruder glider<"
contains topview-title "$tmp/alone/top.svg" ">run<"  # the title: the trace's file name
check topview-geometry-missing 4 "$uavmpc" plot --top-view "$m/run.csv" --geometry "$tmp/none.json" -o "$tmp/n.svg"
contains topview-geometry-missing "$tmp/err" "--geometry $tmp/none.json: no such file"
sed 's/uavmpc-geometry-1/uavmpc-geometry-0/' "$m/run.geometry.json" > "$tmp/alone/run.geometry.json"
check topview-bad-format 4 "$uavmpc" plot --top-view "$tmp/alone/run.csv" -o "$tmp/alone/top.png"
contains topview-bad-format "$tmp/err" "run.geometry.json: format: expected \"uavmpc-geometry-1\" (got \"uavmpc-geometry-0\")"
sed 's/"radius": 50,/"radius": "50",/' "$m/run.geometry.json" > "$tmp/alone/run.geometry.json"
check topview-bad-type 4 "$uavmpc" plot --top-view "$tmp/alone/run.csv" -o "$tmp/alone/top.png"
contains topview-bad-type "$tmp/err" "run.geometry.json: intruders[0].radius: expected a number (got \"50\")"
[ -e "$tmp/alone/top.png" ] && bad "topview-bad-type: wrote the figure" || ok
cut -d, -f1,2,4- "$m/run.csv" > "$tmp/alone/run.csv"  # no east column
cp "$m/run.geometry.json" "$tmp/alone/run.geometry.json"
check topview-no-east 64 "$uavmpc" plot --top-view "$tmp/alone/run.csv" -o "$tmp/alone/top.png"
contains topview-no-east "$tmp/err" "not a mission trace: the top view needs the columns t, north and east (no east)"
check topview-with-y 64 "$uavmpc" plot --top-view "$m/run.csv" --y p.iae -o "$tmp/n.svg"
check topview-with-style 64 "$uavmpc" plot --top-view "$m/run.csv" --style lines -o "$tmp/n.svg"
check geometry-without-top-view 64 "$uavmpc" plot "$m/run.csv" --geometry "$m/run.geometry.json" -o "$tmp/n.svg"
check topview-no-gnuplot 69 env PATH=/nonexistent "$uavmpc" plot --top-view "$m/run.csv" -o "$tmp/n.svg"
[ -e "$tmp/n.svg" ] && bad "topview: an error wrote the figure" || ok

# --- an L1 flight of a real route, and an overlay of two -------------------------------------------
d=$tmp/demo; mkdir -p "$d"
check demo 0 env UAVMPC_TOPVIEW_DEMO="$d" "$unit_tests" "[.topview-demo]"
for f in l1.csv l1_p12.csv l1.geometry.json; do [ -s "$d/$f" ] && ok || bad "demo: $f"; done
head -n 1 "$d/l1.csv" | grep -q '^t,north,east,heading,course,cross_track,heading_error,separation_mast,separation_hangar,separation_cessna,' &&
  ok || { bad "demo: the trace columns"; head -n 1 "$d/l1.csv"; }
check demo-overlay 0 "$uavmpc" plot --top-view "$d/l1.csv" "$d/l1_p12.csv" --label "L1 17 s" --label "L1 12 s" -o "$d/o.svg"
quiet demo-overlay;  svg_ok "$d/o.svg" && ok || bad "demo-overlay: not SVG"
for series in "L1 17 s" "L1 12 s" "L1 12 s: closest to cessna at t = " "hangar" "intruder cessna" ">L1 17 s vs L1 12 s<"; do
  contains demo-overlay "$d/o.svg" "$series"
done
check demo-overlay-png 0 "$uavmpc" plot --top-view "$d/l1.csv" "$d/l1_p12.csv" -o "$d/o.png" --title "L1 guidance"
quiet demo-overlay-png;  png_ok "$d/o.png" && ok || bad "demo-overlay-png: not a PNG"

echo "topview: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
