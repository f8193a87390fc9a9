#!/usr/bin/env bash
# Two MPI ranks against one, in one command (issue 13's benchmark):
#   tests/bench/run_ranks.sh                 # the 200 000-sphere bed, then the full heated-plate case
#   tests/bench/run_ranks.sh --bed           # the bed only (bench_ranks; a few minutes)
#   tests/bench/run_ranks.sh --case          # the heated-plate case only (about 9 minutes a round)
#   tests/bench/run_ranks.sh --case --rounds 2
#   tests/bench/run_ranks.sh --case --set time.end=0.05   # scene overrides, passed to pulvis run
# The bed is bench_ranks (tests/bench/ranks.cpp: one rank and two in one run). The case is
# `pulvis run cases/heated_plate_spreading/scene.yaml --no-vtk` on one rank and on two,
# alternated round by round (this VM's speed drifts), each run's wall time and its per-rank
# breakdown read from its own summary.json. Builds bench_ranks and pulvis (Release) in the
# setup's build folder, build/ (override: PULVIS_BENCH_BUILD). The last line is
# `speed-up: X`, the best one-rank time over the best two-rank time of the case.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${PULVIS_BENCH_BUILD:-$root/build}"
bed=1 case=1 rounds=1
sets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
  --bed) case=0 ;;
  --case) bed=0 ;;
  --rounds)
    rounds="$2"
    shift
    ;;
  --set)
    sets+=(--set "$2")
    shift
    ;;
  *)
    echo "unknown option $1 (allowed: --bed, --case, --rounds N, --set KEY=VALUE)" >&2
    exit 2
    ;;
  esac
  shift
done

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPULVIS_BUILD_BENCH=ON >/dev/null
ninja -C "$build" -j"${JOBS:-2}" bench_ranks pulvis >/dev/null
mpirun=(mpirun --allow-run-as-root -np 2)
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load: $(uptime | sed 's/.*load average: //')"

if [[ $bed == 1 ]]; then
  echo "=== bed: 200 000 spheres, one rank and two (bench_ranks)"
  "${mpirun[@]}" "$build/bench/bench_ranks" --n 200000 --steps 300
fi

if [[ $case == 1 ]]; then
  work="$build/bench/ranks_case"
  mkdir -p "$work"
  scene="$root/cases/heated_plate_spreading/scene.yaml"
  report() { # one run's line from its summary.json
    python3 - "$1" "$2" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
b = s["wall_time_breakdown_s"]
per = lambda k: " / ".join(f"{v:.1f}" for v in b[k])
print(f"{sys.argv[2]}: wall {s['wall_time_s']:.1f} s, t = {s['simulated_time']:.4f} s, "
      f"{s['particles_final']} particles left, powder mean T {s['heat']['temperature_mean_K']:.3f} K;"
      f" per rank: particles {per('particles')} s (messages and waiting {per('of_which_messages')}),"
      f" substrate {per('substrate')} s")
EOF
  }
  best1="float('inf')" best2="float('inf')"
  for ((r = 1; r <= rounds; ++r)); do
    echo "=== heated-plate case, round $r (load $(uptime | sed 's/.*load average: //'))"
    "$build/pulvis" run "$scene" --out "$work/one_$r" -q --no-vtk "${sets[@]}"
    report "$work/one_$r" "1 rank "
    "${mpirun[@]}" "$build/pulvis" run "$scene" --out "$work/two_$r" -q --no-vtk "${sets[@]}"
    report "$work/two_$r" "2 ranks"
    best1=$(python3 -c "import json;print(min($best1, json.load(open('$work/one_$r/summary.json'))['wall_time_s']))")
    best2=$(python3 -c "import json;print(min($best2, json.load(open('$work/two_$r/summary.json'))['wall_time_s']))")
  done
  echo "best: 1 rank $best1 s, 2 ranks $best2 s"
  python3 -c "print(f'speed-up: {$best1 / $best2:.3f}')"
fi
