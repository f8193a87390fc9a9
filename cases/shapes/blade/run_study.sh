#!/usr/bin/env bash
# The shape study: S1-S4 and spheres, each spread at 50, 150 and 250 mm/s (15 runs; each takes
# about as long as cases/blade_spreading/scene.yaml times ten: hours in total on a few cores).
#   cases/shapes/blade/run_study.sh [pulvis binary] [output folder]
# Writes <out>/<shape>_v<mm/s>/ per run and <out>/study.csv: shape, speed, packing density (mean
# of analysis.packing), wall time.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
pulvis="${1:-$here/../../../build/pulvis}"
out="${2:-out/shape_study}"
mkdir -p "$out"
echo "shape,speed_mm_s,packing_density,wall_time_s" > "$out/study.csv"
for shape in s1_pa11 s2_pa11_rounded s3_pa12 s4_pa12 sphere; do
  for v in 50 150 250; do
    stop=$(python3 -c "print(5.5e-3 / ($v * 1e-3))") # 5.5 mm of travel
    dir="$out/${shape}_v$v"
    "$pulvis" run "$here/scene.yaml" --out "$dir" --no-vtk --quiet \
      --set "particles.0.templates=[$shape]" \
      --set "walls.1.motion.0.velocity=[$(python3 -c "print($v * 1e-3)"),0,0]" \
      --set "walls.1.motion.0.stop=$stop"
    python3 - "$dir/summary.json" "$shape" "$v" >> "$out/study.csv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]},{sys.argv[3]},{s['packing']['mean']:.5f},{s['wall_time_s']:.1f}")
PY
  done
done
cat "$out/study.csv"
