#pragma once
/// @file analyze_command.hpp
/// @brief `pulvis analyze OUTDIR`: the layer analysis of a finished run's saved state.
///
/// Reads OUTDIR/summary.json for the scene and the `--set` assignments the run used (or the scene
/// given with --scene), applies further `--set` assignments (for example another analysis box),
/// reads the final state (final_particles.csv, final_bodies.csv with clumps), runs the scene's
/// `analysis` (app/analysis/layer_analysis.hpp) and writes its result into summary.json's
/// "analysis" (and "packing") with the files below OUTDIR/analysis/.

#include <string>
#include <vector>

namespace pulvis::app {

struct AnalyzeCommand {
  std::string              out_dir;
  std::string              scene; ///< empty: summary.json's
  std::vector<std::string> overrides;
};

/// Throws InputError (exit 2) for a folder without a finished run or a scene without `analysis`.
void run_analyze_command(const AnalyzeCommand& c);

} // namespace pulvis::app
