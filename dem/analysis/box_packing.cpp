#include "dem/analysis/box_packing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace pulvis::dem {

namespace {
constexpr double kPi = std::numbers::pi;

/// Primitive of sqrt(rho^2 - x^2) on [-rho, rho].
double root_primitive(double x, double rho) {
  x = std::clamp(x, -rho, rho);
  return 0.5 * (x * std::sqrt(std::max(0.0, rho * rho - x * x)) + rho * rho * std::asin(x / rho));
}

/// Area of the disk (radius rho, centre 0) where x <= a and y <= b. Along x the chord of the
/// disk is [-s, s], s = sqrt(rho^2 - x^2); the part below y = b is min(b, s) + s where positive.
/// With c = sqrt(rho^2 - b^2): for |x| < c the line cuts the chord (length b + s); outside, the
/// whole chord is below b (b > 0, length 2s) or none of it (b < 0).
double quadrant_area(double rho, double a, double b) {
  if (a <= -rho || b <= -rho)
    return 0;
  a = std::min(a, rho);
  if (b >= rho) // the half-plane x <= a alone
    return 2 * (root_primitive(a, rho) - root_primitive(-rho, rho));
  const double c    = std::sqrt(rho * rho - b * b);
  auto         span = [&](double lo, double hi) { return std::max(0.0, std::min(hi, a) - lo); };
  auto         root = [&](double lo, double hi) {
    hi = std::min(hi, a);
    return hi > lo ? root_primitive(hi, rho) - root_primitive(lo, rho) : 0.0;
  };
  double area = b * span(-c, c) + root(-c, c);
  if (b > 0)
    area += 2 * (root(-rho, -c) + root(c, rho));
  return area;
}

constexpr int                    kPanels = 8;
constexpr std::array<double, 12> kGaussX = {
    -0.9815606342467192, -0.9041172563704749, -0.7699026741943047, -0.5873179542866175,
    -0.3678314989981802, -0.1252334085114689, 0.1252334085114689,  0.3678314989981802,
    0.5873179542866175,  0.7699026741943047,  0.9041172563704749,  0.9815606342467192};
constexpr std::array<double, 12> kGaussW = {
    0.0471753363865118, 0.1069393259953184, 0.1600783285433462, 0.2031674267230659,
    0.2334925365383548, 0.2491470458134028, 0.2491470458134028, 0.2334925365383548,
    0.2031674267230659, 0.1600783285433462, 0.1069393259953184, 0.0471753363865118};
} // namespace

double disk_rectangle_area(double rho, double x0, double x1, double y0, double y1) {
  if (rho <= 0 || x1 <= x0 || y1 <= y0)
    return 0;
  return std::max(0.0, quadrant_area(rho, x1, y1) - quadrant_area(rho, x0, y1) -
                           quadrant_area(rho, x1, y0) + quadrant_area(rho, x0, y0));
}

double sphere_box_volume(const Vec3& c, double r, const Vec3& lower, const Vec3& upper) {
  const Vec3 lo = lower - c, hi = upper - c; // the box seen from the centre
  for (int d = 0; d < 3; ++d)
    if (hi[d] <= -r || lo[d] >= r || hi[d] <= lo[d])
      return 0;
  auto below = [&](double t) { // volume under the plane z = t: a cap of height h
    const double h = std::clamp(r + t, 0.0, 2 * r);
    return kPi * h * h * (3 * r - h) / 3;
  };
  if (lo.x <= -r && hi.x >= r && lo.y <= -r && hi.y >= r) // only the z faces cut
    return below(hi.z) - below(lo.z);

  // The area of the cross-section has kinks where rho(z) = sqrt(r^2 - z^2) equals the distance
  // to an edge line or a corner of the rectangle.
  const double        za = std::max(lo.z, -r), zb = std::min(hi.z, r);
  std::vector<double> cuts{za, zb};
  auto                add_cut = [&](double dist2) {
    if (dist2 < r * r) {
      const double z = std::sqrt(r * r - dist2);
      for (double s : {-z, z})
        if (s > za && s < zb)
          cuts.push_back(s);
    }
  };
  for (double ex : {lo.x, hi.x}) {
    add_cut(ex * ex);
    for (double ey : {lo.y, hi.y})
      add_cut(ex * ex + ey * ey);
  }
  for (double ey : {lo.y, hi.y})
    add_cut(ey * ey);
  std::sort(cuts.begin(), cuts.end());

  double volume = 0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], len = cuts[k + 1] - cuts[k];
    if (len <= 0)
      continue;
    for (int panel = 0; panel < kPanels; ++panel)
      for (std::size_t q = 0; q < kGaussX.size(); ++q) {
        const double u   = (panel + 0.5 * (kGaussX[q] + 1)) / kPanels;
        const double z   = a + len * u * u * (3 - 2 * u);
        const double jac = len * 6 * u * (1 - u) * 0.5 / kPanels; // dz/du, [-1, 1] -> panel
        const double rho = std::sqrt(std::max(0.0, r * r - z * z));
        volume += kGaussW[q] * jac * disk_rectangle_area(rho, lo.x, hi.x, lo.y, hi.y);
      }
  }
  return volume;
}

double box_packing_density(const Grains& g, const Vec3& lower, const Vec3& upper) {
  const Vec3 l     = upper - lower;
  double     solid = 0;
  for (std::size_t i = 0; i < g.x.size(); ++i)
    for (const Vec3& o : image_offsets(g, g.x[i], g.r[i], lower, upper))
      solid += g.volume_factor[i] * sphere_box_volume(g.x[i] + o, g.r[i], lower, upper);
  return solid / (l.x * l.y * l.z);
}

} // namespace pulvis::dem
