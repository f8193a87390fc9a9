# A small coupled blade-spreading scene for the ParaView test (tests/cli/test_paraview.sh): 50 um
# PA12 spheres at 300 K in front of a box blade with a 100 um gap, on a steel plate whose substrate
# (deal.II) is held at 450 K at its bottom and holds a fused PA12 block below the layer's far half.
# Its last frame has particles, blade, plate and substrate in view, each with known colours.
pulvis: 1
title: paraview-test coupled blade
domain:
  lower: [-0.3e-3, 0.0, -0.1e-3]
  upper: [1.6e-3, 0.3e-3, 0.9e-3]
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
    heat_capacity: 1200
    thermal_conductivity: 0.25
    emissivity: 0.9
  steel:
    density: 7850
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    friction: 0.5
    rolling_friction: 0.1
    restitution: 0.5
    restitution_speed: 0.1
    restitution_diameter: 50e-6
    thermal_conductivity: 16
heat:
  softening: {alpha: 5, melting_temperature: 451, width: 10}
particles:
  - name: powder
    material: pa12
    region: {lower: [0.02e-3, 0.0, 0.0], upper: [0.8e-3, 0.3e-3, 0.6e-3]}
    count: 150
    diameter: {distribution: constant, value: 50e-6}
    temperature: 300
    seed: 3
walls:
  - {name: plate, type: plane, point: [0, 0, 0], normal: [0, 0, 1], material: steel}
  - name: blade
    type: box
    lower: [-0.2e-3, -0.05e-3, 0.1e-3]
    upper: [0.0, 0.35e-3, 0.85e-3]
    material: steel
    motion:
      - {type: linear, velocity: [0.05, 0, 0], start: 0, stop: 0.02}
time:
  end: 0.03
phases:
  settle: {max_time: 0.01, kinetic_energy_per_particle: 1e-16}
  static: {stop: false}
substrate:
  materials:
    steel: {conductivity: 16, density: 8000, heat_capacity: 500}
    pa12_fused: {conductivity: 0.25, density: 1010, heat_capacity: 1700, initial_temperature: 380}
  mesh:
    lower: [-0.3e-3, 0.0, -0.4e-3]
    upper: [1.6e-3, 0.3e-3, 0.0]
    cells: [19, 3, 4]
    material: steel
    blocks:
      - {material: pa12_fused, lower: [0.8e-3, 0.0, -0.2e-3], upper: [1.6e-3, 0.3e-3, 0.0]}
  initial_temperature: 450
  boundaries:
    - {faces: [bottom], type: dirichlet, temperature: 450}
    - {faces: [top], type: coupled}
coupling:
  wall: plate
  macro_step: 5e-4
output:
  interval: 1e-3
  vtk_interval: 5e-3
