# Heat-up of the build plate alone: a 5 mm x 0.75 mm x 2 mm steel plate with a block of fused PA12
# (the part of earlier layers) below the powder bed, heated from below from 393 K to 430 K over
# 1 s; its top loses heat by convection to the chamber gas and by radiation. The substrate model
# only (no particles): `pulvis run cases/plate_heatup/scene.yaml`.
pulvis: 1
substrate:
  materials:
    steel: {conductivity: 16, density: 8000, heat_capacity: 500}
    pa12_fused: {conductivity: 0.25, density: 1010, heat_capacity: 1700, initial_temperature: 420}
  mesh:
    lower: [0, 0, -0.002]
    upper: [0.005, 0.00075, 0]
    cells: [20, 3, 8]
    material: steel
    blocks:
      - {material: pa12_fused, lower: [0.00125, 0, -0.001], upper: [0.00375, 0.00075, 0]}
    top_refinement: {levels: 1, depth: 0.0005}
  initial_temperature: 393
  time: {scheme: backward_euler, step: 5e-3, output_interval: 0.1}
  boundaries:
    - {faces: [bottom], type: dirichlet, schedule: {times: [0, 1], temperatures: [393, 430]}}
    - faces: [top]
      type: coupled
      convection: {h: 10, gas_temperature: 393}
      radiation: {emissivity: 0.8, background_temperature: 393}
time:
  end: 2.0
