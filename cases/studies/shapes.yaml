# Study 3 of the chapter: particle shape. The multisphere PA11/PA12 shapes S1-S4 (cases/shapes/,
# ten sub-spheres each, CLUMP's method) against spheres, spread by the blade at five speeds up to
# 250 mm/s over the heated plate (scene_clumps.yaml with one template at a time; the sphere is the
# one-sphere template cases/shapes/sphere.txt, so that every run takes the clump path). Surface
# roughness and packing density. Chapter: spheres or S2 roughest, S3/S4 smoother than S1; S1-S4
# denser than spheres up to 200 mm/s, spheres densest only at 250 mm/s.
# Page: docs/studies/shapes.md.
#   build/pulvis sweep cases/studies/shapes.yaml [--size full] [--dry-run]
pulvis_study: 1
title: "Shape study: S1-S4 against spheres"
scene: ../heated_plate_spreading/scene_clumps.yaml
set:
  output.vtk_interval: 0
  # The scene's fixed step is for its own templates; each shape gets its own automatic step at
  # 12 steps per worst-case contact of its smallest sub-sphere: the scene's fixed step in relative
  # form (docs/accuracy.md, "The clump case's step": 12 against 30, within the seed spread).
  # The default 30: --set set.time.steps_per_contact=30
  time.step: auto
  time.steps_per_contact: 12
  templates:
    - {name: sphere, file: ../shapes/sphere.txt}
    - {name: s1, file: ../shapes/s1_pa11.txt}
    - {name: s2, file: ../shapes/s2_pa11_rounded.txt}
    - {name: s3, file: ../shapes/s3_pa12.txt}
    - {name: s4, file: ../shapes/s4_pa12.txt}
parameters:
  - {name: shape, keys: [particles.0.templates], values: [[sphere], [s1], [s2], [s3], [s4]]}
  - name: speed_m_per_s
    keys: [walls.1.motion.0.velocity.0]
    values: [0.05, 0.1, 0.15, 0.2, 0.25]
    also: {walls.1.motion.0.stop: [0.05, 0.025, 0.016667, 0.0125, 0.01]}   # 2.5 mm (reduced)
seeds: [particles.0.seed]
results:
  S_q_m: analysis.surface.S_q_m
  S_a_m: analysis.surface.S_a_m
  packing_layer: analysis.boxes.0.packing_density
  packing_over_part: analysis.boxes.1.packing_density
  temperature_mean_K: heat.temperature_mean_K
  particles: particles_final
sizes:
  # 2.5 mm of travel over a 0.5 mm wide strip (periodic), 0.19 mm^3 of powder (about 2000 bodies,
  # 20 000 sub-spheres), the substrate and its fused block shortened to match, 1 repeat: 25 runs.
  reduced:
    repeats: 1
    set:
      domain.upper: [3.5e-3, 0.5e-3, 2.4e-3]
      particles.0.region.upper: [1.3e-3, 0.5e-3, 1.8e-3]
      particles.0.bulk_volume: 0.19e-9
      substrate.mesh.upper: [3.5e-3, 0.5e-3, 0]
      substrate.mesh.cells: [16, 2, 8]
      substrate.mesh.blocks.0: {material: pa12_fused, lower: [1.0e-3, 0, -0.5e-3], upper: [2.0e-3, 0.5e-3, 0]}
      analysis:
        packing: {x: [0.0, 2.5e-3], bins: 10, height: 100e-6}
        boxes:
          - {name: layer, lower: [0.25e-3, 0, 0], upper: [2.25e-3, 0.5e-3, 100e-6]}
          - {name: over_part, lower: [1.0e-3, 0, 0], upper: [2.0e-3, 0.5e-3, 100e-6]}
        surface: {x: [0.25e-3, 2.25e-3]}
  full:
    repeats: 3
    also: {speed_m_per_s: {walls.1.motion.0.stop: [0.11, 0.055, 0.036667, 0.0275, 0.022]}}
    set:
      analysis:
        boxes:
          - {name: layer, lower: [0.5e-3, 0, 0], upper: [5.0e-3, 0.75e-3, 100e-6]}
          - {name: over_part, lower: [2.0e-3, 0, 0], upper: [4.0e-3, 0.75e-3, 100e-6]}
        surface: {x: [0.5e-3, 5.0e-3]}
