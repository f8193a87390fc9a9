#pragma once
/// @file grains.hpp
/// @brief What the layer analysis sees: spheres grouped into grains.
///
/// A free sphere is a grain; a clump's sub-spheres are one grain whose solid volume is its
/// union's (not the sum of its overlapping spheres). Positions are wrapped into the domain along
/// periodic axes; `period` holds those axes' lengths (0 for a non-periodic axis), and every
/// analysis counts the periodic images of a sphere that reaches across a periodic face.

#include "dem/clumps/bodies.hpp"
#include "dem/clumps/clump_shape.hpp"
#include "dem/particles/domain.hpp"
#include "dem/particles/particles.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace pulvis::dem {

struct Grains {
  // Per sphere.
  std::vector<Vec3>          x;             ///< centre [m]
  std::vector<double>        r;             ///< radius [m]
  std::vector<std::uint32_t> grain;         ///< the grain it belongs to
  std::vector<double>        volume_factor; ///< V_grain / sum of its grain's sphere volumes
  // Per grain.
  std::vector<Vec3>          centre; ///< centre of mass [m]
  std::vector<double>        volume; ///< solid volume [m^3]
  std::vector<std::uint32_t> id; ///< the particle's id (a free sphere) or the body's id (a clump)
  std::array<double, 3>      period{0, 0, 0}; ///< [m]; 0 on a non-periodic axis

  [[nodiscard]] std::size_t n_spheres() const { return x.size(); }
  [[nodiscard]] std::size_t n_grains() const { return centre.size(); }
  /// Radius of the sphere of grain g's volume [m].
  [[nodiscard]] double equivalent_radius(std::size_t g) const;
  /// Smallest sphere diameter [m] (sub-spheres included), 0 when empty.
  [[nodiscard]] double smallest_diameter() const;

  /// Appends a free sphere as its own grain.
  void add_sphere(const Vec3& c, double radius, std::uint32_t pid);
  /// Appends a grain of several spheres with its solid volume and centre of mass.
  void add_grain(const std::vector<Vec3>& c, const std::vector<double>& radius, double grain_volume,
                 const Vec3& com, std::uint32_t bid);
};

/// The owned particles of a run: free spheres, and each body with the union volume of its
/// template (shapes[bodies.shape[b]], scaled by bodies.scale[b]).
[[nodiscard]] Grains grains_of(const ParticleStore& p, const BodyStore& bodies,
                               const std::vector<ClumpShape>& shapes,
                               const std::array<double, 3>&   period);

/// The lengths of the domain's periodic axes (0 for a non-periodic one), as Grains::period.
[[nodiscard]] std::array<double, 3> periods(const Domain& domain);

/// Offsets of the periodic images of a sphere at c with reach `reach` that can touch the slab
/// [lo, hi] along each periodic axis (always including the sphere itself, offset 0).
[[nodiscard]] std::vector<Vec3> image_offsets(const Grains& g, const Vec3& c, double reach,
                                              const Vec3& lo, const Vec3& hi);

} // namespace pulvis::dem
