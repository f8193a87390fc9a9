#pragma once
/// @file wall_geometry.hpp
/// @brief Wall shapes in their body frame, and the contacts of a sphere with them.
///
/// A contact is reported as the closest point of the wall to the sphere centre, the unit normal
/// from that point towards the centre, and the overlap r - distance. Primitives are solids: a
/// centre that has entered the solid still gets the normal of the nearest face and an overlap
/// r + depth, so that the wall pushes it out rather than letting it through.

#include "dem/mesh_geometry.hpp"

#include "base/vec3.hpp"

#include <array>
#include <cstdint>
#include <variant>
#include <vector>

namespace pulvis::dem {

struct WallContact {
  Vec3   point;       ///< closest wall point, body frame [m]
  Vec3   normal;      ///< unit, from the wall towards the sphere centre
  double overlap = 0; ///< > 0 [m]
};

/// Half-space below the plane through `point` with outward unit `normal`.
struct PlaneGeometry {
  Vec3   point;
  Vec3   normal{0, 0, 1};
  /// Display patch: centre and two half-edge vectors in the plane (output only).
  Vec3   display_center;
  Vec3   display_u, display_v;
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

/// Most contacts one sphere can have with one wall (a mesh with concave creases).
inline constexpr int kMaxWallContacts = 4;

/// Contacts of the sphere (centre c, radius r; body frame) with the wall; returns how many were
/// written to `out` (at most kMaxWallContacts). One overload per shape, so that a loop over
/// particles can be instantiated per shape; wall_contacts() dispatches at run time.
int contacts(const PlaneGeometry& g, const Vec3& c, double r, WallContact* out);
int contacts(const BoxGeometry& g, const Vec3& c, double r, WallContact* out);
int contacts(const CylinderGeometry& g, const Vec3& c, double r, WallContact* out);
int contacts(const MeshGeometry& g, const Vec3& c, double r, WallContact* out);
int wall_contacts(const WallGeometry& g, const Vec3& c, double r, WallContact* out);

/// Surface triangulation for output (body frame).
void wall_surface(const WallGeometry& g, std::vector<Vec3>& points,
                  std::vector<std::array<std::uint32_t, 3>>& triangles);

/// Largest distance from `from` to any point of the wall (for wall speed bounds).
[[nodiscard]] double wall_reach(const WallGeometry& g, const Vec3& from);

/// True for shapes that can touch one sphere at several places (meshes).
[[nodiscard]] bool multi_contact(const WallGeometry& g);

} // namespace pulvis::dem
