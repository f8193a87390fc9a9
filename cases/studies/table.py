#!/usr/bin/env python3
"""Markdown table of a sweep's results.csv: one row per combination of the swept parameters,
each chosen result as mean ± sample standard deviation over the repeats that ended ok, and the
number of those repeats.

    python3 cases/studies/table.py OUT/results.csv [column ...] [--scale=column=factor ...]

Without columns, every result column is shown. --scale multiplies a column (e.g. S_q_m=1e6 for
micrometres; the header gets the factor).
"""
import csv
import json
import math
import os
import sys

args = [a for a in sys.argv[1:] if not a.startswith("--scale")]
scales = {}
for a in sys.argv[1:]:
    if a.startswith("--scale"):
        k, v = a.split("=", 1)[1].split("=") if a.startswith("--scale=") else (None, None)
        scales[k] = float(v)
path, wanted = args[0], args[1:]
study = json.load(open(os.path.join(os.path.dirname(path), "study.json")))
params = [p["name"] for p in study["parameters"]]
results = [r["name"] for r in study.get("results", [])]
cols = wanted or results
rows = list(csv.DictReader(open(path)))
groups = {}
for r in rows:
    groups.setdefault(tuple(r[p] for p in params), []).append(r)


def cell(values, scale):
    v = [float(x) * scale for x in values if x not in ("", None)]
    if not v:
        return "–"
    m = sum(v) / len(v)
    if len(v) == 1:
        return f"{m:.4g}"
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return f"{m:.4g} ± {s:.2g}"


head = params + [c + (f" ×{scales[c]:g}" if c in scales else "") for c in cols] + ["runs ok"]
print("| " + " | ".join(head) + " |")
print("|" + "---|" * len(head))
for key, rs in groups.items():
    ok = [r for r in rs if r["status"] == "ok"]
    line = list(key) + [cell([r[c] for r in ok], scales.get(c, 1.0)) for c in cols]
    line.append(f"{len(ok)}/{len(rs)}")
    print("| " + " | ".join(line) + " |")
