#include "dem/analysis/tessellation.hpp"

#include "base/error.hpp"

#include <voro++/voro++.hh>

#include <algorithm>
#include <cmath>
#include <set>

namespace pulvis::dem {

namespace {
/// Blocks of voro++'s grid: about five points per block.
std::array<int, 3> blocks(std::size_t n, const Vec3& l, bool planar) {
  const double per   = planar ? std::sqrt(double(n) / 5.0 / (l.x * l.y))
                              : std::cbrt(double(n) / 5.0 / (l.x * l.y * l.z));
  auto         count = [&](double len) { return std::clamp(int(len * per), 1, 1000); };
  return {count(l.x), count(l.y), planar ? 1 : count(l.z)};
}
} // namespace

LocalPacking local_packing(const Grains& g, const Vec3& lower, const Vec3& upper,
                           const std::array<bool, 3>& periodic) {
  LocalPacking out;
  out.density.assign(g.n_grains(), 0.0);
  out.interior.assign(g.n_grains(), 0);
  const Vec3 l = upper - lower;
  // A grain counts when all its spheres are in the box (along non-periodic axes).
  std::vector<char> inside(g.n_grains(), 1);
  for (std::size_t s = 0; s < g.n_spheres(); ++s)
    for (int d = 0; d < 3; ++d)
      if (!periodic[std::size_t(d)] && (g.x[s][d] < lower[d] || g.x[s][d] >= upper[d]))
        inside[g.grain[s]] = 0;
  std::size_t n = 0;
  for (std::size_t s = 0; s < g.n_spheres(); ++s)
    n += inside[g.grain[s]];
  if (n == 0)
    return out;
  const auto           nb = blocks(n, l, false);
  voro::container_poly con(lower.x, upper.x, lower.y, upper.y, lower.z, upper.z, nb[0], nb[1],
                           nb[2], periodic[0], periodic[1], periodic[2], 8);
  for (std::size_t s = 0; s < g.n_spheres(); ++s)
    if (inside[g.grain[s]])
      con.put(int(s), g.x[s].x, g.x[s].y, g.x[s].z, g.r[s]);

  std::vector<double>        cells(g.n_grains(), 0.0);
  std::vector<char>          wall(g.n_grains(), 0), missing(g.n_grains(), 0);
  std::vector<char>          done(g.n_spheres(), 0);
  std::vector<int>           nbrs;
  voro::voronoicell_neighbor c;
  voro::c_loop_all           loop(con);
  if (loop.start())
    do {
      const auto s = std::size_t(loop.pid());
      if (!con.compute_cell(c, loop))
        continue;
      done[s] = 1;
      cells[g.grain[s]] += c.volume();
      c.neighbors(nbrs);
      for (int k : nbrs)
        if (k == -1 || k == -2) // the box's x faces: the window's ends
          wall[g.grain[s]] = 1;
    } while (loop.inc());
  for (std::size_t s = 0; s < g.n_spheres(); ++s)
    if (inside[g.grain[s]] && !done[s])
      missing[g.grain[s]] = 1;
  for (std::size_t k = 0; k < g.n_grains(); ++k)
    if (inside[k] && !missing[k] && cells[k] > 0) {
      out.density[k]  = g.volume[k] / cells[k];
      out.interior[k] = !wall[k];
    }
  return out;
}

PlanarTessellation planar_tessellation(const std::vector<std::array<double, 2>>& xy,
                                       const std::vector<double>& radius, double x0, double x1,
                                       double y0, double y1, bool periodic_x, bool periodic_y) {
  PULVIS_ASSERT(xy.size() == radius.size());
  const std::size_t  n = xy.size();
  PlanarTessellation out;
  out.offset.assign(n, {0.0, 0.0});
  out.area.assign(n, 0.0);
  out.boundary.assign(n, 0);
  if (n < 3)
    return out;
  // A thin prism: its height only scales the volumes, so take it of the rectangle's size to keep
  // voro++'s tolerances (relative to the cell sizes) meaningful.
  const double         half = 0.5 * std::max(x1 - x0, y1 - y0);
  const Vec3           l{x1 - x0, y1 - y0, 2 * half};
  const auto           nb = blocks(n, l, true);
  voro::container_poly con(x0, x1, y0, y1, -half, half, nb[0], nb[1], 1, periodic_x, periodic_y,
                           false, 8);
  for (std::size_t i = 0; i < n; ++i) {
    PULVIS_ASSERT(periodic_x || (xy[i][0] >= x0 && xy[i][0] <= x1));
    PULVIS_ASSERT(periodic_y || (xy[i][1] >= y0 && xy[i][1] <= y1));
    con.put(int(i), xy[i][0], xy[i][1], 0.0, radius[i]);
  }

  std::vector<std::vector<int>> ring(n); // the neighbours across each edge, in angular order
  std::vector<int>              nbrs;
  std::vector<double>           normals;
  voro::voronoicell_neighbor    c;
  voro::c_loop_all              loop(con);
  if (loop.start())
    do {
      const auto i = std::size_t(loop.pid());
      if (!con.compute_cell(c, loop))
        continue;
      out.area[i] = c.volume() / (2 * half);
      double cx = 0, cy = 0, cz = 0;
      c.centroid(cx, cy, cz); // relative to the point
      out.offset[i] = {cx, cy};
      c.neighbors(nbrs);
      c.normals(normals);
      std::vector<std::pair<double, int>> edges;
      for (std::size_t f = 0; f < nbrs.size(); ++f) {
        const double nx = normals[3 * f], ny = normals[3 * f + 1], nz = normals[3 * f + 2];
        if (std::abs(nz) > 0.5) // the prism's top or bottom
          continue;
        if (nbrs[f] < 0)
          out.boundary[i] = 1;
        edges.emplace_back(std::atan2(ny, nx), nbrs[f]);
      }
      std::sort(edges.begin(), edges.end());
      for (const auto& e : edges)
        ring[i].push_back(e.second);
    } while (loop.inc());

  std::set<std::array<std::uint32_t, 3>> seen;
  auto                                   usable = [&](int k) {
    return k >= 0 && out.area[std::size_t(k)] > 0 && !out.boundary[std::size_t(k)];
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!usable(int(i)))
      continue;
    const auto& r = ring[i];
    for (std::size_t e = 0; e < r.size(); ++e) {
      const int j = r[e], k = r[(e + 1) % r.size()];
      if (!usable(j) || !usable(k) || j == k || j == int(i) || k == int(i))
        continue;
      // Counter-clockwise: the edges are in increasing angle, so i, j, k turn left.
      std::array<std::uint32_t, 3> t{std::uint32_t(i), std::uint32_t(j), std::uint32_t(k)};
      std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
      if (seen.insert(t).second)
        out.triangles.push_back(t);
    }
  }
  return out;
}

} // namespace pulvis::dem
