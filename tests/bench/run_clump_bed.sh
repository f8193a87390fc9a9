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
# Every run on one core, the codes alike (PULVIS_BENCH_CORE, default 0; `none`: not pinned): a
# run the scheduler moves between this VM's two cores spread the timings by several per cent
# (docs/performance.md, "Pinned to one core"). LIGGGHTS, started by the benchmark, inherits it.
pin=()
core="${PULVIS_BENCH_CORE:-0}"
if [[ "$core" != none ]] && command -v taskset >/dev/null 2>&1; then
  pin=(taskset -c "$core")
fi
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load: $(uptime | sed 's/.*load average: //'); pinned: ${pin[*]:-no}"
exec "${pin[@]}" "$build/bench/bench_clump_bed" --workdir "$work" "${extra[@]}" "$@"
