#pragma once
/// @file layer_analysis.hpp
/// @brief The analysis of a deposited layer that a scene's `analysis` section asks for: packing
/// density and porosity in named boxes, the surface height map and its roughness, the local
/// packing fraction of each grain and Q_k of the projected layer (dem/analysis/). Run at the end
/// of a run, and by `pulvis analyze OUTDIR` on a saved state.
///
/// Writes, below `dir`/analysis/: height_map.csv (the surface heights, one row per y line),
/// q_triangles.csv (each dual triangle's centroid, area and Q_k), layer.pvd with layer/ (one frame:
/// every sphere with its grain's local packing fraction and mean Q_k of the triangles around the
/// grain, for ParaView), and, with `pictures`, height_map.png and q_field.png (matplotlib; the
/// script plot_layer.py is written beside them and can be rerun). Returns the numbers for
/// summary.json's "analysis".

#include "app/scene/analysis_settings.hpp"
#include "dem/analysis/grains.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace pulvis::app {

[[nodiscard]] nlohmann::ordered_json analyze_layer(const AnalysisSettings& settings,
                                                   const dem::Grains&      grains,
                                                   const dem::Domain& domain, double time,
                                                   const std::filesystem::path& dir);

/// The grains of the state saved in `dir` (final_particles.csv, and final_bodies.csv when the run
/// had clumps, with the scene's templates `shapes`).
[[nodiscard]] dem::Grains saved_grains(const std::filesystem::path&        dir,
                                       const std::vector<dem::ClumpShape>& shapes,
                                       const dem::Domain&                  domain);

} // namespace pulvis::app
