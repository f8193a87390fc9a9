#pragma once
/// @file heat_solver.hpp
/// @brief Transient heat conduction in the substrate with deal.II, in the step-26 skeleton.
///
/// **Model.** ρc ∂T/∂t = ∇·(k∇T) + q in Ω with the boundary conditions of settings.hpp.
///
/// **Discretisation.** Continuous Lagrange elements Q_p (p = 1, 2) on a hexahedral
/// (quadrilateral) mesh distributed with p4est; hanging nodes from the top refinement are
/// constrained. The θ-scheme (θ = 1 backward Euler, θ = ½ Crank–Nicolson) is written as the
/// residual, in joules per step (test function φ_i, T_θ = θ Tⁿ⁺¹ + (1−θ) Tⁿ, Δt the step):
/// @f[ R_i(T^{n+1}) = \int_\Omega \rho c\,(T^{n+1}-T^n)\varphi_i
///     + \Delta t\int_\Omega k\nabla T_\theta\cdot\nabla\varphi_i
///     - \Delta t\int_{\Gamma_N}\big[q_{in} + h(T_{gas}-T_\theta)
///        + \varepsilon\sigma(T_{bg}^4 - \{T^4\}_\theta)\big]\varphi_i
///     - \Delta t\int_\Omega q_\theta\varphi_i - D_i = 0, @f]
/// {T⁴}_θ = θ (Tⁿ⁺¹)⁴ + (1−θ)(Tⁿ)⁴, q_θ = θ q(tⁿ⁺¹) + (1−θ) q(tⁿ), D_i the deposited joules
/// (below). Dirichlet values are taken at tⁿ⁺¹. The radiation term is linearised by Newton's
/// method about the current iterate T*: (T⁴)' = 4T*³, so J δ = −R(T*) with
/// J = M + θΔt (K + H_conv + 4εσT*³ M_Γ) symmetric positive definite (kept, with its AMG, while
/// T* has moved by less than 2 %: a chord iteration on the exact residual), solved by CG with
/// BoomerAMG (PETSc/hypre); the Newton loop makes large steps stable (the fully implicit
/// radiation term is monotone), see e.g. Incropera et al., *Fundamentals of Heat and Mass
/// Transfer*, 7th ed., ch. 1.2 for the radiation law. Without radiation the problem is linear,
/// one Newton step is exact, and J and its preconditioner are reused while Δt and θ do not change.
/// Optionally (SubstrateSettings::lumped_mass) the heat-capacity matrix M is lumped by
/// Gauss–Lobatto quadrature at the support points: diagonal, with the row sums ∫ρcφ_i of the
/// consistent one, so the stored energy is the same while over/undershoots near point deposits
/// and steep fronts at small Δt disappear.
///
/// **Point deposits** (the conservative particle → FE transfer, docs/coupling.md, "The interface"):
/// E joules at a point x add D_i = E φ_i(x) for the shape functions of one cell containing x. Since
/// Σ_i φ_i ≡ 1 the deposited total is exact. A point on a face, edge or vertex lies in several
/// cells (and possibly on several MPI ranks); it is given to the one with the smallest CellId among
/// all active cells containing it (GridTools::find_all_active_cells_around_point), which every rank
/// that owns one of those cells sees identically, so each point counts exactly once.
/// **Point temperatures** use the same cell and the adjoint formula T(x) = Σ_i φ_i(x) T_i.
/// Both are collective: every rank passes the same list (a replicated particle model).
///
/// **Energy account.** After each step the residual is assembled again without constraints;
/// ΔE = ∫ρc (Tⁿ⁺¹ − Tⁿ) = Σ_i R_i + boundary, source and deposited heat, and the Dirichlet
/// reaction (Gresho et al., IJNMF 7 (1987) 371) is Σ_i w_i R_i with w_i = 1 − Σ_j c_ij the weight
/// of dof i that is not carried by free dofs (1 on Dirichlet dofs, 0 on free dofs and hanging
/// nodes with free masters). The imbalance ΔE − (all heat in) is then the residual left on the
/// free dofs, i.e. the solver tolerance.
///
/// **A growing part** (SubstrateSettings::part, heat_solver_growth.cc), after adamantine, the
/// deal.II additive-manufacturing code of ORNL (github.com/adamantine-sim/adamantine), which
/// deposits material by activating cells that carry FE_Nothing: the box mesh is extended above
/// the plate by the part's cell layers, and the DoFHandler has the hp::FECollection {Q_p,
/// FE_Nothing}. Inactive cells (FE_Nothing) have no dofs and take no part in any integral, point
/// search or output. FE_Nothing is not dominating: a dominating one would force the Q_p field
/// to zero on the faces it shares with active cells (deal.II's compare_for_domination), while the
/// solid's top must keep its temperature; with no hanging nodes (top refinement is refused with a
/// part) a conforming face between Q_p and FE_Nothing then needs no constraint at all.
/// grow_part(z_top, T) activates the next layer over the footprint: its top vertices (and the
/// inactive ones above, shifted) move to z_top, the dofs are distributed again on the unchanged
/// partition, every dof that existed keeps its value (the top of the solid below) and every new
/// one gets T. The new layer's heat ∫ρcT over its cells enters the energy account as
/// EnergyTerms::activated. The coupled top condition (z_max's) holds on every upward face of an
/// active cell whose upper neighbour is inactive (the plate's top beside the part and the part's
/// top); the part's sides, next to inactive cells, are insulated: the powder beside the part is
/// a poor conductor that exchanges heat with the solid through the particle model's contacts,
/// not modelled through the sides. Note on the activation rule: the nodal field ramps from the old
/// top's temperature to T over the first cell above the old top, which with Q1 holds
/// ρc A (T_top − T) h/2 more heat than the layer at T would: a difference of first order in the
/// cell height h from a layer laid down at T (tests/fem/test_fem_growth.cpp measures it); the
/// account books the heat the field holds, exactly.
///
/// **Restart** (write_checkpoint, read_checkpoint; heat_solver_checkpoint.cc lists what is
/// stored and why): the field is stored by support point, so that any partition reads it, and
/// with it everything a step depends on, among it the linearisation point, Δt and θ of the
/// Jacobian in use, from which the reader assembles the same J and preconditioner: on the same
/// number of ranks the restarted run continues bit for bit.

#include "fem/settings.hpp"

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/point.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/hp/fe_collection.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

#include <mpi.h>

#include <array>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pulvis {
class ArchiveWriter;
class ArchiveReader;
} // namespace pulvis

namespace pulvis::fem {

/// Minimum, volume mean and maximum of the temperature [K].
struct TemperatureStats {
  double min = 0, mean = 0, max = 0;
};

/**
 * @brief The θ-scheme heat solver of the substrate on a distributed mesh, for dim = 2 and 3.
 *
 * Usage: construct, (optionally) set_initial_temperature / set_source / set_dirichlet_function,
 * then advance(dt) repeatedly; deposit heat with add_point_deposits() before a step.
 * In 2D the model is a section (per unit depth): "faces" z_min/z_max do not exist, "top" is
 * y_max and "bottom" y_min.
 */
template <int dim> class HeatSolver {
public:
  /// Builds the mesh, the dofs and the initial temperature. Collective over `comm`.
  HeatSolver(const SubstrateSettings& settings, MPI_Comm comm);
  ~HeatSolver();
  HeatSolver(const HeatSolver&)            = delete;
  HeatSolver& operator=(const HeatSolver&) = delete;

  /// Replaces the initial field (at the current time) by the nodal interpolant of `initial`.
  void set_initial_temperature(const dealii::Function<dim>& initial);
  /// Volumetric source q(x, t) [W/m³]; the solver calls set_time().
  void set_source(std::shared_ptr<dealii::Function<dim>> source);
  /// Replaces the Dirichlet value on one boundary id by g(x, t) (tests: manufactured solutions).
  /// The id becomes a Dirichlet part if it was not one.
  void set_dirichlet_function(unsigned boundary_id, std::shared_ptr<dealii::Function<dim>> g);
  /// θ ∈ [½, 1] for the following steps.
  void set_theta(double theta);

  /// One step of length dt (assemble_system + solve_time_step, Newton for radiation);
  /// consumes the deposits collected since the last step. Collective.
  void advance(double dt);
  /// Keeps the state (field, time, energy account) to return to with restore_state(): the
  /// checkpoint of an implicit coupling window. One slot; collective.
  void save_state();
  /// Returns to the state of the last save_state() and drops pending deposits. Collective.
  void restore_state();
  /// Writes what a restart needs under `prefix` (heat_solver_checkpoint.cc: the field and the
  /// linearisation point in a partition-independent order, time, energy account, solver
  /// counters, output series, the Jacobian's Δt and θ). Collective; the field is gathered to
  /// rank 0, whose writer is the active one. Refuses (Error) pending deposits.
  void write_checkpoint(ArchiveWriter& out, const std::string& prefix) const;
  /// Reads it back and rebuilds the Jacobian and its preconditioner the last step used, so that
  /// the following steps are bit for bit those of the run that wrote it (same rank count).
  /// With a part, it first grows the checkpoint's layers that this solver has not grown (a
  /// fresh solver: all of them). Collective. Throws InputError, leaving the solver as it was,
  /// when the checkpoint does not fit (another mesh, degree, θ, mass lumping, part); a field
  /// that does not fit is found after the growth, which then stays.
  void read_checkpoint(const ArchiveReader& in, const std::string& prefix);
  /// Activates the next cell layer k = part_layers_grown() of the part (SubstrateSettings::part)
  /// over its footprint, its top at z_top [m] (the fused layer's top, below the nominal one when
  /// it shrinks): part_top() + 0.05 h ≤ z_top ≤ part_top() + 3 h, h the nominal layer height
  /// (InputError otherwise; RunError once every layer is grown). The new dofs get `temperature`
  /// [K], the others keep their values; constraints, matrix and vectors are rebuilt (the next
  /// step assembles a new Jacobian), the probe sets located again, the save_state() slot dropped.
  /// Returns the joules by which ∫ρcT rose (the new cells' ∫ρcT), booked as heat_in.activated.
  /// Collective (same arguments on every rank); refuses (Error) pending deposits.
  double grow_part(double z_top, double temperature);
  /// The active body's top [m]: the last grown layer's top, the plate's top before any growth.
  [[nodiscard]] double part_top() const;
  /// Layers grown so far.
  [[nodiscard]] unsigned part_layers_grown() const { return unsigned(grown_tops_.size()); }

  /// Steps with the settings' time step up to t_end (the last step is shortened to hit it),
  /// writing output_results() every `output_interval` of simulated time into `out_dir`.
  void run(double t_end, const std::filesystem::path& out_dir, double output_interval);

  /// Deposits joules[k] at points[k] for the next step. Collective; every rank passes the same
  /// list. Throws RunError if a point lies in no cell.
  void add_point_deposits(const std::vector<dealii::Point<dim>>& points,
                          const std::vector<double>&             joules);
  /// Temperatures at the points (consistent with the deposits). Collective, same list on all ranks.
  [[nodiscard]] std::vector<double>
  point_temperatures(const std::vector<dealii::Point<dim>>& points) const;

  /// Registers points for repeated temperature queries (a coupling lattice): they are located in
  /// the mesh once. Returns the handle for probe_temperatures. Collective.
  [[nodiscard]] unsigned add_probe_set(const std::vector<dealii::Point<dim>>& points);
  /// Temperatures at a registered point set. Collective.
  [[nodiscard]] std::vector<double> probe_temperatures(unsigned set) const;
  /// Conductivity k [W/(m K)] of the material at the points. Collective, same list on all ranks.
  [[nodiscard]] std::vector<double>
  point_conductivities(const std::vector<dealii::Point<dim>>& points) const;

  /// Writes `substrate_NNNNN.pvtu` (+ .vtu per rank) with temperature, material id, MPI rank and
  /// the heat flux −k∇T, and rewrites `substrate.pvd`; stamped with `time_stamp` (NaN: time()).
  /// Collective.
  void output_results(const std::filesystem::path& out_dir,
                      double time_stamp = std::numeric_limits<double>::quiet_NaN());

  [[nodiscard]] double               time() const { return time_; }
  [[nodiscard]] unsigned             step_number() const { return timestep_number_; }
  [[nodiscard]] unsigned long        n_dofs() const;
  [[nodiscard]] unsigned long        n_cells() const; ///< the mesh's (with a part: inactive too)
  [[nodiscard]] const EnergyAccount& account() const { return account_; }
  [[nodiscard]] TemperatureStats     temperature_stats() const;
  [[nodiscard]] double               stored_energy() const; ///< ∫ρc T dx [J]
  /// ‖T − exact‖_{L2(Ω)} at the current time (exact.set_time is called).
  [[nodiscard]] double        l2_error(dealii::Function<dim>& exact) const;
  [[nodiscard]] SubstrateInfo info() const;
  /// Newton iterations of the last step.
  [[nodiscard]] unsigned n_newton_iterations() const { return newton_iterations_; }
  /// The preconditioner in use and the CG work so far.
  [[nodiscard]] const SolverStats& solver_stats() const { return stats_; }

private:
  void make_grid();
  void setup_system();
  void make_constraints(double t); ///< hanging nodes + Dirichlet values at t
  /// Assembles −R(T*) into system_rhs_ and, if assemble_matrix, J into system_matrix_
  /// (both condensed with the homogeneous constraints).
  void assemble_system(bool assemble_matrix);
  /// Largest θΔt k/(ρc h²) over the cells (h the shortest edge), over all ranks.
  [[nodiscard]] double max_fourier_number() const;
  /// Sets up preconditioner_ for system_matrix_ (SubstrateSettings::preconditioner).
  void make_preconditioner();
  /// Assembles J at linearisation_ for matrix_dt_ and matrix_theta_ and sets up its
  /// preconditioner, as solve_time_step() did when it last built them (a restart).
  void rebuild_jacobian();
  /// The Newton loop of one step; returns the iterations used.
  unsigned solve_time_step();
  /// Fills the per-step energy terms after a step.
  void compute_step_account();
  /// For each point the owning locally owned cell (or none) and its reference coordinates.
  struct Location {
    typename dealii::DoFHandler<dim>::active_cell_iterator cell;
    dealii::Point<dim>                                     reference;
    bool                                                   owned = false;
  };
  [[nodiscard]] std::vector<Location> locate(const std::vector<dealii::Point<dim>>& points) const;
  [[nodiscard]] std::vector<double>   temperatures_at(const std::vector<Location>& where) const;
  std::vector<std::vector<Location>>  probe_sets_;
  std::vector<std::vector<dealii::Point<dim>>> probe_points_; ///< to locate them again
  [[nodiscard]] std::vector<unsigned>          top_boundary_ids() const;
  void                                         interpolate_material_initial_temperature();

  using ActiveCell = typename dealii::DoFHandler<dim>::active_cell_iterator;
  /// Calls f(cell, fe_values, t) on every locally owned active cell with dofs, t the solution at
  /// the points of Gauss `order` (FEValues with values, JxW and `more`): the integrals over the
  /// active body (stored energy, mean temperature, L2 error).
  template <class F> void for_owned_cells(unsigned order, dealii::UpdateFlags more, F&& f) const;
  /// Whether the active `cell` (of the DoFHandler) carries the Q_p element, not FE_Nothing.
  /// Not for artificial cells.
  template <class Iterator> [[nodiscard]] static bool has_dofs(const Iterator& cell) {
    return cell->active_fe_index() == 0;
  }
  /// The DoFHandler's iterator of an active cell of the triangulation.
  [[nodiscard]] ActiveCell
  dof_cell(const typename dealii::Triangulation<dim>::cell_iterator& c) const {
    return ActiveCell(&triangulation_, c->level(), c->index(), &dof_handler_);
  }
  /// The boundary id whose natural condition holds on face f of the active cell, if any: the
  /// face's boundary id on the mesh's boundary; with a part, z_max's id on the upward faces of
  /// the active body's top (next to an inactive cell or on the extension's top), none on the
  /// part's sides.
  [[nodiscard]] std::optional<unsigned> natural_face_id(const ActiveCell& cell, unsigned f) const;
  /// ∫ρcT over the locally owned active cells whose centre lies above `z_min`, over all ranks.
  [[nodiscard]] double stored_energy_above(double z_min) const;

  // The growing part (heat_solver_growth.cc).
  /// Boundary id of the extension's outer faces (the part's sides: insulated).
  static constexpr unsigned kGrowthBoundaryId = 2 * dim;
  void check_part_settings() const; ///< InputError for a part the solver cannot grow
  /// Grows the layers of a checkpoint (under prefix `p`) that this substrate has not grown yet;
  /// InputError if the checkpoint's part is not this one's (heat_solver_checkpoint.cc).
  void grow_as_in(const ArchiveReader& in, const std::string& p);
  void make_part_grid();        ///< the box mesh extended by the part's layers
  void find_layer_levels();     ///< layer_levels_ from the (refined) mesh's vertices
  void set_active_fe_indices(); ///< Q_p on the plate and the grown layers, else FE_Nothing
  /// Moves layer k's top vertices to z_top, those above by the same shift (all levels).
  void move_layer_top(unsigned k, double z_top);
  /// For each locally owned dof an exact key of its mesh object: the object's vertices summed in
  /// sorted order over their number (the same doubles on any cell and rank) and its dimension.
  [[nodiscard]] std::vector<std::array<double, 4>> owned_dof_object_keys() const;

  /// For each locally owned dof (in index order) its support point (zeros past dim) and the
  /// dimension of the mesh object it lives on (0 vertex .. 3 hex), the key of the checkpoint.
  [[nodiscard]] std::vector<std::array<double, 4>> owned_dof_keys() const;

  // Problem description.
  SubstrateSettings settings_;
  MPI_Comm          mpi_communicator_;

  // Mesh and discretisation, in dependency order.
  dealii::parallel::distributed::Triangulation<dim> triangulation_;
  dealii::MappingQ1<dim>                            mapping_;
  dealii::FE_Q<dim>                                 fe_;
  dealii::hp::FECollection<dim> fe_collection_; ///< {fe_}, with a part {fe_, FE_Nothing}
  dealii::DoFHandler<dim>       dof_handler_;
  mutable std::unique_ptr<dealii::GridTools::Cache<dim>> cache_;
  /// How far beyond a locally owned cell's bounding box locate() looks for a point [m]: a
  /// billionth of the mesh's diameter (made on first use; -1 until then).
  mutable double locate_margin_ = -1;

  dealii::IndexSet locally_owned_dofs_;
  dealii::IndexSet locally_relevant_dofs_;

  dealii::AffineConstraints<double> hanging_constraints_;     ///< hanging nodes only
  dealii::AffineConstraints<double> constraints_;             ///< hanging + Dirichlet(t)
  dealii::AffineConstraints<double> homogeneous_constraints_; ///< hanging + Dirichlet = 0

  dealii::PETScWrappers::MPI::SparseMatrix system_matrix_;
  dealii::PETScWrappers::MPI::Vector       system_rhs_;         ///< owned, −R
  dealii::PETScWrappers::MPI::Vector       solution_;           ///< ghosted Tⁿ⁺¹ (current)
  dealii::PETScWrappers::MPI::Vector       old_solution_;       ///< ghosted Tⁿ
  dealii::PETScWrappers::MPI::Vector       iterate_;            ///< ghosted T*
  dealii::PETScWrappers::MPI::Vector       deposits_raw_;       ///< owned, D_i unconstrained
  dealii::PETScWrappers::MPI::Vector       deposits_condensed_; ///< owned, condensed D
  dealii::PETScWrappers::MPI::Vector       linearisation_;      ///< owned, T* of the last J
  std::unique_ptr<dealii::PETScWrappers::PreconditionBase> preconditioner_;
  SolverStats                                              stats_;

  // The part's growth: z of the top of the plate (level 0) and of each layer (1..layers) in the
  // mesh as it is now, and the tops of the grown layers, as grow_part was given them.
  std::vector<double> layer_levels_;
  std::vector<double> grown_tops_;

  // Data.
  std::vector<double>                                        conductivity_;  ///< k by material id
  std::vector<double>                                        heat_capacity_; ///< ρc by material id
  std::map<unsigned, std::shared_ptr<dealii::Function<dim>>> dirichlet_;
  std::map<unsigned, BoundaryCondition>                      natural_;
  std::shared_ptr<dealii::Function<dim>>                     source_;
  bool                                                       has_radiation_ = false;
  double deposited_joules_ = 0; ///< pending for the next step

  // Time state.
  double        time_              = 0;
  double        time_step_         = 0;
  double        theta_             = 1;
  unsigned      timestep_number_   = 0;
  unsigned      newton_iterations_ = 0;
  double        matrix_dt_         = -1; ///< dt, θ the matrix was assembled for (−1: none)
  double        matrix_theta_      = -1;
  EnergyAccount account_;
  std::vector<std::pair<double, std::string>> pvd_records_;

  struct SavedState {
    dealii::PETScWrappers::MPI::Vector solution;
    double                             time = 0;
    unsigned                           step = 0;
    EnergyAccount                      account;
    bool                               valid = false;
  } saved_;
};

extern template class HeatSolver<2>;
extern template class HeatSolver<3>;

} // namespace pulvis::fem
