#!/usr/bin/env bash
# `uavmpc report` (issue 14, item 6): the self-contained HTML sign-off report, rendered in a real
# browser. Headless Chromium (Debian's chromium-headless-shell, installed by the README's test
# command) loads the page from disk with the network disabled, the test reads the DOM it built
# (--dump-dom) and checks: every figure present with its inline SVG, unique ids, every in-page
# reference resolves, nothing refers outside the file, the pass/fail table matches the JSON data
# block (and the run's own summary); then prints it to PDF and takes a screenshot (kept in
# $UAVMPC_REPORT_ARTIFACTS when set, to look at).
#   report_tests.sh UAVMPC SOURCE_DIR
set -u
uavmpc=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/checks.sh"
lqr=$src/configs/trainer60_bank_lqr_kalman.yaml
fig4=$src/configs/paper_fig4.yaml

# Requirements: met (exit 0), not met (exit 8, the report still written), unknown metric (64, nothing written).
check report-met 0 "$uavmpc" report "$fig4" -o "$tmp/fig4.html" --require "p.settling_time<=0.5" --require "margins.phase_margin_deg>=45"
[ -s "$tmp/fig4.html" ] && ok || bad "report-met: no report"
check report-not-met 8 "$uavmpc" report "$lqr" -o "$tmp/lqr.html" \
  --require "phi.maneuvers.0.settling_time<=2.5" --require "margins.phase_margin_deg>=45" \
  --require "delta_a.time_in_saturation<=1" --require "phi.rise_time<=1"
[ -s "$tmp/lqr.html" ] && ok || bad "report-not-met: the report is not written"
check report-unknown 64 "$uavmpc" report "$fig4" -o "$tmp/none.html" --require "p.settle<=1"
contains report-unknown "$tmp/err" "no metric 'p.settle'"; [ -e "$tmp/none.html" ] && bad "report-unknown wrote a file" || ok
check report-bad-spec 64 "$uavmpc" report "$fig4" -o "$tmp/none.html" --require "p.iae"
check report-path 0 "$uavmpc" report "$src/configs/mission_route_mpc.yaml" -o "$tmp/path.html"
contains report-path "$tmp/path.html" "provides no equivalent linear model"
check report-bad-scenario 2 "$uavmpc" report "$tmp/missing.yaml" -o "$tmp/none.html"; [ -e "$tmp/none.html" ] && bad "report of a missing scenario wrote" || ok

# Directories: a compare (controllers side by side), a sweep (every point against the
# requirements), a run directory of either (its scenario.yaml, rerun), anything else refused.
"$uavmpc" compare "$src/configs/trainer60_bank_lqr.yaml" "$src/configs/trainer60_bank_pid.yaml" -o "$tmp/cmpdir" > /dev/null 2>&1
check report-compare 8 "$uavmpc" report "$tmp/cmpdir" -o "$tmp/cmp.html" --require "phi.maneuvers.0.settling_time<=2" --require "margins.phase_margin_deg>=45"
"$uavmpc" sweep "$fig4" --grid controller.move_weight=0.01,0.1,1,10 -o "$tmp/sw" -q
check report-sweep 8 "$uavmpc" report "$tmp/sw" -o "$tmp/sweep.html" --require "p.settling_time<=0.5"
check report-sweep-margins 64 "$uavmpc" report "$tmp/sw" -o "$tmp/none.html" --require "margins.phase_margin_deg>=45"
contains report-sweep-margins "$tmp/err" "the margins are not in a sweep's summary.csv"
check report-run-dir 0 "$uavmpc" report "$tmp/sw/points/0001" -o "$tmp/point.html"
lacks report-run-dir "$tmp/err" "differs from the directory's summary.json"
check report-other-dir 64 "$uavmpc" report "$tmp" -o "$tmp/none.html"; contains report-other-dir "$tmp/err" "not a compare directory"

browser=$(command -v chromium-headless-shell || command -v chromium || true)
if [ -z "$browser" ]; then
  bad "no headless Chromium (apt-get install chromium-headless-shell): the report is tested in a browser"
else
  for page in lqr fig4 path cmp sweep; do
    # --dump-dom: the DOM after the browser parsed and laid out the page (no network: a proxy that does not exist).
    timeout 120 "$browser" --headless --no-sandbox --disable-gpu --proxy-server=127.0.0.1:9 --dump-dom \
      "file://$tmp/$page.html" > "$tmp/$page.dom" 2> "$tmp/$page.browser.log"
    [ -s "$tmp/$page.dom" ] && ok || { bad "$page: the browser rendered nothing"; tail -5 "$tmp/$page.browser.log"; }
    if python3 - "$tmp/$page.dom" "$page" <<'PY'
import html.parser, json, sys
dom, page = open(sys.argv[1], encoding="utf-8").read(), sys.argv[2]
class P(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(); self.stack = []; self.ids = []; self.refs = []; self.figures = {}; self.external = []
        self.data = None; self.in_data = False; self.rows = []; self.row = None; self.cell = None; self.verdict = None
        self.in_verdict = False; self.sections = []; self.point_rows = []
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a: self.ids.append(a["id"])
        for k, v in attrs:
            if v is None: continue
            if k in ("href", "xlink:href", "src") or (k == "style" and "url(" in v):
                if v.startswith("#"): self.refs.append(v[1:])
                elif "url(#" in v: self.refs.append(v.split("url(#")[1].split(")")[0])
                else: self.external.append(f"{tag} {k}={v}")
        if tag == "section": self.sections.append(a.get("id"))
        if tag == "figure" and "uavmpc-figure" in a.get("class", ""): self.figures[a.get("id")] = 0
        if tag == "svg":
            for f in reversed(self.stack):
                if f[0] == "figure" and f[1] in self.figures: self.figures[f[1]] += 1; break
        if tag == "script" and a.get("id") == "uavmpc-report-data": self.in_data = True; self.data = ""
        if tag == "tr" and a.get("data-metric"): self.row = [a["data-metric"]]
        if tag == "tr" and a.get("data-met") is not None: self.point_rows.append(a["data-met"] == "1")
        if tag == "td" and self.row is not None: self.cell = ""
        if tag == "p" and a.get("id") == "verdict": self.in_verdict = True; self.verdict = ""
        if tag not in ("meta", "br", "img", "input", "use", "path", "rect", "circle", "line", "feFlood", "feComposite"):
            self.stack.append((tag, a.get("id")))
    def handle_endtag(self, tag):
        if tag == "script": self.in_data = False
        if tag == "td" and self.row is not None and self.cell is not None: self.row.append(self.cell.strip()); self.cell = None
        if tag == "tr" and self.row is not None: self.rows.append(self.row); self.row = None
        if tag == "p": self.in_verdict = False
        for i in range(len(self.stack) - 1, -1, -1):
            if self.stack[i][0] == tag: del self.stack[i:]; break
    def handle_data(self, d):
        if self.in_data: self.data += d
        if self.cell is not None: self.cell += d
        if self.in_verdict: self.verdict += d
p = P(); p.feed(dom)
errors = []
data = json.loads(p.data)
if sorted(p.figures) != sorted(data["figures"]): errors.append(f"figures {sorted(p.figures)} vs data {data['figures']}")
for f, n in p.figures.items():
    if n != 1: errors.append(f"figure {f} holds {n} svg elements")
want = {"lqr": 2, "fig4": 2, "path": 1, "cmp": 1, "sweep": 1}[page]
if len(p.figures) != want: errors.append(f"{len(p.figures)} figures, expected {want}")
dup = {i for i in p.ids if p.ids.count(i) > 1}
if dup: errors.append(f"duplicate ids: {sorted(dup)[:5]}")
broken = sorted({r for r in p.refs if r not in p.ids})
if broken: errors.append(f"broken references: {broken[:5]}")
if p.external: errors.append(f"references outside the file: {p.external[:5]}")
if p.sections != data["sections"]: errors.append(f"sections {p.sections} vs {data['sections']}")
if page == "sweep":  # one row per point, its pass/fail the data block's
    met = [e["met"] for e in data["points"]]
    if p.point_rows != met: errors.append(f"point rows {p.point_rows} vs data {met}")
    if met != [True, True, True, False]: errors.append(f"settling <= 0.5 s per move weight: {met}")
    if data["passing"] != 3 or data["all_met"]: errors.append("passing count or verdict")
    for e in errors: print(f"FAIL {page}: {e}")
    sys.exit(1 if errors else 0)
# The pass/fail table is the data block's requirements, row by row.
req = data["requirements"]
if len(p.rows) != len(req): errors.append(f"{len(p.rows)} requirement rows, {len(req)} in the data")
for row, q in zip(p.rows, req):
    shown = row[3].startswith("pass")
    if row[0] != q["metric"] or shown != q["met"]: errors.append(f"row {row} vs {q}")
if req:
    if (p.verdict or "").strip() != ("all requirements met" if data["all_met"] else "requirements NOT met"):
        errors.append(f"verdict '{p.verdict}' vs all_met {data['all_met']}")
if page == "cmp" and [(q["controller"], q["met"]) for q in req] != [("trainer60_bank_lqr", False), ("trainer60_bank_lqr", True), ("trainer60_bank_pid", True), ("trainer60_bank_pid", True)]:
    errors.append(f"compare requirements {[(q['controller'], q['met']) for q in req]}")
if page == "lqr" and [q["met"] for q in req] != [True, True, False, False]:
    errors.append(f"lqr requirements {[q['met'] for q in req]}, expected met, met, not met, not defined")
if page == "lqr" and req[3]["value"] is not None: errors.append("phi.rise_time of a 0 -> 30 -> 0 deg run is defined?")
for e in errors: print(f"FAIL {page}: {e}")
sys.exit(1 if errors else 0)
PY
    then ok; else bad "$page: the rendered report does not check"; fi
  done
  # The values in the table are the run's: the summary of `uavmpc run` on the same scenario.
  "$uavmpc" run "$lqr" --summary "$tmp/lqr.json"
  python3 - "$tmp/lqr.html" "$tmp/lqr.json" <<'PY' && ok || bad "report: the requirement values differ from the run summary"
import json, sys
h = open(sys.argv[1]).read()
data = json.loads(h.split('id="uavmpc-report-data">')[1].split("</script>")[0].replace("<\\/", "</"))
s = json.load(open(sys.argv[2]))
v = {q["metric"]: q["value"] for q in data["requirements"]}
ok = abs(v["phi.maneuvers.0.settling_time"] - s["outputs"]["phi"]["maneuvers"][0]["settling_time"]) < 1e-12
ok = ok and abs(v["delta_a.time_in_saturation"] - s["inputs"]["delta_a"]["time_in_saturation"]) < 1e-12
sys.exit(0 if ok else 1)
PY
  # Printed to PDF (A4 by default) and a screenshot.
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --proxy-server=127.0.0.1:9 --no-pdf-header-footer \
    --print-to-pdf="$tmp/lqr.pdf" "file://$tmp/lqr.html" > /dev/null 2>&1
  [ "$(head -c 5 "$tmp/lqr.pdf" 2>/dev/null)" = "%PDF-" ] && [ "$(stat -c %s "$tmp/lqr.pdf")" -gt 50000 ] && ok || bad "report: no PDF"
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --proxy-server=127.0.0.1:9 --hide-scrollbars \
    --window-size=1200,2400 --screenshot="$tmp/lqr.png" "file://$tmp/lqr.html" > /dev/null 2>&1
  [ -s "$tmp/lqr.png" ] && ok || bad "report: no screenshot"
  if [ -n "${UAVMPC_REPORT_ARTIFACTS:-}" ]; then mkdir -p "$UAVMPC_REPORT_ARTIFACTS"; cp "$tmp"/lqr.{html,pdf,png} "$UAVMPC_REPORT_ARTIFACTS"/; fi
fi
echo "report: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
