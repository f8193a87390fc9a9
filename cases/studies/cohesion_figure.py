#!/usr/bin/env python3
"""The figure of docs/studies/cohesion.md from the cohesion study's results.csv.

    /usr/bin/python3 cases/studies/cohesion_figure.py OUT.png RESULTS.csv

Four panels against the Bond number of the median particle (as each run reports it): the
standard deviation and the skewness of Q_k, the roughness S_q, and the packing density of the
layer box; mean ± sample standard deviation over the repeats of each surface energy.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out, path = sys.argv[1], sys.argv[2]
rows = [r for r in csv.DictReader(open(path)) if r["status"] == "ok"]
groups = {}
for r in rows:
    groups.setdefault(r["surface_energy_J_per_m2"], []).append(r)


def ms(v):
    m = sum(v) / len(v)
    return m, (math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0)


panels = [("q_std", "std of Q_k", 1), ("q_skewness", "skewness of Q_k", 1),
          ("S_q_m", "roughness S_q [µm]", 1e6), ("packing_layer", "packing density of the layer", 1)]
fig, axes = plt.subplots(1, 4, figsize=(15, 3.6))
keys = sorted(groups, key=float)
bo = [ms([float(r["bond_number_median"] or 0) for r in groups[k]])[0] for k in keys]
for ax, (col, label, scale) in zip(axes, panels):
    # An empty layer has no Q_k (empty cells): those points are left out.
    have = [k for k in keys if all(r[col] != "" for r in groups[k])]
    pts = [ms([float(r[col]) * scale for r in groups[k]]) for k in have]
    ax.errorbar([bo[keys.index(k)] for k in have], [p[0] for p in pts], yerr=[p[1] for p in pts],
                marker="o", capsize=3)
    ax.axvline(10, color="0.7", ls="--", lw=1)
    ax.set_xlabel("Bond number of the median particle")
    ax.set_ylabel(label)
fig.suptitle("Cohesion study, reduced size (0.5 mm wide, 2.5 mm of travel); mean ± std over "
             "repeats; dashed: Bo = 10", fontsize=10)
fig.tight_layout()
fig.savefig(out, dpi=130)
