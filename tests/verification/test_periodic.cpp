// Periodic boundaries: Newton's third law, momentum conservation, and independence of the memory
// order and of the periodic image.
//
// Theory.
// - Every contact force is applied as +F on i and -F on j (a ghost's force is folded onto its
//   owner), gravity is off and there are no walls, so the total force vanishes identically and the
//   total linear momentum P = sum m v is an exact invariant of the discrete scheme (velocity Verlet
//   changes P by dt/2 sum F per kick). Only round-off remains: each kick rounds each velocity by
//   ~eps |v_i|, a random walk of ~sqrt(2 steps N) eps |p| per run, i.e. ~1e-14 of sum |p_i| for a
//   few hundred steps; we require 1e-12 of sum |p_i| at every step. Angular momentum is NOT
//   conserved across periodic boundaries (the lever arm of a pair changes by a box length when it
//   is seen through an image), so it is not asserted here (see test_oblique.cpp for it).
// - The physics does not depend on the order particles are stored in, nor on where the periodic
//   box is cut. Changing either changes only the order of floating-point summations (and, for a
//   shift, the rounding of positions, ~eps L), i.e. perturbations ~1e-16 relative per step.
//   A frictional, damped granular gas amplifies them exponentially (chaos): in this scene the
//   difference grows ~e-fold per ~130 steps (1e-12 R after 300 steps, 4e-10 R after 1000), so
//   after the 800 steps of these runs it stays ~1e-10 R, below the 1e-9 R allowed on the final
//   positions (velocities and spins: see dv_tolerance()). A difference in the
//   *physics* (a pair counted twice or missed, a contact history carried to the wrong pair or with
//   the wrong orientation) changes positions by ~dt^2 F/m per step, many orders above that.
// - A pair straddling the periodic boundary is the same pair as in the middle of the box: its
//   forces and torques agree to round-off (relative ~eps L / overlap ~1e-12; we allow 1e-9).
#include "periodic_gas.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

ById run(const GasScene& s, const std::vector<std::uint32_t>& order, const Vec3& shift,
         const Vec3& lower) {
  Solver solver(gas_settings(s, lower), store(s, order, shift), {});
  solver.run_steps(kSteps);
  return by_id(solver.particles());
}

} // namespace

TEST(Periodic, MomentumConservedToRoundOff) {
  const GasScene s = make_gas();
  Solver         solver(gas_settings(s, {0, 0, 0}), store(s, identity(s.x.size()), {}), {});
  auto           momentum = [&](double& abs_sum) {
    const auto& p = solver.particles();
    Vec3        tot;
    abs_sum = 0;
    for (std::size_t i = 0; i < p.n_local; ++i) {
      tot += p.v[i] * p.mass(i);
      abs_sum += norm(p.v[i]) * p.mass(i);
    }
    return tot;
  };
  double     scale0    = 0;
  const Vec3 p0        = momentum(scale0);
  ById       prev      = by_id(solver.particles());
  long       crossings = 0, contacts = 0;
  double     worst = 0;
  for (long k = 0; k < kSteps; ++k) {
    solver.step();
    double     scale = 0;
    const Vec3 pk    = momentum(scale);
    worst            = std::max(worst, norm(pk - p0) / scale);
    ASSERT_LT(norm(pk - p0), 1e-12 * scale) << "step " << k;
    contacts += long(solver.n_contacts());
    if (solver.neighbors().n_builds() > 0) {
      const ById now = by_id(solver.particles());
      for (std::size_t q = 0; q < now.x.size(); ++q)
        for (int d = 0; d < 3; ++d)
          if (std::abs(now.x[q][d] - prev.x[q][d]) > 0.5 * s.box)
            ++crossings;
      prev = now;
    }
  }
  // The scene does what it is meant to: particles cross the faces, and collide.
  EXPECT_GT(crossings, 20);
  EXPECT_GT(contacts / kSteps, 10);
  std::printf("max |dP| / sum|p| = %.3e, %ld boundary crossings, %.1f contacts per step, %zu "
              "builds, dt %.3e\n",
              worst, crossings, double(contacts) / kSteps, solver.neighbors().n_builds(), s.dt);
}

TEST(Periodic, IndependentOfInsertionOrder) {
  const GasScene s        = make_gas();
  const auto     order    = identity(s.x.size());
  auto           shuffled = order;
  std::mt19937   rng(3);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const ById   a  = run(s, order, {}, {0, 0, 0});
  const ById   b  = run(s, shuffled, {}, {0, 0, 0});
  const double dx = max_position_difference(a, b, s.box), dv = max_difference(a.v, b.v),
               dw = max_difference(a.w, b.w);
  EXPECT_LT(dx, 1e-9 * kR);
  EXPECT_LT(dv, dv_tolerance(s));
  EXPECT_LT(dw, 2.5 * dv_tolerance(s) / kR);
  std::printf("shuffled order: max |dx| = %.3e R, |dv| = %.3e m/s, |dw| R = %.3e m/s\n", dx / kR,
              dv, dw * kR);
}

TEST(Periodic, IndependentOfPeriodicImage) {
  const GasScene s     = make_gas();
  const auto     order = identity(s.x.size());
  const ById     a     = run(s, order, {}, {0, 0, 0});
  // (1) The whole configuration shifted by exactly one box length along x, y and z.
  const ById b = run(s, order, {s.box, -s.box, s.box}, {0, 0, 0});
  // (2) The box cut elsewhere: domain moved by half a box (every sphere near the old faces is now
  //     in the middle, and vice versa).
  const ById c = run(s, order, {}, {0.5 * s.box, 0.37 * s.box, -0.5 * s.box});
  for (const ById* o : {&b, &c}) {
    const double dx = max_position_difference(a, *o, s.box), dv = max_difference(a.v, o->v),
                 dw = max_difference(a.w, o->w);
    EXPECT_LT(dx, 1e-9 * kR) << (o == &b ? "shift by L" : "box cut elsewhere");
    EXPECT_LT(dv, dv_tolerance(s)) << (o == &b ? "shift by L" : "box cut elsewhere");
    EXPECT_LT(dw, 2.5 * dv_tolerance(s) / kR) << (o == &b ? "shift by L" : "box cut elsewhere");
    std::printf("%s: max |dx| = %.3e R, |dv| = %.3e m/s, |dw| R = %.3e m/s\n",
                o == &b ? "shift by L" : "box cut elsewhere", dx / kR, dv, dw * kR);
  }
}

namespace {
/// Two spheres in frictional contact at `centre` (overlap 1 % of R, sliding and spinning), in a
/// periodic box [0, 12R)^3, with twisting friction if `twisting`, the second sphere spinning
/// `twist` rad/s faster than the first about the line of centres; returns the solver.
Solver pair_at(const Vec3& centre, double skin, bool twisting = false, double twist = 0) {
  GasScene s;
  s.box              = 12 * kR;
  const Material mat = gas_material();
  s.dt =
      hertz_contact_time(0.5 * sphere_mass(kR, kRho), 0.5 * kR, effective_youngs(mat, mat), 1.0) /
      200;
  SolverSettings st = gas_settings(s, {0, 0, 0});
  st.skin           = skin;
  if (twisting)
    st.contact.set<TwistingFriction>();
  const Vec3    axis = normalized(Vec3{1, 0.6, -0.4});
  const double  half = kR - 0.005 * kR;
  ParticleStore p;
  // Id 1 at the lower coordinates, so that the memory order (by cell) and the id order differ.
  p.add(centre + axis * half, {-0.3, 0.5, 0.2}, kR, kRho, 0, 0);
  p.omega.back() = Vec3{100, -200, 300};
  p.add(centre - axis * half, {0.3, -0.4, 0.1}, kR, kRho, 0, 1);
  p.omega.back() = twisting ? Vec3{100, -200, 300} + axis * twist : Vec3{-50, 400, 10};
  ParticleStore wrapped;
  for (std::size_t i = 0; i < p.n_local; ++i) {
    wrapped.add(st.domain.wrap(p.x[i]), p.v[i], kR, kRho, 0, p.id[i]);
    wrapped.omega.back() = p.omega[i];
  }
  return Solver(st, std::move(wrapped), {});
}
} // namespace

TEST(Periodic, StraddlingPairFeelsTheSameForce) {
  const Vec3   middle{6 * kR, 6 * kR, 6 * kR};
  const Vec3   corner{0, 12 * kR, 1e-4 * kR}; // the pair straddles all three faces
  const Solver a = pair_at(middle, 0.1 * kR), b = pair_at(corner, 0.1 * kR);
  ASSERT_EQ(a.n_contacts(), 1u);
  ASSERT_EQ(b.n_contacts(), 1u);
  double f_scale = 0, t_scale = 0;
  for (std::uint32_t id : {0u, 1u}) {
    f_scale = std::max(f_scale, norm(a.particles().force[index_of(a.particles(), id)]));
    t_scale = std::max(t_scale, norm(a.particles().torque[index_of(a.particles(), id)]));
  }
  ASSERT_GT(f_scale, 0);
  for (std::uint32_t id : {0u, 1u}) {
    const auto ia = index_of(a.particles(), id), ib = index_of(b.particles(), id);
    EXPECT_LT(norm(a.particles().force[ia] - b.particles().force[ib]), 1e-9 * f_scale);
    EXPECT_LT(norm(a.particles().torque[ia] - b.particles().torque[ib]), 1e-9 * t_scale);
  }
}

TEST(Periodic, CollisionAcrossTheBoundaryMatchesTheMiddle) {
  // The same oblique, frictional, spinning collision (sliding, then sticking, with tangential and
  // rolling histories) once in the middle of the box and once while the pair crosses the corner
  // of the box; a tiny skin forces list rebuilds (history carried by pair id) during the contact.
  Solver a = pair_at({6 * kR, 6 * kR, 6 * kR}, 0.002 * kR);
  Solver b = pair_at({0, 12 * kR, 1e-4 * kR}, 0.002 * kR);
  for (long k = 0; k < 2000; ++k) {
    a.step();
    b.step();
  }
  EXPECT_GT(b.neighbors().n_builds(), 20u);
  const ById ra = by_id(a.particles()), rb = by_id(b.particles());
  EXPECT_LT(max_difference(ra.v, rb.v), 1e-9);
  EXPECT_LT(max_difference(ra.w, rb.w), 1e-9 / kR);
  std::printf("collision: |dv| = %.3e m/s, |dw| R = %.3e m/s, %zu builds\n",
              max_difference(ra.v, rb.v), max_difference(ra.w, rb.w) * kR,
              b.neighbors().n_builds());
}

TEST(Periodic, TwistHistoryIsCarriedAcrossRebuildsAndImages) {
  // The collision above with twisting friction: the twist angle is contact history too, carried
  // by pair id through the rebuilds of the pair crossing the corner (listed through ghosts); the
  // reference is the pair in the middle with a skin so large that the list is never rebuilt
  // during the contact. (A pair listed the other way round after a rebuild:
  // verification_twisting, TwistHistorySurvivesListRebuildsInEitherOrientation.)
  // The spins differ by 5 rad/s about the line of centres only: the twist sticks, so its spring's
  // history matters (a slipping twist would be reset to its limit every step).
  Solver a = pair_at({6 * kR, 6 * kR, 6 * kR}, kR, true, 5);
  Solver b = pair_at({0, 12 * kR, 1e-4 * kR}, 0.002 * kR, true, 5);
  Solver c = pair_at({6 * kR, 6 * kR, 6 * kR}, kR, false, 5);
  for (long k = 0; k < 2000; ++k) {
    a.step();
    b.step();
    c.step();
  }
  EXPECT_EQ(a.neighbors().n_builds(), 1u);
  EXPECT_GT(b.neighbors().n_builds(), 20u);
  const ById ra = by_id(a.particles()), rb = by_id(b.particles()), rc = by_id(c.particles());
  EXPECT_LT(max_difference(ra.v, rb.v), 1e-9);
  EXPECT_LT(max_difference(ra.w, rb.w), 1e-9 / kR);
  // The twisting torque acted: without it the spins end elsewhere.
  EXPECT_GT(max_difference(ra.w, rc.w), 1e-3 / kR);
  std::printf("twisting collision: |dw| R = %.3e m/s across the corner (%zu builds), %.3e m/s "
              "against no twisting\n",
              max_difference(ra.w, rb.w) * kR, b.neighbors().n_builds(),
              max_difference(ra.w, rc.w) * kR);
}
