#!/usr/bin/env bash
# The chapter's thermal parameter study with spheres: alpha in {2, 20, 50}, E0* in {1e4, 1e6} Pa,
# blade speed in {50, 250} mm/s; one run each of scene_thermal.yaml, output in out/thermal_study/.
#   cases/blade_spreading/run_thermal_study.sh [extra pulvis options, e.g. --no-vtk]
# E0* = 1e6 Pa needs about 6x more steps than 1e4 Pa (the step scales as E^-2/5).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
pulvis="${PULVIS:-$root/build/pulvis}"
for e in 1e4 1e6; do
  youngs=$(python3 -c "print(2 * (1 - 0.4**2) * $e)")   # E = 2 (1 - nu^2) E0*
  for v in 50 250; do
    speed=$(python3 -c "print($v / 1000)")
    stop=$(python3 -c "print(5.5e-3 / ($v / 1000))")    # 5.5 mm of travel
    for alpha in 2 20 50; do
      out="$root/out/thermal_study/E${e}_v${v}_alpha${alpha}"
      echo "== E0* = $e Pa, v = $v mm/s, alpha = $alpha -> $out"
      "$pulvis" run "$here/scene_thermal.yaml" --out "$out" \
        --set materials.pa12.youngs_modulus="$youngs" \
        --set "walls.1.motion.0.velocity=[$speed,0,0]" --set walls.1.motion.0.stop="$stop" \
        --set heat.softening.alpha="$alpha" "$@"
    done
  done
done
