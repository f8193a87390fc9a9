// A whole run through the driver: a periodic box of spheres settles on a plate. Once at rest the
// plate carries the powder's weight (static equilibrium), no particle is lost, and the output
// files a user opens are there.
#include "app/run/run.hpp"
#include "app/scene/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

using namespace pulvis;

namespace {
std::vector<std::vector<double>> read_csv(const std::filesystem::path& p,
                                          std::vector<std::string>&    header) {
  std::ifstream in(p);
  std::string   line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');)
    header.push_back(c);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream   ss(line);
    std::vector<double> r;
    for (std::string c; std::getline(ss, c, ',');)
      r.push_back(std::stod(c));
    rows.push_back(r);
  }
  return rows;
}
} // namespace

TEST(Regression, SettledBedCarriesItsWeight) {
  const auto out = std::filesystem::temp_directory_path() / "pulvis_settle";
  std::filesystem::remove_all(out);
  auto scene = app::load_scene("tests/scenes/settle_box.yaml", {}, true);
  // Weight of what was inserted.
  double      weight = 0;
  const auto& p      = scene.dem.particles;
  for (std::size_t i = 0; i < p.n_local; ++i)
    weight += p.mass(i) * 9.81;
  app::RunOptions opt;
  opt.out_dir = out;
  app::run_scene(scene, opt);

  std::vector<std::string> h;
  const auto               rows = read_csv(out / "series.csv", h);
  ASSERT_GT(rows.size(), 10u);
  auto col = [&](const std::string& n) {
    return std::size_t(std::find(h.begin(), h.end(), n) - h.begin());
  };
  const auto& last = rows.back();
  EXPECT_EQ(last[col("particles")], 300);
  EXPECT_EQ(last[col("removed")], 0);
  // The bed is at rest (kinetic energy per particle << m g d), so the plate force balances
  // gravity; the residual is the still-decaying motion, below 1 %.
  EXPECT_NEAR(-last[col("plate_fz")], weight, 0.01 * weight);
  EXPECT_NEAR(last[col("plate_fx")], 0.0, 0.01 * weight);
  for (const char* f : {"summary.json", "particles.pvd", "wall_plate.pvd", "open_in_paraview.py",
                        "final_particles.csv"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
}
