# Study 2 of the chapter: a counter-rotating roller (R = 0.5 mm, -100 rad/s) spreads the layer;
# surface roughness and packing density against the roller's translational velocity V_R, for the
# full size distribution (d >= 25 um) and for the coarse cut d >= 60 um.
# Chapter: the roughness grows with V_R; the coarse cut is smoother. Page: docs/studies/roller.md.
#   build/pulvis sweep cases/studies/roller.yaml [--size full] [--dry-run]
pulvis_study: 1
title: "Roller study: roughness and packing against V_R"
scene: ../blade_spreading/scene_roller.yaml
set:
  output.vtk_interval: 0
parameters:
  - name: V_R_m_per_s
    keys: [walls.1.motion.0.velocity.0]
    values: [0.025, 0.05, 0.1, 0.2]
    also:                                      # 2.5 mm of travel (reduced)
      walls.1.motion.0.stop: [0.1, 0.05, 0.025, 0.0125]
      walls.1.motion.1.stop: [0.1, 0.05, 0.025, 0.0125]
  - {name: d_min_m, keys: [particles.0.diameter.min], values: [25e-6, 60e-6]}
seeds: [particles.0.seed]
results:
  S_q_m: analysis.surface.S_q_m
  S_a_m: analysis.surface.S_a_m
  packing_layer: analysis.boxes.0.packing_density
  packing_mean: packing.mean
  particles: particles_final
sizes:
  # 2.5 mm of travel over a 0.5 mm wide strip (periodic), 0.19 mm^3 of powder (about 2000
  # particles), 2 repeats: 16 runs.
  reduced:
    repeats: 2
    set:
      domain.upper: [3.5e-3, 0.5e-3, 2.4e-3]
      walls.1.length: 0.7e-3
      particles.0.region.upper: [1.3e-3, 0.5e-3, 1.8e-3]
      particles.0.bulk_volume: 0.19e-9
      analysis:
        packing: {x: [0.25e-3, 2.25e-3], bins: 8, height: 100e-6}
        boxes: [{name: layer, lower: [0.25e-3, 0, 0], upper: [2.25e-3, 0.5e-3, 100e-6]}]
        surface: {x: [0.25e-3, 2.25e-3]}
  # The chapter's 5.5 mm of travel over 0.75 mm (scene_roller.yaml as it is), 3 repeats.
  full:
    repeats: 3
    also: {V_R_m_per_s: {walls.1.motion.0.stop: [0.22, 0.11, 0.055, 0.0275],
                         walls.1.motion.1.stop: [0.22, 0.11, 0.055, 0.0275]}}
    set:
      analysis:
        packing: {x: [0.5e-3, 5.0e-3], bins: 9, height: 100e-6}
        boxes: [{name: layer, lower: [0.5e-3, 0, 0], upper: [5.0e-3, 0.75e-3, 100e-6]}]
        surface: {x: [0.5e-3, 5.0e-3]}
