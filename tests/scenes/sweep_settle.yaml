# A small study for the sweep's test (tests/cli/test_sweep.sh): two frictions x two sizes, two
# repeats of each with different seeds, and one value that the scene refuses.
pulvis_study: 1
title: settle sweep
scene: settle_box.yaml
set:
  time.end: 0.01
  output.vtk_interval: 0
  analysis: {boxes: [{name: bed, lower: [0, 0, 0], upper: [0.6e-3, 0.6e-3, 0.3e-3]}]}
parameters:
  - {name: friction, keys: [materials.powder.friction], values: [0.1, 0.5]}
  - name: mean_diameter_m
    keys: [particles.0.diameter.mean]
    values: [45e-6, 50e-6]
    also: {particles.0.diameter.min: [35e-6, 40e-6]}
repeats: 2
seeds: [particles.0.seed]
results:
  packing: analysis.boxes.0.packing_density
  particles: particles_final
  kinetic_energy_J: final.ke_translational
