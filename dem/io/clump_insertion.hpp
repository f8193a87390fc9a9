#pragma once
/// @file clump_insertion.hpp
/// @brief Filling a region with clumps: random sequential addition of rigid bodies of several
/// templates, by number or bulk volume (of the unions), in random orientations, without overlaps.
///
/// Bodies are drawn first: a template per body by the given number fractions and, with a
/// diameter distribution, a volume-equivalent diameter per body (the template scaled to it; with
/// every template scaled to the same distribution, number and volume fractions agree). They are
/// placed from large to small at uniformly random centres and orientations (uniform on SO(3):
/// a normalised 4-D Gaussian quaternion, Shoemake 1992), each sub-sphere inside the region and
/// clear of every earlier sub-sphere or particle (periodic images included) and of the walls.

#include "dem/clumps/bodies.hpp"
#include "dem/clumps/clump_shape.hpp"
#include "dem/io/insertion.hpp"

#include <optional>
#include <vector>

namespace pulvis::dem {

struct ClumpFill {
  RegionFill                 region;    ///< where, material, count or bulk volume, seed, ...
  std::vector<std::uint16_t> shapes;    ///< indices into the scene's shapes
  std::vector<double>        fractions; ///< number fractions of `shapes` (sum 1)
};

/// Fills the region with bodies (sub-sphere ids from next_id, body ids from next_body). `sizes`
/// gives the volume-equivalent diameters; nullptr keeps each template's own size. Throws
/// InputError when the target cannot be placed.
FillResult fill_region_clumps(ParticleStore& p, BodyStore& bodies, const ClumpFill& spec,
                              const std::vector<ClumpShape>& shapes, const DiameterSampler* sizes,
                              std::uint32_t& next_id, std::uint32_t& next_body,
                              const std::vector<Wall>& walls, const Domain& domain);

/// Writes the bodies as CSV: id, template, centre, orientation quaternion (w, x, y, z, body to
/// world), velocity, angular velocity, scale (the template's lengths times scale) — what
/// read_body_file() reads back into the same bodies.
void write_body_file(const BodyStore& bodies, const std::vector<ClumpShape>& shapes,
                     const std::string& path);

/// Reads bodies written by write_body_file (the templates named by `shape` there must be among
/// `shapes`); adds them with their sub-spheres. Throws InputError with file and line.
std::size_t read_body_file(ParticleStore& p, BodyStore& bodies,
                           const std::vector<ClumpShape>& shapes, const std::string& path,
                           double density, std::uint16_t material, std::uint32_t& next_id,
                           std::uint32_t& next_body, std::vector<int>* lines = nullptr);

/// Checks bodies read from a file (`lines`: each body's line) as check_file_particles() checks
/// spheres: every sub-sphere's centre inside the domain along its non-periodic axes, and no
/// sub-sphere deeper than `max_overlap_fraction` in another body or a wall, measured as the run
/// measures it (size_radii: against the smaller body's volume-equivalent radius; `density`: the
/// bodies' material's).
void check_file_bodies(const ParticleStore& p, const std::vector<int>& lines,
                       const std::string& path, const std::vector<Wall>& walls,
                       const Domain& domain, double max_overlap_fraction, double density);

} // namespace pulvis::dem
