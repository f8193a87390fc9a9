#pragma once
/// @file run.hpp
/// @brief Running a scene: phases (settle, then spread), output, progress, the final report.
///
/// The loop: settle (walls at rest) until the kinetic energy per particle has fallen below the
/// threshold after the powder started moving, or the settle time limit; then start the wall
/// motions (spreading) and run until t_end, or until the walls have stopped and the powder is
/// static. series.csv gets a row every output interval, ParaView snapshots every vtk interval,
/// both between the substrate's exchange windows (where particles and substrate are at the same
/// time). A failure mid-run (instability) writes a last row and snapshot, a checkpoint of the
/// particles (checkpoint_particles.csv, readable as a `particles: - file:` entry) and
/// summary.json with the diagnosis, then throws RunError. SIGINT or SIGTERM (interrupt.hpp)
/// stops it at the next check between steps with the same output, status `interrupted`, and
/// throws Interrupted. Whatever an earlier run left in the output folder (a checkpoint, a
/// summary) is removed first.

#include "app/build/layer_build.hpp"
#include "app/output/series.hpp"
#include "app/output/series_rows.hpp"
#include "app/output/summary.hpp"
#include "app/scene/scene.hpp"
#include "app/substrate/substrate_link.hpp"
#include "dem/engine/solver.hpp"
#include "dem/io/paraview_view.hpp"
#include "dem/io/vtk_output.hpp"

#include "base/log.hpp"

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

namespace pulvis::app {

struct RunOptions {
  std::filesystem::path out_dir = "out";
  bool                  vtk     = true;
  /// A checkpoint to continue from (empty: start at t = 0); see Run::resume.
  std::filesystem::path restart;
  /// Continue from `restart` although the scene differs from the checkpoint's in more than a
  /// continuation may change (kContinuationKeys): the differences are listed as warnings.
  bool allow_changes = false;
};

/// Name of a run's checkpoint in its output folder.
inline constexpr const char* kCheckpointFile = "checkpoint.h5";

/// One run of a scene with particles (and, coupled, a substrate).
class Run {
public:
  /// Set-up: the solver from the scene (its particles and walls move into it), the substrate
  /// link, series.csv and the ParaView series.
  Run(Scene& scene, RunOptions options);
  Run(const Run&)            = delete;
  Run& operator=(const Run&) = delete;

  /// Runs to the end (t_end, or static); throws RunError after writing what it has.
  void execute();

private:
  /// One DEM step, inside the substrate's exchange window (opened and closed here).
  void step();
  /// Settle -> spread, and the static stop; true when the run is over.
  [[nodiscard]] bool watch_phases();
  /// Rows and snapshots that are due (only between windows).
  void output_due();
  void write_row();
  void snapshot();
  void close_window();
  /// The report at the end (or at the failure): summary.json, and the particles' file.
  void report(const std::string& particle_file);
  /// True once SIGINT or SIGTERM reached any rank; then closes the window and writes the
  /// last row and snapshot.
  [[nodiscard]] bool interrupted();
  /// The summary of a run that ends early (status "failed" or "interrupted") and its
  /// checkpoint; never throws, so the first cause stays the one reported.
  void                      stop_with(const std::string& status, const std::string& diagnosis);
  [[nodiscard]] std::string checkpoint_path() const;
  /// "to continue: pulvis run ... --restart ..." once a checkpoint was written, else empty;
  /// after a failure it says that the scene must change first.
  [[nodiscard]] std::string restart_hint(bool failed) const;
  /// Tells the progress line when the run should end, spreading from `spread_start` on.
  void expect_end(double spread_start);
  /// Writes a checkpoint when one is due (between windows, every output.checkpoint_interval).
  void checkpoint_due();
  /// The whole state (run_checkpoint.cpp): the solver's, the substrate's and the exchange's, and
  /// the run's own (phase, output schedule, series rows and ParaView frames written, record), to
  /// out_dir/checkpoint.h5 via a temporary file. Collective; rank 0 writes.
  void write_checkpoint();
  /// Continues from a checkpoint: the state as it was, series.csv cut to the rows written
  /// before it and the ParaView series to its frames. Refuses (InputError) a file that is not a
  /// checkpoint, of another format version, or of another scene.
  void resume(const std::filesystem::path& file);
  /// A run continued into another folder than its checkpoint's: copies the output so far
  /// (series.csv, the ParaView series) from `from`, so that the new folder holds the whole run.
  void adopt_output(const std::filesystem::path& from);

  /// Every rank's particles and bodies on the writing rank (collective under a decomposition);
  /// the solver's own otherwise.
  struct OutputState {
    const dem::ParticleStore& particles;
    const dem::BodyStore&     bodies;
  };
  OutputState output_state();

  Scene&                                scene_;
  const dem::DemScene&                  ds_;
  RunOptions                            options_;
  std::chrono::steady_clock::time_point started_;
  dem::Solver                           solver_;
  std::unique_ptr<SubstrateLink>        substrate_;
  bool                                  writer_ = true; // this process writes the files
  std::vector<std::string>              columns_; ///< of series.csv: the solver's, the substrate's
  std::optional<SeriesWriter>           series_;
  bool                                  vtk_ = false;
  std::optional<dem::VtkSeries>         vtk_particles_;
  std::vector<dem::VtkSeries>           vtk_walls_;
  dem::ParaviewView                     paraview_; ///< what open_in_paraview.pvsm/.py show
  Progress                              progress_;
  RunRecord                             record_;
  RunRecord::WallTimes                  times_;    // this rank's, filled as the run goes
  dem::Solver::Gathered                 gathered_; // output_state() under a decomposition
  std::optional<LayerBuild>             build_;    // a build of many layers

  Phase  phase_           = Phase::spread;
  bool   moved_           = false; // the powder started moving while settling
  bool   moved_spreading_ = false; // ... above the static threshold while spreading
  double motion_end_      = 0;     // when the last wall motion ends [s of motion time]
  long   check_every_     = 1;     // steps between phase checks and progress updates
  long   steps_run_       = 0;
  double next_row_ = 0, next_vtk_ = 0, next_checkpoint_ = 0;
  double wall_time_before_ = 0;  // of the runs before a restart [s]
  double last_checkpoint_  = -1; // time of the last checkpoint written [s]; -1: none
  bool   window_open_      = false;
  int    signal_           = 0; // SIGINT or SIGTERM that stopped the run
};

/// Runs the scene: a substrate alone, or Run(scene, options).execute().
void run_scene(Scene& scene, const RunOptions& options);
/// Under mpirun with several ranks: spreads the scene's particles over the ranks (slabs along x,
/// dem/parallel/halo.hpp).
void choose_decomposition(Scene& scene);

} // namespace pulvis::app
