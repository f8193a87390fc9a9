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

std::vector<double> clump_volume_factors(const ParticleStore& p, const BodyStore& bodies,
                                         const std::vector<ClumpShape>& shapes) {
  if (!p.has_clumps())
    return {};
  std::vector<double> of_shape;
  for (const auto& t : shapes) {
    double sum = 0;
    for (const double r : t.spheres.radius)
      sum += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    of_shape.push_back(t.properties.volume / sum);
  }
  std::vector<double> factor(p.n_local, 1.0);
  for (std::size_t i = 0; i < p.n_local; ++i)
    if (p.is_member(i))
      factor[i] = of_shape[bodies.shape[p.body[i]]];
  return factor;
}

} // namespace pulvis::dem
