# A small blade-spreading scene for the extreme suite (tests/cli/test_extreme.sh): 50 um spheres
# of soft PA12 (E* = 1e4 Pa) in front of a box blade with a 100 um gap, on a heated plate.
# The suite changes one thing at a time with --set (speed, stiffness, temperatures, gap).
pulvis: 1
title: extreme-suite blade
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
  - {name: plate, type: plane, point: [0, 0, 0], normal: [0, 0, 1], material: steel, temperature: 350}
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
output:
  interval: 1e-3
  vtk_interval: 0
