# A small periodic box of spheres settling on a heated substrate (DEM coupled with the FEM plate):
# the powder at 393 K, the plate's bottom held at 430 K; one energy ledger over both models.
pulvis: 1
title: coupled settle test with clumps
domain:
  lower: [0, 0, 0]
  upper: [0.6e-3, 0.6e-3, 1.2e-3]
  periodic: [true, true, false]
heat:
  contact_radius_exponent: 0.3333
contact:
  normal: hertz
  damping: restitution
materials:
  powder: {density: 1000, youngs_modulus: 1.0e6, poisson_ratio: 0.3, friction: 0.3, restitution: 0.3,
           heat_capacity: 1200, thermal_conductivity: 0.24}
  plate:  {density: 7800, youngs_modulus: 2.0e11, poisson_ratio: 0.3, friction: 0.3, restitution: 0.3,
           thermal_conductivity: 16}
templates:
  - name: dumbbell
    spheres: [[-12e-6, 0, 0, 20e-6], [12e-6, 0, 0, 20e-6]]
  - name: tripod
    spheres: [[0, 0, 0, 20e-6], [24e-6, 0, 0, 16e-6], [6e-6, 18e-6, 8e-6, 12e-6]]
particles:
  - name: powder
    material: powder
    templates: {dumbbell: 1, tripod: 2}
    region: {lower: [0, 0, 0.05e-3], upper: [0.6e-3, 0.6e-3, 1.1e-3]}
    count: 150
    diameter: {distribution: normal, mean: 50e-6, std: 5e-6, min: 40e-6, max: 60e-6}
    seed: 7
    temperature: 393
walls:
  - {name: plate, type: plane, point: [0, 0, 0], normal: [0, 0, 1], material: plate}
substrate:
  materials:
    steel: {conductivity: 16, density: 8000, heat_capacity: 500}
  mesh:
    lower: [0, 0, -0.5e-3]
    upper: [0.6e-3, 0.6e-3, 0]
    cells: [6, 6, 4]
    material: steel
  initial_temperature: 430
  boundaries:
    - {faces: [bottom], type: dirichlet, temperature: 430}
    - {faces: [top], type: coupled}
coupling:
  wall: plate
  macro_step: 2e-4
time:
  end: 0.02
phases:
  static: {stop: false}
output:
  interval: 1e-3
  vtk_interval: 0.01
