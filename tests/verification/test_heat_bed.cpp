// Energy conservation of conduction in a jostling bed (docs/verification.md, "Particle heat";
// heat_integrator.hpp).
//
// A few hundred spheres with random temperatures settle and jostle in a box periodic in x and y
// over an adiabatic floor (no wall temperature), with no gas and no radiation: no heat enters or
// leaves, so sum C_i T_i is constant. Each link of a step moves the same joules out of one
// particle and into the other (pairs across the periodic faces included, ghosts mapped to their
// owners), so the sum changes by round-off only: each step rounds every T once (relative 1e-16,
// random signs), a drift of order sqrt(steps / n) 1e-16 of the total. Allowed: 1e-12 relative
// over the run, and 1e-12 for HeatLedger::imbalance() (|stored change - net in| / turnover).
// The exchange is an average of neighbours' temperatures with positive weights (sub-step <= the
// shortest time constant), so no temperature leaves the initial range (maximum principle), and
// heat must actually have flowed: the C-weighted variance of the temperatures falls, never rises.
#include "heat_common.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

/// C-weighted variance of the temperatures, sum C (T - T_mean)^2 / sum C: conduction can only
/// lower it (d/dt = -2 sum_links H (T_i - T_j)^2 / sum C).
double spread(const ParticleStore& p) {
  double c = 0, e = 0, v = 0;
  for (std::size_t i = 0; i < p.n_local; ++i)
    c += p.heat_capacity[i], e += p.heat_capacity[i] * p.temperature[i];
  const double mean = e / c;
  for (std::size_t i = 0; i < p.n_local; ++i)
    v += p.heat_capacity[i] * (p.temperature[i] - mean) * (p.temperature[i] - mean);
  return v / c;
}

TEST(HeatBed, InsulatedBedConservesThermalEnergy) {
  Bed          bed = make_bed(true);
  const auto   n   = bed.particles.n_local;
  const double t_lo =
      *std::min_element(bed.particles.temperature.begin(), bed.particles.temperature.end());
  const double t_hi =
      *std::max_element(bed.particles.temperature.begin(), bed.particles.temperature.end());
  ASSERT_TRUE(bed.walls[0].thermal.mode == WallThermal::Mode::adiabatic);
  Solver solver(bed.settings, std::move(bed.particles), std::move(bed.walls));
  solver.keep_links(true); // to count them
  const double e0 = thermal_energy(solver), s0 = spread(solver.particles());
  const auto   builds0 = solver.neighbors().n_builds();
  double       drift = 0, worst_imbalance = 0, last_spread = s0;
  std::size_t  max_links = 0;
  for (long k = 1; k <= 30000; ++k) {
    solver.step();
    max_links = std::max(max_links, solver.heat().links.size());
    if (k % 50 == 0) {
      drift = std::max(drift, std::abs(thermal_energy(solver) - e0) / e0);
      worst_imbalance =
          std::max(worst_imbalance, solver.heat_ledger().imbalance(solver.particles()));
      const double sp = spread(solver.particles());
      ASSERT_LE(sp, last_spread * (1 + 1e-12)) << "step " << k;
      last_spread   = sp;
      const auto& t = solver.particles().temperature;
      for (std::size_t i = 0; i < solver.particles().n_local; ++i) {
        ASSERT_GE(t[i], t_lo - 1e-9) << "step " << k;
        ASSERT_LE(t[i], t_hi + 1e-9) << "step " << k;
      }
    }
  }
  ASSERT_EQ(solver.particles().n_local, n) << "no particle left the box";
  EXPECT_GT(solver.neighbors().n_builds(), builds0 + 2)
      << "the bed moved: lists rebuilt, particles reordered";
  EXPECT_GT(max_links, n / 2) << "conducting contacts";
  EXPECT_TRUE(solver.heat().wall_links.empty()) << "an adiabatic floor conducts nothing";
  EXPECT_LT(spread(solver.particles()), 0.5 * s0) << "heat flowed";
  EXPECT_LT(drift, 1e-12) << "sum C T constant";
  const auto& led = solver.heat_ledger();
  EXPECT_GT(led.turnover, 0.1 * e0 * 1e-3);
  EXPECT_LT(worst_imbalance, 1e-12);
  EXPECT_LT(led.imbalance(solver.particles()), 1e-12);
  ASSERT_EQ(led.wall_in.size(), 1u);
  EXPECT_EQ(led.wall_in[0], 0.0);
  EXPECT_EQ(solver.walls()[0].heat.into_powder, 0.0);
  EXPECT_EQ(led.convection_in + led.radiation_in + led.removed_out, 0.0);
}

} // namespace
