// ParaView output: particles and walls written as .vtp frames and .pvd collections, read back
// with VTK's own readers (the state file and script that open them: test_paraview_view.cpp).
#include "dem/clumps/clump_shape.hpp"
#include "dem/io/vtk_output.hpp"

#include "base/error.hpp"

#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUtilities.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <unistd.h>

using namespace pulvis;
using namespace pulvis::dem;
namespace fs = std::filesystem;

namespace {

/// A fresh directory per test, removed afterwards.
class VtkOutput : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir              = fs::temp_directory_path() /
          ("pulvis_vtk_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir);
  }
  void TearDown() override {
    std::error_code ec;
    if (!HasFailure())
      fs::remove_all(dir, ec);
  }
  fs::path dir;
};

vtkSmartPointer<vtkPolyData> read_vtp(const fs::path& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  EXPECT_EQ(reader->GetErrorCode(), 0UL) << path;
  return reader->GetOutput();
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// (timestep, file) of each <DataSet> of a .pvd, in file order.
std::vector<std::pair<double, std::string>> read_pvd(const fs::path& path) {
  std::vector<std::pair<double, std::string>> out;
  vtkSmartPointer<vtkXMLDataElement>          root;
  root.TakeReference(vtkXMLUtilities::ReadElementFromFile(path.c_str()));
  EXPECT_TRUE(root) << path;
  if (!root)
    return out;
  EXPECT_STREQ(root->GetName(), "VTKFile");
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  EXPECT_NE(collection, nullptr);
  if (!collection)
    return out;
  for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
    vtkXMLDataElement* e = collection->GetNestedElement(k);
    EXPECT_STREQ(e->GetName(), "DataSet");
    double t = 0;
    EXPECT_EQ(e->GetScalarAttribute("timestep", t), 1);
    out.emplace_back(t, e->GetAttribute("file"));
  }
  return out;
}

Vec3 tuple3(vtkDataArray* a, vtkIdType i) {
  const double* t = a->GetTuple3(i);
  return {t[0], t[1], t[2]};
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

ParticleStore three_particles() {
  ParticleStore p;
  p.add({1e-3, 2e-3, 3e-3}, {0.3, 0.4, 0}, 20e-6, 1000, 0, 7);
  p.add({2e-3, 2e-3, 3e-3}, {0, 0, -1}, 25e-6, 1000, 1, 3);
  p.add({3e-3, 1e-3, 1e-3}, {}, 30e-6, 1000, 2, 11);
  p.omega[1] = {10, 20, 30};
  p.force[2] = {1e-6, -2e-6, 3e-6};
  p.add_ghost(0, {5e-3, 0, 0}); // a periodic image: must not be written
  return p;
}

} // namespace

TEST_F(VtkOutput, ParticlesAreOwnedVerticesWithState) {
  ParticleStore p = three_particles();
  ASSERT_EQ(p.size(), 4U);
  ASSERT_EQ(p.n_local, 3U);

  VtkSeries series(dir, "particles");
  write_particles(series, 0.0, p);
  p.v[0] = {1, 0, 0};
  write_particles(series, 2.5e-4, p);

  ASSERT_TRUE(fs::is_regular_file(dir / "particles" / "particles_000000.vtp"));
  ASSERT_TRUE(fs::is_regular_file(dir / "particles" / "particles_000001.vtp"));
  EXPECT_EQ(series.frame_path(1), dir / "particles" / "particles_000001.vtp");

  // The file is appended raw binary, zlib-compressed.
  const std::string bytes = read_text(series.frame_path(1));
  EXPECT_NE(bytes.find("type=\"PolyData\""), std::string::npos);
  EXPECT_NE(bytes.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(bytes.find("format=\"appended\""), std::string::npos);
  EXPECT_NE(bytes.find("<AppendedData encoding=\"raw\">"), std::string::npos);

  auto data = read_vtp(series.frame_path(1));
  ASSERT_TRUE(data);
  ASSERT_EQ(data->GetNumberOfPoints(), 3);
  EXPECT_EQ(data->GetNumberOfVerts(), 3);
  EXPECT_EQ(data->GetNumberOfPolys(), 0);
  for (vtkIdType c = 0; c < 3; ++c) {
    EXPECT_EQ(data->GetCellType(c), VTK_VERTEX);
    vtkNew<vtkIdList> ids;
    data->GetCellPoints(c, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), 1);
    EXPECT_EQ(ids->GetId(0), c);
  }

  vtkPointData* pd = data->GetPointData();
  for (const char* name :
       {"radius", "diameter", "velocity", "angular_velocity", "force", "id", "material", "speed"})
    EXPECT_NE(pd->GetArray(name), nullptr) << name;
  EXPECT_EQ(pd->GetArray("temperature"), nullptr);
  EXPECT_EQ(pd->GetArray("velocity")->GetNumberOfComponents(), 3);
  EXPECT_EQ(pd->GetArray("angular_velocity")->GetNumberOfComponents(), 3);
  EXPECT_EQ(pd->GetArray("force")->GetNumberOfComponents(), 3);
  EXPECT_EQ(pd->GetArray("radius")->GetNumberOfComponents(), 1);

  for (vtkIdType i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    double     x[3];
    data->GetPoint(i, x);
    EXPECT_EQ(Vec3(x[0], x[1], x[2]), p.x[k]);
    EXPECT_EQ(pd->GetArray("radius")->GetComponent(i, 0), p.radius[k]);
    EXPECT_EQ(pd->GetArray("diameter")->GetComponent(i, 0), 2 * p.radius[k]);
    EXPECT_EQ(tuple3(pd->GetArray("velocity"), i), p.v[k]);
    EXPECT_EQ(tuple3(pd->GetArray("angular_velocity"), i), p.omega[k]);
    EXPECT_EQ(tuple3(pd->GetArray("force"), i), p.force[k]);
    EXPECT_EQ(pd->GetArray("id")->GetComponent(i, 0), p.id[k]);
    EXPECT_EQ(pd->GetArray("material")->GetComponent(i, 0), p.material[k]);
    EXPECT_DOUBLE_EQ(pd->GetArray("speed")->GetComponent(i, 0), norm(p.v[k]));
  }
  EXPECT_DOUBLE_EQ(pd->GetArray("speed")->GetComponent(0, 0), 1.0); // second frame's velocity
  EXPECT_EQ(pd->GetArray("id")->GetComponent(1, 0), 3);
  EXPECT_EQ(data->GetFieldData()->GetArray("TimeValue")->GetComponent(0, 0), 2.5e-4);

  // The first frame still holds the first state.
  auto first = read_vtp(series.frame_path(0));
  EXPECT_DOUBLE_EQ(first->GetPointData()->GetArray("speed")->GetComponent(0, 0), 0.5);

  const auto listed = read_pvd(dir / "particles.pvd");
  ASSERT_EQ(listed.size(), 2U);
  EXPECT_EQ(listed[0].first, 0.0);
  EXPECT_EQ(listed[1].first, 2.5e-4);
  EXPECT_EQ(listed[0].second, "particles/particles_000000.vtp");
  EXPECT_EQ(listed[1].second, "particles/particles_000001.vtp");
  for (const auto& [t, file] : listed)
    EXPECT_TRUE(fs::is_regular_file(dir / file)) << file;
  EXPECT_FALSE(fs::exists(dir / "particles.pvd.tmp"));
}

TEST_F(VtkOutput, TemperatureIsWrittenWhenTheStoreHasHeat) {
  ParticleStore p;
  p.add({0, 0, 0}, {}, 10e-6, 1000, 0, 0);
  p.add({1e-3, 0, 0}, {}, 10e-6, 1000, 0, 1);
  p.temperature = {300, 450.5};
  VtkSeries series(dir, "hot");
  write_particles(series, 1.0, p);
  auto          data = read_vtp(series.frame_path(0));
  vtkDataArray* t    = data->GetPointData()->GetArray("temperature");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->GetComponent(0, 0), 300);
  EXPECT_EQ(t->GetComponent(1, 0), 450.5);
}

// Clumps: each sub-sphere a point with its body's id and speed (-1 and its own speed for a free
// sphere), so that ParaView shows the shapes and colours them by body.
TEST_F(VtkOutput, SubSpheresCarryTheirBody) {
  ClumpTemplate t;
  t.name                 = "pair";
  t.center               = {{-6e-6, 0, 0}, {6e-6, 0, 0}};
  t.radius               = {10e-6, 10e-6};
  const ClumpShape shape = make_clump_shape(t);
  ParticleStore    p;
  BodyStore        bodies;
  p.add({1e-3, 0, 0}, {0, 0, -0.5}, 10e-6, 1000, 0, 0); // a free sphere
  std::uint32_t  next = 1;
  ClumpPlacement where;
  where.centre           = {0, 0, 0};
  where.velocity         = {0.3, 0.4, 0};
  where.angular_velocity = {0, 0, 100};
  add_clump(p, bodies, shape, 0, where, 1000, 0, next, 42);
  VtkSeries series(dir, "clumps");
  write_particles(series, 0.0, p, &bodies);
  auto          data  = read_vtp(series.frame_path(0));
  vtkDataArray* body  = data->GetPointData()->GetArray("body");
  vtkDataArray* speed = data->GetPointData()->GetArray("body_speed");
  ASSERT_NE(body, nullptr);
  ASSERT_NE(speed, nullptr);
  ASSERT_EQ(data->GetNumberOfPoints(), 3);
  EXPECT_EQ(body->GetComponent(0, 0), -1);
  EXPECT_DOUBLE_EQ(speed->GetComponent(0, 0), 0.5);
  for (int i = 1; i < 3; ++i) {
    EXPECT_EQ(body->GetComponent(i, 0), 42);
    EXPECT_DOUBLE_EQ(speed->GetComponent(i, 0), 0.5); // the centre's |V|, not the sub-sphere's
  }
}

TEST_F(VtkOutput, EmptyStoreGivesAnEmptyReadableFrame) {
  VtkSeries series(dir, "particles");
  write_particles(series, 0.0, ParticleStore{});
  auto data = read_vtp(series.frame_path(0));
  EXPECT_EQ(data->GetNumberOfPoints(), 0);
  EXPECT_EQ(read_pvd(series.pvd_path()).size(), 1U);
}

TEST_F(VtkOutput, MovedBoxWallHasWorldCornersVelocityAndLoads) {
  // A blade translating at 0.2 m/s along x from t = 0: at t = 0.5 s it has moved 0.1 m.
  const Vec3 lower{0, 0, 1e-3}, upper{1e-3, 4e-3, 3e-3};
  Wall       blade("blade", BoxGeometry{lower, upper}, 0,
                   WallMotion({LinearMotion{{0.2, 0, 0}, 0, kForever}}));
  blade.force  = {1, 2, 3};
  blade.torque = {-4, -5, -6};

  VtkSeries series(dir, "blade");
  for (const double t : {0.0, 0.25, 0.5}) {
    blade.set_time(t, true);
    write_wall(series, t, blade);
  }

  auto data = read_vtp(series.frame_path(2));
  ASSERT_EQ(data->GetNumberOfPoints(), 8);
  EXPECT_EQ(data->GetNumberOfPolys(), 12);
  EXPECT_EQ(data->GetNumberOfCells(), 12);
  for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c)
    EXPECT_EQ(data->GetCellType(c), VTK_TRIANGLE);

  // Every corner of the box moved by (0.1, 0, 0) is a point of the surface, and vice versa.
  std::vector<Vec3> expected;
  for (const double x : {lower.x, upper.x})
    for (const double y : {lower.y, upper.y})
      for (const double z : {lower.z, upper.z})
        expected.push_back({x + 0.1, y, z});
  std::vector<bool> seen(expected.size(), false);
  for (vtkIdType i = 0; i < 8; ++i) {
    double x[3];
    data->GetPoint(i, x);
    bool match = false;
    for (std::size_t k = 0; k < expected.size(); ++k)
      if (norm(Vec3(x[0], x[1], x[2]) - expected[k]) < 1e-12)
        match = seen[k] = true;
    EXPECT_TRUE(match) << "point " << i << " = (" << x[0] << ", " << x[1] << ", " << x[2] << ")";
  }
  for (std::size_t k = 0; k < seen.size(); ++k)
    EXPECT_TRUE(seen[k]) << "corner " << k;

  vtkDataArray* v = data->GetPointData()->GetArray("velocity");
  ASSERT_NE(v, nullptr);
  ASSERT_EQ(v->GetNumberOfComponents(), 3);
  for (vtkIdType i = 0; i < 8; ++i)
    expect_vec_near(tuple3(v, i), {0.2, 0, 0}, 1e-15);

  vtkFieldData* fd = data->GetFieldData();
  ASSERT_NE(fd->GetArray("force"), nullptr);
  ASSERT_NE(fd->GetArray("torque"), nullptr);
  EXPECT_EQ(tuple3(fd->GetArray("force"), 0), Vec3(1, 2, 3));
  EXPECT_EQ(tuple3(fd->GetArray("torque"), 0), Vec3(-4, -5, -6));
  auto* name = vtkStringArray::SafeDownCast(fd->GetAbstractArray("name"));
  ASSERT_NE(name, nullptr);
  EXPECT_EQ(name->GetValue(0), "blade");

  // The frame at t = 0 is the unmoved box.
  auto   first = read_vtp(series.frame_path(0));
  double b[6];
  first->GetBounds(b);
  EXPECT_NEAR(b[0], lower.x, 1e-15);
  EXPECT_NEAR(b[1], upper.x, 1e-15);

  const auto listed = read_pvd(dir / "blade.pvd");
  ASSERT_EQ(listed.size(), 3U);
  const double times[] = {0.0, 0.25, 0.5};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(listed[k].first, times[k]);
    EXPECT_EQ(fs::path(listed[k].second), fs::path("blade") / fmt::format("blade_{:06d}.vtp", k));
    EXPECT_TRUE(fs::is_regular_file(dir / listed[k].second));
  }
}

TEST_F(VtkOutput, RotatingRollerVelocityIsThatOfTheWallMaterial) {
  // A roller turning about its own axis while translating: point velocities differ and equal
  // v + w x (p - c) of the pose.
  CylinderGeometry roller{{0, 0, 1e-3}, {0, 1, 0}, 0.5e-3, 2e-3};
  Wall             w("roller", roller, 0,
                     WallMotion({LinearMotion{{0.1, 0, 0}, 0, kForever},
                                 RotationMotion{{0, 1, 0}, {0, 0, 1e-3}, -50, 0, kForever}}));
  w.set_time(1e-3, true);
  VtkSeries series(dir, "roller");
  write_wall(series, 1e-3, w);
  auto          data = read_vtp(series.frame_path(0));
  vtkDataArray* v    = data->GetPointData()->GetArray("velocity");
  ASSERT_NE(v, nullptr);
  ASSERT_GT(data->GetNumberOfPoints(), 8);
  double spread = 0;
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i) {
    double x[3];
    data->GetPoint(i, x);
    const Vec3 expected = w.pose().velocity_at({x[0], x[1], x[2]});
    expect_vec_near(tuple3(v, i), expected, 1e-12);
    spread = std::max(spread, norm(expected - Vec3(0.1, 0, 0)));
  }
  EXPECT_NEAR(spread, 50 * 0.5e-3, 1e-9); // rim speed w r on top of the translation
}

TEST_F(VtkOutput, ErrorsNameThePath) {
  fs::create_directories(dir);
  const fs::path blocker = dir / "not_a_directory";
  std::ofstream(blocker) << "x";
  try {
    VtkSeries series(blocker, "particles");
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find(blocker.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(VtkSeries(dir, "a/b"), InputError);
  EXPECT_THROW(VtkSeries(dir, ".."), InputError);
  EXPECT_THROW(VtkSeries(dir, ""), InputError);
}
