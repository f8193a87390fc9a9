# Blade spreading of the chapter's four powders S1-S4 and of spheres (cases/shapes/README.md):
# the powder-shape study of Nasato et al. as the chapter reports it (roughness and packing density
# of the spread layer against the recoating speed, 50 / 150 / 250 mm/s). Everything but the powder
# is cases/blade_spreading/scene.yaml (0.75 mm periodic strip, 5 mm layer, 100 um gap, E0* = 1e4
# Pa, viscoelastic Hertz-Mindlin, elastic-plastic rolling resistance). The powder: 0.7 mm^3 of
# bodies of ONE template (default s3_pa12), scaled to the PA2200-like volume-equivalent diameter
# distribution. Pick the shape and the speed on the command line; run_study.sh runs all fifteen:
#   ./build/pulvis run cases/shapes/blade/scene.yaml --set particles.0.templates=[s1_pa11] \
#       --set walls.1.motion.0.velocity=[0.15,0,0] --set walls.1.motion.0.stop=0.0367
pulvis: 1
title: "Blade spreading of shaped PA12 powder (S1-S4 or spheres), E0* = 1e4 Pa"

domain:
  lower: [-0.5e-3, 0.0, -0.1e-3]
  upper: [6.5e-3, 0.75e-3, 2.4e-3]
  periodic: [false, true, false]

gravity: [0, 0, -9.81]

contact:
  normal: hertz     # Brilliantov/Müller viscoelastic Hertz, as in the chapter
  damping: viscoelastic
  rolling: elastic_plastic
  # With E0* = 1e4 Pa a stack of two particles higher than the 100 um gap, caught under the
  # blade's lower face, is squeezed far beyond small-strain Hertz before it rolls out (the blade is
  # kinematic). Such a jam is physics of this soft model, not a numerical instability; the run
  # stops only beyond 80 % of the smaller radius, where particles would start to pass through.
  max_overlap_fraction: 0.8

materials:
  pa12:
    density: 1010                # kg/m^3
    youngs_modulus: 1.68e4       # E* = E / (2 (1 - nu^2)) = 1.0e4 Pa for a PA12 pair (chapter's E0*)
    poisson_ratio: 0.4
    friction: 0.5
    rolling_friction: 0.1
    restitution: 0.5             # at 0.1 m/s for two 56 um particles; A follows from it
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
  - {name: s1_pa11, file: ../s1_pa11.txt}
  - {name: s2_pa11_rounded, file: ../s2_pa11_rounded.txt}
  - {name: s3_pa12, file: ../s3_pa12.txt}
  - {name: s4_pa12, file: ../s4_pa12.txt}
  - {name: sphere, file: ../sphere.txt}

particles:
  - name: powder
    material: pa12
    templates: [s3_pa12]
    region:                      # in front of the blade
      lower: [0.02e-3, 0.0, 0.0]
      upper: [2.6e-3, 0.75e-3, 1.8e-3]
    bulk_volume: 0.7e-9          # m^3 = 0.7 mm^3
    diameter:
      distribution: table
      file: ../../blade_spreading/pa12_psd.csv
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
    lower: [-0.3e-3, -0.1e-3, 0.1e-3]   # bottom edge 100 um above the plate: the gap
    upper: [0.0, 0.85e-3, 2.3e-3]
    material: steel
    motion:
      - type: linear
        velocity: [0.05, 0, 0]           # 50 mm/s
        start: 0
        stop: 0.11                       # 5.5 mm of travel

time:
  end: 1.0                        # t_max of the chapter; the run stops earlier once static
  step: auto

phases:
  settle:
    max_time: 0.08
    kinetic_energy_per_particle: 1e-16
  static:
    kinetic_energy_per_particle: 1e-16

output:
  interval: 1e-3
  vtk_interval: 5e-3

analysis:
  packing: {x: [0.5e-3, 4.5e-3], bins: 16, height: 100e-6}   # the layer behind the blade's start
