#pragma once
/// @file substrate.hpp
/// @brief The coupling-facing facade of the substrate heat model, free of deal.II headers.
///
/// Substrate is the 3D plate (and fused part) as the particle model sees it: it advances in
/// time, takes heat deposited at points (joules, conservative: the stored energy rises by
/// exactly the deposited total) and returns the temperature at points (consistent, the adjoint
/// of the deposit), after docs/coupling.md, "The interface". The model, its discretisation and the
/// energy account are described in heat_solver.hpp; Substrate owns a HeatSolver<3> through a pimpl
/// so that callers (coupling/) include only this header and settings.hpp.
///
/// MPI: every call is collective over the communicator given to the constructor, and every rank
/// passes the same points (the particle model is replicated); deposits are counted once in
/// total, temperatures are returned on every rank. MPI and PETSc must be initialised first, for
/// a program by one ParallelSession at the start of main().

#include "base/error.hpp"
#include "fem/settings.hpp"

#include <mpi.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pulvis {
class ArchiveWriter;
class ArchiveReader;
} // namespace pulvis

namespace pulvis::fem {

/// Initialises MPI and PETSc (deal.II's MPI_InitFinalize) for the lifetime of the object and
/// finalises them at the end. Create one at the top of main(), before any Substrate.
class ParallelSession {
public:
  ParallelSession(int& argc, char**& argv);
  ~ParallelSession();
  ParallelSession(const ParallelSession&)            = delete;
  ParallelSession& operator=(const ParallelSession&) = delete;

  [[nodiscard]] static unsigned this_rank(MPI_Comm comm = MPI_COMM_WORLD);
  [[nodiscard]] static unsigned n_ranks(MPI_Comm comm = MPI_COMM_WORLD);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The plate (3D) behind a deal.II-free interface.
class Substrate {
public:
  /// Builds mesh, dofs and initial field. Throws InputError for inconsistent settings.
  Substrate(const SubstrateSettings& settings, MPI_Comm comm);
  ~Substrate();
  Substrate(Substrate&&) noexcept;
  Substrate& operator=(Substrate&&) noexcept;

  /// One θ-step of length dt [s]; the deposits made since the last step enter it as heat
  /// delivered uniformly over the step (a backward-Euler window mean, docs/coupling.md, "Schemes").
  /// Throws RunError if the solver fails.
  void advance(double dt);
  /// Adds joules[k] [J] at points[k] [m] for the next step. A point must lie in the body (on
  /// the top surface is fine, up to 1e-9 of a cell size outside; with a part, in the plate or
  /// the layers grown so far); throws RunError otherwise.
  void deposit(const std::vector<Vec3>& points, const std::vector<double>& joules);
  /// Keeps the current state (field, time, energy account), one slot: the checkpoint of an
  /// implicit coupling window.
  void save_state();
  /// Returns to the last saved state; pending deposits are dropped.
  void restore_state();
  /// Writes everything a restart needs under `prefix` (e.g. "fem"); collective: every rank calls
  /// it, the field is gathered to the rank whose writer is active (rank 0). The field is stored
  /// by support point (any number of ranks can read it); with it the time, the energy account,
  /// the solver's counters, the output series and the state of the Jacobian in use, so that on
  /// the same number of ranks the restarted run continues bit for bit (heat_solver.hpp).
  /// Throws Error if deposits are pending (checkpoints are taken between exchange windows).
  void write_checkpoint(ArchiveWriter& out, const std::string& prefix) const;
  /// Reads it back; collective. Throws InputError (naming the file via in.path(), the dataset and
  /// what differs) when the checkpoint does not fit this substrate (another mesh / dof count /
  /// element degree / settings that change the discretisation); the substrate is then unchanged.
  /// Pending deposits and the save_state() slot are dropped. After it, write_output continues
  /// the file numbering and substrate.pvd lists the frames written up to the checkpoint.
  void read_checkpoint(const ArchiveReader& in, const std::string& prefix);
  /// Grows the next layer of the part (SubstrateSettings::part) over its footprint, its top at
  /// z_top [m] (previous top + 0.05 .. 3 nominal layer heights), its new nodes at `temperature`
  /// [K]; the nodes it shares with the solid below keep their temperature. Returns the joules
  /// by which the stored energy rose (booked as heat_in.activated). Between steps, no deposits
  /// pending; registered probe sets are located again, the save_state() slot is dropped.
  /// Throws InputError for a z_top out of range, RunError once every layer is grown.
  double grow_part(double z_top, double temperature);
  /// The active body's top z [m]: the last grown layer's top (the plate's top before any).
  [[nodiscard]] double part_top() const;
  /// Layers of the part grown so far.
  [[nodiscard]] unsigned part_layers_grown() const;
  /// Temperature [K] at the points now.
  [[nodiscard]] std::vector<double> temperature_at(const std::vector<Vec3>& points) const;
  /// Registers points for repeated temperature queries (located in the mesh once, which matters
  /// for points on mesh vertices, edges and faces); returns the handle.
  [[nodiscard]] unsigned add_probe_set(const std::vector<Vec3>& points);
  /// Temperature [K] at a registered point set now.
  [[nodiscard]] std::vector<double> probe_temperatures(unsigned set) const;
  /// Thermal conductivity [W/(m K)] of the material at the points.
  [[nodiscard]] std::vector<double> conductivity_at(const std::vector<Vec3>& points) const;
  /// The energy account (cumulative and of the last step).
  [[nodiscard]] EnergyAccount account() const;
  /// Min, volume mean and max temperature [K].
  [[nodiscard]] double min_temperature() const;
  [[nodiscard]] double mean_temperature() const;
  [[nodiscard]] double max_temperature() const;
  /// Writes substrate_NNNNN.pvtu/.vtu and rewrites substrate.pvd in `dir`, stamped with the
  /// simulated time (the `time` argument, so that the caller's clock labels the series).
  void write_output(const std::filesystem::path& dir, double time);
  /// n_dofs, top-surface mesh size, plate thickness and diffusion time L²/α.
  [[nodiscard]] SubstrateInfo info() const;
  /// Simulated time of the substrate [s] (sum of the steps).
  [[nodiscard]] double time() const;
  /// The CG preconditioner in use and the linear-solver work so far.
  [[nodiscard]] SolverStats solver_stats() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Plate heat-up study: steps the substrate alone with settings.time_step up to t_end and writes
/// to out_dir `series.csv` (time; stored energy and its change; cumulative heat by Dirichlet,
/// flux, convection, radiation, source, deposits; imbalance; min/mean/max temperature) and the
/// ParaView series `substrate.pvd` every settings.output_interval (default t_end/20).
/// Collective over MPI_COMM_WORLD; files are written by rank 0 (the .vtu by every rank).
/// `stop`, asked after every step (true on any rank stops all), ends the run early with its
/// output written; returns false then, true when t_end was reached. `record`, if given, receives
/// the temperature range over all steps and the mesh's bounding box (for the ParaView view).
struct SubstrateRunRecord {
  double t_min = 0, t_max = 0; ///< [K], over every step
  double t_last = 0;           ///< simulated time of the last output [s]
  Vec3   lower, upper;         ///< the mesh's bounding box [m]
};
bool run_substrate(const SubstrateSettings& settings, double t_end,
                   const std::filesystem::path& out_dir, const std::function<bool()>& stop = {},
                   SubstrateRunRecord* record = nullptr);

/// The mesh facts (dofs, cells, top-surface mesh size, thickness, diffusion time) of a substrate
/// without stepping it. Builds the mesh; collective over MPI_COMM_WORLD.
[[nodiscard]] SubstrateInfo substrate_info(const SubstrateSettings& settings);

/// Lines for `pulvis check`: dofs, cells, top-surface mesh size, plate thickness, diffusion
/// time, the time step against it, the boundary conditions. Builds the mesh (collective over
/// MPI_COMM_WORLD), does not step.
[[nodiscard]] std::string substrate_check_report(const SubstrateSettings& settings);

} // namespace pulvis::fem
