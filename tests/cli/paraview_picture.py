#!/usr/bin/env python3
"""Checks a picture that ParaView drew of a Pulvis run against the run's own data.

    paraview_picture.py OUTDIR IMAGE.png

For each thing the picture must show, points on it are projected with the camera of the run's
state file (open_in_paraview.pvsm) and the pixel there is compared with the colour it must have:

  particles  the colour of each particle's temperature (or speed) on the state's colour map,
             at the centres of the particles of the last frame
  substrate  the colour of the substrate's temperature, probed from its last frame, on the front
             face (y = its lowest y) and on the top face (the build plate) where no particle is in
             front
  blade      unlike the background and grey (a semi-transparent grey surface over it), on the
             upper part of the blade's front face, clear of particles and substrate; and the
             background just above the blade
  background the background colour in the top left corner

A colour on a colour map matches when the angle between the RGB vectors is below 12 degrees and
the pixel is not dark: shading (diffuse, ambient) scales a colour, it does not turn it. Reads with
VTK's Python (python3-vtk9, the build environment's), not ParaView's; the colour map is rebuilt
from the state's points in the diverging colour space, as ParaView builds it. Exit 0 when every
check passes, 1 otherwise, printing each check.
"""
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersCore import vtkProbeFilter
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPUnstructuredGridReader
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction

MAX_ANGLE_DEG = 12.0


def last_frame(pvd):
    root = ET.parse(pvd).getroot()
    sets = root.find('Collection').findall('DataSet')
    last = max(sets, key=lambda d: float(d.get('timestep')))
    return os.path.join(os.path.dirname(pvd), last.get('file'))


def read(path):
    reader = vtkXMLPUnstructuredGridReader() if path.endswith('.pvtu') else vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


class State:
    """The camera, colour maps and displays of open_in_paraview.pvsm."""

    def __init__(self, path):
        root = ET.parse(path).getroot().find('ServerManagerState')
        self.proxies = {p.get('id'): p for p in root.findall('Proxy')}

    def values(self, proxy, name):
        for prop in proxy.findall('Property'):
            if prop.get('name') == name:
                out = {}
                for e in prop:
                    if e.tag == 'Element':
                        out[int(e.get('index'))] = e.get('value')
                    elif e.tag == 'Proxy':
                        out[len(out)] = e.get('value')
                return [out[k] for k in sorted(out)]
        return []

    def of_type(self, type_name):
        return [p for p in self.proxies.values() if p.get('type') == type_name]

    def camera(self):
        view = self.of_type('RenderView')[0]
        vec = lambda name: np.array([float(v) for v in self.values(view, name)])
        return vec('CameraPosition'), vec('CameraFocalPoint'), vec('CameraViewUp'), \
            float(self.values(view, 'CameraViewAngle')[0])

    def display_of(self, file_part):
        """(display, colour array, colour map) of the series whose file name contains file_part."""
        for d in self.of_type('GeometryRepresentation') + self.of_type('UnstructuredGridRepresentation'):
            reader = self.proxies[self.values(d, 'Input')[0]]
            if file_part in self.values(reader, 'FileName')[0]:
                colour = self.values(d, 'ColorArrayName')
                lut = self.values(d, 'LookupTable')
                return d, (colour[4] if len(colour) > 4 else ''), \
                    (self.colour_map(self.proxies[lut[0]]) if lut else None)
        raise KeyError(file_part)

    def colour_map(self, lut):
        points = [float(v) for v in self.values(lut, 'RGBPoints')]
        ctf = vtkColorTransferFunction()
        ctf.SetColorSpaceToDiverging()
        for k in range(0, len(points), 4):
            ctf.AddRGBPoint(*points[k:k + 4])
        return lambda value: np.array(ctf.GetColor(value)) * 255.0


class Picture:
    def __init__(self, png, camera):
        reader = vtkPNGReader()
        reader.SetFileName(png)
        reader.Update()
        image = reader.GetOutput()
        w, h, _ = image.GetDimensions()
        scalars = vtk_to_numpy(image.GetPointData().GetScalars())
        self.rgb = scalars[:, :3].reshape(h, w, 3).astype(float)  # row 0 is the bottom row
        self.w, self.h = w, h
        position, focal, up, angle = camera
        self.position = position
        self.forward = (focal - position) / np.linalg.norm(focal - position)
        self.right = np.cross(self.forward, up)
        self.right /= np.linalg.norm(self.right)
        self.up = np.cross(self.right, self.forward)
        self.tan = math.tan(math.radians(angle) / 2)  # the view angle is vertical

    def project(self, x):
        """(column, row from the bottom, pixels per metre at x) of world point x, or None."""
        v = np.asarray(x) - self.position
        depth = v @ self.forward
        if depth <= 0:
            return None
        scale = self.h / 2 / (depth * self.tan)
        col = self.w / 2 + (v @ self.right) * scale
        row = self.h / 2 + (v @ self.up) * scale
        if not (0 <= col < self.w and 0 <= row < self.h):
            return None
        return col, row, scale

    def pixel(self, col, row):
        return self.rgb[int(row), int(col)]


def matches(pixel, expected):
    if np.linalg.norm(pixel) < 40:  # too dark to judge a hue
        return False
    cos = pixel @ expected / (np.linalg.norm(pixel) * np.linalg.norm(expected) + 1e-12)
    return math.degrees(math.acos(min(1.0, cos))) < MAX_ANGLE_DEG


class Checks:
    def __init__(self):
        self.failed = 0

    def report(self, name, passed, total, need):
        share = passed / total if total else 0.0
        ok = total > 0 and share >= need
        self.failed += 0 if ok else 1
        if need == 1.0 and total == 1:
            print('%s: %s' % ('ok' if ok else 'FAIL', name))
            return
        print('%s: %s %d of %d points match (%.0f %%, need %.0f %%)'
              % ('ok' if ok else 'FAIL', name, passed, total, 100 * share, 100 * need))


def main():
    out_dir, png = sys.argv[1], sys.argv[2]
    state = State(os.path.join(out_dir, 'open_in_paraview.pvsm'))
    picture = Picture(png, state.camera())
    checks = Checks()

    particles = read(last_frame(os.path.join(out_dir, 'particles.pvd')))
    x = vtk_to_numpy(particles.GetPoints().GetData())
    r = vtk_to_numpy(particles.GetPointData().GetArray('radius'))
    _, array, particle_colour = state.display_of('particles.pvd')
    values = vtk_to_numpy(particles.GetPointData().GetArray(array))
    discs = []  # each particle's disc on the picture, to keep other checks clear of them
    for xi, ri in zip(x, r):
        p = picture.project(xi)
        if p:
            discs.append((p[0], p[1], ri * p[2] + 1.5))
    discs = np.array(discs) if discs else np.zeros((0, 3))

    def clear_of_particles(p):
        return not np.any((discs[:, 0] - p[0]) ** 2 + (discs[:, 1] - p[1]) ** 2 < discs[:, 2] ** 2)

    # Particles: the nearest particle at a centre's pixel may be another one, of a similar colour
    # in a settled layer; half of them must match.
    passed = total = 0
    for xi, value in zip(x, values):
        p = picture.project(xi)
        if p:
            total += 1
            passed += matches(picture.pixel(p[0], p[1]), particle_colour(value))
    checks.report('particles (by %s)' % array, passed, total, 0.5)
    # The colour map holds the last frame's values (it is fixed over the series, not rescaled).
    lut_points = [float(v) for v in state.values(
        state.proxies[state.values(state.display_of('particles.pvd')[0], 'LookupTable')[0]],
        'RGBPoints')]
    lut_lo, lut_hi = lut_points[0], lut_points[-4]
    covered = lut_lo <= values.min() + 1e-9 and np.percentile(values, 99) <= lut_hi + 1e-9
    checks.report('colour map [%.4g, %.4g] holds the last frame (%.4g to %.4g)'
                  % (lut_lo, lut_hi, values.min(), values.max()), int(covered), 1, 1.0)

    # Substrate: its front and top faces, coloured by the temperature probed at each point.
    sub_pvd = os.path.join(out_dir, 'substrate', 'substrate.pvd')
    if os.path.isfile(sub_pvd):
        field = read(last_frame(sub_pvd))
        lo, hi = np.array(field.GetBounds()[0::2]), np.array(field.GetBounds()[1::2])
        _, _, field_colour = state.display_of('substrate.pvd')
        eps = 1e-6 * (hi - lo).max()
        faces = {
            'substrate front face': [(xx, lo[1] + eps, zz) for xx in np.linspace(lo[0], hi[0], 40)[1:-1]
                                     for zz in np.linspace(lo[2], hi[2], 12)[1:-1]],
            'build plate (substrate top)': [(xx, yy, hi[2] - eps)
                                            for xx in np.linspace(lo[0], hi[0], 40)[1:-1]
                                            for yy in np.linspace(lo[1], hi[1], 8)[1:-1]],
        }
        for name, points in faces.items():
            pts = vtkPoints()
            for q in points:
                pts.InsertNextPoint(q)
            probe_input = vtkPolyData()
            probe_input.SetPoints(pts)
            probe = vtkProbeFilter()
            probe.SetInputData(probe_input)
            probe.SetSourceData(field)
            probe.Update()
            temperature = vtk_to_numpy(probe.GetOutput().GetPointData().GetArray('temperature'))
            passed = total = 0
            for q, t in zip(points, temperature):
                p = picture.project(q)
                # Clear of particles, and of the semi-transparent blade drawn over the plate.
                if p and clear_of_particles(p) and not in_blade(picture, out_dir, p):
                    total += 1
                    passed += matches(picture.pixel(p[0], p[1]), field_colour(t))
            checks.report(name, passed, total, 0.8)

    # Blade: the upper part of its front face.
    blade_pvd = os.path.join(out_dir, 'wall_blade.pvd')
    background = picture.pixel(2, picture.h - 3)
    if os.path.isfile(blade_pvd):
        blade = read(last_frame(blade_pvd))
        b = blade.GetBounds()
        passed = total = 0
        for xx in np.linspace(b[0], b[1], 8)[1:-1]:
            for zz in np.linspace(b[4] + 0.6 * (b[5] - b[4]), b[5], 6)[:-1]:
                p = picture.project((xx, b[2], zz))
                if p and clear_of_particles(p):
                    total += 1
                    px = picture.pixel(p[0], p[1])
                    unlike = np.linalg.norm(px - background) > 8
                    grey = px.max() - px.min() < 60
                    passed += unlike and grey
        checks.report('blade (grey, over the background)', passed, total, 0.8)
        above = [picture.project((xx, b[2], b[5] + 0.15 * (b[5] - b[4])))
                 for xx in np.linspace(b[0], b[1], 8)[1:-1]]
        clear = [np.linalg.norm(picture.pixel(p[0], p[1]) - background) < 6 for p in above if p]
        checks.report('background above the blade', sum(clear), len(clear), 0.8)

    # Background: ParaView's default, a dark blue-grey.
    grey_blue = background[2] > background[0] and background.max() < 140
    checks.report('background (top left corner, %s)' % background.astype(int).tolist(),
                  int(grey_blue), 1, 1.0)
    sys.exit(1 if checks.failed else 0)


_blade_cache = {}


def in_blade(picture, out_dir, p):
    """True if pixel p lies where the blade is drawn (its projected bounding box)."""
    if 'box' not in _blade_cache:
        path = os.path.join(out_dir, 'wall_blade.pvd')
        corners = []
        if os.path.isfile(path):
            b = read(last_frame(path)).GetBounds()
            for cx in b[0:2]:
                for cy in b[2:4]:
                    for cz in b[4:6]:
                        q = picture.project((cx, cy, cz))
                        if q:
                            corners.append(q[:2])
        _blade_cache['box'] = (np.min(corners, axis=0), np.max(corners, axis=0)) if corners else None
    box = _blade_cache['box']
    return box is not None and box[0][0] <= p[0] <= box[1][0] and box[0][1] <= p[1] <= box[1][1]


if __name__ == '__main__':
    main()
