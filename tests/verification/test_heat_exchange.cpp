// Heat exchange of a free sphere with its surroundings (docs/verification.md, "Particle heat"),
// against closed forms.
//
// (1) Radiation only: C dT/dt = -eps sigma A (T^4 - T_b^4). Separating,
//       1/(T^4 - b^4) = 1/(2 b^2) [1/(T^2 - b^2) - 1/(T^2 + b^2)],
//       F(T) = ln((T - b)/(T + b)) / (4 b^3) - atan(T/b) / (2 b^3),   dF/dT = 1/(T^4 - b^4),
//     so t(T) = (F(T_0) - F(T)) C / (eps sigma A): the time is exact in T; T(t) follows by
//     bisection. Checked for cooling (T_0 > T_b) and heating (T_0 < T_b).
// (2) Convection only with a given h: T - T_gas decays as exp(-t h A / C).
// (3) Ranz-Marshall: h = (2 + 0.6 Re^(1/2) Pr^(1/3)) k_f/d, Re = rho_f d |u_f - v_p| / mu_f,
//     Pr = c_f mu_f / k_f, written out here; the decay of a sphere moving at v_p through gas at u_f
//     follows exp(-t h A / C) with that h, and a sphere moving with the gas has Nu = 2.
// A = 4 pi r^2. Tolerance: forward Euler with dt = tau/2000 (tau the linearised time constant),
// an O(dt/tau) = 5e-4 relative error of T - T_b; 0.5 % is allowed.
#include "heat_common.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

constexpr double kR = 1e-3, kRho = 2500, kC = 500;

double area() {
  return 4 * kPi * kR * kR;
}
double capacity() {
  return sphere_mass(kR, kRho) * kC;
}

/// A lone sphere (no walls, no partners, no gravity) moving at v, in a box it does not leave.
Solver lone(SolverSettings s, double t0, Vec3 v = {}) {
  s.domain.lower = {-1e4, -1e4, -1e4};
  s.domain.upper = {1e4, 1e4, 1e4};
  ParticleStore p;
  p.add({0, 0, 0}, v, kR, kRho, 0, 0);
  enable_heat(p, {t0}, s.materials);
  return Solver(std::move(s), std::move(p), {});
}

double f_rad(double t, double b) {
  return std::log(std::abs(t - b) / (t + b)) / (4 * b * b * b) - std::atan(t / b) / (2 * b * b * b);
}

/// T(t) of dT/dt = -k (T^4 - b^4) from T_0, by bisection on the exact t(T).
double radiation_exact(double t0, double b, double k, double t) {
  double lo = std::min(t0, b), hi = std::max(t0, b);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double tm  = (f_rad(t0, b) - f_rad(mid, b)) / k; // time to reach mid
    // Cooling: T falls with time; reaching mid takes longer as mid nears b.
    if ((tm < t) == (t0 > b))
      hi = mid;
    else
      lo = mid;
  }
  return 0.5 * (lo + hi);
}

void radiation(double t0, double tb) {
  Material m                    = thermal_material(1e8, kRho, 0.3, kC, 1);
  m.emissivity                  = 0.8;
  const double   k              = m.emissivity * kStefanBoltzmann * area() / capacity();
  const double   tmx            = std::max(t0, tb);
  const double   tau            = 1 / (4 * k * tmx * tmx * tmx);
  SolverSettings s              = heat_settings({m}, tau / 2000, 0.1 * kR);
  s.heat.radiation              = true;
  s.heat.background_temperature = tb;
  Solver solver                 = lone(s, t0);
  double worst                  = 0;
  for (long n = 1; n <= 12000; ++n) { // 6 tau
    solver.step();
    if (n % 500 == 0) {
      const double exact = radiation_exact(t0, tb, k, solver.time());
      const double got   = solver.particles().temperature[0];
      worst              = std::max(worst, std::abs((got - tb) / (exact - tb) - 1));
    }
  }
  EXPECT_LT(worst, 5e-3) << "largest relative error of T - T_b";
  // The exact solution itself: the integrand check dF/dT = 1/(T^4 - b^4) at one point.
  const double tt = 0.5 * (t0 + tb), e = 1e-4 * tt;
  EXPECT_NEAR((f_rad(tt + e, tb) - f_rad(tt - e, tb)) / (2 * e) *
                  (std::pow(tt, 4) - std::pow(tb, 4)),
              1.0, 1e-6);
  // The ledger: all the change came by radiation.
  const auto&  led    = solver.heat_ledger();
  const double change = capacity() * (solver.particles().temperature[0] - t0);
  EXPECT_NEAR(led.radiation_in, change, 1e-10 * std::abs(change));
  EXPECT_LT(led.imbalance(solver.particles()), 1e-12);
}

TEST(HeatExchange, RadiativeCooling) {
  radiation(900, 300);
}
TEST(HeatExchange, RadiativeHeating) {
  radiation(300, 700);
}

/// Fitted time constant of the convective decay of a sphere moving at v through gas at u.
double convection_tau(SolverSettings s, double tau_expected, Vec3 v) {
  const double t0 = 400, tg = 300;
  s.dt                   = tau_expected / 2000;
  s.heat.convection      = true;
  s.heat.gas_temperature = tg;
  Solver solver          = lone(s, t0, v);
  solver.run_steps(6000);
  EXPECT_EQ(solver.particles().n_local, 1u);
  const double d = solver.particles().temperature[0] - tg;
  EXPECT_GT(d, 0);
  EXPECT_LT(solver.heat_ledger().imbalance(solver.particles()), 1e-12);
  EXPECT_NEAR(solver.heat_ledger().convection_in, capacity() * (d - (t0 - tg)),
              1e-10 * capacity() * (t0 - tg));
  return solver.time() / std::log((t0 - tg) / d);
}

TEST(HeatExchange, ConvectionWithGivenCoefficient) {
  const double   h = 80;
  SolverSettings s = heat_settings({thermal_material(1e8, kRho, 0.3, kC, 1)}, 1, 0.1 * kR);
  s.heat.h         = h;
  const double tau = capacity() / (h * area());
  EXPECT_NEAR(convection_tau(s, tau, {}) / tau, 1.0, 5e-3);
}

TEST(HeatExchange, RanzMarshall) {
  // Air at about 300 K.
  const double k_f = 0.026, rho_f = 1.18, mu_f = 1.85e-5, c_f = 1005, d = 2 * kR;
  auto         h_of = [&](double speed) {
    const double re = rho_f * d * speed / mu_f, pr = c_f * mu_f / k_f;
    return (2 + 0.6 * std::pow(re, 0.5) * std::pow(pr, 1.0 / 3.0)) * k_f / d;
  };
  for (double speed : {0.0, 0.01, 0.3, 2.0, 15.0})
    EXPECT_NEAR(ranz_marshall_h(d, k_f, rho_f, mu_f, c_f, speed) / h_of(speed), 1.0, 1e-12);
  EXPECT_NEAR(h_of(0), 2 * k_f / d, 1e-15); // Nu = 2 in stagnant gas

  SolverSettings s         = heat_settings({thermal_material(1e8, kRho, 0.3, kC, 1)}, 1, 0.1 * kR);
  s.heat.ranz_marshall     = true;
  s.heat.gas_conductivity  = k_f;
  s.heat.gas_density       = rho_f;
  s.heat.gas_viscosity     = mu_f;
  s.heat.gas_heat_capacity = c_f;
  s.heat.gas_velocity      = {1.5, 0, 0.5};
  // The sphere moves at v through the gas (no drag in the engine): relative speed |u - v|.
  const Vec3   v   = {-0.5, 0.2, 0.5};
  const double rel = norm(s.heat.gas_velocity - v);
  const double tau = capacity() / (h_of(rel) * area());
  EXPECT_NEAR(convection_tau(s, tau, v) / tau, 1.0, 5e-3) << "moving through the gas";
  const double tau_0 = capacity() / (h_of(0) * area());
  EXPECT_NEAR(convection_tau(s, tau_0, s.heat.gas_velocity) / tau_0, 1.0, 5e-3)
      << "moving with the gas: Nu = 2";
}

} // namespace
