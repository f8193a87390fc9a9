// Stability of the temperature integration for any mechanical step (dem/heat/heat_integrator.hpp;
// heat_integrator.hpp): heat made so fast (tiny heat capacity) that the mechanical step exceeds
// the thermal time constants several times over.
//
// Theory. Forward Euler on C dT/dt = -L T (L the conductance Laplacian, plus the external terms on
// the diagonal) multiplies each mode by (1 - ds lambda) per sub-step ds. Gershgorin bounds the
// eigenvalues of C^-1 L by 2 g_i/C_i = 2/tau_i (g_i the sum of conductances of body i), so
//   - ds <= tau_min keeps |1 - ds lambda| <= 1 (bounded, and a convex average: no temperature
//     leaves the range of its neighbours'), but a pair of equal spheres at ds = tau_min swaps
//     temperatures every sub-step, and for ds near tau_min it overshoots the common temperature;
//   - ds <= tau_min / 2 keeps 0 <= 1 - ds lambda <= 1: every mode decays monotonically, and since
//     (1 - x) <= e^-x, never slower than the exact solution.
// So the checks are: HeatIntegrator::substeps() > 1; at every step no overshoot past the common
// (or wall, or background) temperature; the difference non-increasing and below the exact
// envelope dT_0 exp(-t/tau) (plus round-off); sum C T conserved (1e-13 relative, as in
// test_heat_conduction).
#include "heat_common.hpp"

#include "dem/contact/time_step.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

constexpr double kHeavy = 1e20; // [kg/m^3]: spheres that do not move (see test_heat_conduction)

/// Two heavy spheres in contact, C_2 = ratio C_1, with dt = steps_per_tau_min x tau_min.
void fast_pair(double ratio, double dt_over_tau_min) {
  const double         r = 1e-3, xi = 1e-7, k = 5, dt = 1e-6;
  const double         h  = 4 * k * k / (k + k) * std::sqrt(0.5 * r * xi);
  const double         c1 = h * dt / dt_over_tau_min; // tau_min = C_1 / H (C_1 the smaller)
  const double         c2 = ratio * c1;
  const double         m  = sphere_mass(r, kHeavy);
  const Material       ma = thermal_material(1e8, kHeavy, 0.3, c1 / m, k);
  const Material       mb = thermal_material(1e8, kHeavy, 0.3, c2 / m, k);
  const SolverSettings s  = heat_settings({ma, mb}, dt, 0.1 * r);
  ParticleStore        p;
  p.add({0, 0, 0}, {}, r, kHeavy, 0, 0);
  p.add({2 * r - xi, 0, 0}, {}, r, kHeavy, 1, 1);
  const double t1 = 500, t2 = 300;
  enable_heat(p, {t1, t2}, s.materials);
  Solver       solver(s, std::move(p), {});
  const double common = (c1 * t1 + c2 * t2) / (c1 + c2);
  const double tau    = c1 * c2 / (h * (c1 + c2));
  const double e0     = thermal_energy(solver);
  const double eps    = 1e-12 * t1;
  double       last   = t1 - t2;
  for (long n = 1; n <= 30; ++n) {
    solver.step();
    EXPECT_GT(solver.heat().substeps(), 1);
    const double a = temperature_of(solver, 0), b = temperature_of(solver, 1), d = a - b;
    ASSERT_GE(a, common - eps) << "the hot sphere overshot the common temperature, step " << n;
    ASSERT_LE(b, common + eps) << "the cold sphere overshot the common temperature, step " << n;
    ASSERT_LE(d, last + eps) << "step " << n;
    ASSERT_LE(d, (t1 - t2) * std::exp(-solver.time() / tau) + eps)
        << "slower than exact, step " << n;
    EXPECT_LT(std::abs(thermal_energy(solver) - e0) / e0, 1e-13);
    last = d;
  }
  EXPECT_NEAR(temperature_of(solver, 0), common, eps);
}

TEST(HeatStability, EqualPairThreeTauPerStep) {
  fast_pair(1, 2.99);
}
TEST(HeatStability, EqualPairFourTauPerStep) {
  fast_pair(1, 3.99);
}
TEST(HeatStability, UnequalPair) {
  fast_pair(3, 4.5);
}
TEST(HeatStability, EqualPairFarBeyond) {
  fast_pair(1, 137.3);
}

TEST(HeatStability, SphereOnHotWall) {
  const double   r = 1e-3, rho = 2500, e = 1e8, nu = 0.3, g = 9.81, kp = 2, kw = 50;
  const double   mass = sphere_mass(r, rho);
  const double   xi   = hertz_overlap(mass * g, e_star(e, nu, e, nu), r);
  const double   h    = 4 * std::sqrt(r * xi) * kp * kw / (kp + kw);
  const double   dt   = 0.1 * rayleigh_time(r, rho, e, nu);
  const double   tau  = dt / 7.5;
  SolverSettings s    = heat_settings({thermal_material(e, rho, nu, tau * h / mass, kp, 0.5),
                                       thermal_material(e, rho, nu, 500, kw, 0.5)},
                                      dt, 0.1 * r);
  s.gravity           = {0, 0, -g};
  ParticleStore p;
  p.add({0, 0, r - xi}, {}, r, rho, 0, 0);
  const double t0 = 300, tw = 450;
  enable_heat(p, {t0}, s.materials);
  PlaneGeometry floor;
  Wall          w("plate", floor, 1);
  w.thermal.mode        = WallThermal::Mode::fixed;
  w.thermal.temperature = tw;
  Solver solver(s, std::move(p), {w});
  double last = t0;
  for (long n = 1; n <= 20; ++n) {
    solver.step();
    EXPECT_GT(solver.heat().substeps(), 1);
    const double t = solver.particles().temperature[0];
    ASSERT_LE(t, tw + 1e-12 * tw) << "overshot the wall temperature, step " << n;
    ASSERT_GE(t, last - 1e-12 * tw) << "step " << n;
    ASSERT_LE(tw - t, (tw - t0) * std::exp(-solver.time() / tau) + 1e-12 * tw) << "step " << n;
    last = t;
  }
  const double gained = solver.particles().heat_capacity[0] * (last - t0);
  EXPECT_NEAR(solver.heat_ledger().wall_in[0], gained, 1e-9 * gained);
}

TEST(HeatStability, FastRadiation) {
  const double r = 1e-3, rho = 2500, tb = 300, t0 = 1500, dt = 1e-4;
  Material     m = thermal_material(1e8, rho, 0.3, 1, 1);
  m.emissivity   = 0.9;
  // tau of the linearised exchange at T_0: C / (4 eps sigma A T_0^3) = dt / 10.
  const double area = 4 * kPi * r * r;
  m.heat_capacity =
      dt / 10 * 4 * m.emissivity * kStefanBoltzmann * area * t0 * t0 * t0 / sphere_mass(r, rho);
  SolverSettings s              = heat_settings({m}, dt, 0.1 * r);
  s.heat.radiation              = true;
  s.heat.background_temperature = tb;
  ParticleStore p;
  p.add({0, 0, 0}, {}, r, rho, 0, 0);
  enable_heat(p, {t0}, s.materials);
  Solver solver(s, std::move(p), {});
  double last = t0;
  for (long n = 1; n <= 200; ++n) {
    solver.step();
    const double t = solver.particles().temperature[0];
    ASSERT_TRUE(std::isfinite(t));
    ASSERT_GE(t, tb - 1e-12 * tb) << "overshot the background, step " << n;
    ASSERT_LE(t, last + 1e-12 * tb) << "step " << n;
    last = t;
  }
  const double lost = solver.particles().heat_capacity[0] * (last - t0);
  EXPECT_NEAR(solver.heat_ledger().radiation_in, lost, 1e-9 * std::abs(lost));
  EXPECT_LT(last - tb, 0.05 * (t0 - tb)) << "it did cool";
}

TEST(HeatStability, FastBed) {
  // The jostling bed of test_heat_bed with heat 1e4 times faster: C/H ~ 0.03 dt.
  Bed bed = make_bed(true);
  for (auto& c : bed.particles.heat_capacity)
    c *= 1e-4;
  const double t_lo =
      *std::min_element(bed.particles.temperature.begin(), bed.particles.temperature.end());
  const double t_hi =
      *std::max_element(bed.particles.temperature.begin(), bed.particles.temperature.end());
  Solver       solver(bed.settings, std::move(bed.particles), std::move(bed.walls));
  const double e0      = thermal_energy(solver);
  int          max_sub = 0;
  for (long k = 1; k <= 12000; ++k) {
    solver.step();
    max_sub = std::max(max_sub, solver.heat().substeps());
    if (k % 100 == 0) {
      const auto& t = solver.particles().temperature;
      for (std::size_t i = 0; i < solver.particles().n_local; ++i) {
        ASSERT_TRUE(std::isfinite(t[i]));
        ASSERT_GE(t[i], t_lo - 1e-9) << "step " << k;
        ASSERT_LE(t[i], t_hi + 1e-9) << "step " << k;
      }
    }
  }
  EXPECT_GT(max_sub, 1);
  EXPECT_LT(std::abs(thermal_energy(solver) - e0) / e0, 1e-12);
  EXPECT_LT(solver.heat_ledger().imbalance(solver.particles()), 1e-12);
}

// A step keeps its thermal links only when its heat needs them (Solver::keep_links): two spheres
// meet with heat so fast that their first contact step needs sub-steps, which the step before
// (no contact, no conductance) did not announce; the links are then made after the forces. The
// run must equal, bit for bit, one that records every step's links.
TEST(HeatStability, LinksMadeAfterTheForcesGiveTheSameRun) {
  const double   r = 1e-3, dt = 1e-6, v = 0.01, gap = 1e-6;
  const Material m   = thermal_material(1e8, 1000, 0.3, 1e-6, 5); // C = m c ~ 4e-12 J/K
  auto           run = [&](bool keep) {
    ParticleStore p;
    p.add({0, 0, 0}, {v, 0, 0}, r, 1000, 0, 0);
    p.add({2 * r + gap, 0, 0}, {-v, 0, 0}, r, 1000, 0, 1);
    enable_heat(p, {500, 300}, {m});
    auto solver = std::make_unique<Solver>(heat_settings({m}, dt, 0.1 * r), std::move(p),
                                           std::vector<Wall>{});
    solver->keep_links(keep);
    return solver;
  };
  auto         a = run(false), b = run(true);
  const double e0 = thermal_energy(*a), common = 400; // equal capacities: the mean of 500 and 300
  int          max_sub = 0;
  for (long k = 1; k <= 400; ++k) {
    a->step();
    b->step();
    max_sub = std::max(max_sub, a->heat().substeps());
    // Monotone sub-steps (file head): neither sphere crosses the common temperature.
    ASSERT_GE(temperature_of(*a, 0), common - 1e-9) << "step " << k;
    ASSERT_LE(temperature_of(*a, 1), common + 1e-9) << "step " << k;
    for (std::uint32_t id = 0; id < 2; ++id) {
      ASSERT_EQ(temperature_of(*a, id), temperature_of(*b, id)) << "step " << k;
      ASSERT_EQ(a->particles().x[index_of(a->particles(), id)].x,
                b->particles().x[index_of(b->particles(), id)].x)
          << "step " << k;
    }
  }
  EXPECT_GT(max_sub, 1) << "the contact needed sub-steps";
  EXPECT_GE(a->n_links_made_after(), 1u) << "the first contact step made its links afterwards";
  EXPECT_EQ(b->n_links_made_after(), 0u);
  // With C/H far below dt the contact equalises the pair within its first steps.
  EXPECT_LT(temperature_of(*a, 0) - temperature_of(*a, 1), 1e-6 * 200) << "heat flowed";
  EXPECT_LT(std::abs(thermal_energy(*a) - e0) / e0, 1e-13) << "C T_0 + C T_1 conserved";
  EXPECT_LT(a->heat_ledger().imbalance(a->particles()), 1e-12);
}

} // namespace
