#!/usr/bin/env bash
# Every shipped scene's explicit dashpots stop a contact without reversing it (issue 37;
# dem/contact/damping_limit.hpp, `pulvis check` "dashpots"). Velocity Verlet multiplies a
# contact's relative velocity by 1 - c dt / m_eff per step: above 1 the dashpot reverses the
# motion every step, above 2 the reversal grows without bound, which is what stopped
# cases/heated_plate_spreading/scene_clumps.yaml at 6557b5e (a 26 um clump on the plate, the
# shipped step 2.5 times the automatic one, no damping limit then). Asserted for every scene under
# cases/ (study files aside) and tests/scenes/: c dt / m_eff <= 1 along the normal and along the
# surface at the depth limit, for the lightest contact of the smallest body (scenes with a substrate
# are skipped in a build without the substrate model). And the control: the clump case's clumps
# and step without the limit (6557b5e's configuration) are reported as diverging (>= 2), so the
# check sees the event it guards against.
set -u
pulvis=$1
src=$2
fail=0
n=0
skipped=0
tmp_err=$(mktemp)
trap 'rm -f "$tmp_err"' EXIT
while IFS= read -r scene; do
  grep -q "^particles:" "$scene" || continue # a substrate alone, or a study file
  json=$("$pulvis" check --json "$scene" 2>"$tmp_err") || {
    # A build without the substrate model (the sanitizer build) cannot read a coupled scene.
    grep -q "has no substrate model" "$tmp_err" && { skipped=$((skipped + 1)); continue; }
    echo "FAIL: pulvis check $scene: $(head -c 300 "$tmp_err")"; fail=1; continue
  }
  n=$((n + 1))
  /usr/bin/python3 -c '
import json, sys
d = json.loads(sys.argv[1])["dashpots"]
if max(d["normal"], d["tangential"]) > 1:
    n, t, w = d["normal"], d["tangential"], d["worst_contact"]
    print(f"FAIL: {sys.argv[2]}: c dt / m_eff = {n:.3g} normal, {t:.3g} tangential ({w})")
    sys.exit(1)
' "$json" "${scene#$src/}" || fail=1
done < <(find "$src/cases" "$src/tests/scenes" -name '*.yaml' ! -path '*/cases/studies/*' | sort)
echo "$n scenes: every dashpot stops its contact without reversing it ($skipped with a substrate skipped: this build has no substrate model)"
# The control: the clump case's clumps, materials and step (tests/scenes/clump_blade_pass.yaml,
# which has no substrate, so that every build reads it) without the limit.
control=$("$pulvis" check --json "$src/tests/scenes/clump_blade_pass.yaml" \
  --set contact.damping_limit=off 2>/dev/null)
/usr/bin/python3 -c '
import json, sys
d = json.loads(sys.argv[1])["dashpots"]
n, t = d["normal"], d["tangential"]
print(f"control, the clump case clumps and step without the limit: {n:.3g} normal, {t:.3g} tangential")
if d["tangential"] < 2:
    print("FAIL: the clump case without the damping limit is not reported as diverging"); sys.exit(1)
' "$control" || fail=1
exit $fail
