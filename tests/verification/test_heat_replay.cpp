// Thermal replay (dem/heat/thermal_replay.hpp), the basis of the implicit coupling.
//
// A jostling bed with random temperatures over a floor whose temperature comes from a callback
// (as a coupled substrate's does); the top layer is thrown out of the domain during the window, so
// the window contains neighbour-list rebuilds that reorder the particles and drop some of them.
// 1. Replaying the recorded window with the same wall temperatures reproduces the first pass bit
//    for bit: temperatures, ledger, the wall's deposits (the replay calls the same integrator on
//    the same inputs, in the same order).
// 2. Replaying with the wall 1 K and 2 K warmer: the particle heat balance is linear in the wall
//    temperature (no radiation, constant convection), so the change of every temperature and of
//    the heat through the floor doubles, to round-off (the temperatures' rounding over the
//    window, 2e-10 K, and 1e-9 of the change), and the
//    ledger still closes (imbalance <= 1e-12).
#include "heat_common.hpp"

#include "dem/heat/thermal_replay.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

double floor_temperature(const Vec3& p, double t, double offset) {
  return 400 + 2e5 * p.x - 3e5 * p.y + 50 * t + offset;
}

struct Window {
  std::vector<double> temperature;
  HeatLedger          ledger;
  double              into_floor = 0, deposited = 0;
};

Window state(const Solver& s) {
  Window w;
  w.temperature.assign(s.particles().temperature.begin(),
                       s.particles().temperature.begin() + long(s.particles().n_local));
  w.ledger     = s.heat_ledger();
  w.into_floor = s.walls()[0].heat.into_powder;
  for (const auto& d : s.walls()[0].heat.deposits)
    w.deposited += d.energy;
  for (const auto& d : s.walls()[0].heat.orphans)
    w.deposited += d.energy;
  return w;
}

} // namespace

TEST(HeatReplay, ReproducesTheWindowAndIsLinearInTheWallTemperature) {
  Bed bed = make_bed(true, 5, 6);
  // The top layer flies upwards out of a lowered domain during the window.
  const double top = bed.particles.x[bed.particles.n_local - 1].z;
  // At 1 m/s the layer rises 1.2 mm during the 3000 steps (1.2 ms) before the window and leaves
  // 1.7 mm above during the window's 2500 steps.
  bed.settings.domain.upper.z = top + 1.7e-3;
  for (std::size_t i = 0; i < bed.particles.n_local; ++i)
    if (bed.particles.x[i].z > top - 4e-5)
      bed.particles.v[i].z = 1.0;
  auto& th      = bed.walls[0].thermal;
  th.mode       = WallThermal::Mode::callback;
  double offset = 0;
  th.at_point   = [&offset](const Vec3& p, double t) { return floor_temperature(p, t, offset); };
  Solver solver(bed.settings, std::move(bed.particles), std::move(bed.walls));
  solver.run_steps(3000); // contacts with the floor established

  const std::size_t n0      = solver.particles().n_local;
  const auto        builds0 = solver.neighbors().n_builds();
  ThermalRecord     record;
  solver.record_thermal(&record);
  solver.run_steps(2500);
  solver.record_thermal(nullptr);
  ASSERT_GT(solver.neighbors().n_builds(), builds0 + 1) << "the window must contain rebuilds";
  ASSERT_LT(solver.particles().n_local, n0) << "the window must drop particles";
  ASSERT_EQ(record.steps(), 2500u);
  const Window first = state(solver);
  ASSERT_GT(std::abs(first.into_floor - 0), 0.0);

  auto wall_t = [&](double off) {
    return [off](const Vec3& p, double t) { return floor_temperature(p, t, off); };
  };
  solver.replay_thermal(record, {0}, wall_t(0));
  const Window again = state(solver);
  for (std::size_t i = 0; i < first.temperature.size(); ++i)
    ASSERT_EQ(again.temperature[i], first.temperature[i]) << "particle " << i;
  EXPECT_EQ(again.ledger.turnover, first.ledger.turnover);
  EXPECT_EQ(again.ledger.removed_out, first.ledger.removed_out);
  EXPECT_EQ(again.ledger.wall_in[0], first.ledger.wall_in[0]);
  EXPECT_EQ(again.into_floor, first.into_floor);
  EXPECT_EQ(again.deposited, first.deposited);

  solver.replay_thermal(record, {0}, wall_t(1));
  const Window one = state(solver);
  EXPECT_LE(one.ledger.imbalance(solver.particles()), 1e-12);
  solver.replay_thermal(record, {0}, wall_t(2));
  const Window two = state(solver);
  EXPECT_LE(two.ledger.imbalance(solver.particles()), 1e-12);
  // Each step rounds every temperature (~500 K) once, relative 1.1e-16: over the 2500 steps at
  // most 2500 x 500 x 1.1e-16 = 1.4e-10 K apart, whatever the wall temperature.
  constexpr double kRoundOff = 2e-10;
  double           largest   = 0;
  for (std::size_t i = 0; i < first.temperature.size(); ++i) {
    const double d1 = one.temperature[i] - first.temperature[i];
    const double d2 = two.temperature[i] - first.temperature[i];
    largest         = std::max(largest, d1);
    EXPECT_NEAR(d2, 2 * d1, 1e-9 * std::abs(d1) + kRoundOff) << "particle " << i;
    EXPECT_GE(d1, -kRoundOff); // a warmer floor never cools a particle
  }
  EXPECT_GT(largest, 1e-6) << "the floor must have reached some particles";
  const double q1 = one.ledger.wall_in[0] - first.ledger.wall_in[0];
  const double q2 = two.ledger.wall_in[0] - first.ledger.wall_in[0];
  EXPECT_GT(q1, 0.0);
  EXPECT_NEAR(q2, 2 * q1, 1e-9 * q1);
  // The deposits for the substrate follow the ledger: what crossed the floor, joule for joule.
  EXPECT_NEAR(one.deposited - first.deposited, q1, 1e-9 * q1);
}
