#!/usr/bin/env python3
"""Error against run time of the coupled DEM-FEM model (Pulvis), as a study anyone can rerun.

    python3 tests/accuracy/run_accuracy.py --pulvis ./build/pulvis            # full study
    python3 tests/accuracy/run_accuracy.py --pulvis ./build/pulvis --quick    # smoke check (~1 min)

It runs tests/accuracy/scene.yaml once with the finest settings (the reference), then sweeps one
setting at a time away from the reference (macro step, DEM time step, FEM mesh, particle seed for
the noise level), reads each run's series.csv and compares, at fixed times, the mean powder
temperature rise dT = T_mean - T_mean(0) and the heat the plate gave the powder
(heat_from_<coupling wall>) with the reference's:

    error_dT(t) = |dT(t) - dT_ref(t)| / |dT_ref(t)|,   error_Q(t) = |Q(t) - Q_ref(t)| / |Q_ref(t)|

The cost of a run is the CPU time (user + sys) of the pulvis process, not wall time; runs are
made one after another. Results: OUT/results.csv (one row per run and time), OUT/summary.csv (one
row per run, maxima over the times), OUT/table.md (markdown tables for docs/accuracy.md), a
log-log plot of error against CPU time (docs/accuracy.png for the full study, OUT/accuracy.png
with --quick or when --plot is given) and OUT/runs/<run>/ (each run's output).

Two families of runs share the sweeps:
  coupled  the scene as written (E*(T) softening, alpha = 2): the particles' temperatures act on
           their mechanics, so any change of a setting (even the macro step) changes the
           trajectories, and the chaotic granular flow turns that into a different packing: the
           errors hold trajectory noise, whose size the seed runs show;
  frozen   the same scene with heat.softening.alpha = 1 (E* independent of temperature): the
           mechanics are then bitwise the same for every macro step and mesh, and those sweeps
           measure the numerical error of the coupling alone.

The sweeps are data (SWEEPS below): adding a sweep over another --set key is one line. A sweep
whose settings the binary refuses (`pulvis check` exits 2, e.g. coupling.scheme before the
implicit scheme exists) is skipped with a note.

Standard library only; the plot needs matplotlib (on Debian: python3-matplotlib, for
/usr/bin/python3). Without matplotlib the tables and CSVs are still written.
"""

import argparse
import csv
import hashlib
import json
import math
import os
import re
import resource
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# ---------------------------------------------------------------------------------------------
# The study, as data.
# ---------------------------------------------------------------------------------------------

# Pseudo-key: a multiple of the automatic DEM step (pulvis check's chosen step for the run's other
# settings); the script turns it into time.step = factor * automatic step.
DT = "time.step*auto"

# Times [s] at which the runs are compared (settle ends at 0.03 s, spreading at 0.046 s, then
# rest). They are multiples of every macro step in the sweeps, so every run has a series row there
# (rows are written at macro-step ends); END is a little past the last one.
TIMES = [0.03, 0.06, 0.09, 0.12]
END = 0.1205
# output.interval of every run: a series row at every macro-step end (the rows of a run with a
# short macro step are otherwise ~1 ms apart, and interpolating between them costs ~4e-4 at the
# settle/spread transition, more than the macro-step error itself).
ROWS = 1e-5

# Families: --set overrides applied to every run of the family; deterministic: the mechanics do
# not depend on the heat, so a sweep that leaves the mechanics alone (macro step, mesh) measures a
# numerical error free of trajectory noise.
FAMILIES = {
    "coupled": dict(sets={}, deterministic=False),      # the scene as written: alpha = 2
    "frozen": dict(sets={"heat.softening.alpha": 1}, deterministic=True),  # E* independent of T
}

# The reference: the finest settings of every sweep.
REFERENCE = {
    DT: 0.25,                                # a quarter of the automatic DEM step
    "coupling.macro_step": 2e-4,             # s (537 DEM steps of the reference step)
    "substrate.mesh.cells": [20, 3, 5],      # 100 um cells (finer: see the mesh sweep)
    "particles.0.seed": 1,
}

# One-factor-at-a-time sweeps away from REFERENCE. Keys: family, name (the parameter, used to
# group the recommendation), key (a --set key or DT), values, optional seeds (the sweep is repeated
# with particles.0.seed = s and compared with the reference of that seed), optional extra (more
# --set overrides, e.g. a scheme), optional base (overrides of the reference for this sweep: its
# values are compared with the run at REFERENCE + base, e.g. a fine mesh at a longer macro step),
# optional noise (True: the seed runs that give the noise level),
# optional mechanics (True: the setting changes the particle trajectories in any family, so its
# errors are judged against the noise level).
# Values go from fine to coarse (the recommendation takes the coarsest one within the tolerance);
# an entry with finer=True holds values finer than the reference, which measure the reference's
# own error (the 40 x 6 x 10 mesh). A FEM step of this binary costs ~10 ms on the 20 x 3 x 5
# mesh, but ~1.1 s on 40 x 6 x 10 at a 2e-4 s step (744 s for that run) and ~0.2 s at 1e-3 s (the
# linear solver on the mass-dominated matrix; see docs/accuracy.md), so the fine mesh is run at a
# 1e-3 s macro step and compared with the 20 x 3 x 5 run at 1e-3 s.
SWEEPS = [
    dict(family="coupled", name="macro step", key="coupling.macro_step", values=[1e-3, 1e-2, 3e-2]),
    dict(family="coupled", name="DEM step", key=DT, values=[0.5, 1, 2, 2.9], seeds=[1, 2],
         mechanics=True),
    dict(family="coupled", name="FEM mesh", key="substrate.mesh.cells", values=[[10, 2, 3], [5, 1, 2]]),
    dict(family="coupled", name="seed", key="particles.0.seed", values=[2, 3], noise=True),
    dict(family="frozen", name="macro step", key="coupling.macro_step", values=[1e-3, 1e-2, 3e-2]),
    dict(family="frozen", name="FEM mesh", key="substrate.mesh.cells", values=[[10, 2, 3], [5, 1, 2]]),
    dict(family="frozen", name="FEM mesh", key="substrate.mesh.cells", values=[[40, 6, 10]],
         base={"coupling.macro_step": 1e-3}, finer=True),
    # lumped heat-capacity matrix: 4x cheaper FEM steps on fine meshes at short steps
    dict(family="frozen", name="FEM mass", key="substrate.lumped_mass", values=[True]),
    dict(family="frozen", name="seed", key="particles.0.seed", values=[2], noise=True),
    # The implicit coupling (coupling.scheme: implicit), skipped while the binary refuses the key.
    # Measured against the explicit reference of the family (both converge to the same solution).
    dict(family="frozen", name="macro step, implicit", key="coupling.macro_step",
         values=[2e-4, 1e-3, 1e-2, 3e-2], extra={"coupling.scheme": "implicit"}),
    dict(family="coupled", name="macro step, implicit", key="coupling.macro_step",
         values=[1e-3, 1e-2, 3e-2], extra={"coupling.scheme": "implicit"}),
    # e.g. a top refinement of the base mesh (costly with this binary: ~40 ms per FEM step):
    # dict(family="frozen", name="FEM mesh", key="substrate.mesh.top_refinement",
    #      values=["{levels: 1, depth: 1.0e-4}"]),
]

# Parameters for which a setting is recommended (sweep names; the family with deterministic
# mechanics is preferred where it has the sweep, since it measures the numerical error alone).
RECOMMEND = ["macro step", "DEM step", "FEM mesh", "FEM mass"]
RECOMMEND_FAMILY_ORDER = ["frozen", "coupled"]

# --quick: a smoke check of the whole pipeline in about a minute of CPU time.
QUICK = dict(
    TIMES=[0.01, 0.02, 0.03], END=0.0305,
    REFERENCE={DT: 1.0, "coupling.macro_step": 1e-3, "substrate.mesh.cells": [20, 3, 5],
               "particles.0.seed": 1},
    SWEEPS=[
        dict(family="coupled", name="macro step", key="coupling.macro_step", values=[1e-2]),
        dict(family="coupled", name="DEM step", key=DT, values=[2], mechanics=True),
        dict(family="coupled", name="FEM mesh", key="substrate.mesh.cells", values=[[10, 2, 3]]),
        dict(family="coupled", name="seed", key="particles.0.seed", values=[2], noise=True),
        dict(family="frozen", name="macro step", key="coupling.macro_step", values=[1e-2]),
        dict(family="frozen", name="macro step, implicit", key="coupling.macro_step",
             values=[1e-2], extra={"coupling.scheme": "implicit"}),
    ],
)

# ---------------------------------------------------------------------------------------------


def log(msg):
    print(msg, flush=True)


def yaml_value(v):
    """A Python value as the YAML text of a --set."""
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(yaml_value(x) for x in v) + "]"
    return repr(v)


def show_value(key, v):
    if isinstance(v, bool):
        return ("" if v else "no ") + key.split(".")[-1].replace("_", " ")
    if key == DT:
        return "%g x auto" % v
    if isinstance(v, (list, tuple)):
        return "x".join(str(x) for x in v)
    return "%g" % v if isinstance(v, float) else str(v)


def key_label(key):
    return "time.step" if key == DT else key


class Pulvis:
    def __init__(self, binary, scene, extra_sets):
        self.binary = binary
        self.scene = scene
        self.extra_sets = extra_sets     # list of "key=value" from --set
        self._auto = {}

    def set_args(self, settings, auto_step=None):
        args = []
        for k, v in settings.items():
            if k == DT:
                if auto_step is None:
                    continue
                args += ["--set", "time.step=%r" % (v * auto_step)]
            else:
                args += ["--set", "%s=%s" % (k, yaml_value(v))]
        for s in self.extra_sets:
            args += ["--set", s]
        return args

    def check(self, settings):
        """(rc, json or None, message) of `pulvis check` for the settings without a time step."""
        cmd = [self.binary, "check", self.scene, "--json"] + self.set_args(settings)
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            return p.returncode, None, (p.stderr or p.stdout).strip()
        return 0, json.loads(p.stdout), ""

    def auto_step(self, settings):
        base = {k: v for k, v in settings.items() if k != DT}
        key = json.dumps(base, sort_keys=True)
        if key not in self._auto:
            rc, info, msg = self.check(base)
            if rc != 0:
                raise RuntimeError("pulvis check failed (%d): %s" % (rc, msg))
            self._auto[key] = info["time_step"]["chosen_step_s"]
        return self._auto[key]

    def run(self, settings, out_dir):
        """Runs the scene; returns a dict with cpu_s, wall_s, rc, dt."""
        dt = self.auto_step(settings) * settings[DT] if DT in settings else None
        auto = self.auto_step(settings) if DT in settings else None
        cmd = ([self.binary, "run", self.scene, "--out", out_dir, "--no-vtk", "--quiet"]
               + self.set_args(settings, auto))
        env = dict(os.environ)
        env.setdefault("OMP_NUM_THREADS", "1")
        env.setdefault("DEAL_II_NUM_THREADS", "1")
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.time()
        os.makedirs(out_dir, exist_ok=True)
        with open(os.path.join(out_dir, "pulvis.log"), "w") as logf:
            logf.write(" ".join(cmd) + "\n")
            logf.flush()
            p = subprocess.run(cmd, stdout=logf, stderr=subprocess.STDOUT, env=env)
        wall = time.time() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        return dict(rc=p.returncode, cpu_s=cpu, wall_s=wall, dt=dt, cmd=cmd)


def coupling_wall(scene):
    """The name of the DEM wall named in the scene's coupling section (no YAML library needed)."""
    inside = False
    for line in open(scene):
        if re.match(r"^coupling\s*:", line):
            inside = True
            m = re.search(r"\bwall\s*:\s*([\w.-]+)", line)
            if m:
                return m.group(1)
            continue
        if inside:
            if line.strip() and not line[0].isspace() and not line.lstrip().startswith("#"):
                break
            m = re.match(r"^\s+wall\s*:\s*([\w.-]+)", line)
            if m:
                return m.group(1)
    return "plate"


def read_series(path, wall):
    """time, mean temperature, heat from the wall, coupled imbalance; series.csv has rows at
    macro-step ends only, so the final state in summary.json (at the end time) is appended."""
    rows = list(csv.DictReader(open(path)))
    col = "heat_from_" + wall
    if rows and col not in rows[0]:
        raise RuntimeError("%s has no column %s (columns: %s)" % (path, col, ", ".join(rows[0])))
    s = dict(t=[], T=[], Q=[], imb=[])
    for r in rows:
        s["t"].append(float(r["time"]))
        s["T"].append(float(r["temperature_mean"]))
        s["Q"].append(float(r[col]))
        s["imb"].append(float(r.get("coupled_energy_imbalance") or 0.0))
    try:
        summ = json.load(open(os.path.join(os.path.dirname(path), "summary.json")))
        t_end = float(summ["simulated_time"])
        heat = summ["heat"]
        if t_end > s["t"][-1]:
            s["t"].append(t_end)
            s["T"].append(float(heat["temperature_mean_K"]))
            s["Q"].append(float(heat["heat_into_powder_J"][wall]))
    except (OSError, ValueError, KeyError, TypeError):
        pass
    return s


def interp(ts, ys, t):
    """Linear interpolation; NaN outside the series."""
    if not ts or t < ts[0] or t > ts[-1]:
        return float("nan")
    lo, hi = 0, len(ts) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if ts[mid] <= t:
            lo = mid
        else:
            hi = mid
    if ts[hi] == ts[lo]:
        return ys[lo]
    w = (t - ts[lo]) / (ts[hi] - ts[lo])
    return ys[lo] + w * (ys[hi] - ys[lo])


def observables(series, times):
    T0 = series["T"][0]
    return ([interp(series["t"], series["T"], t) - T0 for t in times],
            [interp(series["t"], series["Q"], t) for t in times])


def rel(a, b):
    if math.isnan(a) or math.isnan(b) or b == 0:
        return float("nan")
    return abs(a - b) / abs(b)


def nanmax(xs):
    xs = [x for x in xs if not math.isnan(x)]
    return max(xs) if xs else float("nan")


def fmt_err(e):
    if e is None or (isinstance(e, float) and math.isnan(e)):
        return "n/a"
    if e == 0:
        return "0"
    return "%.1e" % e


def id_value(v):
    """A value as it appears in a run's folder name (kept stable: --resume finds runs by it)."""
    if isinstance(v, (list, tuple)):
        return "x".join(str(x) for x in v)
    return "%g" % v if isinstance(v, float) else str(v)


def settings_id(family, settings):
    h = hashlib.sha1(json.dumps([family, settings], sort_keys=True).encode()).hexdigest()[:8]
    diff = []
    for k, v in sorted(settings.items()):
        if REF.get(k) != v and k not in FAMILIES[family]["sets"]:
            short = k.split(".")[-1].replace("*auto", "")
            diff.append("%s=%s" % (short, id_value(v)))
    diff += ["%s=default" % k.split(".")[-1].replace("*auto", "") for k in sorted(REF)
             if k not in settings]
    name = family + ("_" + "_".join(diff) if diff else "_reference")
    name = re.sub(r"[^A-Za-z0-9_.=-]+", "-", name)
    return name[:80] + "_" + h


REF = {}


def main():
    global TIMES, END, REFERENCE, SWEEPS, REF
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    default_bin = os.environ.get("PULVIS") or os.path.join(ROOT, "build", "pulvis")
    ap.add_argument("--pulvis", default=default_bin,
                    help="the pulvis binary (default: $PULVIS or <repo>/build/pulvis)")
    ap.add_argument("--scene", default=os.path.join(HERE, "scene.yaml"))
    ap.add_argument("--out", default=os.path.join("out", "accuracy"), help="output folder")
    ap.add_argument("--quick", action="store_true", help="few points, short runs: a smoke check")
    ap.add_argument("--resume", action="store_true",
                    help="reuse finished runs found in OUT/runs (same settings, same binary path)")
    ap.add_argument("--no-run", action="store_true",
                    help="only rebuild tables and plot from the runs in OUT/runs")
    ap.add_argument("--family", action="append", choices=sorted(FAMILIES),
                    help="run only this family (repeatable)")
    ap.add_argument("--set", dest="extra_sets", action="append", default=[],
                    metavar="KEY=VALUE", help="an override for every run (repeatable)")
    ap.add_argument("--tolerance", type=float, default=0.01,
                    help="error target of the recommendation (default 0.01)")
    ap.add_argument("--plot", default=None,
                    help="plot file (default docs/accuracy.png; OUT/accuracy.png with --quick)")
    ap.add_argument("--dry-run", action="store_true", help="list the runs and exit")
    args = ap.parse_args()

    if args.quick:
        TIMES, END, REFERENCE, SWEEPS = QUICK["TIMES"], QUICK["END"], QUICK["REFERENCE"], QUICK["SWEEPS"]
    REF = dict(REFERENCE)
    out = os.path.abspath(args.out)
    plot_path = args.plot or (os.path.join(out, "accuracy.png") if args.quick
                              else os.path.join(ROOT, "docs", "accuracy.png"))
    binary = os.path.abspath(args.pulvis)
    if not os.path.exists(binary) and not args.no_run:
        sys.exit("error: no pulvis binary at %s (give --pulvis PATH)" % binary)
    scene = os.path.abspath(args.scene)
    wall = coupling_wall(scene)
    families = args.family or list(FAMILIES)
    pv = Pulvis(binary, scene, args.extra_sets)

    # The list of runs: (label, family, settings, reference settings) for each comparison.
    runs = {}          # id -> dict(family, settings)
    comparisons = []   # dict(family, sweep, key, value, seed, id, ref_id, noise)
    skipped = []

    def add_run(family, settings):
        s = dict(settings)
        s.update(FAMILIES[family]["sets"])
        rid = settings_id(family, s)
        runs.setdefault(rid, dict(family=family, settings=s))
        return rid

    def supported(settings):
        if args.no_run and not os.path.exists(binary):
            return True, ""
        rc, _, msg = pv.check({k: v for k, v in settings.items() if k != DT})
        return rc == 0, msg

    for family in families:
        ref_id = add_run(family, REFERENCE)
        comparisons.append(dict(family=family, sweep="reference", key="", value="", seed=1,
                                id=ref_id, ref_id=ref_id, noise=False, mechanics=False, rank=0))
    for sw in SWEEPS:
        if sw["family"] not in families:
            continue
        probe = dict(REFERENCE, **sw.get("base", {}), **sw.get("extra", {}))
        probe[sw["key"]] = sw["values"][0]
        ok, msg = supported(dict(probe, **FAMILIES[sw["family"]]["sets"]))
        if not ok:
            log("skipped sweep %s / %s: the binary refuses its settings (%s)"
                % (sw["family"], sw["name"], msg.splitlines()[-1] if msg else "?"))
            skipped.append(sw)
            continue
        for seed in sw.get("seeds", [REFERENCE.get("particles.0.seed", 1)]):
            ref_settings = dict(REFERENCE, **sw.get("base", {}))
            ref_settings["particles.0.seed"] = seed
            rref = add_run(sw["family"], ref_settings)
            for i, v in enumerate(sw["values"]):
                s = dict(ref_settings)
                s.update(sw.get("extra", {}))
                s[sw["key"]] = v
                rid = add_run(sw["family"], s)
                comparisons.append(dict(family=sw["family"], sweep=sw["name"], key=sw["key"],
                                        value=v, seed=seed, id=rid, ref_id=rref,
                                        noise=sw.get("noise", False),
                                        mechanics=sw.get("mechanics", False),
                                        base=sw.get("base", {}),
                                        rank=-(i + 1) if sw.get("finer") else i + 1))

    log("Pulvis accuracy study: %s" % scene)
    log("binary %s, coupling wall '%s', times %s s, end %g s, %d runs%s"
        % (binary, wall, ", ".join("%g" % t for t in TIMES), END, len(runs),
           " (quick)" if args.quick else ""))
    if args.dry_run:
        for rid, r in runs.items():
            log("  %s: %s" % (rid, " ".join(pv.set_args(r["settings"], 1.0))))
        return 0

    # Run (reference first, then in the order of the sweeps), one at a time.
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    results = {}
    total_cpu = 0.0
    study_t0 = time.time()
    order = list(runs)
    for i, rid in enumerate(order):
        r = runs[rid]
        d = os.path.join(out, "runs", rid)
        info_path = os.path.join(d, "run_info.json")
        settings = dict(r["settings"], **{"time.end": END, "output.interval": ROWS})
        if (args.resume or args.no_run) and os.path.exists(info_path):
            info = json.load(open(info_path))
            if info.get("settings") == json.loads(json.dumps(settings)) and info.get("rc") == 0:
                results[rid] = info
                log("[%d/%d] %s: reused (cpu %.1f s)" % (i + 1, len(order), rid, info["cpu_s"]))
                continue
        if args.no_run:
            log("[%d/%d] %s: missing (--no-run)" % (i + 1, len(order), rid))
            continue
        log("[%d/%d] %s ..." % (i + 1, len(order), rid))
        res = pv.run(settings, d)
        total_cpu += res["cpu_s"]
        info = dict(family=r["family"], settings=settings, rc=res["rc"], cpu_s=res["cpu_s"],
                    wall_s=res["wall_s"], dt=res["dt"], binary=binary,
                    command=" ".join(res["cmd"]))
        try:
            summ = json.load(open(os.path.join(d, "summary.json")))
            info["steps"] = summ.get("steps")
            info["status"] = summ.get("status")
            info["dt"] = summ.get("time_step", {}).get("chosen_s", info["dt"])
        except (OSError, ValueError):
            pass
        json.dump(info, open(info_path, "w"), indent=1)
        if res["rc"] != 0:
            log("    FAILED (exit %d), see %s" % (res["rc"], os.path.join(d, "pulvis.log")))
            continue
        results[rid] = info
        log("    cpu %.1f s (wall %.1f s), dt %.3g s; study so far: cpu %.0f s, wall %.0f s"
            % (res["cpu_s"], res["wall_s"], info["dt"] or 0, total_cpu, time.time() - study_t0))

    # Observables and errors.
    obs = {}
    for rid, info in results.items():
        try:
            s = read_series(os.path.join(out, "runs", rid, "series.csv"), wall)
        except (OSError, RuntimeError) as e:
            log("cannot read %s: %s" % (rid, e))
            continue
        dT, Q = observables(s, TIMES)
        obs[rid] = dict(dT=dT, Q=Q, imb=max(s["imb"]) if s["imb"] else float("nan"))

    rows = []
    for c in comparisons:
        if c["id"] not in obs or c["ref_id"] not in obs:
            continue
        a, b = obs[c["id"]], obs[c["ref_id"]]
        info = results[c["id"]]
        eT = [rel(x, y) for x, y in zip(a["dT"], b["dT"])]
        eQ = [rel(x, y) for x, y in zip(a["Q"], b["Q"])]
        macro = info["settings"].get("coupling.macro_step")
        rows.append(dict(c, cpu_s=info["cpu_s"], wall_s=info["wall_s"], dt=info.get("dt"),
                         steps=info.get("steps"),
                         macro_dem_steps=(round(macro / info["dt"]) if macro and info.get("dt")
                                          else None),
                         eT=eT, eQ=eQ, eT_max=nanmax(eT), eQ_max=nanmax(eQ),
                         err_max=nanmax(eT + eQ), dT=a["dT"], Q=a["Q"], imb=a["imb"]))

    # Noise level per family: the largest error of the seed runs against the reference.
    noise = {}
    for f in families:
        n = [r for r in rows if r["family"] == f and r["noise"]]
        if n:
            noise[f] = dict(eT=nanmax([r["eT_max"] for r in n]),
                            eQ=nanmax([r["eQ_max"] for r in n]),
                            err=nanmax([r["err_max"] for r in n]))

    # Spread of a family whose trajectories differ from run to run: the relative standard deviation
    # of dT and Q over all its seed-1 runs (reference and sweeps: each is another realisation).
    spread = {}
    for f in families:
        if FAMILIES[f]["deterministic"]:
            continue
        rs = [r for r in rows if r["family"] == f and r["seed"] == 1 and not r["noise"]
              and r["key"] != "combined"]
        if len(rs) >= 3:
            def rstd(vals):
                m = sum(vals) / len(vals)
                return math.sqrt(sum((v - m) ** 2 for v in vals) / (len(vals) - 1)) / abs(m)
            spread[f] = dict(n=len(rs), dT=[rstd([r["dT"][k] for r in rs]) for k in range(len(TIMES))],
                             Q=[rstd([r["Q"][k] for r in rs]) for k in range(len(TIMES))])

    # Recommendation: per parameter, the coarsest value within the tolerance, in the first family
    # of RECOMMEND_FAMILY_ORDER that has the sweep; for a sweep whose errors hold trajectory noise,
    # the tolerance is raised to the family's noise level (and the basis says so).
    recommend = {}
    cheapest = {}
    for name in RECOMMEND:
        for f in RECOMMEND_FAMILY_ORDER:
            cand = [r for r in rows if r["family"] == f and r["sweep"] == name and r["seed"] == 1]
            if not cand:
                continue
            ref_row = next(r for r in rows if r["family"] == f and r["sweep"] == "reference")
            key = cand[0]["key"]
            cand.append(dict(ref_row, key=key, value=REFERENCE.get(key), err_max=0.0, rank=0))
            # a value's error: the largest over its seeds
            worst = {}
            for r in rows:
                if r["family"] == f and r["sweep"] == name:
                    k = json.dumps(r["value"])
                    worst[k] = max(worst.get(k, 0.0), r["err_max"])
            for r in cand:
                r["_worst"] = worst.get(json.dumps(r["value"]), r["err_max"])
            cheap = max(cand, key=lambda r: r["rank"])
            cheapest[key] = cheap["value"]
            noisy = not FAMILIES[f]["deterministic"] or any(r.get("mechanics") for r in cand)
            tol = args.tolerance
            basis = "within %g %%" % (100 * args.tolerance)
            # The noise level: the largest error of the other-seed runs, or (where the family has
            # a spread) 2 sqrt(2) sigma, the 95 % bound of the difference of two realisations.
            level = noise[f]["err"] if f in noise else 0.0
            if f in spread:
                level = max(level, 2 * math.sqrt(2) * max(spread[f]["dT"] + spread[f]["Q"]))
            if noisy and level > tol:
                tol = level
                basis = ("within the trajectory noise (%.1f %%) of family %s, not resolvable below"
                         % (100 * tol, f))
            ok = [r for r in cand if r["_worst"] <= tol]
            if not ok:
                ok = [dict(ref_row, key=key, value=REFERENCE.get(key), _worst=0.0, rank=0)]
                basis = "none within tolerance: the reference value"
            best = max(ok, key=lambda r: r["rank"])
            recommend[key] = dict(value=best["value"], family=f, basis=basis, name=name,
                                  err=best["_worst"], cpu=best["cpu_s"])
            break

    # Combined runs: the recommended settings, the cheapest settings, the scene's defaults.
    combos = []
    if recommend:
        rec = dict(REFERENCE)
        rec.update({k: v["value"] for k, v in recommend.items() if v["value"] is not None})
        chp = dict(REFERENCE)
        chp.update({k: v for k, v in cheapest.items() if v is not None})
        # The scene's defaults (automatic step, its mesh) with a 1e-3 s macro step (~ the default
        # of 1000 DEM steps, which would put the series rows between the comparison times).
        dflt = {"particles.0.seed": 1, "coupling.macro_step": 1e-3}
        for label, s in (("recommended", rec), ("cheapest", chp), ("defaults", dflt)):
            for f in families:
                rid = add_run(f, s)
                combos.append((label, f, rid))
        for label, f, rid in combos:
            d = os.path.join(out, "runs", rid)
            info_path = os.path.join(d, "run_info.json")
            settings = dict(runs[rid]["settings"], **{"time.end": END, "output.interval": ROWS})
            info = None
            if os.path.exists(info_path):
                old = json.load(open(info_path))
                if (old.get("settings") == json.loads(json.dumps(settings)) and old.get("rc") == 0
                        and (args.resume or args.no_run or rid in results)):
                    info = old
            if info is None and rid in results:
                info = results[rid]
            if info is None and not args.no_run:
                log("[%s, %s] %s ..." % (label, f, rid))
                res = pv.run(settings, d)
                total_cpu += res["cpu_s"]
                info = dict(family=f, settings=settings, rc=res["rc"], cpu_s=res["cpu_s"],
                            wall_s=res["wall_s"], dt=res["dt"], binary=binary,
                            command=" ".join(res["cmd"]))
                try:
                    summ = json.load(open(os.path.join(d, "summary.json")))
                    info["steps"] = summ.get("steps")
                    info["dt"] = summ.get("time_step", {}).get("chosen_s", info["dt"])
                except (OSError, ValueError):
                    pass
                json.dump(info, open(info_path, "w"), indent=1)
                log("    cpu %.1f s" % res["cpu_s"])
            if not info or info.get("rc") != 0:
                continue
            results[rid] = info
            s = read_series(os.path.join(d, "series.csv"), wall)
            dT, Q = observables(s, TIMES)
            obs[rid] = dict(dT=dT, Q=Q, imb=max(s["imb"]))
            ref_id = settings_id(f, dict(REFERENCE, **FAMILIES[f]["sets"]))
            if ref_id not in obs:
                continue
            b = obs[ref_id]
            eT = [rel(x, y) for x, y in zip(dT, b["dT"])]
            eQ = [rel(x, y) for x, y in zip(Q, b["Q"])]
            macro = info["settings"].get("coupling.macro_step")
            rows.append(dict(family=f, sweep=label, key="combined", value=label, seed=1, id=rid,
                             ref_id=ref_id, noise=False, mechanics=False, rank=0,
                             cpu_s=info["cpu_s"],
                             wall_s=info["wall_s"], dt=info.get("dt"), steps=info.get("steps"),
                             macro_dem_steps=(round(macro / info["dt"]) if macro and info.get("dt")
                                              else None),
                             eT=eT, eQ=eQ, eT_max=nanmax(eT), eQ_max=nanmax(eQ),
                             err_max=nanmax(eT + eQ), dT=dT, Q=Q, imb=obs[rid]["imb"]))

    write_outputs(out, rows, noise, spread, recommend, families, results, plot_path, args)
    return 0


def value_text(r):
    if r["key"] == "combined":
        return "see below"
    if r["sweep"] == "reference":
        return "reference"
    text = show_value(r["key"], r["value"])
    if r.get("base"):
        text += " (vs the run at %s)" % ", ".join(
            "%s = %s" % (key_label(k).split(".")[-1], show_value(k, v)) for k, v in r["base"].items())
    return text


def write_outputs(out, rows, noise, spread, recommend, families, results, plot_path, args):
    # Raw results: one row per run and time.
    with open(os.path.join(out, "results.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["family", "sweep", "setting", "value", "seed", "run", "reference_run", "cpu_s",
                    "wall_s", "dem_step_s", "dem_steps", "macro_dem_steps", "time_s",
                    "dT_mean_K", "heat_J", "error_dT", "error_heat",
                    "max_coupled_energy_imbalance"])
        for r in rows:
            for k, t in enumerate(TIMES):
                w.writerow([r["family"], r["sweep"], key_label(r["key"]), json.dumps(r["value"]),
                            r["seed"], r["id"], r["ref_id"], "%.3f" % r["cpu_s"],
                            "%.3f" % r["wall_s"], r["dt"], r["steps"], r["macro_dem_steps"],
                            t, "%.9g" % r["dT"][k], "%.9g" % r["Q"][k], "%.4g" % r["eT"][k],
                            "%.4g" % r["eQ"][k], "%.3g" % r["imb"]])
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["family", "sweep", "setting", "value", "seed", "cpu_s", "dem_step_s",
                    "macro_dem_steps", "max_error_dT", "max_error_heat"])
        for r in rows:
            w.writerow([r["family"], r["sweep"], key_label(r["key"]), json.dumps(r["value"]),
                        r["seed"], "%.3f" % r["cpu_s"], r["dt"], r["macro_dem_steps"],
                        "%.4g" % r["eT_max"], "%.4g" % r["eQ_max"]])

    # Markdown.
    md = []
    md.append("Errors are relative to the reference of the same family and seed, maxima over "
              "t = %s s." % ", ".join("%g" % t for t in TIMES))
    md.append("")
    md.append("| family | swept | value | seed | DEM step [s] | macro step [DEM steps] | CPU [s] "
              "| error dT_mean | error heat |")
    md.append("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if r["key"] == "combined":
            continue
        md.append("| %s | %s | %s | %s | %.3g | %s | %.1f | %s | %s |" % (
            r["family"], r["sweep"] if r["sweep"] != "reference" else "—", value_text(r),
            r["seed"], r["dt"] or float("nan"),
            r["macro_dem_steps"] if r["macro_dem_steps"] is not None else "default",
            r["cpu_s"], fmt_err(r["eT_max"]) if r["sweep"] != "reference" else "—",
            fmt_err(r["eQ_max"]) if r["sweep"] != "reference" else "—"))
    md.append("")
    md.append("Per time (error dT_mean / error heat):")
    md.append("")
    md.append("| family | swept | value | seed | " + " | ".join("t = %g s" % t for t in TIMES) + " |")
    md.append("|---|---|---|---|" + "---|" * len(TIMES))
    for r in rows:
        if r["sweep"] == "reference":
            continue
        md.append("| %s | %s | %s | %s | " % (r["family"], r["sweep"] if r["key"] != "combined"
                                             else "combined", value_text(r)
                                             if r["key"] != "combined" else r["sweep"], r["seed"])
                  + " | ".join("%s / %s" % (fmt_err(a), fmt_err(b))
                               for a, b in zip(r["eT"], r["eQ"])) + " |")
    md.append("")
    md.append("Reference runs (dT_mean [K] / heat from the plate [J]):")
    md.append("")
    md.append("| family | seed | CPU [s] | " + " | ".join("t = %g s" % t for t in TIMES) + " |")
    md.append("|---|---|---|" + "---|" * len(TIMES))
    for r in rows:
        if r["sweep"] in ("reference", "seed"):
            md.append("| %s | %s | %.1f | " % (r["family"], r["seed"] if r["sweep"] == "reference"
                                              else r["value"], r["cpu_s"])
                      + " | ".join("%.4g / %.4g" % (a, b) for a, b in zip(r["dT"], r["Q"])) + " |")
    md.append("")
    if noise:
        md.append("Trajectory noise (largest error of a run with another seed against the "
                  "reference): " + "; ".join("%s: dT %s, heat %s" % (f, fmt_err(n["eT"]),
                                                                       fmt_err(n["eQ"]))
                                             for f, n in noise.items()) + ".")
        md.append("")
    for f, sp in spread.items():
        md.append("Spread of family %s: relative standard deviation over its %d seed-1 runs "
                  "(reference and sweeps, each another realisation of the flow): dT %s, heat %s "
                  "at t = %s s." % (f, sp["n"], " / ".join("%.1e" % x for x in sp["dT"]),
                                    " / ".join("%.1e" % x for x in sp["Q"]),
                                    " / ".join("%g" % t for t in TIMES)))
        md.append("")
    if recommend:
        md.append("Recommended for %g %% (the coarsest value within it):" % (100 * args.tolerance))
        md.append("")
        md.append("| setting | value | judged in family | basis | its error |")
        md.append("|---|---|---|---|---|")
        for k, v in recommend.items():
            md.append("| %s | %s | %s | %s | %s |" % (key_label(k), show_value(k, v["value"])
                                                     if v["value"] is not None else "as in the scene",
                                                     v["family"], v["basis"], fmt_err(v["err"])))
        md.append("")
    combos = [r for r in rows if r["key"] == "combined"]
    if combos:
        chp = {r["family"]: r["cpu_s"] for r in combos if r["sweep"] == "cheapest"}
        md.append("Combined settings:")
        md.append("")
        md.append("| settings | family | DEM step [s] | macro step [DEM steps] | CPU [s] "
                  "| CPU / cheapest | error dT_mean | error heat |")
        md.append("|---|---|---|---|---|---|---|---|")
        for r in combos:
            md.append("| %s | %s | %.3g | %s | %.1f | %s | %s | %s |" % (
                r["sweep"], r["family"], r["dt"] or float("nan"),
                r["macro_dem_steps"] if r["macro_dem_steps"] is not None else "default",
                r["cpu_s"], ("%.2f" % (r["cpu_s"] / chp[r["family"]])) if r["family"] in chp
                else "n/a", fmt_err(r["eT_max"]), fmt_err(r["eQ_max"])))
        md.append("")
    all_cpu = sum(i["cpu_s"] for i in results.values() if i.get("rc") == 0)
    md.append("CPU time of all %d runs: %.0f s (%.1f min)." % (len(results), all_cpu, all_cpu / 60))
    text = "\n".join(md) + "\n"
    open(os.path.join(out, "table.md"), "w").write(text)
    log("")
    log(text)
    log("wrote %s, %s, %s" % (os.path.join(out, "results.csv"), os.path.join(out, "summary.csv"),
                              os.path.join(out, "table.md")))
    plot(rows, noise, spread, plot_path, args.tolerance)


def plot(rows, noise, spread, path, tolerance):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("matplotlib not found: no plot (on Debian: apt-get install python3-matplotlib and run "
            "this script with /usr/bin/python3)")
        return
    floor = 1e-7
    fig, axes = plt.subplots(1, 2, figsize=(14, 5.5), sharey=True)
    colors = {"macro step": "tab:blue", "DEM step": "tab:red", "FEM mesh": "tab:green",
              "seed": "tab:gray", "macro step, implicit": "tab:purple"}
    styles = {"coupled": "-", "frozen": "--"}
    markers = {"coupled": "o", "frozen": "s"}
    for ax, q, title in ((axes[0], "eT_max", "mean temperature rise dT_mean"),
                         (axes[1], "eQ_max", "heat into the powder")):
        groups = {}
        for r in rows:
            if r["sweep"] in ("reference",) or r["key"] == "combined":
                continue
            groups.setdefault((r["family"], r["sweep"], r["seed"]), []).append(r)
        for (fam, sweep, seed), rs in sorted(groups.items()):
            ref = next((x for x in rows if x["id"] == rs[0]["ref_id"]), None)
            pts = [(r["cpu_s"], r[q]) for r in rs]
            if ref is not None and sweep != "seed":
                pts.append((ref["cpu_s"], None))
            pts.sort()
            xs = [p[0] for p in pts if p[1] is not None]
            ys = [max(p[1], floor) for p in pts if p[1] is not None]
            if sweep == "seed":
                ax.plot(xs, ys, linestyle="none", marker="x", color=colors.get(sweep, "k"),
                        label="%s: other seed (noise)" % fam)
                continue
            ax.plot(xs, ys, linestyle=styles.get(fam, ":"), marker=markers.get(fam, "^"),
                    color=colors.get(sweep, "k"), alpha=1.0 if seed == 1 else 0.5,
                    label="%s: %s%s" % (fam, sweep, "" if seed == 1 else " (seed %d)" % seed))
            for r in rs:
                if seed == 1:
                    ax.annotate(show_value(r["key"], r["value"]).replace(" x auto", "x"),
                                (r["cpu_s"], max(r[q], floor)), textcoords="offset points",
                                xytext=(4, 4), fontsize=7, color=colors.get(sweep, "k"))
        combo_marker = {"recommended": "*", "cheapest": "v", "defaults": "D"}
        for r in rows:
            if r["key"] == "combined":
                ax.plot([r["cpu_s"]], [max(r[q], floor)], linestyle="none",
                        marker=combo_marker.get(r["sweep"], "P"), markersize=9,
                        markerfacecolor="none" if r["family"] == "frozen" else "gold",
                        color="k", label="%s: %s" % (r["family"], r["sweep"]))
        for r in rows:
            if r["sweep"] == "reference":
                ax.axvline(r["cpu_s"], color="k", linewidth=0.6, linestyle=styles.get(r["family"]))
        for fam, n in noise.items():
            ax.axhline(n["eT" if q == "eT_max" else "eQ"], color="tab:gray",
                       linestyle=styles.get(fam, ":"), linewidth=0.8)
        for fam, sp in spread.items():
            ax.axhline(2 * math.sqrt(2) * max(sp["dT"] if q == "eT_max" else sp["Q"]),
                       color="tab:gray", linestyle="-.", linewidth=0.8,
                       label="%s: 2 sqrt(2) sigma of the spread" % fam if q == "eT_max" else None)
        ax.axhline(tolerance, color="k", linewidth=0.8, linestyle=":")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("CPU time of the run [s]")
        ax.set_title("error in " + title)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("relative error against the reference (max over times)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, loc="center right")
    fig.suptitle("Pulvis coupled DEM-FEM: error against CPU time (vertical lines: the references; "
                 "dotted: %g %%; gray: seed noise; errors below %g drawn at %g)"
                 % (100 * tolerance, floor, floor), fontsize=9)
    fig.tight_layout(rect=(0, 0, 0.8, 1))
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=120)
    log("wrote %s" % path)


if __name__ == "__main__":
    sys.exit(main())
