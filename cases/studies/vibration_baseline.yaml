# The baseline of study 5 (vibration.yaml): the same blade without vibration. Study 5 of the chapter (Nasato et al. 2021): a blade that vibrates vertically (sinusoidal, in
# z) while it spreads, f in {100, 250, 500, 1000} Hz x amplitude A in {2, 5, 10, 20} um x blade
# speed v in {100, 150, 200, 250} mm/s; the porosity of the layer over the part (the box at 40-80
# % of the layer's length) against the same blade without vibration (vibration_baseline.yaml).
# Chapter: -13.2 % at 100 mm/s, 1000 Hz, 10 um; +20.9 % at 150 mm/s, 1000 Hz, 20 um.
# Page: docs/studies/vibration.md.
#   build/pulvis sweep cases/studies/vibration_baseline.yaml && build/pulvis sweep cases/studies/vibration.yaml
pulvis_study: 1
title: "Vibrating blade: the baseline without vibration"
scene: ../blade_spreading/scene.yaml
set:
  output.vtk_interval: 0
parameters:
  - name: speed_m_per_s
    keys: [walls.1.motion.0.velocity.0]
    values: [0.1, 0.15, 0.2, 0.25]
    also:                                   # 2.5 mm of travel (reduced)
      walls.1.motion.0.stop: [0.025, 0.016667, 0.0125, 0.01]
seeds: [particles.0.seed]
results:
  porosity_over_part: analysis.boxes.0.porosity
  porosity_beside: analysis.boxes.1.porosity
  S_q_m: analysis.surface.S_q_m
  particles: particles_final
sizes:
  # 2.5 mm of travel over 0.5 mm (periodic), 0.19 mm^3 of powder, 3 repeats: 12 runs.
  reduced:
    repeats: 3
    set:
      domain.upper: [3.5e-3, 0.5e-3, 2.4e-3]
      particles.0.region.upper: [1.3e-3, 0.5e-3, 1.8e-3]
      particles.0.bulk_volume: 0.19e-9
      analysis:
        boxes:
          - {name: over_part, lower: [1.0e-3, 0, 0], upper: [2.0e-3, 0.5e-3, 100e-6]}
          - {name: beside, lower: [0.25e-3, 0, 0], upper: [0.75e-3, 0.5e-3, 100e-6]}
        surface: {x: [0.25e-3, 2.25e-3]}
  full:
    repeats: 3
    also: {speed_m_per_s: {walls.1.motion.0.stop: [0.055, 0.036667, 0.0275, 0.022]}}
    set:
      analysis:
        boxes:
          - {name: over_part, lower: [2.2e-3, 0, 0], upper: [4.4e-3, 0.75e-3, 100e-6]}
          - {name: beside, lower: [0.5e-3, 0, 0], upper: [2.0e-3, 0.75e-3, 100e-6]}
        surface: {x: [0.5e-3, 5.0e-3]}
