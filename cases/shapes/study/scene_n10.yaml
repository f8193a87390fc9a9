# Issue 10 study (docs/accuracy.md, "Sub-spheres per body"), N = 10 sub-spheres per body: a small
# heated-plate spreading run derived from cases/heated_plate_spreading/scene_short.yaml.
# Made by generate.sh from scene.yaml.in: edit that, not the scene_nNN.yaml files.
# Differences to scene_short.yaml:
#  - the coupled FEM substrate is replaced by the plane wall `plate` held at 430 K (no fused block);
#  - much less powder: 0.06 mm^3 of union volumes (about 530 bodies), in a 0.6 mm x 0.75 mm x
#    0.75 mm region (5.6x the bulk volume), settled for at most 0.03 s;
#  - clumps of three PA12 mixture shapes (pa12_01, pa12_04, pa12_07 of cases/shapes/README.md),
#    N = 10 sub-spheres each (n10/), in equal number fractions, all of CONSTANT volume-equivalent
#    diameter 60 um (not the PA2200 table: cheaper, and no tiny sub-spheres setting the step);
#  - the blade travels 1.5 mm (0.03 s at 50 mm/s), the layer is analysed over x = 0.2-1.4 mm;
#    the run ends at t = 0.07 s at the latest.
# Same: domain width (periodic 0.75 mm), gap 100 um, blade, materials, contact models, heat models.
#   build/pulvis run cases/shapes/study/scene_n10.yaml --out out/study_n10 --no-vtk
pulvis: 1
title: "Issue 10: PA12 clumps of 10 sub-spheres (three shapes, d_eq = 60 um) spread over a 430 K plate wall, 1.5 mm layer"

domain:
  lower: [-0.5e-3, 0.0, -0.1e-3]
  upper: [2.5e-3, 0.75e-3, 1.0e-3]
  periodic: [false, true, false]

gravity: [0, 0, -9.81]

heat:
  gas:
    temperature: 393
    h: 10
  radiation:
    background_temperature: 393
  contact_radius_exponent: 0.3333
  softening:
    alpha: 2
    melting_temperature: 451
    width: 20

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
    heat_capacity: 1200
    thermal_conductivity: 0.24
    emissivity: 0.9
    real_youngs_modulus: 1.7e9
  steel:
    density: 7850
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    friction: 0.5
    rolling_friction: 0.1
    restitution: 0.5
    restitution_speed: 0.1
    restitution_diameter: 56e-6
    heat_capacity: 500
    thermal_conductivity: 16

templates:
  - {name: pa12_01, file: n10/pa12_01.txt}
  - {name: pa12_04, file: n10/pa12_04.txt}
  - {name: pa12_07, file: n10/pa12_07.txt}

particles:
  - name: powder
    material: pa12
    templates: [pa12_01, pa12_04, pa12_07]
    region:
      lower: [0.02e-3, 0.0, 0.0]
      upper: [0.62e-3, 0.75e-3, 0.75e-3]
    bulk_volume: 0.06e-9
    diameter: {distribution: constant, value: 60e-6}
    seed: 1
    temperature: 393

walls:
  - name: plate                    # the heated build plate, held at 430 K (instead of the substrate)
    type: plane
    point: [0, 0, 0]
    normal: [0, 0, 1]
    material: steel
    temperature: 430
  - name: blade
    type: box
    lower: [-0.3e-3, -0.1e-3, 0.1e-3]   # 100 um gap
    upper: [0.0, 0.85e-3, 0.95e-3]
    material: steel
    motion:
      - type: linear
        velocity: [0.05, 0, 0]
        start: 0
        stop: 0.03                       # 1.5 mm of travel

analysis:
  packing: {x: [0.2e-3, 1.4e-3], bins: 6, height: 100e-6}

time:
  end: 0.07
  step: auto

phases:
  settle:
    max_time: 0.03
    kinetic_energy_per_particle: 1e-16
  static:
    kinetic_energy_per_particle: 1e-16

output:
  interval: 1e-3
  vtk_interval: 0
