#!/usr/bin/env python3
"""The figure of docs/studies/thermal.md from the thermal study's results.csv files.

    /usr/bin/python3 cases/studies/thermal_figure.py OUT.png RESULTS.csv [RESULTS.csv ...]

Left: the mean packing density of the layer against alpha, one line per blade speed and E0*,
mean ± sample standard deviation over repeats. Right: the packing density along x, averaged over
alpha and repeats, per blade speed and E0*.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out, files = sys.argv[1], sys.argv[2:]
rows = [r for f in files for r in csv.DictReader(open(f)) if r["status"] == "ok"]
bins = [k for k in rows[0] if k.startswith("phi_")]
speed = lambda r: float(r["speed_mm_per_s"].strip("[]").split(",")[0]) * 1e3  # noqa: E731


def ms(v):
    m = sum(v) / len(v)
    return m, (math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0)


fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
for e in sorted({r["E0_Pa"] for r in rows}, key=float):
    for v in sorted({speed(r) for r in rows}):
        sel = [r for r in rows if r["E0_Pa"] == e and speed(r) == v]
        alphas = sorted({float(r["alpha"]) for r in sel})
        pts = [ms([float(r["packing_mean"]) for r in sel if float(r["alpha"]) == al]) for al in alphas]
        label = f"v = {v:.0f} mm/s, E0* = {float(e) / 1.68:.0e} Pa"
        a.errorbar(alphas, [p[0] for p in pts], yerr=[p[1] for p in pts], marker="o", capsize=3,
                   label=label)
        prof = [ms([float(r[k]) for r in sel]) for k in bins]
        x = [0.125 + 0.25 * i for i in range(len(bins))]
        b.errorbar(x, [p[0] for p in prof], yerr=[p[1] for p in prof], marker=".", capsize=2,
                   label=label)
a.set_xscale("log")
a.set_xlabel("softening parameter α")
a.set_ylabel("packing density of the layer (0-2 mm)")
a.legend(fontsize=8)
b.set_xlabel("x [mm]")
b.set_ylabel("packing density (0.25 mm bins)")
b.set_title("averaged over α and repeats", fontsize=9)
fig.suptitle("Thermal study, reduced size (0.5 mm wide, 2.5 mm of travel); mean ± std over repeats",
             fontsize=10)
fig.tight_layout()
fig.savefig(out, dpi=130)
