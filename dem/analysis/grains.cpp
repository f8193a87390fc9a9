#include "dem/analysis/grains.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pulvis::dem {

namespace {
double ball(double r) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r;
}
} // namespace

double Grains::equivalent_radius(std::size_t g) const {
  return std::cbrt(volume[g] / ball(1.0));
}

double Grains::smallest_diameter() const {
  return r.empty() ? 0.0 : 2 * *std::min_element(r.begin(), r.end());
}

void Grains::add_sphere(const Vec3& c, double radius, std::uint32_t pid) {
  x.push_back(c);
  r.push_back(radius);
  grain.push_back(std::uint32_t(centre.size()));
  volume_factor.push_back(1.0);
  centre.push_back(c);
  volume.push_back(ball(radius));
  id.push_back(pid);
}

void Grains::add_grain(const std::vector<Vec3>& c, const std::vector<double>& radius,
                       double grain_volume, const Vec3& com, std::uint32_t bid) {
  double sum = 0;
  for (double ri : radius)
    sum += ball(ri);
  for (std::size_t k = 0; k < c.size(); ++k) {
    x.push_back(c[k]);
    r.push_back(radius[k]);
    grain.push_back(std::uint32_t(centre.size()));
    volume_factor.push_back(grain_volume / sum);
  }
  centre.push_back(com);
  volume.push_back(grain_volume);
  id.push_back(bid);
}

Grains grains_of(const ParticleStore& p, const BodyStore& bodies,
                 const std::vector<ClumpShape>& shapes, const std::array<double, 3>& period) {
  Grains g;
  g.period = period;
  std::vector<std::vector<std::size_t>> members(bodies.size());
  for (std::size_t i = 0; i < p.n_local; ++i) {
    const auto b = p.body.empty() ? ParticleStore::kFree : p.body[i];
    if (b == ParticleStore::kFree)
      g.add_sphere(p.x[i], p.radius[i], p.id[i]);
    else
      members[b].push_back(i);
  }
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (members[b].empty())
      continue;
    std::vector<Vec3>   c;
    std::vector<double> radius;
    for (auto i : members[b]) {
      c.push_back(p.x[i]);
      radius.push_back(p.radius[i]);
    }
    const double s = bodies.scale[b];
    g.add_grain(c, radius, shapes[bodies.shape[b]].properties.volume * s * s * s, bodies.x[b],
                bodies.id[b]);
  }
  return g;
}

std::array<double, 3> periods(const Domain& domain) {
  std::array<double, 3> out{};
  for (int d = 0; d < 3; ++d)
    out[std::size_t(d)] = domain.periodic[std::size_t(d)] ? domain.upper[d] - domain.lower[d] : 0.0;
  return out;
}

std::vector<Vec3> image_offsets(const Grains& g, const Vec3& c, double reach, const Vec3& lo,
                                const Vec3& hi) {
  std::vector<Vec3> out{Vec3{}};
  for (int d = 0; d < 3; ++d) {
    const double l = g.period[std::size_t(d)];
    if (l <= 0)
      continue;
    const std::size_t n = out.size();
    for (double s : {-l, l}) {
      if (c[d] + s + reach <= lo[d] || c[d] + s - reach >= hi[d])
        continue;
      for (std::size_t k = 0; k < n; ++k) {
        Vec3 o = out[k];
        o[d] += s;
        out.push_back(o);
      }
    }
  }
  return out;
}

} // namespace pulvis::dem
