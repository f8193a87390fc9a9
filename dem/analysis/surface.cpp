#include "dem/analysis/surface.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::dem {

HeightMap height_map(const Grains& g, double x0, double x1, double y0, double y1, double h,
                     double z_base) {
  PULVIS_ASSERT(x1 > x0 && y1 > y0 && h > 0, "height map window [{}, {}] x [{}, {}], cell {}", x0,
                x1, y0, y1, h);
  HeightMap m;
  m.x0            = x0;
  m.y0            = y0;
  m.nx            = std::max(1, int(std::ceil((x1 - x0) / h - 1e-9)));
  m.ny            = std::max(1, int(std::ceil((y1 - y0) / h - 1e-9)));
  const double hx = (x1 - x0) / m.nx, hy = (y1 - y0) / m.ny;
  m.hx = hx;
  m.hy = hy;
  m.z.assign(std::size_t(m.nx) * std::size_t(m.ny), z_base);
  m.covered.assign(m.z.size(), 0);
  const Vec3 lo{x0, y0, -1e300}, hi{x1, y1, 1e300};
  for (std::size_t s = 0; s < g.n_spheres(); ++s) {
    const double r = g.r[s];
    for (const Vec3& o : image_offsets(g, g.x[s], r, lo, hi)) {
      const Vec3 c  = g.x[s] + o;
      const int  i0 = std::max(0, int(std::floor((c.x - r - x0) / hx - 0.5)));
      const int  i1 = std::min(m.nx - 1, int(std::ceil((c.x + r - x0) / hx - 0.5)));
      const int  j0 = std::max(0, int(std::floor((c.y - r - y0) / hy - 0.5)));
      const int  j1 = std::min(m.ny - 1, int(std::ceil((c.y + r - y0) / hy - 0.5)));
      for (int j = j0; j <= j1; ++j) {
        const double dy = y0 + (j + 0.5) * hy - c.y;
        for (int i = i0; i <= i1; ++i) {
          const double dx  = x0 + (i + 0.5) * hx - c.x;
          const double rho = dx * dx + dy * dy;
          if (rho >= r * r)
            continue;
          const auto   k   = std::size_t(j) * std::size_t(m.nx) + std::size_t(i);
          const double top = c.z + std::sqrt(r * r - rho);
          if (!m.covered[k] || top > m.z[k])
            m.z[k] = top;
          m.covered[k] = 1;
        }
      }
    }
  }
  return m;
}

Roughness roughness(const HeightMap& m) {
  Roughness    out;
  const double n = double(m.z.size());
  if (m.z.empty())
    return out;
  double sum = 0, cov = 0;
  for (std::size_t k = 0; k < m.z.size(); ++k) {
    sum += m.z[k];
    cov += m.covered[k];
  }
  out.mean_height = sum / n;
  double abs = 0, sq = 0;
  for (double z : m.z) {
    abs += std::abs(z - out.mean_height);
    sq += (z - out.mean_height) * (z - out.mean_height);
  }
  out.s_a     = abs / n;
  out.s_q     = std::sqrt(sq / n);
  out.covered = cov / n;
  return out;
}

std::vector<double> height_profile_x(const HeightMap& m) {
  std::vector<double> out(std::size_t(m.nx), 0.0);
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i < m.nx; ++i)
      out[std::size_t(i)] += m.z[std::size_t(j) * std::size_t(m.nx) + std::size_t(i)];
  for (double& z : out)
    z /= m.ny;
  return out;
}

} // namespace pulvis::dem
