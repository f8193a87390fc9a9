#pragma once
/// @file plot_command.hpp
/// @brief `pulvis plot OUTDIR`: report-ready PNGs of one run (matplotlib from Debian), from its
/// series.csv and summary.json: temperatures, heat routes, mechanical energy, wall forces, the
/// packing profile. The script (app/plots/plot_run.py, embedded) is written into OUTDIR/plots/.

#include <filesystem>

namespace pulvis::app {

/// Throws InputError if `out_dir` holds no series.csv, RunError if the plots cannot be drawn.
void run_plot_command(const std::filesystem::path& out_dir);

} // namespace pulvis::app
