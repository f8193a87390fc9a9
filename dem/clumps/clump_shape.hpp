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

/// The smallest mass that a contact on sub-sphere `k` moves, as a fraction of the body's mass M
/// (independent of the body's scale): the time step's mass for clumps.
///
/// An impulse J along the unit vector u at the point p (from the centre of mass) changes the
/// velocity there by J/m_u with 1/m_u = 1/M + (p x u)^T I^-1 (p x u) (rigid body, I the inertia
/// tensor). Along the contact normal n of sub-sphere k (centre c), p x n = c x n whatever the
/// contact point, and the largest value over n is the largest eigenvalue of [c]x^T I^-1 [c]x:
///     1/m_n = 1/M + lambda_max([c]x^T I^-1 [c]x).
/// Along any direction at any point p = c + r v of its surface (tangential springs, friction),
///     1/m_any = 1/M + max_v lambda_max([p]x^T I^-1 [p]x),
/// the maximum taken over 2000 directions v. For a sphere m_n = M and m_any = 2/7 M exactly; the
/// steps per contact of time_step.hpp are set for spheres, whose tangential modes they cover, so
/// the returned fraction is
///     min(m_n, 7/2 m_any) / M,
/// which is 1 for a one-sphere clump and never exceeds the normal mass.
[[nodiscard]] double contact_mass_fraction(const ClumpShape& shape, std::size_t k);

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
