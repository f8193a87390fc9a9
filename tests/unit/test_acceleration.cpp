// The implicit scheme's relaxation (coupling/acceleration.hpp) and the macro step
// (coupling/macro_step.hpp), on maps whose fixed points and iterates are known in closed form.
//
// - Constant relaxation of the linear map H(x) = a x + b: the error e_k = x_k - x* shrinks by
//   exactly 1 - omega (1 - a) per iteration.
// - Aitken on a scalar linear map is the secant method: the second update lands on the fixed
//   point x* = b / (1 - a) (to round-off), whatever the first factor.
// - Aitken on a diagonal linear map with two contraction rates converges, and faster than the
//   best constant factor for the slower rate alone.
// - The next window starts from the last window's factor, capped at the given one.
// - The macro step: automatic = floor(fraction tau / dt) DEM steps (at least one), given = the
//   nearest whole number; seconds = steps dt; a window ends after every n-th DEM step; a window
//   length within rounding of the planned one is the planned one.
#include "coupling/acceleration.hpp"
#include "coupling/macro_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

using namespace pulvis::coupling;

namespace {

CouplingOptions options(Relaxation r, double omega) {
  CouplingOptions o;
  o.relaxation = r;
  o.omega      = omega;
  return o;
}

/// Iterates x <- x + omega (H(x) - x) for H(x)_i = a_i x_i + b_i; returns the max-norm errors
/// against the fixed point after each update.
std::vector<double> iterate(Acceleration& acc, const std::vector<double>& a,
                            const std::vector<double>& b, int n) {
  std::vector<double> x(a.size(), 0.0), r(a.size()), err;
  acc.initialize();
  for (int k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < x.size(); ++i)
      r[i] = a[i] * x[i] + b[i] - x[i];
    acc.perform(x, r);
    double e = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      e = std::max(e, std::abs(x[i] - b[i] / (1 - a[i])));
    err.push_back(e);
  }
  acc.finish();
  return err;
}

} // namespace

TEST(Acceleration, AConstantFactorContractsByOneMinusOmegaTimesOneMinusA) {
  const double a = 0.6, b = 4.0, omega = 0.7; // x* = 10
  Acceleration acc(options(Relaxation::constant, omega));
  const auto   err = iterate(acc, {a}, {b}, 6);
  double       e0  = 10.0;
  for (double e : err) {
    EXPECT_NEAR(e, e0 * std::abs(1 - omega * (1 - a)), 1e-12);
    e0 = e;
  }
  EXPECT_DOUBLE_EQ(acc.omega(), omega);
}

TEST(Acceleration, AitkenOnAScalarLinearMapIsTheSecantMethod) {
  for (double a : {-0.8, 0.3, 0.95, 2.5}) { // 2.5: H is expanding, plain iteration diverges
    Acceleration acc(options(Relaxation::aitken, 1.0));
    const auto   err = iterate(acc, {a}, {1.0}, 3);
    EXPECT_LT(err[1], 1e-12 * std::abs(1 / (1 - a))) << "a = " << a;
    EXPECT_NEAR(acc.omega(), 1 / (1 - a), 1e-9 * std::abs(1 / (1 - a))) << "a = " << a;
  }
}

TEST(Acceleration, AitkenConvergesOnTwoRatesFasterThanTheBestConstantFactorForOne) {
  const std::vector<double> a{0.5, 0.9}, b{1.0, 1.0};
  Acceleration              aitken(options(Relaxation::aitken, 1.0));
  const auto                e_a = iterate(aitken, a, b, 12);
  EXPECT_LT(e_a.back(), 1e-8);
  // The constant factor that is exact for the slow rate (1/(1-0.9) = 10) overshoots the fast one
  // (|1 - 10 (1 - 0.5)| = 4: divergence); the best single factor 2/((1-0.5)+(1-0.9)) = 3.33
  // contracts by 2/3 per step.
  Acceleration constant(options(Relaxation::constant, 2 / (0.5 + 0.1)));
  const auto   e_c = iterate(constant, a, b, 12);
  EXPECT_LT(e_a.back(), 1e-3 * e_c.back());
}

TEST(Acceleration, TheNextWindowStartsFromTheLastFactorCapped) {
  Acceleration acc(options(Relaxation::aitken, 1.0));
  (void)iterate(acc, {0.5}, {1.0}, 3); // Aitken's factor 1/(1-0.5) = 2
  EXPECT_NEAR(acc.last_omega(), 2.0, 1e-9);
  acc.initialize();
  EXPECT_DOUBLE_EQ(acc.omega(), 1.0); // capped at the given factor
  acc.set_last_omega(-0.25);
  acc.initialize();
  EXPECT_DOUBLE_EQ(acc.omega(), -0.25); // below the cap, sign kept
  Acceleration fresh(options(Relaxation::aitken, 0.8));
  fresh.initialize();
  EXPECT_DOUBLE_EQ(fresh.omega(), 0.8);
}

TEST(MacroStep, AutomaticIsAFractionOfTheShorterTimeScaleInWholeSteps) {
  const double    dt = 1e-6;
  MacroStepChoice c;
  c.fraction = 0.1;
  const MacroStep m(c, dt, 1.17e-3); // 0.1 x 1.17 ms = 117 steps
  EXPECT_EQ(m.dem_steps(), 117);
  EXPECT_DOUBLE_EQ(m.seconds(), 117 * dt);
  EXPECT_TRUE(m.automatic());
  EXPECT_EQ(MacroStep(c, dt, 1e-6).dem_steps(), 1); // at least one step
  EXPECT_EQ(MacroStep(c, dt, std::numeric_limits<double>::infinity()).dem_steps(), 1000);
  MacroStepChoice given;
  given.automatic = false;
  given.seconds   = 2.6e-6;
  const MacroStep g(given, dt, 0);
  EXPECT_EQ(g.dem_steps(), 3);
  EXPECT_FALSE(g.automatic());
  EXPECT_TRUE(g.ends_window(3) && g.ends_window(6) && !g.ends_window(4));
  EXPECT_EQ(MacroStep().dem_steps(), 1);
  EXPECT_TRUE(MacroStep().ends_window(7));
}

TEST(MacroStep, AWindowWithinRoundingOfItsPlanIsThePlannedLength) {
  const double planned = 117 * 8.338e-7;
  const double t0 = 0.123456789, t1 = t0 + planned; // t1 - t0 differs from planned by rounding
  EXPECT_DOUBLE_EQ(MacroStep::window_length(planned, t1 - t0), planned);
  EXPECT_EQ(MacroStep::window_length(planned, 0.5 * planned), 0.5 * planned); // cut short
}
