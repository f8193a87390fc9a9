#pragma once
/// @file placement.hpp
/// @brief Overlap tests for random sequential insertion: the spheres placed so far (periodic
/// images included) and the walls. Shared by the sphere and the clump fills (insertion.hpp,
/// clump_insertion.hpp).

#include "dem/particles/domain.hpp"
#include "dem/particles/particles.hpp"
#include "dem/walls/wall.hpp"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace pulvis::dem {

class Placement {
public:
  /// `d_max`: the largest diameter that will be tested or added.
  Placement(const ParticleStore& p, const std::vector<Wall>& walls, const Domain& domain,
            double d_max);
  /// True if a sphere (x, r) overlaps an indexed particle (or its periodic image) or a wall.
  [[nodiscard]] bool overlaps(const Vec3& x, double r) const;
  /// Indexes particle i of the store (after it was added).
  void add(std::uint32_t i);

  /// The deepest overlap of a sphere (x, r) with the indexed particles and the walls, as a
  /// fraction of the smaller radius (a centre inside a solid wall counts more than 1); the
  /// sub-spheres of body `skip_body` (the sphere's own) are left out. With clumps, as the run
  /// measures depths (size_radii): against the smaller of `own_size` (the sphere's body's) and
  /// `size` of the other, at most r + r_other; against `own_size` for walls.
  struct Clash {
    double      fraction = 0;
    long        particle = -1; ///< the other particle's index, or -1 for a wall
    std::size_t wall     = 0;  ///< the wall's index when particle is -1
  };
  [[nodiscard]] Clash deepest(const Vec3& x, double r,
                              std::uint32_t skip_body = ParticleStore::kFree, double own_size = 0,
                              const double* size = nullptr) const;

private:
  [[nodiscard]] long          coord(double v) const;
  [[nodiscard]] std::uint64_t key(long x, long y, long z) const;
  int                         images(const Vec3& x, double r, Vec3* out) const;
  /// Calls f(other, overlap) for each overlap (other: particle index, or -1 - wall index) until
  /// f returns true; returns whether it did.
  template <class Visit>
  bool visit(const Vec3& x, double r, std::uint32_t skip_body, Visit&& f) const;

  const ParticleStore&                                          p_;
  const std::vector<Wall>&                                      walls_;
  Domain                                                        domain_;
  double                                                        d_max_, inv_h_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

} // namespace pulvis::dem
