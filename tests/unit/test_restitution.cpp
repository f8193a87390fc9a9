// Restitution of single collisions against theory: the Padé form for viscoelastic Hertz, the
// prescribed target for restitution-based damping, and the Hertz contact duration.
#include "dem/contact/restitution.hpp"
#include "dem/contact/time_step.hpp"
#include "dem/engine/solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace pulvis;
using namespace pulvis::dem;

namespace {
struct Collision {
  double restitution;
  double duration;
};

/// Head-on collision of two free spheres (radii r1, r2) at relative speed v, no gravity.
Collision collide(const ContactModels& law, const Material& m, double r1, double r2, double v,
                  int steps_per_contact = 2000, double gap_fraction = 0.01) {
  SolverSettings s;
  s.domain.lower  = {-1, -1, -1};
  s.domain.upper  = {1, 1, 1};
  s.gravity       = {};
  s.contact       = law;
  s.materials     = {m};
  s.skin          = 0.1 * std::min(r1, r2);
  const double m1 = m.density * 4.0 / 3.0 * M_PI * r1 * r1 * r1;
  const double m2 = m.density * 4.0 / 3.0 * M_PI * r2 * r2 * r2;
  const double ms = m1 * m2 / (m1 + m2), rs = r1 * r2 / (r1 + r2);
  const double es = effective_youngs(m, m);
  const double tc = law.uses<LinearSpring>() ? linear_contact_time(ms, 0.5 * m.normal_stiffness)
                                             : hertz_contact_time(ms, rs, es, v);
  s.dt            = tc / steps_per_contact;
  ParticleStore p;
  const double  gap = gap_fraction * std::min(r1, r2);
  p.add({-(r1 + 0.5 * gap), 0, 0}, {0.5 * v, 0, 0}, r1, m.density, 0, 0);
  p.add({r2 + 0.5 * gap, 0, 0}, {-0.5 * v, 0, 0}, r2, m.density, 0, 1);
  Solver solver(s, std::move(p), {});
  double t_in = -1, t_out = -1;
  for (long k = 0; k < 100L * steps_per_contact && t_out < 0; ++k) {
    solver.step();
    const bool touching = solver.n_contacts() > 0;
    if (touching && t_in < 0)
      t_in = solver.time();
    if (!touching && t_in >= 0)
      t_out = solver.time();
  }
  const auto& q = solver.particles();
  // particles are sorted by the solver: find them by id
  Vec3 v1, v2;
  for (std::size_t i = 0; i < q.n_local; ++i)
    (q.id[i] == 0 ? v1 : v2) = q.v[i];
  return {(v2.x - v1.x) / v, t_out - t_in};
}

Material pa12(double e) {
  Material m;
  m.name           = "pa12";
  m.density        = 1010;
  m.youngs_modulus = e;
  m.poisson_ratio  = 0.4;
  m.friction       = 0.5;
  return m;
}
} // namespace

TEST(Restitution, PadeMatchesPublishedTable) {
  // Padé form of Müller & Pöschel, PRE 84, 021302 (2011): values for x = 0.122, 0.345, 0.548,
  // 0.690, 1.090.
  EXPECT_NEAR(pade_restitution(0.122474), 0.98288, 2e-5);
  EXPECT_NEAR(pade_restitution(0.547723 * std::pow(1.0, 0.1)), 0.72274, 2e-4);
}

TEST(Restitution, ViscoelasticHertzFollowsPade) {
  // A fixed by eps = 0.8 at 0.1 m/s for 60 um spheres; then over five speeds and two size ratios
  // the collision must return the Padé value within 1 % (the Padé error itself is < 0.1 % here).
  Material m                   = pa12(1e6);
  m.damping.restitution        = 0.8;
  m.damping.reference_speed    = 0.1;
  m.damping.reference_diameter = 60e-6;
  const PairParams p           = mix(m, m, choose<Hertz, ViscoelasticDamping>());
  for (double ratio : {1.0, 2.0})
    for (double v : {0.01, 0.03, 0.1, 0.3, 1.0}) {
      const double r1 = 30e-6, r2 = 30e-6 * ratio;
      const double m1 = m.density * 4.0 / 3.0 * M_PI * r1 * r1 * r1;
      const double m2 = m.density * 4.0 / 3.0 * M_PI * r2 * r2 * r2;
      const double expected =
          viscoelastic_restitution(p.a_visc, p.e_star, r1 * r2 / (r1 + r2), m1 * m2 / (m1 + m2), v);
      const Collision c = collide(choose<Hertz, ViscoelasticDamping>(), m, r1, r2, v);
      EXPECT_NEAR(c.restitution, expected, 0.01 * expected) << "v = " << v << " ratio " << ratio;
    }
}

TEST(Restitution, RestitutionDampingReturnsTarget) {
  for (double e : {0.3, 0.5, 0.9}) {
    Material m            = pa12(1e6);
    m.damping.restitution = e;
    for (double v : {0.05, 0.5}) {
      const Collision c = collide(choose<Hertz, RestitutionDamping>(), m, 30e-6, 45e-6, v);
      EXPECT_NEAR(c.restitution, e, 0.01 * e) << "v = " << v;
    }
  }
}

TEST(Restitution, LinearReturnsTarget) {
  Material m            = pa12(1e6);
  m.normal_stiffness    = 2.0;
  m.damping.restitution = 0.6;
  const Collision c     = collide(choose<LinearSpring, RestitutionDamping>(), m, 30e-6, 30e-6, 0.1);
  EXPECT_NEAR(c.restitution, 0.6, 0.006);
}

TEST(Restitution, ElasticHertzDuration) {
  Material m = pa12(1e6);
  for (double v : {0.01, 0.1, 1.0}) {
    const double    r = 30e-6, mass = m.density * 4.0 / 3.0 * M_PI * r * r * r;
    const double    tc = hertz_contact_time(mass / 2, r / 2, effective_youngs(m, m), v);
    const Collision c  = collide(choose<Hertz, ViscoelasticDamping>(), m, r, r, v);
    EXPECT_NEAR(c.restitution, 1.0, 1e-4);
    // 2.87 approximates 2 * 1.4716 = 2.9432 * (15/16)^(2/5) = 2.868; exact to 0.1 %.
    EXPECT_NEAR(c.duration, tc, 0.01 * tc) << "v = " << v;
  }
}

TEST(Restitution, StepConvergenceOfViscoelasticHertz) {
  // The integration error of one collision against the steps per contact N: restitution against
  // N = 4000 for the heated-plate case's e = 0.5 (at 0.1 m/s), the mean over 16 phases of the
  // first touch within a step (initial gaps). Velocity Verlet evaluates the dashpot with the
  // half-step velocity, so the error is first order, about 0.2/N (0.7 % at the automatic step's
  // N = 30, docs/accuracy.md); below N = 30 the phase of touch and release dominates (1-1.5 % at
  // N = 10-20).
  Material m                   = pa12(1e4);
  m.damping.restitution        = 0.5;
  m.damping.reference_speed    = 0.1;
  m.damping.reference_diameter = 60e-6;
  const auto      law          = choose<Hertz, ViscoelasticDamping>();
  const Collision ref          = collide(law, m, 30e-6, 30e-6, 0.2, 4000);
  auto            mean_error   = [&](int n) {
    double mean = 0;
    for (int k = 0; k < 16; ++k) {
      const Collision c = collide(law, m, 30e-6, 30e-6, 0.2, n, 0.01 + 0.0007 * k);
      mean += std::abs(c.restitution - ref.restitution) / ref.restitution / 16;
    }
    return mean;
  };
  const double e30 = mean_error(30), e60 = mean_error(60), e120 = mean_error(120);
  EXPECT_LT(e30, 0.25 / 30);
  EXPECT_LT(e120, 0.25 / 120);
  EXPECT_NEAR(std::log2(e30 / e60), 1.0, 0.35); // first order
  EXPECT_NEAR(std::log2(e60 / e120), 1.0, 0.35);
}
