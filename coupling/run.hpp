#pragma once
/// @file run.hpp
/// @brief Running a scene: phases (settle, then spread), output, progress, the final report.
///
/// The loop: settle (walls at rest) until the kinetic energy per particle has fallen below the
/// threshold after the powder started moving, or the settle time limit; then start the wall
/// motions (spreading) and run until t_end, or until the walls have stopped and the powder is
/// static. series.csv gets a row every output interval, ParaView snapshots every vtk interval.
/// A failure mid-run (instability) writes a last row and snapshot, a checkpoint of the particles
/// (checkpoint_particles.csv, readable as a `particles: - file:` entry) and summary.json with the
/// diagnosis, then rethrows.

#include "coupling/scene.hpp"

#include <filesystem>

namespace pulvis::coupling {

struct RunOptions {
  std::filesystem::path out_dir = "out";
  bool                  vtk     = true;
};

/// Runs the scene; returns normally when it ended (t_end or static). Throws RunError on failure
/// after writing what it has.
void run_scene(Scene& scene, const RunOptions& options);

} // namespace pulvis::coupling
