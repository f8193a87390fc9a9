// Everything thermal is absent in a scene without heat (heat.hpp: "a scene without a `heat`
// section has enabled == false and the engine allocates and computes nothing thermal"), and heat
// without softening leaves the mechanics untouched.
//
// (1) The jostling bed of test_heat_bed without heat: no temperature or heat-capacity arrays, no
//     thermal links after steps with many contacts (a plain wall and periodic ghosts included),
//     an empty ledger.
// (2) The same bed with heat on (conduction, no softening): the trajectories are bit-for-bit those
//     of the run without heat (the thermal branch computes the same forces), and the thermal
//     arrays follow the particles (sizes n_local, with ghosts appended for temperature).
#include "heat_common.hpp"

#include <gtest/gtest.h>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

TEST(HeatAbsent, NoThermalStateWithoutHeat) {
  Bed bed = make_bed(false);
  EXPECT_TRUE(bed.particles.temperature.empty());
  Solver solver(bed.settings, std::move(bed.particles), std::move(bed.walls));
  EXPECT_FALSE(solver.has_heat());
  std::size_t max_contacts = 0;
  for (long k = 1; k <= 20000; ++k) {
    solver.step();
    max_contacts = std::max(max_contacts, solver.n_contacts());
    if (k % 500 == 0) {
      EXPECT_TRUE(solver.heat().links.empty());
      EXPECT_TRUE(solver.heat().wall_links.empty());
    }
  }
  EXPECT_GT(max_contacts, 100u);
  EXPECT_GT(solver.particles().n_ghost(), 0u) << "periodic images were in play";
  EXPECT_TRUE(solver.particles().temperature.empty());
  EXPECT_TRUE(solver.particles().heat_capacity.empty());
  EXPECT_FALSE(solver.particles().has_heat());
  EXPECT_TRUE(solver.heat().links.empty());
  EXPECT_TRUE(solver.heat().wall_links.empty());
  EXPECT_TRUE(solver.heat_ledger().wall_in.empty());
  EXPECT_EQ(solver.heat_ledger().turnover, 0.0);
  EXPECT_EQ(solver.heat_ledger().stored_initial, 0.0);
  EXPECT_EQ(solver.walls()[0].heat.into_powder, 0.0);
  EXPECT_TRUE(solver.walls()[0].heat.deposits.empty());
}

TEST(HeatAbsent, HeatWithoutSofteningLeavesTheMechanicsAlone) {
  Bed    cold = make_bed(false), hot = make_bed(true);
  Solver a(cold.settings, std::move(cold.particles), std::move(cold.walls));
  Solver b(hot.settings, std::move(hot.particles), std::move(hot.walls));
  a.run_steps(8000);
  b.run_steps(8000);
  ASSERT_GT(b.heat_ledger().turnover, 0.0) << "heat flowed";
  const ById ra = by_id(a.particles()), rb = by_id(b.particles());
  ASSERT_EQ(ra.x.size(), rb.x.size());
  for (std::size_t i = 0; i < ra.x.size(); ++i) {
    EXPECT_EQ(ra.x[i].x, rb.x[i].x);
    EXPECT_EQ(ra.x[i].y, rb.x[i].y);
    EXPECT_EQ(ra.x[i].z, rb.x[i].z);
    EXPECT_EQ(ra.v[i].z, rb.v[i].z);
    EXPECT_EQ(ra.w[i].x, rb.w[i].x);
  }
  EXPECT_EQ(b.particles().heat_capacity.size(), b.particles().n_local);
  EXPECT_EQ(b.particles().temperature.size(), b.particles().size());
}

} // namespace
