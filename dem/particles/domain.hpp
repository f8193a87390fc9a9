#pragma once
/// @file domain.hpp
/// @brief The simulation box: bounds, and which directions are periodic.
///
/// Periodic directions wrap particles back into [lower, upper) and see each other through ghost
/// images (NeighborList). In a non-periodic direction a particle that leaves the box is removed
/// from the run (and counted): the box is where the physics is resolved.

#include "base/vec3.hpp"

#include <array>
#include <cmath>

namespace pulvis::dem {

struct Domain {
  Vec3                lower;
  Vec3                upper;
  std::array<bool, 3> periodic{false, false, false};

  [[nodiscard]] Vec3 length() const { return upper - lower; }
  [[nodiscard]] bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }

  /// Maps a position into the box along periodic directions.
  [[nodiscard]] Vec3 wrap(Vec3 p) const {
    for (int d = 0; d < 3; ++d)
      if (periodic[d]) {
        const double l = upper[d] - lower[d];
        p[d] -= l * std::floor((p[d] - lower[d]) / l);
        if (p[d] >= upper[d])
          p[d] = lower[d]; // round-off at the upper face
      }
    return p;
  }
  /// True if p lies inside the box in every non-periodic direction.
  [[nodiscard]] bool contains(const Vec3& p) const {
    for (int d = 0; d < 3; ++d)
      if (!periodic[d] && (p[d] < lower[d] || p[d] > upper[d]))
        return false;
    return true;
  }
};

} // namespace pulvis::dem
