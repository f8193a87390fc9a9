#!/usr/bin/env bash
# The static stop waits for rest (app/run/run.cpp, watch_phases): two spheres closing at 4 mm/s
# each, below the default static threshold from the start (tests/scenes/two_spheres_closing.yaml),
# are not at rest. Asserted: the run goes on past their touch at 18.75 ms to time.end (30 ms), its
# stop reason says the powder never moved above the threshold, and the spheres did collide (each
# ends moving away from the other).
set -u
pulvis=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$pulvis" run "$src/tests/scenes/two_spheres_closing.yaml" --out "$tmp/out" -q --no-vtk >"$tmp/log" 2>&1 ||
  { echo "FAIL: run exited $?"; tail -5 "$tmp/log"; exit 1; }
/usr/bin/python3 - "$tmp/out" <<'PY'
import csv, json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
rows = sorted(csv.DictReader(open(sys.argv[1] + "/final_particles.csv")), key=lambda r: float(r["x"]))
bad = []
if s["simulated_time"] < 0.03 - 1e-5: bad.append(f"stopped at t = {s['simulated_time']} s, before time.end")
if "never moved above the static threshold" not in s["stop_reason"]: bad.append(f"stop reason: {s['stop_reason']}")
if not (float(rows[0]["vx"]) < 0 < float(rows[1]["vx"])): bad.append(f"no collision: vx {rows[0]['vx']}, {rows[1]['vx']}")
for b in bad: print("FAIL:", b)
print(f"t = {s['simulated_time']} s; {s['stop_reason']}; vx after: {rows[0]['vx']}, {rows[1]['vx']}")
sys.exit(1 if bad else 0)
PY
