#pragma once
/// @file clump_shape.hpp
/// @brief A template made ready for bodies (in its principal frame, with its union's properties
/// computed once), and the creation of a body from it.

#include "dem/clumps/bodies.hpp"
#include "dem/clumps/clump_template.hpp"

#include <Eigen/Geometry>

#include <string>

namespace pulvis::dem {

struct ClumpShape {
  ClumpTemplate                    spheres; ///< in the principal frame: centroid at 0, axes x, y, z
  UnionProperties                  properties; ///< of `spheres` (centroid 0, axes the unit vectors)
  ShapeDescriptors                 descriptors;
  [[nodiscard]] const std::string& name() const { return spheres.name; }
  /// Volume-equivalent diameter of the template as given [m].
  [[nodiscard]] double equivalent_diameter() const { return properties.equivalent_diameter(); }
};

/// Validates `t` (validate_template), integrates its union and moves it to its principal frame.
[[nodiscard]] ClumpShape make_clump_shape(const ClumpTemplate& t, const UnionIntegration& how = {});

/// What a new body is: its shape scaled by `scale`, where and how it moves.
struct ClumpPlacement {
  double             scale = 1; ///< lengths of the shape times scale
  Vec3               centre;    ///< centre of mass [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Vec3               velocity;         ///< [m/s]
  Vec3               angular_velocity; ///< world frame [rad/s]
};

/// Adds a body and its sub-spheres (ids next_id, next_id + 1, ...; body id `body_id`) of
/// material `mat` and `density`; returns the body's index. Sub-spheres share the body's mass and
/// heat capacity in proportion to r^3 (any positive split is equivalent, see ParticleStore::share).
std::uint32_t add_clump(ParticleStore& p, BodyStore& bodies, const ClumpShape& shape,
                        std::uint16_t shape_index, const ClumpPlacement& where, double density,
                        std::uint16_t mat, std::uint32_t& next_id, std::uint32_t body_id);

} // namespace pulvis::dem
