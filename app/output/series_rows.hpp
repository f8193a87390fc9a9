#pragma once
/// @file series_rows.hpp
/// @brief The particle engine's columns of series.csv and their values at one time (the coupled
/// substrate adds its own through SubstrateLink), and the temperature statistics they share with
/// the summary.

#include "dem/engine/solver.hpp"

#include <string>
#include <vector>

namespace pulvis::app {

enum class Phase { settle, spread };

struct TemperatureStats {
  double mean = 0, min = 0, max = 0;
};

[[nodiscard]] std::vector<std::string> series_columns(const dem::Solver& s);
[[nodiscard]] std::vector<double>      series_row(const dem::Solver& s, Phase phase);

/// Translational kinetic energy per particle: what "settled" and "static" are judged by. Spin is
/// left out: a sphere resting on a plate may keep spinning about the contact normal (unless the
/// scene uses `contact.twisting: friction`) while the bed does not move.
/// From the solver's totals (dem::Solver::totals, over all ranks).
[[nodiscard]] double kinetic_per_particle(const dem::SolverTotals& t);

} // namespace pulvis::app
