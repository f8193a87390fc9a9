#include "dem/io/vtk_output.hpp"

#include "base/error.hpp"
#include "base/output_file.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeUInt16Array.h>
#include <vtkTypeUInt32Array.h>
#include <vtkXMLPolyDataWriter.h>

#include <fmt/format.h>

#include <fstream>
#include <system_error>

namespace pulvis::dem {

namespace fs = std::filesystem;

namespace {

/// Escapes the five XML special characters for use in an attribute value.
std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    case '\'':
      out += "&apos;";
      break;
    default:
      out += c;
    }
  }
  return out;
}

/// A Python 3 string literal (single-quoted) holding `s`; bytes >= 0x80 pass through, so UTF-8
/// names stay readable in the (UTF-8) script.
std::string python_literal(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\\' || c == '\'')
      out += {'\\', c};
    else if (c == '\n')
      out += "\\n";
    else if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\x{:02x}", u);
    else
      out += c;
  }
  return out + "'";
}

void check_series_name(const std::string& name) {
  bool ok = !name.empty() && name != "." && name != "..";
  for (const char c : name)
    if (c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      ok = false;
  if (!ok)
    throw InputError(fmt::format("'{}' cannot name an output series: it must be a plain file name "
                                 "(no '/', '\\', control characters; not '.' or '..')",
                                 name));
}

vtkNew<vtkDoubleArray> double_array(const char* name, std::size_t n, int components) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(static_cast<vtkIdType>(n));
  return a;
}

vtkNew<vtkDoubleArray> scalar_array(const char* name, std::size_t n) {
  return double_array(name, n, 1);
}

vtkNew<vtkDoubleArray> vector_array(const char* name, std::size_t n) {
  return double_array(name, n, 3);
}

void set_vector(vtkDoubleArray* a, std::size_t i, const Vec3& v) {
  const double t[3] = {v.x, v.y, v.z};
  a->SetTypedTuple(static_cast<vtkIdType>(i), t);
}

/// A one-tuple field array, for per-data-set values (wall force, frame time).
void add_field(vtkPolyData* data, const char* name, const Vec3& v) {
  auto a = vector_array(name, 1);
  set_vector(a, 0, v);
  data->GetFieldData()->AddArray(a);
}

void add_time_field(vtkPolyData* data, double time) {
  auto a = scalar_array("TimeValue", 1);
  a->SetValue(0, time);
  data->GetFieldData()->AddArray(a);
}

} // namespace

// ---------------------------------------------------------------------------------------------
// VtkSeries

VtkSeries::VtkSeries(fs::path dir, std::string name)
    : dir_(std::move(dir)), name_(std::move(name)) {
  check_series_name(name_);
  make_directories(dir_ / name_);
}

fs::path VtkSeries::pvd_path() const {
  return dir_ / (name_ + ".pvd");
}

fs::path VtkSeries::frame_path(std::size_t k) const {
  return dir_ / name_ / fmt::format("{}_{:06d}.vtp", name_, k);
}

void VtkSeries::write(double time, vtkPolyData* data) {
  PULVIS_CHECK(data != nullptr, "VtkSeries '{}': no data to write", name_);
  const std::size_t k    = frames_.size();
  const fs::path    path = frame_path(k);

  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff(); // raw bytes after <AppendedData>, not base64
  writer->SetCompressorTypeToZLib();
  writer->SetHeaderTypeToUInt64(); // block sizes beyond 4 GiB
  if (writer->Write() != 1 || writer->GetErrorCode() != 0)
    throw RunError(fmt::format("cannot write VTK file '{}' (vtkXMLPolyDataWriter error code {})",
                               path.string(), writer->GetErrorCode()));

  frames_.push_back({time, fmt::format("{}/{}", name_, path.filename().string())});
  write_pvd();
}

void VtkSeries::write_pvd() const {
  std::string text = "<?xml version=\"1.0\"?>\n"
                     "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                     "  <Collection>\n";
  // fmt's "{}" for a double is the shortest text that reads back to the same value.
  for (const auto& f : frames_)
    text += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                        f.time, xml_escape(f.file));
  text += "  </Collection>\n</VTKFile>\n";
  write_text_atomically(pvd_path(), text);
}

// ---------------------------------------------------------------------------------------------
// Particles

namespace {
/// The points of `data`, each its own vertex cell: offsets 0, 1, ..., n, connectivity 0, ..., n-1.
void set_vertices(vtkPolyData* data, vtkPoints* points, std::size_t n) {
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(n) + 1);
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(n));
  for (vtkIdType k = 0; k <= static_cast<vtkIdType>(n); ++k)
    offsets->SetValue(k, k);
  for (vtkIdType k = 0; k < static_cast<vtkIdType>(n); ++k)
    connectivity->SetValue(k, k);
  vtkNew<vtkCellArray> verts;
  verts->SetData(offsets, connectivity);
  data->SetPoints(points);
  data->SetVerts(verts);
}
} // namespace

void write_points(VtkSeries& series, double time, const std::vector<Vec3>& x,
                  const std::vector<PointArray>& arrays) {
  const std::size_t n = x.size();
  vtkNew<vtkPoints> points;
  points->SetDataType(VTK_DOUBLE);
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i)
    points->SetPoint(static_cast<vtkIdType>(i), x[i].x, x[i].y, x[i].z);
  vtkNew<vtkPolyData> data;
  set_vertices(data, points, n);
  for (const auto& a : arrays) {
    PULVIS_CHECK(a.values.size() == n, "write_points: array '{}' has {} values for {} points",
                 a.name, a.values.size(), n);
    auto v = scalar_array(a.name.c_str(), n);
    for (std::size_t i = 0; i < n; ++i)
      v->SetValue(static_cast<vtkIdType>(i), a.values[i]);
    data->GetPointData()->AddArray(v);
  }
  add_time_field(data, time);
  series.write(time, data);
}

void write_particles(VtkSeries& series, double time, const ParticleStore& p,
                     const BodyStore* bodies) {
  const std::size_t n = p.n_local;
  PULVIS_CHECK(n <= p.size() && p.radius.size() >= n && p.v.size() >= n && p.omega.size() >= n &&
                   p.force.size() >= n && p.id.size() >= n && p.material.size() >= n,
               "write_particles: inconsistent particle store ({} owned, {} stored)", n, p.size());
  const bool heat = p.has_heat();
  PULVIS_CHECK(!heat || p.temperature.size() >= n,
               "write_particles: {} temperatures for {} owned particles", p.temperature.size(), n);

  vtkNew<vtkPoints> points;
  points->SetDataType(VTK_DOUBLE);
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));

  auto                       radius   = scalar_array("radius", n);
  auto                       diameter = scalar_array("diameter", n);
  auto                       speed    = scalar_array("speed", n);
  auto                       velocity = vector_array("velocity", n);
  auto                       omega    = vector_array("angular_velocity", n);
  auto                       force    = vector_array("force", n);
  vtkNew<vtkTypeUInt32Array> id;
  id->SetName("id");
  id->SetNumberOfTuples(static_cast<vtkIdType>(n));
  vtkNew<vtkTypeUInt16Array> material;
  material->SetName("material");
  material->SetNumberOfTuples(static_cast<vtkIdType>(n));

  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<vtkIdType>(i);
    points->SetPoint(k, p.x[i].x, p.x[i].y, p.x[i].z);
    radius->SetValue(k, p.radius[i]);
    diameter->SetValue(k, 2 * p.radius[i]);
    speed->SetValue(k, norm(p.v[i]));
    set_vector(velocity, i, p.v[i]);
    set_vector(omega, i, p.omega[i]);
    set_vector(force, i, p.force[i]);
    id->SetValue(k, p.id[i]);
    material->SetValue(k, p.material[i]);
  }

  vtkNew<vtkPolyData> data;
  set_vertices(data, points, n);
  vtkPointData* pd = data->GetPointData();
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(radius), static_cast<vtkDataArray*>(diameter),
                          static_cast<vtkDataArray*>(velocity), static_cast<vtkDataArray*>(speed),
                          static_cast<vtkDataArray*>(omega), static_cast<vtkDataArray*>(force),
                          static_cast<vtkDataArray*>(id), static_cast<vtkDataArray*>(material)})
    pd->AddArray(a);
  if (heat) {
    auto temperature = scalar_array("temperature", n);
    for (std::size_t i = 0; i < n; ++i)
      temperature->SetValue(static_cast<vtkIdType>(i), p.temperature[i]);
    pd->AddArray(temperature);
  }
  if (bodies && p.has_clumps()) {
    vtkNew<vtkTypeInt32Array> body;
    body->SetName("body");
    body->SetNumberOfTuples(static_cast<vtkIdType>(n));
    auto body_speed = scalar_array("body_speed", n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto k    = static_cast<vtkIdType>(i);
      const auto b    = p.body[i];
      const bool free = b == ParticleStore::kFree;
      body->SetValue(k, free ? -1 : std::int32_t(bodies->id[b]));
      body_speed->SetValue(k, free ? norm(p.v[i]) : norm(bodies->v[b]));
    }
    pd->AddArray(body);
    pd->AddArray(body_speed);
  }
  pd->SetActiveScalars("speed");
  pd->SetActiveVectors("velocity");
  add_time_field(data, time);

  series.write(time, data);
}

// ---------------------------------------------------------------------------------------------
// Walls

void write_wall(VtkSeries& series, double time, const Wall& wall) {
  std::vector<Vec3>                         body;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  wall_surface(wall.geometry(), body, triangles);
  const WallPose& pose = wall.pose();

  vtkNew<vtkPoints> points;
  points->SetDataType(VTK_DOUBLE);
  points->SetNumberOfPoints(static_cast<vtkIdType>(body.size()));
  auto velocity = vector_array("velocity", body.size());
  for (std::size_t i = 0; i < body.size(); ++i) {
    const Vec3 w = pose.to_world(body[i]);
    points->SetPoint(static_cast<vtkIdType>(i), w.x, w.y, w.z);
    set_vector(velocity, i, pose.velocity_at(w));
  }

  vtkNew<vtkCellArray> polys;
  polys->AllocateExact(static_cast<vtkIdType>(triangles.size()),
                       3 * static_cast<vtkIdType>(triangles.size()));
  for (const auto& t : triangles) {
    PULVIS_CHECK(t[0] < body.size() && t[1] < body.size() && t[2] < body.size(),
                 "wall '{}': surface triangle refers to a missing vertex", wall.name());
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    polys->InsertNextCell(3, ids);
  }

  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetPolys(polys);
  data->GetPointData()->AddArray(velocity);
  data->GetPointData()->SetActiveVectors("velocity");
  add_field(data, "force", wall.force);
  add_field(data, "torque", wall.torque);
  add_field(data, "reference", wall.reference());
  vtkNew<vtkStringArray> name;
  name->SetName("name");
  name->InsertNextValue(wall.name());
  data->GetFieldData()->AddArray(name);
  add_time_field(data, time);

  series.write(time, data);
}

// ---------------------------------------------------------------------------------------------
// ParaView script

namespace {

// The fixed part of open_in_paraview.py; the series names are prepended as PARTICLES and WALLS.
constexpr const char* kScriptBody = R"PY(

try:
    HERE = os.path.dirname(os.path.abspath(__file__))
except NameError:  # some ParaView versions run --script files without __file__
    HERE = os.getcwd()


def has_properties(proxy, *names):
    available = set(proxy.ListProperties())
    return all(name in available for name in names)


def set_present(proxy, **values):
    """Sets the properties the proxy has; names differ between ParaView versions."""
    available = set(proxy.ListProperties())
    for name, value in values.items():
        if name in available:
            setattr(proxy, name, value)


def open_series(name):
    path = os.path.join(HERE, name + '.pvd')
    if not os.path.isfile(path):
        print('open_in_paraview: %s not found, skipped' % path)
        return None
    reader = PVDReader(FileName=path)
    RenameSource(name, reader)
    return reader


def show_particles(reader, view):
    """Spheres of each particle's radius.

    Point Gaussian is the robust choice for DEM: with the scale function off, a point's sphere
    impostor has radius GaussianRadius * radius, so GaussianRadius = 1 gives world-size spheres;
    it draws millions of particles interactively and recomputes nothing when the frame changes.
    Only where the representation lacks these properties (old ParaView) does this fall back to
    a Glyph filter: Sphere glyphs (radius 0.5) scaled by diameter with factor 1, at all points.
    """
    display = Show(reader, view)
    if has_properties(display, 'GaussianRadius', 'ScaleByArray', 'ScaleArray',
                      'UseScaleFunction', 'ShaderPreset'):
        display.SetRepresentationType('Point Gaussian')
        display.ShaderPreset = 'Sphere'
        display.ScaleByArray = 1
        display.ScaleArray = ['POINTS', 'radius']
        display.UseScaleFunction = 0
        display.GaussianRadius = 1.0
        return display
    Hide(reader, view)
    glyph = Glyph(Input=reader, GlyphType='Sphere')
    RenameSource(PARTICLES + ' spheres', glyph)
    set_present(glyph, OrientationArray=['POINTS', 'No orientation array'],
                ScaleArray=['POINTS', 'diameter'], Scalars=['POINTS', 'diameter'],
                ScaleMode='scalar', ScaleFactor=1.0, SetScaleFactor=1.0,
                GlyphMode='All Points')
    set_present(glyph.GlyphType, Radius=0.5, ThetaResolution=16, PhiResolution=12)
    return Show(glyph, view)


def colour_by_speed(display, view):
    ColorBy(display, ('POINTS', 'speed'))
    lut = GetColorTransferFunction('speed')
    # Speeds grow once the spreading starts: let the colour range follow them.
    set_present(lut, AutomaticRescaleRangeMode='Grow and update every timestep')
    display.RescaleTransferFunctionToDataRange(True, False)
    display.SetScalarBarVisibility(view, True)


def show_wall(reader, view):
    display = Show(reader, view)
    display.SetRepresentationType('Surface')
    ColorBy(display, None)
    display.DiffuseColor = [0.62, 0.64, 0.70]
    display.AmbientColor = [0.62, 0.64, 0.70]
    display.Opacity = 0.35
    return display


def show_field(reader, view):
    """A continuum field (the substrate), coloured by temperature."""
    display = Show(reader, view)
    display.SetRepresentationType('Surface')
    ColorBy(display, ('POINTS', 'temperature'))
    display.RescaleTransferFunctionToDataRange(True, False)
    display.SetScalarBarVisibility(view, True)
    return display


def frame_camera(view, source):
    """Looks at the particles from the front right, above the layer, z up."""
    source.UpdatePipeline(view.ViewTime)
    b = source.GetDataInformation().GetBounds()
    if b[0] > b[1]:  # no particles in this frame
        ResetCamera(view)
        return
    centre = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
    diagonal = max(((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2) ** 0.5, 1e-9)
    direction = [0.45, -0.75, 0.50]
    length = sum(d * d for d in direction) ** 0.5
    # The view angle is 30 degrees: the bounding sphere (radius diagonal / 2) fits from
    # R / sin(15 deg) = 3.86 R; R / tan(15 deg) + 10 % = 4.1 R leaves a margin.
    distance = 0.5 * diagonal / 0.268 * 1.1
    view.CameraFocalPoint = centre
    view.CameraPosition = [c + distance * d / length for c, d in zip(centre, direction)]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CenterOfRotation = centre


def main():
    args = list(getattr(sys, 'argv', [])[1:])
    view = GetActiveViewOrCreate('RenderView')
    particles = open_series(PARTICLES)
    walls = [w for w in (open_series(name) for name in WALLS) if w is not None]
    fields = [f for f in (open_series(name) for name in FIELDS) if f is not None]

    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.GoToFirst()

    for field in fields:
        show_field(field, view)
    for wall in walls:
        show_wall(wall, view)
    if particles is not None:
        colour_by_speed(show_particles(particles, view), view)
        frame_camera(view, particles)
    else:
        ResetCamera(view)
    if particles is not None:
        SetActiveSource(particles)
    Render(view)

    if '--screenshot' in args:
        index = args.index('--screenshot')
        target = args[index + 1] if index + 1 < len(args) else 'particles.png'
        SaveScreenshot(target, view)
    if '--interact' in args and 'Interact' in globals():
        Interact(view)


main()
)PY";

} // namespace

void write_paraview_script(const fs::path& dir, const std::string& particles_series,
                           const std::vector<std::string>& wall_series,
                           const std::vector<std::string>& field_series) {
  check_series_name(particles_series);
  for (const auto& w : wall_series)
    check_series_name(w);
  for (const auto& f : field_series) // folder/name below dir: each part a plain name
    for (const auto& part : fs::path(f))
      check_series_name(part.string());
  make_directories(dir);

  auto list = [](const std::vector<std::string>& names) {
    std::string out = "[";
    for (std::size_t k = 0; k < names.size(); ++k)
      out += (k ? ", " : "") + python_literal(names[k]);
    return out + "]";
  };
  const std::string walls = list(wall_series);

  std::string text =
      "# -*- coding: utf-8 -*-\n"
      "\"\"\"Opens the Pulvis output next to this script in ParaView.\n"
      "\n"
      "    paraview --script=open_in_paraview.py     (from this folder, GUI)\n"
      "    pvpython open_in_paraview.py [--interact] [--screenshot FILE.png]\n"
      "\n"
      "Particles are spheres of their radius coloured by speed; walls are semi-transparent;\n"
      "fields (the substrate) are coloured by temperature.\n"
      "Written by Pulvis; the file names below are those of this run.\n"
      "\"\"\"\n"
      "import os\n"
      "import sys\n"
      "\n"
      "from paraview.simple import *\n"
      "\n";
  text += "PARTICLES = " + python_literal(particles_series) + "\n";
  text += "WALLS = " + walls + "\n";
  text += "FIELDS = " + list(field_series) + "\n";
  text += kScriptBody;
  write_text_atomically(dir / "open_in_paraview.py", text);
}

} // namespace pulvis::dem
