#!/usr/bin/env python3
"""The frozen-powder study (build.freeze_depth K) from its committed runs: results.csv, the table
of docs/build.md ("Frozen powder") on stdout, and docs/studies/freeze_depth.png.

    python3 cases/studies/freeze_depth_figure.py [cases/studies/results/freeze_depth]

Each run folder runs/K_<K>/ holds the run's layers.csv, summary.json and layer_times.csv (layer,
wall_seconds). The criterion is the folder's README.md: over layers 3 to 10, the mean of each
measure with K against the mean without freezing (K_none), within twice the combined standard
error, or 0.5 K for the two temperatures.
"""
import csv
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MEASURES = [  # (column, label, unit scale, unit, temperature?)
    ("deposited_packing", "deposited packing beside the part", 1, "", False),
    ("packing_over_part", "packing over the part", 1, "", False),
    ("layer_over_part", "layer over the part t_n", 1e6, "um", False),
    ("mean_temperature", "powder mean temperature", 1, "K", True),
    ("part_top_temperature", "part top temperature", 1, "K", True),
]
PLATEAU = range(3, 11)  # layers 3..10


def read_rows(path):
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def stats(values):
    n = len(values)
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    return mean, sd, sd / math.sqrt(n)


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "results", "freeze_depth")
    runs = {}
    for name in sorted(os.listdir(os.path.join(folder, "runs"))):
        k = name[2:]
        d = os.path.join(folder, "runs", name)
        runs[k] = {"layers": read_rows(os.path.join(d, "layers.csv")),
                   "times": read_rows(os.path.join(d, "layer_times.csv"))}
    order = sorted((k for k in runs if k != "none"), key=int) + (["none"] if "none" in runs else [])
    ref = runs["none"]

    def plateau(run, col):
        return [r[col] for r in run["layers"] if int(r["layer"]) in PLATEAU]

    rows = []
    for k in order:
        run = runs[k]
        wall = {int(r["layer"]): r["wall_seconds"] for r in run["times"]}
        row = {"freeze_depth": k, "total_wall_s": sum(wall.values()), "layer2_wall_s": wall[2],
               "layer10_wall_s": wall[10], "layer10_over_layer2": wall[10] / wall[2],
               "layer10_over_unfrozen": wall[10] / {int(r["layer"]): r["wall_seconds"]
                                                    for r in ref["times"]}[10],
               "frozen_at_layer10": run["layers"][-1]["frozen_particles"],
               "particles_at_layer10": run["layers"][-1]["particles"]}
        passes = True
        for col, _, scale, _, temp in MEASURES:
            m, _, se = stats(plateau(run, col))
            m0, _, se0 = stats(plateau(ref, col))
            diff = m - m0
            bound = 0.5 if temp else 2 * math.sqrt(se ** 2 + se0 ** 2)
            ok = abs(diff) <= bound
            passes = passes and ok
            row[col] = m * scale
            row[col + "_se"] = se * scale
            row[col + "_diff"] = diff * scale
            row[col + "_bound"] = bound * scale
            row[col + "_pass"] = int(ok)
        row["passes"] = int(passes) if k != "none" else ""
        rows.append(row)
    with open(os.path.join(folder, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)

    # The table of docs/build.md.
    head = "| K | " + " | ".join(lab + (f" [{u}]" if u else "") for _, lab, _, u, _ in MEASURES)
    print(head + " | layer 10 / layer 2 | layer 10 / unfrozen | whole build |")
    print("|" + "---|" * (len(MEASURES) + 4))
    for r in rows:
        cells = []
        for col, _, _, _, temp in MEASURES:
            fmt = "{:.2f}" if temp else ("{:.1f}" if col == "layer_over_part" else "{:.3f}")
            cell = (fmt + " ± " + fmt).format(r[col], r[col + "_se"])
            if r["freeze_depth"] != "none":
                cell += (" (" + ("+" if r[col + "_diff"] >= 0 else "") + fmt + ("" if r[col + "_pass"] else ", out") + ")").format(r[col + "_diff"])
            cells.append(cell)
        total = r["total_wall_s"]
        print(f"| {r['freeze_depth']} | " + " | ".join(cells) +
              f" | {r['layer10_over_layer2']:.2f} | {r['layer10_over_unfrozen']:.2f} | "
              f"{int(total // 60)} min {int(total % 60)} s |")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no matplotlib: results.csv only", file=sys.stderr)
        return
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    for k in order:
        run = runs[k]
        lay = [int(r["layer"]) for r in run["layers"]]
        style = dict(marker="o", ms=3, label=f"K = {k}" if k != "none" else "no freezing",
                     color="k" if k == "none" else None, lw=2 if k == "none" else 1)
        ax[0, 0].plot([int(r["layer"]) for r in run["times"]],
                      [r["wall_seconds"] for r in run["times"]], **style)
        ax[0, 1].plot(lay, [r["deposited_packing"] for r in run["layers"]], **style)
        ax[1, 0].plot(lay, [r["packing_over_part"] for r in run["layers"]], **style)
        ax[1, 1].plot(lay, [r["mean_temperature"] for r in run["layers"]], **style)
    ax[0, 0].set_ylabel("wall time of the layer [s] (one rank)")
    ax[0, 1].set_ylabel("deposited packing beside the part")
    ax[1, 0].set_ylabel("packing over the part")
    ax[1, 1].set_ylabel("powder mean temperature [K]")
    for a in ax.flat:
        a.set_xlabel("layer")
        a.grid(alpha=0.3)
    ax[0, 0].legend()
    fig.suptitle("Frozen powder under the top K layers: cases/multilayer_build, one rank each")
    fig.tight_layout()
    out = os.path.join(ROOT, "docs", "studies", "freeze_depth.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
