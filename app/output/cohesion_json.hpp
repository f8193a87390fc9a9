#pragma once
/// @file cohesion_json.hpp
/// @brief The scene's cohesion as JSON, for `pulvis check` and summary.json: the Bond number of
/// every particle material at the smallest, median and largest particle (definition included),
/// the largest attraction of each like pair, and how far beyond contact the law reaches.

#include "dem/contact/pair_params.hpp"
#include "dem/engine/solver.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace pulvis::app {

struct CohesionSizes {
  double smallest = 0, median = 0, largest = 0; ///< diameters [m]
};

/// null when the scene has no cohesion. `particle_material`: flags of the particles' materials.
[[nodiscard]] nlohmann::ordered_json cohesion_json(const dem::SolverSettings& settings,
                                                   const std::vector<char>&   particle_material,
                                                   const CohesionSizes&       sizes,
                                                   const std::vector<std::uint16_t>& walls);

/// The lines of `pulvis check` for it (empty without cohesion).
[[nodiscard]] std::string cohesion_lines(const nlohmann::ordered_json& cohesion);

} // namespace pulvis::app
