# A build of three layers over a part (app/build/layer_build.hpp, "Fusion"): the spheres of
# build_layers.yaml dosed 1.4 times over (dose factor 1.4: what random insertion fits in the region), and a part under the middle of the plate,
# 0.4 mm long across the whole periodic width: at the end of each layer the powder over it fuses,
# the part's top rises by the fused volume over its footprint, and the next layer over it is
# deeper than the platform step. No heat and no substrate here: regression_build runs it as it
# is, and build_part_coupled.yaml with heat and the substrate's growing part.
pulvis: 1
title: "Build of three layers over a part, short: 50 um spheres, 100 um layers"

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

particles:
  - name: powder
    material: pa12
    region: {lower: [0.02e-3, 0.0, 0.0], upper: [0.5e-3, 0.3e-3, 0.6e-3]}
    count: 250                        # 0.016 mm^3: about a layer of 1 mm x 0.3 mm x 100 um at 0.55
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
  dose: {factor: 1.4}
  part: {lower: [0.4e-3, 0.0], upper: [0.8e-3, 0.3e-3]}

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
