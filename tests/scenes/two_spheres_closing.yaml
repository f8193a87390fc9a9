# Two 50 um spheres closing at 4 mm/s each, without gravity or walls, default phases: their kinetic
# energy (5.4e-16 J per particle) is below the default static threshold (1e-15 J) from the start.
# They touch after (200 - 50) um / 8 mm/s = 18.75 ms and part again. The run must not stop as
# "static" before they touch (they are not at rest); it goes on to time.end and says that the
# powder never moved above the threshold (tests/cli/test_static.sh).
pulvis: 1
title: "Two spheres closing below the static threshold"
domain:
  lower: [-0.5e-3, -0.1e-3, -0.1e-3]
  upper: [0.5e-3, 0.1e-3, 0.1e-3]
gravity: [0, 0, 0]
materials:
  powder: {density: 1000, youngs_modulus: 1.0e6, poisson_ratio: 0.3, restitution: 0.5, restitution_diameter: 50e-6}
particles:
  - {name: pair, material: powder, file: two_spheres_closing.csv}
time:
  end: 0.03
output:
  interval: 1e-3
  vtk_interval: 0
