// open_in_paraview.py: the same view as open_in_paraview.pvsm (paraview_state.cpp) through
// paraview.simple, for ParaView's Python (pvpython, pvbatch, `paraview --script`). It finds the
// series next to itself, so a moved output folder still opens. Checked against Debian 12's
// ParaView 5.11 by tests/cli/test_paraview.sh.
#include "dem/io/paraview_view.hpp"

#include "base/output_file.hpp"
#include "dem/io/text_escape.hpp"

#include <fmt/format.h>

namespace pulvis::dem {

namespace {

// The fixed part of the script; the run's names, ranges, camera and time are prepended.
constexpr const char* kScriptBody = R"PY(

try:
    HERE = os.path.dirname(os.path.abspath(__file__))
except NameError:  # some ParaView versions run --script files without __file__
    HERE = os.getcwd()


def has_properties(proxy, *names):
    available = set(proxy.ListProperties())
    return all(name in available for name in names)


def open_series(name):
    path = os.path.join(HERE, name + '.pvd')
    if not os.path.isfile(path):
        print('open_in_paraview: %s not found, skipped' % path)
        return None
    reader = PVDReader(FileName=path)
    RenameSource(name, reader)
    return reader


def colour_map(array, value_range, unit, view, shown):
    """A fixed colour map over the whole series: never rescaled to one frame's data."""
    lut = GetColorTransferFunction(array)
    if 'AutomaticRescaleRangeMode' in lut.ListProperties():
        lut.AutomaticRescaleRangeMode = 'Never'
    lut.RescaleTransferFunction(value_range[0], value_range[1])
    GetOpacityTransferFunction(array).RescaleTransferFunction(value_range[0], value_range[1])
    bar = GetScalarBar(lut, view)
    bar.Title = array
    bar.ComponentTitle = unit
    bar.RangeLabelFormat = '%-#.4g'
    bar.Visibility = 1 if shown else 0
    return lut


def colour_by(display, array, lut):
    display.ColorArrayName = ['POINTS', array]
    display.LookupTable = lut


def show_particles(reader, view):
    """Spheres of each particle's radius.

    Point Gaussian is the robust choice for DEM: with the scale function off, a point's sphere
    impostor has radius GaussianRadius * radius, so GaussianRadius = 1 gives world-size spheres;
    it draws millions of particles interactively and recomputes nothing when the frame changes.
    The array property is SetScaleArray in ParaView 5.11 and ScaleArray in some others; only where
    the representation has neither (old ParaView) does this fall back to a Glyph filter: Sphere
    glyphs (radius 0.5) scaled by diameter with factor 1, at all points.
    """
    display = Show(reader, view)
    scale = [name for name in ('SetScaleArray', 'ScaleArray') if has_properties(display, name)]
    if scale and has_properties(display, 'GaussianRadius', 'ScaleByArray', 'UseScaleFunction',
                                'ShaderPreset'):
        display.SetRepresentationType('Point Gaussian')
        display.ShaderPreset = 'Sphere'
        display.ScaleByArray = 1
        setattr(display, scale[0], ['POINTS', 'radius'])
        display.UseScaleFunction = 0
        display.GaussianRadius = 1.0
        return display
    Hide(reader, view)
    glyph = Glyph(Input=reader, GlyphType='Sphere')
    RenameSource(PARTICLES + ' spheres', glyph)
    glyph.OrientationArray = ['POINTS', 'No orientation array']
    glyph.ScaleArray = ['POINTS', 'diameter']
    glyph.ScaleFactor = 1.0
    glyph.GlyphMode = 'All Points'
    glyph.GlyphType.Radius = 0.5
    return Show(glyph, view)


def show_wall(reader, view, shown):
    display = Show(reader, view)
    display.SetRepresentationType('Surface')
    display.ColorArrayName = ['POINTS', '']  # solid colour (ColorBy(d, None) fails in 5.11)
    display.DiffuseColor = [0.62, 0.64, 0.70]
    display.AmbientColor = [0.62, 0.64, 0.70]
    display.Opacity = 0.35
    if not shown:
        Hide(reader, view)
    return display


def main():
    args = list(getattr(sys, 'argv', [])[1:])
    colour = PARTICLE_COLOUR
    if '--colour' in args and args.index('--colour') + 1 < len(args):
        colour = args[args.index('--colour') + 1]
    view = GetActiveViewOrCreate('RenderView')
    particles = open_series(PARTICLES) if PARTICLES else None
    fields = [(f, open_series(f)) for f in FIELDS]
    walls = [(w, shown, open_series(w)) for w, shown in WALLS]

    luts = {'speed': colour_map('speed', SPEED_RANGE, '[m/s]', view,
                                particles is not None and colour == 'speed'),
            'temperature': colour_map('temperature', TEMPERATURE_RANGE, '[K]', view,
                                      colour == 'temperature' or any(r for _, r in fields))}
    for _, reader in fields:
        if reader is not None:
            display = Show(reader, view)
            display.SetRepresentationType('Surface')
            colour_by(display, 'temperature', luts['temperature'])
    for _, shown, reader in walls:
        if reader is not None:
            show_wall(reader, view, shown)
    if particles is not None:
        colour_by(show_particles(particles, view), colour, luts[colour])
        SetActiveSource(particles)

    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.AnimationTime = TIME  # the last frame written
    Render(view)  # the first render resets the camera: set it after
    view.CameraPosition = CAMERA[0]
    view.CameraFocalPoint = CAMERA[1]
    view.CameraViewUp = CAMERA[2]
    view.CenterOfRotation = CAMERA[1]
    view.CameraViewAngle = 30
    Render(view)

    if '--screenshot' in args:
        index = args.index('--screenshot')
        target = args[index + 1] if index + 1 < len(args) else 'particles.png'
        view.ViewSize = [1280, 800]  # at the image's size, so that text is not scaled up
        SaveScreenshot(target, view, ImageResolution=[1280, 800])
    if '--interact' in args and 'Interact' in globals():
        Interact(view)


main()
)PY";

std::string py_vec(const Vec3& v) {
  return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", v.x, v.y, v.z);
}

} // namespace

void write_paraview_script(const std::filesystem::path& dir, const ParaviewView& view) {
  std::string fields = "[", walls = "[";
  for (std::size_t k = 0; k < view.fields.size(); ++k)
    fields += (k ? ", " : "") + python_literal(view.fields[k].file);
  for (std::size_t k = 0; k < view.walls.size(); ++k)
    walls += fmt::format("{}({}, {})", k ? ", " : "", python_literal(view.walls[k].file),
                         view.walls[k].shown ? "True" : "False");
  const Vec3 lower  = view.framed ? view.frame_lower : Vec3(0, 0, 0);
  const Vec3 upper  = view.framed ? view.frame_upper : Vec3(1e-3, 1e-3, 1e-3);
  const auto camera = frame_camera(lower, upper);

  std::string text =
      "# -*- coding: utf-8 -*-\n"
      "\"\"\"Opens the Pulvis output next to this script in ParaView, at its last frame.\n"
      "\n"
      "    pvpython open_in_paraview.py [--screenshot FILE.png] [--colour speed|temperature]\n"
      "    paraview --script=open_in_paraview.py   (ParaView's Python needed; without it:\n"
      "    paraview --state=open_in_paraview.pvsm, the same view)\n"
      "\n"
      "Particles are spheres of their radius, coloured by temperature when the run has heat, else\n"
      "by speed; walls are semi-transparent; the substrate is coloured by temperature, on the\n"
      "particles' colour map. Colour ranges hold over all frames. Written by Pulvis, rewritten\n"
      "after every frame: the names, ranges and camera below are those of this run.\n"
      "\"\"\"\n"
      "import os\n"
      "import sys\n"
      "\n"
      "from paraview.simple import *\n"
      "\n";
  text += "PARTICLES = " + python_literal(view.particles) + "\n";
  text += "WALLS = " + walls + "]  # (series, drawn)\n";
  text += "FIELDS = " + fields + "]\n";
  text += fmt::format("PARTICLE_COLOUR = '{}'\n",
                      view.particles_have_temperature ? "temperature" : "speed");
  text += fmt::format("SPEED_RANGE = [{:.17g}, {:.17g}]  # m/s, over all frames\n",
                      view.speed.shown_lo(), view.speed.shown_hi());
  text += fmt::format("TEMPERATURE_RANGE = [{:.17g}, {:.17g}]  # K, over all frames\n",
                      view.temperature.shown_lo(), view.temperature.shown_hi());
  text += fmt::format("TIME = {:.17g}\n", view.time);
  text += "CAMERA = [" + py_vec(camera.position) + ", " + py_vec(camera.focal_point) + ", " +
          py_vec(camera.view_up) + "]  # position, focal point, view up\n";
  text += kScriptBody;
  make_directories(dir);
  write_text_atomically(dir / "open_in_paraview.py", text);
}

} // namespace pulvis::dem
