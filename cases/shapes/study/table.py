#!/usr/bin/env python3
"""Tables of the issue 10 study (run_study.sh): table.py STUDY_DIR OUT_DIR "03 05 10 20 40".
Writes results.csv / results.md (per seed) and results_mean.csv / results_mean.md (mean over the
seeds, with the sample standard deviation between seeds) into STUDY_DIR."""
import json, os, subprocess, sys
here, out, ns = sys.argv[1], sys.argv[2], sys.argv[3].split()
rows = []
failed = []
for sd in sorted(d for d in os.listdir(out) if d.startswith('seed')):
    ref = None
    res = {}
    for n in ns:
        d = os.path.join(out, sd, 'n' + n)
        try:
            s = json.load(open(os.path.join(d, 'summary.json')))
        except (OSError, ValueError):
            continue
        print(f'{sd} N={n}: status {s.get("status")}, stop: {s.get("stop_reason")}', file=sys.stderr)
        if s.get('status') != 'ok':
            failed.append(f"seed {sd[4:]}, N = {int(n)}: {s.get('status')} at t = {s.get('simulated_time', 0):.4g} s: "
                          f"{s.get('diagnosis', s.get('stop_reason'))}")
            continue
        dens, sq, hmean = (float(v) for v in subprocess.check_output(
            ['python3', os.path.join(here, 'layer.py'), os.path.join(d, 'final_particles.csv')]).split())
        bodies = sum(1 for line in open(os.path.join(d, 'final_bodies.csv')) if line[:1].isdigit())
        res[n] = dict(seed=sd[4:], N=int(n), bodies=bodies, spheres=s['particles_final'],
                      packing=dens, roughness_um=sq * 1e6, packing_engine=s['packing']['mean'],
                      heat_J=s['heat']['heat_into_powder_total_J'], wall_time_s=s['wall_time_s'],
                      steps=s['steps'], steps_per_s=s['steps'] / s['wall_time_s'])
    ref = res.get('40')
    for n in ns:
        if n not in res:
            continue
        r = res[n]
        r['sphere_steps_per_s'] = r['spheres'] * r['steps_per_s']
        for k in ('packing', 'roughness_um', 'packing_engine', 'heat_J', 'wall_time_s'):
            r['d_' + k] = (r[k] / ref[k] - 1) if ref else float('nan')
        rows.append(r)
keys = ['seed', 'N', 'bodies', 'spheres', 'packing', 'roughness_um', 'packing_engine', 'heat_J',
        'wall_time_s', 'steps', 'steps_per_s', 'd_packing', 'd_roughness_um', 'd_packing_engine',
        'd_heat_J', 'd_wall_time_s']
with open(os.path.join(here, 'results.csv'), 'w') as f:
    f.write(','.join(keys) + '\n')
    for r in rows:
        f.write(','.join(f'{r[k]:.6g}' if isinstance(r[k], float) else str(r[k]) for k in keys) + '\n')
pct = lambda v: f'{100 * v:+.1f} %'
with open(os.path.join(here, 'results.md'), 'w') as f:
    f.write('| seed | N | bodies | sub-spheres | packing density (union) | vs N=40 | roughness Sq [um] | vs N=40 '
            '| heat into powder [J] | vs N=40 | wall time [s] | vs N=40 | steps | steps/s | analysis.packing mean (sub-sphere sum) | vs N=40 |\n')
    f.write('|' + '---|' * 16 + '\n')
    for r in rows:
        f.write(f"| {r['seed']} | {r['N']} | {r['bodies']} | {r['spheres']} | {r['packing']:.4f} | {pct(r['d_packing'])} "
                f"| {r['roughness_um']:.2f} | {pct(r['d_roughness_um'])} | {r['heat_J']:.4e} | {pct(r['d_heat_J'])} "
                f"| {r['wall_time_s']:.0f} | {pct(r['d_wall_time_s'])} | {r['steps']} | {r['steps_per_s']:.0f} "
                f"| {r['packing_engine']:.4f} | {pct(r['d_packing_engine'])} |\n")

# Mean over the seeds (only N present for every seed), sample standard deviation between seeds.
import statistics as st
# only the seeds for which every N ran to the end (a paired comparison)
seeds = sorted({r['seed'] for r in rows if sum(1 for x in rows if x['seed'] == r['seed']) == len(ns)})
q = ['packing', 'roughness_um', 'heat_J', 'wall_time_s', 'sphere_steps_per_s', 'packing_engine']
agg = {}
for n in ns:
    rs = [r for r in rows if r['N'] == int(n) and r['seed'] in seeds]
    if not rs:
        continue
    a = dict(N=int(n), seeds=len(rs), bodies=st.mean(r['bodies'] for r in rs), spheres=st.mean(r['spheres'] for r in rs))
    for k in q:
        v = [r[k] for r in rs]
        a[k], a['sd_' + k] = st.mean(v), (st.stdev(v) if len(v) > 1 else float('nan'))
    agg[n] = a
ref = agg.get('40')
for a in agg.values():
    for k in q:
        a['d_' + k] = a[k] / ref[k] - 1 if ref else float('nan')
        a['sdrel_' + k] = a['sd_' + k] / a[k]
with open(os.path.join(here, 'results_mean.csv'), 'w') as f:
    ks = ['N', 'seeds', 'bodies', 'spheres'] + [p + k for k in q for p in ('', 'sd_', 'd_')]
    f.write(','.join(ks) + '\n')
    for a in agg.values():
        f.write(','.join(f'{a[k]:.6g}' for k in ks) + '\n')
with open(os.path.join(here, 'results_mean.md'), 'w') as f:
    f.write(f'Mean over {len(seeds)} seed(s) ({", ".join(seeds)}); +- is the standard deviation between the seeds '
            '(relative to the mean); "vs N=40" is the relative difference of the means.\n\n')
    f.write('| N | bodies | sub-spheres | packing density (union) | vs N=40 | roughness Sq [um] | vs N=40 | heat into powder [J] | vs N=40 '
            '| wall time [s] | vs N=40 | sub-sphere steps/s | analysis.packing mean (sub-sphere sum) | vs N=40 |\n')
    f.write('|' + '---|' * 14 + '\n')
    sd = lambda a, k: f" +- {100 * a['sdrel_' + k]:.1f} %"
    for a in agg.values():
        f.write(f"| {a['N']} | {a['bodies']:.0f} | {a['spheres']:.0f} | {a['packing']:.4f}{sd(a, 'packing')} | {pct(a['d_packing'])} "
                f"| {a['roughness_um']:.2f}{sd(a, 'roughness_um')} | {pct(a['d_roughness_um'])} "
                f"| {a['heat_J']:.3e}{sd(a, 'heat_J')} | {pct(a['d_heat_J'])} "
                f"| {a['wall_time_s']:.0f} | {pct(a['d_wall_time_s'])} | {a['sphere_steps_per_s']:.3g} "
                f"| {a['packing_engine']:.4f} | {pct(a['d_packing_engine'])} |\n")
with open(os.path.join(here, 'results.md'), 'a') as f:
    for line in failed:
        f.write(f'\nFailed (not in the table): {line}\n')
print(open(os.path.join(here, 'results.md')).read())
print(open(os.path.join(here, 'results_mean.md')).read())
