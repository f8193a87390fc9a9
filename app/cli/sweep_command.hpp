#pragma once
/// @file sweep_command.hpp
/// @brief `pulvis sweep STUDY.yaml`: runs a study's runs (sweep_study.hpp) in parallel, each as
/// its own `pulvis run` process in its own folder, and collects results.csv and plots.
///
/// Layout of the output folder OUT (the study's `out`, or --out):
///   OUT/study.json          the study as expanded: parameters, values, results, runs
///   OUT/runs/r0000/         one run: the run's output, sweep_run.json (its parameters and
///                           `--set` assignments) and log.txt (its messages)
///   OUT/results.csv         a row per run: parameters, repeat, status, wall time, the results,
///                           the diagnosis of a failed run
///   OUT/plots/<value>.png   each result against each swept parameter, the mean over repeats
///                           with error bars of one standard deviation (plot_sweep.py, beside)
///
/// Resuming: a run whose folder holds summary.json and a sweep_run.json with the same
/// assignments is finished and is not run again (a failed one neither: it is reported; remove
/// its folder, or pass --retry-failed, to run it again). A run interrupted before its summary is
/// run again. Under `mpirun -np P` rank r runs the runs r, r + P, ...; rank 0 writes the results.

#include <string>
#include <vector>

namespace pulvis::app {

struct SweepCommand {
  std::string              study;
  std::string              out;              ///< empty: the study's
  std::vector<std::string> overrides;        ///< of the study file (e.g. repeats=1)
  std::string              size;             ///< an entry of the study's `sizes` (empty: the first)
  int                      jobs         = 0; ///< 0: the machine's cores (1 per rank under MPI)
  bool                     dry_run      = false;
  bool                     retry_failed = false;
  std::string              program; ///< the pulvis executable the runs use
};

/// Returns the exit code: 0 when every run finished ok, 1 when some failed (they are listed).
int run_sweep_command(const SweepCommand& c);

} // namespace pulvis::app
