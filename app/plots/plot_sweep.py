"""Plots of a sweep (written by `pulvis sweep` into its output folder; rerun as
    python3 plot_sweep.py OUT
with Python 3 and matplotlib, e.g. Debian's python3-matplotlib).

For every result column of results.csv, plots/<result>.png has one panel per swept parameter:
the result against that parameter, one line per combination of the other parameters, each point
the mean over the repeats with an error bar of one sample standard deviation (none for a single
repeat). Failed runs are left out and counted in the title.
"""
import csv
import json
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "."
study = json.load(open(os.path.join(out, "study.json")))
rows = list(csv.DictReader(open(os.path.join(out, "results.csv"))))
params = [p["name"] for p in study.get("parameters", [])]
values = {p["name"]: p["values"] for p in study.get("parameters", [])}
results = [r["name"] for r in study.get("results", [])]
os.makedirs(os.path.join(out, "plots"), exist_ok=True)


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def stats(v):
    m = sum(v) / len(v)
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return m, s


def sort_key(key):
    """Groups in the order of their values: numbers as numbers (100 before 1000)."""
    return tuple((0, number(k), "") if number(k) is not None else (1, 0.0, k) for k in key)


ok = [r for r in rows if r["status"] == "ok"]
bad = len(rows) - len(ok)
# A parameter held at one value gets no panel and no legend entry: the title names it.
swept = [p for p in params if len(values[p]) > 1] or params
fixed = [p for p in params if p not in swept]
for res in results:
    fig, axes = plt.subplots(1, len(swept), figsize=(4.2 * len(swept), 3.6), squeeze=False)
    for ax, p in zip(axes[0], swept):
        order = values[p]
        numeric = all(number(v) is not None for v in order)
        others = [q for q in swept if q != p]
        groups = {}
        for r in ok:
            y = number(r.get(res, ""))
            if y is None:
                continue
            key = tuple(r[q] for q in others)
            groups.setdefault(key, {}).setdefault(r[p], []).append(y)
        for key, by_value in sorted(groups.items(), key=lambda g: sort_key(g[0])):
            xs, ms, ss = [], [], []
            for i, v in enumerate(order):
                if v in by_value:
                    m, s = stats(by_value[v])
                    xs.append(number(v) if numeric else i)
                    ms.append(m)
                    ss.append(s)
            label = ", ".join(f"{q}={k}" for q, k in zip(others, key)) or None
            ax.errorbar(xs, ms, yerr=ss, marker="o", capsize=3, label=label)
        if not numeric:
            ax.set_xticks(range(len(order)))
            ax.set_xticklabels(order, rotation=30, ha="right")
        elif len(order) > 2 and min(number(v) for v in order) > 0 and \
                max(number(v) for v in order) / min(number(v) for v in order) >= 100:
            ax.set_xscale("log")
        ax.set_xlabel(p)
        ax.set_ylabel(res)
        if len(groups) > 1:
            ax.legend(fontsize=7)
    title = f"{study.get('title', '')}: {res} (mean ± std over {study.get('repeats', 1)} repeats)"
    if fixed:
        title += "; " + ", ".join(f"{p}={values[p][0]}" for p in fixed)
    if bad:
        title += f"; {bad} runs failed"
    fig.suptitle(textwrap.fill(title, int(12 * 4.2 * len(swept))), fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "plots", f"{res}.png"), dpi=130)
    plt.close(fig)
