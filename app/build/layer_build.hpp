#pragma once
/// @file layer_build.hpp
/// @brief A build of many layers as it runs (app/scene/build_settings.hpp has the cycle): the
/// doses at their times, and the record of each layer in layers.csv.
///
/// A dose is the scene's first particle entry filled again (random sequential addition, its own
/// seed) into its region raised to the top of the powder under the region's footprint, every
/// rank filling the same dose and keeping what its slab owns (dem::Solver::insert). At the end
/// of each layer (just before the next dose, and at the end of the run) a row of layers.csv:
/// what was dosed, what the domain holds and lost, and the packing of the layer just spread,
/// phi = V(grains in the band) / V(band) in the band of one layer thickness under the
/// spreader's gap of that layer (box_packing.hpp: exact clipped volumes), over the packing
/// window's x range (analysis.packing.x, else the spreading pass) and the domain's width.

#include "app/output/series.hpp"
#include "app/scene/scene.hpp"
#include "dem/engine/solver.hpp"

#include <filesystem>
#include <optional>

namespace pulvis::app {

class LayerBuild {
public:
  LayerBuild(const Scene& scene, const std::filesystem::path& out_dir, bool writer);

  /// Between exchange windows, in the spreading phase: records the layer that ends and doses
  /// the next when its time has come; true if it did (a layer boundary). Collective.
  [[nodiscard]] bool due(dem::Solver& solver);
  /// At the end of the run: the last layer's row. Collective.
  void finish(dem::Solver& solver);

  /// The build's state for a checkpoint: the next layer to dose, the layers.csv rows written, the
  /// last dose's particles and bodies; resume() continues layers.csv after those rows.
  [[nodiscard]] std::vector<std::int64_t> state() const;
  void                                    resume(const std::vector<std::int64_t>& state);

private:
  void dose(dem::Solver& solver, int layer);
  void record(dem::Solver& solver, int layer);

  const Scene&                scene_;
  const BuildSettings&        build_;
  std::filesystem::path       out_dir_;
  bool                        writer_;
  std::optional<SeriesWriter> csv_;
  int                         next_            = 1;
  std::size_t                 rows_            = 0;
  long                        dosed_particles_ = 0, dosed_bodies_ = 0; // the last dose
};

} // namespace pulvis::app
