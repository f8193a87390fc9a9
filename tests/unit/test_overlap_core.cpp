// The stiff core beyond an onset depth (dem/contact/overlap_core.hpp).
//
// (1) The law: below the onset a contact is bit for bit the law without the core; beyond it the
//     normal force is the soft law's plus m* w_c^2 (xi - xi_on) + m* w_c eta_c xi_dot exactly,
//     with w_c = 2 pi / (N dt) and xi_on = onset * max_overlap_fraction * l.
// (2) Ordinary contacts: a sphere dropped on the plate whose deepest overlap stays below the
//     onset runs bit for bit as without the core (restitution and contact time unchanged).
// (3) A fast impact that would go beyond the onset is stopped shallower by the core, and within
//     the depth limit; without the core the same impact goes past it.
// (4) Energy accounted: an elastic sphere squeezed between the plate and a press on a prescribed
//     path to beyond the onset, and released: the press's work equals the kinetic plus the
//     stored elastic energy (soft law and core, Solver::energies) at every step to O(dt^2), and
//     returns to zero when the press has left. Without the core's term in the elastic energy the
//     balance at the deepest point is off by the core's share (checked: more than 50 %).
#include "../verification/verification_common.hpp"

#include "dem/contact/contact_law.hpp"
#include "dem/contact/contact_laws.hpp"
#include "dem/contact/pair_params.hpp"
#include "dem/contact/time_step.hpp"
#include "dem/engine/solver.hpp"

#include "base/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

using namespace pulvis;
using namespace pulvis::dem;
using pulvis::dem::verification::floor_wall;
using pulvis::dem::verification::sphere_mass;

namespace {

constexpr double kR = 1e-3, kRho = 2500, kE = 1e8, kNu = 0.3;

Material material(double restitution) {
  return verification::make_material(kE, kRho, kNu, 0.5, 0, restitution);
}

SolverSettings settings(bool core, double restitution) {
  SolverSettings s;
  s.domain.lower               = {-0.01, -0.01, -0.01};
  s.domain.upper               = {0.01, 0.01, 0.01};
  s.gravity                    = {0, 0, 0};
  s.contact                    = choose<Hertz, ViscoelasticDamping>();
  Material m                   = material(restitution);
  m.damping.reference_speed    = 0.1;
  m.damping.reference_diameter = 2 * kR;
  s.materials                  = {m};
  s.skin                       = 0.05 * kR;
  s.dt                         = 0.02 * rayleigh_time(kR, kRho, kE, kNu);
  s.max_overlap_fraction       = 0.5;
  s.core.enabled               = core;
  return s;
}

/// Drops a sphere of radius kR on the plate at speed v; returns the deepest overlap / kR and
/// the rebound speed, and the trajectory's z at every step in `z`.
struct Drop {
  double              depth = 0, rebound = 0;
  std::vector<double> z;
};
Drop drop(double v, bool core, double restitution = 0.5) {
  ParticleStore p;
  p.add({0, 0, kR}, {0, 0, -v}, kR, kRho, 0, 0);
  Solver solver(settings(core, restitution), std::move(p), {floor_wall()});
  Drop   d;
  for (int k = 0; k < 200000; ++k) {
    solver.step();
    const auto& q = solver.particles();
    d.z.push_back(q.x[0].z);
    d.depth = std::max(d.depth, (kR - q.x[0].z) / kR);
    if (q.x[0].z > kR && q.v[0].z > 0) {
      d.rebound = q.v[0].z;
      break;
    }
  }
  return d;
}

} // namespace

TEST(OverlapCore, BeyondTheOnsetTheForceIsTheSoftLawPlusTheCoreSpring) {
  const SolverSettings s  = settings(true, 0.5);
  const PairTable      t  = PairTable(s.materials, s.contact, {}, s.core, s.max_overlap_fraction);
  const PairTable      t0 = PairTable(s.materials, s.contact);
  using Law =
      ContactLaw<Hertz, ViscoelasticDamping, CoulombSpring, NoRolling, NoTwisting, NoVanDerWaals>;
  const double m     = sphere_mass(kR, kRho);
  const double l     = kR;
  const double xi_on = 0.5 * 0.5 * l;
  const double w     = 2 * std::numbers::pi / (20 * s.dt);
  const double eta   = damping_ratio_for(ElasticExponent::linear, 0.5);
  for (const double xi : {0.1 * xi_on, 0.999 * xi_on, 1.001 * xi_on, 1.5 * xi_on, 1.9 * xi_on}) {
    for (const double xi_dot : {-0.01, 0.0, 0.02}) {
      ContactState c;
      c.n           = {0, 0, 1};
      c.overlap     = xi;
      c.r_star      = kR;
      c.m_star      = m;
      c.arm_i       = kR - xi;
      c.v_rel       = {0, 0, -xi_dot};
      c.depth_scale = l;
      ContactHistory h0, h1;
      const double   with    = Law::evaluate(t(0, 0), c, h0, s.dt).normal;
      const double   without = Law::evaluate(t0(0, 0), c, h1, s.dt).normal;
      if (xi <= xi_on) {
        EXPECT_EQ(with, without) << "below the onset the core adds exactly nothing, xi = " << xi;
      } else {
        const double core = m * w * (w * (xi - xi_on) + eta * xi_dot);
        EXPECT_NEAR(with, std::max(0.0, without + core), 1e-12 * std::abs(with)) << xi;
      }
    }
  }
}

TEST(OverlapCore, AnOrdinaryImpactIsBitForBitTheLawWithoutTheCore) {
  // 0.5 m/s onto the plate: Hertz depth 1.3 % of the radius, far below the onset (25 %).
  const Drop with = drop(0.5, true), without = drop(0.5, false);
  ASSERT_GT(with.rebound, 0);
  EXPECT_LT(with.depth, 0.05);
  ASSERT_EQ(with.z.size(), without.z.size()) << "the contact time changed";
  for (std::size_t k = 0; k < with.z.size(); ++k)
    ASSERT_EQ(with.z[k], without.z[k]) << "step " << k;
  EXPECT_EQ(with.rebound, without.rebound);
}

TEST(OverlapCore, AFastImpactIsStoppedWithinTheDepthLimit) {
  // An elastic impact whose Hertz depth would be 0.6 R (beyond the 0.5 R limit; the onset is at
  // 0.25 R): m v^2 / 2 = (8/15) E* sqrt(R) xi^(5/2) at xi = 0.6 R.
  const double e_star = kE / (2 * (1 - kNu * kNu));
  const double m      = sphere_mass(kR, kRho);
  const double xi     = 0.6 * kR;
  const double v = std::sqrt(2 * (8.0 / 15.0) * e_star * std::sqrt(kR) * std::pow(xi, 2.5) / m);
  // Without the core the run stops on the depth limit.
  EXPECT_THROW(drop(v, false, 1.0), RunError);
  const Drop with = drop(v, true, 1.0);
  std::printf("impact at %.3g m/s: depth %.3f R with the core (Hertz alone: 0.6 R), rebound "
              "%.4g m/s\n",
              v, with.depth, with.rebound);
  EXPECT_LT(with.depth, 0.5);
  EXPECT_GT(with.depth, 0.25);
  // Elastic core: the sphere leaves at its impact speed (Verlet's energy error only).
  EXPECT_NEAR(with.rebound, v, 1e-2 * v);
}

namespace {

/// An elastic sphere between the plate and a press coming down at 0.5 m/s until each contact
/// is 0.4 R deep (beyond the 0.25 R onset), then back up and away: no damping, no gravity, no
/// friction work (the squeeze is symmetric). At the step `dt_factor` x the default, with the
/// same core (its period 20 default steps).
struct PressBalance {
  double deepest    = 0; ///< deepest plate overlap / R
  double core_share = 0; ///< the core's share of the stored energy there
  double worst      = 0; ///< largest |work - (kinetic + elastic)| over the run / deepest energy
  double end        = 0; ///< the same at the end, the press gone
};
PressBalance press_balance(double dt_factor) {
  const double v_press = 0.5;
  const double travel  = 2 * 0.4 * kR;
  const double t_turn  = travel / v_press;
  BoxGeometry  press;
  press.lower = {-3 * kR, -3 * kR, 2 * kR + 1e-9};
  press.upper = {3 * kR, 3 * kR, 4 * kR};
  Wall          moving("press", press, 0,
                       WallMotion({LinearMotion{{0, 0, -v_press}, 0, t_turn},
                                   LinearMotion{{0, 0, v_press}, t_turn, 2.2 * t_turn}}));
  ParticleStore p;
  p.add({0, 0, kR}, {}, kR, kRho, 0, 0);
  SolverSettings s = settings(true, 1.0);
  s.domain.upper.z = 0.02;
  s.dt *= dt_factor;
  s.core.steps_per_period = 20 / dt_factor; // the same core spring at every step
  Solver solver(s, std::move(p), {floor_wall(), moving});
  solver.start_motion();
  const double e_star = kE / (2 * (1 - kNu * kNu));
  PressBalance b;
  double       work = 0, scale = 0, f_last = 0; // f_last: the press's force at the last step
  const int    n = int(std::ceil(2.3 * t_turn / s.dt));
  for (int k = 0; k < n; ++k) {
    const double t0 = solver.motion_time();
    solver.step();
    // The work over the step: the press's displacement times the mean of its force on the
    // particle at the step's two ends (trapezoid, second order in dt).
    const double f_now = -solver.walls()[1].force.z;
    const double t1    = solver.motion_time();
    const double dz =
        -v_press * (std::min(t1, t_turn) - std::min(t0, t_turn)) +
        v_press * (std::clamp(t1, t_turn, 2.2 * t_turn) - std::clamp(t0, t_turn, 2.2 * t_turn));
    work += 0.5 * (f_last + f_now) * dz;
    f_last            = f_now;
    const Energies e  = solver.energies();
    const double   ov = kR - solver.particles().x[0].z;
    if (ov > b.deepest) {
      b.deepest = ov;
      // Hertz's share at both contacts (N::energy), the core's the rest.
      b.core_share = 1 - 2 * (8.0 / 15.0 * e_star * std::sqrt(kR) * std::pow(ov, 2.5)) / e.elastic;
    }
    scale   = std::max(scale, e.elastic);
    b.worst = std::max(b.worst, std::abs(work - (e.kinetic() + e.elastic)));
  }
  const Energies end = solver.energies();
  b.end              = std::abs(work - (end.kinetic() + end.elastic)) / scale;
  b.worst /= scale;
  b.deepest /= kR;
  return b;
}

} // namespace

TEST(OverlapCore, ThePressWorkIsTheKineticPlusTheStoredEnergy) {
  const PressBalance b = press_balance(1.0), half = press_balance(0.5);
  std::printf("deepest %.3f R, core share of the stored energy there %.2f; imbalance of the "
              "deepest stored energy: worst %.3g, at the end %.3g (half the step: %.3g, %.3g)\n",
              b.deepest, b.core_share, b.worst, b.end, half.worst, half.end);
  EXPECT_GT(b.deepest, 0.3);
  EXPECT_GT(b.core_share, 0.5) << "the core carries most of the energy beyond the onset";
  // The balance closes to Verlet's and the trapezoid's error, second order in dt: 4e-6 of the
  // stored energy at a core period of 20 steps (measured), four times less at half the step.
  EXPECT_LT(b.worst, 2e-5);
  EXPECT_LT(b.end, 2e-5);
  EXPECT_LT(half.worst, b.worst / 3);
}

TEST(DampingLimit, AnOverdampedContactComesToRestAtTheStaticHertzOverlap) {
  // A sphere settling on the plate under gravity with a dashpot A = 0.05 s: at rest
  // c dt / m = A k dt / m = 3.2, beyond the explicit bound 2; with the limit (kappa = 0.5) it
  // comes to rest at Hertz's static overlap xi = (3 m g / (4 E* sqrt(R)))^(2/3), overdamped
  // with the time constant c / k = kappa m / (k dt) = 14 000 steps (300 000 run).
  auto settle = [](bool limit, double& xi, double& v_late) {
    SolverSettings s                  = settings(false, 1.0);
    s.gravity                         = {0, 0, -9.81};
    s.materials[0].damping.constant_a = 0.05;
    s.damping_limit.enabled           = limit;
    ParticleStore p;
    p.add({0, 0, kR}, {}, kR, kRho, 0, 0);
    Solver solver(s, std::move(p), {floor_wall()});
    v_late = 0;
    for (int k = 0; k < 300000; ++k) {
      solver.step();
      if (k >= 299000)
        v_late = std::max(v_late, std::abs(solver.particles().v[0].z));
    }
    xi = kR - solver.particles().x[0].z;
  };
  const double e_star = kE / (2 * (1 - kNu * kNu));
  const double m      = sphere_mass(kR, kRho);
  const double xi_0   = std::pow(3 * m * 9.81 / (4 * e_star * std::sqrt(kR)), 2.0 / 3.0);
  double       xi = 0, v_late = 0;
  settle(true, xi, v_late);
  std::printf("limited: overlap %.6e m (static Hertz %.6e m), late speed %.3g m/s\n", xi, xi_0,
              v_late);
  EXPECT_NEAR(xi, xi_0, 1e-6 * xi_0);
  EXPECT_LT(v_late, 1e-9);
  bool unstable = false;
  try {
    settle(false, xi, v_late);
    unstable = !(v_late < 1e-3) || !(std::abs(xi - xi_0) < 0.1 * xi_0);
  } catch (const RunError&) {
    unstable = true;
  }
  EXPECT_TRUE(unstable) << "without the limit the dashpot should reverse the motion every step";
}

TEST(OverlapCore, AParticleCaughtUnderTheBladeAtTheChaptersGapPassesWithABoundedOverlap) {
  // The chapter's soft PA12 (E* = 1e4 Pa) and its 100 um gap: a 150 um sphere that cannot slide
  // on the plate (friction 5) is caught by a box blade at 50 mm/s and must pass under its lower
  // face, squeezed by d - gap = 50 um between the blade and the plate, half at each contact:
  // 0.33 R, beyond the core's onset (0.25 R) and within the depth limit (0.5 R). Under the face
  // it rolls, at half the blade's speed, until the face has passed (as the clump case's trace
  // showed a body doing, docs/clumps.md). It passes: behind the blade at the end and back at
  // rest on the plate, its deepest contact the geometric one, with both guards on as in a scene.
  const double r = 75e-6, gap = 100e-6, v = 0.05, travel = 2.0e-3;
  Material     pa12               = verification::make_material(1.68e4, 1010, 0.4, 5.0, 1.0, 0.5);
  pa12.damping.reference_speed    = 0.1;
  pa12.damping.reference_diameter = 56e-6;
  Material blade_m                = pa12;
  blade_m.friction                = 0;
  blade_m.rolling_friction        = 0;
  SolverSettings s;
  s.domain.lower          = {-1e-3, -1e-3, -1e-3};
  s.domain.upper          = {3e-3, 1e-3, 1e-3};
  s.contact               = choose<Hertz, ViscoelasticDamping, ConstantTorqueRolling>();
  s.materials             = {pa12, blade_m};
  s.skin                  = 0.05 * r;
  s.dt                    = 0.05 * rayleigh_time(r, 1010, 1.68e4, 0.4);
  s.max_overlap_fraction  = 0.5;
  s.core.enabled          = true;
  s.damping_limit.enabled = true;
  ParticleStore p;
  p.add({0.2e-3, 0, r}, {}, r, 1010, 0, 0);
  BoxGeometry box;
  box.lower = {-0.3e-3, -0.5e-3, gap};
  box.upper = {0.0, 0.5e-3, 0.8e-3};
  Wall   blade("blade", box, 1, WallMotion({LinearMotion{{v, 0, 0}, 0, travel / v}}));
  Solver solver(s, std::move(p), {floor_wall("plate"), blade});
  solver.start_motion();
  double    deepest = 0;
  const int n       = int(std::ceil((travel / v + 0.05) / s.dt)); // then 50 ms to come to rest
  for (int k = 0; k < n; ++k) {
    ASSERT_NO_THROW(solver.step()) << "step " << k;
    deepest = std::max(deepest, solver.max_overlap_fraction());
  }
  const Vec3 x = solver.particles().x[0];
  std::printf("passed: x = %.4g mm (blade's back face at %.4g mm), deepest contact %.3f R "
              "(geometric %.3f, onset 0.25, limit 0.5)\n",
              x.x * 1e3, (travel - 0.3e-3) * 1e3, deepest, 0.5 * (2 * r - gap) / r);
  EXPECT_LT(x.x + r, travel - 0.3e-3) << "the particle is behind the blade";
  EXPECT_GT(deepest, 0.25) << "the squeeze reached the core";
  EXPECT_LT(deepest, 0.5);
  EXPECT_NEAR(x.z, r, 0.05 * r) << "back on the plate, at rest";
}
