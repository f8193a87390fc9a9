#!/usr/bin/env bash
# The clump case's blade passage, short (tests/scenes/clump_blade_pass.yaml; docs/clumps.md "The
# squeeze that was a damping instability"): PA12 clumps at the clump case's own step, spread at
# 50 mm/s under the 100 um gap, on two ranks (the full case stopped there at 6557b5e). Asserts that
# the run ends static after the blade's whole travel (2.5 mm, 0.05 s after settling), that no
# contact came near the depth limit (the deepest over the run below the stiff core's onset, half
# the limit: squeezes at the blade stay within the soft law), that the layer behind the blade is
# there, and that every value of the series is finite.
set -u
pulvis=$1
src=$2
mpirun=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
scene=$src/tests/scenes/clump_blade_pass.yaml
"$mpirun" -np 2 --oversubscribe --allow-run-as-root "$pulvis" run "$scene" --out "$tmp/run" -q \
  >"$tmp/log" 2>&1
rc=$?
if [ $rc -ne 0 ]; then
  echo "FAIL: the clump blade passage exited $rc:"
  tail -5 "$tmp/log"
  exit 1
fi
/usr/bin/python3 - "$tmp/run" <<'PY'
import csv, json, math, sys
out = sys.argv[1]
s = json.load(open(out + "/summary.json"))
rows = list(csv.DictReader(open(out + "/series.csv")))
fail = []
bad = [(r["time"], k) for r in rows for k, v in r.items() if k != "phase" and not math.isfinite(float(v))]
if bad: fail.append(f"non-finite value {bad[0]}")
if s["status"] != "ok" or not s["stop_reason"].startswith("static"):
    fail.append(f"status {s['status']}: {s['stop_reason']}")
travel_end = s["settle_end_time"] + 0.05
if s["simulated_time"] <= travel_end:
    fail.append(f"ended at t = {s['simulated_time']} s, before the blade's travel ends ({travel_end} s)")
deepest = max(float(r["max_overlap_fraction"]) for r in rows)
onset = 0.5 * 0.8
if deepest >= onset:
    fail.append(f"deepest contact {deepest:.3f} of the size, at or past the core's onset {onset}")
phi = s["packing"]["mean"]
if not 0.05 < phi < 0.6:
    fail.append(f"packing of the layer behind the blade {phi:.3f}, not a layer")
print(f"static at t = {s['simulated_time']:.4f} s (blade's travel ends {travel_end:.4f} s), "
      f"deepest contact {deepest:.3f} of the size (limit 0.8), layer packing {phi:.3f}, "
      f"{s['particles_final']} sub-spheres left, {s['wall_time_s']:.0f} s")
if fail:
    print("FAIL: " + "; ".join(fail)); sys.exit(1)
print("ok: the clump blade passage ran to its end")
PY
