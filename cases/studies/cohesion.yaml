# Study 4 of the chapter: cohesion. Blade spreading of PA12 spheres with JKR adhesion between the
# particles (contact.normal: jkr; the steel walls do not adhere, gamma = 0 there), the surface
# energy chosen for Bond numbers Bo = F_c / (m g) of 0 to 30 for the median particle by number
# (`pulvis check` and summary.json report it: d = 42 um for this size table, R* = d/4 = 10.5 um;
# F_c = (3/2) pi w R*, w = 2 gamma, m g = rho (pi/6) d^3 g, so Bo = 4.5 gamma / (rho d^2 g) and
# gamma = Bo x 3.88e-6 J/m^2; each run's Bo is in results.csv). Standard deviation and skewness of Q_k, roughness and packing density
# against Bo. Chapter: flat up to Bo ~ 10, then the structure turns heterogeneous and the
# roughness grows. Page: docs/studies/cohesion.md.
#   build/pulvis sweep cases/studies/cohesion.yaml [--size full] [--dry-run]
pulvis_study: 1
title: "Cohesion study: layer structure against the Bond number"
scene: ../blade_spreading/scene.yaml
set:
  output.vtk_interval: 0
  contact.normal: jkr
parameters:
  - name: surface_energy_J_per_m2
    keys: [materials.pa12.surface_energy]
    values: [0, 3.88e-6, 1.164e-5, 3.88e-5, 7.76e-5, 1.164e-4]   # Bo = 0, 1, 3, 10, 20, 30
seeds: [particles.0.seed]
results:
  bond_number_median: cohesion.materials.0.median.bond_number
  q_std: analysis.structure.q.std
  q_skewness: analysis.structure.q.skewness
  S_q_m: analysis.surface.S_q_m
  packing_layer: analysis.boxes.0.packing_density
  local_packing_mean: analysis.structure.local_packing.mean
  particles: particles_final
sizes:
  # 2.5 mm of travel (stop 0.05 s at 50 mm/s) over a 0.5 mm wide strip, 0.19 mm^3 of powder,
  # 3 repeats: 18 runs.
  reduced:
    repeats: 3
    set:
      domain.upper: [3.5e-3, 0.5e-3, 2.4e-3]
      particles.0.region.upper: [1.3e-3, 0.5e-3, 1.8e-3]
      particles.0.bulk_volume: 0.19e-9
      walls.1.motion.0.stop: 0.05
      analysis:
        packing: {x: [0.25e-3, 2.25e-3], bins: 8, height: 100e-6}
        boxes: [{name: layer, lower: [0.25e-3, 0, 0], upper: [2.25e-3, 0.5e-3, 100e-6]}]
        surface: {x: [0.25e-3, 2.25e-3]}
        structure: {x: [0.25e-3, 2.25e-3], height: 100e-6}
  full:
    repeats: 3
    set:
      analysis:
        packing: {x: [0.5e-3, 5.0e-3], bins: 9, height: 100e-6}
        boxes: [{name: layer, lower: [0.5e-3, 0, 0], upper: [5.0e-3, 0.75e-3, 100e-6]}]
        surface: {x: [0.5e-3, 5.0e-3]}
        structure: {x: [0.5e-3, 5.0e-3], height: 100e-6}
