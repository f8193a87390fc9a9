# A small periodic box of spheres settling on a plate: the plate must carry the powder's weight.
pulvis: 1
title: settle test
domain:
  lower: [0, 0, 0]
  upper: [0.6e-3, 0.6e-3, 1.2e-3]
  periodic: [true, true, false]
contact:
  normal: hertz
  damping: restitution
materials:
  powder: {density: 1000, youngs_modulus: 1.0e6, poisson_ratio: 0.3, friction: 0.3, restitution: 0.3}
  plate:  {density: 7800, youngs_modulus: 2.0e11, poisson_ratio: 0.3, friction: 0.3, restitution: 0.3}
particles:
  - name: powder
    material: powder
    region: {lower: [0, 0, 0.05e-3], upper: [0.6e-3, 0.6e-3, 1.1e-3]}
    count: 300
    diameter: {distribution: normal, mean: 50e-6, std: 5e-6, min: 40e-6, max: 60e-6}
    seed: 7
walls:
  - {name: plate, type: plane, point: [0, 0, 0], normal: [0, 0, 1], material: plate}
time:
  end: 0.04
phases:
  static: {stop: false}
output:
  interval: 1e-3
  vtk_interval: 0.02
