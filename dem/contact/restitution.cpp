#include "dem/contact/restitution.hpp"

#include "base/error.hpp"

#include <cmath>

namespace pulvis::dem {

double pade_restitution(double x) {
  constexpr double c1 = 0.501086, c2 = 1.15345, c3 = 0.577977, c4 = 0.532178;
  return (1 + c1 * x) / (1 + c1 * x + c2 * x * x + c3 * x * x * x + c4 * x * x * x * x);
}

namespace {
double beta_of(double a_const, double e_star, double r_star, double m_star) {
  const double rho = 4.0 / 3.0 * e_star * std::sqrt(r_star);
  return 1.5 * a_const * std::pow(rho / m_star, 0.4);
}
} // namespace

double viscoelastic_restitution(double a_const, double e_star, double r_star, double m_star,
                                double v) {
  const double beta = beta_of(a_const, e_star, r_star, m_star);
  return pade_restitution(std::sqrt(beta) * std::pow(v, 0.1));
}

double viscoelastic_constant_for(double eps, double v, double e_star, double r_star,
                                 double m_star) {
  PULVIS_CHECK(eps > 0 && eps <= 1, "restitution {} must be in (0, 1]", eps);
  if (eps == 1)
    return 0;
  // eps(x) decreases monotonically on [0, inf): bisection.
  double lo = 0, hi = 50;
  for (int it = 0; it < 200; ++it) {
    const double mid                        = 0.5 * (lo + hi);
    (pade_restitution(mid) > eps ? lo : hi) = mid;
  }
  const double x    = 0.5 * (lo + hi);
  const double beta = x * x / std::pow(v, 0.2);
  const double rho  = 4.0 / 3.0 * e_star * std::sqrt(r_star);
  return 2.0 * beta / (3.0 * std::pow(rho / m_star, 0.4));
}

double damped_restitution(ElasticExponent law, double eta) {
  // x'' = -(x^p + eta x^q x'), x(0) = 0, x'(0) = 1, until the force returns to zero.
  // Classical RK4 with a step resolving the dimensionless contact time (~3 for Hertz, pi for
  // linear) in 20000 steps; error ~1e-12, far below the 1e-3 the inversion needs.
  const double p     = law == ElasticExponent::hertz ? 1.5 : 1.0;
  const double q     = law == ElasticExponent::hertz ? 0.25 : 0.0;
  auto         force = [&](double x, double u) {
    const double xs = std::max(x, 0.0);
    return std::pow(xs, p) + eta * std::pow(xs, q) * u;
  };
  const double h = 2e-4;
  double       x = 0, u = 1;
  for (int it = 0; it < 10000000; ++it) {
    const double k1x = u, k1u = -force(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = -force(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = -force(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = -force(x + h * k3x, u + h * k3u);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    // Separation: the (unclipped) force changes sign on the way out, or the overlap closes.
    if (un < 0 && (force(xn, un) <= 0 || xn <= 0)) {
      // Linear interpolation of the velocity to the zero of the force / overlap.
      const double f0 = force(x, u), f1 = force(xn, un);
      const double s = (xn <= 0 && f1 > 0) ? x / (x - xn) : f0 / (f0 - f1);
      return -(u + s * (un - u));
    }
    x = xn;
    u = un;
  }
  throw Error("damped_restitution: contact did not end");
}

double damping_ratio_for(ElasticExponent law, double eps) {
  PULVIS_CHECK(eps > 0 && eps <= 1, "restitution {} must be in (0, 1]", eps);
  if (eps >= 1)
    return 0;
  double lo = 0, hi = 1;
  while (damped_restitution(law, hi) > eps)
    hi *= 2;
  for (int it = 0; it < 60 && hi - lo > 1e-10 * hi; ++it) {
    const double mid                               = 0.5 * (lo + hi);
    (damped_restitution(law, mid) > eps ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

} // namespace pulvis::dem
