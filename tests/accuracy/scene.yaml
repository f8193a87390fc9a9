# Accuracy study scene (tests/accuracy/run_accuracy.py, report in docs/accuracy.md): a reduced
# heated-plate blade spreading, thermally coupled with the FEM substrate. The chapter's thermal
# setup (cases/blade_spreading/scene_thermal.yaml) on a strip small enough to be run dozens of
# times: 1000 PA12-like spheres (50 +- 5 um) at 393 K settle (0.03 s) in front of a blade onto a
# steel plate that starts at 430 K and whose bottom is held at 430 K (the heater); the blade then
# spreads them with a 100 um gap at 50 mm/s over 0.8 mm (0.016 s), pushing the surplus into a pile
# against the far end wall, and the powder rests on the plate until t = 0.12 s.
# The strip is 2.0 mm long (closed by adiabatic end walls, so no particle leaves and the mean
# temperature is always over the same 1000 particles) and 0.3 mm wide (periodic).
# Heat: contact conduction only (no gas, no radiation), so all the heat the powder gains comes
# from the plate. E0* = 1e4 Pa soft particles as in the blade case, conduction with the contact
# radius of the real modulus, E*(T) softening with alpha = 2.
# What the study sweeps: coupling.macro_step (default here: automatic), time.step (default
# auto), substrate.mesh.cells. The settle phase has a fixed length (its kinetic-energy threshold is
# never met), so the blade starts at t = 0.03 s in every run. About 15 s of CPU time as written.
pulvis: 1
title: "Accuracy study: coupled heated-plate spreading, 1000 PA12 spheres on a 2.0 x 0.3 mm steel strip, alpha = 2, E0* = 1e4 Pa"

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
  normal: hertz
  damping: viscoelastic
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
  wall: plate                    # macro_step: automatic by default; the study sets it

time:
  end: 0.1205                    # the study evaluates at 0.03, 0.06, 0.09, 0.12 s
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
