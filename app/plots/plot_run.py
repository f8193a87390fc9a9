"""Plots of one Pulvis run (`pulvis plot OUTDIR` writes and runs this script).

Reads OUTDIR/series.csv and OUTDIR/summary.json and writes PNGs into OUTDIR/plots/:
temperatures.png (powder and substrate against time), heat.png (the heat routes, cumulative),
energy.png (kinetic, elastic and the change of gravitational energy), wall_forces.png (each wall's
force components), packing.png (the packing-density profile along x) and, for a build of many
layers, layers.png (each layer's band packing, particles in the domain and left, mean
temperature, against the layer, from layers.csv; over a part also the packing over and beside it,
the fused particles, the layer's depth over the part against t/phi and the part's top
temperature). Rerun by hand with
`python3 OUTDIR/plots/plot_run.py OUTDIR`. Needs matplotlib (Debian: python3-matplotlib).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out):
    with open(os.path.join(out, "series.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{out}/series.csv has no rows")
    cols = {k: [float(r[k]) for r in rows] for k in rows[0]}
    t = cols["time"]
    plots = os.path.join(out, "plots")
    os.makedirs(plots, exist_ok=True)
    summary = {}
    if os.path.exists(os.path.join(out, "summary.json")):
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    title = summary.get("title", os.path.basename(os.path.abspath(out)))
    if len(title) > 45:
        title = title[:42] + "..."
    written = []

    def save(fig, name):
        fig.tight_layout()
        fig.savefig(os.path.join(plots, name), dpi=150)
        plt.close(fig)
        written.append(name)

    walls = [k[:-3] for k in cols if k.endswith("_fx")]

    if "temperature_mean" in cols:
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(t, cols["temperature_mean"], label="powder, mean")
        ax.fill_between(t, cols["temperature_min"], cols["temperature_max"], alpha=0.25,
                        label="powder, min to max")
        if "substrate_temperature_mean" in cols:
            ax.plot(t, cols["substrate_temperature_mean"], label="substrate, mean")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("temperature [K]")
        ax.set_title(f"{title}: temperatures", fontsize=10)
        ax.legend()
        save(fig, "temperatures.png")

        substrate = [k for k in ("heat_into_substrate", "heat_heater", "heat_substrate_surface")
                     if k in cols]
        fig, axes = plt.subplots(1 + bool(substrate), 1, figsize=(7, 4 + 3 * bool(substrate)),
                                 squeeze=False)
        ax = axes[0, 0]
        for k in [f"heat_from_{w}" for w in walls] + ["heat_convection", "heat_radiation",
                                                      "heat_removed"]:
            if k in cols and any(v != 0 for v in cols[k]):
                label = ("carried out by removed particles (> 0 out)" if k == "heat_removed"
                         else k.replace("_", " "))
                ax.plot(t, cols[k], label=label)
        ax.plot(t, cols["thermal_energy"], "k--", label="change of the powder's thermal energy")
        ax.set_ylabel("cumulative heat [J]")
        ax.set_title(f"{title}: heat into the powder (> 0 in)", fontsize=10)
        ax.legend(fontsize=8)
        if substrate:
            ax = axes[1, 0]
            for k in substrate:
                ax.plot(t, cols[k], label=k.replace("_", " "))
            ax.set_ylabel("cumulative heat [J]")
            ax.set_title("heat into the substrate (> 0 in)", fontsize=10)
            ax.legend(fontsize=8)
        axes[-1, 0].set_xlabel("time [s]")
        save(fig, "heat.png")

    fig, ax = plt.subplots(figsize=(7, 4))
    for k, label in (("ke_translational", "kinetic, translational"),
                     ("ke_rotational", "kinetic, rotational"), ("pe_elastic", "elastic (contacts)")):
        if k in cols:
            ax.plot(t, [max(v, 1e-300) for v in cols[k]], label=label)
    ax.set_yscale("log")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("energy [J]")
    if "pe_gravitational" in cols:
        g0 = cols["pe_gravitational"][0]
        ax2 = ax.twinx()
        ax2.plot(t, [g - g0 for g in cols["pe_gravitational"]], "k:", label="gravitational change")
        ax2.set_ylabel("change of gravitational energy [J]")
        ax2.legend(loc="lower right", fontsize=8)
    ax.set_title(f"{title}: mechanical energy", fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    save(fig, "energy.png")

    if walls:
        fig, axes = plt.subplots(len(walls), 1, figsize=(7, 2.6 * len(walls)), sharex=True,
                                 squeeze=False)
        for ax, w in zip(axes[:, 0], walls):
            for c in ("fx", "fy", "fz"):
                ax.plot(t, cols[f"{w}_{c}"], label=c)
            ax.set_ylabel(f"force on {w} [N]")
            ax.legend(fontsize=8)
        axes[-1, 0].set_xlabel("time [s]")
        axes[0, 0].set_title(f"{title}: wall forces (exerted by the powder)", fontsize=10)
        save(fig, "wall_forces.png")

    packing = summary.get("packing")
    if packing and packing.get("x_m"):
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.plot([x * 1e3 for x in packing["x_m"]], packing["density"], "o-")
        ax.axhline(packing.get("mean", 0), color="k", ls="--",
                   label=f"mean {packing.get('mean', 0):.3f}")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("packing density [-]")
        ax.set_title(f"{title}: packing density of the final layer along x", fontsize=10)
        ax.legend()
        save(fig, "packing.png")

    if os.path.exists(os.path.join(out, "layers.csv")):
        with open(os.path.join(out, "layers.csv")) as f:
            layers = list(csv.DictReader(f))
        if layers:
            lc = {k: [float(r[k]) for r in layers] for k in layers[0]}
            n = [int(v) for v in lc["layer"]]
            heat = any(v > 0 for v in lc["mean_temperature"])
            part = "part_top" in lc
            rows = 2 + heat + part
            fig, axes = plt.subplots(rows, 1, figsize=(7, 2.8 * rows), sharex=True, squeeze=False)
            ax = axes[0, 0]
            ax.plot(n, lc["packing"], "o-", label="the layer's band" + (" (all)" if part else ""))
            if "deposited_packing" in lc:
                ax.plot(n, lc["deposited_packing"], "d-",
                        label="deposited (solid added per area / t)" + (", beside" if part else ""))
                ax.legend(fontsize=8)
            if part:
                ax.plot(n, lc["packing_over_part"], "s-", label="over the part")
                ax.plot(n, lc["packing_beside"], "^--", label="beside the part")
                ax.legend(fontsize=8)
            ax.set_ylabel("packing [-]")
            ax.set_title(f"{title}: layer by layer", fontsize=10)
            ax = axes[1, 0]
            ax.plot(n, lc["particles"], "o-", label="in the domain")
            ax.plot(n, lc["removed"], "s--", label="left it (cumulative)")
            if part:
                ax.plot(n, lc["fused_particles"], "^-", label="fused")
            ax.set_ylabel("particles")
            ax.legend(fontsize=8)
            k = 2
            if part:
                # The layer over the part against t/phi, t the platform step (band height).
                t = lc["band_top"][0] - lc["band_bottom"][0]
                ax = axes[k, 0]
                ax.plot(n, [v * 1e6 for v in lc["layer_over_part"]], "o-", label="t_n over the part")
                phi = lc["packing_over_part"][-1]
                if phi > 0:
                    ax.axhline(t / phi * 1e6, color="k", ls="--",
                               label=f"t / phi = {t * 1e6:.0f} / {phi:.3f} um (last layer's phi)")
                ax.axhline(t * 1e6, color="grey", ls=":", label=f"t = {t * 1e6:.0f} um")
                ax.set_ylabel("layer over the part [um]")
                ax.legend(fontsize=8)
                k += 1
            if heat:
                axes[k, 0].plot(n, lc["mean_temperature"], "o-", label="powder, mean")
                if part and any(v == v for v in lc["part_top_temperature"]):
                    axes[k, 0].plot(n, lc["part_top_temperature"], "s-", label="part's top")
                    axes[k, 0].legend(fontsize=8)
                axes[k, 0].set_ylabel("temperature [K]")
            axes[-1, 0].set_xlabel("layer")
            axes[-1, 0].set_xticks(n)
            save(fig, "layers.png")

    print("plots: " + ", ".join(written))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
