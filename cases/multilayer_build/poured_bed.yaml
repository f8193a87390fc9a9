# The bulk packing of a poured bed of the multilayer case's powder (scene.yaml): the same PA12
# spheres, PSD and contact law, poured onto the plate in a cell periodic in x and y (no side
# walls) and left to come to rest, without heat (the packing does not depend on it here). The
# packing is measured in boxes that keep two d90 (about 0.16 mm) from the plate and from the bed's
# top. The plateau of the build's deposited packing beside the part is compared with it in
# README.md ("Against a poured bed").
#   build/pulvis run cases/multilayer_build/poured_bed.yaml --out out/poured_bed [--set particles.0.seed=2]
pulvis: 1
title: "Poured bed of the multilayer case's PA12 spheres: bulk packing"

domain:
  lower: [0.0, 0.0, -0.1e-3]
  upper: [0.75e-3, 0.75e-3, 2.6e-3]
  periodic: [true, true, false]

gravity: [0, 0, -9.81]

contact:
  normal: hertz
  damping: viscoelastic
  rolling: elastic_plastic
  max_overlap_fraction: 0.8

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

particles:
  - name: powder
    material: pa12
    region:                        # a loose cloud 2.4 mm high over the whole cell
      lower: [0.0, 0.0, 0.05e-3]
      upper: [0.75e-3, 0.75e-3, 2.45e-3]
    # 0.22 mm^3 of grains: a bed of about 0.65 mm at a packing of 0.6
    bulk_volume: 0.22e-9
    diameter:
      distribution: table
      file: ../heated_plate_spreading/pa12_psd.csv
      unit: um
      basis: volume
      min: 25e-6
    seed: 1

walls:
  - {name: plate, type: plane, point: [0, 0, 0], normal: [0, 0, 1], material: steel}

analysis:
  boxes:                           # the bulk: 0.16 mm above the plate, three slabs of 0.1 mm
    - {name: bulk_1, lower: [0, 0, 0.16e-3], upper: [0.75e-3, 0.75e-3, 0.26e-3]}
    - {name: bulk_2, lower: [0, 0, 0.26e-3], upper: [0.75e-3, 0.75e-3, 0.36e-3]}
    - {name: bulk_3, lower: [0, 0, 0.36e-3], upper: [0.75e-3, 0.75e-3, 0.46e-3]}

time:
  end: 0.5
  step: auto

phases:
  static:
    kinetic_energy_per_particle: 1e-16

output:
  interval: 5e-3
  vtk_interval: 0
