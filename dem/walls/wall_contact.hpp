#pragma once
/// @file wall_contact.hpp
/// @brief One contact of a sphere with a wall, as every wall shape reports it.

#include "base/vec3.hpp"

namespace pulvis::dem {

struct WallContact {
  Vec3   point;       ///< closest wall point, body frame [m]
  Vec3   normal;      ///< unit, from the wall towards the sphere centre
  double overlap = 0; ///< > 0 [m]
};

/// Most contacts one sphere can have with one wall (a mesh with concave creases).
inline constexpr int kMaxWallContacts = 4;

} // namespace pulvis::dem
