#!/usr/bin/env python3
"""Packing density and roughness of a spread layer of clumps, from a run's final_particles.csv
(the sub-spheres, `x,y,z,r` columns), counting the UNION of the sub-spheres (overlaps once).

  layer.py FINAL_PARTICLES.CSV [x0 x1 width height h]   (defaults: the study's 0.2e-3 1.4e-3 0.75e-3 100e-6 4e-6)

The layer box is x0 <= x < x1, 0 <= y < width (periodic), 0 <= z < height. It is cut into square
columns of side h in x and y; in each column (at its centre line) every sub-sphere covers an exact
z interval, marked on a 0.5 um z grid, so overlapping sub-spheres count once.
  packing density = covered volume inside the box / box volume
  roughness Sq    = RMS deviation of the surface height over the columns, the surface height of a
                    column being the top of the highest sub-sphere over its centre line (0 where the
                    plate is bare), over all heights (not clipped to the box).
Prints: packing_density roughness_m mean_height_m
"""
import csv
import math
import sys

path = sys.argv[1]
x0, x1, width, height, h = (float(v) for v in (sys.argv[2:7] or (0.2e-3, 1.4e-3, 0.75e-3, 100e-6, 4e-6)))
dz = 0.5e-6
nx, ny, nz = round((x1 - x0) / h), round(width / h), round(height / dz)
hy = width / ny
cover = bytearray(nx * ny * nz)
top = [0.0] * (nx * ny)
with open(path) as f:
    rows = csv.DictReader(line for line in f if not line.startswith('#'))
    for row in rows:
        x, y, z = float(row['x']), float(row['y']), float(row['z'])
        r = float(row['r']) if 'r' in row else 0.5 * float(row['d'])
        if x + r < x0 or x - r >= x1:
            continue
        for ix in range(max(0, math.ceil((x - r - x0) / h - 0.5)), min(nx, math.floor((x + r - x0) / h - 0.5) + 1)):
            cx = x0 + (ix + 0.5) * h - x
            jy0 = math.ceil((y - r) / hy - 0.5)
            jy1 = math.floor((y + r) / hy - 0.5)
            for jy in range(jy0, jy1 + 1):
                cy = (jy + 0.5) * hy - y
                q = r * r - cx * cx - cy * cy
                if q < 0:
                    continue
                s = math.sqrt(q)
                col = ix * ny + (jy % ny)
                if z + s > top[col]:
                    top[col] = z + s
                k0, k1 = max(0, math.ceil((z - s) / dz - 0.5)), min(nz, math.floor((z + s) / dz - 0.5) + 1)
                if k1 > k0:
                    base = col * nz
                    cover[base + k0:base + k1] = b'\x01' * (k1 - k0)
density = sum(cover) / len(cover)
mean = sum(top) / len(top)
sq = math.sqrt(sum((t - mean) ** 2 for t in top) / len(top))
print(f"{density:.5f} {sq:.4e} {mean:.4e}")
