#!/usr/bin/env bash
# Issue 10 study (docs/accuracy.md, "Sub-spheres per body"): templates of three PA12 mixture shapes
# of cases/shapes/README.md (pa12_01, pa12_04, pa12_07) with N = 3, 5, 10, 20, 40 sub-spheres,
# otherwise the settings of cases/shapes/generate.sh, into nNN/; then the five scenes scene_nNN.yaml
# (identical but for the template files).
#   [END=0.07] [SEED=1] cases/shapes/study/generate.sh [PATH/TO/pulvis]      (default: build/pulvis)
set -euo pipefail
pulvis=${1:-build/pulvis}
here=$(cd "$(dirname "$0")" && pwd)
common=(--overlap 0.8 --divisions 50 --diameter 6e-5)
declare -A shape=([pa12_01]=1,0.9,0.8,1,1 [pa12_04]=1,0.95,0.6,0.9,0.9 [pa12_07]=1,0.6,0.5,0.9,1.1)
for n in 3 5 10 20 40; do
  d=$(printf 'n%02d' "$n")
  mkdir -p "$here/$d"
  for name in pa12_01 pa12_04 pa12_07; do
    "$pulvis" clump --superquadric "${shape[$name]}" --spheres "$n" "${common[@]}" \
      --out "$here/$d/$name.txt" >/dev/null
  done
  sed "s|@DIR@|$d|g; s|@N@|$n|g; s|@END@|${END:-0.07}|g; s|@SEED@|${SEED:-1}|g" "$here/scene.yaml.in" > "$here/scene_$d.yaml"
done
