#include "dem/analysis/packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pulvis::dem {

double sphere_slab_volume(double zc, double r, double a, double b) {
  // Volume of the sphere below the plane z = t: a cap of height h = r + (t - zc), clamped.
  auto below = [&](double t) {
    const double h = std::clamp(r + (t - zc), 0.0, 2 * r);
    return std::numbers::pi * h * h * (3 * r - h) / 3;
  };
  return below(b) - below(a);
}

PackingProfile packing_profile(const ParticleStore& p, double x0, double x1, int bins, double z0,
                               double height, double width,
                               const std::vector<double>& volume_factor) {
  PackingProfile out;
  const double   dx = (x1 - x0) / bins;
  out.x.resize(std::size_t(bins));
  out.density.assign(std::size_t(bins), 0.0);
  for (int b = 0; b < bins; ++b)
    out.x[std::size_t(b)] = x0 + (b + 0.5) * dx;
  double total = 0;
  for (std::size_t i = 0; i < p.n_local; ++i) {
    if (p.x[i].x < x0 || p.x[i].x >= x1)
      continue;
    const double v = sphere_slab_volume(p.x[i].z, p.radius[i], z0, z0 + height) *
                     (volume_factor.empty() ? 1.0 : volume_factor[i]);
    out.density[std::min(std::size_t((p.x[i].x - x0) / dx), std::size_t(bins - 1))] += v;
    total += v;
  }
  const double cell = dx * width * height;
  for (double& d : out.density)
    d /= cell;
  out.mean = total / (cell * bins);
  return out;
}

} // namespace pulvis::dem
