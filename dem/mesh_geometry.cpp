#include "dem/mesh_geometry.hpp"

#include "dem/wall_geometry.hpp"

#include "base/error.hpp"

#include <algorithm>
#include <cmath>

namespace pulvis::dem {

namespace {
/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3   ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3   bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3   cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}
} // namespace

MeshGeometry::MeshGeometry(std::vector<Vec3> vertices,
                           std::vector<std::array<std::uint32_t, 3>> triangles)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
  PULVIS_CHECK(!triangles_.empty(), "a mesh wall needs at least one triangle");
  lower_ = upper_ = vertices_.at(0);
  for (const auto& v : vertices_)
    for (int k = 0; k < 3; ++k) {
      lower_[k] = std::min(lower_[k], v[k]);
      upper_[k] = std::max(upper_[k], v[k]);
    }
  for (const auto& t : triangles_)
    for (auto idx : t)
      PULVIS_CHECK(idx < vertices_.size(), "mesh triangle refers to vertex {} of {}", idx,
                   vertices_.size());
}

int MeshGeometry::contacts(const Vec3& c, double r, WallContact* out, int max_out) const {
  for (int k = 0; k < 3; ++k)
    if (c[k] + r < lower_[k] || c[k] - r > upper_[k]) return 0;
  struct Candidate {
    std::uint32_t tri;
    Vec3          q;
    double        dist2;
  };
  Candidate cand[64];
  int       n_cand = 0;
  for (std::uint32_t t = 0; t < triangles_.size() && n_cand < 64; ++t) {
    const auto& tr = triangles_[t];
    const Vec3& a = vertices_[tr[0]], &b = vertices_[tr[1]], &d = vertices_[tr[2]];
    bool        away = false;
    for (int k = 0; k < 3 && !away; ++k)
      away = c[k] + r < std::min({a[k], b[k], d[k]}) || c[k] - r > std::max({a[k], b[k], d[k]});
    if (away) continue;
    const Vec3   q  = closest_on_triangle(c, a, b, d);
    const double d2 = norm2(c - q);
    if (d2 < r * r) cand[n_cand++] = {t, q, d2};
  }
  const double eps  = 1e-9 * r;
  int          n_out = 0;
  std::sort(cand, cand + n_cand,
            [](const Candidate& x, const Candidate& y) { return x.dist2 < y.dist2; });
  for (int k = 0; k < n_cand && n_out < max_out; ++k) {
    // A contact point is a local minimum of the distance over the mesh only if every triangle
    // containing it has it as its own closest point; a nearer point on such a triangle means
    // this edge/vertex point is the shadow of that triangle's contact.
    bool shadowed = false;
    for (int o = 0; o < n_cand && !shadowed; ++o) {
      if (o == k || cand[o].dist2 >= cand[k].dist2 - eps * eps) continue;
      const auto& tr = triangles_[cand[o].tri];
      const Vec3  on = closest_on_triangle(cand[k].q, vertices_[tr[0]], vertices_[tr[1]],
                                           vertices_[tr[2]]);
      shadowed       = norm2(on - cand[k].q) < eps * eps;
    }
    // The same point reached through several triangles (a shared edge or vertex) counts once.
    for (int o = 0; o < n_out && !shadowed; ++o) shadowed = norm2(out[o].point - cand[k].q) < eps * eps;
    if (shadowed) continue;
    const double dist = std::sqrt(cand[k].dist2);
    Vec3         n;
    if (dist > 0) {
      n = (c - cand[k].q) / dist;
    } else {
      const auto& tr = triangles_[cand[k].tri];
      n = normalized(cross(vertices_[tr[1]] - vertices_[tr[0]], vertices_[tr[2]] - vertices_[tr[0]]));
    }
    out[n_out++] = {cand[k].q, n, r - dist};
  }
  return n_out;
}

} // namespace pulvis::dem
