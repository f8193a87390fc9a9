#!/usr/bin/env python3
"""The full-size figure of docs/studies/thermal.md: packing density along the whole layer.

    /usr/bin/python3 cases/studies/thermal_full_figure.py OUT.png SWEEP_DIR

SWEEP_DIR is a `pulvis sweep cases/studies/thermal.yaml --size full` output folder. For each blade
speed (and E0*, alpha), the packing density of the layer in the scene's own bins along x
(`packing.density` of each finished run's summary.json, 0.25 mm bins over 0-5 mm), mean ± sample
standard deviation over the repeats that finished; the runs that did not are counted in the
legend.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out, sweep = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(os.path.join(sweep, "results.csv"))))


def ms(v):
    m = sum(v) / len(v)
    return m, (math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0)


groups = {}
for r in rows:
    key = (float(r["speed_mm_per_s"].strip("[]").split(",")[0]) * 1e3, float(r["E0_Pa"]),
           float(r["alpha"]))
    groups.setdefault(key, []).append(r)

fig, ax = plt.subplots(figsize=(8, 4))
for (v, e, al), sel in sorted(groups.items()):
    ok = [r for r in sel if r["status"] == "ok"]
    if not ok:
        continue
    prof = [json.load(open(os.path.join(sweep, "runs", r["run"], "summary.json")))["packing"]
            for r in ok]
    x = [1e3 * xi for xi in prof[0]["x_m"]]
    pts = [ms([p["density"][k] for p in prof]) for k in range(len(x))]
    ax.errorbar(x, [p[0] for p in pts], yerr=[p[1] for p in pts], marker=".", capsize=2,
                label=f"v = {v:.0f} mm/s, E0* = {e / 1.68:.0e} Pa, α = {al:g} "
                      f"({len(ok)} of {len(sel)} runs)")
ax.set_xlabel("x [mm]")
ax.set_ylabel("packing density of the 100 µm layer")
ax.set_ylim(bottom=0)
ax.legend(fontsize=8)
ax.set_title("Thermal study at full size (scene.yaml: 0.75 mm wide, 5.5 mm of travel); "
             "mean ± std over repeats", fontsize=9)
fig.tight_layout()
fig.savefig(out, dpi=130)
