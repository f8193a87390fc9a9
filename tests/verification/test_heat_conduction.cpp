// Conduction through static contacts (docs/verification.md, "Particle heat") against the
// closed-form solutions.
//
// (1) Two spheres in static contact, insulated (no gas, no radiation, no walls, no gravity).
//     Batchelor & O'Brien: Q = H (T_2 - T_1), H = 4 k_eff a, k_eff = k_1 k_2/(k_1 + k_2), a the
//     contact radius sqrt(R* xi) (times (E*_real/E*_sim)^(-x) when a real modulus is given). Then
//     C_1 dT_1/dt = H (T_2 - T_1) = -C_2 dT_2/dt: the difference decays as exp(-t/tau),
//     tau = C_1 C_2 / (H (C_1 + C_2)), and C_1 T_1 + C_2 T_2 is constant.
//     Holding the contact: the spheres overlap by xi at zero velocity, and are made so heavy
//     (density 1e20 kg/m^3; C = m c is set by c) that the contact force moves them by < 1e-12 of
//     xi over the run: the overlap, hence H, is constant (checked).
// (2) A sphere resting under gravity on a plane wall at a fixed temperature: H = 4 a k_p k_w /
//     (k_p + k_w), a = sqrt(R xi_static), T - T_w decays with tau = m c / H. Then a ramped
//     (scheduled) wall temperature, T_w = T_0 + r t until t_1 and T_w(t_1) after: the first-order
//     system C dT/dt = H (T_w(t) - T) has T = T_w - r tau (1 - exp(-t/tau)) on the ramp and
//     T = T_w(t_1) - (T_w(t_1) - T(t_1)) exp(-(t - t_1)/tau) after it.
// (3) A chain of N spheres between a hot and a cold wall: in steady state the same heat Q flows
//     through the series of conductances 1/R = 1/(2/H_w + (N-1)/H_p), and each contact drops
//     Q/H: T_1 = T_h - Q/H_w, T_(k+1) = T_k - Q/H_p. The two walls' heat accounts show +Q and -Q.
//
// Tolerances (from the method): the integrator is forward Euler with steps dt << tau; for a
// decay it gives (1 - dt/tau)^n, i.e. a fitted time constant tau (1 - dt/(2 tau) + ...): with
// dt = tau/1000 that is 5e-4, and the tests allow 0.5 %. For the ramp the Euler lag is r (tau -
// dt), an error of dt/tau of the lag; 0.5 % of the lag is allowed. The steady state of the chain is
// the fixed point of the Euler map, which is the exact steady state: after 20 slowest time
// constants the residue is e^-20; 0.5 % is allowed. Energy: each step rounds every T once (relative
// 1e-16), so sum C T drifts like sqrt(steps) 1e-16: 1e-13 is allowed.
#include "heat_common.hpp"

#include "dem/contact/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

constexpr double kHeavy = 1e20; // [kg/m^3]: a sphere that does not move

struct PairCase {
  double real_youngs = 0; // of material A; 0: none
  double exponent    = 1.0 / 3.0;
};

void two_spheres(const PairCase& pc) {
  const double r1 = 1e-3, r2 = 0.6e-3, xi = 1e-7;
  const double e1 = 1e8, nu1 = 0.3, e2 = 2e8, nu2 = 0.25;
  const double k1 = 2, k2 = 15;
  const double r_star = r1 * r2 / (r1 + r2);
  const double a      = std::sqrt(r_star * xi);
  double       factor = 1;
  if (pc.real_youngs > 0)
    factor =
        std::pow(e_star(pc.real_youngs, nu1, e2, nu2) / e_star(e1, nu1, e2, nu2), -pc.exponent);
  const double h = 4 * k1 * k2 / (k1 + k2) * a * factor;
  // C_1 = 1.5 tau H, C_2 = 2 C_1: C1 C2/(C1 + C2) = tau H.
  const double tau = 1e-3, dt = 1e-6;
  const double c1 = 1.5 * tau * h, c2 = 2 * c1;
  const double m1 = sphere_mass(r1, kHeavy), m2 = sphere_mass(r2, kHeavy);
  Material     ma        = thermal_material(e1, kHeavy, nu1, c1 / m1, k1);
  Material     mb        = thermal_material(e2, kHeavy, nu2, c2 / m2, k2);
  ma.real_youngs_modulus = pc.real_youngs;
  SolverSettings s       = heat_settings({ma, mb}, dt, 0.1 * r2);
  s.heat.radius_exponent = pc.exponent;
  ParticleStore p;
  p.add({0, 0, 0}, {}, r1, kHeavy, 0, 0);
  p.add({r1 + r2 - xi, 0, 0}, {}, r2, kHeavy, 1, 1);
  const double t1 = 400, t2 = 300;
  enable_heat(p, {t1, t2}, s.materials);
  Solver solver(s, std::move(p), {});
  solver.keep_links(true); // read below
  EXPECT_NEAR(capacity_of(solver, 0), c1, 1e-14 * c1);
  const double energy0   = thermal_energy(solver);
  const double common    = (c1 * t1 + c2 * t2) / (c1 + c2);
  double       max_drift = 0;
  for (long k = 1; k <= 4000; ++k) {
    solver.step();
    max_drift = std::max(max_drift, std::abs(thermal_energy(solver) - energy0) / energy0);
    if (k == 1) {
      ASSERT_EQ(solver.heat().links.size(), 1u);
      EXPECT_NEAR(solver.heat().links[0].h, h, 1e-9 * h) << "H = 4 k_eff a (a_real/a_sim)";
    }
    if (k % 1000 == 0) {
      const double d   = temperature_of(solver, 0) - temperature_of(solver, 1);
      const double fit = solver.time() / std::log((t1 - t2) / d);
      EXPECT_NEAR(fit / tau, 1.0, 5e-3) << "fitted tau at step " << k;
      // Both approach the common temperature from their own side.
      EXPECT_GT(temperature_of(solver, 0), common);
      EXPECT_LT(temperature_of(solver, 1), common);
    }
  }
  EXPECT_LT(max_drift, 1e-13) << "C1 T1 + C2 T2 conserved";
  const auto&  q  = solver.particles();
  const double ov = r1 + r2 - norm(q.x[0] - q.x[1]);
  EXPECT_NEAR(ov, xi, 1e-6 * xi) << "the contact stayed put";
  EXPECT_EQ(solver.heat().substeps(), 1);
  EXPECT_LT(solver.heat_ledger().imbalance(solver.particles()), 1e-12);
}

TEST(HeatConduction, TwoSpheresRelaxToTheCommonTemperature) {
  two_spheres({});
}
TEST(HeatConduction, TwoSpheresWithRealModulusQuasiStatic) {
  two_spheres({2e11, 1.0 / 3.0});
}
TEST(HeatConduction, TwoSpheresWithRealModulusImpacts) {
  two_spheres({2e11, 0.2});
}

// A sphere resting under gravity on an isothermal wall.
struct WallRest {
  double r = 1e-3, rho = 2500, e = 1e8, nu = 0.3, kp = 2, kw = 50, g = 9.81;
  double xi = 0, a = 0, h = 0, dt = 0, tau = 0, c = 0;
  WallRest() {
    const double mass = sphere_mass(r, rho);
    const double es   = e_star(e, nu, e, nu);
    xi                = hertz_overlap(mass * g, es, r);
    a                 = std::sqrt(r * xi);
    h                 = 4 * a * kp * kw / (kp + kw);
    dt                = 0.1 * rayleigh_time(r, rho, e, nu);
    tau               = 1000 * dt;
    c                 = tau * h / mass; // C = m c = tau H
  }
  Solver make(WallThermal thermal, double t0) const {
    const Material mp = thermal_material(e, rho, nu, c, kp, 0.5);
    const Material mw = thermal_material(e, rho, nu, 500, kw, 0.5);
    SolverSettings s  = heat_settings({mp, mw}, dt, 0.1 * r);
    s.gravity         = {0, 0, -g};
    ParticleStore p;
    p.add({0, 0, r - xi}, {}, r, rho, 0, 0);
    enable_heat(p, {t0}, s.materials);
    PlaneGeometry floor;
    floor.normal = {0, 0, 1};
    Wall w("plate", floor, 1);
    w.thermal = std::move(thermal);
    return Solver(s, std::move(p), {w});
  }
};

TEST(HeatConduction, SphereOnIsothermalWall) {
  const WallRest wr;
  WallThermal    th;
  th.mode             = WallThermal::Mode::fixed;
  th.temperature      = 400;
  const double t0     = 300;
  Solver       solver = wr.make(th, t0);
  for (long k = 1; k <= 5000; ++k) {
    solver.step();
    if (k == 1) {
      ASSERT_EQ(solver.heat().wall_links.size(), 1u);
      EXPECT_NEAR(solver.heat().wall_links[0].h, wr.h, 1e-6 * wr.h)
          << "H = 4 a k_p k_w/(k_p + k_w)";
    }
    if (k % 1000 == 0) {
      const double d   = 400 - solver.particles().temperature[0];
      const double fit = solver.time() / std::log((400 - t0) / d);
      EXPECT_NEAR(fit / wr.tau, 1.0, 5e-3) << "fitted tau at step " << k;
      EXPECT_NEAR(wr.r - solver.particles().x[0].z, wr.xi, 1e-6 * wr.xi) << "resting";
    }
  }
  // Everything the particle gained came through the wall.
  const double gained =
      solver.particles().heat_capacity[0] * (solver.particles().temperature[0] - t0);
  EXPECT_NEAR(solver.walls()[0].heat.into_powder, gained, 1e-12 * gained);
  EXPECT_NEAR(solver.heat_ledger().wall_in[0], gained, 1e-12 * gained);
  EXPECT_LT(solver.heat_ledger().imbalance(solver.particles()), 1e-12);
}

TEST(HeatConduction, SphereOnWallWithRampedTemperature) {
  const WallRest wr;
  const double   t0 = 300, t1 = 3 * wr.tau, rate = 100 / t1; // 100 K over 3 tau
  WallThermal    th;
  th.mode             = WallThermal::Mode::schedule;
  th.schedule         = {{0.0, t0}, {t1, t0 + rate * t1}};
  Solver       solver = wr.make(th, t0);
  const double lag    = rate * wr.tau;
  double       worst  = 0;
  for (long k = 1; k <= 6000; ++k) {
    solver.step();
    const double t = solver.time();
    double       exact;
    if (t <= t1) {
      exact = t0 + rate * t - lag * (1 - std::exp(-t / wr.tau));
    } else {
      const double at_t1 = t0 + rate * t1 - lag * (1 - std::exp(-t1 / wr.tau));
      const double tw    = t0 + rate * t1;
      exact              = tw - (tw - at_t1) * std::exp(-(t - t1) / wr.tau);
    }
    worst = std::max(worst, std::abs(solver.particles().temperature[0] - exact) / lag);
  }
  EXPECT_LT(worst, 5e-3) << "largest error, as a fraction of the ramp lag r tau";
  EXPECT_LT(solver.heat_ledger().imbalance(solver.particles()), 1e-12);
}

TEST(HeatConduction, ChainBetweenHotAndColdWalls) {
  constexpr int  n = 8;
  const double   r = 0.5e-3, rho = 2500, e = 1e8, nu = 0.3, kp = 1, kw = 20;
  const double   xi_p = 1e-7, xi_w = xi_p * std::cbrt(0.5); // equal Hertz forces: R*_w = 2 R*_p
  const double   a_p = std::sqrt(0.5 * r * xi_p), a_w = std::sqrt(r * xi_w);
  const double   h_p = 4 * kp * kp / (kp + kp) * a_p, h_w = 4 * a_w * kp * kw / (kp + kw);
  const double   dt      = 0.1 * rayleigh_time(r, rho, e, nu);
  const double   c       = 50 * dt * h_p / sphere_mass(r, rho); // C / H_p = 50 dt
  const Material mp      = thermal_material(e, rho, nu, c, kp, 0.5);
  const Material mw      = thermal_material(e, rho, nu, 500, kw, 0.5);
  const SolverSettings s = heat_settings({mp, mw}, dt, 0.1 * r);
  ParticleStore        p;
  double               x = r - xi_w;
  for (int k = 0; k < n; ++k, x += 2 * r - xi_p)
    p.add({x, 0, 0}, {}, r, rho, 0, std::uint32_t(k));
  const double length = x - (2 * r - xi_p) + r - xi_w;
  const double th = 500, tc = 300;
  enable_heat(p, std::vector<double>(n, tc), s.materials);
  PlaneGeometry hot_g, cold_g;
  hot_g.point   = {0, 0, 0};
  hot_g.normal  = {1, 0, 0};
  cold_g.point  = {length, 0, 0};
  cold_g.normal = {-1, 0, 0};
  Wall hot("hot", hot_g, 1), cold("cold", cold_g, 1);
  hot.thermal.mode         = WallThermal::Mode::fixed;
  hot.thermal.temperature  = th;
  cold.thermal.mode        = WallThermal::Mode::fixed;
  cold.thermal.temperature = tc;
  Solver solver(s, std::move(p), {hot, cold});
  EXPECT_EQ(solver.n_contacts(), std::size_t(n + 1));

  const double q = (th - tc) / (2 / h_w + (n - 1) / h_p); // series conductances
  solver.run_steps(8000); // 160 C/H_p, about 20 slowest time constants
  const double hot0  = solver.walls()[0].heat.into_powder,
               cold0 = solver.walls()[1].heat.into_powder;
  const double led0 = solver.heat_ledger().wall_in[0], led1 = solver.heat_ledger().wall_in[1];
  const double t_a = solver.time();
  solver.run_steps(1000);
  const double span   = solver.time() - t_a;
  const double q_hot  = (solver.walls()[0].heat.into_powder - hot0) / span;
  const double q_cold = (solver.walls()[1].heat.into_powder - cold0) / span;
  EXPECT_NEAR(q_hot / q, 1.0, 5e-3) << "steady flow in through the hot wall";
  EXPECT_NEAR(-q_cold / q, 1.0, 5e-3) << "steady flow out through the cold wall";
  EXPECT_LT(std::abs(q_hot + q_cold), 5e-3 * q) << "equal and opposite";
  EXPECT_NEAR((solver.heat_ledger().wall_in[0] - led0) / span, q_hot, 1e-9 * q);
  EXPECT_NEAR((solver.heat_ledger().wall_in[1] - led1) / span, q_cold, 1e-9 * q);
  // The profile of the resistance network.
  double expect = th - q / h_w;
  for (int k = 0; k < n; ++k, expect -= q / h_p) {
    const double t = temperature_of(solver, std::uint32_t(k));
    EXPECT_NEAR((t - tc) / (expect - tc), 1.0, 5e-3) << "particle " << k;
  }
  EXPECT_NEAR(expect + q / h_p - q / h_w, tc, 1e-9 * tc); // the drops add up (the theory itself)
  EXPECT_EQ(solver.n_contacts(), std::size_t(n + 1)) << "the chain held";
  EXPECT_LT(solver.heat_ledger().imbalance(solver.particles()), 1e-12);
}

} // namespace
