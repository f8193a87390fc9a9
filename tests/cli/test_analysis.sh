#!/usr/bin/env bash
# The layer analysis end to end (app/analysis/layer_analysis.hpp): a run of a small periodic box of
# spheres settled on a plate with every analysis, then `pulvis analyze` of its saved state.
# Asserted:
# - a box over the whole domain holds exactly the particles' volume above the plate (periodic
#   images counted): phi V_box = sum of 4/3 pi r^3 less the caps that overlap the plate, from
#   final_particles.csv, to 1e-9; porosity = 1 - phi;
# - the surface: S_a <= S_q (Cauchy-Schwarz), the mean height between the plate and the highest
#   top, the covered fraction in (0, 1], a grid finer than d_min / 4;
# - the structure: triangles and grains counted, a mean local packing fraction in (0, 0.7405] (the
#   densest packing of equal spheres) and finite Q_k moments; q_triangles.csv's Q sum equals the reported sum;
# - `pulvis analyze` of the saved state reproduces the run's numbers (the state is written with
#   17 digits), another box given with --set is added, and bad folders are refused with exit 2;
# - with clumps (in a build with the substrate), bodies are the grains, their union packs less than
#   their sub-spheres' sum, and `pulvis analyze` restores them from final_bodies.csv exactly;
# - the pictures are PNG files (when matplotlib is there) and layer.pvd lists one frame.
set -u
pulvis=$1
src=$2
tmp=$(mktemp -d)
fail=0
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
scene=$src/tests/scenes/settle_box.yaml
analysis='analysis={boxes: [{name: all, lower: [0, 0, 0], upper: [0.6e-3, 0.6e-3, 1.2e-3]}, {name: bottom, lower: [0, 0, 0], upper: [0.6e-3, 0.6e-3, 0.1e-3]}], surface: {x: [0, 0.6e-3], nodes_per_diameter: 8}, structure: {x: [0, 0.6e-3], height: 0.2e-3}}'
"$pulvis" run "$scene" --out "$tmp/run" --quiet --set "$analysis" --set time.end=0.02 \
  || { echo "FAIL: run exit $?"; exit 1; }
cp -r "$tmp/run" "$tmp/again"
"$pulvis" analyze "$tmp/again" --set 'analysis.boxes.1.upper=[0.6e-3, 0.6e-3, 0.05e-3]' >/dev/null \
  || { echo "FAIL: analyze exit $?"; fail=1; }
"$PY" - "$tmp" <<'PY' || fail=1
import csv, json, math, sys
tmp = sys.argv[1]
a = json.load(open(f"{tmp}/run/summary.json"))["analysis"]
b = json.load(open(f"{tmp}/again/summary.json"))["analysis"]
bad = []
def check(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond: bad.append(what)
# The particles' volume above the plate z = 0: the caps of the resting ones that overlap the plate
# (their Hertz overlap) lie outside the domain.
def above(r, z):
    h = max(0.0, min(2 * r, r - z))
    return 4 / 3 * math.pi * r ** 3 - math.pi * h * h * (3 * r - h) / 3
vol = sum(above(float(r["r"]), float(r["z"])) for r in csv.DictReader(open(f"{tmp}/run/final_particles.csv")))
box = a["boxes"][0]
vbox = 0.6e-3 * 0.6e-3 * 1.2e-3
check(abs(box["packing_density"] * vbox - vol) <= 1e-9 * vol, f"whole-domain box holds the particles' volume ({box['packing_density'] * vbox:.12g} vs {vol:.12g})")
check(all(abs(x["porosity"] - (1 - x["packing_density"])) < 1e-15 for x in a["boxes"]), "porosity = 1 - packing density")
s = a["surface"]
check(s["S_a_m"] <= s["S_q_m"] + 1e-18, "S_a <= S_q")
check(0 < s["covered_fraction"] <= 1, "covered fraction in (0, 1]")
check(s["grid"]["dx_m"] <= s["grid"]["smallest_diameter_m"] / 4 and s["grid"]["dy_m"] <= s["grid"]["smallest_diameter_m"] / 4, "grid finer than d_min / 4")
tops = max(float(r["z"]) + float(r["r"]) for r in csv.DictReader(open(f"{tmp}/run/final_particles.csv")))
check(0 < s["mean_height_m"] < tops, "mean height between the plate and the highest top")
st = a["structure"]
check(st["triangles"] > st["projected_grains"] > 0, "triangles and projected grains")
lp = st["local_packing"]
check(lp["count"] > 0 and 0 < lp["mean"] <= 0.7405, f"local packing mean {lp['mean']:.3f} in (0, 0.7405]")
check(all(math.isfinite(st["q"][k]) for k in ("mean", "std", "skewness", "sum")), "finite Q moments")
qsum = sum(float(r["q"]) for r in csv.DictReader(open(f"{tmp}/run/analysis/q_triangles.csv")))
check(abs(qsum - st["q"]["sum"]) < 1e-6 * max(1, abs(qsum)), "q_triangles.csv sums to the reported sum")
def close(x, y): return abs(x - y) <= 1e-9 * max(abs(x), abs(y), 1e-30)
check(close(a["boxes"][0]["packing_density"], b["boxes"][0]["packing_density"]) and close(s["S_q_m"], b["surface"]["S_q_m"]) and close(st["q"]["std"], b["structure"]["q"]["std"]) and close(lp["mean"], b["structure"]["local_packing"]["mean"]), "analyze reproduces the run's numbers")
check(b["boxes"][1]["upper_m"][2] == 0.05e-3 and b["boxes"][1]["packing_density"] != a["boxes"][1]["packing_density"], "analyze --set changes a box")
pvd = open(f"{tmp}/run/analysis/layer.pvd").read()
check(pvd.count("<DataSet") == 1, "layer.pvd lists one frame")
try:
    import matplotlib  # noqa: F401
    for png in ("height_map.png", "q_field.png"):
        check(open(f"{tmp}/run/analysis/{png}", "rb").read(8) == b"\x89PNG\r\n\x1a\n", f"{png} is a PNG")
except ImportError:
    print("skip: no matplotlib, no pictures")
sys.exit(1 if bad else 0)
PY
expect2() { "$@" >"$tmp/out" 2>"$tmp/err"; local c=$?; if [ $c != 2 ]; then echo "FAIL: exit $c for $*"; fail=1; else echo "ok: refused: $(head -c 160 "$tmp/err")"; fi; }
mkdir -p "$tmp/empty"
expect2 "$pulvis" analyze "$tmp/empty"
expect2 "$pulvis" analyze "$tmp/again" --scene "$src/tests/scenes/settle_box.yaml" --set analysis=null
expect2 "$pulvis" analyze "$tmp/again" --set 'analysis.boxes.0.upper=[0.7e-3, 0.6e-3, 1.2e-3]'

# Clumps (a build with the substrate: the scene is coupled): bodies count as grains by their
# union, and `pulvis analyze` restores them from final_bodies.csv with the same numbers.
if [ "${PULVIS_SUBSTRATE:-0}" = 1 ]; then
  clumps='analysis={boxes: [{name: all, lower: [0, 0, 0], upper: [0.6e-3, 0.6e-3, 1.2e-3]}], surface: {x: [0, 0.6e-3]}, structure: {x: [0, 0.6e-3], height: 0.3e-3}}'
  "$pulvis" run "$src/tests/scenes/coupled_clumps.yaml" --out "$tmp/clumps" --quiet --no-vtk --set "$clumps" \
    || { echo "FAIL: clump run exit $?"; fail=1; }
  cp -r "$tmp/clumps" "$tmp/clumps2"
  "$pulvis" analyze "$tmp/clumps2" >/dev/null || { echo "FAIL: clump analyze exit $?"; fail=1; }
  "$PY" - "$tmp" <<'PY' || fail=1
import csv, json, math, sys
tmp = sys.argv[1]
a = json.load(open(f"{tmp}/clumps/summary.json"))["analysis"]
b = json.load(open(f"{tmp}/clumps2/summary.json"))["analysis"]
rows = list(csv.DictReader(open(f"{tmp}/clumps/final_particles.csv")))
bodies = {r["body"] for r in rows if int(r["body"]) >= 0}
free = sum(1 for r in rows if int(r["body"]) < 0)
ok = a["grains"] == len(bodies) + free and a["spheres"] == len(rows)
print(("ok: " if ok else "FAIL: ") + f"{a['grains']} grains of {a['spheres']} spheres ({len(bodies)} bodies, {free} free)")
vsum = sum(4 / 3 * math.pi * float(r["r"]) ** 3 for r in rows) / (0.6e-3 * 0.6e-3 * 1.2e-3)
ok2 = 0 < a["boxes"][0]["packing_density"] < vsum
print(("ok: " if ok2 else "FAIL: ") + f"union packing {a['boxes'][0]['packing_density']:.5f} below the sum of the sub-spheres {vsum:.5f}")
same = all(abs(x - y) <= 1e-9 * abs(x) for x, y in [(a["boxes"][0]["packing_density"], b["boxes"][0]["packing_density"]), (a["surface"]["S_q_m"], b["surface"]["S_q_m"]), (a["structure"]["q"]["std"], b["structure"]["q"]["std"])])
print(("ok: " if same else "FAIL: ") + "analyze restores the bodies and reproduces the run")
sys.exit(0 if ok and ok2 and same else 1)
PY
fi
rm -rf "$tmp"
exit $fail
