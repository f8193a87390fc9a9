#!/usr/bin/env bash
# The extreme suite (issue 15; docs/verification.md "Extreme cases"): stiff, soft, fast, hot and
# forced cases, each with its stated outcome, asserted:
#   runs  - runs to the end: exit 0, every series.csv value finite, summary status ok, and with
#           heat the energy ledger closed (energy_imbalance < 1e-6 in the last row);
#   refused CAUSE - `pulvis check` refuses it up front (exit 2) naming CAUSE;
#   stops CAUSE   - stops mid-run (exit 1) naming CAUSE, with its output kept (series.csv rows,
#           summary.json status failed, a particle checkpoint).
# The 1 um cohesive glass case is tests/cli/test_extreme_cohesion.sh.
set -u
pulvis=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
blade=$src/tests/scenes/extreme_blade.yaml
box=$src/tests/scenes/settle_box.yaml
py=/usr/bin/python3

finite_and_closed() { # finite_and_closed OUTDIR: all values finite, ledger closed, status ok
  $py - "$1" <<'PY'
import csv, json, math, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(out + "/series.csv")))
bad = [(r["time"], k, v) for r in rows for k, v in r.items() if not math.isfinite(float(v))]
if bad: sys.exit(f"non-finite value {bad[0]}")
if "energy_imbalance" in rows[-1] and float(rows[-1]["energy_imbalance"]) > 1e-6:
    sys.exit(f"energy ledger open: {rows[-1]['energy_imbalance']}")
s = json.load(open(out + "/summary.json"))
if s["status"] != "ok": sys.exit(f"status {s['status']}")
PY
}

runs() { # runs NAME SCENE [--set ...]
  local name=$1 scene=$2; shift 2
  "$pulvis" run "$scene" --out "$tmp/$name" --no-vtk -q "$@" 2>"$tmp/$name.err"
  local got=$?
  if [ $got != 0 ]; then echo "FAIL: $name: expected to run, exit $got: $(head -c 400 "$tmp/$name.err")"; fail=1; return; fi
  local why
  if why=$(finite_and_closed "$tmp/$name" 2>&1); then echo "ok: $name runs, finite, ledger closed"
  else echo "FAIL: $name: $why"; fail=1; fi
}

refused() { # refused NAME CAUSE SCENE [--set ...]
  local name=$1 cause=$2 scene=$3; shift 3
  "$pulvis" check "$scene" "$@" >/dev/null 2>"$tmp/$name.err"
  local got=$?
  if [ $got = 2 ] && grep -q -- "$cause" "$tmp/$name.err"; then echo "ok: $name refused up front: $cause"
  else echo "FAIL: $name: check exit $got, expected 2 naming '$cause': $(head -c 400 "$tmp/$name.err")"; fail=1; fi
}

stops() { # stops NAME CAUSE SCENE [--set ...]
  local name=$1 cause=$2 scene=$3; shift 3
  local out=$tmp/$name
  "$pulvis" check "$scene" "$@" >/dev/null 2>&1 || { echo "FAIL: $name: check refused it"; fail=1; return; }
  "$pulvis" run "$scene" --out "$out" --no-vtk -q "$@" 2>"$tmp/$name.err"
  local got=$?
  if [ $got != 1 ] || ! grep -q -- "$cause" "$tmp/$name.err"; then
    echo "FAIL: $name: exit $got, expected 1 naming '$cause': $(head -c 600 "$tmp/$name.err")"; fail=1; return
  fi
  if [ "$(wc -l <"$out/series.csv")" -ge 2 ] && [ -s "$out/checkpoint_particles.csv" ] \
     && grep -q '"status": "failed"' "$out/summary.json"; then
    echo "ok: $name stops naming: $cause (output kept)"
  else echo "FAIL: $name: output not kept: $(ls "$out")"; fail=1; fi
}

# Real PA12 stiffness (E* ~ 1.7 GPa) with the automatic step: 170 000 times stiffer than the
# chapter's E0*; the step shrinks accordingly and the run stays stable.
runs real_stiffness "$blade" --set materials.pa12.youngs_modulus=2.86e9 --set time.end=2e-3 \
  --set phases.settle.max_time=1e-3
# Very soft particles: E0* = 1e3 Pa.
runs very_soft "$blade" --set materials.pa12.youngs_modulus=1.68e3
# Vibration of the plate at 2000 Hz and 20 um.
runs vibration_2000Hz "$blade" \
  --set "walls.0.motion=[{type: vibration, direction: [0, 0, 1], amplitude: 20e-6, frequency: 2000, start: 0, stop: 1}]"
# A blade at 1 m/s into soft powder: the prescribed motion drives particles into each other
# harder than the soft law can carry. The stiff core (contact.core) holds them within the depth
# limit, and the run says when a contact first reached it; without the core no step can help,
# and the cause says so.
runs blade_1m_per_s "$blade" \
  --set "walls.1.motion=[{type: linear, velocity: [1.0, 0, 0], start: 0, stop: 0.0015}]"
if grep -q "a contact reached the stiff core" "$tmp/blade_1m_per_s.err"; then
  echo "ok: blade_1m_per_s says when a contact reached the stiff core"
else echo "FAIL: blade_1m_per_s: no word of the stiff core: $(head -c 400 "$tmp/blade_1m_per_s.err")"; fail=1; fi
stops blade_1m_per_s_no_core "kinematic squeeze: wall 'blade'" "$blade" --set contact.core=off \
  --set "walls.1.motion=[{type: linear, velocity: [1.0, 0, 0], start: 0, stop: 0.0015}]"
# A 2000 K plate under 300 K powder: contacts reach the softening floor, and the run says so; the
# damping limit and the stiff core keep it stable. Without the core it stops, naming the floor.
warns() { # warns NAME TEXT: the run NAME (of `runs`) printed TEXT
  if grep -q -- "$2" "$tmp/$1.err"; then echo "ok: $1 warns: $2"
  else echo "FAIL: $1: no warning '$2': $(head -c 400 "$tmp/$1.err")"; fail=1; fi
}
runs plate_2000K "$blade" --set walls.0.temperature=2000
warns plate_2000K "E\*(T) reached its floor"
stops plate_2000K_no_core "stiffness is at the softening floor" "$blade" --set contact.core=off \
  --set walls.0.temperature=2000
# alpha = 50 with the powder at T_m: E*(T) = E0*/50, too soft for the powder's own weight: the
# stiff core (softened by the same factor) carries it beyond the soft law's range, and the run
# says when; without the core it stops, naming the load.
runs alpha50_at_melting "$blade" --set heat.softening.alpha=50 --set particles.0.temperature=451
warns alpha50_at_melting "a contact reached the stiff core"
stops alpha50_at_melting_no_core "is too soft for the load on it" "$blade" --set contact.core=off \
  --set heat.softening.alpha=50 --set particles.0.temperature=451

# A forced step just under and just over the stability bound.
bound=$("$pulvis" check --json "$box" | $py -c "import json,sys; print(json.load(sys.stdin)['time_step']['critical_step_s'])")
under=$($py -c "print(0.99 * $bound)")
over=$($py -c "print(1.01 * $bound)")
runs step_under_bound "$box" --set time.step="$under" --set time.end=5e-3
refused step_over_bound "above the stable bound" "$box" --set time.step="$over"

# A particle file with touching particles runs; one with particles overlapping by 60 % of the
# radius (beyond contact.max_overlap_fraction 0.5) is refused, naming the line.
printf 'x,y,z,r\n2e-4,3e-4,1e-4,2.5e-5\n2.5e-4,3e-4,1e-4,2.5e-5\n3e-4,3e-4,1e-4,2.5e-5\n' >"$tmp/touching.csv"
printf 'x,y,z,r\n2e-4,3e-4,1e-4,2.5e-5\n2.35e-4,3e-4,1e-4,2.5e-5\n' >"$tmp/overlapping.csv"
filescene() { sed -e '/^particles:/,/^walls:/{/^particles:/!{/^walls:/!d}}' \
                  -e "s|^particles:|particles:\n  - {material: powder, file: $1}|" "$box" >"$2"; }
filescene "$tmp/touching.csv" "$tmp/touching.yaml"
filescene "$tmp/overlapping.csv" "$tmp/overlapping.yaml"
runs touching_file "$tmp/touching.yaml" --set time.end=5e-3
refused overlapping_file "overlapping.csv:3: .*overlaps the particle of line 2" "$tmp/overlapping.yaml"
exit $fail
