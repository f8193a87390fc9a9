// A sphere on an inclined plane: sticking, sliding, rolling, and the rolling-resistance threshold.
//
// Set-up: a horizontal plane wall z = 0 and gravity tilted by theta, g = g (sin t, 0, -cos t)
// (equivalent to an incline). N = m g cos t, driving force m g sin t along x, friction F at the
// contact (up-slope positive), rolling torque M resisting the spin, I = 2/5 m R^2:
//   m a = m g sin t - F,     I a_w = F R - M.
// (a) rolling resistance larger than tan t (mu_r > tan t, M <= mu_r R N holds the spin at 0 as long
//     as F R <= mu_r R N): the sphere is a block. It sticks for tan t < mu; for tan t > mu it
//     slides with F = mu N: a = g (sin t - mu cos t).
// (b) no rolling resistance: rolling without slip needs F = (2/7) m g sin t <= mu N, i.e.
//     tan t <= (7/2) mu; then a = (5/7) g sin t. Beyond, it slips: a = g (sin t - mu cos t).
// (c) rolling resistance mu_r (constant torque, or elastic-plastic once its spring has yielded),
//     ample friction: the sphere stays at rest for tan t < mu_r (the torque F R = m g sin t R is
//     held by M <= mu_r R N), and rolls for tan t > mu_r with M = mu_r R N:
//     a = (5/7) g (sin t - mu_r cos t).
// Measurement: the acceleration is the slope of v_x(t) fitted over the second half of the run,
// after the tangential spring's start-up transient (damped by the contact's damping within
// ~ a few contact periods) has died out. Tolerances: 1 % on accelerations; the lever arm R - xi
// differs from R by xi/R ~ 1e-4 here. "At rest": |x - x0| below 1e-3 of the distance a rolling
// or sliding sphere would cover. That also bounds the method's O(dt) creep of the constant-torque
// law (it caps the torque to what stops the spin in one step, so under a steady drive the spin
// settles at dt F R / I, a creep speed 2.5 g sin t dt, i.e. 2.5 dt / T of g sin t T).
#include "verification_common.hpp"

#include "dem/contact/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

constexpr double kR   = 1e-3;
constexpr double kRho = 2500;
constexpr double kG   = 9.81;

struct Motion {
  double accel;        ///< fitted a_x over the second half [m/s^2]
  double displacement; ///< x(T) - x(0) [m]
  double t_end;
};

Motion run(double theta, double mu, double mu_r, RollingChoice rolling) {
  const Material m = make_material(1e8, kRho, 0.3, mu, mu_r, /*restitution*/ 0.5);
  SolverSettings s;
  s.domain.lower               = {-10, -10, -10};
  s.domain.upper               = {10, 10, 10};
  s.gravity                    = Vec3{std::sin(theta), 0, -std::cos(theta)} * kG;
  s.contact                    = choose<Hertz, RestitutionDamping>();
  s.contact.get<RollingRole>() = rolling;
  s.materials                  = {m};
  s.skin                       = 0.1 * kR;
  s.dt                         = 0.1 * rayleigh_time(kR, kRho, 1e8, 0.3);
  // Start at the static overlap: m g cos t = (4/3) E* sqrt(R) xi^(3/2).
  const double mass = sphere_mass(kR, kRho);
  const double es   = effective_youngs(m, m);
  const double xi =
      std::pow(mass * kG * std::cos(theta) / (4.0 / 3.0 * es * std::sqrt(kR)), 2.0 / 3.0);
  ParticleStore p;
  p.add({0, 0, kR - xi}, {}, kR, kRho, 0, 0);
  PlaneGeometry floor;
  floor.normal = {0, 0, 1};
  Solver     solver(s, std::move(p), {Wall("floor", floor, 0)});
  const long n  = 20000;
  double     st = 0, sv = 0, stt = 0, stv = 0;
  long       cnt = 0;
  for (long k = 1; k <= n; ++k) {
    solver.step();
    if (k > n / 2) {
      const double t = solver.time(), v = solver.particles().v[0].x;
      st += t, sv += v, stt += t * t, stv += t * v, ++cnt;
    }
  }
  EXPECT_EQ(solver.n_contacts(), 1u); // stayed on the plane
  const double a = (cnt * stv - st * sv) / (cnt * stt - st * st);
  return {a, solver.particles().x[0].x, solver.time()};
}

constexpr double deg = kPi / 180;

void expect_accel(const Motion& r, double expected, const char* what, double theta) {
  EXPECT_NEAR(r.accel, expected, 0.01 * std::abs(expected)) << what << ", theta " << theta / deg;
  std::printf("%-34s theta %5.1f deg: a %.5f, theory %.5f\n", what, theta / deg, r.accel, expected);
}
void expect_rest(const Motion& r, double theta, const char* what) {
  const double scale = 0.5 * kG * std::sin(theta) * r.t_end * r.t_end;
  EXPECT_LT(std::abs(r.displacement), 1e-3 * scale) << what << ", theta " << theta / deg;
  std::printf("%-34s theta %5.1f deg: at rest, |dx| / (g sin t T^2/2) = %.2e\n", what, theta / deg,
              std::abs(r.displacement) / scale);
}

} // namespace

TEST(Incline, BlockSticksBelowAndSlidesAboveFriction) {
  // (a) mu = 0.3 (atan 0.3 = 16.7 deg), mu_r = 1 > tan t for all angles used.
  const double mu = 0.3;
  for (double tdeg : {8.0, 14.0, 16.0})
    expect_rest(run(tdeg * deg, mu, 1.0, RollingChoice::of<ConstantTorqueRolling>()), tdeg * deg,
                "block, tan t < mu");
  for (double tdeg : {18.0, 22.0, 30.0}) {
    const double t = tdeg * deg;
    expect_accel(run(t, mu, 1.0, RollingChoice::of<ConstantTorqueRolling>()),
                 kG * (std::sin(t) - mu * std::cos(t)), "block, tan t > mu: slides", t);
  }
}

TEST(Incline, RollsWithoutSlipBelowAndSlipsAboveSevenHalvesMu) {
  // (b) mu = 0.1: rolling without slip up to tan t = 0.35 (19.3 deg).
  const double mu = 0.1;
  for (double tdeg : {5.0, 12.0, 18.0}) {
    const double t = tdeg * deg;
    expect_accel(run(t, mu, 0, RollingChoice::of<NoRolling>()), 5.0 / 7.0 * kG * std::sin(t),
                 "no rolling resistance: rolls", t);
  }
  for (double tdeg : {21.0, 26.0, 35.0}) {
    const double t = tdeg * deg;
    expect_accel(run(t, mu, 0, RollingChoice::of<NoRolling>()),
                 kG * (std::sin(t) - mu * std::cos(t)), "no rolling resistance: slips", t);
  }
}

TEST(Incline, RollingResistanceThreshold) {
  // (c) mu_r = 0.2 (atan 0.2 = 11.3 deg), mu = 1 (ample: no slip up to well beyond 30 deg).
  const double mu_r = 0.2;
  for (RollingChoice law :
       {RollingChoice::of<ConstantTorqueRolling>(), RollingChoice::of<ElasticPlasticRolling>()}) {
    const char* name =
        law == RollingChoice::of<ConstantTorqueRolling>() ? "constant torque" : "elastic-plastic";
    for (double tdeg : {4.0, 8.0, 10.5})
      expect_rest(run(tdeg * deg, 1.0, mu_r, law), tdeg * deg, name);
    for (double tdeg : {12.5, 16.0, 25.0}) {
      const double t = tdeg * deg;
      expect_accel(run(t, 1.0, mu_r, law), 5.0 / 7.0 * kG * (std::sin(t) - mu_r * std::cos(t)),
                   name, t);
    }
  }
}
