#pragma once
/// @file scene.hpp
/// @brief The DEM part of a scene file: what it says, validated, and what it implies.
///
/// Reads the sections domain, gravity, materials, contact, time, neighbor, particles, walls,
/// phases and output (documented key by key in docs/scene-format.md). Every key is validated
/// when read; errors name file, line, key, value and what is allowed (InputError, exit code 2).

#include "dem/clumps/clump_shape.hpp"
#include "dem/engine/solver.hpp"
#include "dem/io/insertion.hpp"

#include "base/scene_node.hpp"

#include <optional>
#include <string>
#include <vector>

namespace pulvis::dem {

/// What the time step is and where it comes from.
struct TimeStepReport {
  double rayleigh           = 0; ///< Rayleigh time of the smallest particle [s] (0 for linear)
  double contact_time       = 0; ///< shortest contact duration at the closing speeds [s]
  double max_speed          = 0; ///< largest expected particle speed [m/s]
  double pair_closing_speed = 0; ///< two particles head-on: 2 max_speed [m/s]
  double wall_closing_speed = 0; ///< a particle and the fastest wall: max_speed + v_wall [m/s]
  double chosen             = 0; ///< the step used [s]
  double bound              = 0; ///< largest step accepted [s]
  bool   automatic          = true;
  double smallest_diameter  = 0; ///< [m]
  /// Number-weighted median diameter [m] (clumps: of the volume-equivalent sphere), estimated
  /// from the size distributions before insertion.
  double median_diameter  = 0;
  double largest_diameter = 0; ///< [m]
  /// Smallest and largest particle diameter [m] as the median counts them (clumps: bodies'
  /// volume-equivalent diameters, where smallest/largest_diameter are the sub-spheres'): the
  /// Bond numbers' sizes.
  double smallest_particle_diameter = 0;
  double largest_particle_diameter  = 0;
};

/// When the settle phase ends and when the run counts as static.
struct Phases {
  double settle_max_time  = 0;     ///< [s]; 0: no settle phase, motion starts at t = 0
  double settle_ke        = 1e-15; ///< kinetic energy per particle that ends settling [J]
  bool   stop_when_static = true;
  double static_ke        = 1e-15; ///< kinetic energy per particle that counts as static [J]
};

struct OutputSettings {
  double interval     = 1e-3; ///< series.csv rows [s of simulated time]
  double vtk_interval = 1e-2; ///< ParaView snapshots [s]; 0 disables them
  /// checkpoint.h5 [s of simulated time]; 0: only when a run is interrupted
  double checkpoint_interval = 0;
};

/// One insertion as the scene describes it (for `pulvis check` and reports).
struct InsertionReport {
  std::string name;
  std::string material;
  double      estimated_count  = 0; ///< spheres (clumps: sub-spheres)
  double      estimated_bodies = 0; ///< clumps (0 for spheres)
  double      volume           = 0; ///< target or actual bulk particle volume [m^3]
  FillResult  result;               ///< after insertion
};

/// Thermal time scales of the smallest particle (scene with heat), next to the mechanical step.
struct ThermalTimes {
  double contact =
      0; ///< C / (6 H) with H at the Hertz contact radius of an impact at max_speed [s]
  double wall       = 0; ///< C / H of one such contact with the most conductive heated wall [s]
  double convection = 0; ///< C / (h A) [s]
  double radiation  = 0; ///< C / (4 eps sigma A T^3) [s]
  [[nodiscard]] double shortest() const;
};

struct DemScene {
  std::string                  title;
  SolverSettings               settings;
  ParticleStore                particles;
  BodyStore                    bodies; ///< clumps (their sub-spheres are among `particles`)
  std::vector<ClumpShape>      shapes; ///< the scene's templates, in its order
  std::vector<Wall>            walls;
  double                       t_end = 0;
  Phases                       phases;
  OutputSettings               output;
  TimeStepReport               time_step;
  std::vector<InsertionReport> insertions;
  double                       estimated_particles = 0; ///< spheres and sub-spheres
  double                       estimated_bodies    = 0; ///< clumps
  ThermalTimes                 thermal_times;
  bool                         inserted = false;
};

/// One `particles` entry, validated: a particle file (its particles, read) or a region fill (with
/// its size distribution), and the particles' initial temperature (a scene with heat).
struct ParticleSource {
  std::uint16_t                  material    = 0;
  double                         temperature = 0; ///< [K]
  std::optional<ParticleStore>   file_particles;  ///< a file entry
  RegionFill                     fill;            ///< a region entry
  std::optional<DiameterSampler> sizes;           ///< a region entry (clumps: optional)
  /// Clumps: the templates and their number fractions (empty: spheres), and for a file entry
  /// the bodies to read (write_body_file's format).
  std::vector<std::uint16_t> shapes;
  std::vector<double>        fractions;
  std::string                body_file;
  [[nodiscard]] bool         clumps() const { return !shapes.empty(); }
};

/// The DEM sections of a scene as read and validated, nothing inserted: `scene` complete but for
/// its particles (settings, walls, time step, phases, output, insertion estimates), and the
/// particle sources in the order of the scene file.
struct DemSceneDescription {
  DemScene                    scene;
  std::vector<ParticleSource> sources;
};

/// Step 1: reads and validates the DEM sections of `root` (every key, with file and line in the
/// errors). Counts are estimated from the size distributions. Does not call root.finish(): the
/// caller reads the other sections first.
[[nodiscard]] DemSceneDescription parse_dem_scene(const SceneNode& root);

/// Step 2: the scene with its particles, inserted from the sources in order (ids follow the
/// order; region fills are seeded, so the same description gives the same particles).
[[nodiscard]] DemScene build_dem_scene(DemSceneDescription description);

/// Both steps; with `insert` false only the first (for `pulvis check`).
[[nodiscard]] DemScene read_dem_scene(const SceneNode& root, bool insert);

/// Estimated memory of a run [bytes] for n particles.
[[nodiscard]] double estimate_memory(const DemScene& scene, double n);

} // namespace pulvis::dem
