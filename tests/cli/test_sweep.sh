#!/usr/bin/env bash
# `pulvis sweep` (app/cli/sweep_command.hpp) on the small study tests/scenes/sweep_settle.yaml
# (2 frictions x 2 sizes x 2 repeats of a box of 300 spheres settling). Asserted:
# - every run ends ok in its own folder; results.csv has a row per run with the parameters and the
#   chosen summary values; every run keeps its 300 particles (nothing is lost or created);
# - repeats differ (their seeds differ: particles.0.seed = 1, 2) and the same seed gives the same
#   packing whatever the friction, as the powder is inserted before it moves;
# - resuming: after a run was interrupted (summary status "interrupted") only that run is run again, and
#   after a parameter's value changes only the runs of the new value;
# - a value the scene refuses is reported (status refused, the key in the diagnosis, exit 1), the
#   other runs still run; --dry-run lists the runs with their cost and runs nothing; a study of
#   1e9 runs (nine parameters of ten values) is refused with exit 2 and its count, at once;
# - under mpirun -np 2 the runs are shared between the ranks and results.csv is complete (in a
#   build with MPI: PULVIS_MPI=1);
# - plots/<value>.png for every result (when matplotlib is there).
set -u
pulvis=$1
src=$2
tmp=$(mktemp -d)
fail=0
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
study=$src/tests/scenes/sweep_settle.yaml
say() { echo "$1: $2"; if [ "$1" = FAIL ]; then fail=1; fi; return 0; }

"$pulvis" sweep "$study" --out "$tmp/s" -j 2 >"$tmp/log1" 2>&1 && say ok "sweep exit 0" || { say FAIL "sweep exit $?"; cat "$tmp/log1"; }
"$PY" - "$tmp/s" <<'PY' || fail=1
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/results.csv")))
bad = []
def check(c, what):
    print(("ok: " if c else "FAIL: ") + what)
    if not c: bad.append(what)
check(len(rows) == 8 and all(r["status"] == "ok" for r in rows), "8 runs, all ok")
check(all(r["particles"] == "300" for r in rows), "every run keeps its 300 particles")
check(all(0 < float(r["packing"]) < 0.7405 for r in rows), "packing fractions in (0, 0.7405)")
by = {(r["friction"], r["mean_diameter_m"], r["repeat"]): float(r["packing"]) for r in rows}
check(all(by[(f, d, "0")] != by[(f, d, "1")] for f in ("0.1", "0.5") for d in ("45e-6", "50e-6")), "repeats differ")
check(all(abs(by[("0.1", d, k)] - by[("0.5", d, k)]) < 1e-6 for d in ("45e-6", "50e-6") for k in "01"), "same seed, same inserted powder whatever the friction")
sys.exit(1 if bad else 0)
PY
grep -q '"particles.0.seed=2"' "$tmp/s/runs/r0001/sweep_run.json" && say ok "repeat 1 has seed 2" || say FAIL "seed of repeat 1"
for png in packing particles kinetic_energy_J; do
  if "$PY" -c "import matplotlib" 2>/dev/null; then
    [ "$(head -c 4 "$tmp/s/plots/$png.png" | tail -c 3)" = PNG ] && say ok "plots/$png.png" || say FAIL "plots/$png.png"
  fi
done

cp "$tmp/s/results.csv" "$tmp/results1.csv"
# A run stopped by SIGTERM leaves status "interrupted": resumed, it is run again.
"$PY" -c "import json,sys; p=sys.argv[1]; d=json.load(open(p)); d['status']='interrupted'; json.dump(d, open(p, 'w'))" \
  "$tmp/s/runs/r0003/summary.json"
"$pulvis" sweep "$study" --out "$tmp/s" >"$tmp/log2" 2>&1
grep -q "7 finished earlier, 1 to run" "$tmp/log2" && say ok "resume runs only the interrupted run" || { say FAIL "resume"; cat "$tmp/log2"; }
cut -d, -f1-5,7- "$tmp/s/results.csv" > "$tmp/a"; cut -d, -f1-5,7- "$tmp/results1.csv" > "$tmp/b"
cmp -s "$tmp/a" "$tmp/b" && say ok "the rerun gives the same results" || { say FAIL "results changed"; diff "$tmp/a" "$tmp/b"; }

"$pulvis" sweep "$study" --out "$tmp/s" --set 'parameters.0.values=[0.1, 0.3]' >"$tmp/log3" 2>&1
grep -q "4 finished earlier, 4 to run" "$tmp/log3" && say ok "a changed value reruns only its runs" || { say FAIL "changed value"; cat "$tmp/log3"; }

"$pulvis" sweep "$study" --out "$tmp/bad" --set 'parameters.0.values=[0.1, -1]' --set repeats=1 >"$tmp/log4" 2>&1
code=$?
[ $code = 1 ] && say ok "a refused value: exit 1" || say FAIL "refused value: exit $code"
grep -q "refused,.*materials.powder.friction" "$tmp/bad/results.csv" && [ "$(grep -c ',ok,' "$tmp/bad/results.csv")" = 2 ] \
  && say ok "the refused runs are reported with the key, the others ran" || { say FAIL "refused report"; cat "$tmp/bad/results.csv"; }

"$pulvis" sweep "$study" --out "$tmp/dry" --dry-run >"$tmp/log5" 2>&1 && grep -q "r0007 .*particle-steps" "$tmp/log5" && [ ! -d "$tmp/dry/runs" ] \
  && say ok "--dry-run lists the runs and runs nothing" || { say FAIL "dry run"; cat "$tmp/log5"; }

# Nine parameters of ten values: 1e9 runs, refused before anything is expanded (exit 2, the count).
{
  sed -n '/^pulvis_study/,/^parameters:/p' "$study" | sed "s|^scene: .*|scene: $src/tests/scenes/settle_box.yaml|"
  for k in 1 2 3 4 5 6 7 8 9; do
    echo "  - {name: p$k, keys: [materials.powder.friction], values: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}"
  done
} >"$tmp/huge.yaml"
timeout 20 "$pulvis" sweep "$tmp/huge.yaml" --out "$tmp/huge" --dry-run >"$tmp/log7" 2>&1
code=$?
[ $code = 2 ] && grep -q "1e+09 runs" "$tmp/log7" && grep -q "huge.yaml:" "$tmp/log7" \
  && say ok "a study of 1e9 runs is refused with its count" || { say FAIL "huge study: exit $code"; head -c 400 "$tmp/log7"; }

if [ "${PULVIS_MPI:-0}" = 1 ] && command -v mpirun >/dev/null; then
  mpirun -np 2 --oversubscribe --allow-run-as-root "$pulvis" sweep "$study" --out "$tmp/mpi" --set repeats=1 --set 'seeds=[particles.0.seed]' >"$tmp/log6" 2>&1
  [ "$(grep -c ',ok,' "$tmp/mpi/results.csv" 2>/dev/null)" = 4 ] && grep -q "2 on this rank of 2" "$tmp/log6" \
    && say ok "mpirun -np 2 shares the runs" || { say FAIL "mpirun sweep"; cat "$tmp/log6"; }
fi
rm -rf "$tmp"
exit $fail
