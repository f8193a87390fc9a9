#!/usr/bin/env bash
# Interruptions, full disks and unwritable folders (issue 15): the run stops with a non-zero exit
# and its reason, and what it wrote before is intact.
#   SIGINT / SIGTERM: exit 128 + signal, summary.json with status "interrupted", series.csv rows
#   up to the stop, a particle checkpoint; the same on a coupled run (all ranks agree to stop).
#   A full disk (a file linked to /dev/full: series.csv, summary.json, the checkpoint; and, where
#   a tmpfs can be mounted, a 256 KiB disk under a coupled run on 1 and 2 ranks): exit 1 naming
#   the file, never a signal.
#   An output folder that cannot be made: exit 2 naming --out.
#   A stale checkpoint from an earlier run is gone after a later run.
set -u
pulvis=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
say() { echo "$1: $2"; [ "$1" = ok ] || fail=1; }
scene=$src/tests/scenes/settle_box.yaml

status_of() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$1" 2>/dev/null; }

# interrupt SIGNAL EXPECTED_CODE SCENE [--set ...]: start a long run, signal it once it has
# written some rows, check what it left.
interrupt() {
  local sig=$1 code=$2 sc=$3; shift 3
  local out=$tmp/int_$sig
  "$pulvis" run "$sc" --out "$out" --no-vtk "$@" >"$tmp/$sig.log" 2>&1 &
  local pid=$!
  for _ in $(seq 1 600); do # up to 60 s for 3 rows beyond the header
    [ "$(wc -l 2>/dev/null <"$out/series.csv" || echo 0)" -ge 4 ] && break
    sleep 0.1
  done
  local rows_before
  rows_before=$(wc -l <"$out/series.csv")
  kill -s "$sig" $pid
  wait $pid
  local got=$?
  [ "$got" = "$code" ] && say ok "$sig exit $got" || { say FAIL "$sig exit $got, expected $code"; cat "$tmp/$sig.log"; }
  grep -q "interrupted by SIG$sig" "$tmp/$sig.log" && say ok "$sig named" || say FAIL "$sig not named: $(tail -2 "$tmp/$sig.log")"
  [ "$(status_of "$out/summary.json")" = interrupted ] && say ok "$sig summary status" || say FAIL "$sig summary: $(head -c 300 "$out/summary.json")"
  [ -s "$out/checkpoint_particles.csv" ] && say ok "$sig checkpoint" || say FAIL "$sig: no checkpoint"
  [ "$(wc -l <"$out/series.csv")" -ge "$rows_before" ] && say ok "$sig rows kept" || say FAIL "$sig: rows lost"
  # Every row complete (the last one written at the stop): as many fields as the header.
  awk -F, 'NR==1{n=NF} NF!=n{bad=1} END{exit bad}' "$out/series.csv" && say ok "$sig rows whole" || say FAIL "$sig: a partial row"
}
interrupt INT 130 "$scene" --set time.end=5
interrupt TERM 143 "$scene" --set time.end=5
if "$pulvis" check "$src/tests/scenes/coupled_settle.yaml" >/dev/null 2>&1; then
  rm -rf "$tmp/int_TERM"
  interrupt TERM 143 "$src/tests/scenes/coupled_settle.yaml" --set time.end=5
  if [ "${PULVIS_MPI:-0}" = 1 ] && command -v mpirun >/dev/null; then
    out=$tmp/mpi
    mpirun -np 2 --oversubscribe --allow-run-as-root "$pulvis" run "$src/tests/scenes/coupled_settle.yaml" \
      --out "$out" --no-vtk --set time.end=5 >"$tmp/mpi.log" 2>&1 &
    pid=$!
    for _ in $(seq 1 600); do [ "$(wc -l 2>/dev/null <"$out/series.csv" || echo 0)" -ge 4 ] && break; sleep 0.1; done
    kill -s TERM $pid # mpirun forwards SIGTERM to both ranks
    for _ in $(seq 1 300); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done
    if kill -0 $pid 2>/dev/null; then say FAIL "mpirun -np 2: still running 30 s after SIGTERM"; kill -9 $pid; fi
    wait $pid
    [ "$(status_of "$out/summary.json")" = interrupted ] && say ok "np 2 SIGTERM: summary interrupted" \
      || say FAIL "np 2 SIGTERM: $(tail -3 "$tmp/mpi.log")"
  fi
fi

# A substrate alone (the plate heat-up study) stops on SIGTERM too, its rows whole.
if "$pulvis" check "$src/cases/plate_heatup/scene.yaml" >/dev/null 2>&1; then
  out=$tmp/plate
  "$pulvis" run "$src/cases/plate_heatup/scene.yaml" --out "$out" --no-vtk --set time.end=1000 \
    --set substrate.time.output_interval=1000 >"$tmp/plate.log" 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do [ "$(wc -l 2>/dev/null <"$out/series.csv" || echo 0)" -ge 4 ] && break; sleep 0.1; done
  kill -s TERM $pid
  wait $pid
  got=$?
  [ "$got" = 143 ] && grep -q "interrupted by SIGTERM" "$tmp/plate.log" \
    && awk -F, 'NR==1{n=NF} NF!=n{bad=1} END{exit bad}' "$out/series.csv" \
    && say ok "substrate alone: SIGTERM" || say FAIL "substrate alone: exit $got: $(tail -2 "$tmp/plate.log")"
fi

# A full disk under series.csv and under summary.json (written via summary.json.tmp).
for f in series.csv summary.json.tmp; do
  out=$tmp/full_${f%%.*}
  mkdir -p "$out" && ln -s /dev/full "$out/$f"
  "$pulvis" run "$scene" --out "$out" --no-vtk -q --set time.end=2e-3 2>"$tmp/full.err"
  got=$?
  [ "$got" = 1 ] && grep -q "${f%.tmp}.*disk full" "$tmp/full.err" && say ok "full disk under $f" \
    || say FAIL "full disk under $f: exit $got: $(cat "$tmp/full.err")"
done

# The checkpoint itself on a full disk (its temporary file linked to /dev/full): exit 1 naming it,
# never a crash in HDF5 at exit (the checkpoint is made in memory and written in one piece).
out=$tmp/full_checkpoint
mkdir -p "$out" && ln -s /dev/full "$out/checkpoint.h5.tmp"
"$pulvis" run "$scene" --out "$out" --no-vtk -q --set time.end=2e-3 --set output.checkpoint_interval=1e-3 2>"$tmp/full.err"
got=$?
[ "$got" = 1 ] && grep -q "checkpoint.h5.*disk full" "$tmp/full.err" && say ok "full disk under checkpoint.h5" \
  || say FAIL "full disk under checkpoint.h5: exit $got: $(tail -c 300 "$tmp/full.err")"

# A really full disk (a 256 KiB file system, where this machine lets us mount one): the coupled
# run ends with exit 1 on 1 and 2 ranks, not with a signal in HDF5's close at MPI's finalisation.
full=$tmp/fs
mkdir -p "$full"
if mount -t tmpfs -o size=256k tmpfs "$full" 2>/dev/null; then
  coupled=$src/tests/scenes/coupled_settle.yaml
  if "$pulvis" check "$coupled" >/dev/null 2>&1; then
    "$pulvis" run "$coupled" --out "$full/np1" -q 2>"$tmp/fs1.err"
    got=$?
    [ "$got" = 1 ] && grep -q "disk full" "$tmp/fs1.err" && say ok "a 256 KiB disk, one rank: exit 1" \
      || say FAIL "a 256 KiB disk, one rank: exit $got: $(tail -c 300 "$tmp/fs1.err")"
    rm -rf "${full:?}/np1"
    if [ "${PULVIS_MPI:-0}" = 1 ] && command -v mpirun >/dev/null; then
      mpirun -np 2 --oversubscribe --allow-run-as-root "$pulvis" run "$coupled" --out "$full/np2" -q 2>"$tmp/fs2.err"
      got=$?
      [ "$got" = 1 ] && grep -q "disk full" "$tmp/fs2.err" && say ok "a 256 KiB disk, two ranks: exit 1" \
        || say FAIL "a 256 KiB disk, two ranks: exit $got: $(tail -c 300 "$tmp/fs2.err")"
    fi
  fi
  umount "$full"
else
  echo "skipped: a 256 KiB file system (this machine does not let the test mount one)"
fi

# An output folder that cannot be created.
"$pulvis" run "$scene" --out /dev/null/out -q --set time.end=1e-3 2>"$tmp/ro.err"
got=$?
[ "$got" = 2 ] && grep -q -- "--out /dev/null/out: cannot create" "$tmp/ro.err" && say ok "unwritable --out" \
  || say FAIL "unwritable --out: exit $got: $(cat "$tmp/ro.err")"

# A stale checkpoint beside a later, successful run is removed.
out=$tmp/stale
mkdir -p "$out" && echo "x,y,z,r" >"$out/checkpoint_particles.csv"
"$pulvis" run "$scene" --out "$out" --no-vtk -q --set time.end=2e-3
[ $? = 0 ] && [ ! -e "$out/checkpoint_particles.csv" ] && [ "$(status_of "$out/summary.json")" = ok ] \
  && say ok "stale checkpoint removed" || say FAIL "stale checkpoint: $(ls "$out")"
exit $fail
