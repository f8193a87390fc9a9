#pragma once
/// @file substrate_link.hpp
/// @brief What the run loop needs of a substrate: the exchange windows, its series columns,
/// snapshots and summary blocks. A scene without a substrate gets NoSubstrate, which does nothing
/// (one DEM step per window), so that the loop is the same for every scene and builds the same
/// with or without deal.II: the coupled plate (plate_link.cpp) exists only in a build with deal.II
/// (no_substrate_link.cpp stands in for it otherwise).

#include "app/scene/scene.hpp"
#include "dem/engine/solver.hpp"
#include "dem/io/paraview_view.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace pulvis::app {

class SubstrateLink {
public:
  virtual ~SubstrateLink() = default;

  /// The exchange window (coupling/macro_step.hpp): one DEM step without a substrate.
  [[nodiscard]] virtual const coupling::MacroStep& macro_step() const {
    static const coupling::MacroStep one_step;
    return one_step;
  }
  /// Before the DEM steps of a window, and after them (the exchange and the substrate's solve).
  virtual void begin_window() {}
  virtual void end_window() {}

  /// Extra series.csv columns, and their values now (between windows).
  [[nodiscard]] virtual std::vector<std::string> columns() const { return {}; }
  [[nodiscard]] virtual std::vector<double>      row() const { return {}; }
  /// Writes a ParaView frame of the substrate.
  virtual void snapshot(const std::filesystem::path& /*out_dir*/, double /*t*/) {}
  /// Adds the substrate to the ParaView view after a snapshot: its series, its temperature range
  /// and bounding box; hides the coupled wall, whose plane is the substrate's top (collective).
  virtual void add_to_view(dem::ParaviewView& /*view*/) const {}
  /// Adds the `coupling` and `substrate` blocks to summary.json.
  virtual void summarize(nlohmann::ordered_json& /*summary*/) const {}
  /// True if `local` is true on any rank taking part in the substrate's collective work (so that
  /// all ranks stop at the same step); without a substrate, `local`.
  [[nodiscard]] virtual bool any_rank(bool local) const { return local; }
  /// A build's part (layer_build.hpp): grows the substrate's part up to z_top with new solid at
  /// `temperature` and moves the exchange there; returns the joules by which the substrate's
  /// stored energy rose (exact), 0 without a substrate. Between windows; collective.
  virtual double grow_part(double /*z_top*/, double /*temperature*/) { return 0; }
  /// The part's top is at z (a continued run: the substrate's checkpoint holds its growth).
  virtual void set_part_top(double /*z*/) {}
  /// Mean temperature of the substrate on the part's top [K]; NaN without a substrate.
  /// Collective.
  [[nodiscard]] virtual double part_top_temperature() const {
    return std::numeric_limits<double>::quiet_NaN();
  }

  /// The substrate's and the exchange's state for a checkpoint, between windows (collective).
  virtual void write_checkpoint(ArchiveWriter& /*out*/) const {}
  virtual void read_checkpoint(const ArchiveReader& /*in*/) {}
};

/// The link of a scene: the coupled plate when it has particles and a substrate, else none.
[[nodiscard]] std::unique_ptr<SubstrateLink> make_substrate_link(const Scene& scene,
                                                                 dem::Solver& solver);

/// True on the process that writes files and logs (rank 0, or without MPI).
[[nodiscard]] bool is_writing_rank();

/// Runs a scene that has a substrate and no particles.
void run_substrate_alone(const Scene& scene, const std::filesystem::path& out_dir);

} // namespace pulvis::app
