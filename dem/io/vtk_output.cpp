#include "dem/io/vtk_output.hpp"

#include "dem/io/text_escape.hpp"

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

void VtkSeries::resume(std::vector<Frame> frames) {
  frames_ = std::move(frames);
  write_pvd();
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

} // namespace pulvis::dem
