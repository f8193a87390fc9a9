#pragma once
/// @file build_settings.hpp
/// @brief The `build` section of a scene: N layer cycles in one run (docs/scene-format.md,
/// "Build"; docs/build.md).
///
/// Each layer is a cycle of the machine: a dose of powder is inserted in front of the spreader,
/// falls, and the spreader passes over the plate as the scene's own motion of it says (its
/// `linear` motion with a stop: speed and travel); then it lifts by `lift`, returns (at
/// `return_speed`, by default the pass's, as are the lift and the way down), and lowers by lift -
/// t, so that its gap over the plate grows by the layer thickness t each layer (the spreader rises
/// by t where a machine lowers its platform by t: the same relative kinematics, with the plate and
/// the substrate's mesh fixed); then a dwell. The first layer's powder is the scene's first
/// `particles` entry, settled by the settle phase; each later layer's dose is the same entry (its
/// region, size distribution or templates, temperature), its amount times `dose.factor`, with a
/// seed of its own, inserted above the highest particle under the region's footprint and given
/// `dose.fall_time` to fall.
///
/// The whole schedule is known when the scene is read, so it becomes the spreader's prescribed
/// motion: the time step, the progress line's end and the static rule (which waits for the last
/// wall motion) see every layer.

#include "dem/io/scene.hpp"

#include "base/scene_node.hpp"
#include "fem/settings.hpp"

#include <optional>
#include <vector>

namespace pulvis::app {

/// The part a build fuses (`build.part`): at the end of each layer, after the dwell, the powder
/// over its footprint fuses (layer_build.hpp). In the particle model the part is a box wall over
/// the footprint whose top is the fused solid's; in the substrate model, cells that become active
/// (fem::PartGrowth).
struct BuildPart {
  double               x0 = 0, x1 = 0, y0 = 0, y1 = 0; ///< footprint [m]
  double               plate_z            = 0;         ///< the plate's top [m]
  double               fusion_temperature = 0; ///< of the solid as it forms [K] (with a substrate)
  std::size_t          wall               = 0; ///< index of the box wall `part`
  [[nodiscard]] double area() const { return (x1 - x0) * (y1 - y0); }
  [[nodiscard]] bool   covers(double x, double y) const {
      return x >= x0 && x <= x1 && y >= y0 && y <= y1;
  }
};

/// K of `build.freeze_depth` when the scene does not give it (docs/build.md, "Frozen powder").
inline constexpr int kDefaultFreezeDepth = 3;

struct BuildSettings {
  int                 layers          = 1;
  double              layer_thickness = 0; ///< t [m]
  std::size_t         spreader        = 0; ///< index of the wall that spreads
  double              lift            = 0; ///< [m] above the spreading height, for the return
  double              dwell           = 0; ///< [s] after the spreader is back, before the next dose
  double              dose_factor     = 1; ///< of the first layer's amount
  double              fall_time       = 0; ///< [s] from a dose to its spreading
  double              speed           = 0; ///< [m/s] of the spreading pass
  double              return_speed    = 0; ///< [m/s] of the lift, the return and the way down
  double              travel          = 0; ///< [m] of the spreading pass
  double              gap = 0; ///< [m] the spreader's lowest point over the plate, layer 1
  dem::ParticleSource dose;    ///< the first `particles` entry
  /// Motion time [s] of each layer's dose (layer 1: 0, its powder is the scene's) and of the
  /// start of each layer's spreading pass.
  std::vector<double>      dose_time, spread_time;
  double                   end = 0; ///< motion time at which the last layer's cycle ends [s]
  std::optional<BuildPart> part;
  /// K of `build.freeze_depth`: at each layer boundary the powder whose centres lie more than K
  /// layer thicknesses under the top of the layer that ended is frozen (dem::Solver::
  /// freeze_below; docs/build.md, "Frozen powder"). 0: none frozen.
  int freeze_depth = 0;
  /// The top of layer n (0-based): the spreader's gap over the plate in its pass [m].
  [[nodiscard]] double layer_top(int n) const { return gap + layer_thickness * n; }
};

/// The part's wall with its top at z (z below the plate: buried, no particle reaches it).
[[nodiscard]] dem::BoxGeometry part_box(const BuildPart& part, const dem::Domain& domain, double z);

/// Reads `build` (validated; file, line and key in the errors) and replaces the spreader's
/// motion in `scene.walls` by the build's schedule. `sources` are the scene's particle entries.
/// With a part, adds its wall to `scene.walls` and, with a substrate, the part's growth to it.
[[nodiscard]] BuildSettings read_build(const SceneNode& build, dem::DemScene& scene,
                                       const std::vector<dem::ParticleSource>& sources,
                                       fem::SubstrateSettings*                 substrate);

} // namespace pulvis::app
