#!/usr/bin/env bash
# Checkpoints and restarts (issue 13). A run killed with SIGKILL after it wrote a checkpoint, and
# continued with `pulvis run --restart OUT/checkpoint.h5`, ends in the state the uninterrupted run
# ends in, bit for bit: final_particles.csv, series.csv and the ParaView series identical (one
# rank). Scenes: a coupled blade spreading (settle then spread, moving box wall, heat with
# softening, rolling resistance, fused block in the substrate), its implicit-coupling variant,
# and coupled clumps. SIGTERM finishes the exchange window and leaves a checkpoint that continues
# as exactly. Under mpirun (given): a 2-rank run restarted on 2 ranks is bit for bit too, and on
# 1 rank continues with the same physics. Refused with exit 2 and the reason: a truncated file, a
# file that is not HDF5, a checkpoint of another scene. With --dem-only (a build without deal.II,
# the sanitizer build) the same scenes without their substrates, and no MPI.
#   test_restart.sh PULVIS SOURCE_DIR [MPIRUN | --dem-only]
set -u
pulvis=$1
src=$2
mpirun=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
say() { echo "$1: $2"; [ "$1" = ok ] || fail=1; }
blade=$src/tests/scenes/paraview_blade.yaml
clumps=$src/tests/scenes/coupled_clumps.yaml
dem_only=0
if [ "$mpirun" = --dem-only ]; then
  dem_only=1
  mpirun=
  sed '/^substrate:/,/^output:/{/^output:/!d}' "$blade" >"$tmp/blade.yaml"
  sed '/^substrate:/,/^time:/{/^time:/!d}' "$clumps" >"$tmp/clumps.yaml"
  blade=$tmp/blade.yaml clumps=$tmp/clumps.yaml
fi

# same NAME DIR_A DIR_B: the two runs' results are identical.
same() {
  local name=$1 a=$2 b=$3 f
  for f in final_particles.csv series.csv particles.pvd; do
    [ -e "$a/$f" ] || continue
    cmp -s "$a/$f" "$b/$f" && say ok "$name: $f identical" ||
      { say FAIL "$name: $f differs"; diff <(tail -3 "$a/$f") <(tail -3 "$b/$f") | head -8; }
  done
  if [ -e "$a/particles.pvd" ]; then
    local last
    last=$(ls "$a/particles" | sort | tail -1)
    cmp -s "$a/particles/$last" "$b/particles/$last" && say ok "$name: last frame $last identical" ||
      say FAIL "$name: last frame $last differs"
  fi
  /usr/bin/python3 - "$a/summary.json" "$b/summary.json" "$name" <<'PY' || fail=1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
name = sys.argv[3]
keys = [("particles_final",), ("final",), ("heat",), ("packing",), ("steps",), ("simulated_time",),
        ("walls",), ("coupling", "energy_imbalance"), ("substrate", "temperature_mean_K"),
        ("substrate", "heat_from_powder_J")]
bad = []
for k in keys:
    va, vb = a, b
    for part in k:
        va = va.get(part) if isinstance(va, dict) else None
        vb = vb.get(part) if isinstance(vb, dict) else None
    if va != vb:
        bad.append(f"{'.'.join(k)}: {va} vs {vb}")
if "restarted_from" not in b:
    bad.append("summary.json of the continued run does not say it was restarted")
print(("FAIL" if bad else "ok") + f": {name}: summary physics " + ("; ".join(bad) if bad else "identical"))
sys.exit(1 if bad else 0)
PY
}

# killed NAME ROWS SCENE [--set ...]: uninterrupted run, then a run killed (SIGKILL) once it has
# a checkpoint and has written ROWS rows of series.csv (more than at the checkpoint: rows and
# frames the continued run must drop), continued from the checkpoint; both must end the same.
killed() {
  local name=$1 rows=$2 scene=$3; shift 3
  local ref=$tmp/$name/ref cut=$tmp/$name/cut
  "$pulvis" run "$scene" --out "$ref" -q "$@" 2>"$tmp/$name.ref.err" ||
    { say FAIL "$name: reference run failed: $(tail -3 "$tmp/$name.ref.err")"; return; }
  "$pulvis" run "$scene" --out "$cut" -q "$@" 2>"$tmp/$name.cut.err" &
  local pid=$!
  for _ in $(seq 1 3000); do
    [ -e "$cut/checkpoint.h5" ] && [ "$(wc -l 2>/dev/null <"$cut/series.csv" || echo 0)" -gt "$rows" ] && break
    sleep 0.02
  done
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  [ -e "$cut/checkpoint.h5" ] || { say FAIL "$name: no checkpoint before the kill"; return; }
  [ -e "$cut/summary.json" ] && { say FAIL "$name: the run ended before the kill; lengthen it"; return; }
  "$pulvis" run "$scene" --out "$cut" -q --restart "$cut/checkpoint.h5" "$@" 2>"$tmp/$name.re.err" &&
    say ok "$name: continued from the checkpoint" ||
    { say FAIL "$name: the continued run failed: $(tail -3 "$tmp/$name.re.err")"; return; }
  same "$name" "$ref" "$cut"
}

# Checkpoints at 6, 12, ... ms; killed after the row of 10 ms (rows every ms from t = 0).
sets=(--set output.checkpoint_interval=6e-3 --set particles.0.count=600)
killed blade 11 "$blade" "${sets[@]}"
[ $dem_only = 1 ] ||
  killed blade_implicit 11 "$blade" "${sets[@]}" --set coupling.scheme=implicit --no-vtk
killed clumps 6 "$clumps" --set output.checkpoint_interval=2e-3 --set time.end=0.012 --no-vtk

# SIGTERM: the window is finished, the checkpoint written at the stop continues exactly.
ref=$tmp/blade/ref
term=$tmp/term
"$pulvis" run "$blade" --out "$term" -q --no-vtk "${sets[@]}" --set output.checkpoint_interval=0 \
  2>"$tmp/term.err" &
pid=$!
for _ in $(seq 1 600); do
  [ "$(wc -l 2>/dev/null <"$term/series.csv" || echo 0)" -ge 8 ] && break
  sleep 0.05
done
kill -TERM $pid
wait $pid
code=$?
[ "$code" = 143 ] && say ok "SIGTERM exit 143" || say FAIL "SIGTERM exit $code"
grep -q -- "--restart" "$tmp/term.err" && say ok "SIGTERM names the restart command" ||
  say FAIL "SIGTERM message: $(tail -2 "$tmp/term.err")"
if "$pulvis" run "$blade" --out "$term" -q --no-vtk "${sets[@]}" --set output.checkpoint_interval=0 \
  --restart "$term/checkpoint.h5" 2>"$tmp/term2.err"; then
  for f in final_particles.csv series.csv; do
    cmp -s "$ref/$f" "$term/$f" && say ok "SIGTERM: $f as uninterrupted" || say FAIL "SIGTERM: $f differs"
  done
else
  say FAIL "continued after SIGTERM: $(tail -3 "$tmp/term2.err")"
fi

# Refusals, exit 2 with the reason.
refuse() {
  local what=$1 file=$2 scene=$3 pattern=$4
  "$pulvis" run "$scene" --out "$tmp/refused" -q --restart "$file" 2>"$tmp/refuse.err"
  local code=$?
  [ "$code" = 2 ] && grep -q -i -- "$pattern" "$tmp/refuse.err" && say ok "$what refused" ||
    say FAIL "$what: exit $code: $(tail -2 "$tmp/refuse.err")"
}
ck=$tmp/blade/cut/checkpoint.h5
head -c 20000 "$ck" >"$tmp/truncated.h5"
refuse "truncated checkpoint" "$tmp/truncated.h5" "$blade" "checkpoint"
echo "time,x" >"$tmp/foreign.h5"
refuse "foreign file" "$tmp/foreign.h5" "$blade" "not an HDF5 file"
refuse "another scene's checkpoint" "$ck" "$clumps" "checkpoint"

if [ -n "$mpirun" ]; then
  mpi=("$mpirun" -np 2 --oversubscribe --allow-run-as-root)
  one=$tmp/mpi/one two=$tmp/mpi/two cont=$tmp/mpi/cont
  "${mpi[@]}" "$pulvis" run "$blade" --out "$tmp/mpi/ref" -q --no-vtk "${sets[@]}" 2>"$tmp/mpi.err" ||
    say FAIL "2-rank run: $(tail -3 "$tmp/mpi.err")"
  # Continue from the 2-rank run's mid-run checkpoint: its first checkpoint is kept by a run
  # stopped at t = 8e-3 (the end time is not part of the state).
  "${mpi[@]}" "$pulvis" run "$blade" --out "$two" -q --no-vtk "${sets[@]}" --set time.end=0.008 \
    2>"$tmp/mpi2.err" || say FAIL "2-rank short run: $(tail -3 "$tmp/mpi2.err")"
  cp -r "$two" "$one"
  "${mpi[@]}" "$pulvis" run "$blade" --out "$two" -q --no-vtk "${sets[@]}" \
    --restart "$two/checkpoint.h5" 2>"$tmp/mpi3.err" || say FAIL "2-rank restart: $(tail -3 "$tmp/mpi3.err")"
  cmp -s "$tmp/mpi/ref/final_particles.csv" "$two/final_particles.csv" &&
    say ok "2 ranks -> 2 ranks: final state identical" || say FAIL "2 ranks -> 2 ranks: final state differs"
  "$pulvis" run "$blade" --out "$one" -q --no-vtk "${sets[@]}" --restart "$one/checkpoint.h5" \
    2>"$tmp/mpi4.err" || say FAIL "2 ranks -> 1 rank restart: $(tail -3 "$tmp/mpi4.err")"
  # The same physics: the continuation on 1 rank is as far from the 2-rank run as an
  # uninterrupted 1-rank run is (the substrate's solves round differently on another partition,
  # and the powder's temperatures and softened contacts follow), and the ledger closes.
  "$pulvis" run "$blade" --out "$tmp/mpi/ref1" -q --no-vtk "${sets[@]}" 2>"$tmp/mpi5.err" ||
    say FAIL "1-rank run: $(tail -3 "$tmp/mpi5.err")"
  /usr/bin/python3 - "$tmp/mpi/ref/summary.json" "$one/summary.json" "$tmp/mpi/ref1/summary.json" <<'PY' || fail=1
import json, sys
two, cont, one = (json.load(open(p)) for p in sys.argv[1:4])
def diff(a, b, *k):
    for part in k:
        a, b = a[part], b[part]
    return abs(a - b)
noise_p = diff(two, one, "heat", "temperature_mean_K")
noise_s = diff(two, one, "substrate", "temperature_mean_K")
d_p = diff(two, cont, "heat", "temperature_mean_K")
d_s = diff(two, cont, "substrate", "temperature_mean_K")
ledger = cont["coupling"]["energy_imbalance"]
ok = (d_p <= 3 * noise_p + 1e-9 * 300 and d_s <= 3 * noise_s + 1e-9 * 300 and ledger < 1e-9
      # particles leave over the open end in either run: as many within 1 % (or the 1-rank spread)
      and diff(two, cont, "particles_final") <= max(0.01 * two["particles_final"],
                                                     3 * diff(two, one, "particles_final")))
print(("ok" if ok else "FAIL") + f": 2 ranks -> 1 rank: particles {cont['particles_final']} vs {two['particles_final']}; powder mean T off by {d_p:.3g} K (1 vs 2 ranks: "
      f"{noise_p:.3g} K), substrate by {d_s:.3g} K ({noise_s:.3g} K), ledger {ledger:.2e}")
sys.exit(0 if ok else 1)
PY
fi
exit $fail
