#pragma once
/// @file plate_exchange.hpp
/// @brief The thermal exchange between the powder (DEM) and the substrate (FEM) through the
/// substrate's top surface, one exchange per macro step (a whole number of DEM steps).
///
/// Dirichlet-Neumann in the stable assignment (docs/coupling.md, "Stability"): the particles, the
/// side of low interface admittance, receive the substrate's temperature; the substrate, of high
/// admittance, receives the heat.
/// - Consistent read: the substrate temperature is sampled on a lattice over the top surface
///   (spacing half the top-surface mesh size) and every DEM contact with the plate wall gets the
///   bilinear interpolant at its contact point.
/// - Conservative write: the heat that crossed each particle's plate contact during the macro
///   step (summed over the DEM steps, Wall::heat.deposits, i.e. the window integral, not an
///   end-of-step sample) is deposited into the substrate at the contact's mean point with the
///   opposite sign, through the shape functions (fem::Substrate::deposit), so the substrate
///   receives exactly the joules the particles gained or lost.
///
/// Schemes (docs/coupling.md, "Schemes" and "The interface"):
/// - explicit (staggered): the particles see the lattice of the window's start, held constant;
///   one substrate solve per window. Stable when the amplification factor Y_D / Y_N < 1
///   (coupling/stability.hpp).
/// - implicit: the particles see the substrate temperature interpolated linearly in time between
///   the window's start and its end, and the end is iterated to a fixed point: the DEM window
///   runs once with the mechanics, its thermal links are recorded (dem::ThermalRecord), and each
///   further iteration restores the particles' thermal state and the substrate's state of the
///   window's start and replays only the particles' heat balance with the new plate temperatures
///   ("thermal replay": the mechanics are not re-run). The lattice update is relaxed with a
///   constant factor or Aitken's dynamic factor, started from the converged end of the last window.
/// - The contact conductance uses the substrate's conductivity at the contact point (a fused PA12
///   part conducts far less than the steel plate around it), sampled once at the centres of the
///   lattice's cells.
/// - A build's part (the fused layers over a footprint, fem::Substrate::grow_part) is a second
///   wall of the powder, a box whose top is the part's top: its contacts exchange with the
///   substrate as the plate's do, through the same lattice, whose points over the footprint lie on
///   the part's top (set_part_top) and elsewhere on the plate's.
/// Only the coupling layer sees both models.

#include "coupling/acceleration.hpp"
#include "coupling/coupling_options.hpp"
#include "dem/engine/solver.hpp"
#include "dem/heat/thermal_replay.hpp"
#include "fem/substrate.hpp"

#include <optional>
#include <vector>

namespace pulvis::coupling {

/// What one macro step did.
struct WindowReport {
  int    iterations = 1; ///< substrate solves (1 for explicit)
  double residual   = 0; ///< [K], last max-norm lattice change (0 for explicit)
  bool   converged  = true;
};

class PlateExchange {
public:
  /// `wall` is the index of the DEM plane wall that is the substrate's top surface.
  PlateExchange(dem::Solver& solver, std::size_t wall, fem::Substrate& substrate,
                const fem::SubstrateSettings& settings, CouplingOptions options = {});
  PlateExchange(const PlateExchange&)            = delete;
  PlateExchange& operator=(const PlateExchange&) = delete;

  /// Call before the DEM steps of a macro step of `length` seconds.
  void begin_window(double length);
  /// Call after them: exchanges the window's heat, advances the substrate by the window's length
  /// (the DEM time since begin_window) and, for the implicit scheme, iterates.
  WindowReport end_window();

  /// Makes wall `wall` (a box over the footprint [x0, x1] x [y0, y1]) the part's: its contacts
  /// exchange heat with the substrate like the plate's. Between windows.
  void add_part(std::size_t wall, double x0, double x1, double y0, double y1);
  /// The part's top is now at z (after the substrate grew): the lattice and the conductivities
  /// over the footprint are taken there from now on. Between windows; collective.
  void set_part_top(double z);

  /// The walls whose contacts exchange with the substrate (the plate's, the part's).
  [[nodiscard]] const std::vector<std::uint32_t>& coupled_walls() const { return walls_; }

  /// Joules the substrate received from the powder so far (> 0 into the substrate).
  [[nodiscard]] double                 deposited() const { return deposited_; }
  [[nodiscard]] const CouplingOptions& options() const { return options_; }
  /// Totals over the run: windows, substrate solves, windows that did not converge.
  [[nodiscard]] long windows() const { return windows_; }
  [[nodiscard]] long solves() const { return solves_; }
  [[nodiscard]] long unconverged() const { return unconverged_; }
  [[nodiscard]] int  max_iterations_used() const { return max_used_; }
  /// The exchange's state between windows (lattices, relaxation factor, ledger, counters) under
  /// `prefix` (plate_exchange_checkpoint.cpp); the substrate writes its own.
  void write_checkpoint(ArchiveWriter& out, const std::string& prefix) const;
  void read_checkpoint(const ArchiveReader& in, const std::string& prefix);

private:
  [[nodiscard]] std::vector<double> sample() const;
  struct LatticeCell {
    int    i, j;   // lower-left lattice point
    double fu, fv; // position in the cell, [0, 1]
  };
  [[nodiscard]] LatticeCell cell_of(const Vec3& p) const;
  [[nodiscard]] double      interpolate(const std::vector<double>& lattice, const Vec3& p) const;
  [[nodiscard]] double      plate_temperature(const Vec3& p, double t) const;
  /// Drains the coupled walls' deposits into the substrate (not yet advanced).
  void deposit_window();
  /// The top of the substrate's active body at (x, y): the part's over its footprint.
  [[nodiscard]] double top_at(double x, double y) const;
  /// Registers the lattice (at top_at) and samples the conductivities at its cells' centres.
  void locate_lattice();
  void couple(std::size_t wall);

  dem::Solver&               solver_;
  std::size_t                wall_;
  std::vector<std::uint32_t> walls_; // the plate's and the part's, for the thermal replay
  struct Part {
    std::size_t wall = 0;
    double      x0 = 0, x1 = 0, y0 = 0, y1 = 0, top = 0;
  };
  std::optional<Part> part_;
  fem::Substrate&     substrate_;
  CouplingOptions     options_;
  Acceleration        acceleration_;  // the implicit iteration's relaxation
  Vec3                lower_, upper_; // substrate box
  int                 nx_ = 2, ny_ = 2;
  unsigned            probe_ = 0;    // the lattice, registered with the substrate
  std::vector<double> start_, end_;  // lattices at the window's start and (implicit) end
  std::vector<double> conductivity_; // of the top material, at the lattice's cell centres
  double              t_start_ = 0, t_length_ = 0;
  bool                interpolate_in_time_ = false;
  double              deposited_ = 0, deposited_start_ = 0;
  dem::ThermalRecord  record_;
  long                windows_ = 0, solves_ = 0, unconverged_ = 0;
  int                 max_used_ = 0;
};

} // namespace pulvis::coupling
