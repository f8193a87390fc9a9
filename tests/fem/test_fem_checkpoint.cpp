// Checkpoint and restart of the Substrate (3D): a run restarted from a checkpoint continues bit
// for bit (field, time, energy account, solver counters) on the same number of ranks, with the
// Jacobian reused across the checkpoint as the uninterrupted run reused it; the field is read
// on another partition (a 1-rank substrate reads what the 2-rank one wrote and the other way
// round, Q1 and Q2, whose hanging vertices share support points with coarse edge dofs); a
// checkpoint of another substrate is refused with InputError on every rank; the output series
// continues. Registered as verification_fem_checkpoint (1 rank) and ..._np2.

#include "base/archive.hpp"
#include "fem/substrate.hpp"
#include "fem_test_plate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace {

using namespace pulvis;
using namespace pulvis::fem;

/// The test plate of test_fem_substrate.cpp (fem_test_plate.hpp: a fused PA12 block at 400 K
/// below the top, one refinement level in the top millimetre: hanging nodes), heated slowly from
/// below (330 K at 0.1 s), with convection and radiation on the coupled top and a flux out of
/// one side: every term of the residual and the radiation linearisation are in play. `cells`
/// per axis in x and y.
SubstrateSettings plate(unsigned degree = 1, unsigned cells = 4) {
  return fixtures::test_plate(degree, cells, fixtures::PlateHeater{0.1, 330});
}

/// Deposit points on cells, faces, edges, vertices and hanging nodes: the special points off the
/// heater face (whose Dirichlet nodes would take no heat).
std::vector<Vec3> deposit_points() {
  std::vector<Vec3> out;
  for (const Vec3& p : fixtures::special_points())
    if (p.z > -2e-3)
      out.push_back(p);
  return out;
}

/// A lattice over the plate (vertices, edges, faces and cell interiors) and the deposit points.
std::vector<Vec3> probe_points() {
  std::vector<Vec3> out = deposit_points();
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j)
      for (int k = 0; k <= 8; ++k)
        out.push_back({0.5e-3 * i, 0.5e-3 * j, -2e-3 + 0.25e-3 * k});
  return out;
}

/// Step `step` of the test sequence: deposits, then a step (Δt halves after step 3). Small
/// deposits: the linearisation point moves by less than 2 % over steps 2, 3 and 5, which reuse
/// the Jacobian of the step before (radiation: a new J in steps 0, 1 and 4).
void step_with_deposits(Substrate& model, int step) {
  const auto          points = deposit_points();
  std::vector<double> joules;
  for (std::size_t k = 0; k < points.size(); ++k)
    joules.push_back(2e-5 * (1.0 + 0.1 * static_cast<double>(k)) * (step % 2 ? 1.0 : 0.5));
  model.deposit(points, joules);
  model.advance(step < 4 ? 2e-3 : 1e-3);
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::current_path() / "fem_test_output" /
                   fmt::format("checkpoint_{}_np{}", name, ParallelSession::n_ranks());
  if (ParallelSession::this_rank() == 0) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return dir;
}

/// Writes `model`'s checkpoint to `file` from `writer` (true on the writing rank only).
void checkpoint(const Substrate& model, const std::filesystem::path& file, bool writer) {
  ArchiveWriter out(file, writer);
  model.write_checkpoint(out, "fem");
  out.commit();
}

void restart(Substrate& model, const std::filesystem::path& file) {
  const ArchiveReader in(file);
  model.read_checkpoint(in, "fem");
}

struct Snapshot {
  std::vector<double> at_points, probes;
  double              t_min = 0, t_mean = 0, t_max = 0, time = 0;
  EnergyAccount       account;
  SolverStats         stats;
};

Snapshot snapshot(const Substrate& model, unsigned probe_set) {
  return {model.temperature_at(probe_points()),
          model.probe_temperatures(probe_set),
          model.min_temperature(),
          model.mean_temperature(),
          model.max_temperature(),
          model.time(),
          model.account(),
          model.solver_stats()};
}

void expect_same_terms(const EnergyTerms& a, const EnergyTerms& b, const std::string& what) {
  EXPECT_EQ(a.dirichlet, b.dirichlet) << what;
  EXPECT_EQ(a.flux, b.flux) << what;
  EXPECT_EQ(a.convection, b.convection) << what;
  EXPECT_EQ(a.radiation, b.radiation) << what;
  EXPECT_EQ(a.source, b.source) << what;
  EXPECT_EQ(a.deposited, b.deposited) << what;
}

/// Bit for bit: every comparison is ==.
void expect_identical(const Snapshot& a, const Snapshot& b, const std::string& what) {
  ASSERT_EQ(a.at_points.size(), b.at_points.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < a.at_points.size(); ++k)
    differ += a.at_points[k] != b.at_points[k] ? 1 : 0;
  EXPECT_EQ(differ, 0u) << what << ": points with another temperature, e.g. "
                        << a.at_points[0] - b.at_points[0];
  EXPECT_EQ(a.probes, b.probes) << what;
  EXPECT_EQ(a.t_min, b.t_min) << what;
  EXPECT_EQ(a.t_mean, b.t_mean) << what;
  EXPECT_EQ(a.t_max, b.t_max) << what;
  EXPECT_EQ(a.time, b.time) << what;
  const EnergyAccount &x = a.account, &y = b.account;
  EXPECT_EQ(x.stored_energy, y.stored_energy) << what;
  EXPECT_EQ(x.stored_change, y.stored_change) << what;
  EXPECT_EQ(x.imbalance, y.imbalance) << what;
  EXPECT_EQ(x.step_stored_change, y.step_stored_change) << what;
  EXPECT_EQ(x.step_imbalance, y.step_imbalance) << what;
  expect_same_terms(x.heat_in, y.heat_in, what + ", heat_in");
  expect_same_terms(x.step_heat_in, y.step_heat_in, what + ", step_heat_in");
  EXPECT_EQ(a.stats.preconditioner, b.stats.preconditioner) << what;
  EXPECT_EQ(a.stats.max_fourier, b.stats.max_fourier) << what;
  EXPECT_EQ(a.stats.setups, b.stats.setups) << what;
  EXPECT_EQ(a.stats.linear_solves, b.stats.linear_solves) << what;
  EXPECT_EQ(a.stats.cg_iterations, b.stats.cg_iterations) << what;
}

TEST(SubstrateCheckpoint, RestartContinuesBitForBit) {
  using Choice     = SubstrateSettings::Preconditioner;
  const auto dir   = scratch("restart");
  const int  steps = 6;
  // Jacobi (the automatic choice here) and BoomerAMG; a checkpoint before any step, with the
  // Jacobian of step 1 in use (reused in steps 2 and 3), and with the one of step 4 (Δt halved).
  for (const Choice choice : {Choice::automatic, Choice::amg})
    for (const int at : {0, 2, 5}) {
      SubstrateSettings settings = plate();
      settings.preconditioner    = choice;
      const auto file =
          dir / fmt::format("{}_at_{}.h5", choice == Choice::amg ? "amg" : "auto", at);
      // The uninterrupted run writes a checkpoint after `at` steps on its way.
      Substrate      run(settings, MPI_COMM_WORLD);
      const unsigned run_probes = run.add_probe_set(probe_points());
      unsigned long  setups_at  = 0;
      double         time_at    = 0;
      for (int step = 0; step < steps; ++step) {
        if (step == at) {
          checkpoint(run, file, ParallelSession::this_rank() == 0);
          setups_at = run.solver_stats().setups;
          time_at   = run.time();
        }
        step_with_deposits(run, step);
        // The reuse path is exercised: the Jacobian in use at the checkpoint (Δt unchanged, T*
        // moved by less than 2 %) serves the step after it.
        if (at > 0 && step == at) {
          EXPECT_EQ(run.solver_stats().setups, setups_at) << "J was not reused in step " << at;
        }
      }
      MPI_Barrier(MPI_COMM_WORLD);

      // A fresh substrate of the same settings restarts from it.
      Substrate      again(settings, MPI_COMM_WORLD);
      const unsigned again_probes = again.add_probe_set(probe_points());
      restart(again, file);
      EXPECT_EQ(again.time(), time_at);
      for (int step = at; step < steps; ++step)
        step_with_deposits(again, step);
      expect_identical(snapshot(run, run_probes), snapshot(again, again_probes),
                       fmt::format("restart after {} steps", at));
      EXPECT_EQ(run.solver_stats().preconditioner, choice == Choice::amg ? "amg" : "jacobi");
    }
}

TEST(SubstrateCheckpoint, FieldIsReadOnAnyPartition) {
  const auto dir = scratch("partition");
  for (unsigned degree : {1u, 2u}) {
    const auto points = probe_points();
    // The world substrate (1 or 2 ranks) writes; a 1-rank substrate on every rank reads.
    Substrate world(plate(degree), MPI_COMM_WORLD);
    for (int step = 0; step < 2; ++step)
      step_with_deposits(world, step);
    const auto from_world = dir / fmt::format("world_q{}.h5", degree);
    checkpoint(world, from_world, ParallelSession::this_rank() == 0);
    MPI_Barrier(MPI_COMM_WORLD);
    Substrate alone(plate(degree), MPI_COMM_SELF);
    restart(alone, from_world);
    EXPECT_EQ(alone.temperature_at(points), world.temperature_at(points)) << "Q" << degree;
    EXPECT_EQ(alone.account().stored_energy, world.account().stored_energy) << "Q" << degree;
    EXPECT_EQ(alone.time(), world.time());

    // A 1-rank substrate (one on every rank, rank 0 writes) to the world substrate.
    Substrate self(plate(degree), MPI_COMM_SELF);
    for (int step = 0; step < 3; ++step)
      step_with_deposits(self, step);
    const auto from_self = dir / fmt::format("self_q{}.h5", degree);
    checkpoint(self, from_self, ParallelSession::this_rank() == 0);
    MPI_Barrier(MPI_COMM_WORLD);
    restart(world, from_self);
    EXPECT_EQ(world.temperature_at(points), self.temperature_at(points)) << "Q" << degree;
    EXPECT_EQ(world.max_temperature(), self.max_temperature()) << "Q" << degree;
    EXPECT_EQ(world.solver_stats().setups, self.solver_stats().setups);
    // And it goes on from there (on another partition: equal to solver tolerance).
    step_with_deposits(world, 3);
    step_with_deposits(self, 3);
    const auto a = world.temperature_at(points), b = self.temperature_at(points);
    for (std::size_t k = 0; k < a.size(); ++k)
      ASSERT_NEAR(a[k], b[k], 1e-7) << "Q" << degree << " point " << k;
  }
}

/// Reading `file` into a substrate of `settings` throws InputError whose text holds `needle`
/// and the file's name, on every rank, and leaves the substrate as it was.
void expect_refused(const SubstrateSettings& settings, const std::filesystem::path& file,
                    const std::string& needle) {
  Substrate other(settings, MPI_COMM_WORLD);
  try {
    restart(other, file);
    ADD_FAILURE() << "a checkpoint of another substrate was accepted (" << needle << ")";
  } catch (const InputError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find(needle), std::string::npos) << text;
    EXPECT_NE(text.find(file.filename().string()), std::string::npos) << text;
  }
  EXPECT_EQ(other.time(), 0.0);
  EXPECT_EQ(other.account().heat_in.deposited, 0.0);
}

TEST(SubstrateCheckpoint, RefusesAnotherSubstrate) {
  const auto dir  = scratch("refuse");
  const auto file = dir / "plate.h5";
  {
    Substrate model(plate(), MPI_COMM_WORLD);
    step_with_deposits(model, 0);
    checkpoint(model, file, ParallelSession::this_rank() == 0);
    MPI_Barrier(MPI_COMM_WORLD);
    // Deposits not yet stepped cannot be checkpointed.
    model.deposit({{2e-3, 2e-3, 0}}, {1e-3});
    EXPECT_THROW(checkpoint(model, dir / "pending.h5", ParallelSession::this_rank() == 0), Error);
  }
  expect_refused(plate(1, 8), file, "n_cells");
  expect_refused(plate(2), file, "degree");
  SubstrateSettings crank_nicolson = plate();
  crank_nicolson.theta             = 0.5;
  expect_refused(crank_nicolson, file, "theta");
  SubstrateSettings lumped = plate();
  lumped.lumped_mass       = true;
  expect_refused(lumped, file, "lumped");
  // The same numbers of cells and dofs on a thicker plate: found by the support points.
  SubstrateSettings thicker = plate();
  thicker.mesh.lower        = {0, 0, -3e-3};
  expect_refused(thicker, file, "another mesh");
  // Not a checkpoint at all.
  const auto junk = dir / "junk.h5";
  if (ParallelSession::this_rank() == 0)
    std::ofstream(junk) << "not HDF5\n";
  MPI_Barrier(MPI_COMM_WORLD);
  Substrate model(plate(), MPI_COMM_WORLD);
  EXPECT_THROW(restart(model, junk), InputError);
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream     in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(SubstrateCheckpoint, OutputSeriesContinues) {
  const auto dir  = scratch("series");
  const auto out  = dir / "out";
  const auto file = dir / "step3.h5";
  {
    // The killed run: frames at steps 0 and 2, the checkpoint at step 3, a frame at step 5.
    Substrate run(plate(), MPI_COMM_WORLD);
    run.write_output(out, run.time());
    for (int step = 0; step < 5; ++step) {
      if (step == 3)
        checkpoint(run, file, ParallelSession::this_rank() == 0);
      step_with_deposits(run, step);
      if (step == 1 || step == 4)
        run.write_output(out, run.time());
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
  Substrate again(plate(), MPI_COMM_WORLD);
  restart(again, file);
  step_with_deposits(again, 3);
  again.write_output(out, again.time());
  MPI_Barrier(MPI_COMM_WORLD);
  if (ParallelSession::this_rank() == 0) {
    EXPECT_TRUE(std::filesystem::exists(out / "substrate_00004.pvtu"));
    const std::string pvd = read_text(out / "substrate.pvd");
    for (const char* frame :
         {"substrate_00000.pvtu", "substrate_00002.pvtu", "substrate_00004.pvtu"})
      EXPECT_NE(pvd.find(frame), std::string::npos) << frame << " missing in\n" << pvd;
    EXPECT_EQ(pvd.find("substrate_00005.pvtu"), std::string::npos) << pvd;
    EXPECT_LT(pvd.find("substrate_00002.pvtu"), pvd.find("substrate_00004.pvtu")) << pvd;
    EXPECT_NE(pvd.find("timestep=\"0.008\""), std::string::npos) << pvd;
  }
}

} // namespace

int main(int argc, char** argv) {
  pulvis::fem::ParallelSession session(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
