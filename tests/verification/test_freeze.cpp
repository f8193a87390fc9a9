// Frozen powder (dem::Solver::freeze_below; docs/build.md, "Frozen powder"; docs/verification.md)
// against closed forms. A frozen particle is at rest by decree and stays a contact partner:
//
// (1) Two frozen spheres overlapping by xi, with no gravity and no damping: unfrozen they would
//     fly apart. Frozen, they stay where they are (bit for bit) and conduct through their contact
//     as two spheres held in static contact do (Batchelor & O'Brien, as test_heat_conduction.cpp):
//     H = 4 k_eff a, a = sqrt(R* xi), the difference T_1 - T_2 decays with tau = C_1 C_2 /
//     (H (C_1 + C_2)), and C_1 T_1 + C_2 T_2 is constant. Also with E*(T) softening on: Hertz's
//     contact radius does not depend on E*, so the frozen contact conducts the same.
// (2) A sphere under gravity comes to rest on a frozen sphere that nothing holds up: the frozen one
//     does not move (bit for bit) and the moving one rests at the static Hertz overlap of its
//     weight, m g = (4/3) E* sqrt(R*) xi^(3/2), R* = r_1 r_2 / (r_1 + r_2), as on a fixed sphere.
// (3) A frozen sphere overlapping an isothermal plane by xi: T - T_w decays with tau = C / H_w,
//     H_w = 4 a k_p k_w / (k_p + k_w), a = sqrt(r xi), all the heat through the wall's account.
// (4) A frozen clump (a dumbbell, its centre of mass below the height) is hit head-on by a falling
//     sphere: the body's centre and orientation stay bit for bit, and the sphere rebounds at
//     e v_in, as off a fixed partner (off the free body it would be 0.41 v_in).
// (5) What "static" judges: the frozen particles are left out of the count of free particles.
//
// Tolerances: as test_heat_conduction.cpp, forward Euler with dt = tau/1000 gives a fitted tau off
// by dt/(2 tau) = 5e-4 (0.5 % allowed); the static overlap is the fixed point of the damped
// Verlet map (after 60 damped periods the residue is below 1e-12; 1e-6 allowed).
#include "heat_common.hpp"

#include "dem/contact/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

constexpr double kR = 1e-3, kRho = 2500, kE = 1e7, kNu = 0.3;

/// Hertz with restitution damping (e = 0.5) in a closed 2 m box under gravity, step dt.
SolverSettings still_box(double dt) {
  SolverSettings s;
  s.domain.lower = {-1, -1, -1};
  s.domain.upper = {1, 1, 1};
  s.gravity      = {0, 0, -9.81};
  s.contact      = choose<Hertz, RestitutionDamping>();
  s.materials    = {make_material(kE, kRho, kNu, 0.5, 0, 0.5)};
  s.skin         = 0.1 * kR;
  s.dt           = dt;
  return s;
}

void two_frozen_spheres(bool softening) {
  const double r1 = 1e-3, r2 = 0.6e-3, xi = 1e-6;
  const double k1 = 2, k2 = 15;
  const double r_star = r1 * r2 / (r1 + r2);
  const double h      = 4 * k1 * k2 / (k1 + k2) * std::sqrt(r_star * xi);
  // C_1 = 1.5 tau H, C_2 = 2 C_1: C1 C2 / (C1 + C2) = tau H.
  const double   tau = 1e-3, c1 = 1.5 * tau * h, c2 = 2 * c1;
  Material       ma = thermal_material(kE, kRho, kNu, c1 / sphere_mass(r1, kRho), k1);
  Material       mb = thermal_material(kE, kRho, kNu, c2 / sphere_mass(r2, kRho), k2);
  SolverSettings s  = heat_settings({ma, mb}, tau / 1000, 0.1 * r2);
  if (softening) { // E*(T) of Luding et al.: contacts soften on the way to 450 K
    s.heat.softening        = true;
    s.heat.alpha            = 2;
    s.heat.melt_temperature = 451;
    s.heat.melt_width       = 20;
  }
  ParticleStore p;
  p.add({0, 0, 0}, {}, r1, kRho, 0, 0);
  p.add({r1 + r2 - xi, 0, 0}, {}, r2, kRho, 1, 1);
  const double t1 = 440, t2 = 300;
  enable_heat(p, {t1, t2}, s.materials);
  Solver solver(s, std::move(p), {});
  solver.freeze_below(1.0);
  const Vec3   x1 = solver.particles().x[index_of(solver.particles(), 0)];
  const Vec3   x2 = solver.particles().x[index_of(solver.particles(), 1)];
  const double e0 = thermal_energy(solver);
  for (long k = 1; k <= 3000; ++k) {
    solver.step();
    if (k % 1000 == 0) {
      const double d   = temperature_of(solver, 0) - temperature_of(solver, 1);
      const double fit = solver.time() / std::log((t1 - t2) / d);
      EXPECT_NEAR(fit / tau, 1.0, 5e-3) << "fitted tau at step " << k;
    }
  }
  const auto& q = solver.particles();
  EXPECT_EQ(q.x[index_of(q, 0)], x1) << "a frozen sphere does not move";
  EXPECT_EQ(q.x[index_of(q, 1)], x2);
  EXPECT_EQ(q.v[index_of(q, 0)], Vec3{});
  EXPECT_NEAR(thermal_energy(solver), e0, 1e-13 * e0);
  EXPECT_EQ(solver.n_contacts(), 1u);
  EXPECT_EQ(solver.n_frozen(), 2u);
}

} // namespace

TEST(Freeze, TwoFrozenSpheresConductThroughTheirContact) {
  two_frozen_spheres(false);
}
TEST(Freeze, TwoFrozenSpheresConductTheSameWithSoftening) {
  two_frozen_spheres(true);
}

TEST(Freeze, SphereRestsOnAFrozenSphereAtTheHertzOverlap) {
  const SolverSettings s = still_box(0.1 * rayleigh_time(kR, kRho, kE, kNu));
  ParticleStore        p;
  p.add({0, 0, 0}, {}, kR, kRho, 0, 0);                   // frozen: nothing holds it up
  p.add({0, 0, 2 * kR + 1e-6}, {}, 0.8 * kR, kRho, 0, 1); // falls onto it and rests
  Solver solver(s, std::move(p), {});
  solver.freeze_below(0.5 * kR);
  EXPECT_EQ(solver.n_frozen(), 1u);
  const double r_star = kR * 0.8 * kR / (1.8 * kR);
  const double weight = sphere_mass(0.8 * kR, kRho) * 9.81;
  const double xi     = hertz_overlap(weight, e_star(kE, kNu, kE, kNu), r_star);
  // The contact's period 2 pi sqrt(m / k), k = 2 E* a: run 60 of them.
  const double k_n    = 2 * e_star(kE, kNu, kE, kNu) * std::sqrt(r_star * xi);
  const double period = 2 * kPi * std::sqrt(sphere_mass(0.8 * kR, kRho) / k_n);
  solver.run_steps(long(60 * period / s.dt));
  const auto& q = solver.particles();
  EXPECT_EQ(q.x[index_of(q, 0)], (Vec3{0, 0, 0})) << "the frozen sphere moved";
  const double gap = 1.8 * kR - q.x[index_of(q, 1)].z;
  EXPECT_NEAR(gap / xi, 1.0, 1e-6) << "static Hertz overlap on a fixed partner";
  const auto totals = solver.totals();
  EXPECT_EQ(totals.n_free, 1u) << "the frozen sphere is not a free particle";
  EXPECT_LT(totals.kinetic_free, 1e-20);
}

TEST(Freeze, FrozenSphereOnIsothermalWall) {
  const double   xi = 1e-6, kp = 2, kw = 50;
  const double   a = std::sqrt(kR * xi), h = 4 * a * kp * kw / (kp + kw);
  const double   tau = 1e-3, c = tau * h / sphere_mass(kR, kRho); // C = tau H
  SolverSettings s = heat_settings(
      {thermal_material(kE, kRho, kNu, c, kp), thermal_material(kE, kRho, kNu, 500, kw)},
      tau / 1000, 0.1 * kR);
  s.gravity = {0, 0, -9.81}; // frozen: gravity moves nothing
  ParticleStore p;
  p.add({0, 0, kR - xi}, {}, kR, kRho, 0, 0);
  enable_heat(p, {300}, s.materials);
  Wall w("plate", floor_plane(), 1);
  w.thermal.mode        = WallThermal::Mode::fixed;
  w.thermal.temperature = 400;
  Solver solver(s, std::move(p), {w});
  solver.freeze_below(kR);
  for (long k = 1; k <= 3000; ++k) {
    solver.step();
    if (k % 1000 == 0) {
      const double d   = 400 - solver.particles().temperature[0];
      const double fit = solver.time() / std::log(100 / d);
      EXPECT_NEAR(fit / tau, 1.0, 5e-3) << "fitted tau at step " << k;
    }
  }
  EXPECT_EQ(solver.particles().x[0], (Vec3{0, 0, kR - xi}));
  const double gained =
      solver.particles().heat_capacity[0] * (solver.particles().temperature[0] - 300);
  EXPECT_NEAR(solver.walls()[0].heat.into_powder, gained, 1e-12 * gained);
  EXPECT_LT(solver.heat_ledger().imbalance(solver.particles()), 1e-12);
  EXPECT_EQ(solver.walls()[0].force, Vec3{}) << "a frozen contact carries no force";
}

TEST(Freeze, FrozenClumpHoldsStillUnderAnImpact) {
  const SolverSettings s     = still_box(0.1 * rayleigh_time(0.5 * kR, kRho, kE, kNu));
  const ClumpShape     shape = dumbbell_shape(kR, 1.5 * kR);
  ParticleStore        p;
  BodyStore            bodies;
  std::uint32_t        next = 0;
  ClumpPlacement       where;
  where.centre = {0, 0, 0};
  add_clump(p, bodies, shape, 0, where, kRho, 0, next, 0);
  const std::uint32_t ball = next; // head-on onto the sub-sphere at x = 0.75 r
  const double        gap = 1e-5, v0 = 0.05;
  p.add({0.75 * kR, 0, 1.5 * kR + gap}, {0, 0, -v0}, 0.5 * kR, kRho, 0, ball);
  Solver solver(s, std::move(p), {}, std::move(bodies));
  solver.freeze_below(0.1 * kR); // the body's centre of mass is below; its sub-spheres reach above
  const Vec3               x0   = solver.bodies().x[0];
  const Eigen::Quaterniond q0   = solver.bodies().q[0];
  double                   v_up = 0;
  for (long k = 0; k < 4000; ++k) {
    solver.step();
    v_up = std::max(v_up, solver.particles().v[index_of(solver.particles(), ball)].z);
  }
  EXPECT_EQ(solver.bodies().x[0], x0) << "the frozen body moved";
  EXPECT_EQ(solver.bodies().q[0].coeffs(), q0.coeffs()) << "the frozen body turned";
  // Off a fixed partner the rebound is e v_in (restitution damping: e = 0.5 whatever m*), less
  // what gravity takes during the contact (g t_c ~ 1e-3 m/s: 6 % allowed). Off the body free
  // (16 times the sphere's mass) it would be (e M - m)/(M + m) v_in = 0.41 v_in.
  const double v_in = std::sqrt(v0 * v0 + 2 * 9.81 * gap);
  std::printf("sphere off the frozen clump: rebound %.5f m/s = %.4f e v_in\n", v_up,
              v_up / (0.5 * v_in));
  EXPECT_NEAR(v_up / (0.5 * v_in), 1.0, 0.06) << "the sphere bounced as off a fixed partner";
  EXPECT_EQ(solver.n_frozen(), 2u) << "both sub-spheres of the frozen body";
}

TEST(Freeze, TheHeightOnlyRises) {
  ParticleStore p;
  p.add({0, 0, 0}, {}, kR, kRho, 0, 0);
  Solver solver(still_box(1e-6), std::move(p), {});
  EXPECT_EQ(solver.frozen_below(), -INFINITY);
  EXPECT_EQ(solver.n_frozen(), 0u);
  solver.freeze_below(0.5);
  solver.freeze_below(0.1);
  EXPECT_EQ(solver.frozen_below(), 0.5);
  EXPECT_EQ(solver.n_frozen(), 1u);
}
