#include "dem/wall_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pulvis::dem {

namespace {
template <class... F> struct Overloaded : F... {
  using F::operator()...;
};
template <class... F> Overloaded(F...) -> Overloaded<F...>;

/// Contact from the closest point q of a solid to a centre c outside it.
int outside_contact(const Vec3& c, const Vec3& q, double r, WallContact* out) {
  const Vec3   d    = c - q;
  const double dist2 = norm2(d);
  if (dist2 >= r * r) return 0;
  const double dist = std::sqrt(dist2);
  *out              = {q, d / dist, r - dist};
  return 1;
}

} // namespace

int contacts(const PlaneGeometry& g, const Vec3& c, double r, WallContact* out) {
  const double s = dot(c - g.point, g.normal);
  if (s >= r) return 0;
  *out = {c - g.normal * s, g.normal, r - s};
  return 1;
}

int contacts(const BoxGeometry& g, const Vec3& c, double r, WallContact* out) {
  const Vec3 q{std::clamp(c.x, g.lower.x, g.upper.x), std::clamp(c.y, g.lower.y, g.upper.y),
               std::clamp(c.z, g.lower.z, g.upper.z)};
  if (!(q == c)) return outside_contact(c, q, r, out);
  // Centre inside the solid: push out through the nearest face.
  double best = INFINITY;
  int    axis = 0, side = 0;
  for (int k = 0; k < 3; ++k) {
    if (c[k] - g.lower[k] < best) best = c[k] - g.lower[k], axis = k, side = -1;
    if (g.upper[k] - c[k] < best) best = g.upper[k] - c[k], axis = k, side = +1;
  }
  Vec3 n, p = c;
  n[axis] = side;
  p[axis] = side > 0 ? g.upper[axis] : g.lower[axis];
  *out    = {p, n, r + best};
  return 1;
}

int contacts(const CylinderGeometry& g, const Vec3& c, double r, WallContact* out) {
  const Vec3   rel   = c - g.base;
  const double s     = dot(rel, g.axis);
  const Vec3   rho   = rel - g.axis * s;
  const double rho_l = norm(rho);
  const bool   in_axial = s >= 0 && s <= g.length, in_radial = rho_l <= g.radius;
  if (!(in_axial && in_radial)) {
    const double sc  = std::clamp(s, 0.0, g.length);
    const Vec3   rc  = in_radial ? rho : rho * (g.radius / rho_l);
    return outside_contact(c, g.base + g.axis * sc + rc, r, out);
  }
  const double d_side = g.radius - rho_l, d_low = s, d_high = g.length - s;
  if (d_side <= d_low && d_side <= d_high && rho_l > 0) {
    const Vec3 n = rho / rho_l;
    *out         = {g.base + g.axis * s + n * g.radius, n, r + d_side};
  } else if (d_low <= d_high) {
    *out = {c - g.axis * s, -g.axis, r + d_low};
  } else {
    *out = {c + g.axis * d_high, g.axis, r + d_high};
  }
  return 1;
}

int contacts(const MeshGeometry& g, const Vec3& c, double r, WallContact* out) {
  return g.contacts(c, r, out, kMaxWallContacts);
}

namespace {
/// Two unit vectors completing `a` to an orthonormal frame.
void frame(const Vec3& a, Vec3& u, Vec3& v) {
  const Vec3 t = std::abs(a.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  u            = normalized(cross(a, t));
  v            = cross(a, u);
}
} // namespace

int wall_contacts(const WallGeometry& g, const Vec3& c, double r, WallContact* out) {
  return std::visit(
      [&](const auto& w) { return contacts(w, c, r, out); }, g);
}

bool multi_contact(const WallGeometry& g) { return std::holds_alternative<MeshGeometry>(g); }

void wall_surface(const WallGeometry& g, std::vector<Vec3>& pts,
                  std::vector<std::array<std::uint32_t, 3>>& tris) {
  pts.clear();
  tris.clear();
  std::visit(
      Overloaded{
          [&](const PlaneGeometry& w) {
            const Vec3 c = w.display_center, u = w.display_u, v = w.display_v;
            pts  = {c - u - v, c + u - v, c + u + v, c - u + v};
            tris = {{0, 1, 2}, {0, 2, 3}};
          },
          [&](const BoxGeometry& w) {
            for (int k = 0; k < 8; ++k)
              pts.push_back({k & 1 ? w.upper.x : w.lower.x, k & 2 ? w.upper.y : w.lower.y,
                             k & 4 ? w.upper.z : w.lower.z});
            tris = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
          },
          [&](const CylinderGeometry& w) {
            constexpr int kSeg = 48;
            Vec3          u, v;
            frame(w.axis, u, v);
            for (int e = 0; e < 2; ++e)
              for (int k = 0; k < kSeg; ++k) {
                const double a = 2 * std::numbers::pi * k / kSeg;
                pts.push_back(w.base + w.axis * (e * w.length) +
                              (u * std::cos(a) + v * std::sin(a)) * w.radius);
              }
            pts.push_back(w.base);
            pts.push_back(w.base + w.axis * w.length);
            const std::uint32_t c0 = 2 * kSeg, c1 = 2 * kSeg + 1;
            for (std::uint32_t k = 0; k < kSeg; ++k) {
              const std::uint32_t k1 = (k + 1) % kSeg;
              tris.push_back({k, k1, kSeg + k});
              tris.push_back({k1, kSeg + k1, kSeg + k});
              tris.push_back({c0, k1, k});
              tris.push_back({c1, kSeg + k, kSeg + k1});
            }
          },
          [&](const MeshGeometry& w) {
            pts  = w.vertices();
            tris = w.triangles();
          },
      },
      g);
}

double wall_reach(const WallGeometry& g, const Vec3& from) {
  std::vector<Vec3>                         pts;
  std::vector<std::array<std::uint32_t, 3>> tris;
  wall_surface(g, pts, tris);
  double reach = 0;
  for (const auto& p : pts) reach = std::max(reach, norm(p - from));
  return reach;
}

} // namespace pulvis::dem
