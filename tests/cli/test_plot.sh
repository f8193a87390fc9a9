#!/usr/bin/env bash
# `pulvis plot OUTDIR` (issue 16): the plots of a short run with heat are PNG files; a folder that
# is no run's output is refused with exit 2. Skipped where Debian's python3-matplotlib is missing.
set -u
pulvis=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  echo "skipped: no matplotlib for /usr/bin/python3"
  exit 77
fi
fail=0
"$pulvis" run "$src/tests/scenes/extreme_blade.yaml" --out "$tmp/run" --no-vtk -q --set time.end=0.015 || { echo "FAIL: run"; exit 1; }
"$pulvis" plot "$tmp/run" >"$tmp/log" 2>&1 || { echo "FAIL: plot: $(cat "$tmp/log")"; fail=1; }
pngs="temperatures heat energy wall_forces"
# The packing profile, where the run's summary has one.
/usr/bin/python3 -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1])).get('packing', {}).get('x_m') else 1)" \
  "$tmp/run/summary.json" && pngs="$pngs packing"
for png in $pngs; do
  [ "$(head -c 4 "$tmp/run/plots/$png.png" 2>/dev/null | tail -c 3)" = PNG ] && echo "ok: plots/$png.png" \
    || { echo "FAIL: plots/$png.png"; fail=1; }
done
"$pulvis" plot "$tmp" 2>"$tmp/err"
[ $? = 2 ] && grep -q "no series.csv" "$tmp/err" && echo "ok: not a run's folder" || { echo "FAIL: $(cat "$tmp/err")"; fail=1; }
exit $fail
