// Temperature-dependent stiffness E*(T) (Luding et al. 2005; heat.hpp):
//   E*(T)/E0* = [1 + (alpha - 1) tanh((T_m - T)/dT)] / alpha,
// floored at f_min (HeatSettings::minimum_fraction).
//
// (1) The law: cold limit 1 (tanh -> 1), 1/alpha at T_m, hot limit (2 - alpha)/alpha (>= 0 for
//     alpha <= 2; never floored while it stays >= f_min, alpha <= 2/(1 + f_min)); for
//     alpha > 2 the unfloored factor turns negative, and the floor applies above
//     T_f = T_m - dT artanh((alpha f_min - 1)/(alpha - 1)), written here as
//     T_m - dT/2 ln((1 + u)/(1 - u)), u = (alpha f_min - 1)/(alpha - 1). Checked: the law at T_f is
//     f_min to 1e-12, the floor applies just above T_f and not just below, no NaN at any T.
// (2) A column of three spheres resting under gravity on a plate, heated by the plate from far
//     below T_m to T_m + 3 dT (alpha = 20 and 50: far past the temperature where the law turns
//     negative). At every step: no NaN, the contacts repulsive (the plate is pushed down, the top
//     sphere pushed up), no sphere passing another (order kept, overlaps below
//     max_overlap_fraction); the floor warning is given exactly once. At the end, at rest and
//     uniformly hot, the overlaps are the static Hertz overlaps with E* = f_min E0* under the
//     loads 3 m g, 2 m g, m g, within 1 % (the residual of the damped settling).
#include "heat_common.hpp"

#include "dem/contact/time_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace pulvis;
using namespace pulvis::dem;
using namespace pulvis::dem::verification;

namespace {

HeatSettings law(double alpha) {
  HeatSettings h;
  h.enabled          = true;
  h.softening        = true;
  h.alpha            = alpha;
  h.melt_temperature = 451;
  h.melt_width       = 20;
  h.minimum_fraction = 0.01;
  return h;
}

TEST(HeatSoftening, Limits) {
  for (double alpha : {0.5, 1.0, 1.5, 2.0, 20.0, 50.0}) {
    const HeatSettings h  = law(alpha);
    const double       tm = h.melt_temperature, w = h.melt_width;
    EXPECT_NEAR(softening_factor(tm - 40 * w, alpha, tm, w), 1.0, 1e-14) << alpha;
    EXPECT_NEAR(softening_factor(tm, alpha, tm, w), 1 / alpha, 1e-14) << alpha;
    EXPECT_NEAR(softening_factor(tm + 40 * w, alpha, tm, w), (2 - alpha) / alpha, 1e-14) << alpha;
    // Monotone in T (softening for alpha > 1, stiffening for alpha < 1).
    double last = softening_factor(tm - 10 * w, alpha, tm, w);
    for (double t = tm - 10 * w; t <= tm + 10 * w; t += 0.1 * w) {
      const double f = softening_factor(t, alpha, tm, w);
      if (alpha > 1) {
        EXPECT_LE(f, last + 1e-15);
      }
      if (alpha < 1) {
        EXPECT_GE(f, last - 1e-15);
      }
      last = f;
    }
  }
  EXPECT_DOUBLE_EQ(law(0.5).max_softening_factor(), 3.0);
  EXPECT_DOUBLE_EQ(law(2.0).max_softening_factor(), 1.0);
  EXPECT_DOUBLE_EQ(law(50.0).max_softening_factor(), 1.0);
}

TEST(HeatSoftening, FloorTemperature) {
  // Never floored: the hot limit stays above f_min.
  for (double alpha : {0.5, 1.0, 1.5}) {
    const HeatSettings h = law(alpha);
    EXPECT_TRUE(std::isinf(h.floor_temperature())) << alpha;
    bool floored = false;
    for (double t = 200; t < 2000; t += 1)
      (void)h.stiffness_factor(t, floored);
    EXPECT_FALSE(floored) << alpha;
  }
  for (double alpha : {2.0, 20.0, 50.0}) {
    const HeatSettings h  = law(alpha);
    const double       u  = (alpha * h.minimum_fraction - 1) / (alpha - 1);
    const double       tf = h.melt_temperature - h.melt_width / 2 * std::log((1 + u) / (1 - u));
    EXPECT_NEAR(h.floor_temperature(), tf, 1e-10 * tf) << alpha;
    EXPECT_NEAR(softening_factor(tf, alpha, h.melt_temperature, h.melt_width), h.minimum_fraction,
                1e-12);
    bool floored = false;
    EXPECT_GT(h.stiffness_factor(tf - 1e-6 * h.melt_width, floored), h.minimum_fraction);
    EXPECT_FALSE(floored);
    EXPECT_EQ(h.stiffness_factor(tf + 1e-6 * h.melt_width, floored), h.minimum_fraction);
    EXPECT_TRUE(floored);
    for (double t : {h.melt_temperature, tf, h.melt_temperature + 3 * h.melt_width, 1e4, 1e8}) {
      bool         fl = false;
      const double f  = h.stiffness_factor(t, fl);
      EXPECT_TRUE(std::isfinite(f));
      EXPECT_GE(f, h.minimum_fraction);
      EXPECT_LE(f, 1.0);
    }
  }
  // The floor of alpha = 20 and 50 lies just above T_m (within a width).
  EXPECT_GT(law(20).floor_temperature(), 451.0);
  EXPECT_LT(law(20).floor_temperature(), 471.0);
  EXPECT_GT(law(50).floor_temperature(), 451.0);
  EXPECT_LT(law(50).floor_temperature(), law(20).floor_temperature());
}

void heated_column(double alpha) {
  const double r = 1e-3, rho = 1000, e = 5e5, nu = 0.3, g = 9.81, kp = 1, kw = 50;
  const double mass = sphere_mass(r, rho), mg = mass * g;
  const double es = e_star(e, nu, e, nu);
  const double dt = 0.1 * rayleigh_time(r, rho, e, nu);
  // Cold start at the static overlaps; the specific heat gives C/H_wall = 300 dt there.
  const double xw = hertz_overlap(3 * mg, es, r), x12 = hertz_overlap(2 * mg, es, r / 2),
               x23   = hertz_overlap(mg, es, r / 2);
  const double   h_w = 4 * std::sqrt(r * xw) * kp * kw / (kp + kw);
  SolverSettings s   = heat_settings({thermal_material(e, rho, nu, 300 * dt * h_w / mass, kp, 0.5),
                                      thermal_material(e, rho, nu, 500, kw, 0.5)},
                                     dt, 0.2 * r);
  s.gravity          = {0, 0, -g};
  s.heat.softening   = true;
  s.heat.alpha       = alpha;
  s.heat.melt_temperature = 451;
  s.heat.melt_width       = 20;
  s.heat.minimum_fraction = 0.01;
  const double  t_cold = 351, t_hot = 451 + 3 * 20;
  ParticleStore p;
  const double  z1 = r - xw, z2 = z1 + 2 * r - x12, z3 = z2 + 2 * r - x23;
  p.add({0, 0, z1}, {}, r, rho, 0, 0);
  p.add({0, 0, z2}, {}, r, rho, 0, 1);
  p.add({0, 0, z3}, {}, r, rho, 0, 2);
  enable_heat(p, {t_cold, t_cold, t_cold}, s.materials);
  PlaneGeometry floor;
  Wall          w("plate", floor, 1);
  w.thermal.mode        = WallThermal::Mode::fixed;
  w.thermal.temperature = t_hot;
  testing::internal::CaptureStderr();
  Solver solver(s, std::move(p), {w});
  double max_ov    = 0;
  bool   passed_tm = false;
  for (long n = 1; n <= 12000; ++n) {
    ASSERT_NO_THROW(solver.step()) << "step " << n;
    const auto&       q = solver.particles();
    const std::size_t a = index_of(q, 0), b = index_of(q, 1), c = index_of(q, 2);
    for (std::size_t i = 0; i < 3; ++i) {
      ASSERT_TRUE(std::isfinite(q.x[i].z + q.v[i].z + q.force[i].z + q.temperature[i])) << n;
      ASSERT_LE(q.temperature[i], t_hot + 1e-9);
    }
    const Vec3 fw = solver.walls()[0].force;
    ASSERT_TRUE(std::isfinite(fw.z));
    ASSERT_LE(fw.z, 0.0) << "the plate is pushed down, step " << n;
    ASSERT_GE(q.force[c].z, -mg * (1 + 1e-9)) << "the top contact pushes up, step " << n;
    ASSERT_LT(q.x[a].z, q.x[b].z);
    ASSERT_LT(q.x[b].z, q.x[c].z);
    max_ov = std::max(max_ov, solver.max_overlap_fraction());
    ASSERT_LT(solver.max_overlap_fraction(), s.max_overlap_fraction);
    if (q.temperature[c] > 451)
      passed_tm = true;
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(passed_tm);
  std::size_t warnings = 0;
  for (auto at = err.find("reached its floor"); at != std::string::npos;
       at      = err.find("reached its floor", at + 1))
    ++warnings;
  EXPECT_EQ(warnings, 1u) << "the floor warning, once";
  // Uniformly hot and at rest: the floored static overlaps.
  const auto&  q   = solver.particles();
  const double ef  = s.heat.minimum_fraction * es;
  const double fw_ = hertz_overlap(3 * mg, ef, r), f12 = hertz_overlap(2 * mg, ef, r / 2),
               f23 = hertz_overlap(mg, ef, r / 2);
  const double za = q.x[index_of(q, 0)].z, zb = q.x[index_of(q, 1)].z, zc = q.x[index_of(q, 2)].z;
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(q.temperature[i], t_hot, 1e-3);
  EXPECT_NEAR((r - za) / fw_, 1.0, 1e-2) << "plate contact";
  EXPECT_NEAR((2 * r - (zb - za)) / f12, 1.0, 1e-2) << "lower pair";
  EXPECT_NEAR((2 * r - (zc - zb)) / f23, 1.0, 1e-2) << "upper pair";
  EXPECT_GT(fw_ / xw, 15.0) << "the floor made the contact much softer";
  EXPECT_NEAR(max_ov, fw_ / r, 0.5 * fw_ / r) << "bounded: about the floored static overlap";
  EXPECT_LT(solver.heat_ledger().imbalance(solver.particles()), 1e-12);
}

TEST(HeatSoftening, HeatedColumnAlpha20) {
  heated_column(20);
}
TEST(HeatSoftening, HeatedColumnAlpha50) {
  heated_column(50);
}

} // namespace
