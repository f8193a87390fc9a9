#include "dem/analysis/anisotropy.hpp"

#include <cmath>

namespace pulvis::dem {

namespace {
using P2 = std::array<double, 2>;

/// The triangle's vertices, the second and third moved to the images nearest the first.
std::array<P2, 3> unwrapped(const std::vector<P2>& xy, const std::array<std::uint32_t, 3>& t,
                            const std::array<double, 2>& period) {
  std::array<P2, 3> p{xy[t[0]], xy[t[1]], xy[t[2]]};
  for (int v = 1; v < 3; ++v)
    for (int d = 0; d < 2; ++d)
      if (period[std::size_t(d)] > 0) {
        const double l = period[std::size_t(d)];
        p[std::size_t(v)][std::size_t(d)] -=
            l * std::round((p[std::size_t(v)][std::size_t(d)] - p[0][std::size_t(d)]) / l);
      }
  return p;
}

double signed_area(const std::array<P2, 3>& p) {
  return 0.5 *
         ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]));
}
} // namespace

TriangleGeometry triangle_geometry(const std::vector<P2>&                           xy,
                                   const std::vector<std::array<std::uint32_t, 3>>& tri,
                                   const std::array<double, 2>&                     period) {
  TriangleGeometry g;
  for (const auto& t : tri) {
    const auto p = unwrapped(xy, t, period);
    g.area.push_back(std::abs(signed_area(p)));
    g.centroid.push_back({(p[0][0] + p[1][0] + p[2][0]) / 3, (p[0][1] + p[1][1] + p[2][1]) / 3});
    g.vertices.push_back(p);
  }
  return g;
}

std::vector<double> q_values(const std::vector<P2>& xy, const std::vector<P2>& field,
                             const std::vector<std::array<std::uint32_t, 3>>& tri,
                             const std::array<double, 2>&                     period) {
  std::vector<double> q(tri.size(), 0.0);
  double              total_area = 0;
  for (std::size_t k = 0; k < tri.size(); ++k) {
    auto       t = tri[k];
    auto       p = unwrapped(xy, t, period);
    const auto a = signed_area(p);
    if (a < 0) { // make it counter-clockwise
      std::swap(t[1], t[2]);
      std::swap(p[1], p[2]);
    }
    total_area += std::abs(a);
    double flux = 0;
    for (int i = 0; i < 3; ++i) {
      const auto& c  = field[t[std::size_t(i)]];
      const auto& p1 = p[std::size_t((i + 1) % 3)];
      const auto& p2 = p[std::size_t((i + 2) % 3)];
      flux += c[0] * (p1[1] - p2[1]) + c[1] * (p2[0] - p1[0]);
    }
    q[k] = 0.5 * flux;
  }
  if (tri.empty() || total_area <= 0)
    return q;
  const double mean_area = total_area / double(tri.size());
  for (double& v : q)
    v /= mean_area;
  return q;
}

Moments moments(const std::vector<double>& v) {
  Moments m;
  m.count = v.size();
  if (v.empty())
    return m;
  for (double x : v)
    m.sum += x;
  m.mean    = m.sum / double(v.size());
  double m2 = 0, m3 = 0;
  for (double x : v) {
    const double d = x - m.mean;
    m2 += d * d;
    m3 += d * d * d;
  }
  m2 /= double(v.size());
  m3 /= double(v.size());
  m.std      = std::sqrt(m2);
  m.skewness = m2 > 0 ? m3 / std::pow(m2, 1.5) : 0.0;
  return m;
}

} // namespace pulvis::dem
