// The coupling-facing Substrate (3D) on 1 and 2 MPI ranks: point deposits conserve energy
// exactly wherever the point lies (cell interior, face, edge, vertex, hanging node, rank
// boundary), the result does not depend on the number of ranks, the energy account closes, the
// runner and the check report work, and a Gmsh mesh is read with its materials.
// Registered twice: verification_fem_substrate (1 rank) and verification_fem_substrate_np2.

#include "fem/substrate.hpp"
#include "fem_test_plate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace {

using namespace pulvis;
using namespace pulvis::fem;

using fixtures::material;
using fixtures::special_points;

/// The test plate (fem_test_plate.hpp); with boundaries its heater reaches 430 K at 10 ms.
SubstrateSettings plate(unsigned degree, bool with_boundaries) {
  return fixtures::test_plate(
      degree, 4, with_boundaries ? std::optional(fixtures::PlateHeater{0.01, 430}) : std::nullopt);
}

TEST(SubstrateDeposit, ConservesEnergyOnFacesEdgesVerticesAndRanks) {
  for (unsigned degree : {1u, 2u}) {
    Substrate           plate_model(plate(degree, false), MPI_COMM_WORLD);
    const auto          points = special_points();
    std::vector<double> joules;
    double              total = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      joules.push_back(1e-3 * (1.0 + 0.1 * static_cast<double>(k)));
      total += joules.back();
    }
    plate_model.deposit(points, joules);
    plate_model.advance(1e-3);
    const EnergyAccount a = plate_model.account();
    EXPECT_NEAR(a.stored_change, total, 1e-9 * total) << "Q" << degree;
    EXPECT_NEAR(a.heat_in.deposited, total, 1e-12 * total);
    EXPECT_LT(std::abs(a.imbalance), 1e-9 * total);
    // Twice at the same vertex counts twice, not four or eight times.
    plate_model.deposit({{1e-3, 1e-3, -1e-3}, {1e-3, 1e-3, -1e-3}}, {0.5e-3, 0.25e-3});
    plate_model.advance(1e-3);
    EXPECT_NEAR(plate_model.account().step_stored_change, 0.75e-3, 1e-12);
  }
}

TEST(SubstrateDeposit, LumpedMassKeepsTheMaximumPrinciple) {
  // A short step after a point deposit: with consistent mass the neighbours of the heated node
  // dip below the initial temperature; the lumped heat capacity keeps T ≥ T_initial, and both
  // conserve the energy.
  for (bool lumped : {false, true}) {
    SubstrateSettings s                = plate(1, false);
    s.materials[1].initial_temperature = std::numeric_limits<double>::quiet_NaN();
    s.lumped_mass                      = lumped;
    Substrate model(s, MPI_COMM_WORLD);
    model.deposit({{2e-3, 2e-3, 0}}, {1e-2});
    model.advance(1e-5);
    EXPECT_NEAR(model.account().stored_change, 1e-2, 1e-12);
    if (lumped)
      EXPECT_GE(model.min_temperature(), 300 - 1e-9);
    else
      EXPECT_LT(model.min_temperature(), 300 - 1e-3);
  }
}

TEST(SubstrateDeposit, PointOutsideIsAnError) {
  Substrate plate_model(plate(1, false), MPI_COMM_WORLD);
  EXPECT_THROW(plate_model.deposit({{1e-3, 1e-3, 1e-4}}, {1.0}), RunError);
  EXPECT_THROW((void)plate_model.temperature_at({{5e-3, 1e-3, -1e-3}}), RunError);
}

struct RunResult {
  std::vector<double> temperatures;
  EnergyAccount       account;
  double              t_min = 0, t_mean = 0, t_max = 0;
};

RunResult heated_plate_run(MPI_Comm comm) {
  Substrate  model(plate(1, true), comm);
  const auto points = special_points();
  for (int step = 0; step < 5; ++step) {
    std::vector<double> joules(points.size(), 2e-3 * (step + 1));
    model.deposit(points, joules);
    model.advance(2e-3);
  }
  return {model.temperature_at(points), model.account(), model.min_temperature(),
          model.mean_temperature(), model.max_temperature()};
}

TEST(SubstrateParallel, SameResultOnAllRanksAsOnOne) {
  const RunResult world = heated_plate_run(MPI_COMM_WORLD);
  const RunResult self  = heated_plate_run(MPI_COMM_SELF);
  ASSERT_EQ(world.temperatures.size(), self.temperatures.size());
  for (std::size_t k = 0; k < world.temperatures.size(); ++k)
    EXPECT_NEAR(world.temperatures[k], self.temperatures[k], 1e-7) << "point " << k;
  const auto&  w     = world.account;
  const auto&  s     = self.account;
  const double scale = std::abs(w.heat_in.dirichlet) + std::abs(w.heat_in.convection) +
                       std::abs(w.heat_in.radiation) + std::abs(w.heat_in.flux) +
                       std::abs(w.heat_in.deposited);
  EXPECT_NEAR(w.stored_change, s.stored_change, 1e-8 * scale);
  EXPECT_NEAR(w.heat_in.dirichlet, s.heat_in.dirichlet, 1e-8 * scale);
  EXPECT_NEAR(w.heat_in.radiation, s.heat_in.radiation, 1e-8 * scale);
  EXPECT_NEAR(w.heat_in.convection, s.heat_in.convection, 1e-8 * scale);
  EXPECT_NEAR(w.heat_in.flux, -2e4 * 4e-3 * 2e-3 * 1e-2, 1e-9 * scale);
  EXPECT_NEAR(w.heat_in.deposited, 12 * 2e-3 * 15, 1e-12);
  EXPECT_NEAR(world.t_min, self.t_min, 1e-7);
  EXPECT_NEAR(world.t_max, self.t_max, 1e-7);
  EXPECT_NEAR(world.t_mean, self.t_mean, 1e-7);
  // The account closes to solver tolerance, with every route active.
  EXPECT_GT(w.heat_in.dirichlet, 0);
  EXPECT_NE(w.heat_in.convection, 0);
  EXPECT_NE(w.heat_in.radiation, 0);
  EXPECT_LT(std::abs(w.imbalance), 1e-7 * scale);
  EXPECT_LT(std::abs(s.imbalance), 1e-7 * scale);
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::current_path() / "fem_test_output" /
                   fmt::format("{}_np{}", name, ParallelSession::n_ranks());
  if (ParallelSession::this_rank() == 0) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return dir;
}

TEST(SubstrateRunner, WritesSeriesAndParaViewFiles) {
  SubstrateSettings s = plate(1, true);
  s.time_step         = 2e-3;
  s.output_interval   = 4e-3;
  const auto dir      = scratch("runner");
  run_substrate(s, 1e-2, dir);
  MPI_Barrier(MPI_COMM_WORLD);
  if (ParallelSession::this_rank() == 0) {
    std::ifstream csv(dir / "series.csv");
    std::string   line;
    int           lines = 0;
    std::getline(csv, line);
    EXPECT_NE(line.find("energy_imbalance"), std::string::npos);
    while (std::getline(csv, line))
      ++lines;
    EXPECT_EQ(lines, 6); // t = 0 and 5 steps
    EXPECT_TRUE(std::filesystem::exists(dir / "substrate.pvd"));
    std::ifstream     pvd(dir / "substrate.pvd");
    std::stringstream text;
    text << pvd.rdbuf();
    EXPECT_NE(text.str().find("timestep=\"0.01\""), std::string::npos) << text.str();
    EXPECT_TRUE(std::filesystem::exists(dir / "substrate_00005.pvtu"));
  }
  const std::string report = substrate_check_report(s);
  EXPECT_NE(report.find("dofs"), std::string::npos);
  EXPECT_NE(report.find("diffusion time"), std::string::npos);
  EXPECT_NE(report.find("top-surface mesh size 0.0005 m"), std::string::npos) << report;

  Substrate           model(s, MPI_COMM_WORLD);
  const SubstrateInfo in = model.info();
  EXPECT_NEAR(in.top_mesh_size, 0.5e-3, 1e-12);
  EXPECT_NEAR(in.thickness, 2e-3, 1e-12);
  EXPECT_NEAR(in.diffusion_time, 4e-6 / 4e-6, 1e-9); // (2 mm)² / 4e-6 m²/s = 1 s
  EXPECT_EQ(in.n_ranks, ParallelSession::n_ranks());
}

TEST(SubstrateMesh, GmshFileWithTwoMaterials) {
  const auto dir  = scratch("gmsh");
  const auto file = dir / "two_blocks.msh";
  if (ParallelSession::this_rank() == 0) {
    std::ofstream msh(file);
    msh << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n12\n";
    int id = 1;
    for (double z : {0.0, 1e-3, 2e-3})
      for (auto [x, y] : {std::pair{0.0, 0.0}, {1e-3, 0.0}, {1e-3, 1e-3}, {0.0, 1e-3}})
        msh << id++ << ' ' << x << ' ' << y << ' ' << z << '\n';
    msh << "$EndNodes\n$Elements\n3\n"
           "1 5 2 1 1 1 2 3 4 5 6 7 8\n"
           "2 5 2 2 2 5 6 7 8 9 10 11 12\n"
           "3 3 2 6 6 9 10 11 12\n$EndElements\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  SubstrateSettings s;
  s.materials           = {material("steel", 16, 8000, 500), material("pa12", 0.25, 1010, 1700)};
  s.mesh.source         = MeshSource::gmsh;
  s.mesh.gmsh_file      = file;
  s.mesh.gmsh_materials = {{1, "steel"}, {2, "pa12"}};
  s.mesh.global_refinements = 1;
  s.initial_temperature     = 300;
  BoundaryCondition top;
  top.ids                = {6};
  top.dirichlet          = true;
  top.temperature.times  = {0};
  top.temperature.values = {350};
  s.boundaries           = {top};
  Substrate model(s, MPI_COMM_WORLD);
  EXPECT_EQ(model.info().n_cells, 16u);
  const double volume = 1e-9;
  EXPECT_NEAR(model.account().stored_energy, (4e6 + 1010 * 1700) * volume * 300, 1e-9);
  for (int i = 0; i < 3; ++i)
    model.advance(1e6); // to steady state
  const auto t = model.temperature_at({{0.5e-3, 0.5e-3, 2e-3}, {0.5e-3, 0.5e-3, 0}});
  EXPECT_NEAR(t[0], 350, 1e-8);
  EXPECT_NEAR(t[1], 350, 1e-6);
}

} // namespace

int main(int argc, char** argv) {
  pulvis::fem::ParallelSession session(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
