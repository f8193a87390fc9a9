#pragma once
/// @file analysis_settings.hpp
/// @brief The `analysis` section of a scene: what to measure in the deposited layer at the end of
/// a run (and with `pulvis analyze OUTDIR` on a saved state). docs/scene-format.md has the keys.

#include "base/scene_node.hpp"
#include "base/vec3.hpp"
#include "dem/particles/domain.hpp"

#include <optional>
#include <string>
#include <vector>

namespace pulvis::app {

/// `analysis.packing`: the packing density of the final layer along x (dem/analysis/packing.hpp).
struct PackingSettings {
  double x0 = 0, x1 = 0; ///< [m]
  int    bins   = 20;
  double z0     = 0; ///< layer bottom [m] (the plate)
  double height = 0; ///< layer height [m] (the gap)
};

/// `analysis.boxes`: packing density and porosity in named boxes (dem/analysis/box_packing.hpp).
struct BoxSettings {
  std::string name;
  Vec3        lower, upper; ///< [m]
};

/// `analysis.surface`: the height map and roughness (dem/analysis/surface.hpp).
struct SurfaceSettings {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0; ///< window [m]
  double bottom             = 0;         ///< the substrate's height [m]
  int    nodes_per_diameter = 10;        ///< grid: the smallest sphere diameter over this
  int    bins               = 50;        ///< of the height profile along x
};

/// `analysis.structure`: local packing and Q_k (dem/analysis/tessellation.hpp, anisotropy.hpp).
struct StructureSettings {
  double x0 = 0, x1 = 0; ///< window along x [m] (the full width in y)
  double bottom = 0;     ///< layer bottom [m]
  double height = 0;     ///< layer height [m]: grains with their centre in the slab count
};

struct AnalysisSettings {
  std::optional<PackingSettings>   packing;
  std::vector<BoxSettings>         boxes;
  std::optional<SurfaceSettings>   surface;
  std::optional<StructureSettings> structure;
  bool                             pictures = true; ///< PNGs of the height map and Q_k field

  /// Anything beyond the packing profile (the layer analysis of app/analysis/layer_analysis.hpp).
  [[nodiscard]] bool layer() const { return !boxes.empty() || surface || structure; }
};

/// Reads and validates `analysis` (each window inside the domain).
[[nodiscard]] AnalysisSettings read_analysis(const SceneNode& a, const dem::Domain& domain);

} // namespace pulvis::app
