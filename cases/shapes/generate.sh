#!/usr/bin/env bash
# Regenerates the multisphere templates of cases/shapes/ (README.md) with a built `pulvis`, then
# prints the README's table from the reports the templates carry in their headers.
#   cases/shapes/generate.sh [PATH/TO/pulvis]      (default: build/pulvis)
set -euo pipefail
pulvis=${1:-build/pulvis}
here=$(cd "$(dirname "$0")" && pwd)
# Ten sub-spheres (as in the chapter), overlap 0.8, CLUMP's 50 divisions, and every template
# scaled so that the union of its sub-spheres has the volume-equivalent diameter 60 um.
common=(--overlap 0.8 --divisions 50 --diameter 6e-5)

gen() { # gen FILE a,b,c,e1,e2 [SPHERES, default 10]
  "$pulvis" clump --superquadric "$2" --spheres "${3:-10}" "${common[@]}" --out "$here/$1" >/dev/null
}

# The chapter's powders (README.md states the ratios and where they come from).
gen s1_pa11.txt          1,0.85,0.75,0.8,0.9
gen s2_pa11_rounded.txt  1,0.95,0.9,1,1
gen s3_pa12.txt          1,0.72,0.6,0.7,0.8
gen s4_pa12.txt          1,0.7,0.55,0.9,0.7
gen sphere.txt           1,1,1,1,1 1

# Ten irregular PA12 shapes for a mixture.
gen pa12_mix/pa12_01.txt 1,0.9,0.8,1,1
gen pa12_mix/pa12_02.txt 1,0.8,0.7,0.8,1
gen pa12_mix/pa12_03.txt 1,0.75,0.75,1,0.8
gen pa12_mix/pa12_04.txt 1,0.95,0.6,0.9,0.9
gen pa12_mix/pa12_05.txt 1,0.7,0.55,0.7,0.7
gen pa12_mix/pa12_06.txt 1,0.85,0.65,1.2,0.8
gen pa12_mix/pa12_07.txt 1,0.6,0.5,0.9,1.1
gen pa12_mix/pa12_08.txt 1,0.9,0.7,0.6,1
gen pa12_mix/pa12_09.txt 1,0.78,0.62,1,0.6
gen pa12_mix/pa12_10.txt 1,0.65,0.6,1.3,1.3

# The table: the union's volume, equivalent diameter, principal moments, aspect and elongation,
# the target's aspect and elongation, and the union's volume against the (scaled) target's.
echo "| template | a:b:c, e1, e2 | spheres | union volume [m^3] | d_eq [m] | I1, I2, I3 [m^5] (per unit density) | aspect S/L | elongation I/L | target aspect, elongation | union vs target volume |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for f in "$here"/*.txt "$here"/pa12_mix/*.txt; do
  awk -v name="${f#"$here"/}" '
    function clump() { return $(NF - 2) }
    function target() { return $(NF - 3) }
    /^# command:/ { for (i = 1; i <= NF; ++i) if ($i == "--superquadric") shape = $(i + 1) }
    /^# spheres:/ { n = $3; sub(",", "", n) }
    /^# volume / { v = clump(); dv = $(NF - 1) }
    /^# principal moment I1/ { i1 = clump() }
    /^# principal moment I2/ { i2 = clump() }
    /^# principal moment I3/ { i3 = clump() }
    /^# equivalent diameter/ { d = clump() }
    /^# elongation/ { e = clump(); te = target() }
    /^# aspect/ { a = clump(); ta = target() }
    END {
      split(shape, p, ",")
      printf "| `%s` | %s:%s:%s, %s, %s | %s | %s | %s | %s, %s, %s | %s | %s | %s, %s | %+.1f %% |\n",
             name, p[1], p[2], p[3], p[4], p[5], n, v, d, i1, i2, i3, a, e, ta, te, dv
    }' "$f"
done
