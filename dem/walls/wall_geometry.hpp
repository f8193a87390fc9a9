#pragma once
/// @file wall_geometry.hpp
/// @brief Wall shapes in their body frame, and the contacts of a sphere with them.
///
/// A contact is reported as the closest point of the wall to the sphere centre, the unit normal
/// from that point towards the centre, and the overlap r - distance. Primitives are solids: a
/// centre that has entered the solid still gets the normal of the nearest face and an overlap
/// r + depth, so that the wall pushes it out rather than letting it through.

#include "dem/walls/mesh_geometry.hpp"
#include "dem/walls/wall_contact.hpp"

#include "base/vec3.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <variant>
#include <vector>

namespace pulvis::dem {

/// Half-space below the plane through `point` with outward unit `normal`.
struct PlaneGeometry {
  Vec3 point;
  Vec3 normal{0, 0, 1};
  /// Display patch: centre and two half-edge vectors in the plane (output only).
  Vec3 display_center;
  Vec3 display_u, display_v;
};

/// Axis-aligned solid box in the body frame (a blade).
struct BoxGeometry {
  Vec3 lower, upper;
};

/// Solid finite cylinder (a roller): axis from `base` along unit `axis` over `length`.
struct CylinderGeometry {
  Vec3   base;
  Vec3   axis{0, 1, 0};
  double radius = 0;
  double length = 0;
};

using WallGeometry = std::variant<PlaneGeometry, BoxGeometry, CylinderGeometry, MeshGeometry>;

/// Contacts of the sphere (centre c, radius r; body frame) with the wall; returns how many were
/// written to `out` (at most kMaxWallContacts). One overload per shape, so that a loop over
/// particles can be instantiated per shape; wall_contacts() dispatches at run time.
/// (The primitives are defined inline below: they run for every particle and wall every step.)
int contacts(const MeshGeometry& g, const Vec3& c, double r, WallContact* out);
int wall_contacts(const WallGeometry& g, const Vec3& c, double r, WallContact* out);

/// Surface triangulation for output (body frame).
void wall_surface(const WallGeometry& g, std::vector<Vec3>& points,
                  std::vector<std::array<std::uint32_t, 3>>& triangles);

/// Largest distance from `from` to any point of the wall (for wall speed bounds).
[[nodiscard]] double wall_reach(const WallGeometry& g, const Vec3& from);

/// True for shapes that can touch one sphere at several places (meshes).
[[nodiscard]] bool multi_contact(const WallGeometry& g);

/// Contact from the closest point q of a solid to a centre c outside it.
inline int outside_contact(const Vec3& c, const Vec3& q, double r, WallContact* out) {
  const Vec3   d     = c - q;
  const double dist2 = norm2(d);
  if (dist2 >= r * r)
    return 0;
  const double dist = std::sqrt(dist2);
  *out              = {q, d / dist, r - dist};
  return 1;
}

inline int contacts(const PlaneGeometry& g, const Vec3& c, double r, WallContact* out) {
  const double s = dot(c - g.point, g.normal);
  if (s >= r)
    return 0;
  *out = {c - g.normal * s, g.normal, r - s};
  return 1;
}

inline int contacts(const BoxGeometry& g, const Vec3& c, double r, WallContact* out) {
  const Vec3 q{std::clamp(c.x, g.lower.x, g.upper.x), std::clamp(c.y, g.lower.y, g.upper.y),
               std::clamp(c.z, g.lower.z, g.upper.z)};
  if (!(q == c))
    return outside_contact(c, q, r, out);
  // Centre inside the solid: push out through the nearest face.
  double best = INFINITY;
  int    axis = 0, side = 0;
  for (int k = 0; k < 3; ++k) {
    if (c[k] - g.lower[k] < best)
      best = c[k] - g.lower[k], axis = k, side = -1;
    if (g.upper[k] - c[k] < best)
      best = g.upper[k] - c[k], axis = k, side = +1;
  }
  Vec3 n, p = c;
  n[axis] = side;
  p[axis] = side > 0 ? g.upper[axis] : g.lower[axis];
  *out    = {p, n, r + best};
  return 1;
}

inline int contacts(const CylinderGeometry& g, const Vec3& c, double r, WallContact* out) {
  const Vec3   rel      = c - g.base;
  const double s        = dot(rel, g.axis);
  const Vec3   rho      = rel - g.axis * s;
  const double rho_l    = norm(rho);
  const bool   in_axial = s >= 0 && s <= g.length, in_radial = rho_l <= g.radius;
  if (!(in_axial && in_radial)) {
    const double sc = std::clamp(s, 0.0, g.length);
    const Vec3   rc = in_radial ? rho : rho * (g.radius / rho_l);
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

} // namespace pulvis::dem
