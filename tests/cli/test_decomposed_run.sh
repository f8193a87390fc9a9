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
#   test_decomposed_run.sh PULVIS SOURCE_DIR MPIRUN
set -u
pulvis=$1
src=$2
mpirun=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
say() { echo "$1: $2"; [ "$1" = ok ] || fail=1; }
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
/usr/bin/python3 - "$tmp/one" "$two" "$np" <<'PY' || fail=1
import csv, glob, json, os, re, sys
one, two, np = sys.argv[1], sys.argv[2], int(sys.argv[3])
ok = True
def check(cond, what):
    global ok
    print(("ok" if cond else "FAIL") + ": " + what)
    ok = ok and cond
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
sys.exit(0 if ok else 1)
PY
done
exit $fail
