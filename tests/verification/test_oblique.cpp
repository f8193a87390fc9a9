// Oblique impacts: sphere on a plane wall (Coulomb friction, gross sliding vs sticking) and
// sphere-sphere (momentum and angular momentum conservation).
//
// Theory (Maw, Barber & Fawcett, Wear 38, 101 (1976); Thornton, Cummins & Cleary, Powder Technol.
// 233, 30 (2013)). A solid sphere (I = 2/5 m R^2) without spin hits a plane with normal speed v_n
// and tangential speed v_t, tangent of incidence psi = v_t / v_n. While the contact slides, the
// tangential force is mu F_n, so the tangential impulse is mu times the normal one, J_n = m (1+e)
// v_n:
//   dv_t = -mu (1+e) v_n,     dw = (5/2) mu (1+e) v_n / R     (torque R mu F_n, I = 2/5 m R^2).
// The contact-point slip speed u = v_t - R w falls by (7/2) times dv_t, so sliding lasts through
// the whole impact iff psi >= psi_c = (7/2) mu (1+e). With the Mindlin tangential spring this limit
// is the same (during loading the spring would have to stretch at mu (E*/6G*) xi_dot, below the
// slip speed whenever psi > 3.5 mu; during unloading the admissible spring force shrinks, so the
// contact sticks only once u reaches 0, which happens before separation only for psi < psi_c).
// Below psi_c the contact sticks and the tangential impulse is smaller than mu J_n (rigid limit:
// J_t / (mu J_n) = psi/psi_c, the sphere leaving rolling at 5/7 v_t).
// Tolerances: the solver's lever arm is R - xi (the contact point), not R; the stiff material
// keeps xi_max / R ~ 2e-3, so 1 % bounds the effect on the spin. The normal restitution e used in
// the prediction is the measured rebound ratio (its accuracy is tested in test_restitution.cpp).
//
// Sphere-sphere: contact forces act on both spheres at the same contact point (the arms R_i - xi
// R_i/(R_i+R_j) add up to the centre distance), equal and opposite, and rolling torques are equal
// and opposite, so total momentum and total angular momentum about the common centre of mass are
// invariants, and velocity Verlet preserves them exactly (a kick changes L by dt/2 times the total
// torque, zero; a drift by dt v x m v = 0). Only round-off remains, ~1e-16 per step relative to the
// scales sum m|v| and sum |m r x v| + |I w|; we allow 1e-12 over the whole collision.
#include "verification_common.hpp"

#include "dem/contact/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

constexpr double kR      = 1e-3;
constexpr double kRho    = 2500;
constexpr double kYoungs = 5e10;
constexpr double kMu     = 0.3;

struct Rebound {
  double e;      ///< normal restitution v_n' / v_n
  double dv_t;   ///< tangential velocity change (towards -x, positive)
  double w;      ///< spin after (about +y)
  double xi_max; ///< largest overlap / R
  bool   stuck;  ///< the contact stuck (|F_t| < mu F_n) at some step with F_n > 0
};

/// Sphere hitting the floor z = 0 with velocity (v_t, 0, -v_n), no spin, no gravity.
/// `linear`: linear spring-dashpot law with a tangential spring 50 times stiffer than the normal
/// one (a nearly rigid tangential contact, the Coulomb limit of the theory).
Rebound impact(double v_n, double v_t, double restitution, bool linear = false) {
  Material m                   = make_material(kYoungs, kRho, 0.3, kMu, 0, restitution);
  m.normal_stiffness           = 2e7; // pair (sphere-wall) k_n = 1e7 N/m: xi_max ~ 1e-3 R at 1 m/s
  m.tangential_stiffness_ratio = 50;
  SolverSettings s;
  s.domain.lower = {-1, -1, -1};
  s.domain.upper = {1, 1, 1};
  s.gravity      = {};
  s.contact =
      restitution < 1 ? choose<Hertz, RestitutionDamping>() : choose<Hertz, ViscoelasticDamping>();
  s.materials       = {m};
  s.skin            = 0.05 * kR;
  const double mass = sphere_mass(kR, kRho);
  s.dt              = linear ? linear_contact_time(mass, 1e7) / 4000
                             : hertz_contact_time(mass, kR, effective_youngs(m, m), v_n) / 400;
  if (linear)
    s.contact = choose<LinearSpring, RestitutionDamping>();
  ParticleStore p;
  p.add({0, 0, kR * 1.0001}, {v_t, 0, -v_n}, kR, kRho, 0, 0);
  PlaneGeometry floor;
  floor.point  = {0, 0, 0};
  floor.normal = {0, 0, 1};
  Solver solver(s, std::move(p), {Wall("floor", floor, 0)});
  bool   touched = false;
  double xi_max  = 0;
  bool   stuck   = false;
  for (long k = 0; k < 100000; ++k) {
    solver.step();
    xi_max           = std::max(xi_max, solver.max_overlap_fraction());
    const Vec3   f   = -solver.walls()[0].force; // on the sphere
    const double f_t = std::hypot(f.x, f.y);
    if (f.z > 0 && f_t < (1 - 1e-9) * kMu * f.z)
      stuck = true;
    if (solver.n_contacts() > 0)
      touched = true;
    if (touched && solver.n_contacts() == 0)
      break;
  }
  EXPECT_TRUE(touched);
  const auto& q = solver.particles();
  return {q.v[0].z / v_n, v_t - q.v[0].x, q.omega[0].y, xi_max, stuck};
}

} // namespace

TEST(Oblique, GrossSlidingReboundMatchesCoulombImpulse) {
  for (double restitution : {1.0, 0.6}) {
    const double psi_c = 3.5 * kMu * (1 + restitution);
    for (double factor : {1.05, 1.5, 3.0, 6.0}) {
      const double  v_n = 1.0, v_t = factor * psi_c * v_n;
      const Rebound r = impact(v_n, v_t, restitution);
      if (restitution < 1)
        EXPECT_NEAR(r.e, restitution, 0.01 * restitution);
      else
        EXPECT_NEAR(r.e, 1.0, 1e-3);
      const double dv_expected = kMu * (1 + r.e) * v_n;
      const double w_expected  = 2.5 * kMu * (1 + r.e) * v_n / kR;
      EXPECT_NEAR(r.dv_t, dv_expected, 0.01 * dv_expected) << "psi/psi_c " << factor;
      EXPECT_NEAR(v_t - r.dv_t, v_t - dv_expected, 0.01 * (v_t - dv_expected));
      EXPECT_NEAR(r.w, w_expected, 0.01 * w_expected) << "psi/psi_c " << factor;
      EXPECT_LT(r.xi_max, 0.005);
      std::printf("e %.3f psi/psi_c %.2f: dv_t/theory %.5f, w/theory %.5f, xi_max/R %.2e\n", r.e,
                  factor, r.dv_t / dv_expected, r.w / w_expected, r.xi_max);
    }
  }
}

TEST(Oblique, SlidingStickingTransitionAtTheoreticalIncidence) {
  // Criterion: above the transition the contact slides at every step of the impact
  // (|F_t| = mu F_n) and the rebound is the gross-sliding one; below, it sticks before separation.
  //
  // Tangential compliance shifts the transition: the Coulomb force mu F_n is held by a spring
  // stretched by s = mu F_n / k_t, and in unloading that admissible stretch shrinks at the rate
  // ds/dt, so the contact keeps sliding even once the slip speed u has reached 0, as long as
  // u >= ds/dt (< 0). Sliding throughout therefore holds down to psi = psi_c - |ds/dt| / v_n at
  // separation. For the linear law ds/dt = mu (k_n/k_t) xi_dot: with k_t = 50 k_n (the nearly
  // rigid, Coulomb limit of the theory) the shift is mu e / 50 <= 0.3 % of psi_c, so the
  // transition must lie within [0.97, 1.02] psi_c. For Hertz-Mindlin, ds/dt = mu E*/(6 G*) xi_dot
  // (E*/(6G*) = 0.81 for nu = 0.3), a shift of up to ~0.8 mu e: the transition must lie in
  // [psi_c - mu e, psi_c], and the sphere sticks well below (0.6 psi_c). Below the transition,
  // the tangential elastic energy is partly given back, so the impulse is not the rigid-body
  // one (mu J_n psi/psi_c); it is only asserted to be below mu J_n.
  struct Case {
    bool   linear;
    double restitution, stick_below, slide_above;
  };
  for (const Case c : {Case{true, 1.0, 0.97, 1.02}, Case{true, 0.6, 0.97, 1.02},
                       Case{false, 1.0, 0.6, 1.0}, Case{false, 0.6, 0.6, 1.0}}) {
    const double psi_c = 3.5 * kMu * (1 + c.restitution);
    const char*  law   = c.linear ? "linear, k_t = 50 k_n" : "Hertz-Mindlin";
    for (double factor : {c.slide_above, 1.1, 1.3}) {
      const Rebound r = impact(1.0, factor * psi_c, c.restitution, c.linear);
      EXPECT_FALSE(r.stuck) << law << ", e " << c.restitution << " psi/psi_c " << factor;
      EXPECT_NEAR(r.dv_t / (kMu * (1 + r.e)), 1.0, 0.01)
          << law << ", e " << c.restitution << " psi/psi_c " << factor;
    }
    if (!c.linear) {
      // The transition is no lower than psi_c - mu e.
      const double  factor = (psi_c - kMu * c.restitution * 1.05) / psi_c;
      const Rebound r      = impact(1.0, factor * psi_c, c.restitution, c.linear);
      EXPECT_TRUE(r.stuck) << law << ", e " << c.restitution << " psi/psi_c " << factor;
    }
    for (double factor : {0.3, c.stick_below}) {
      const Rebound r  = impact(1.0, factor * psi_c, c.restitution, c.linear);
      const double  fs = r.dv_t / (kMu * (1 + r.e));
      EXPECT_TRUE(r.stuck) << law << ", e " << c.restitution << " psi/psi_c " << factor;
      EXPECT_LT(fs, 1.0) << law << ", e " << c.restitution << " psi/psi_c " << factor;
      // Nearly rigid tangential contact: the rigid-body (Coulomb) result, rolling at separation,
      // J_t = mu J_n psi/psi_c, within the residual compliance (k_n/k_t)^(1/2) ~ 3 % of it.
      if (c.linear) {
        EXPECT_NEAR(fs, factor, 0.03 * factor) << "e " << c.restitution;
      }
      std::printf("%s, e %.1f, psi/psi_c %.2f: sticks, impulse / (mu J_n) %.4f (rigid %.4f)\n", law,
                  c.restitution, factor, fs, factor);
    }
  }
}

TEST(Oblique, SphereSphereConservesMomentumAndAngularMomentum) {
  const Material m = make_material(kYoungs * 1e-3, kRho, 0.3, kMu, 0.05, 0.7);
  for (RollingChoice rolling :
       {RollingChoice::of<NoRolling>(), RollingChoice::of<ConstantTorqueRolling>(),
        RollingChoice::of<ElasticPlasticRolling>()}) {
    SolverSettings s;
    s.domain.lower               = {-0.1, -0.1, -0.1};
    s.domain.upper               = {0.1, 0.1, 0.1};
    s.gravity                    = {};
    s.contact                    = choose<Hertz, RestitutionDamping>();
    s.contact.get<RollingRole>() = rolling;
    s.materials                  = {m};
    s.skin                       = 0.05 * kR;
    const double r1 = kR, r2 = 1.7 * kR;
    const double m1 = sphere_mass(r1, kRho), m2 = sphere_mass(r2, kRho);
    s.dt =
        hertz_contact_time(m1 * m2 / (m1 + m2), r1 * r2 / (r1 + r2), effective_youngs(m, m), 1.0) /
        200;
    ParticleStore p;
    // Oblique: offset 0.6 (r1 + r2) sideways, spins on both.
    p.add({-2 * kR, 0.6 * (r1 + r2), 0.1 * kR}, {0.8, -0.1, 0.05}, r1, kRho, 0, 0);
    p.omega.back() = {300, -100, 500};
    p.add({2 * kR, 0, 0}, {-0.4, 0.05, 0}, r2, kRho, 0, 1);
    p.omega.back() = {-200, 50, 100};
    Solver solver(s, std::move(p), {});
    auto   totals = [&](Vec3& mom, Vec3& ang, double& mom_scale, double& ang_scale) {
      const auto& q = solver.particles();
      Vec3        com;
      double      mt = 0;
      for (std::size_t i = 0; i < q.n_local; ++i)
        com += q.x[i] * q.mass(i), mt += q.mass(i);
      com       = com / mt;
      mom       = {};
      ang       = {};
      mom_scale = ang_scale = 0;
      for (std::size_t i = 0; i < q.n_local; ++i) {
        const Vec3 pi = q.v[i] * q.mass(i);
        const Vec3 li = cross(q.x[i] - com, pi), si = q.omega[i] / q.inv_inertia[i];
        mom += pi;
        ang += li + si;
        mom_scale += norm(pi);
        ang_scale += norm(li) + norm(si);
      }
    };
    Vec3   p0, l0, pk, lk;
    double ps = 0, ls = 0, psk = 0, lsk = 0;
    totals(p0, l0, ps, ls);
    bool   touched = false, done = false;
    double w_change = 0;
    for (long k = 0; k < 200000 && !done; ++k) {
      solver.step();
      totals(pk, lk, psk, lsk);
      ASSERT_LT(norm(pk - p0), 1e-12 * ps) << "step " << k;
      ASSERT_LT(norm(lk - l0), 1e-12 * ls) << "step " << k;
      if (solver.n_contacts() > 0)
        touched = true;
      done = touched && solver.n_contacts() == 0;
    }
    ASSERT_TRUE(done);
    // The collision did exchange angular momentum between spin and orbit (friction acted).
    const auto& q = solver.particles();
    w_change      = norm(q.omega[index_of(q, 0)] - Vec3{300, -100, 500});
    EXPECT_GT(w_change, 10.0);
    std::printf("rolling %s: |dP|/scale %.2e, |dL|/scale %.2e, spin change %.1f rad/s\n",
                std::string(rolling.name()).c_str(), norm(pk - p0) / ps, norm(lk - l0) / ls,
                w_change);
  }
}
