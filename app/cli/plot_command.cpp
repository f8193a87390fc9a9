/// @file plot_command.cpp
/// @brief The plots of one run (plot_command.hpp).
#include "app/cli/plot_command.hpp"

#include "app/plots/plot_run_script.hpp" // generated from plot_run.py (app/CMakeLists.txt)
#include "app/plots/plot_script.hpp"

#include "base/error.hpp"
#include "base/log.hpp"
#include "base/output_file.hpp"

namespace pulvis::app {

void run_plot_command(const std::filesystem::path& out_dir) {
  if (!std::filesystem::exists(out_dir / "series.csv"))
    throw InputError(
        fmt::format("{}: no series.csv: not the output folder of a run", out_dir.string()));
  const auto plots = out_dir / "plots";
  make_directories(plots);
  if (!run_plot_script(kPlotRunScript, plots / "plot_run.py", out_dir, "the run's plots"))
    throw RunError(fmt::format("the plots of {} were not drawn; {} has the reason",
                               out_dir.string(), (plots / "plot_run.log").string()));
  log_info("plots of {} written to {}", out_dir.string(), plots.string());
}

} // namespace pulvis::app
