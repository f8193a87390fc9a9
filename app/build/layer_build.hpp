#pragma once
/// @file layer_build.hpp
/// @brief A build of many layers as it runs (app/scene/build_settings.hpp has the cycle): the
/// doses at their times, the fusion of each layer over the part, and the record of each layer in
/// layers.csv.
///
/// **Dose.** The scene's first particle entry filled again (random sequential addition, its own
/// seed) into its region raised to the top of the powder under the region's footprint, every
/// rank filling the same dose and keeping what its slab owns (dem::Solver::insert).
///
/// **Fusion** (with `build.part`), at the end of each layer, after its dwell: the powder over the
/// part's footprint A, above the part's top z_(n-1), fuses. What fuses is every grain (a sphere,
/// or a clump whole) whose centre lies over the footprint above z_(n-1), and every grain that the
/// new solid would overlap: the solid's top is z_n = z_(n-1) + V/A (V the fused grains' volume:
/// the powder shrinks to a solid of the same volume on the same footprint), and a grain beside
/// the footprint reaching into the box A x [z_(n-1), z_n] joins it (it would otherwise be pushed
/// out by the rising top at once), so V and z_n are found together (a few passes). The grains
/// leave the particle model (dem::Solver::take_out: their enthalpy through the ledger's
/// removed_out), the part's wall rises to z_n, and the substrate grows its part by one layer up
/// to z_n at the fusion temperature (fem::Substrate::grow_part: the new solid's energy enters
/// its account exactly). The difference of the two is the heat the fusion put in. Less than
/// 5 % of a layer thickness of solid does not fuse (a layer with hardly any powder over the
/// part): it stays powder for the next layer.
///
/// **Record.** At the end of each layer (just before the next dose, and at the end of the run),
/// before the fusion: what was dosed, what the domain holds and lost; the packing of the band of
/// one layer thickness under the spreader's gap, phi = V(grains in the band) / V(band)
/// (box_packing.hpp: exact clipped volumes), over the packing window's x range
/// (analysis.packing.x, else the spreading pass) and the domain's width; the deposited packing,
/// the solid the layer added to the window's column (less the part's footprint) over the
/// column's area times t (a powder per area, as an X-ray map of a layer measures it: Penny et
/// al. 2021); the band's surface roughness S_a, S_q (surface.hpp); with a part, the layer over the
/// part (the powder between the part's top and the spreader's gap: its depth t_n and packing), the
/// band beside the part, and after the fusion what fused, the new top, the energies and the part's
/// top temperature.

#include "app/output/series.hpp"
#include "app/scene/scene.hpp"
#include "app/substrate/substrate_link.hpp"
#include "dem/analysis/grains.hpp"
#include "dem/engine/solver.hpp"

#include <chrono>
#include <filesystem>
#include <optional>

namespace pulvis::app {

class LayerBuild {
public:
  LayerBuild(const Scene& scene, const std::filesystem::path& out_dir, bool writer);

  /// Between exchange windows, in the spreading phase: records and fuses the layer that ends and
  /// doses the next when its time has come; true if it did (a layer boundary). Collective.
  [[nodiscard]] bool due(dem::Solver& solver, SubstrateLink& substrate);
  /// At the end of the run: the last layer's fusion and row. Collective.
  void finish(dem::Solver& solver, SubstrateLink& substrate);

  /// The build's state for a checkpoint: the next layer to dose, the layers.csv rows written, the
  /// last dose's particles and bodies; and the part's top and totals.
  [[nodiscard]] std::vector<std::int64_t> state() const;
  [[nodiscard]] std::vector<double>       part_state() const;
  /// Continues from a checkpoint's state: layers.csv after its rows, the part's wall and the
  /// exchange at its top (the solver's and the substrate's own state read before). Collective.
  void resume(const std::vector<std::int64_t>& state, const std::vector<double>& part_state,
              dem::Solver& solver, SubstrateLink& substrate);

  /// The part's top now [m] (the plate's before any fusion).
  [[nodiscard]] double part_top() const { return top_; }

private:
  /// What fused at the end of a layer.
  struct Fusion {
    long   particles = 0, bodies = 0;
    double volume = 0, enthalpy = 0, activated = 0, top_before = 0, top = 0;
  };
  /// What end_layer measures of a layer before its fusion (layers.csv's columns).
  struct Measures {
    double phi = 0, sa = 0, sq = 0, covered = 0, depth_over = 0, phi_over = 0, phi_beside = 0,
           deposited = 0;
  };
  /// The band [lower, upper] of the layer that ends, its roughness, the layer over and beside the
  /// part and the deposited packing, of every rank's grains (on the writer).
  Measures measure(const dem::Grains& grains, const Vec3& lower, const Vec3& upper);
  /// Appends a row to layers.csv (made with its columns at the first row).
  void write_row(const std::vector<double>& row);
  void dose(dem::Solver& solver, int layer);
  /// Freezes the powder more than build.freeze_depth layers under the top of layer `ended`.
  void   freeze(dem::Solver& solver, int ended);
  void   end_layer(dem::Solver& solver, SubstrateLink& substrate, int layer);
  Fusion fuse(dem::Solver& solver, SubstrateLink& substrate);

  const Scene&                scene_;
  const BuildSettings&        build_;
  std::filesystem::path       out_dir_;
  bool                        writer_;
  std::optional<SeriesWriter> csv_;
  int                         next_            = 1;
  std::size_t                 rows_            = 0;
  long                        dosed_particles_ = 0, dosed_bodies_ = 0; // the last dose
  double                      top_          = 0;                       // the part's
  double                      fused_volume_ = 0, fused_enthalpy_ = 0, activated_ = 0; // totals
  double                      column_solid_ = 0; // beside the part, at the last layer's end
  std::chrono::steady_clock::time_point layer_started_ = std::chrono::steady_clock::now();
};

} // namespace pulvis::app
