# Accuracy study scene (tests/accuracy/run_accuracy.py): a reduced heated-plate blade spreading,
# thermally coupled with the FEM substrate. The chapter's thermal setup (scene_thermal.yaml) on a
# strip small enough to be run dozens of times: PA12-like spheres (~50 um) at 393 K settle onto a
# steel plate that starts at 430 K and whose bottom is held at 430 K (the heater), a blade spreads
# them with a 100 um gap at 50 mm/s, then the layer rests on the plate until t_end. Heat: contact
# conduction only (no gas, no radiation), so the temperature rise of the powder is the plate's heat.
# E0* = 1e4 Pa soft particles as in the blade case, conduction with the contact radius of the
# real modulus, E*(T) softening with alpha = 2.
# Settings the study sweeps: coupling.macro_step, time.step, substrate.mesh.cells /
# substrate.mesh.top_refinement.levels. The settle phase has a fixed length (its kinetic-energy
# threshold is never met), so the blade starts at the same time in every run.
pulvis: 1
title: "Accuracy study: coupled heated-plate spreading, 1.0 x 0.3 mm strip, alpha = 2, E0* = 1e4 Pa"

domain:
  lower: [-0.4e-3, 0.0, -0.05e-3]
  upper: [1.6e-3, 0.3e-3, 1.2e-3]
  periodic: [false, true, false]

gravity: [0, 0, -9.81]

heat:
  contact_radius_exponent: 0.3333
  softening:
    alpha: 2
    melting_temperature: 451
    width: 20

contact:
  normal: hertz_viscoelastic
  rolling: elastic_plastic
  max_overlap_fraction: 0.8

materials:
  pa12:
    density: 1010
    youngs_modulus: 1.68e4       # E0* = 1.0e4 Pa for a PA12 pair
    poisson_ratio: 0.4
    friction: 0.5
    rolling_friction: 0.1
    restitution: 0.5
    restitution_speed: 0.1
    restitution_diameter: 50e-6
    heat_capacity: 1200
    thermal_conductivity: 0.24
    real_youngs_modulus: 1.7e9
  steel:
    density: 7850
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    friction: 0.5
    rolling_friction: 0.1
    restitution: 0.5
    restitution_speed: 0.1
    restitution_diameter: 50e-6
    heat_capacity: 500
    thermal_conductivity: 16

particles:
  - name: powder
    material: pa12
    region:                      # in front of the blade
      lower: [0.01e-3, 0.0, 0.0]
      upper: [0.7e-3, 0.3e-3, 1.1e-3]
    count: 1000
    diameter: {distribution: normal, mean: 50e-6, std: 5e-6, min: 40e-6, max: 60e-6}
    seed: 1
    temperature: 393

walls:
  - name: plate
    type: plane
    point: [0, 0, 0]
    normal: [0, 0, 1]
    material: steel              # no temperature: the substrate supplies it
  - name: blade
    type: box
    lower: [-0.3e-3, -0.1e-3, 0.1e-3]   # bottom edge 100 um above the plate: the gap
    upper: [0.0, 0.4e-3, 1.1e-3]
    material: steel
    motion:
      - {type: linear, velocity: [0.05, 0, 0], start: 0, stop: 0.016}  # 0.8 mm of travel
  - {name: end_back, type: plane, point: [-0.4e-3, 0, 0], normal: [1, 0, 0], material: steel}
  - {name: end_front, type: plane, point: [1.6e-3, 0, 0], normal: [-1, 0, 0], material: steel}

substrate:
  materials:
    steel: {conductivity: 16, density: 8000, heat_capacity: 500}
  mesh:
    lower: [-0.4e-3, 0.0, -0.5e-3]
    upper: [1.6e-3, 0.3e-3, 0.0]
    cells: [20, 3, 5]            # 100 um cells
    material: steel
  initial_temperature: 430
  boundaries:
    - {faces: [bottom], type: dirichlet, temperature: 430}
    - {faces: [top], type: coupled}

coupling:
  wall: plate
  macro_step: 1e-3

time:
  end: 0.15
  step: auto

phases:
  settle:
    max_time: 0.03
    kinetic_energy_per_particle: 1e-30
  static:
    stop: false

output:
  interval: 1e-3
  vtk_interval: 0
