# Heated-plate spreading with multisphere PA12: the chapter's thermal case as the chapter ran it,
# with clumps of ten different irregular shapes (ten sub-spheres each) instead of spheres.
# (Chapter: "Simulation of powder spreading of multisphere particles with thermal properties".)
#
# Everything but the particles is scene.yaml: the 0.75 mm periodic strip, the 5 mm layer, the
# 100 um gap, the blade at 50 mm/s, the powder at 393 K over the coupled steel plate heated to
# 430 K with its fused PA12 block, E*(T) with alpha = 2, t_max = 1 s. The powder: bulk volume
# 0.7 mm^3 of union volumes, the ten templates of cases/shapes/pa12_mix/ (generated with
# `pulvis clump` from the superquadrics in cases/shapes/README.md) in equal number fractions, each
# body scaled to a volume-equivalent diameter drawn from the same PA2200-like distribution.
# About 11000 bodies, 113000 sub-spheres; the step is set by the smallest bodies' contacts
# (6.6e-7 s, docs/clumps.md "Time step"; 3e5 steps until the powder is static near 0.2 s).
# Measured on a 2-core machine, two ranks (mpirun -np 2, the bodies spread over them), at the
# step below: about 220 steps/s while the powder falls, 110-120 in the dense bed (37 000
# contacts), 490 once most of the powder has left over the far end; static at t = 0.193 s after
# 14 min 40 s (116 280 steps; a PULVIS_NATIVE=ON build: t = 0.191 s after 14 min 23 s;
# docs/verification.md, "Squeezes, deep contacts and the step's damping").
# For a first look, end it early (--set time.end=0.1) or thin the powder
# (--set particles.0.bulk_volume=0.2e-9).
#
#   mpirun -np 2 ./build/pulvis run cases/heated_plate_spreading/scene_clumps.yaml
pulvis: 1
title: "Heated-plate spreading, PA12 clumps (ten shapes of ten sub-spheres) at 393 K over a steel plate heated to 430 K with a fused PA12 block, alpha = 2, E0* = 1e4 Pa, v = 50 mm/s"

domain:
  lower: [-0.5e-3, 0.0, -0.1e-3]   # the plate surface is z = 0; a particle below -0.1 mm is removed
  upper: [6.5e-3, 0.75e-3, 2.4e-3] # particles pushed past x = 6.5 mm leave the bed and are removed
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
  # kinematic). The run stops only beyond 80 % of the smaller radius, where particles would start
  # to pass through; from half of that the contacts' stiff core resists (contact.core, default),
  # and the damping limit (contact.damping_limit, default) keeps the light bodies' dashpots
  # within what this step integrates (docs/clumps.md, "The squeeze that was a damping
  # instability").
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
    region:                        # in front of the blade
      lower: [0.02e-3, 0.0, 0.0]
      upper: [2.6e-3, 0.75e-3, 1.8e-3]
    bulk_volume: 0.7e-9            # m^3 = 0.7 mm^3 (chapter): a 5 mm x 0.75 mm x 100 um layer and more
    diameter:                      # volume-equivalent; PA2200-like Q3 table (d50 = 56 um), cut at 25 um
      distribution: table
      file: pa12_psd.csv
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
    lower: [-0.3e-3, -0.1e-3, 0.1e-3]   # bottom edge 100 um above the plate: the gap
    upper: [0.0, 0.85e-3, 2.3e-3]
    material: steel                     # adiabatic (no temperature)
    motion:
      - type: linear
        velocity: [0.05, 0, 0]           # 50 mm/s
        start: 0
        stop: 0.11                       # 5.5 mm of travel

substrate:
  materials:
    steel: {conductivity: 16, density: 8000, heat_capacity: 500}          # stainless build plate
    # the part fused in earlier layers (dense PA12), cooled somewhat below the plate
    pa12_fused: {conductivity: 0.25, density: 1010, heat_capacity: 1700, initial_temperature: 420}
  mesh:
    lower: [-0.5e-3, 0, -2.0e-3]   # the DEM domain's x and y extent, 2 mm thick
    upper: [6.5e-3, 0.75e-3, 0]    # top surface z = 0 = the plate wall
    cells: [28, 3, 8]              # 250 um cells; the block's faces lie on cell faces
    material: steel
    blocks:                        # below the middle of the layer, 0.5 mm deep, the full width
      - {material: pa12_fused, lower: [2.0e-3, 0, -0.5e-3], upper: [4.0e-3, 0.75e-3, 0]}
    # 125 um cells in the top 0.5 mm, 62.5 um (about one d50) in the top 0.25 mm:
    # 6552 cells, 8839 dofs (Q1)
    top_refinement: {levels: 2, depth: 0.5e-3}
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

analysis:
  # Packing density of the final layer along x (summary.json): the 100 um layer between the
  # blade's start and the end of the bed at x = 5.0 mm (particles beyond are not analysed),
  # in 0.25 mm bins.
  packing: {x: [0.0, 5.0e-3], bins: 20, height: 100e-6}

time:
  end: 1.0                         # t_max of the chapter; the run stops earlier once static
  # 2.5 times the automatic step (6.64e-7 s: 30 steps per contact of the smallest body's
  # smallest sub-sphere, head-on at twice the free-fall speed over the domain, 0.44 m/s): 12 steps
  # per such contact, 0.115 Rayleigh times, within the stable bound of 1.99e-6 s. The run takes
  # 40 % of the steps; its packing, heat and temperatures against the automatic step's are within
  # the spread between two seeds (docs/accuracy.md, "The clump case's step"). `step: auto` gives
  # the automatic step.
  step: 1.659e-6

phases:
  settle:
    max_time: 0.08
    kinetic_energy_per_particle: 1e-16
  static:
    kinetic_energy_per_particle: 1e-16

output:
  interval: 1e-3                   # a series.csv row (written at macro-step ends)
  vtk_interval: 5e-3               # particles, blade, plate and substrate snapshots
