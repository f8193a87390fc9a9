# The clump case's blade passage, short: the PA12 clumps of cases/heated_plate_spreading/
# scene_clumps.yaml (ten shapes of ten sub-spheres, the PA2200-like sizes, E0* = 1e4 Pa, the
# scene's step 1.659e-6 s, 2.5 times the automatic one) spread at 50 mm/s under the 100 um gap,
# over a strip 2/5 as wide (0.3 mm, periodic) and 2.5 mm of travel (the short case's
# geometry). No heat and no substrate: what this scene tests is mechanical, the blade's passage
# over the plate with the shipped step, where the full case stopped at 6557b5e on a dashpot that
# reversed a light body's motion every step (docs/clumps.md). regression_clump_blade_pass runs it
# to its end and asserts that it finishes static with the layer behind the blade.
pulvis: 1
title: "Clump blade passage, short: PA12 clumps at the clump case's step, 0.3 mm strip, 2.5 mm of travel"

domain:
  lower: [-0.5e-3, 0.0, -0.1e-3]
  upper: [3.5e-3, 0.3e-3, 2.4e-3]
  periodic: [false, true, false]

gravity: [0, 0, -9.81]

contact:
  normal: hertz
  damping: viscoelastic
  rolling: elastic_plastic
  max_overlap_fraction: 0.8        # as scene_clumps.yaml

materials:
  pa12:
    density: 1010
    youngs_modulus: 1.68e4
    poisson_ratio: 0.4
    friction: 0.5
    rolling_friction: 0.1
    restitution: 0.5
    restitution_speed: 0.1
    restitution_diameter: 56e-6
  steel:
    density: 7850
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    friction: 0.5
    rolling_friction: 0.1
    restitution: 0.5
    restitution_speed: 0.1
    restitution_diameter: 56e-6

templates:
  - {name: pa12_01, file: ../../cases/shapes/pa12_mix/pa12_01.txt}
  - {name: pa12_02, file: ../../cases/shapes/pa12_mix/pa12_02.txt}
  - {name: pa12_03, file: ../../cases/shapes/pa12_mix/pa12_03.txt}
  - {name: pa12_04, file: ../../cases/shapes/pa12_mix/pa12_04.txt}
  - {name: pa12_05, file: ../../cases/shapes/pa12_mix/pa12_05.txt}
  - {name: pa12_06, file: ../../cases/shapes/pa12_mix/pa12_06.txt}
  - {name: pa12_07, file: ../../cases/shapes/pa12_mix/pa12_07.txt}
  - {name: pa12_08, file: ../../cases/shapes/pa12_mix/pa12_08.txt}
  - {name: pa12_09, file: ../../cases/shapes/pa12_mix/pa12_09.txt}
  - {name: pa12_10, file: ../../cases/shapes/pa12_mix/pa12_10.txt}

particles:
  - name: powder
    material: pa12
    templates: [pa12_01, pa12_02, pa12_03, pa12_04, pa12_05, pa12_06, pa12_07, pa12_08, pa12_09, pa12_10]
    region:
      lower: [0.02e-3, 0.0, 0.0]
      upper: [1.05e-3, 0.3e-3, 1.8e-3]
    bulk_volume: 0.112e-9          # the short case's 0.28 mm^3 at 2/5 of its width
    diameter:
      distribution: table
      file: ../../cases/heated_plate_spreading/pa12_psd.csv
      unit: um
      basis: volume
      min: 25e-6
    seed: 1

walls:
  - name: plate
    type: plane
    point: [0, 0, 0]
    normal: [0, 0, 1]
    material: steel
  - name: blade
    type: box
    lower: [-0.3e-3, -0.1e-3, 0.1e-3]   # the 100 um gap
    upper: [0.0, 0.4e-3, 2.3e-3]
    material: steel
    motion:
      - {type: linear, velocity: [0.05, 0, 0], start: 0, stop: 0.05}   # 2.5 mm of travel

analysis:
  packing: {x: [0.0, 2.0e-3], bins: 8, height: 100e-6}

time:
  end: 0.3
  step: 1.659e-6                   # scene_clumps.yaml's step

phases:
  settle:
    max_time: 0.08
    kinetic_energy_per_particle: 1e-16
  static:
    kinetic_energy_per_particle: 1e-16

output:
  interval: 1e-3
  vtk_interval: 0
