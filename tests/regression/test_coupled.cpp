// A whole coupled run: spheres at 393 K settle on the FEM substrate whose bottom is held at 430 K.
// Conservative exchange: the substrate receives exactly the joules the particles gain from it, and
// one energy ledger over both models (particles, substrate, heater) closes to round-off; the same
// with clumps (tests/scenes/coupled_clumps.yaml).
#include "app/run/run.hpp"
#include "app/scene/scene.hpp"
#include "fem/substrate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace pulvis;

namespace {
void check_coupled_ledger(const std::string& scene_file, const std::string& folder) {
  const auto out = std::filesystem::temp_directory_path() / folder;
  // On 2 ranks (regression_coupled_np2) rank 0 clears the folder before anyone writes.
  if (fem::ParallelSession::this_rank() == 0)
    std::filesystem::remove_all(out);
  MPI_Barrier(MPI_COMM_WORLD);
  auto scene = app::load_scene(scene_file, {}, true);
  ASSERT_TRUE(scene.has_particles && scene.has_substrate);
  app::RunOptions opt;
  opt.out_dir = out;
  opt.vtk     = false;
  app::run_scene(scene, opt);

  std::ifstream in(out / "series.csv");
  std::string   line;
  std::getline(in, line);
  std::vector<std::string> h;
  std::stringstream        hs(line);
  for (std::string c; std::getline(hs, c, ',');)
    h.push_back(c);
  auto col = [&](const std::string& n) {
    return std::size_t(std::find(h.begin(), h.end(), n) - h.begin());
  };
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream   ss(line);
    std::vector<double> r;
    for (std::string c; std::getline(ss, c, ',');)
      r.push_back(std::stod(c));
    rows.push_back(r);
  }
  ASSERT_GT(rows.size(), 5u);
  for (const auto& r : rows) {
    // The substrate receives what the particles lose: exactly, up to the printed precision.
    EXPECT_NEAR(r[col("heat_into_substrate")], -r[col("heat_from_plate")],
                1e-9 * std::abs(r[col("heat_from_plate")]) + 1e-20);
    EXPECT_LE(r[col("coupled_energy_imbalance")], 1e-9) << "t = " << r[col("time")];
  }
  // Heat flows from the hotter plate into the powder.
  EXPECT_GT(rows.back()[col("heat_from_plate")], 0.0);
  EXPECT_GT(rows.back()[col("temperature_mean")], 393.0);
  EXPECT_LT(rows.back()[col("temperature_max")], 430.0);
}

} // namespace

TEST(Coupled, LedgerClosesAndExchangeIsConservative) {
  check_coupled_ledger("tests/scenes/coupled_settle.yaml", "pulvis_coupled");
}

// The same with clumps (one temperature per body, conduction through every sub-sphere contact
// with the plate): the coupled ledger closes to the same 1e-9.
TEST(Coupled, LedgerClosesWithClumps) {
  check_coupled_ledger("tests/scenes/coupled_clumps.yaml", "pulvis_coupled_clumps");
}

int main(int argc, char** argv) {
  pulvis::fem::ParallelSession parallel(argc, argv); // MPI and PETSc for the substrate
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
