# cases/multilayer_build/scene.yaml with the chapter's multisphere PA12 (the clump variant): the
# ten shapes of cases/shapes/pa12_mix (ten sub-spheres each, equal number fractions), each body
# scaled to a volume-equivalent diameter from the same PA2200-like table, 0.12 mm^3 of union
# volume a dose. Everything else (chamber, part, blade, substrate, heat, ten 100 um layers) is
# scene.yaml's, but for the overflow's edge 100 um below the recoating plane (build.chamber.
# overflow_drop: flush with the blade's lower face, a clump's sub-sphere was squeezed there in
# layer 3). The step is the heated-plate clump case's (cases/heated_plate_spreading/
# scene_clumps.yaml: 2.5 times the automatic step, within the spread of two seeds there).
# Run so far (docs/build.md, "Still to come"): layers 1-2 on two ranks, about 4.5 min each, and
# layer 3 with the drop; the whole build is not yet measured.
#   mpirun -np 2 build/pulvis run cases/multilayer_build/scene_clumps.yaml --out out/multilayer_clumps
pulvis: 1
title: "Multilayer build: ten 100 um layers of PA12 clumps (ten shapes) over a growing part on a steel plate heated to 430 K, v = 50 mm/s"

domain:
  lower: [-1.0e-3, 0.0, -0.1e-3]   # the plate surface is z = 0; a particle below -0.1 mm is removed
  upper: [1.7e-3, 0.75e-3, 2.4e-3] # powder pushed over the chamber's far wall leaves the run here
  periodic: [false, true, false]

gravity: [0, 0, -9.81]

heat:
  # Build-chamber gas (nitrogen) at the powder's temperature, 393 K. Convection is kept with a
  # given h of natural-convection size, 10 W/(m^2 K) on every particle's surface, NOT with
  # Ranz-Marshall: at the spreading speeds Re << 1 and Ranz-Marshall gives its conduction limit
  # Nu = 2, h = 2 k_gas/d ~ 1100 W/(m^2 K) for d = 56 um, i.e. every particle sits in an unbounded
  # gas held at 393 K (time constant ~10 ms). In a packed bed on a 430 K plate the gas in the pores
  # is close to the local solid temperature (it conducts plate heat INTO the powder, a route this
  # model does not have), so that sink would take away nearly all the heat the plate gives the
  # powder and pin the layer at 393 K (measured in README.md). h = 10 is representative.
  gas:
    temperature: 393
    h: 10
  radiation:
    background_temperature: 393    # chamber walls / the powder heater set point
  contact_radius_exponent: 0.3333  # quasi-static contacts: a_real = a_sim (E_real/E_sim)^(-1/3)
  softening:                       # E*(T) of Luding et al. (2005), as in the chapter
    alpha: 2
    melting_temperature: 451
    width: 20

contact:
  normal: hertz       # Brilliantov/Mueller viscoelastic Hertz, as in the chapter
  damping: viscoelastic
  rolling: elastic_plastic
  # With E0* = 1e4 Pa a stack of two particles higher than the 100 um gap, caught under the
  # blade's lower face, is squeezed far beyond small-strain Hertz before it rolls out (the blade is
  # kinematic). Such a jam is physics of this soft model, not a numerical instability; the run
  # stops only beyond 80 % of the smaller radius, where particles would start to pass through.
  max_overlap_fraction: 0.8

materials:
  pa12:
    density: 1010                  # kg/m^3
    youngs_modulus: 1.68e4         # E* = E / (2 (1 - nu^2)) = 1.0e4 Pa for a PA12 pair (chapter's E0*)
    poisson_ratio: 0.4
    friction: 0.5
    rolling_friction: 0.1
    restitution: 0.5               # at 0.1 m/s for two 56 um particles; A follows from it
    restitution_speed: 0.1
    restitution_diameter: 56e-6
    heat_capacity: 1200            # J/(kg K), PA12 powder below its melting range
    thermal_conductivity: 0.24     # W/(m K)
    emissivity: 0.9
    real_youngs_modulus: 1.7e9     # conduction uses the contact radius of the real modulus
  steel:                           # the blade and the DEM side of the plate
    density: 7850
    youngs_modulus: 2.0e11
    poisson_ratio: 0.3
    friction: 0.5
    rolling_friction: 0.1
    restitution: 0.5
    restitution_speed: 0.1
    restitution_diameter: 56e-6
    heat_capacity: 500
    # The plate wall's spreading resistance H = 4 a k_p k_w / (k_p + k_w) uses this k everywhere,
    # also over the fused PA12 block (k 0.25 there would halve H): one material per wall.
    thermal_conductivity: 16

templates:
  - {name: pa12_01, file: ../shapes/pa12_mix/pa12_01.txt}
  - {name: pa12_02, file: ../shapes/pa12_mix/pa12_02.txt}
  - {name: pa12_03, file: ../shapes/pa12_mix/pa12_03.txt}
  - {name: pa12_04, file: ../shapes/pa12_mix/pa12_04.txt}
  - {name: pa12_05, file: ../shapes/pa12_mix/pa12_05.txt}
  - {name: pa12_06, file: ../shapes/pa12_mix/pa12_06.txt}
  - {name: pa12_07, file: ../shapes/pa12_mix/pa12_07.txt}
  - {name: pa12_08, file: ../shapes/pa12_mix/pa12_08.txt}
  - {name: pa12_09, file: ../shapes/pa12_mix/pa12_09.txt}
  - {name: pa12_10, file: ../shapes/pa12_mix/pa12_10.txt}

particles:
  - name: powder
    material: pa12
    templates: [pa12_01, pa12_02, pa12_03, pa12_04, pa12_05, pa12_06, pa12_07, pa12_08, pa12_09, pa12_10]
    region:                        # on the chamber's near wall (the dosing table), before the blade
      lower: [-0.9e-3, 0.0, 0.1e-3]
      upper: [-0.1e-3, 0.75e-3, 1.0e-3]
    # 0.12 mm^3 of grains a layer: twice what a 1.5 mm x 0.75 mm x 100 um layer holds at a
    # packing of 0.55 (0.062 mm^3); the rest is pushed over the far wall into the overflow
    bulk_volume: 0.12e-9
    diameter:                      # volume-equivalent; PA2200-like Q3 table (d50 = 56 um), cut at 25 um
      distribution: table
      file: ../heated_plate_spreading/pa12_psd.csv
      unit: um
      basis: volume
      min: 25e-6
    seed: 1
    temperature: 393               # chapter: T_part = 393 K

walls:
  - name: plate                    # the DEM side of the substrate's top surface (coupling.wall):
    type: plane                    # no temperature of its own, the substrate supplies it
    point: [0, 0, 0]
    normal: [0, 0, 1]
    material: steel
  - name: blade
    type: box
    lower: [-1.25e-3, -0.1e-3, 0.1e-3]  # bottom edge 100 um above the plate: the gap
    upper: [-0.95e-3, 0.85e-3, 2.3e-3]
    material: steel                     # adiabatic (no temperature)
    motion:
      - type: linear
        velocity: [0.05, 0, 0]           # 50 mm/s
        start: 0
        stop: 0.053                      # 2.65 mm: over the table, the build area and the far wall

substrate:
  materials:
    steel: {conductivity: 16, density: 8000, heat_capacity: 500}          # stainless build plate
    # the part fused in earlier layers (dense PA12), cooled somewhat below the plate
    pa12_fused: {conductivity: 0.25, density: 1010, heat_capacity: 1700, initial_temperature: 420}
  mesh:
    lower: [-1.0e-3, 0, -2.0e-3]   # the DEM domain's x and y extent, 2 mm thick
    upper: [1.7e-3, 0.75e-3, 0]    # top surface z = 0 = the plate wall
    cells: [22, 6, 16]             # about 125 um cells; the part's faces on cell faces
    material: steel
    blocks:                        # the part fused before, 0.5 mm deep, under the part's footprint
      - {material: pa12_fused, lower: [0.5e-3, 0, -0.5e-3], upper: [1.0e-3, 0.75e-3, 0]}
  initial_temperature: 430         # pre-heated plate (the block starts at its own 420 K)
  # Lumped heat capacity: no under/overshoot next to the particles' point deposits at the macro
  # step (~0.9 ms is far below rho c h^2 / k = 27 ms of the fused PA12 at h = 62.5 um).
  lumped_mass: true
  boundaries:
    - {faces: [bottom], type: dirichlet, temperature: 430}   # the heater (chapter: 430 K)
    - faces: [top]                 # where the particles touch; the exposed surface also loses
      type: coupled                # heat to the chamber (applied over the whole top, also under
      convection: {h: 10, gas_temperature: 393}    # the powder: an upper bound of that loss)
      radiation: {emissivity: 0.8, background_temperature: 393}
  # x_min, x_max, y_min, y_max: insulated (the plate continues beyond the strip)

coupling:
  wall: plate
  # 0.1 x the shorter of the substrate's mesh time h^2/alpha (steel at h = 62.5 um: 0.98 ms) and
  # the powder's wall time constant: 112 DEM steps, about 0.1 ms (docs/accuracy.md: error and cost).
  macro_step: auto
  # Amplification factor 3e-4 (`pulvis check`): the explicit scheme is stable with a wide margin.
  scheme: explicit

build:
  layers: 10
  layer_thickness: 100e-6
  spreader: blade
  lift: 0.3e-3
  return_speed: 0.2                # above the powder
  dwell: 0.005
  # The build area; the table before it, the overflow after, whose edge lies 100 um below the
  # recoating plane (flush with the blade's lower face, a clump's sub-sphere is squeezed there).
  chamber: {x: [0, 1.5e-3], overflow_drop: 100e-6}
  # The powder more than 3 layers under the top is frozen (held at rest, conducting): the
  # default, measured with spheres (docs/build.md, "Frozen powder").
  freeze_depth: 3
  part:                            # over the fused block, the full width of the strip
    lower: [0.5e-3, 0.0]
    upper: [1.0e-3, 0.75e-3]
    material: pa12_fused
    fusion_temperature: 460        # just above the melting range's end (451 K + 20 K width / 2)

analysis:
  # The window of layers.csv's measures (each layer's band, deposit, roughness): the build area
  # less 0.1 mm at each end. The final packing profile of summary.json is the bottom 100 um over
  # the plate (the first layer's place).
  packing: {x: [0.1e-3, 1.4e-3], bins: 8, height: 100e-6}

time:
  end: 2.0                         # the ten cycles end near 1.1 s; the run stops once static after
  step: 1.659e-6                   # the heated-plate clump case's (its comment there)

phases:
  settle:
    max_time: 0.08
    kinetic_energy_per_particle: 1e-16
  static:
    kinetic_energy_per_particle: 1e-16

output:
  interval: 1e-3                   # a series.csv row (written at macro-step ends)
  vtk_interval: 0.02               # particles, walls and substrate snapshots: about 55 over the build
