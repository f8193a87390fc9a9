#!/usr/bin/env bash
# `mpirun -np P pulvis run` (P = 2, 3, 4; 3 and 4 oversubscribed) spreads the particles over the
# ranks (slabs along x, issue 13) and writes what a 1-rank run writes. Scene: the coupled blade spreading of tests/scenes (settle,
# spread with a moving box wall, heat with softening, the explicit scheme, a fused block in the
# substrate), 600 spheres, to t = 0.012 s. Checked:
# - the same files, series.csv with the same columns and rows, one ParaView particle series;
# - final_particles.csv and the last ParaView frame hold every particle once (all ranks', by id);
# - the physics of the two runs agree: the same particles left and remain; the powder's and the
#   substrate's mean temperatures within 1e-6 K; the coupled ledger closes (< 1e-9) on 2 ranks as
#   on 1. (The runs differ by the round-off of sums taken in another order: a flowing powder
#   amplifies it, so positions are not compared; temperatures, dominated by the plate, are not
#   sensitive to it at this level.)
# - summary.json says the particles were spread over P ranks.
# The same scene with the implicit scheme on 2 ranks against 1 (below).
# Clumps (tests/scenes/coupled_clumps.yaml: 150 bodies of two shapes settling on the coupled
# plate) on 2 ranks against 1: every body once in final_bodies.csv with all its sub-spheres in
# final_particles.csv, the same bodies remain, the coupled ledger closes (< 1e-9). Settling bodies
# are chaotic: round-off of another summation order decorrelates the two runs' contacts, so their
# mean temperatures differ by the run-to-run noise, measured on 1 rank by changing gravity by
# 1e-12 and 1e-13 of itself: 3.1e-3 and 1.0e-3 K (powder), 5.6e-5 and 1.8e-5 K (substrate); 2 and
# 3 ranks differ from 1 rank by 6.6e-4 and 1.3e-4 K. Allowed: three times the noise, 0.01 K and
# 2e-4 K (a lost contact or joule across ranks shifts far more: each body carries 1/150 of it).
#   test_decomposed_run.sh PULVIS SOURCE_DIR MPIRUN
set -u
pulvis=$1
src=$2
mpirun=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
say() { echo "$1: $2"; [ "$1" = ok ] || fail=1; }
# The python comparisons below print one ok/FAIL line per check and exit 1 if any failed.
cat >"$tmp/checks.py" <<'PY'
ok = True
def check(cond, what):
    global ok
    print(("ok" if cond else "FAIL") + ": " + what)
    ok = ok and cond
def status():
    return 0 if ok else 1
PY
scene=$src/tests/scenes/paraview_blade.yaml
sets=(--set particles.0.count=600 --set time.end=0.012)
"$pulvis" run "$scene" --out "$tmp/one" -q "${sets[@]}" 2>"$tmp/one.err" ||
  say FAIL "1-rank run: $(tail -3 "$tmp/one.err")"
for np in 2 3 4; do
two=$tmp/np$np
"$mpirun" -np $np --oversubscribe --allow-run-as-root "$pulvis" run "$scene" --out "$two" -q \
  "${sets[@]}" 2>"$tmp/np$np.err" || say FAIL "$np-rank run: $(tail -3 "$tmp/np$np.err")"
for f in series.csv summary.json final_particles.csv particles.pvd wall_blade.pvd \
  substrate/substrate.pvd open_in_paraview.pvsm; do
  [ -e "$two/$f" ] && say ok "$np ranks wrote $f" || say FAIL "$np ranks: no $f"
done
PYTHONPATH=$tmp /usr/bin/python3 - "$tmp/one" "$two" "$np" <<'PY' || fail=1
import csv, glob, json, os, re, sys
from checks import check, status
one, two, np = sys.argv[1], sys.argv[2], int(sys.argv[3])
s1, s2 = (json.load(open(os.path.join(d, "summary.json"))) for d in (one, two))
check(s2.get("ranks") == np and "ranks" not in s1, f"summary: {np} ranks, 1 rank")
r1, r2 = (list(csv.reader(open(os.path.join(d, "series.csv")))) for d in (one, two))
check(r1[0] == r2[0] and len(r1) == len(r2), f"series.csv: same columns, {len(r2) - 1} rows each")
n = s2["particles_final"]
check(n == s1["particles_final"] and s2["particles_removed"] == s1["particles_removed"],
      f"particles: {n} remain, {s2['particles_removed']} removed, as on 1 rank")
ids = [int(row[0]) for row in list(csv.reader(open(os.path.join(two, "final_particles.csv"))))[1:]]
check(len(ids) == n and ids == sorted(set(ids)), f"final_particles.csv: {len(ids)} ids, each once")
last = sorted(glob.glob(os.path.join(two, "particles", "*.vt*")))[-1]
points = int(re.search(rb'NumberOfPoints="(\d+)"', open(last, "rb").read()).group(1))
check(points == n, f"last ParaView frame: {points} particles")
dT = abs(s1["heat"]["temperature_mean_K"] - s2["heat"]["temperature_mean_K"])
dS = abs(s1["substrate"]["temperature_mean_K"] - s2["substrate"]["temperature_mean_K"])
check(dT < 1e-6 and dS < 1e-6, f"mean temperatures: powder off by {dT:.2e} K, substrate by {dS:.2e} K")
led = s2["coupling"]["energy_imbalance"]
check(led < 1e-9, f"coupled ledger on {np} ranks: {led:.2e}")
sys.exit(status())
PY
done

# The implicit scheme on 2 ranks against 1: each window's particle heat is replayed over the
# ranks (dem/heat/thermal_replay.hpp: temperatures moved with the migrations, halo copies sent
# along each build's lists). The same checks as the explicit runs, at the same tolerances (the
# mechanics are the explicit runs'; the replay repeats the first pass bit for bit on each rank),
# and the implicit scheme's own: its iterations ran (more substrate solves than windows).
"$pulvis" run "$scene" --out "$tmp/i1" -q --no-vtk "${sets[@]}" --set coupling.scheme=implicit \
  2>"$tmp/i1.err" || say FAIL "1-rank implicit run: $(tail -3 "$tmp/i1.err")"
"$mpirun" -np 2 --oversubscribe --allow-run-as-root "$pulvis" run "$scene" --out "$tmp/i2" -q \
  --no-vtk "${sets[@]}" --set coupling.scheme=implicit 2>"$tmp/i2.err" ||
  say FAIL "2-rank implicit run: $(tail -3 "$tmp/i2.err")"
grep -q "not spread over ranks" "$tmp/i2.err" && say FAIL "implicit: the run was not spread"
PYTHONPATH=$tmp /usr/bin/python3 - "$tmp/i1" "$tmp/i2" <<'PY' || fail=1
import json, os, sys
from checks import check, status
one, two = sys.argv[1], sys.argv[2]
s1, s2 = (json.load(open(os.path.join(d, "summary.json"))) for d in (one, two))
check(s2.get("ranks") == 2, "implicit: summary says 2 ranks")
check(s2["particles_final"] == s1["particles_final"] and
      s2["particles_removed"] == s1["particles_removed"],
      f"implicit: {s2['particles_final']} particles remain, as on 1 rank")
c1, c2 = s1["coupling"], s2["coupling"]
check(c2["max_iterations"] > 1 and c1["max_iterations"] > 1,
      f"implicit: iterated (at most {c1['max_iterations']} and {c2['max_iterations']} per window, "
      f"{c1['substrate_solves']} and {c2['substrate_solves']} solves)")
dT = abs(s1["heat"]["temperature_mean_K"] - s2["heat"]["temperature_mean_K"])
dS = abs(s1["substrate"]["temperature_mean_K"] - s2["substrate"]["temperature_mean_K"])
check(dT < 1e-6 and dS < 1e-6,
      f"implicit: mean temperatures off by {dT:.2e} K (powder), {dS:.2e} K (substrate)")
check(c2["energy_imbalance"] < 1e-9 and c1["energy_imbalance"] < 1e-9,
      f"implicit: coupled ledger {c1['energy_imbalance']:.2e} on 1 rank, "
      f"{c2['energy_imbalance']:.2e} on 2")
sys.exit(status())
PY

clumps=$src/tests/scenes/coupled_clumps.yaml
"$pulvis" run "$clumps" --out "$tmp/c1" -q --no-vtk 2>"$tmp/c1.err" ||
  say FAIL "1-rank clump run: $(tail -3 "$tmp/c1.err")"
"$mpirun" -np 2 --oversubscribe --allow-run-as-root "$pulvis" run "$clumps" --out "$tmp/c2" -q \
  --no-vtk 2>"$tmp/c2.err" || say FAIL "2-rank clump run: $(tail -3 "$tmp/c2.err")"
PYTHONPATH=$tmp /usr/bin/python3 - "$tmp/c1" "$tmp/c2" <<'PY' || fail=1
import csv, json, os, sys
from checks import check, status
one, two = sys.argv[1], sys.argv[2]
s1, s2 = (json.load(open(os.path.join(d, "summary.json"))) for d in (one, two))
check(s2.get("ranks") == 2, "clumps: summary says 2 ranks")
def bodies(d):
    rows = list(csv.DictReader(open(os.path.join(d, "final_bodies.csv"))))
    return [int(r["id"]) for r in rows]
b1, b2 = bodies(one), bodies(two)
check(b2 == sorted(set(b2)) and b1 == b2, f"final_bodies.csv: {len(b2)} bodies, each once, as on 1 rank")
p1, p2 = (list(csv.reader(open(os.path.join(d, "final_particles.csv")))) for d in (one, two))
check(len(p1) == len(p2), f"final_particles.csv: {len(p2) - 1} sub-spheres, as on 1 rank")
dT = abs(s1["heat"]["temperature_mean_K"] - s2["heat"]["temperature_mean_K"])
dS = abs(s1["substrate"]["temperature_mean_K"] - s2["substrate"]["temperature_mean_K"])
check(dT < 1e-2 and dS < 2e-4, f"clumps: mean temperatures off by {dT:.2e} K (powder), {dS:.2e} K (substrate)")
led = s2["coupling"]["energy_imbalance"]
check(led < 1e-9, f"clumps: coupled ledger on 2 ranks {led:.2e}")
sys.exit(status())
PY
exit $fail
