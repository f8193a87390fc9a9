#!/usr/bin/env bash
# Issue 10 study driver (docs/accuracy.md, "Sub-spheres per body"): runs scene_nNN.yaml for
# N = 3, 5, 10, 20, 40 (one after the other, for comparable wall times), then writes
# results.csv and results.md here: per N and seed the bodies, sub-spheres, packing density and
# roughness of the spread layer (layer.py, union of the sub-spheres), the engine's analysis.packing
# mean (which sums sub-sphere volumes, overlaps counted repeatedly), heat into the powder, wall
# time, steps per second, and the relative difference of each to N = 40 of the same seed.
#   cases/shapes/study/run_study.sh [PATH/TO/pulvis]     (default: build/pulvis)
#   SEEDS="1 2" ...   seeds to run (default 1); OUT=out/study   output root
#   TABLE_ONLY=1 ...  only (re)write the tables from existing runs
#   SKIP_DONE=1 ...   skip runs whose summary.json exists
set -euo pipefail
pulvis=${1:-build/pulvis}
here=$(cd "$(dirname "$0")" && pwd)
out=${OUT:-out/study}
seeds=${SEEDS:-1}
ns="03 05 10 20 40"
if [[ -z ${TABLE_ONLY:-} ]]; then
  for s in $seeds; do
    for n in $ns; do
      d="$out/seed$s/n$n"
      [[ -n ${SKIP_DONE:-} && -f $d/summary.json ]] && continue
      mkdir -p "$d"
      echo "== seed $s, N = $n: $(date +%T), load $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/loads.txt"
      "$pulvis" run "$here/scene_n$n.yaml" --set "particles.0.seed=$s" --out "$d" --no-vtk --quiet \
        > "$d/log.txt" 2>&1 || echo "   FAILED (rc $?), see $d/log.txt" | tee -a "$out/loads.txt"
      echo "   done $(date +%T), load $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/loads.txt"
    done
  done
fi
python3 "$here/table.py" "$here" "$out" "$ns"
