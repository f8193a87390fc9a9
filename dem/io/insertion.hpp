#pragma once
/// @file insertion.hpp
/// @brief Creating the initial particles: filling a region without overlaps, or reading a file.
///
/// Region fill is random sequential addition: diameters are drawn first until the target count or
/// bulk particle volume (sum of sphere volumes, e.g. 0.7 mm^3) is reached, sorted from large to
/// small, and each is placed at uniformly random positions inside the region (the whole sphere
/// inside) until it overlaps neither an earlier particle (periodic images included) nor a wall.
/// Random sequential addition of spheres jams near a solid fraction of 0.38; a request that
/// cannot be placed stops with the fraction reached and the region size it would need.

#include "dem/particles/domain.hpp"
#include "dem/particles/particles.hpp"
#include "dem/particles/size_distribution.hpp"
#include "dem/walls/wall.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace pulvis::dem {

struct RegionFill {
  std::string   name;         ///< for messages
  Vec3          lower, upper; ///< region [m]
  std::uint16_t material    = 0;
  double        density     = 0;  ///< [kg/m^3]
  long          count       = -1; ///< target number, or
  double        bulk_volume = -1; ///< target sum of particle volumes [m^3]
  Vec3          velocity;         ///< initial velocity [m/s]
  std::uint64_t seed     = 1;
  int           attempts = 5000; ///< random tries per particle
};

struct FillResult {
  std::size_t placed         = 0;
  double      volume         = 0; ///< sum of particle volumes [m^3]
  double      solid_fraction = 0; ///< volume / region volume
};

/// Fills the region; particles get ids next_id, next_id + 1, ... Throws InputError when the
/// target cannot be placed.
FillResult fill_region(ParticleStore& p, const RegionFill& spec, const DiameterSampler& sizes,
                       std::uint32_t& next_id, const std::vector<Wall>& walls,
                       const Domain& domain);

/// Reads particles from CSV: a header naming columns x,y,z,r (or d for diameter) and optionally
/// vx,vy,vz, wx,wy,wz (spin), T (temperature [K], into p.temperature, one per particle read) and
/// id and body, in SI units (id is not used; body, see below). Throws
/// InputError with file and line on a malformed row (base/csv_table.hpp: each row has the
/// header's fields, every field one finite number). With `skip_clump_members`, rows whose `body`
/// column is >= 0 (clumps' sub-spheres, which a bodies file restores) are left out, and a file
/// of only such rows is no error. `lines`, if given, receives each added particle's line.
std::size_t read_particle_file(ParticleStore& p, const std::string& path, std::uint16_t material,
                               double density, std::uint32_t& next_id,
                               bool skip_clump_members = false, std::vector<int>* lines = nullptr);

/// Checks particles read from a file (`lines`: each one's line) before a run uses them: every
/// centre inside the domain along its non-periodic axes (periodic ones are wrapped in place), and
/// no contact with another particle of the file or a wall deeper than `max_overlap_fraction` of
/// the smaller radius, which would stop the run at its first step. Throws InputError naming the
/// file, the line and what it collides with.
void check_file_particles(ParticleStore& p, const std::vector<int>& lines, const std::string& path,
                          const std::vector<Wall>& walls, const Domain& domain,
                          double max_overlap_fraction);

/// Writes owned particles as CSV with the columns read_particle_file() accepts: id, position,
/// radius, velocity, spin, with heat the temperature T, with clumps `body` (the index of the
/// sphere's body in the bodies file, -1 for a free sphere).
void write_particle_file(const ParticleStore& p, const std::string& path);

} // namespace pulvis::dem
