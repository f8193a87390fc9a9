# build_layers.yaml with the chapter's multisphere PA12 shapes (cases/shapes/pa12_mix, ten
# sub-spheres each) at a volume-equivalent 50 um, 120 bodies a dose.
# A build of three layers, short: 50 um PA12-like spheres (E0* = 1e4 Pa, the chapter's) dosed in
# front of a blade and spread over a 1 mm plate, periodic across a 0.3 mm strip. The blade rises
# by the 100 um layer thickness each layer (gap 100, 200, 300 um). No heat and no substrate here:
# regression_build runs this scene as it is and with heat and the coupled substrate switched on
# by --set (tests/cli/test_build.sh).
pulvis: 1
title: "Build of three layers, clumps, short: 50 um spheres, 100 um layers, 1 mm of plate"

domain:
  lower: [-0.3e-3, 0.0, -0.1e-3]
  upper: [1.6e-3, 0.3e-3, 1.3e-3]
  periodic: [false, true, false]

contact:
  normal: hertz
  damping: viscoelastic
  rolling: elastic_plastic

materials:
  pa12:
    density: 1010
    youngs_modulus: 1.68e4
    poisson_ratio: 0.4
    friction: 0.5
    rolling_friction: 0.1
    restitution: 0.5
    restitution_speed: 0.1
    restitution_diameter: 50e-6
  steel:
    density: 7850
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    friction: 0.5
    rolling_friction: 0.1
    restitution: 0.5
    restitution_speed: 0.1
    restitution_diameter: 50e-6

templates:
  - {name: pa12_01, file: ../../cases/shapes/pa12_mix/pa12_01.txt}
  - {name: pa12_04, file: ../../cases/shapes/pa12_mix/pa12_04.txt}
  - {name: pa12_07, file: ../../cases/shapes/pa12_mix/pa12_07.txt}

particles:
  - name: powder
    material: pa12
    templates: [pa12_01, pa12_04, pa12_07]
    region: {lower: [0.02e-3, 0.0, 0.0], upper: [0.5e-3, 0.3e-3, 0.6e-3]}
    count: 120
    diameter: {distribution: constant, value: 50e-6}
    seed: 3

walls:
  - {name: plate, type: plane, point: [0, 0, 0], normal: [0, 0, 1], material: steel}
  - name: blade
    type: box
    lower: [-0.2e-3, -0.05e-3, 0.1e-3]  # the first layer's gap: 100 um
    upper: [0.0, 0.35e-3, 0.85e-3]
    material: steel
    motion:
      - {type: linear, velocity: [0.05, 0, 0], start: 0, stop: 0.024}   # 1.2 mm at 50 mm/s

build:
  layers: 3
  layer_thickness: 100e-6
  spreader: blade
  lift: 0.3e-3
  dwell: 0.002

analysis:
  packing: {x: [0.2e-3, 1.0e-3], bins: 4, height: 100e-6}

time:
  end: 1.0

phases:
  settle: {max_time: 0.03, kinetic_energy_per_particle: 1e-16}
  static: {kinetic_energy_per_particle: 1e-15}

output:
  interval: 2e-3
  vtk_interval: 0
