// The ParaView view of a run (dem/io/paraview_view.hpp): colour ranges over all frames, the
// camera's framing, and the state file's and script's integrity (every reference resolves, every
// data file is named by its absolute path, the script is valid Python). That ParaView itself
// loads and draws them is tests/cli/test_paraview.sh.
#include "dem/io/paraview_view.hpp"

#include "base/error.hpp"

#include <gtest/gtest.h>

#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUtilities.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <unistd.h>

using namespace pulvis;
using namespace pulvis::dem;
namespace fs = std::filesystem;

namespace {

class ParaviewFiles : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir              = fs::temp_directory_path() /
          ("pulvis_pv_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir);
  }
  void TearDown() override {
    std::error_code ec;
    if (!HasFailure())
      fs::remove_all(dir, ec);
  }
  fs::path dir;
};

/// n particles of radius r along x at speed `v`, one of them at `outlier` m/s.
ParticleStore moving_particles(std::size_t n, double v, double outlier, double temperature) {
  ParticleStore p;
  for (std::size_t i = 0; i < n; ++i)
    p.add({1e-4 * double(i), 0, 5e-5}, {i == 0 ? outlier : v, 0, 0}, 2.5e-5, 1e3, 0,
          std::uint32_t(i));
  p.enable_heat(std::vector<double>(n, temperature), {1000.0});
  return p;
}

TEST(ParaviewView, RangesHoldOverAllFramesAndIgnoreAFlungParticle) {
  ParaviewView view;
  view.include_particles(0.0, moving_particles(200, 0.0, 0.0, 300));   // at rest
  view.include_particles(0.1, moving_particles(200, 0.05, 10.0, 340)); // spreading, one flung
  view.include_particles(0.2, moving_particles(200, 0.0, 0.0, 320));   // at rest again
  EXPECT_DOUBLE_EQ(view.speed.lo, 0.0);
  EXPECT_DOUBLE_EQ(view.speed.hi, 0.05) << "the 99th percentile of the spreading frame";
  EXPECT_DOUBLE_EQ(view.temperature.lo, 300.0);
  EXPECT_DOUBLE_EQ(view.temperature.hi, 340.0);
  EXPECT_DOUBLE_EQ(view.start_time, 0.0);
  EXPECT_DOUBLE_EQ(view.time, 0.2) << "the view opens on the last frame";
  EXPECT_TRUE(view.particles_have_temperature);
  // The framed box is that of the last frame's spheres.
  EXPECT_NEAR(view.frame_lower.x, -2.5e-5, 1e-18);
  EXPECT_NEAR(view.frame_upper.x, 199e-4 + 2.5e-5, 1e-15);
  EXPECT_NEAR(view.frame_lower.z, 2.5e-5, 1e-18);
}

TEST(ParaviewView, EqualValuesGiveAUsableRange) {
  ColourRange r;
  r.include(400, 400);
  EXPECT_LT(r.shown_lo(), 400.0);
  EXPECT_GT(r.shown_hi(), 400.0);
  EXPECT_NEAR(r.shown_hi() - r.shown_lo(), 2 * 4e-4, 1e-12);
  ColourRange nan;
  nan.include(std::nan(""), 1.0);
  EXPECT_FALSE(nan.seen) << "a non-finite value must not poison a colour map";
}

TEST(ParaviewView, CameraSeesTheWholeBox) {
  const Vec3   lo{-0.5e-3, 0, -2e-3}, hi{3.5e-3, 0.75e-3, 0.3e-3};
  const auto   c = frame_camera(lo, hi);
  const double R = 0.5 * norm(hi - lo);
  const double d = norm(c.position - c.focal_point);
  EXPECT_LT(std::asin(R / d), 15.0 * M_PI / 180.0) << "bounding sphere inside the 30 deg view";
  EXPECT_GT(std::asin(R / d), 0.8 * 15.0 * M_PI / 180.0) << "and filling most of it";
  EXPECT_GT(c.position.z, c.focal_point.z) << "from above";
  EXPECT_LT(c.position.y, c.focal_point.y) << "from the front (-y)";
}

/// Every <Proxy> of a state by id, and every id a property or collection refers to.
struct StateIndex {
  std::map<std::string, vtkXMLDataElement*> proxies;
  std::set<std::string>                     references;
};

void index_state(vtkXMLDataElement* e, StateIndex& index) {
  const std::string name = e->GetName();
  if (name == "Proxy" && e->GetAttribute("group"))
    index.proxies[e->GetAttribute("id")] = e;
  else if (name == "Proxy" && e->GetAttribute("value"))
    index.references.insert(e->GetAttribute("value"));
  else if (name == "Item" && e->GetAttribute("id"))
    index.references.insert(e->GetAttribute("id"));
  else if (name == "Item" && e->GetAttribute("view"))
    index.references.insert(e->GetAttribute("view"));
  for (int k = 0; k < e->GetNumberOfNestedElements(); ++k)
    index_state(e->GetNestedElement(k), index);
}

/// The values of property `name` of proxy `p`.
std::vector<std::string> property(vtkXMLDataElement* p, const std::string& name) {
  std::vector<std::string> out;
  for (int k = 0; k < p->GetNumberOfNestedElements(); ++k) {
    auto* prop = p->GetNestedElement(k);
    if (prop->GetAttribute("name") && name == prop->GetAttribute("name"))
      for (int j = 0; j < prop->GetNumberOfNestedElements(); ++j) {
        auto*       item = prop->GetNestedElement(j);
        const char* v    = item->GetAttribute("value"); // null for value=""
        if (std::string(item->GetName()) == "Proxy")
          out.emplace_back(v ? v : "");
        else if (std::string(item->GetName()) == "Element") {
          const auto at = std::size_t(std::stoul(item->GetAttribute("index")));
          out.resize(std::max(out.size(), at + 1));
          out[at] = v ? v : "";
        }
      }
  }
  return out;
}

ParaviewView coupled_view() {
  ParaviewView view;
  view.walls  = {{"wall_plate", false}, {"wall_blade", true}};
  view.fields = {{"substrate/substrate"}};
  view.include_particles(0.05, moving_particles(50, 0.05, 0.05, 393));
  view.include_box({-0.5e-3, 0, -2e-3}, {3.5e-3, 0.75e-3, 0});
  view.temperature.include(420, 430);
  return view;
}

TEST_F(ParaviewFiles, StateFileIsCompleteAndNamesItsDataAbsolutely) {
  write_paraview_files(dir, coupled_view());
  vtkSmartPointer<vtkXMLDataElement> root;
  root.TakeReference(vtkXMLUtilities::ReadElementFromFile((dir / "open_in_paraview.pvsm").c_str()));
  ASSERT_TRUE(root) << "not well-formed XML";
  StateIndex index;
  index_state(root, index);
  for (const auto& id : index.references)
    EXPECT_TRUE(index.proxies.count(id)) << "reference to a proxy the state lacks: " << id;

  std::set<std::string>              files;
  std::map<std::string, std::string> reader_of; // reader id -> file
  for (const auto& [id, p] : index.proxies)
    if (std::string(p->GetAttribute("type")) == "PVDReader") {
      const auto f = property(p, "FileName");
      ASSERT_EQ(f.size(), 1u);
      EXPECT_TRUE(fs::path(f[0]).is_absolute()) << f[0];
      files.insert(f[0]);
      reader_of[id] = f[0];
    }
  const auto base = fs::absolute(dir).lexically_normal();
  EXPECT_EQ(files, (std::set<std::string>{(base / "particles.pvd").string(),
                                          (base / "wall_plate.pvd").string(),
                                          (base / "wall_blade.pvd").string(),
                                          (base / "substrate/substrate.pvd").string()}));

  // The coupled plate is hidden (the substrate's top is drawn instead); particles are coloured by
  // temperature on the map the substrate uses, over the range of both.
  for (const auto& [id, p] : index.proxies) {
    const std::string type = p->GetAttribute("type");
    if (type != "GeometryRepresentation" && type != "UnstructuredGridRepresentation")
      continue;
    const auto input =
        index.proxies.at(p->FindNestedElementWithNameAndAttribute("Property", "name", "Input")
                             ->GetNestedElement(0)
                             ->GetAttribute("value"));
    const std::string file    = property(input, "FileName").at(0);
    const auto        visible = property(p, "Visibility").at(0);
    EXPECT_EQ(visible, file.find("wall_plate") != std::string::npos ? "0" : "1") << file;
    const auto colour = property(p, "ColorArrayName");
    if (file.find("particles") != std::string::npos ||
        file.find("substrate") != std::string::npos) {
      EXPECT_EQ(colour.at(4), "temperature") << file;
      const auto rgb = property(index.proxies.at(property(p, "LookupTable").at(0)), "RGBPoints");
      EXPECT_DOUBLE_EQ(std::stod(rgb.at(0)), 393.0) << "the particles' lowest temperature";
      EXPECT_DOUBLE_EQ(std::stod(rgb.at(8)), 430.0) << "the substrate's highest";
    }
  }
  for (const auto& [id, p] : index.proxies)
    if (std::string(p->GetAttribute("type")) == "PVLookupTable") {
      const auto rgb = property(p, "RGBPoints");
      ASSERT_EQ(rgb.size(), 12u);
      EXPECT_EQ(property(p, "AutomaticRescaleRangeMode").at(0), "-1") << "fixed over the series";
    }
}

TEST_F(ParaviewFiles, ScriptIsValidPython) {
  write_paraview_files(dir, coupled_view());
  const fs::path script = dir / "open_in_paraview.py";
  ASSERT_TRUE(fs::is_regular_file(script));
  if (std::system("command -v python3 >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3 not found: cannot check the script's syntax";
  const std::string cmd = "python3 -m py_compile '" + script.string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST_F(ParaviewFiles, ErrorsNameThePathAndTheSeries) {
  fs::create_directories(dir);
  const fs::path blocker = dir / "not_a_directory";
  std::ofstream(blocker) << "x";
  try {
    write_paraview_files(blocker, coupled_view());
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find(blocker.string()), std::string::npos) << e.what();
  }
  auto bad = coupled_view();
  bad.walls.push_back({"../escape"});
  EXPECT_THROW(write_paraview_files(dir, bad), InputError);
}

} // namespace
