// Cohesion: JKR and DMT adhesion, the non-bonded van der Waals force, and the sticking velocity.
//
// JKR (Johnson, Kendall & Roberts 1971), w the work of adhesion, in the parametric form
//   xi(a) = a^2/R* - sqrt(2 pi w a/E*),  F(a) = 4 E* a^3/(3 R*) - sqrt(8 pi w E* a^3).
// The reference here inverts xi(a) by bisection on the stable branch a >= a_c = a0/36^(1/3) (where
// dxi/da = 0), independently of the closed-form quartic root the law uses (jkr.hpp). Known
// points: F(xi = 0) = -(8/9) F_c, the force minimum -F_c = -(3/2) pi w R* at a = a0/4^(1/3), the
// displacement-controlled break at xi_c = -(3/4)(pi^2 w^2 R*/E*^2)^(1/3) with F = -(5/9) F_c.
// A quasi-static cycle (approach from a gap, load, unload past the break) encloses the area
//   W = int_{xi_c}^{0} -F dxi  (along the curve),
// the energy an elastic JKR pair loses per cycle; it is also the kinetic energy of relative motion
// an elastic pair needs at first touch to come apart again: the sticking velocity
//   v_s = sqrt(2 W / m*)
// (the energy balance of Thornton & Ning, Powder Technol. 99, 154 (1998), for the elastic case;
// with a break at xi_c, W = 0.2574 F_c a0^2/R*, so v_s = 1.035 (F_c^5/(E*^2 R* m*^3))^(1/6)).
// Tolerances: the law is evaluated at exact overlaps, so the curve is checked to 1e-6 (the
// quartic root is exact to round-off; the issue asks for 0.5 %). The loop area is integrated by
// the trapezoidal rule on 20 000 steps of the cycle: its error is dominated by the step at the
// two jumps (F_c times a step, 1e-4 W). The collisions are integrated with 200 steps per neck
// period; the energy error of velocity Verlet through the jump at touch is O(F_c v dt), well below
// the 2 % bracket tested.
#include "verification_common.hpp"

#include "dem/clumps/clump_shape.hpp"
#include "dem/contact/pair_params.hpp"
#include "dem/contact/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

constexpr double kR     = 10e-6; // sphere radius [m]
constexpr double kRho   = 2500;
constexpr double kE     = 1e9; // a modulus that makes adhesion strong (a0 ~ R/10)
constexpr double kNu    = 0.25;
constexpr double kGamma = 0.05; // surface energy [J/m^2], w = 2 gamma

Material glass() {
  Material m                     = make_material(kE, kRho, kNu, 0.5);
  m.properties["surface_energy"] = kGamma;
  return m;
}

using JkrLaw =
    ContactLaw<Jkr, ViscoelasticDamping, CoulombSpring, NoRolling, NoTwisting, NoVanDerWaals>;

struct Jkr0 {
  double e_star, r_star, w, a0, f_c, xi_c;
  explicit Jkr0(const PairParams& p)
      : e_star(p.e_star), r_star(0.5 * kR), w(p.w_adhesion),
        a0(std::cbrt(9 * kPi * w * r_star * r_star / (2 * e_star))), f_c(1.5 * kPi * w * r_star),
        xi_c(-0.75 * std::cbrt(kPi * kPi * w * w * r_star / (e_star * e_star))) {}
  [[nodiscard]] double xi(double a) const {
    return a * a / r_star - std::sqrt(2 * kPi * w * a / e_star);
  }
  [[nodiscard]] double force(double a) const {
    return 4 * e_star * a * a * a / (3 * r_star) - std::sqrt(8 * kPi * w * e_star * a * a * a);
  }
  /// Stable-branch contact radius at overlap x >= xi_c, by bisection.
  [[nodiscard]] double radius(double x) const {
    double lo = a0 / std::cbrt(36.0), hi = 10 * a0 + std::sqrt(r_star * std::max(x, 0.0)) * 2;
    for (int k = 0; k < 200; ++k) {
      const double mid        = 0.5 * (lo + hi);
      (xi(mid) < x ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

/// One quasi-static evaluation of the law at overlap xi; `bonded` in and out.
ContactResult at(const PairParams& p, double xi, bool& bonded, ContactHistory& h) {
  ContactState c;
  c.n       = {0, 0, 1};
  c.overlap = xi;
  c.r_star  = 0.5 * kR;
  c.m_star  = 0.5 * sphere_mass(kR, kRho);
  c.arm_i = c.arm_j     = kR - 0.5 * xi;
  c.inv_inertia_sum     = 2 / (0.4 * sphere_mass(kR, kRho) * kR * kR);
  c.bonded              = bonded;
  const ContactResult r = JkrLaw::evaluate(p, c, h, 1e-9);
  bonded                = r.contact;
  return r;
}

TEST(Jkr, ForceFollowsTheAnalyticCurveOnApproachAndSeparation) {
  const Material   m = glass();
  const PairParams p = mix(m, m, models_of<JkrLaw>());
  const Jkr0       ref(p);
  ASSERT_NEAR(p.w_adhesion, 2 * kGamma, 1e-15);
  ASSERT_GT(ref.a0, 0.05 * ref.r_star); // adhesion is not a small correction here

  bool           bonded = false;
  ContactHistory h;
  // Approach from a gap: no force until the spheres touch.
  for (double xi = 2 * ref.xi_c; xi < 0; xi += 0.01 * -ref.xi_c) {
    const ContactResult r = at(p, xi, bonded, h);
    EXPECT_FALSE(r.contact) << xi;
    EXPECT_EQ(r.force.z, 0.0) << xi;
  }
  // First touch: F = -(8/9) F_c.
  ContactResult r = at(p, 0.0, bonded, h);
  EXPECT_TRUE(r.contact);
  EXPECT_NEAR(r.normal / ref.f_c, -8.0 / 9.0, 1e-9);
  // Loading to xi = 2 a0^2/R* and unloading past the break: the curve everywhere.
  const double xi_max = 2 * ref.a0 * ref.a0 / ref.r_star;
  const int    n      = 2000;
  double       f_min = 0, xi_break = 1;
  for (int k = 0; k <= 2 * n; ++k) {
    const double xi = k <= n ? xi_max * k / n : xi_max - (xi_max - 1.2 * ref.xi_c) * (k - n) / n;
    r               = at(p, xi, bonded, h);
    if (!r.contact) {
      if (xi_break > 0)
        xi_break = xi; // the first overlap of the retraction without contact
      EXPECT_EQ(r.force.z, 0.0);
      continue;
    }
    EXPECT_GE(xi, ref.xi_c * (1 + 1e-12));
    const double f = ref.force(ref.radius(xi));
    EXPECT_NEAR(r.normal, f, 1e-6 * ref.f_c) << "xi = " << xi;
    EXPECT_NEAR(r.radius, ref.radius(xi), 1e-6 * ref.a0) << "xi = " << xi;
    f_min = std::min(f_min, r.normal);
  }
  // Pull-off force, and the break at xi_c (within one step of the sweep).
  EXPECT_NEAR(f_min / ref.f_c, -1.0, 1e-4);
  const double step = (xi_max - 1.2 * ref.xi_c) / n;
  EXPECT_LE(xi_break, ref.xi_c);
  EXPECT_GT(xi_break, ref.xi_c - step);
  // Just above the break the force is -(5/9) F_c.
  bonded = true;
  r      = at(p, ref.xi_c * (1 - 1e-9), bonded, h);
  EXPECT_TRUE(r.contact);
  EXPECT_NEAR(r.normal / ref.f_c, -5.0 / 9.0, 1e-4);
  // Zero load at a0, overlap a0^2/(3 R*).
  r = at(p, ref.a0 * ref.a0 / (3 * ref.r_star), bonded, h);
  EXPECT_NEAR(r.normal / ref.f_c, 0.0, 1e-9);
}

TEST(Jkr, EnergyLostPerCycleIsTheAreaOfTheLoop) {
  const Material   m = glass();
  const PairParams p = mix(m, m, models_of<JkrLaw>());
  const Jkr0       ref(p);
  // Area between the curve and F = 0 from xi_c to 0, by quadrature in a (parametric).
  const double a_c = ref.a0 / std::cbrt(36.0), a_t = std::cbrt(4.0 / 9.0) * ref.a0;
  double       loop = 0;
  for (int k = 0; k < 100000; ++k) {
    const double a1 = a_c + (a_t - a_c) * k / 100000, a2 = a_c + (a_t - a_c) * (k + 1) / 100000;
    loop -= 0.5 * (ref.force(a1) + ref.force(a2)) * (ref.xi(a2) - ref.xi(a1));
  }
  EXPECT_NEAR(loop / (ref.f_c * ref.a0 * ref.a0 / ref.r_star), 0.2574, 1e-3);
  // Work done by the law's force over a quasi-static cycle (trapezoidal rule).
  bool           bonded = false;
  ContactHistory h;
  const double   lo = 1.5 * ref.xi_c, hi = 2 * ref.a0 * ref.a0 / ref.r_star;
  const int      n    = 10000;
  double         work = 0, xi_prev = lo, f_prev = at(p, lo, bonded, h).normal;
  for (int k = 1; k <= 2 * n; ++k) {
    const double xi = k <= n ? lo + (hi - lo) * k / n : hi - (hi - lo) * (k - n) / n;
    const double f  = at(p, xi, bonded, h).normal;
    work += 0.5 * (f + f_prev) * (xi - xi_prev);
    xi_prev = xi, f_prev = f;
  }
  // The cycle's work int F dxi is what the pair lost: the approach from the gap gains nothing
  // before the jump at touch, the separation pays the attractive curve down to xi_c.
  // Tolerance: the two jumps each cost F_c times half a step.
  const double tol = ref.f_c * (hi - lo) / n;
  EXPECT_NEAR(work, loop, tol);
}

TEST(Jkr, FrictionIsLimitedByTheAdhesiveLoad) {
  const Material   m = glass();
  const PairParams p = mix(m, m, models_of<JkrLaw>());
  const Jkr0       ref(p);
  // At zero net normal force (xi at a0) a Hertz contact has no friction; a JKR contact resists
  // sliding up to mu |F_n + 2 F_c| = 2 mu F_c.
  ContactState c;
  c.n       = {0, 0, 1};
  c.overlap = ref.a0 * ref.a0 / (3 * ref.r_star);
  c.r_star  = ref.r_star;
  c.m_star  = 0.5 * sphere_mass(kR, kRho);
  c.arm_i = c.arm_j = kR;
  c.v_rel           = {1.0, 0, 0}; // a large slip in one step
  c.bonded          = true;
  ContactHistory      h;
  const ContactResult r = JkrLaw::evaluate(p, c, h, 1e-6);
  EXPECT_NEAR(std::hypot(r.force.x, r.force.y), p.mu * 2 * ref.f_c, 1e-6 * ref.f_c);
}

TEST(Jkr, NoAdhesionIsHertz) {
  Material         m  = make_material(kE, kRho, kNu, 0.5);
  const PairParams p  = mix(m, m, models_of<JkrLaw>());
  const PairParams hp = mix(m, m, choose<Hertz, ViscoelasticDamping>());
  for (double xi : {0.0, 1e-9, 1e-8, 1e-7}) {
    bool           bonded = true;
    ContactHistory h;
    const auto     r = at(p, xi, bonded, h);
    const auto     e = Hertz::elastic(hp, xi, 0.5 * kR);
    EXPECT_NEAR(r.normal, e.force, 1e-9 * (e.force + 1e-12)) << xi;
    EXPECT_TRUE(std::isfinite(r.radius));
  }
}

TEST(Dmt, HertzPlusConstantPullWhileInContact) {
  using Law =
      ContactLaw<Dmt, ViscoelasticDamping, CoulombSpring, NoRolling, NoTwisting, NoVanDerWaals>;
  const Material   m      = glass();
  const PairParams p      = mix(m, m, models_of<Law>());
  const double     r_star = 0.5 * kR, pull = 2 * kPi * p.w_adhesion * r_star;
  for (double xi : {-1e-9, 0.0, 1e-9, 1e-8, 1e-7}) {
    ContactState c;
    c.n       = {0, 0, 1};
    c.overlap = xi;
    c.r_star  = r_star;
    c.m_star  = 1;
    c.bonded  = true;
    ContactHistory h;
    const auto     r = Law::evaluate(p, c, h, 1e-9);
    if (xi < 0) {
      EXPECT_FALSE(r.contact);
      EXPECT_EQ(r.normal, 0.0);
      continue;
    }
    const double hertz = 4.0 / 3.0 * p.e_star * std::sqrt(r_star) * std::pow(xi, 1.5);
    EXPECT_NEAR(r.normal, hertz - pull, 1e-12 * pull) << xi;
  }
}

TEST(VanDerWaals, HamakerForceOnAGapSweepAndZeroBeyondTheCutoff) {
  using Law  = ContactLaw<Hertz, ViscoelasticDamping, CoulombSpring, NoRolling, NoTwisting,
                         HamakerVanDerWaals>;
  Material m = make_material(kE, kRho, kNu, 0.5);
  m.properties["hamaker_constant"] = 6.5e-20;
  m.properties["vdw_min_gap"]      = 0.4e-9;
  m.properties["vdw_cutoff"]       = 100e-9;
  const PairParams p               = mix(m, m, models_of<Law>());
  const double     r_star          = 0.5 * kR;
  EXPECT_DOUBLE_EQ(Law::reach(p, r_star), 100e-9);
  for (double s = 0.01e-9; s < 300e-9; s *= 1.1) {
    ContactState c;
    c.n       = {0, 0, 1};
    c.overlap = -s;
    c.r_star  = r_star;
    c.m_star  = 1;
    ContactHistory h;
    const auto     r = Law::evaluate(p, c, h, 1e-9);
    EXPECT_FALSE(r.contact);
    const double g        = std::max(s, 0.4e-9);
    const double expected = s < 100e-9 ? -6.5e-20 * r_star / (6 * g * g) : 0.0;
    if (expected == 0)
      EXPECT_EQ(r.force.z, 0.0) << s;
    else
      EXPECT_NEAR(r.force.z, expected, 1e-14 * -expected) << s;
    EXPECT_EQ(r.force.x, 0.0);
  }
  // In contact the normal law alone acts (adhesion inside a contact is the normal law's job).
  ContactState c;
  c.n       = {0, 0, 1};
  c.overlap = 1e-8;
  c.r_star  = r_star;
  c.m_star  = 1;
  ContactHistory h;
  const auto     r = Law::evaluate(p, c, h, 1e-9);
  EXPECT_NEAR(r.normal, Hertz::elastic(p, 1e-8, r_star).force, 1e-15);
}

/// Two equal elastic JKR spheres meeting head on at relative speed v; true if they stick.
bool sticks(double v, double& v_s) {
  const Material m = glass();
  SolverSettings s;
  s.domain.lower     = {-1e-3, -1e-3, -1e-3};
  s.domain.upper     = {1e-3, 1e-3, 1e-3};
  s.gravity          = {};
  s.contact          = models_of<JkrLaw>();
  s.materials        = {m};
  s.skin             = 0.1 * kR;
  const PairParams p = mix(m, m, s.contact);
  const Jkr0       ref(p);
  const double     m_star = 0.5 * sphere_mass(kR, kRho);
  // Sticking velocity from the loop area (test above), and the neck period for the step.
  const double a_c = ref.a0 / std::cbrt(36.0), a_t = std::cbrt(4.0 / 9.0) * ref.a0;
  double       loop = 0;
  for (int k = 0; k < 100000; ++k) {
    const double a1 = a_c + (a_t - a_c) * k / 100000, a2 = a_c + (a_t - a_c) * (k + 1) / 100000;
    loop -= 0.5 * (ref.force(a1) + ref.force(a2)) * (ref.xi(a2) - ref.xi(a1));
  }
  v_s                 = std::sqrt(2 * loop / m_star);
  const double t_neck = jkr_neck_time(m_star, ref.r_star, ref.e_star, ref.w);
  s.dt = std::min(t_neck, hertz_contact_time(m_star, ref.r_star, ref.e_star, v)) / 200;
  ParticleStore ps;
  const double  gap = 1e-3 * kR; // start just apart: no force before they touch
  ps.add({-kR - gap, 0, 0}, {0.5 * v, 0, 0}, kR, kRho, 0, 0);
  ps.add({kR + gap, 0, 0}, {-0.5 * v, 0, 0}, kR, kRho, 0, 0);
  Solver solver(s, std::move(ps), {});
  // Long enough to come apart: many neck periods, or the time to fly well past the break.
  const long steps = long(40 * t_neck / s.dt);
  solver.run_steps(steps);
  const auto& q = solver.particles();
  return norm(q.x[0] - q.x[1]) < 2 * kR - ref.xi_c;
}

TEST(Jkr, CriticalStickingVelocity) {
  double v_s = 0;
  (void)sticks(1.0, v_s);
  ASSERT_GT(v_s, 0);
  EXPECT_TRUE(sticks(0.98 * v_s, v_s)) << "v_s = " << v_s;
  EXPECT_FALSE(sticks(1.02 * v_s, v_s)) << "v_s = " << v_s;
  // Far below and above.
  EXPECT_TRUE(sticks(0.5 * v_s, v_s));
  EXPECT_FALSE(sticks(2.0 * v_s, v_s));
}

// Side by side with LAMMPS (tests/lammps/two_sphere_pulloff.in, Debian lammps 20220106, `pair
// granular` with `jkr`): two glass spheres R = 10 um, E = 63 GPa, nu = 0.22, gamma = 0.1 J/m^2,
// driven quasi-statically in and out; the CSV holds LAMMPS' normal force against the overlap.
// Wherever both hold the contact the forces agree to the precision of the closed-form roots
// (LAMMPS' own, 1e-10 F_c); the conventions differ only in the break: LAMMPS releases at the force
// minimum (0.481 xi_c), Pulvis holds to xi_c (docs/cohesion.md).
TEST(Jkr, AgreesWithLammpsPullOff) {
  std::ifstream in("tests/data/lammps_jkr_pulloff.csv");
  ASSERT_TRUE(in) << "tests/data/lammps_jkr_pulloff.csv";
  Material m                     = make_material(63e9, 2500, 0.22, 0.5);
  m.properties["surface_energy"] = 0.1;
  const PairParams p             = mix(m, m, models_of<JkrLaw>());
  const Jkr0       ref(p);
  std::string      line;
  std::getline(in, line);
  bool           bonded = false;
  ContactHistory h;
  double         max_dev = 0, f_min_lammps = 0, f_min = 0, lammps_break = 0;
  int            compared = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string       a, b, phase;
    std::getline(ss, a, ',');
    std::getline(ss, b, ',');
    std::getline(ss, phase);
    const double xi = std::stod(a), f_lammps = std::stod(b);
    const auto   r = at(p, xi, bonded, h);
    if (phase == "retract" && f_lammps == 0 && xi < 0 && lammps_break == 0)
      lammps_break = xi;
    f_min_lammps              = std::min(f_min_lammps, f_lammps);
    f_min                     = std::min(f_min, r.contact ? r.normal : 0.0);
    const bool lammps_contact = f_lammps != 0;
    if (lammps_contact && r.contact) {
      max_dev = std::max(max_dev, std::abs(r.normal - f_lammps));
      ++compared;
    } else if (lammps_contact != r.contact) {
      // The only difference allowed: Pulvis still holds on the retraction between LAMMPS' break
      // (the force minimum) and xi_c.
      EXPECT_EQ(phase, "retract") << xi;
      EXPECT_TRUE(r.contact) << xi;
      EXPECT_LT(xi, 0);
      EXPECT_GT(xi, ref.xi_c);
    }
  }
  EXPECT_GT(compared, 3000);
  EXPECT_LT(max_dev, 1e-6 * ref.f_c);
  EXPECT_NEAR(f_min_lammps / ref.f_c, -1, 1e-4);
  EXPECT_NEAR(f_min / ref.f_c, -1, 1e-4);
  // LAMMPS' break at the force minimum xi = -(3 pi^2 w^2 R*/(64 E*^2))^(1/3), within its sampling.
  const double xi_min =
      -std::cbrt(3 * kPi * kPi * ref.w * ref.w * ref.r_star / (64 * ref.e_star * ref.e_star));
  EXPECT_NEAR(lammps_break / xi_min, 1.0, 0.01);
  EXPECT_NEAR(xi_min / ref.xi_c, 0.4807, 1e-3);
}

} // namespace

// Clumps stick through their sub-spheres: a dumbbell (two spheres of radius r, centres 1.5 r
// apart, E = 1e7 Pa) released at rest touching a ceiling of the same material, under gravity,
// with JKR. Each sub-sphere's contact with the plane (R* = r) holds at most the pull-off force
// F_c = (3/2) pi w r, so the body hangs when 2 F_c exceeds its weight M g and falls when it does
// not. Hanging, each contact carries M g / 2 and the overlap settles where the JKR curve gives
// that tension: F(a) = -M g/2 on the stable branch (a above a0/4^(1/3)), xi = a^2/r - sqrt(2 pi w
// a/E*). Released at xi = 0 (+1e-12 m), the damped motion never reaches past xi = 0 on the tensile
// side, so a body that can hang does. Tolerance of the equilibrium: 1 % of it (the oscillation is
// damped over about 100 periods; what remains is far smaller).
namespace {

struct Hanging {
  bool   held    = false;
  double overlap = 0, expected = 0; ///< final and equilibrium overlap of a sub-sphere [m]
};

Hanging hang(double pull_over_weight) {
  constexpr double r = 10e-6, e = 1e7, g = 9.81;
  Material         m   = make_material(e, kRho, kNu, 0.5);
  m.damping.constant_a = 2e-7; // [s]
  const auto     shape = dumbbell_shape(r, 1.5 * r);
  ParticleStore  p;
  BodyStore      bodies;
  std::uint32_t  next = 0;
  ClumpPlacement where;
  where.centre = {0, 0, -r + 1e-12}; // touching (a contact forms at a positive overlap)
  add_clump(p, bodies, shape, 0, where, kRho, 0, next, 0);
  const double weight = g / bodies.inv_mass[0];
  // 2 F_c = 2 (3/2) pi (2 gamma) r = pull_over_weight M g
  m.properties["surface_energy"] = pull_over_weight * weight / (6 * kPi * r);

  SolverSettings s;
  s.domain.lower = {-1e-3, -1e-3, -1e-3};
  s.domain.upper = {1e-3, 1e-3, 1e-4};
  s.gravity      = {0, 0, -g};
  s.contact      = choose<Jkr, ViscoelasticDamping>();
  s.materials    = {m};
  s.skin         = 0.1 * r;
  s.dt           = 0.05 * rayleigh_time(r, kRho, e, kNu);
  PlaneGeometry ceiling;
  ceiling.normal = {0, 0, -1};
  Solver solver(s, std::move(p), {Wall("ceiling", ceiling, 0)}, std::move(bodies));
  solver.run_steps(long(2e-3 / s.dt)); // 2 ms: a free fall of 2 r, about 100 neck periods

  const PairParams pp = mix(m, m, models_of<JkrLaw>());
  const double     w = pp.w_adhesion, es = pp.e_star;
  // Equilibrium on the stable branch: bisection of F(a) = -M g / 2 above the force minimum.
  auto force = [&](double a) {
    return 4 * es * a * a * a / (3 * r) - std::sqrt(8 * kPi * w * es * a * a * a);
  };
  const double a0 = std::cbrt(9 * kPi * w * r * r / (2 * es));
  double       lo = a0 / std::cbrt(4.0), hi = a0;
  for (int k = 0; k < 200; ++k) {
    const double mid                       = 0.5 * (lo + hi);
    (force(mid) < -0.5 * weight ? lo : hi) = mid;
  }
  const double a = 0.5 * (lo + hi);
  Hanging      out;
  out.expected = a * a / r - std::sqrt(2 * kPi * w * a / es);
  out.overlap  = r + solver.bodies().x[0].z; // the sub-spheres' centres are at the body's height
  out.held     = solver.bodies().x[0].z > -2 * r;
  std::printf("dumbbell under a JKR ceiling, 2 F_c / M g = %.2f: body at z = %.4g r, overlap %.5g "
              "m (equilibrium %.5g m)\n",
              pull_over_weight, solver.bodies().x[0].z / r, out.overlap, out.expected);
  return out;
}

} // namespace

TEST(Jkr, ClumpHangsFromACeilingOnlyWhenItsPullOffExceedsItsWeight) {
  const Hanging strong = hang(2.0);
  ASSERT_TRUE(strong.held);
  EXPECT_NEAR(strong.overlap, strong.expected, 0.01 * std::abs(strong.expected));
  EXPECT_FALSE(hang(0.5).held);
  // Close to the threshold on either side.
  const Hanging just = hang(1.1);
  EXPECT_TRUE(just.held);
  EXPECT_NEAR(just.overlap, just.expected, 0.01 * std::abs(just.expected));
  EXPECT_FALSE(hang(0.9).held);
}
