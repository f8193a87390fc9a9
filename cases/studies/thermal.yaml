# Study 1 of the chapter: the thermal parameter study on the default heated-plate case.
# Packing density along x of the layer a blade spreads over the heated plate, for the softening
# parameter alpha of E*(T) (Luding et al. 2005) in {2, 5, 20, 50}, the blade speed in {50, 250}
# mm/s and the reference modulus E0* in {1e4, 1e6} Pa (E = 2 (1 - nu^2) E0*, nu = 0.4).
# Chapter: denser at 250 than at 50 mm/s; more sensitive to alpha at 50 mm/s, most between
# alpha = 2 and 20; less sensitive to v at E0* = 1e6 Pa. Page: docs/studies/thermal.md.
#
#   build/pulvis sweep cases/studies/thermal.yaml --dry-run      # the runs and their cost
#   build/pulvis sweep cases/studies/thermal.yaml                # reduced: 2/3 width, 2 repeats
#   build/pulvis sweep cases/studies/thermal.yaml --size full    # the chapter's 5.5 mm layer
pulvis_study: 1
title: "Thermal study: alpha x blade speed x E0*"
scene: ../heated_plate_spreading/scene_short.yaml
set:
  output.vtk_interval: 0            # no ParaView frames: the study needs the summaries only
parameters:
  - {name: alpha, keys: [heat.softening.alpha], values: [2, 5, 20, 50]}
  - name: speed_mm_per_s
    keys: [walls.1.motion.0.velocity]
    values: [[0.05, 0, 0], [0.25, 0, 0]]
    also: {walls.1.motion.0.stop: [0.05, 0.01]}      # 2.5 mm of travel
  - name: E0_Pa
    keys: [materials.pa12.youngs_modulus]
    values: [1.68e4, 1.68e6]
seeds: [particles.0.seed]
results:
  packing_mean: packing.mean
  phi_0_25mm: packing.density.0
  phi_25_50mm: packing.density.1
  phi_50_75mm: packing.density.2
  phi_75_100mm: packing.density.3
  phi_100_125mm: packing.density.4
  phi_125_150mm: packing.density.5
  phi_150_175mm: packing.density.6
  phi_175_200mm: packing.density.7
  temperature_mean_K: heat.temperature_mean_K
  heat_into_powder_J: heat.heat_into_powder_total_J
  particles: particles_final
  porosity_over_part: analysis.boxes.0.porosity
  porosity_beside_part: analysis.boxes.1.porosity
  S_q_m: analysis.surface.S_q_m
sizes:
  # The short case (2 mm layer, 2.5 mm of travel) at 2/3 of its width (0.5 mm, periodic; about
  # 3000 particles instead of 4600), 2 repeats: 64 runs, about 4 h on 2 cores.
  reduced:
    repeats: 2
    set:
      domain.upper.1: 0.5e-3
      particles.0.region.upper.1: 0.5e-3
      particles.0.bulk_volume: 0.1867e-9
      substrate.mesh.upper.1: 0.5e-3
      substrate.mesh.cells.1: 2
      substrate.mesh.blocks.0.upper.1: 0.5e-3
      analysis.boxes:                 # the scene's boxes at this width
        - {name: over_part, lower: [0.75e-3, 0, 0], upper: [1.75e-3, 0.5e-3, 100e-6]}
        - {name: beside_part, lower: [0.1e-3, 0, 0], upper: [0.7e-3, 0.5e-3, 100e-6]}
  # The short case as it is (4600 particles), 3 repeats.
  short:
    repeats: 3
  # The chapter's case (scene.yaml: 5.5 mm of travel, 11 500 particles), 3 repeats.
  full:
    scene: ../heated_plate_spreading/scene.yaml
    repeats: 3
    also: {speed_mm_per_s: {walls.1.motion.0.stop: [0.11, 0.022]}}
