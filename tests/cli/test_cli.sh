#!/usr/bin/env bash
# The program's contract: --help works, bad input exits 2 with file:line, a good check exits 0.
set -u
pulvis=$1
src=$2
tmp=$(mktemp -d)
fail=0
expect() { # expect CODE description command...
  local code=$1 what=$2; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local got=$?
  if [ "$got" != "$code" ]; then echo "FAIL: $what: exit $got, expected $code"; cat "$tmp/err"; fail=1; else echo "ok: $what"; fi
}
expect 0 "--help" "$pulvis" --help
expect 0 "check of the default scene" "$pulvis" check "$src/cases/blade_spreading/scene.yaml"
# The blade's 100 um gap above the plate, against the PSD's 130 um particles; then 200 um.
grep -q "^gap  *blade 0.0001 m above plate: particles up to 0.00013 m do not fit" "$tmp/out" \
  || { echo "FAIL: check lacks the blade's gap: $(grep gap "$tmp/out")"; fail=1; }
expect 0 "check of a wider gap" "$pulvis" check "$src/cases/blade_spreading/scene.yaml" \
  --set "walls.1.lower=[-0.3e-3, -0.1e-3, 0.2e-3]"
grep -q "^gap  *blade 0.0002 m above plate: wider than the largest particle" "$tmp/out" \
  || { echo "FAIL: check lacks the wider gap: $(grep gap "$tmp/out")"; fail=1; }
expect 0 "check --json" "$pulvis" check --json "$src/cases/blade_spreading/scene.yaml"
grep -q '"chosen_step_s"' "$tmp/out" || { echo "FAIL: json lacks chosen_step_s"; fail=1; }
sed 's/poisson_ratio: 0.4/poisson_ration: 0.4/' "$src/cases/blade_spreading/scene.yaml" > "$tmp/bad.yaml"
cp "$src/cases/blade_spreading/pa12_psd.csv" "$tmp/"
expect 2 "unknown key" "$pulvis" check "$tmp/bad.yaml"
grep -q "bad.yaml:[0-9]*:[0-9]*: unknown key 'materials.pa12.poisson_ration' (did you mean 'poisson_ratio'?)" "$tmp/err" \
  || { echo "FAIL: message: $(cat "$tmp/err")"; fail=1; }
expect 2 "time step above the bound" "$pulvis" check "$src/cases/blade_spreading/scene.yaml" --set time.step=1e-3
"$pulvis" check "$src/cases/plate_heatup/scene.yaml" >"$tmp/out" 2>"$tmp/err"
case $? in
  0) grep -q "dofs" "$tmp/out" && echo "ok: substrate check" || { echo "FAIL: substrate check lacks dofs"; fail=1; } ;;
  2) grep -q "no substrate model" "$tmp/err" && echo "ok: substrate refused without deal.II" || { echo "FAIL: $(cat "$tmp/err")"; fail=1; } ;;
  *) echo "FAIL: substrate check exit code"; fail=1 ;;
esac
expect 0 "models" "$pulvis" models
grep -q "contact.twisting" "$tmp/out" && grep -q "twisting_friction" "$tmp/out" \
  || { echo "FAIL: models lacks the twisting role or its key"; fail=1; }
expect 2 "unknown contact model" "$pulvis" check "$src/cases/blade_spreading/scene.yaml" --set contact.twisting=frction
grep -q "must be one of none, friction" "$tmp/err" || { echo "FAIL: message: $(cat "$tmp/err")"; fail=1; }
expect 2 "a key of a model the scene does not use" "$pulvis" check "$src/cases/blade_spreading/scene.yaml" --set materials.pa12.twisting_friction=0.3
grep -q "twisting: friction" "$tmp/err" || { echo "FAIL: message: $(cat "$tmp/err")"; fail=1; }
expect 2 "a refused combination of models" "$pulvis" check "$src/cases/blade_spreading/scene.yaml" --set contact.normal=linear
expect 2 "unknown subcommand" "$pulvis" frobnicate
expect 2 "missing file" "$pulvis" check "$tmp/none.yaml"
expect 0 "clump of an ellipsoid" "$pulvis" clump --ellipsoid 2e-5,1.4e-5,1e-5 --spheres 5 --divisions 20 --out "$tmp/e.txt" --vtk "$tmp/e.vtp"
{ [ -s "$tmp/e.vtp" ] && grep -q "^# command: pulvis clump --ellipsoid" "$tmp/e.txt" && [ "$(grep -vc '^#' "$tmp/e.txt")" = 5 ]; } \
  || { echo "FAIL: clump files"; fail=1; }
printf 'solid open\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid open\n' > "$tmp/open.stl"
expect 2 "clump of an open STL" "$pulvis" clump --stl "$tmp/open.stl"
grep -q "not closed: 3 of its edges" "$tmp/err" || { echo "FAIL: message: $(cat "$tmp/err")"; fail=1; }
expect 2 "clump without a shape" "$pulvis" clump --spheres 3
# Clump templates in a scene: checked when read (exit 2 with the reason and the line).
clump_scene() { # clump_scene SPHERES: the settle test scene with one template of these spheres
  sed -e "s|^particles:|templates:\n  - {name: t, spheres: $1}\nparticles:|" \
      -e "s|    material: powder|    material: powder\n    templates: [t]|" \
      "$src/tests/scenes/settle_box.yaml" > "$tmp/clump.yaml"
}
clump_scene "[[0, 0, 0, 2e-5], [3e-5, 0, 0, 2e-5]]"
expect 0 "a clump template" "$pulvis" check "$tmp/clump.yaml"
grep -q "template t .*2 spheres.*exact" "$tmp/out" || { echo "FAIL: check lacks the template: $(cat "$tmp/out")"; fail=1; }
clump_scene "[]"
expect 2 "a template with no spheres" "$pulvis" check "$tmp/clump.yaml"
grep -q "has no sub-spheres" "$tmp/err" || { echo "FAIL: message: $(cat "$tmp/err")"; fail=1; }
clump_scene "[[0, 0, 0, 2e-5], [3e-5, 0, 0, -2e-5]]"
expect 2 "a template with a negative radius" "$pulvis" check "$tmp/clump.yaml"
grep -q "clump.yaml:[0-9]*:[0-9]*:.*radius" "$tmp/err" || { echo "FAIL: message: $(cat "$tmp/err")"; fail=1; }
clump_scene "[[0, 0, 0, 2e-5], [3e-5, 0, 0, 2e-5], [3e-4, 0, 0, 2e-5]]"
expect 2 "a disconnected template" "$pulvis" check "$tmp/clump.yaml"
grep -q "connected" "$tmp/err" || { echo "FAIL: message: $(cat "$tmp/err")"; fail=1; }
# Bond numbers of a clump scene: for bodies, at the smallest, median and largest volume-equivalent
# diameter (the scene's d_eq distribution spans 40-60 um), not at the sub-spheres' radii. The
# scene without its substrate (a build without deal.II checks it too).
sed '/^substrate:/,/^time:/{/^time:/!d}' "$src/tests/scenes/coupled_clumps.yaml" > "$tmp/clumps.yaml"
"$pulvis" check --json "$tmp/clumps.yaml" --set contact.normal=jkr \
  --set contact.damping=viscoelastic --set materials.powder.surface_energy=0.01 \
  --set materials.powder.restitution_diameter=50e-6 --set materials.plate.restitution_diameter=50e-6 \
  >"$tmp/out" 2>"$tmp/err" || { echo "FAIL: check of a cohesive clump scene: $(cat "$tmp/err")"; fail=1; }
python3 - "$tmp/out" <<'PY' || fail=1
import json, sys
m = json.load(open(sys.argv[1]))["cohesion"]["materials"][0]
d = [m[k]["diameter_m"] for k in ("smallest", "median", "largest")]
ok = abs(d[0] - 40e-6) < 1e-12 and abs(d[2] - 60e-6) < 1e-12 and 45e-6 < d[1] < 55e-6
print(("ok" if ok else "FAIL") + f": clump Bond numbers at d_eq {d}")
sys.exit(0 if ok else 1)
PY
# A clump scene's check counts clumps and their sub-spheres (150 bodies of 2 or 3 spheres).
"$pulvis" check "$tmp/clumps.yaml" >"$tmp/out" 2>&1
grep -q "about 150 clumps of 400 sub-spheres" "$tmp/out" && grep -q "150 clumps, 400 sub-spheres of powder" "$tmp/out" \
  && echo "ok: check counts clumps" || { echo "FAIL: check's clump count: $(grep -m2 clumps "$tmp/out")"; fail=1; }
rm -rf "$tmp"
exit $fail
