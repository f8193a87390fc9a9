"""Pictures of a layer analysis (written by pulvis next to the analysis files; rerun as
    python3 plot_layer.py ANALYSIS_DIR
with Python 3 and matplotlib, e.g. Debian's python3-matplotlib).

height_map.png: the surface height z_s - substrate [um] seen from above, with S_a and S_q.
q_field.png:    Q_k of each dual triangle at its centroid (red over-packed, blue under-packed).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

d = sys.argv[1] if len(sys.argv) > 1 else "."
summary = {}
sp = os.path.join(d, "analysis.json")
if os.path.exists(sp):
    with open(sp) as f:
        summary = json.load(f)

hm = os.path.join(d, "height_map.csv")
if os.path.exists(hm):
    with open(hm) as f:
        f.readline()
        f.readline()
        nx, ny, x0, y0, dx, dy, bottom = [float(v) for v in f.readline()[1:].split(",")]
        rows = [[(float(v) - bottom) * 1e6 for v in line.split(",")] for line in f if line.strip()]
    nx, ny = int(nx), int(ny)
    ext = [x0 * 1e3, (x0 + nx * dx) * 1e3, y0 * 1e3, (y0 + ny * dy) * 1e3]
    aspect = (ext[1] - ext[0]) / max(ext[3] - ext[2], 1e-12)
    fig, ax = plt.subplots(figsize=(min(14, 3 + 2.5 * aspect), 3.6))
    im = ax.imshow(rows, origin="lower", extent=ext, cmap="viridis", aspect="equal",
                   interpolation="nearest")
    fig.colorbar(im, ax=ax, label="height above substrate [µm]")
    s = summary.get("surface", {})
    title = "surface height"
    if "S_a_m" in s:
        title += f"   S_a = {s['S_a_m'] * 1e6:.2f} µm, S_q = {s['S_q_m'] * 1e6:.2f} µm"
    ax.set_title(title)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "height_map.png"), dpi=150)
    plt.close(fig)

qt = os.path.join(d, "q_triangles.csv")
if os.path.exists(qt):
    tris, q = [], []
    with open(qt) as f:
        for r in csv.DictReader(f):
            tris.append([(float(r[f"x{k}"]) * 1e3, float(r[f"y{k}"]) * 1e3) for k in (1, 2, 3)])
            q.append(float(r["q"]))
    if q:
        from matplotlib.collections import PolyCollection

        mean = sum(q) / len(q)
        std = (sum((v - mean) ** 2 for v in q) / len(q)) ** 0.5 or 1.0
        xs = [p[0] for t in tris for p in t]
        ys = [p[1] for t in tris for p in t]
        aspect = (max(xs) - min(xs)) / max(max(ys) - min(ys), 1e-12)
        fig, ax = plt.subplots(figsize=(min(14, 3 + 2.5 * aspect), 3.6))
        pc = PolyCollection(tris, array=q, cmap="coolwarm", edgecolors="none")
        pc.set_clim(-3 * std, 3 * std)  # +-3 standard deviations; the rare extremes saturate
        ax.add_collection(pc)
        ax.autoscale_view()
        fig.colorbar(pc, ax=ax, label="Q_k (red over-packed, blue under-packed)")
        st = summary.get("structure", {}).get("q", {})
        title = "local structural anisotropy Q_k"
        if "std" in st:
            title += f"   std {st['std']:.3g}, skewness {st['skewness']:.3g}"
        ax.set_title(title)
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
        fig.tight_layout()
        fig.savefig(os.path.join(d, "q_field.png"), dpi=150)
        plt.close(fig)
