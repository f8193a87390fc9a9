#!/usr/bin/env python3
"""Compare finished runs of one scene: summary values and series.csv values at chosen times.

  compare_runs.py [--times T1,T2,...] REFERENCE RUN [RUN ...]

Prints a Markdown table, one row per run: wall time, steps, the final packing density (mean and
the RMS difference of its profile along x from the reference's), the particles left, the powder's
mean temperature rise and the heat the plate gave it, at the chosen times and at the end, each
with its relative difference from the reference. Standard library only.
"""
import argparse
import csv
import json
import math
import os
import sys


def load(run):
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(run, "series.csv")) as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    return summary, rows


def at(rows, t, key):
    """The value of `key` in the last row at or before time t."""
    best = None
    for r in rows:
        if r["time"] <= t + 1e-12:
            best = r[key]
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--times", default="0.05,0.1,0.15", help="series times [s], comma-separated")
    ap.add_argument("runs", nargs="+", help="run folders; the first is the reference")
    a = ap.parse_args()
    times = [float(t) for t in a.times.split(",") if t]
    data = [(run, *load(run)) for run in a.runs]
    ref_s, ref_rows = data[0][1], data[0][2]
    t0 = ref_rows[0]["temperature_mean"]

    def rel(v, r):
        return float("nan") if r == 0 else (v - r) / abs(r)

    head = ["run", "wall [s]", "steps", "packing", "profile RMS", "particles"]
    for t in times + ["end"]:
        head += [f"dT({t})", f"Q({t}) [J]"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for run, s, rows in data:
        prof, ref_prof = s["packing"]["density"], ref_s["packing"]["density"]
        rms = math.sqrt(sum((p - q) ** 2 for p, q in zip(prof, ref_prof)) / len(prof))
        cells = [os.path.basename(run.rstrip("/")), f"{s['wall_time_s']:.0f}", str(s["steps"]),
                 f"{s['packing']['mean']:.4f} ({rel(s['packing']['mean'], ref_s['packing']['mean']):+.1%})",
                 f"{rms:.4f}",
                 f"{s['particles_final']} ({rel(s['particles_final'], ref_s['particles_final']):+.1%})"]
        for t in times + ["end"]:
            tt = rows[-1]["time"] if t == "end" else t
            rt = ref_rows[-1]["time"] if t == "end" else t
            dt, dr = at(rows, tt, "temperature_mean") - t0, at(ref_rows, rt, "temperature_mean") - t0
            q, qr = at(rows, tt, "heat_from_plate"), at(ref_rows, rt, "heat_from_plate")
            cells += [f"{dt:.4f} ({rel(dt, dr):+.1%})", f"{q:.4g} ({rel(q, qr):+.1%})"]
        print("| " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
