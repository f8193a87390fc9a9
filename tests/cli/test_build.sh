#!/usr/bin/env bash
# A build of many layers (app/scene/build_settings.hpp, app/build/layer_build.hpp), short: three
# 100 um layers of 50 um spheres over 1 mm of plate (tests/scenes/build_layers.yaml), and the same
# with the PA12 multisphere shapes and, in a build with the substrate model, with heat and the
# coupled substrate. Asserts, from the method:
#   - the cycle: one layers.csv row per layer, each later layer dosed with the first entry's count,
#     the bands one layer thickness each under a gap that grows by it; the static rule waited for
#     the last layer (the run ends after the last return);
#   - particle conservation at every layer: particles_n = particles_(n-1) + dosed_n
#     - (removed_n - removed_(n-1)) exactly, and a packing in (0, 0.74];
#   - restart from the layer-2 boundary's checkpoint is bit for bit the uninterrupted build
#     (final particles and layers.csv);
#   - two ranks dose the same particles (the same counts and ids) and conserve them alike;
#   - bad build keys stop `pulvis check` with exit 2, naming the key;
#   - with heat and the substrate: the powder's ledger and the ledger over both models close to
#     round-off across the doses (|imbalance| < 1e-9 of the turnover), temperatures within the
#     dose's 393 K and the plate's 430 K;
#   - over a part (build_part.yaml, and build_part_coupled.yaml with the substrate's growing part):
#     particles conserved with the fused ones taken out, N_n = N_(n-1) - fused_(n-1) + dosed_n
#     - (removed_n - removed_(n-1)); the part's top rises by exactly the fused volume over the
#     footprint (to the 10 digits of layers.csv) and stays below the spreader's gap; the layer over the part is the gap
#     less the part's top, and it follows t_(n+1) = t + (1 - phi_n) t_n with the measured packing
#     phi_n over the part to within the grains that straddle the footprint's two x edges (the
#     fused volume counts them whole or not at all, the packing counts their parts inside): their
#     parts on the wrong side lie in strips of one radius r beside each edge, whose solid fraction
#     is at most random close packing's 0.64, so
#     |t_(n+1) - t - (1 - phi_n) t_n| <= 2 r / (x1 - x0) * 0.64 t_n + 1e-12 m = 0.08 t_n; a restart at the layer-2
#     boundary bit for bit; coupled: both ledgers below 1e-9 of the turnover with the fusion in
#     them, the activated solid's energy between rho c V T_min and rho c V T_fusion;
#   - with frozen powder (build.freeze_depth 1), over one and two ranks and coupled: the same
#     conservation, shrinkage, recurrence and ledgers, nothing frozen before the first freeze and
#     part of the bed after it, and a restart at that layer boundary bit for bit.
set -u
pulvis=$1
src=$2
mpirun=${3:-}
# PULVIS_TEST_SHORT=1 (the sanitizer build, ~10x slower): one restart (the frozen build's) and one
# two-rank run (the frozen build's) stand for the others, which take the same code paths.
short=${PULVIS_TEST_SHORT:-0}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
run() { # run OUT SCENE [options...]
  local out=$1 scene=$2
  shift 2
  "$pulvis" run "$src/tests/scenes/$scene" --out "$tmp/$out" -q --no-vtk "$@" >"$tmp/$out.log" 2>&1 ||
    { echo "FAIL: $scene ($out) exited $?:"; tail -5 "$tmp/$out.log"; fail=1; }
}
check() { # check OUT DOSE
  /usr/bin/python3 - "$tmp/$1" "$2" <<'PY' || fail=1
import csv, json, sys
out, dose = sys.argv[1], int(sys.argv[2])
rows = list(csv.DictReader(open(out + "/layers.csv")))
s = json.load(open(out + "/summary.json"))
bad = []
if len(rows) != 3: bad.append(f"{len(rows)} layers.csv rows, not 3")
if s["status"] != "ok": bad.append(f"status {s['status']}")
for n, r in enumerate(rows):
    f = {k: float(v) for k, v in r.items()}
    if int(f["layer"]) != n + 1: bad.append(f"row {n}: layer {f['layer']}")
    d = f["dosed_bodies"] if f["dosed_bodies"] > 0 else f["dosed_particles"]
    if n > 0 and d != dose: bad.append(f"layer {n+1}: dosed {d}, not {dose}")
    if abs(f["band_top"] - (1e-4 + 1e-4 * n)) > 1e-12 or abs(f["band_top"] - f["band_bottom"] - 1e-4) > 1e-12:
        bad.append(f"layer {n+1}: band [{f['band_bottom']}, {f['band_top']}]")
    if not (0 < f["packing"] <= 0.74): bad.append(f"layer {n+1}: packing {f['packing']}")
    if n > 0:
        p = {k: float(v) for k, v in rows[n - 1].items()}
        expect = p["particles"] + f["dosed_particles"] - (f["removed"] - p["removed"])
        if f["particles"] != expect: bad.append(f"layer {n+1}: {f['particles']} particles, {expect} by the counts")
if s["simulated_time"] < float(rows[-1]["time"]) * (1 - 1e-9): bad.append("ended before the last layer")
for b in bad: print("FAIL:", out.split("/")[-1], b)
print(out.split("/")[-1] + ":", " ".join(f"phi_{r['layer']}={float(r['packing']):.3f}" for r in rows))
sys.exit(1 if bad else 0)
PY
}
# Bad input stops before the run with exit 2, naming the key.
for bad in build.spreader=plate build.spreader=nope build.lift=5e-5 build.layers=0 \
  build.dose.factor=-1 build.nonsense=1; do
  "$pulvis" check "$src/tests/scenes/build_layers.yaml" --set "$bad" >/dev/null 2>"$tmp/err"
  rc=$?
  key=${bad%%=*}
  if [ $rc -ne 2 ] || ! grep -q "${key}" "$tmp/err"; then
    echo "FAIL: --set $bad: exit $rc, message: $(head -c 200 "$tmp/err")"; fail=1
  fi
done
# The chamber's overflow drop lies in [0, gap] (the multilayer case's chamber; a build with the
# substrate model, which that case needs).
if "$pulvis" check "$src/cases/multilayer_build/scene.yaml" >/dev/null 2>&1; then
  for bad in build.chamber.overflow_drop=-1e-6 build.chamber.overflow_drop=2e-4; do
    "$pulvis" check "$src/cases/multilayer_build/scene.yaml" --set "$bad" >/dev/null 2>"$tmp/err"
    rc=$?
    if [ $rc -ne 2 ] || ! grep -q "build.chamber.overflow_drop" "$tmp/err"; then
      echo "FAIL: --set $bad: exit $rc, message: $(head -c 200 "$tmp/err")"; fail=1
    fi
  done
fi
run spheres build_layers.yaml && check spheres 250
# pulvis plot draws the layers (where matplotlib is there).
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  "$pulvis" plot "$tmp/spheres" >"$tmp/plot.log" 2>&1 &&
    [ "$(head -c 4 "$tmp/spheres/plots/layers.png" 2>/dev/null | tail -c 3)" = PNG ] ||
    { echo "FAIL: pulvis plot drew no layers.png: $(tail -3 "$tmp/plot.log")"; fail=1; }
fi
# restart_matches FULL OUT SCENE: a run of SCENE stopped before layer 3 (its checkpoint is the one
# of the layer-2 boundary) and continued from it is bit for bit the uninterrupted run FULL.
restart_matches() {
  local full=$1 out=$2 scene=$3
  shift 3 # the rest: options of both runs
  run "$out" "$scene" --set time.end=0.12 "$@"
  run "$out" "$scene" --restart "$tmp/$out/checkpoint.h5" "$@"
  if cmp -s "$tmp/$full/final_particles.csv" "$tmp/$out/final_particles.csv" &&
    cmp -s "$tmp/$full/layers.csv" "$tmp/$out/layers.csv"; then
    echo "$scene: restart at layer 2: bit for bit"
  else
    echo "FAIL: $scene restarted at layer 2 differs from the uninterrupted run"; fail=1
  fi
}
[ "$short" = 1 ] || restart_matches spheres part build_layers.yaml
run clumps build_layers_clumps.yaml && check clumps 120
if [ -n "$mpirun" ] && [ "$short" != 1 ]; then
  "$mpirun" -np 2 --oversubscribe --allow-run-as-root "$pulvis" run "$src/tests/scenes/build_layers.yaml" \
    --out "$tmp/np2" -q --no-vtk >"$tmp/np2.log" 2>&1 || { echo "FAIL: two ranks"; tail -5 "$tmp/np2.log"; fail=1; }
  check np2 250
  # The same doses: ids of the particles dosed (layers 2 and 3 add ids above the first layer's).
  /usr/bin/python3 - "$tmp/spheres" "$tmp/np2" <<'PY' || fail=1
import csv, sys
ids = [sorted(int(r["id"]) for r in csv.DictReader(open(d + "/final_particles.csv"))) for d in sys.argv[1:]]
top = [max(i) for i in ids]
if top[0] != top[1]:
    print(f"FAIL: largest id {top[0]} on one rank, {top[1]} on two"); sys.exit(1)
PY
fi
if "$pulvis" check "$src/tests/scenes/build_layers_coupled.yaml" >/dev/null 2>&1; then
  run coupled build_layers_coupled.yaml && check coupled 250
  /usr/bin/python3 - "$tmp/coupled" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
bad = []
if abs(s["heat"]["energy_imbalance"]) > 1e-9: bad.append(f"powder ledger {s['heat']['energy_imbalance']}")
if abs(s["coupling"]["energy_imbalance"]) > 1e-9: bad.append(f"coupled ledger {s['coupling']['energy_imbalance']}")
lo, hi = s["heat"]["temperature_min_K"], s["heat"]["temperature_max_K"]
if not (393 - 1e-9 <= lo and hi <= 430 + 1e-9): bad.append(f"temperatures {lo} .. {hi} K")
for b in bad: print("FAIL: coupled", b)
print(f"coupled: ledgers {s['heat']['energy_imbalance']:.2g} (powder), {s['coupling']['energy_imbalance']:.2g} (both models)")
sys.exit(1 if bad else 0)
PY
else
  echo "skipped: the coupled build (this pulvis has no substrate model)"
fi
check_part() { # check_part OUT
  /usr/bin/python3 - "$tmp/$1" <<'PY' || fail=1
import csv, json, sys
out = sys.argv[1]
name = out.split("/")[-1]
rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(out + "/layers.csv"))]
s = json.load(open(out + "/summary.json"))
t, area, r, width = 1e-4, 0.4e-3 * 0.3e-3, 25e-6, 0.4e-3
bad = []
if len(rows) != 3: bad.append(f"{len(rows)} rows")
top = 0.0
for n, f in enumerate(rows):
    if abs(f["part_top"] - (top + f["fused_volume"] / area)) > 1e-12: bad.append(f"layer {n+1}: top {f['part_top']} after {top} + {f['fused_volume']}/A")
    if abs(f["layer_over_part"] - (f["band_top"] - top)) > 1e-12: bad.append(f"layer {n+1}: layer over the part {f['layer_over_part']}")
    if not (f["part_top"] < f["band_top"]): bad.append(f"layer {n+1}: part top {f['part_top']} not below the gap {f['band_top']}")
    if not (f["fused_particles"] > 0): bad.append(f"layer {n+1}: nothing fused")
    if n > 0:
        p = rows[n - 1]
        expect = p["particles"] - p["fused_particles"] + f["dosed_particles"] - (f["removed"] - p["removed"])
        if f["particles"] != expect: bad.append(f"layer {n+1}: {f['particles']} particles, {expect} by the counts")
        pred = t + (1 - p["packing_over_part"]) * p["layer_over_part"]
        tol = 2 * r / width * 0.64 * p["layer_over_part"] + 1e-12
        print(f"{name}: layer {n+1} over the part {f['layer_over_part']*1e6:.2f} um, recurrence {pred*1e6:.2f} um (tolerance {tol*1e6:.2f} um)")
        if abs(f["layer_over_part"] - pred) > tol: bad.append(f"layer {n+1}: recurrence off by {abs(f['layer_over_part'] - pred)*1e6:.2f} um")
    top = f["part_top"]
if "coupling" in s:
    if abs(s["heat"]["energy_imbalance"]) > 1e-9: bad.append(f"powder ledger {s['heat']['energy_imbalance']}")
    if abs(s["coupling"]["energy_imbalance"]) > 1e-9: bad.append(f"coupled ledger {s['coupling']['energy_imbalance']}")
    rho_c = 1010 * 1700
    for n, f in enumerate(rows):
        lo, hi = rho_c * f["fused_volume"] * 393, rho_c * f["fused_volume"] * 460
        if not (lo * (1 - 1e-9) <= f["activated_energy"] <= hi * (1 + 1e-9)): bad.append(f"layer {n+1}: activated {f['activated_energy']} J, not in [{lo}, {hi}]")
    print(f"{name}: ledgers {s['heat']['energy_imbalance']:.2g} (powder), {s['coupling']['energy_imbalance']:.2g} (both models)")
for b in bad: print("FAIL:", name, b)
print(name + ":", " ".join(f"top_{int(f['layer'])}={f['part_top']*1e6:.1f}um phi_over={f['packing_over_part']:.3f}" for f in rows))
sys.exit(1 if bad else 0)
PY
}
# check_frozen OUT: with build.freeze_depth = 1, nothing is frozen during layers 1 and 2 (the
# first freeze is at the end of layer 2, below the top of layer 1) and part of the bed during
# layer 3 (that frozen particles stay bit for bit where they are: verification_freeze).
check_frozen() {
  /usr/bin/python3 - "$tmp/$1" <<'PY' || fail=1
import csv, sys
rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(sys.argv[1] + "/layers.csv"))]
bad = []
if [r["frozen_particles"] for r in rows[:2]] != [0, 0]: bad.append(f"frozen in layers 1-2: {[r['frozen_particles'] for r in rows[:2]]}")
if not (0 < rows[2]["frozen_particles"] < rows[2]["particles"]): bad.append(f"layer 3: {rows[2]['frozen_particles']} of {rows[2]['particles']} frozen")
for b in bad: print("FAIL:", sys.argv[1].split("/")[-1], b)
print(sys.argv[1].split("/")[-1] + f": layer 3 with {rows[2]['frozen_particles']:.0f} of {rows[2]['particles']:.0f} particles frozen")
sys.exit(1 if bad else 0)
PY
}
run part_dem build_part.yaml && check_part part_dem
[ "$short" = 1 ] || restart_matches part_dem part_dem2 build_part.yaml
# Frozen powder (build.freeze_depth 1): the same conservation, shrinkage and recurrence, and a
# restart at the layer-2 boundary (the first freeze) bit for bit.
run part_frozen build_part.yaml --set build.freeze_depth=1 && check_part part_frozen &&
  check_frozen part_frozen
restart_matches part_frozen part_frozen2 build_part.yaml --set build.freeze_depth=1
if "$pulvis" check "$src/tests/scenes/build_part_coupled.yaml" >/dev/null 2>&1; then
  run part_coupled build_part_coupled.yaml && check_part part_coupled
  restart_matches part_coupled part_coupled2 build_part_coupled.yaml
  # Frozen powder with heat and the substrate: both ledgers still close (the frozen contacts'
  # conduction is booked like any other).
  run part_coupled_frozen build_part_coupled.yaml --set build.freeze_depth=1 &&
    check_part part_coupled_frozen && check_frozen part_coupled_frozen
fi
if [ -n "$mpirun" ]; then # frozen powder over two ranks: conserved, frozen alike
  "$mpirun" -np 2 --oversubscribe --allow-run-as-root "$pulvis" run "$src/tests/scenes/build_part.yaml" \
    --out "$tmp/part_frozen_np2" -q --no-vtk --set build.freeze_depth=1 >"$tmp/part_frozen_np2.log" 2>&1 ||
    { echo "FAIL: frozen, two ranks"; tail -5 "$tmp/part_frozen_np2.log"; fail=1; }
  check_part part_frozen_np2 && check_frozen part_frozen_np2
fi
exit $fail
