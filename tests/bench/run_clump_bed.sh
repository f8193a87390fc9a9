#!/usr/bin/env bash
# Clump-bed benchmark, Pulvis against LIGGGHTS 3.8 multisphere, in one command:
#   tests/bench/run_clump_bed.sh [bench_clump_bed options, e.g. --bodies 3000 --steps 2000]
# Builds the target bench_clump_bed (Release) in build-bench-clump (override: PULVIS_BENCH_BUILD),
# then runs it with its work files (packing cache, LIGGGHTS deck/logs) in <build>/bench/clump_bed.
# The packing is settled once per (bodies, seed, material) and reused by later runs.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${PULVIS_BENCH_BUILD:-$root/build-bench-clump}"

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPULVIS_BUILD_BENCH=ON >/dev/null
ninja -C "$build" -j"${JOBS:-2}" bench_clump_bed >/dev/null

work="$build/bench/clump_bed"
mkdir -p "$work"
extra=()
if ! command -v "${LIGGGHTS:-liggghts}" >/dev/null 2>&1; then
  echo "note: liggghts not found, timing Pulvis only" >&2
  extra=(--liggghts none)
else
  extra=(--liggghts "$(command -v "${LIGGGHTS:-liggghts}")")
fi
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load: $(uptime | sed 's/.*load average: //')"
exec "$build/bench/bench_clump_bed" --workdir "$work" "${extra[@]}" "$@"
