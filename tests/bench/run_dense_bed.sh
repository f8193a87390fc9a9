#!/usr/bin/env bash
# Dense-bed benchmark and its flow regimes, Pulvis against LIGGGHTS, in one command:
#   tests/bench/run_dense_bed.sh [bench_dense_bed options, e.g. --n 20000 --steps 4000]
#   tests/bench/run_dense_bed.sh --regime dilute   # loose lattice, strong kick
#   tests/bench/run_dense_bed.sh --regime blade    # STL blade through the top of the bed
#   tests/bench/run_dense_bed.sh --all             # the three regimes in turn, then a table
# Builds the target bench_dense_bed (Release) in build-bench (override: PULVIS_BENCH_BUILD), then
# runs it with its work files (packing cache, LIGGGHTS data/deck/logs) in <build>/bench/dense_bed.
# The packing is settled once per (n, seed, material) and reused by later runs.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${PULVIS_BENCH_BUILD:-$root/build-bench}"

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
ninja -C "$build" -j"${JOBS:-2}" bench_dense_bed >/dev/null

work="$build/bench/dense_bed"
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
if [[ "${1:-}" == "--all" ]]; then
  shift
  declare -A ratio
  for regime in dense dilute blade; do
    echo "=== regime $regime"
    "${pin[@]}" "$build/bench/bench_dense_bed" --workdir "$work" "${extra[@]}" --regime "$regime" "$@" |
      tee "$work/$regime.out"
    ratio[$regime]="$(sed -n 's/^ratio: //p' "$work/$regime.out")"
  done
  echo
  echo "| regime | Pulvis particle-steps/s | LIGGGHTS particle-steps/s | ratio |"
  echo "|---|---|---|---|"
  for regime in dense dilute blade; do
    echo "| $regime | $(sed -n 's/^pulvis particle-steps\/s: //p' "$work/$regime.out") |" \
      "$(sed -n 's/^liggghts particle-steps\/s: //p' "$work/$regime.out") | ${ratio[$regime]:-} |"
  done
  exit 0
fi
exec "${pin[@]}" "$build/bench/bench_dense_bed" --workdir "$work" "${extra[@]}" "$@"
